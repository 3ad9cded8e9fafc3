//! The light-selection budget against the sum of every light: what it
//! leaves out stays within the budget, a point whose bright light is in
//! shadow keeps its dim ones, and a point that skips nothing keeps its bits.

use proptest::prelude::*;
use scanlux_geom::DVec3;

use super::{SkipBudget, SkipCounter};
use crate::shading::{EvalCounter, LightField, RegionShadow, RegionTest, irradiance_region};

/// A point light over the plane y = 0 whose shadowed illuminance is its
/// unshadowed one times `shade` on the side x < `edge` (a shadow edge).
#[derive(Clone, Debug)]
struct Lamp {
    pos: DVec3,
    intensity: f64,
    color: [f64; 3],
    edge: f64,
    shade: f64,
}

struct Lamps(Vec<Lamp>);

impl LightField for Lamps {
    fn len(&self) -> usize {
        self.0.len()
    }
    fn color(&self, l: usize) -> [f64; 3] {
        self.0[l].color
    }
    fn illuminance(&self, l: usize, p: DVec3, n: DVec3, _: Option<u32>) -> f64 {
        let lamp = &self.0[l];
        let f = if p.x < lamp.edge { lamp.shade } else { 1.0 };
        f * self.unshadowed(l, p, n)
    }
    fn region_shadow(&self, _: usize, _: u32, _: &[DVec3], _: Option<&[u32]>) -> RegionTest {
        RegionTest {
            shadow: RegionShadow::Partial,
            near: None,
        }
    }
    fn unshadowed(&self, l: usize, p: DVec3, n: DVec3) -> f64 {
        let d = self.0[l].pos - p;
        self.0[l].intensity * n.dot(d).max(0.0) / d.length().powi(3)
    }
}

fn lamp(pos: [f64; 3], intensity: f64, edge: f64, shade: f64) -> Lamp {
    Lamp {
        pos: DVec3::from_array(pos),
        intensity,
        color: [1.0; 3],
        edge,
        shade,
    }
}

fn shade(
    lamps: &Lamps,
    points: &[DVec3],
    known: &[RegionShadow],
    budget: Option<&SkipBudget>,
) -> (Vec<[f64; 4]>, EvalCounter) {
    let counter = EvalCounter::default();
    let e = irradiance_region(lamps, points, DVec3::Y, 0, known, budget, &counter);
    (e, counter)
}

fn row(xs: &[f64]) -> Vec<DVec3> {
    xs.iter().map(|&x| DVec3::new(x, 0.0, 0.0)).collect()
}

#[test]
fn a_dim_far_light_is_left_out_only_where_the_bright_one_lights_the_point() {
    // The bright lamp overhead is in full shadow for x < 0; the dim lamp
    // far away adds about 2e-5 of the bright one's light.
    let lamps = Lamps(vec![
        lamp([0.0, 2.0, 0.0], 1000.0, 0.0, 0.0),
        lamp([30.0, 2.0, 0.0], 30.0, f64::NEG_INFINITY, 1.0),
    ]);
    let points = row(&[-1.0, -0.5, 0.5, 1.0]);
    let budget = SkipBudget {
        relative: 1e-3,
        floor: 0.0,
    };
    let (full, _) = shade(&lamps, &points, &[], None);
    let (kept, counter) = shade(&lamps, &points, &[], Some(&budget));
    // In the shadow the dim lamp is all there is: kept, to the bit.
    assert_eq!(kept[0], full[0]);
    assert_eq!(kept[1], full[1]);
    assert!(kept[0][3] > 0.0);
    // In the light it is left out, and what it would add is within budget.
    for p in 2..4 {
        let bright = lamps.illuminance(0, points[p], DVec3::Y, None);
        let dim = lamps.illuminance(1, points[p], DVec3::Y, None);
        assert_eq!(kept[p][3], bright);
        assert!(dim > 0.0 && dim <= 1e-3 * bright);
    }
    assert_eq!(counter.skips.skipped(), 2);
    let worst = counter.skips.worst_share();
    assert!(worst > 0.0 && worst <= 1e-3, "{worst}");
}

#[test]
fn a_point_that_skips_nothing_keeps_the_bits_of_the_unbudgeted_sum() {
    // Comparable lamps: no budget below a lamp's own share lets one go.
    let lamps = Lamps(vec![
        lamp([0.1, 2.0, 0.3], 900.0, 0.2, 0.4),
        lamp([1.7, 2.5, -0.4], 700.0, -0.3, 0.0),
        lamp([-1.3, 2.2, 0.9], 1100.0, 0.5, 0.7),
    ]);
    let points = row(&[-0.9, -0.2, 0.1, 0.4, 0.8]);
    let budget = SkipBudget {
        relative: 1e-6,
        floor: 0.0,
    };
    let (full, _) = shade(&lamps, &points, &[], None);
    let (kept, counter) = shade(&lamps, &points, &[], Some(&budget));
    assert_eq!(counter.skips.skipped(), 0);
    assert_eq!(kept, full);
}

