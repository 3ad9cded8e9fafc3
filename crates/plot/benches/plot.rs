//! Drawing time of the two charts at their default size (800×600 px).
//! `cargo bench -p scanlux-plot -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use scanlux_photometry::{Distribution, Nishita, Tabulated};
use scanlux_plot::{
    Curve, ErrorPlotOptions, ErrorPoint, PolarOptions, curve_from_photometric, polar_png,
    render_error_time, render_polar,
};
use scanlux_scene::parse_photometric;
use scanlux_scene::photometric::PhotometricFormat;

/// An IES or LDT file as a curve, loaded the way `scanlux curve` loads it.
fn file_curve(path: &std::path::Path) -> Result<Curve, Box<dyn std::error::Error>> {
    let format = PhotometricFormat::from_path(path).ok_or("not .ies or .ldt")?;
    let file = parse_photometric(format, path, &std::fs::read(path)?)?;
    Ok(curve_from_photometric(path, &file)?)
}

fn curves() -> Vec<Curve> {
    let asset = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/photometry/wallwasher.ies");
    vec![
        Curve::new(
            "nishita",
            Distribution::Nishita(Nishita::new(800.0).unwrap()),
        ),
        Curve::new(
            "table",
            Distribution::Tabulated(
                Tabulated::uniform(5.0, vec![1000.0, 500.0, 100.0, 0.0]).unwrap(),
            ),
        ),
        file_curve(&asset).unwrap(),
    ]
}

fn bench(c: &mut Criterion) {
    let curves = curves();
    let opts = PolarOptions::default();
    c.bench_function("polar_render_3_curves_800x600", |b| {
        b.iter(|| render_polar(&curves, &opts).unwrap())
    });
    c.bench_function("polar_png_3_curves_800x600", |b| {
        b.iter(|| polar_png(&curves, &opts).unwrap())
    });
    let points: Vec<ErrorPoint> = (0..6)
        .map(|k| ErrorPoint {
            label: format!("tol {k}"),
            seconds: 0.01 * 2f64.powi(k),
            max_rel_error: 0.1 / 3f64.powi(k),
            rms_rel_error: 0.02 / 3f64.powi(k),
        })
        .collect();
    let eopts = ErrorPlotOptions {
        reference_seconds: Some(1.0),
        ..ErrorPlotOptions::default()
    };
    c.bench_function("error_time_render_6_points_800x600", |b| {
        b.iter(|| render_error_time(&points, &eopts).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
