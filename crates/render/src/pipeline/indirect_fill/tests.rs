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

    fn direct(&self, _face: u32, _p: DVec3) -> [f64; 3] {
        [0.0; 3]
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
    let (values, count) = fill(&pts, [64, 32, 95, 63], 0.005, &face);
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
    let (values, count) = fill(&pts, [0, 0, 15, 15], 0.0, &face);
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
        let (values, count) = fill(&pts, [0, 0, 31, 31], tolerance, &face);
        let w = worst(&pts, &values, step);
        assert!(w <= tolerance, "step after column {at}: worst {w}");
        assert!(count.interpolated > 0, "step after column {at}");
    }
}

#[test]
fn hidden_nodes_on_the_plane_are_gathered_and_nodes_off_it_are_not() {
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
    let (values, count) = fill(&pts, [0, 0, 31, 31], 0.005, &whole);
    assert_eq!(count.gathers, 13);
    // Nodes at columns and rows 0, 15, 31, tests at 7, 23: the shown ones
    // keep their gathered values, every other shown pixel interpolates.
    let grid = |v: &[u32]| -> Vec<(u32, u32)> {
        v.iter()
            .flat_map(|&i| v.iter().map(move |&j| (i, j)))
            .collect()
    };
    let mut probes = grid(&[0, 15, 31]);
    probes.extend(grid(&[7, 23]));
    let gathered_shown = probes.iter().filter(|&&(i, j)| disk(i, j)).count();
    assert!(gathered_shown > 0 && gathered_shown < probes.len());
    assert_eq!(count.interpolated as usize, pts.len() - gathered_shown);
    assert!(worst(&pts, &values, field) < 1e-12);
    // The polygon is the disk itself: nodes off it are not gathered (blocks
    // fit the sub-grid on it, or split); every value still exact.
    let disk_only = Field {
        field,
        on: disk,
        gathers: Cell::new(0),
    };
    let (values, count) = fill(&pts, [0, 0, 31, 31], 0.005, &disk_only);
    assert!(count.gathers > 13 && count.interpolated > 0, "{count:?}");
    assert!(worst(&pts, &values, field) < 1e-12);
}

#[test]
fn a_pixels_value_does_not_depend_on_which_others_are_asked_for() {
    // What makes a tile of a frame the frame's bytes: rows 7..=13 alone
    // (a band) and every fourth pixel get what the whole block gets.
    let field = |x: f64, y: f64| 2.0 + (0.3 * x).sin() + 0.1 * y + 0.02 * x * y;
    let face = Field {
        field,
        on: |i, j| i + j < 50,
        gathers: Cell::new(0),
    };
    let all = points(0, 0, 32, |i, j| i + j < 50);
    let (whole, _) = fill(&all, [0, 0, 31, 31], 0.005, &face);
    for keep in [
        &(|_: u32, j: u32| (7..=13).contains(&j)) as &dyn Fn(u32, u32) -> bool,
        &|i: u32, j: u32| (i + 3 * j).is_multiple_of(4),
    ] {
        let some: Vec<Point> = all
            .iter()
            .copied()
            .filter(|p| keep(p.pixel.0, p.pixel.1))
            .collect();
        let (part, _) = fill(&some, [0, 0, 31, 31], 0.005, &face);
        for (p, v) in some.iter().zip(&part) {
            let k = all.iter().position(|q| q.pixel == p.pixel).unwrap();
            assert_eq!(*v, whole[k], "pixel {:?}", p.pixel);
        }
    }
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
    let (a, _) = fill(&pts, [0, 0, 31, 31], 0.005, &face);
    let reversed: Vec<Point> = pts.iter().rev().copied().collect();
    let (b, _) = fill(&reversed, [0, 0, 31, 31], 0.005, &face);
    let b: Vec<[f64; 3]> = b.into_iter().rev().collect();
    assert_eq!(a, b);
}

