//! The polar plot draws what the distributions say, where it says.

use scanlux_photometry::{CGammaTable, Distribution, Isotropic, Nishita, Tabulated};
use scanlux_plot::{
    Bitmap, CConvention, Curve, PlotError, PolarLayout, PolarOptions, colours, polar_png,
    render_polar, traces, write_polar_png,
};

/// Allowed distance in pixels between the drawn curve's centre line along a
/// ray and the radius I(θ)/I_ring·R: the stroke is 2 px wide and plotters
/// rounds chart coordinates to whole pixels.
const RADIUS_TOLERANCE_PX: f64 = 2.0;

/// Rays closer to the centre than this (px) are skipped: there the curve's
/// two halves and the grid crowd into a few pixels.
const MIN_CHECKED_RADIUS_PX: f64 = 6.0;

/// Ray marching step in pixels.
const RAY_STEP_PX: f64 = 0.25;

const WHITE: [u8; 3] = [255, 255, 255];
/// The grid's grey, as the crate documents it in its README.
const GRID: [u8; 3] = [200, 200, 200];

/// Radii (px) along the ray at polar angle `theta_deg` on `side` (+1 right,
/// −1 left) where the pixel has colour `rgb`, grouped into runs of
/// consecutive hits; returns each run's (first, last) radius. Where the
/// curve grazes the ray (a narrow beam's tip) a run is long, and the
/// curve's true crossing lies somewhere inside it.
fn runs_along_ray(
    img: &Bitmap,
    l: &PolarLayout,
    theta_deg: f64,
    side: f64,
    rgb: [u8; 3],
) -> Vec<(f64, f64)> {
    runs_matching(l, theta_deg, side, |x, y| img.pixel(x, y) == Some(rgb))
}

/// Whether `want` (px) lies in a run, within the tolerance.
fn crosses(runs: &[(f64, f64)], want: f64) -> bool {
    runs.iter()
        .any(|&(a, b)| want >= a - RADIUS_TOLERANCE_PX && want <= b + RADIUS_TOLERANCE_PX)
}

/// Runs away from the centre, where both halves of a curve meet.
fn away_from_centre(runs: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    runs.into_iter()
        .filter(|r| r.1 >= MIN_CHECKED_RADIUS_PX)
        .collect()
}

/// Pixel position (x, y down) of intensity `cd` at polar angle
/// `theta_deg` on `side`, for an outer ring of `scale_cd`.
fn expected_px(l: &PolarLayout, scale_cd: f64, cd: f64, theta_deg: f64, side: f64) -> (f64, f64) {
    let (s, c) = theta_deg.to_radians().sin_cos();
    let r = cd / scale_cd * l.radius_px;
    (l.centre_px.0 + side * r * s, l.centre_px.1 + r * c)
}

/// The expected curve `cd_of(θ)` on `side` as pixel points every 0.05°.
fn expected_curve(
    l: &PolarLayout,
    scale_cd: f64,
    side: f64,
    cd_of: impl Fn(f64) -> f64,
) -> Vec<(f64, f64)> {
    (0..=3600)
        .map(|k| {
            let t = f64::from(k) * 0.05;
            expected_px(l, scale_cd, cd_of(t), t, side)
        })
        .collect()
}

/// Distance (px) from the centre of pixel (x, y) to the nearest point of
/// `curve`.
fn distance_to(curve: &[(f64, f64)], x: f64, y: f64) -> f64 {
    curve
        .iter()
        .map(|&(cx, cy)| (cx - x).hypot(cy - y))
        .fold(f64::INFINITY, f64::min)
}

/// The pixel centres of a run's two ends along the ray.
fn run_end_pixels(l: &PolarLayout, theta_deg: f64, side: f64, run: (f64, f64)) -> [(f64, f64); 2] {
    let (s, c) = theta_deg.to_radians().sin_cos();
    [run.0, run.1].map(|r| {
        (
            (l.centre_px.0 + side * r * s).floor() + 0.5,
            (l.centre_px.1 + r * c).floor() + 0.5,
        )
    })
}

