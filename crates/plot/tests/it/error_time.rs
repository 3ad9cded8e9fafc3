//! The error-against-time chart: log axes, typed refusals, determinism.

use scanlux_plot::{
    ErrorPlotOptions, ErrorPoint, PlotError, colours, error_time_png, render_error_time,
    write_error_time_png,
};

fn point(label: &str, seconds: f64, max: f64, rms: f64) -> ErrorPoint {
    ErrorPoint {
        label: label.to_owned(),
        seconds,
        max_rel_error: max,
        rms_rel_error: rms,
    }
}

fn ladder() -> Vec<ErrorPoint> {
    vec![
        point("tol 0.1", 0.02, 0.12, 0.03),
        point("tol 0.01", 0.06, 0.013, 0.003),
        point("tol 0.001", 0.2, 0.0015, 0.0002),
    ]
}

fn count(img: &scanlux_plot::Bitmap, rgb: [u8; 3]) -> usize {
    img.rgb.chunks_exact(3).filter(|p| *p == rgb).count()
}

#[test]
fn draws_both_series_and_the_reference_line() {
    let opts = ErrorPlotOptions {
        reference_seconds: Some(1.5),
        ..ErrorPlotOptions::default()
    };
    let img = render_error_time(&ladder(), &opts).unwrap();
    // Max series (first colour) and RMS series (second colour) are drawn.
    assert!(count(&img, colours()[0]) > 200);
    assert!(count(&img, colours()[1]) > 200);
    // The max error falls with time: the max series is higher in the left
    // third (0.02 s) than in the middle third (0.06 s, 0.2 s); the legend
    // sits in the right third.
    let blue = colours()[0];
    let (w, h) = (img.width as i64, img.height as i64);
    let column_top =
        |x0: i64, x1: i64| (0..h).find(|&y| (x0..x1).any(|x| img.pixel(x, y) == Some(blue)));
    let left = column_top(0, w / 3).expect("max series in the left third");
    let right = column_top(w / 3, 2 * w / 3).expect("max series further right");
    assert!(
        left < right,
        "max error should be highest at the shortest time"
    );
    // The reference line's grey is present.
    assert!(count(&img, [90, 90, 90]) > 50);
}

#[test]
fn a_single_run_still_plots() {
    let img = render_error_time(
        &[point("only", 0.5, 0.01, 0.002)],
        &ErrorPlotOptions::default(),
    )
    .unwrap();
    assert!(count(&img, colours()[0]) > 20);
}

#[test]
fn log_axes_refuse_zero_negative_and_non_finite_values() {
    let opts = ErrorPlotOptions::default();
    let cases = [
        (point("exact", 1.0, 0.0, 0.0), "max_rel_error"),
        (point("neg", -1.0, 0.1, 0.1), "seconds"),
        (point("nan", 1.0, 0.1, f64::NAN), "rms_rel_error"),
        (point("inf", f64::INFINITY, 0.1, 0.1), "seconds"),
    ];
    for (bad, field_want) in cases {
        let mut pts = ladder();
        pts.push(bad);
        match render_error_time(&pts, &opts) {
            Err(PlotError::NotPositive { index, field, .. }) => {
                assert_eq!((index, field), (3, field_want));
            }
            other => panic!("expected NotPositive for {field_want}, got {other:?}"),
        }
    }
    let zero_ref = ErrorPlotOptions {
        reference_seconds: Some(0.0),
        ..ErrorPlotOptions::default()
    };
    assert!(matches!(
        render_error_time(&ladder(), &zero_ref),
        Err(PlotError::NotPositive {
            field: "reference_seconds",
            ..
        })
    ));
    assert!(matches!(
        render_error_time(&[], &opts),
        Err(PlotError::NoPoints)
    ));
    let msg = render_error_time(&[point("exact", 1.0, 0.0, 0.0)], &opts)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("exact") && msg.contains("log axis"), "{msg}");
}

#[test]
fn same_input_same_bytes_and_an_atomic_write() {
    let opts = ErrorPlotOptions {
        width: 480,
        height: 320,
        ..ErrorPlotOptions::default()
    };
    let a = error_time_png(&ladder(), &opts).unwrap();
    assert_eq!(a, error_time_png(&ladder(), &opts).unwrap());
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("err.png");
    write_error_time_png(&out, &ladder(), &opts).unwrap();
    assert_eq!(std::fs::read(&out).unwrap(), a);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    let decoded = image::load_from_memory(&a).unwrap();
    assert_eq!((decoded.width(), decoded.height()), (480, 320));
    // A refused input leaves no file.
    let bad = dir.path().join("bad.png");
    assert!(write_error_time_png(&bad, &[point("x", 0.0, 1.0, 1.0)], &opts).is_err());
    assert!(!bad.exists());
}