#[test]
fn a_block_cut_by_the_polygons_edge_extrapolates_from_its_nodes_on_them() {
    // The plane's polygon ends on a diagonal through the block (a floor
    // meeting a wall): its nodes beyond the edge are off, so the fit takes
    // the largest sub-grid on it and is checked toward the edge.
    let tolerance = 0.005;
    let on = |i: u32, j: u32| i + j < 40;
    let pts = points(0, 0, 32, on);
    let smooth = |x: f64, y: f64| 10.0 + 0.05 * x - 0.03 * y + 2e-3 * x * y;
    let face = Field {
        field: smooth,
        on,
        gathers: Cell::new(0),
    };
    let (values, count) = fill(&pts, [0, 0, 31, 31], tolerance, &face);
    let w = worst(&pts, &values, smooth);
    eprintln!("smooth: {count:?} of {} pixels, worst {w:.2e}", pts.len());
    // Bilinear: exact from any 2 x 2 sub-grid, so no band along the edge
    // is gathered.
    assert!(w < 1e-12, "worst {w}");
    assert!(4 * count.gathers < pts.len() as u64, "{count:?}");
    // Light that rises steeply toward the edge (a contact): the tests
    // nearest the edge catch the extrapolation, the blocks there split.
    let d = |x: f64, y: f64| (39.5 - x - y) / std::f64::consts::SQRT_2;
    let contact = move |x: f64, y: f64| 10.0 + 6.0 * (-d(x, y) / 2.0).exp();
    let face = Field {
        field: contact,
        on,
        gathers: Cell::new(0),
    };
    let (values, count) = fill(&pts, [0, 0, 31, 31], tolerance, &face);
    let w = worst(&pts, &values, contact);
    eprintln!("contact: {count:?} of {} pixels, worst {w:.2e}", pts.len());
    assert!(w <= tolerance, "worst {w}");
    assert!(count.interpolated > 0, "{count:?}");
}

#[test]
fn a_feature_along_the_rows_splits_the_block_across_it_only() {
    // Light rising steeply toward the block's right edge and constant down
    // it (a wall meeting another at column 31): the tests fail on the
    // right only, in every row, so blocks are cut in i alone and keep the
    // whole height until they are too narrow to cut: every gather left of
    // the last four columns lies on a node row (0, 15, 31) or a test row
    // (7, 23) of the first block. Quartering would gather in rows such as
    // 3 and 11 there.
    struct Logged {
        at: std::cell::RefCell<Vec<(u32, u32)>>,
    }
    fn rise(x: f64) -> f64 {
        1.0 + 0.5 * (-(31.0 - x) / 1.5).exp()
    }
    impl PlaneAccess for Logged {
        fn locate(&self, (i, j): (u32, u32)) -> Option<(u32, DVec3)> {
            Some((0, DVec3::new(f64::from(i), f64::from(j), 0.0)))
        }
        fn gather(&self, _face: u32, p: DVec3) -> [f64; 3] {
            self.at.borrow_mut().push((p.x as u32, p.y as u32));
            let v = rise(p.x);
            [v, 0.5 * v, 0.25 * v]
        }
        fn direct(&self, _face: u32, _p: DVec3) -> [f64; 3] {
            [0.0; 3]
        }
    }
    let face = Logged {
        at: std::cell::RefCell::new(Vec::new()),
    };
    let pts = points(0, 0, 32, |_, _| true);
    let (values, count) = fill(&pts, [0, 0, 31, 31], 0.005, &face);
    let rows: std::collections::BTreeSet<u32> = face
        .at
        .borrow()
        .iter()
        .filter(|&&(i, _)| i < 28)
        .map(|&(_, j)| j)
        .collect();
    assert!(
        rows.iter().all(|j| [0, 7, 15, 23, 31].contains(j)),
        "gathers in rows {rows:?}"
    );
    assert!(count.interpolated > 0, "{count:?}");
    let w = worst(&pts, &values, |x, _| rise(x));
    assert!(w <= 0.005, "worst {w}");
}