fn runs_matching(
    l: &PolarLayout,
    theta_deg: f64,
    side: f64,
    is_hit: impl Fn(i64, i64) -> bool,
) -> Vec<(f64, f64)> {
    let (s, c) = theta_deg.to_radians().sin_cos();
    let mut runs = Vec::new();
    let mut start: Option<f64> = None;
    let mut last = 0.0;
    let mut r = 0.0;
    while r < l.radius_px + 12.0 {
        let x = (l.centre_px.0 + side * r * s).floor() as i64;
        let y = (l.centre_px.1 + r * c).floor() as i64;
        let hit = is_hit(x, y);
        match (hit, start) {
            (true, None) => start = Some(r),
            (false, Some(a)) => {
                runs.push((a, last));
                start = None;
            }
            _ => {}
        }
        if hit {
            last = r;
        }
        r += RAY_STEP_PX;
    }
    if let Some(a) = start {
        runs.push((a, last));
    }
    runs
}

/// Renders at the default size and moves the layout's centre to pixel-
/// centre coordinates: plotters' integer coordinates are pixel indices, and
/// pixel i covers [i, i + 1) here, so its centre is i + ½.
fn render(curves: &[Curve]) -> (Bitmap, PolarLayout) {
    let (img, mut l) = render_polar(curves, &PolarOptions::default()).unwrap();
    l.centre_px = (l.centre_px.0 + 0.5, l.centre_px.1 + 0.5);
    (img, l)
}

fn nishita_i(i0: f64, theta_deg: f64) -> f64 {
    i0 * (1.0 + theta_deg.to_radians().cos()) / 2.0
}

#[test]
fn outer_grid_ring_is_at_the_reported_radius() {
    let curves = [Curve::new(
        "n",
        Distribution::Nishita(Nishita::new(800.0).unwrap()),
    )];
    let (img, l) = render(&curves);
    // 800 cd: rings every 200 cd, outer ring 800 cd (round numbers).
    assert_eq!(l.scale_cd, 800.0);
    assert_eq!(l.ring_step_cd, 200.0);
    // Off the grid's rays (every 30°) the ring pixels are grey: four rings
    // at R/4, R/2, 3R/4, R.
    for theta in [15.0, 105.0, 165.0] {
        for side in [1.0, -1.0] {
            // A 1-px ring drawn in diagonal steps can let a ray slip
            // through a corner: a hit is a grey pixel in the 3×3 block.
            let rings: Vec<f64> = runs_matching(&l, theta, side, |x, y| {
                (-1..=1).any(|dy| (-1..=1).any(|dx| img.pixel(x + dx, y + dy) == Some(GRID)))
            })
            .into_iter()
            .map(|(a, b)| 0.5 * (a + b))
            .collect();
            let outer = rings.iter().copied().fold(0.0_f64, f64::max);
            assert!(
                (outer - l.radius_px).abs() <= RADIUS_TOLERANCE_PX,
                "θ {theta}: outer ring at {outer}, R {}",
                l.radius_px
            );
            for k in 1..=3 {
                let want = l.radius_px * f64::from(k) / 4.0;
                assert!(
                    rings
                        .iter()
                        .any(|r| (r - want).abs() <= RADIUS_TOLERANCE_PX),
                    "θ {theta} side {side}: no ring near {want} px in {rings:?}"
                );
            }
        }
    }
    // The chart is large: the radius is most of half the body height.
    assert!(l.radius_px > 200.0, "{l:?}");
}

