//! Drawing time of the two charts at their default size (800×600 px).
//! `cargo bench -p scanlux-plot -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use scanlux_photometry::{Distribution, Nishita, Tabulated};
use scanlux_plot::{
    Curve, ErrorPlotOptions, ErrorPoint, PolarOptions, curve_from_photometric_file, polar_png,
    render_error_time, render_polar,
};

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
        curve_from_photometric_file(&asset).unwrap(),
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
