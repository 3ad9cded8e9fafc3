//! Photometric files (IES LM-63, EULUMDAT) as point sources: the parsed grid
//! becomes a photometry distribution, oriented by the light's `axis` and
//! `up`, with the file's flux checked against its header.
//!
//! Orientation (pinned by tests with an asymmetric file): the scene's `axis`
//! is γ = 0, `up` is the C0 direction (its part perpendicular to the axis).
//! File C angles run counter-clockwise seen from *above* a downward
//! luminaire, i.e. from C0 toward `axis × C0`'s opposite; photometry's C runs
//! from C0 toward `axis × C0`, so a file's C becomes 360° − C. Without `up`,
//! C0 is world +x (or +z when the axis is along x).

use std::path::Path;

use scanlux_geom::DVec3;
use scanlux_photometry::{CGammaTable, Distribution, PointSource, Tabulated};

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::ies::parse_ies;
use crate::ldt::parse_ldt;
use crate::light::PhotometricSummary;
use crate::photometric::{PhotometricFile, PhotometricFormat, PhotometricType};

/// Relative disagreement between a photometric file's table flux and the
/// luminaire lumens its header implies (EULUMDAT: lamp flux × LOR) above
/// which a warning is given. Manufacturers integrate the same table with
/// zonal sums that differ from the exact piecewise-linear integral by well
/// under 1 % on 5° grids; 3 % flags wrong units or multipliers, not quadrature.
pub const FLUX_MISMATCH_TOLERANCE: f64 = 0.03;

/// Reads and parses an IES or EULUMDAT file.
pub(crate) fn read_photometric(
    path: &Path,
    format: PhotometricFormat,
) -> Result<PhotometricFile, SceneError> {
    let bytes = std::fs::read(path).map_err(|source| SceneError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_photometric(format, path, &bytes)
}

/// Parses the bytes of a photometric file of the given format
/// ([`parse_ies`] or [`parse_ldt`]); errors name the file and line.
pub fn parse_photometric(
    format: PhotometricFormat,
    path: &Path,
    bytes: &[u8],
) -> Result<PhotometricFile, SceneError> {
    match format {
        PhotometricFormat::Ies => parse_ies(path, bytes),
        PhotometricFormat::Eulumdat => parse_ldt(path, bytes),
    }
}

/// Default C0 direction when a non-symmetric file gets no `up`.
fn default_c0(axis: DVec3) -> DVec3 {
    let a = axis.normalize_or_zero();
    if a.cross(DVec3::X).length() > 0.1 {
        DVec3::X
    } else {
        DVec3::Z
    }
}

/// Converts a parsed file into a point source oriented by `axis` and `up`.
pub(crate) fn photometric_point(
    path: &Path,
    file: &PhotometricFile,
    position: DVec3,
    axis: DVec3,
    up: Option<DVec3>,
    multiplier: f64,
    warnings: &mut Vec<LoadWarning>,
) -> Result<(PointSource, PhotometricSummary), scanlux_photometry::PhotometryError> {
    let tilt_factor = file.tilt.as_ref().map(|t| {
        let tilt_deg = scanlux_geom::angle_between(axis, DVec3::NEG_Y).to_degrees();
        t.factor(tilt_deg)
    });
    let scale = multiplier * tilt_factor.unwrap_or(1.0);
    let as_read = to_distribution(file, 1.0)?;
    let dist = to_distribution(file, scale)?;
    let loc = path.display().to_string();
    for n in &file.notes {
        warnings.push(LoadWarning::new(
            WarningKind::PhotometricFieldIgnored,
            loc.clone(),
            n.clone(),
        ));
    }
    let table_flux = as_read.flux();
    check_flux(&loc, file, table_flux, warnings);
    let (polar, c0) = match file.photometric_type {
        PhotometricType::C => (axis, up.unwrap_or_else(|| default_c0(axis))),
        PhotometricType::B => {
            let u = up.unwrap_or(if axis.normalize_or_zero().cross(DVec3::Y).length() > 0.1 {
                DVec3::Y
            } else {
                DVec3::Z
            });
            (axis.cross(u), axis)
        }
    };
    let c0_hint = if file.is_symmetric() && file.photometric_type == PhotometricType::C {
        None
    } else {
        Some(c0)
    };
    let point = PointSource::new(position, polar, c0_hint, dist)?;
    Ok((
        point,
        PhotometricSummary {
            file: path.to_path_buf(),
            format: file.format,
            version: file.version.clone(),
            photometric_type: file.photometric_type,
            c_planes: file.c_deg.len(),
            gamma_angles: file.gamma_deg.len(),
            header_lumens: file.header_lumens,
            header_luminaire_lumens: file.header_luminaire_lumens,
            table_flux_lm: table_flux,
            multiplier,
            tilt_factor,
        },
    ))
}

/// The file's grid as a photometry distribution, candela × `scale`.
/// Symmetric type C files become a `Tabulated` on their own γ grid; all
/// others a `CGammaTable` (type C with C mirrored to photometry's handedness).
pub fn to_distribution(
    file: &PhotometricFile,
    scale: f64,
) -> Result<Distribution, scanlux_photometry::PhotometryError> {
    let scaled = |row: &Vec<f64>| row.iter().map(|v| v * scale).collect::<Vec<f64>>();
    if file.is_symmetric() && file.photometric_type == PhotometricType::C {
        return Tabulated::from_angles(file.gamma_deg.clone(), scaled(&file.candela[0]))
            .map(Distribution::Tabulated);
    }
    let mut planes: Vec<(f64, Vec<f64>)> = file
        .c_deg
        .iter()
        .zip(&file.candela)
        .map(|(&c, row)| {
            let c = match file.photometric_type {
                PhotometricType::C => (360.0 - c).rem_euclid(360.0),
                PhotometricType::B => c,
            };
            (c, scaled(row))
        })
        .collect();
    planes.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (c, rows): (Vec<f64>, Vec<Vec<f64>>) = planes.into_iter().unzip();
    CGammaTable::new(c, file.gamma_deg.clone(), rows).map(Distribution::CGamma)
}

fn check_flux(loc: &str, file: &PhotometricFile, table_flux: f64, warnings: &mut Vec<LoadWarning>) {
    if let Some(expected) = file.header_luminaire_lumens {
        if expected > 0.0 && ((table_flux - expected) / expected).abs() > FLUX_MISMATCH_TOLERANCE {
            warnings.push(LoadWarning::new(
                WarningKind::FluxMismatch,
                loc.to_owned(),
                format!(
                    "the table's flux is {table_flux:.1} lm but the header implies {expected:.1} lm (lamp flux × LOR); check the file's units and multipliers"
                ),
            ));
        }
    } else if let Some(lamp) = file.header_lumens
        && table_flux > lamp * (1.0 + FLUX_MISMATCH_TOLERANCE)
    {
        warnings.push(LoadWarning::new(
            WarningKind::FluxMismatch,
            loc.to_owned(),
            format!(
                "the table's flux {table_flux:.1} lm exceeds the lamps' {lamp:.1} lm; check the candela multiplier"
            ),
        ));
    }
}
