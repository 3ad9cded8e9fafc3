//! A textured surface: each element reflects with the texture's mean over
//! its own area. Oracle: the same box with the textured floor cut into the
//! two uniform surfaces its texture describes (a different hierarchy, no
//! texture code), which must agree within the solve's tolerance; the
//! floor's mean alone (what the solve used before elements took their own
//! ρ) must not.

use std::sync::Arc;

use crate::common::*;
use scanlux_geom::{DVec3, polygon};
use scanlux_radiosity::{DirectField, Reflectance, Settings, Surface, lux, solve};
use scanlux_visibility::Occluders;

/// The box: 4 × 3 × 5 m, floor at y = 0.
const SIZE: DVec3 = DVec3::new(4.0, 3.0, 5.0);

/// The floor's texture: ρ = `LOW` where z < `CUT`, `HIGH` beyond. The
/// floor's first split (across its 5 m side, at its centroid) is at `CUT`,
/// so the elements below it each lie in one half.
const CUT: f64 = 2.5;
const LOW: f64 = 0.2;
const HIGH: f64 = 0.8;

/// Reflectance of the other walls.
const WALL_RHO: f64 = 0.5;

/// Direct light on every inner wall, lux.
const E0: f64 = 100.0;

/// The two computations differ in hierarchy only (both exact kernels, the
/// same tolerance), so they agree to about the tolerance of each: the
/// solve's default 0.5 % relative to the local total, twice.
const AGREE_REL: f64 = 0.01;

#[derive(Debug)]
struct Halves;

impl Reflectance for Halves {
    fn mean_over(&self, poly: &[DVec3]) -> [f64; 3] {
        let cut = DVec3::new(0.0, 0.0, CUT);
        let low = polygon::area(&polygon::clip_to_front(poly, cut, -DVec3::Z));
        let high = polygon::area(&polygon::clip_to_front(poly, cut, DVec3::Z));
        [(LOW * low + HIGH * high) / (low + high); 3]
    }
    fn at(&self, p: DVec3) -> [f64; 3] {
        [if p.z < CUT { LOW } else { HIGH }; 3]
    }
}

/// E0 on the inside of every wall (the inner normal faces the centre).
struct Uniform;
impl DirectField for Uniform {
    fn direct(&self, _face: u32, p: DVec3, n: DVec3) -> [f64; 3] {
        if n.dot(SIZE / 2.0 - p) > 0.0 {
            [E0; 3]
        } else {
            [0.0; 3]
        }
    }
}

/// Indirect lux at the probes (point, wall index in `polys`, normal) of a
/// solve over `surfaces`.
fn indirect_at(polys: &[Vec<DVec3>], surfaces: &[Surface], probes: &[(DVec3, usize)]) -> Vec<f64> {
    let occ = Occluders::new(polys.to_vec());
    let sol = solve(surfaces, &occ, &Uniform, &Settings::default(), &|_, _| {}).unwrap();
    probes
        .iter()
        .map(|&(p, i)| {
            let n = scanlux_geom::unit_normal(&polys[i]).unwrap();
            lux(sol.indirect(i as u32, p, n))
        })
        .collect()
}

#[test]
fn elements_of_a_textured_floor_reflect_their_own_mean() {
    let walls = box_walls(SIZE, 1);
    // Wall 0 is the floor, [0,0,0] → [0,0,5] → [4,0,5] → [4,0,0].
    let floor = walls[0].clone();
    assert_eq!(floor[1], DVec3::new(0.0, 0.0, 5.0));
    let with = |floor_rho: f64, texture: Option<Arc<dyn Reflectance>>| {
        let mut s = surfaces(&walls, [WALL_RHO; 3]);
        s[0].rho = [floor_rho; 3];
        s[0].texture = texture;
        s
    };
    // The floor cut at z = CUT into two uniform surfaces (the oracle).
    let lo = vec![
        floor[0],
        DVec3::new(0.0, 0.0, CUT),
        DVec3::new(4.0, 0.0, CUT),
        floor[3],
    ];
    let hi = vec![
        DVec3::new(0.0, 0.0, CUT),
        floor[1],
        floor[2],
        DVec3::new(4.0, 0.0, CUT),
    ];
    let mut cut_polys = vec![lo, hi];
    cut_polys.extend_from_slice(&walls[1..]);
    let mut cut = surfaces(&cut_polys, [WALL_RHO; 3]);
    cut[0].rho = [LOW; 3];
    cut[1].rho = [HIGH; 3];

    // Probes on the ceiling (wall 1) above each half and on the two end
    // walls (z = 0, wall 4; z = 5, wall 5) near the floor, where the halves
    // differ most; the same walls are `+ 1` in the cut scene.
    let probes = [
        (DVec3::new(2.0, 3.0, 1.0), 1),
        (DVec3::new(2.0, 3.0, 4.0), 1),
        (DVec3::new(2.0, 0.3, 0.0), 4),
        (DVec3::new(2.0, 0.3, 5.0), 5),
    ];
    let cut_probes: Vec<(DVec3, usize)> = probes.iter().map(|&(p, i)| (p, i + 1)).collect();
    let mean = (LOW + HIGH) / 2.0;
    let textured = indirect_at(&walls, &with(mean, Some(Arc::new(Halves))), &probes);
    let reference = indirect_at(&cut_polys, &cut, &cut_probes);
    let uniform = indirect_at(&walls, &with(mean, None), &probes);
    for k in 0..probes.len() {
        let (t, r, u) = (textured[k], reference[k], uniform[k]);
        println!("probe {k}: textured {t:.4}, cut floor {r:.4}, floor mean {u:.4}");
        // The total at the probe is E0 + indirect.
        let total = E0 + r;
        assert!((t - r).abs() <= AGREE_REL * total, "probe {k}: {t} vs {r}");
        // The floor's mean alone misses by several times that near the
        // floor (the test tells the two apart).
        if probes[k].1 != 1 {
            assert!(
                (u - r).abs() > 3.0 * AGREE_REL * total,
                "probe {k}: {u} vs {r}"
            );
        }
    }
    // Above the bright half more light comes back than above the dark one.
    assert!(textured[1] > textured[0] && textured[3] > textured[2]);
}
