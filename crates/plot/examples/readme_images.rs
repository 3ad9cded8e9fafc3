//! Writes the README's example images into `crates/plot/doc/`:
//! `cargo run -p scanlux-plot --example readme_images`.

use scanlux_photometry::{CGammaTable, Distribution, Nishita, Spot, Tabulated};
use scanlux_plot::{
    Curve, ErrorPlotOptions, ErrorPoint, PolarOptions, curve_from_photometric,
    write_error_time_png, write_polar_png,
};
use scanlux_scene::parse_photometric;
use scanlux_scene::photometric::PhotometricFormat;

/// An IES or LDT file as a curve, loaded the way `scanlux curve` loads it.
fn file_curve(path: &std::path::Path) -> Result<Curve, Box<dyn std::error::Error>> {
    let format = PhotometricFormat::from_path(path).ok_or("not .ies or .ldt")?;
    let file = parse_photometric(format, path, &std::fs::read(path)?)?;
    Ok(curve_from_photometric(path, &file)?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("doc");
    std::fs::create_dir_all(&dir)?;
    let narrow = Tabulated::uniform(5.0, vec![1000.0, 950.0, 500.0, 120.0, 40.0, 10.0, 0.0])?;
    // A non-symmetric table: wider in C90–C270 than in C0–C180.
    let gamma: Vec<f64> = (0..=18).map(|k| f64::from(k) * 5.0).collect();
    // C0–C180: a batwing peaking at γ = 40°; C90–C270: a wide cone.
    let bump = |peak: f64, at: f64, w: f64| -> Vec<f64> {
        gamma
            .iter()
            .map(|g| peak * (-((g - at) / w).powi(2)).exp())
            .collect()
    };
    let asym = CGammaTable::new(
        vec![0.0, 90.0, 180.0, 270.0],
        gamma.clone(),
        vec![
            bump(700.0, 40.0, 15.0),
            bump(450.0, 0.0, 45.0),
            bump(700.0, 40.0, 15.0),
            bump(450.0, 0.0, 45.0),
        ],
    )?;
    let curves = vec![
        Curve::new(
            "Nishita I(1+cos θ)/2, 800 cd",
            Distribution::Nishita(Nishita::new(800.0)?),
        ),
        Curve::new("10° downlight (table)", Distribution::Tabulated(narrow)),
        Curve::new(
            "glTF spot 20°/35°",
            Distribution::Spot(Spot::new(500.0, 20f64.to_radians(), 35f64.to_radians())?),
        ),
        Curve::luminaire("asymmetric C–γ", Distribution::CGamma(asym)),
    ];
    let polar = PolarOptions {
        width: 720,
        height: 480,
        ..PolarOptions::default()
    };
    write_polar_png(&dir.join("polar_example.png"), &curves, &polar)?;

    // The repository's shipped photometric files, as `scanlux curve a.ies b.ldt` draws them.
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/photometry");
    let files = ["downlight.ies", "wallwasher.ies", "batwing.ldt"]
        .iter()
        .map(|f| file_curve(&assets.join(f)))
        .collect::<Result<Vec<_>, _>>()?;
    let polar_files = PolarOptions {
        title: "assets/photometry (cd)".to_owned(),
        ..polar
    };
    write_polar_png(&dir.join("files_example.png"), &files, &polar_files)?;

    let points = [
        ("tol 0.1", 0.021, 0.12, 0.031),
        ("tol 0.03", 0.034, 0.041, 0.0094),
        ("tol 0.01", 0.061, 0.013, 0.0029),
        ("tol 0.003", 0.12, 0.0042, 0.00088),
    ]
    .map(
        |(label, seconds, max_rel_error, rms_rel_error)| ErrorPoint {
            label: label.to_owned(),
            seconds,
            max_rel_error,
            rms_rel_error,
        },
    );
    let opts = ErrorPlotOptions {
        width: 720,
        height: 480,
        title: "Illustrative numbers (not a measurement)".to_owned(),
        reference_seconds: Some(0.9),
    };
    write_error_time_png(&dir.join("error_time_example.png"), &points, &opts)?;
    Ok(())
}