#[test]
fn nishita_curve_follows_one_plus_cos_on_both_sides() {
    let i0 = 800.0;
    let curves = [Curve::new(
        "n",
        Distribution::Nishita(Nishita::new(i0).unwrap()),
    )];
    let (img, l) = render(&curves);
    let blue = colours()[0];
    let curve = [1.0, -1.0].map(|side| expected_curve(&l, 800.0, side, |t| nishita_i(i0, t)));
    let mut checked = 0;
    for k in 0..=34 {
        let theta = f64::from(k) * 5.0 + 1.0;
        let want = nishita_i(i0, theta) / 800.0 * l.radius_px;
        if want < MIN_CHECKED_RADIUS_PX {
            continue;
        }
        for side in [1.0, -1.0] {
            let runs = away_from_centre(runs_along_ray(&img, &l, theta, side, blue));
            assert!(
                crosses(&runs, want),
                "θ {theta}° side {side}: curve at {runs:?} px, I(θ) says {want:.2} px"
            );
            for run in &runs {
                for (x, y) in run_end_pixels(&l, theta, side, *run) {
                    let d = distance_to(&curve[(side < 0.0) as usize], x, y);
                    assert!(
                        d <= RADIUS_TOLERANCE_PX,
                        "θ {theta}° side {side}: pixel ({x}, {y}) {d:.2} px off the curve"
                    );
                }
            }
            checked += 1;
        }
    }
    assert!(checked > 60, "only {checked} rays checked");
}

#[test]
fn tabulated_downlight_is_drawn_linear_in_theta_and_zero_beyond() {
    // 10° narrow beam: 1000 cd at 0°, 500 at 5°, 100 at 10°, 0 from 15°.
    let table = Tabulated::uniform(5.0, vec![1000.0, 500.0, 100.0, 0.0]).unwrap();
    let curves = [Curve::new("t", Distribution::Tabulated(table))];
    let (img, l) = render(&curves);
    assert_eq!(l.scale_cd, 1000.0);
    let blue = colours()[0];
    // The table, interpolated here independently of the crates.
    let cd_of = |t: f64| {
        let knots = [1000.0, 500.0, 100.0, 0.0];
        let k = (t / 5.0).floor() as usize;
        if k >= 3 {
            0.0
        } else {
            knots[k] + (t / 5.0 - k as f64) * (knots[k + 1] - knots[k])
        }
    };
    for (theta, cd) in [(0.0, 1000.0), (2.5, 750.0), (5.0, 500.0), (7.5, 300.0)] {
        let want = cd / 1000.0 * l.radius_px;
        for side in [1.0, -1.0] {
            let runs = runs_along_ray(&img, &l, theta, side, blue);
            assert!(
                crosses(&runs, want),
                "θ {theta}° side {side}: runs {runs:?}, want {want:.1}"
            );
            // Every curve pixel on the ray lies on the expected curve (the
            // narrow beam grazes rays near its tip, so runs are long).
            let curve = expected_curve(&l, 1000.0, side, cd_of);
            for run in away_from_centre(runs) {
                for (x, y) in run_end_pixels(&l, theta, side, run) {
                    let d = distance_to(&curve, x, y);
                    assert!(
                        d <= RADIUS_TOLERANCE_PX,
                        "θ {theta}: pixel ({x}, {y}) is {d:.2} px off the curve"
                    );
                }
            }
        }
    }
    // At 45° and 120° the intensity is 0: no curve pixel away from the centre.
    for theta in [45.0, 120.0] {
        let runs = away_from_centre(runs_along_ray(&img, &l, theta, 1.0, blue));
        assert!(runs.is_empty(), "θ {theta}: {runs:?}");
    }
}

/// A four-plane table whose planes differ: I(C, γ) = a_C·cos γ on γ ∈
/// [0°, 90°] (knots every 10°, so bilinear = the knots on knot angles).
fn four_plane_table() -> (CGammaTable, [f64; 4]) {
    let amps = [900.0, 600.0, 300.0, 450.0]; // C0, C90, C180, C270
    let gamma: Vec<f64> = (0..=9).map(|k| f64::from(k) * 10.0).collect();
    let rows = amps
        .iter()
        .map(|a| {
            gamma
                .iter()
                .map(|g: &f64| a * g.to_radians().cos())
                .collect()
        })
        .collect();
    (
        CGammaTable::new(vec![0.0, 90.0, 180.0, 270.0], gamma, rows).unwrap(),
        amps,
    )
}

