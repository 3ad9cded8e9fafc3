//! The fill against fields known in closed form, gathered by a counting
//! stand-in for the solution.

use std::cell::Cell;

use scanlux_geom::DVec3;

use super::{PlaneAccess, Point, fill};

/// A plane z = 0 seen pixel for pixel at (i, j) → (i, j, 0) m, whose
/// indirect is `field`; pixels for which `on` is false are off its
/// polygons. Counts gathers.
struct Field<F: Fn(f64, f64) -> f64, O: Fn(u32, u32) -> bool> {
    field: F,
    on: O,
    gathers: Cell<u64>,
}

impl<F: Fn(f64, f64) -> f64, O: Fn(u32, u32) -> bool> PlaneAccess for Field<F, O> {
    fn locate(&self, (i, j): (u32, u32)) -> Option<(u32, DVec3)> {
        (self.on)(i, j).then(|| (0, DVec3::new(f64::from(i), f64::from(j), 0.0)))
    }

    fn gather(&self, _face: u32, p: DVec3) -> [f64; 3] {
        self.gathers.set(self.gathers.get() + 1);
        let v = (self.field)(p.x, p.y);
        [v, 0.5 * v, 0.25 * v]
    }
}

/// The shown points of the `n × n` block at (i0, j0) for which `shown`
/// holds, with no direct light.
fn points(i0: u32, j0: u32, n: u32, shown: impl Fn(u32, u32) -> bool) -> Vec<Point> {
    (j0..j0 + n)
        .flat_map(|j| (i0..i0 + n).map(move |i| (i, j)))
        .filter(|&(i, j)| shown(i, j))
        .map(|(i, j)| Point {
            face: 0,
            pixel: (i, j),
            p: DVec3::new(f64::from(i), f64::from(j), 0.0),
            direct: [0.0; 4],
        })
        .collect()
}

/// Largest relative error of `values` (green channel is half the field,
/// blue a quarter: all three checked) against `field` at `pts`.
fn worst(pts: &[Point], values: &[[f64; 3]], field: impl Fn(f64, f64) -> f64) -> f64 {
    pts.iter()
        .zip(values)
        .map(|(pt, v)| {
            let f = field(pt.p.x, pt.p.y);
            [v[0] / f, 2.0 * v[1] / f, 4.0 * v[2] / f]
                .iter()
                .map(|r| (r - 1.0).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_biquadratic_field_is_interpolated_exactly_from_thirteen_gathers() {
    let field = |x: f64, y: f64| 10.0 + 0.3 * x + 0.02 * y * y + 1e-3 * x * x * y;
    let face = Field {
        field,
        on: |_, _| true,
        gathers: Cell::new(0),
    };
    let pts = points(64, 32, 32, |_, _| true);
    let (values, count) = fill(&pts, 0.005, &face);
    // Nine nodes and four quarter centres.
    assert_eq!(count.gathers, 13);
    assert_eq!(face.gathers.get(), 13);
    assert_eq!(count.interpolated, 32 * 32 - 13);
    assert!(worst(&pts, &values, field) < 1e-12);
}

#[test]
fn tolerance_zero_gathers_every_pixel() {
    let field = |x: f64, y: f64| 1.0 + x + y;
    let face = Field {
        field,
        on: |_, _| true,
        gathers: Cell::new(0),
    };
    let pts = points(0, 0, 16, |i, j| (i + j) % 3 != 0);
    let (values, count) = fill(&pts, 0.0, &face);
    assert_eq!(count.gathers, pts.len() as u64);
    assert_eq!(count.interpolated, 0);
    assert_eq!(worst(&pts, &values, field), 0.0);
}

#[test]
fn a_step_is_gathered_on_both_sides_wherever_it_lies() {
    // A 20 % step at every column position of a 32-pixel block: the blocks
    // around it split down to pixels, the rest stays within tolerance.
    let tolerance = 0.005;
    for at in 0..31 {
        let step = move |x: f64, _y: f64| if x < f64::from(at) + 0.5 { 1.0 } else { 1.2 };
        let face = Field {
            field: step,
            on: |_, _| true,
            gathers: Cell::new(0),
        };
        let pts = points(0, 0, 32, |_, _| true);
        let (values, count) = fill(&pts, tolerance, &face);
        let w = worst(&pts, &values, step);
        assert!(w <= tolerance, "step after column {at}: worst {w}");
        assert!(count.interpolated > 0, "step after column {at}");
    }
}

#[test]
fn hidden_nodes_on_the_plane_are_gathered_and_nodes_off_it_split_the_block() {
    let field = |x: f64, y: f64| 5.0 + 0.1 * x - 0.05 * y;
    // Shown: a disk (another surface hides the rest of the block).
    let disk = |i: u32, j: u32| {
        let (x, y) = (f64::from(i) - 15.5, f64::from(j) - 15.5);
        x * x + y * y < 12.0 * 12.0
    };
    let pts = points(0, 0, 32, disk);
    // The plane extends past the disk: the corners are hidden but on it.
    let whole = Field {
        field,
        on: |_, _| true,
        gathers: Cell::new(0),
    };
    let (values, count) = fill(&pts, 0.005, &whole);
    assert_eq!(count.gathers, 13);
    // The block is the shown pixels' box, columns and rows 4..=27: nodes
    // at 4, 15, 27 and quarter centres at 9, 21; of these the four corners
    // are hidden.
    let (nodes, quarters) = ([4, 15, 27], [9, 21]);
    assert_eq!(pts.iter().map(|p| p.pixel.0).min(), Some(4));
    assert_eq!(pts.iter().map(|p| p.pixel.0).max(), Some(27));
    let grid = |v: &[u32]| -> Vec<(u32, u32)> {
        v.iter()
            .flat_map(|&i| v.iter().map(move |&j| (i, j)))
            .collect()
    };
    let mut probes = grid(&nodes);
    probes.extend(grid(&quarters));
    let gathered_shown = probes.iter().filter(|&&(i, j)| disk(i, j)).count();
    assert_eq!(gathered_shown, 9);
    assert_eq!(count.interpolated as usize, pts.len() - gathered_shown);
    assert!(worst(&pts, &values, field) < 1e-12);
    // The polygon is the disk itself: no node may lie off it, so blocks
    // split until their nodes are inside; every value still exact.
    let disk_only = Field {
        field,
        on: disk,
        gathers: Cell::new(0),
    };
    let (values, count) = fill(&pts, 0.005, &disk_only);
    assert!(count.gathers > 13 && count.interpolated > 0, "{count:?}");
    assert!(worst(&pts, &values, field) < 1e-12);
}

#[test]
fn the_values_do_not_depend_on_the_order_of_the_points() {
    let field = |x: f64, y: f64| 2.0 + (0.3 * x).sin() + 0.1 * y;
    let face = Field {
        field,
        on: |_, _| true,
        gathers: Cell::new(0),
    };
    let pts = points(3, 5, 24, |i, j| (i * 7 + j * 3) % 11 != 0);
    let (a, _) = fill(&pts, 0.005, &face);
    let reversed: Vec<Point> = pts.iter().rev().copied().collect();
    let (b, _) = fill(&reversed, 0.005, &face);
    let b: Vec<[f64; 3]> = b.into_iter().rev().collect();
    assert_eq!(a, b);
}
