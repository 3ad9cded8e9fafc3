//! Scene lights: what one light of a loaded scene is ([`SceneLight`]), where
//! it came from and, for photometric files, what the file said.
//!
//! Loading is split by source: `light_toml` builds the scene file's
//! `[[light]]` tables (the kinds and their keys in one table there),
//! `light_gltf` the glTF KHR_lights_punctual lights, and `light_photometric`
//! turns a parsed IES or EULUMDAT grid into an oriented point source.

use std::path::PathBuf;

use serde::Serialize;

use scanlux_geom::DVec3;
use scanlux_photometry::Light;

use crate::photometric::{PhotometricFormat, PhotometricType};

/// Default light axis (θ = 0): straight down.
pub const DEFAULT_AXIS: DVec3 = DVec3::NEG_Y;

/// Where a light was defined.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "source", rename_all = "snake_case")]
pub enum LightOrigin {
    /// The `index`-th (0-based) `[[light]]` of the scene file, at `line`.
    SceneFile {
        /// 0-based position among the `[[light]]` tables.
        index: usize,
        /// 1-based line of the table.
        line: usize,
    },
    /// A KHR_lights_punctual light attached to glTF node `node`.
    Gltf {
        /// The glTF file.
        file: PathBuf,
        /// The node index.
        node: usize,
    },
    /// Face `face` of mesh `mesh` in the geometry file, of an emissive
    /// material turned into an area source by `[scene] emissive_luminance`.
    Emissive {
        /// The geometry file.
        file: PathBuf,
        /// The mesh's name.
        mesh: String,
        /// The face's index among the mesh's faces as loaded (the first of
        /// the source's faces).
        face: usize,
        /// Coplanar neighbours of the same material merged into the
        /// source with it (0: the face alone).
        merged: usize,
    },
}

/// What a photometric file said and what scanlux computed from it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhotometricSummary {
    /// The file (as resolved from the scene file).
    pub file: PathBuf,
    /// IES or EULUMDAT.
    pub format: PhotometricFormat,
    /// Version tag.
    pub version: String,
    /// Type C or B.
    pub photometric_type: PhotometricType,
    /// Number of C planes after unfolding (1 = rotationally symmetric).
    pub c_planes: usize,
    /// Number of γ angles.
    pub gamma_angles: usize,
    /// Lamp lumens in the header (None: IES absolute photometry).
    pub header_lumens: Option<f64>,
    /// Luminaire lumens the header implies (EULUMDAT: × LOR), if any.
    pub header_luminaire_lumens: Option<f64>,
    /// Flux of the file's table as read (file multipliers applied, before the
    /// scene's `intensity` multiplier and the tilt factor), lm.
    pub table_flux_lm: f64,
    /// The scene's `intensity` multiplier.
    pub multiplier: f64,
    /// The TILT=INCLUDE factor applied at the light's tilt, if any.
    pub tilt_factor: Option<f64>,
}

/// One light of the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneLight {
    /// The validated photometric light.
    pub light: Light,
    /// Linear RGB tint for images only (cd, lm, lux ignore it).
    pub color: [f64; 3],
    /// A label: the `name` key, the glTF light/node name, or `light N`.
    pub name: String,
    /// Where it was defined.
    pub origin: LightOrigin,
    /// A short description of the distribution (point lights), e.g.
    /// `nishita`, `cosine_power 2`, `ies (C–γ 24×19)`.
    pub distribution: Option<String>,
    /// For lights from IES or EULUMDAT files: header and table flux.
    pub photometric: Option<PhotometricSummary>,
}

impl SceneLight {
    /// A position to show for the light: the point, the segment's midpoint,
    /// the polygon's centroid; None for directional light.
    pub fn position(&self) -> Option<DVec3> {
        match &self.light {
            Light::Point(p) => Some(p.position()),
            Light::Linear(l) => Some(0.5 * (l.a() + l.b())),
            Light::Area(a) => Some(scanlux_geom::centroid(a.vertices())),
            Light::Directional(_) => None,
        }
    }

    /// `point`, `linear`, `area` or `directional`.
    pub fn kind(&self) -> &'static str {
        match &self.light {
            Light::Point(_) => "point",
            Light::Linear(_) => "linear",
            Light::Area(_) => "area",
            Light::Directional(_) => "directional",
        }
    }
}