#[test]
fn non_symmetric_table_draws_both_plane_pairs() {
    let (table, amps) = four_plane_table();
    let curves = [Curve::new("asym", Distribution::CGamma(table))];
    let t = traces(&curves).unwrap();
    assert_eq!(t.len(), 2);
    assert_eq!(t[0].legend, "asym C0–C180");
    assert_eq!(t[1].legend, "asym C90–C270");
    assert!(!t[0].second_pair && t[1].second_pair);
    // Samples at θ = 20° (index 80) are the table's knot values.
    let c20 = 20f64.to_radians().cos();
    for (got, amp) in [
        (t[0].right[80], amps[0]),
        (t[0].left[80], amps[2]),
        (t[1].right[80], amps[1]),
        (t[1].left[80], amps[3]),
    ] {
        assert!(
            (got - amp * c20).abs() < 1e-9 * amp,
            "{got} vs {}",
            amp * c20
        );
    }

    let (img, l) = render(&curves);
    assert_eq!(l.scale_cd, 1000.0);
    let blue = colours()[0];
    let plane = |amp: f64, side: f64| {
        expected_curve(&l, 1000.0, side, move |t| {
            if t <= 90.0 {
                amp * t.to_radians().cos()
            } else {
                0.0
            }
        })
    };
    let right = [plane(amps[0], 1.0), plane(amps[1], 1.0)].concat();
    let left = [plane(amps[2], -1.0), plane(amps[3], -1.0)].concat();
    for theta in [20.0_f64, 40.0, 60.0] {
        let c = theta.to_radians().cos();
        for (side, solid, dashed) in [(1.0, amps[0], amps[1]), (-1.0, amps[2], amps[3])] {
            let (ws, wd) = (
                solid * c / 1000.0 * l.radius_px,
                dashed * c / 1000.0 * l.radius_px,
            );
            let runs = away_from_centre(runs_along_ray(&img, &l, theta, side, blue));
            assert!(
                crosses(&runs, ws),
                "θ {theta} side {side}: solid plane expected at {ws:.1}, runs {runs:?}"
            );
            // Every curve pixel on the ray lies on one of the two planes
            // (the dashed one may be in a gap, or hit at a dash end).
            let both = if side > 0.0 { &right } else { &left };
            for run in &runs {
                for (x, y) in run_end_pixels(&l, theta, side, *run) {
                    let d = distance_to(both, x, y);
                    assert!(
                        d <= RADIUS_TOLERANCE_PX,
                        "θ {theta} side {side}: pixel ({x}, {y}) {d:.2} px off (want {ws:.1} or {wd:.1})"
                    );
                }
            }
        }
    }
    // The dashed C90 (right) and C270 (left) planes: most points of the
    // expected curve have a curve pixel next to them (dashes 8 px, gaps 5).
    for (amp, side) in [(amps[1], 1.0), (amps[3], -1.0)] {
        let pts: Vec<(f64, f64)> = (10..=80)
            .map(|t| {
                expected_px(
                    &l,
                    1000.0,
                    amp * f64::from(t).to_radians().cos(),
                    f64::from(t),
                    side,
                )
            })
            .collect();
        let near = pts
            .iter()
            .filter(|&&(x, y)| {
                (-1..=1).any(|dy| {
                    (-1..=1).any(|dx| img.pixel(x as i64 + dx, y as i64 + dy) == Some(blue))
                })
            })
            .count();
        assert!(
            near * 2 > pts.len(),
            "side {side}: only {near} of {} dashed-plane points drawn",
            pts.len()
        );
    }
}