#[test]
fn lights_known_over_the_region_are_used_as_known() {
    // Lamp 0 known dark, lamp 1 known unoccluded, lamp 2 not known: the
    // same values as the unbudgeted sum with the same knowledge.
    let lamps = Lamps(vec![
        lamp([0.0, 2.0, 0.0], 1000.0, f64::INFINITY, 0.0),
        lamp([1.0, 2.0, 0.0], 800.0, f64::NEG_INFINITY, 1.0),
        lamp([-1.0, 2.0, 0.0], 600.0, 0.0, 0.5),
    ]);
    let known = [RegionShadow::Dark, RegionShadow::Unoccluded];
    let points = row(&[-0.5, 0.5]);
    let budget = SkipBudget {
        relative: 1e-9,
        floor: 0.0,
    };
    let (full, _) = shade(&lamps, &points, &known, None);
    let (kept, counter) = shade(&lamps, &points, &known, Some(&budget));
    assert_eq!(kept, full);
    assert_eq!(counter.skips.skipped(), 0);
}

#[test]
fn below_the_floor_the_budget_is_measured_against_the_floor() {
    // Two dim lamps far from a point, under a floor far above their light:
    // both may go, and the bound says how much of the floor they were.
    let lamps = Lamps(vec![
        lamp([50.0, 2.0, 0.0], 10.0, f64::NEG_INFINITY, 1.0),
        lamp([-50.0, 2.0, 0.0], 10.0, f64::NEG_INFINITY, 1.0),
    ]);
    let points = row(&[0.0]);
    let budget = SkipBudget {
        relative: 1e-3,
        floor: 100.0,
    };
    let (full, _) = shade(&lamps, &points, &[], None);
    let (kept, counter) = shade(&lamps, &points, &[], Some(&budget));
    assert_eq!(kept[0], [0.0; 4]);
    assert_eq!(counter.skips.skipped(), 2);
    let share = counter.skips.worst_share();
    assert!(
        (share - full[0][3] / 100.0).abs() <= 1e-12 * share,
        "{share}"
    );
}

#[test]
fn the_counter_keeps_the_largest_share() {
    let c = SkipCounter::default();
    c.record(0, 0.5);
    c.record(3, 1e-4);
    c.record(1, 2e-4);
    c.record(2, 0.0);
    assert_eq!(c.skipped(), 6);
    assert_eq!(c.worst_share(), 2e-4);
}

fn lamps_strategy() -> impl Strategy<Value = Vec<Lamp>> {
    let one = (
        (-20.0..20.0f64, 0.5..4.0f64, -20.0..20.0f64),
        -3.0..3.0f64,
        (0.0..2.0f64, 0.0..2.0f64, 0.0..2.0f64),
        -1.5..1.5f64,
        prop_oneof![Just(0.0), Just(1.0), 0.0..1.0f64],
    )
        .prop_map(|((x, y, z), log_i, (r, g, b), edge, shade)| Lamp {
            pos: DVec3::new(x, y, z),
            intensity: 10f64.powf(log_i + 2.0),
            color: [r, g, b],
            edge,
            shade,
        });
    prop::collection::vec(one, 1..14)
}

proptest! {
    /// Every channel of every point: the budgeted value is at most the full
    /// sum and short of it by at most `relative × max(full, floor)`, and the
    /// largest share the counter reports is within the budget.
    #[test]
    fn what_is_left_out_stays_within_the_budget(
        lamps in lamps_strategy(),
        xs in prop::collection::vec(-1.5..1.5f64, 1..40),
        relative in prop_oneof![Just(1e-10), Just(1e-3), Just(0.05)],
        floor in prop_oneof![Just(0.0), Just(1.0), Just(50.0)],
    ) {
        let lamps = Lamps(lamps);
        let points = row(&xs);
        let budget = SkipBudget { relative, floor };
        let (full, _) = shade(&lamps, &points, &[], None);
        let (kept, counter) = shade(&lamps, &points, &[], Some(&budget));
        // Sums of up to 13 terms in different orders: rounding of a few ulps.
        let ulps = 64.0 * f64::EPSILON;
        for (f, k) in full.iter().zip(&kept) {
            for c in 0..4 {
                prop_assert!(k[c] <= f[c] * (1.0 + ulps), "{k:?} > {f:?}");
                let limit = relative * f[c].max(floor);
                prop_assert!(f[c] - k[c] <= limit * (1.0 + ulps) + ulps * f[c], "{f:?} vs {k:?}");
            }
        }
        prop_assert!(counter.skips.worst_share() <= relative);
    }
}