#[test]
fn luminaire_convention_names_planes_as_the_file_does() {
    let (table, amps) = four_plane_table();
    let d = Distribution::CGamma(table);
    let local = Curve::new("l", d.clone());
    let lum = Curve::luminaire("f", d);
    assert_eq!(lum.convention, CConvention::Luminaire);
    // Local C90 (+y) has amplitude amps[1]; in luminaire naming C90 is local −y.
    // θ = 20° is a knot of the table, so the bilinear value is a·cos 20°.
    let t = 20f64.to_radians();
    let at = |c: &Curve, c_deg: f64, amp: f64| {
        (c.intensity_at(c_deg, t) - amp * t.cos()).abs() < 1e-9 * amp
    };
    assert!(at(&local, 90.0, amps[1]));
    assert!(at(&local, 270.0, amps[3]));
    assert!(at(&lum, 90.0, amps[3]));
    assert!(at(&lum, 270.0, amps[1]));
    assert!(at(&lum, 0.0, amps[0]));
    assert!(at(&lum, 180.0, amps[2]));
}

#[test]
fn symmetric_curves_are_one_trace_each_with_the_plain_label() {
    let one_plane = CGammaTable::new(vec![0.0], vec![0.0, 90.0], vec![vec![10.0, 0.0]]).unwrap();
    let curves = [
        Curve::new("iso", Distribution::Isotropic(Isotropic::new(5.0).unwrap())),
        Curve::new("one plane", Distribution::CGamma(one_plane)),
    ];
    let t = traces(&curves).unwrap();
    assert_eq!(t.len(), 2);
    assert_eq!((t[0].legend.as_str(), t[0].curve), ("iso", 0));
    assert_eq!((t[1].legend.as_str(), t[1].curve), ("one plane", 1));
    assert_eq!(t[0].right, t[0].left);
}

fn non_white_in(img: &Bitmap, x0: f64, y0: f64, x1: f64, y1: f64) -> usize {
    let mut n = 0;
    for y in y0.floor() as i64..y1.ceil() as i64 {
        for x in x0.floor() as i64..x1.ceil() as i64 {
            if img.pixel(x, y).is_some_and(|p| p != WHITE) {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn legend_title_and_labels_are_drawn_where_expected() {
    let n = |i0| Distribution::Nishita(Nishita::new(i0).unwrap());
    let one = [Curve::new("first lamp", n(100.0))];
    let three = [
        Curve::new("first lamp", n(100.0)),
        Curve::new("second lamp", n(80.0)),
        Curve::new("third lamp", n(60.0)),
    ];
    let opts = PolarOptions::default();
    let (img1, l) = render_polar(&one, &opts).unwrap();
    let (img3, _) = render_polar(&three, &opts).unwrap();
    // Legend: in the column right of the chart (beyond the angle labels),
    // in the upper half; one colour sample per curve, in order downwards,
    // next to its text.
    let right_of_chart = l.centre_px.0 + 1.25 * l.radius_px;
    let w = f64::from(img1.width);
    let rows_of = |img: &Bitmap, rgb: [u8; 3]| -> Vec<i64> {
        (0..i64::from(img.height))
            .filter(|&y| {
                (right_of_chart as i64..i64::from(img.width)).any(|x| img.pixel(x, y) == Some(rgb))
            })
            .collect()
    };
    let mut previous = -1;
    for (k, c) in colours()[..3].iter().enumerate() {
        let rows = rows_of(&img3, *c);
        assert!(!rows.is_empty(), "legend lacks curve {k}'s colour");
        assert!(
            rows.iter().all(|&y| (y as f64) < l.centre_px.1),
            "legend not in the upper half"
        );
        assert!(
            rows[0] > previous,
            "legend entry {k} not below entry {}",
            k.wrapping_sub(1)
        );
        previous = *rows.last().unwrap();
        let y = rows[0] as f64;
        assert!(
            non_white_in(&img3, right_of_chart, y - 6.0, w, y + 6.0) > 100,
            "no text beside legend entry {k}"
        );
    }
    assert!(
        rows_of(&img1, colours()[1]).is_empty(),
        "one curve, two legend colours"
    );
    // Title strip above the chart, centred.
    assert!(non_white_in(&img1, w / 2.0 - 100.0, 0.0, w / 2.0 + 100.0, 36.0) > 100);
    // Angle labels at 1.09 R: 0° below, 90° on both sides, 180° above.
    let (cx, cy, r) = (l.centre_px.0, l.centre_px.1, 1.09 * l.radius_px);
    for (x, y) in [(cx, cy + r), (cx + r, cy), (cx - r, cy), (cx, cy - r)] {
        assert!(
            non_white_in(&img1, x - 12.0, y - 8.0, x + 12.0, y + 8.0) > 10,
            "no label at ({x}, {y})"
        );
    }
    // cd labels right of the upward ray, above each ring (20 cd steps for 100 cd).
    assert_eq!(l.ring_step_cd, 20.0);
    for k in 1..=5 {
        let y = cy - l.radius_px * f64::from(k) / 5.0;
        assert!(
            non_white_in(&img1, cx + 4.0, y - 14.0, cx + 40.0, y - 1.0) > 10,
            "no cd label at ring {k}"
        );
    }
}

#[test]
fn same_input_same_bytes_from_any_thread() {
    let curves = vec![
        Curve::new("a", Distribution::Nishita(Nishita::new(300.0).unwrap())),
        Curve::new("b", Distribution::CGamma(four_plane_table().0)),
    ];
    let opts = PolarOptions {
        width: 400,
        height: 300,
        ..PolarOptions::default()
    };
    let first = polar_png(&curves, &opts).unwrap();
    let again = polar_png(&curves, &opts).unwrap();
    assert_eq!(first, again);
    let other = std::thread::scope(|s| {
        s.spawn(|| polar_png(&curves, &opts).unwrap())
            .join()
            .unwrap()
    });
    assert_eq!(first, other);
    let decoded = image::load_from_memory(&first).unwrap().to_rgb8();
    assert_eq!((decoded.width(), decoded.height()), (400, 300));
}

#[test]
fn bad_requests_are_typed_errors() {
    let opts = PolarOptions::default();
    assert!(matches!(render_polar(&[], &opts), Err(PlotError::NoCurves)));
    let dark = [Curve::new(
        "off",
        Distribution::Isotropic(Isotropic::new(0.0).unwrap()),
    )];
    assert!(matches!(
        render_polar(&dark, &opts),
        Err(PlotError::ZeroIntensity)
    ));
    let lit = [Curve::new(
        "on",
        Distribution::Isotropic(Isotropic::new(1.0).unwrap()),
    )];
    let tiny = PolarOptions {
        width: 100,
        height: 80,
        ..PolarOptions::default()
    };
    assert!(matches!(
        render_polar(&lit, &tiny),
        Err(PlotError::ImageSize {
            width: 100,
            height: 80,
            ..
        })
    ));
}

#[test]
fn writing_is_all_or_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let curves = [Curve::new(
        "on",
        Distribution::Isotropic(Isotropic::new(1.0).unwrap()),
    )];
    let opts = PolarOptions {
        width: 400,
        height: 300,
        ..PolarOptions::default()
    };
    let out = dir.path().join("curve.png");
    write_polar_png(&out, &curves, &opts).unwrap();
    assert_eq!(
        std::fs::read(&out).unwrap(),
        polar_png(&curves, &opts).unwrap()
    );
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        names,
        vec![std::ffi::OsString::from("curve.png")],
        "temporary file left behind"
    );
    // A failed render writes nothing.
    let bad = dir.path().join("bad.png");
    assert!(write_polar_png(&bad, &[], &opts).is_err());
    assert!(!bad.exists());
    // A missing folder is an Io error naming the path.
    let missing = dir.path().join("no/such/dir/curve.png");
    match write_polar_png(&missing, &curves, &opts) {
        Err(PlotError::Io { path, .. }) => assert_eq!(path, missing),
        other => panic!("expected Io, got {other:?}"),
    }
}
