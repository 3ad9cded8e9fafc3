//! scanlux: the frame pipeline, probes, tone mapping and outputs behind the
//! `scanlux` command-line tool.
//!
//! Units are those of design §2: metres, cd, lux, cd/m²; y up; linear light
//! throughout, with exposure and the sRGB transfer applied once, on output
//! ([`tonemap`]).
//!
//! # The frame
//! [`pipeline::render`] runs design §4: in `exact` mode the rasteriser
//! ([`scanlux_raster`]) finds the face seen through each pixel centre, the
//! point is the pixel ray's intersection with the face's plane, and the
//! illuminance there is evaluated in closed form; in `gouraud` mode exact
//! values at the vertices of an adaptive, crack-free subdivision
//! ([`subdivide`]) are interpolated by the rasteriser, except on triangles a
//! shadow boundary may cross (the visibility plans' region test), which are
//! shaded exactly per pixel. Surfaces are
//! two-sided Lambertian: the normal is turned toward the camera and
//! L = ρ·(E + ambient)/π per RGB channel ([`shading`]). Area sources are drawn
//! at their own luminance. Shadows are exact ([`shadows`], on the
//! visibility crate): every surface occludes, sources do not.
//! The camera is the scene's [`scanlux_scene::Camera`], the one camera model:
//! its pixel rays, clip transform and clip range are written there once.
//!
//! # Modules
//! - [`frame::Frame`]: per-pixel linear luminance (cd/m², RGB), illuminance
//!   (lux) and what the pixel shows.
//! - [`tonemap`]: `auto` or fixed exposure, the sRGB transfer.
//! - [`output`]: PNG, EXR and PFM writers that never leave partial files.
//! - [`falsecolor`]: illuminance maps with a legend and isolux lines.
//! - [`probes`]: probe CSVs and work-plane grids.
//! - [`diff`]: RMSE, PSNR, max difference, pixels over a threshold, FLIP.
//! - [`report`]: Gouraud-against-exact error on pixels away from silhouettes.
//! - `scaling` (crate-private): faces split into 4^k coplanar pieces, for the polygon-count
//!   sweep of `scanlux bench --scaling`.
//! - [`surface_texture`]: a face's base-colour texture and its plane → UV
//!   map; images multiply ρ(uv) per pixel sample, interreflection gives
//!   each radiosity element the texture's mean ρ over it.
//! - [`light_skip`]: provably safe light selection: the lights a point can
//!   leave out within a stated budget, and the bound of what they add.
//! - [`kink`]: the surfaces where a light's illuminance has a slope jump,
//!   indexed by angle for the subdivision's straddle test.
//! - [`interreflection`]: the radiosity solve of the scene's surfaces
//!   (`scanlux-radiosity`) as the pipeline's indirect light.
//! - [`limits`]: image sizes, memory budgets and file-size caps, checked
//!   before work starts.
//! - [`settings`]: shading mode, exposure and the settings of a render.
//! - [`window`]: the pixels a render covers, and tile bands.
//! - [`tile`]: tile files (part of a frame, f64, with scene and settings
//!   hashes) for render farms; [`assemble`] joins them into the whole frame.
//! - [`progress`]: where the pipeline reports progress ([`progress::Quiet`]
//!   reports nothing).
//! - [`bench`](mod@bench): the measuring behind `scanlux bench`: timed renders, the
//!   Gouraud tolerance ladder, the scaling sweeps.
//!
//! Determinism: all parallel work (rayon) is collected in a fixed order and
//! every sum runs in a fixed order, so outputs are the same bytes for any
//! thread count.

use std::path::{Path, PathBuf};

pub mod assemble;
pub mod bench;
pub mod diff;
mod error;
pub mod falsecolor;
pub mod frame;
pub mod input;
pub mod interreflection;
pub mod kink;
pub mod light_skip;
pub mod limits;
pub mod output;
pub mod pipeline;
pub mod probes;
pub mod progress;
mod raster_pass;
pub mod report;
mod scaling;
pub mod settings;
pub mod shading;
pub mod shadows;
pub mod subdivide;
pub mod surface_texture;
pub mod tile;
pub mod tonemap;
pub mod window;

pub use error::RenderError;
use input::SceneInput;

/// Loads and validates a scene file (`scanlux-scene`) and prepares it for
/// rendering.
pub fn load_scene(path: &Path) -> Result<SceneInput, RenderError> {
    let loaded = scanlux_scene::Scene::load(path)?;
    Ok(SceneInput::from_scene(&loaded))
}

/// [`load_scene`], also giving the files whose bytes identify the scene for
/// [`tile::scene_sha256`]: the scene file and its geometry file (what these
/// refer to enters the hash through the loaded scene).
pub fn load_scene_and_files(path: &Path) -> Result<(SceneInput, Vec<PathBuf>), RenderError> {
    let loaded = scanlux_scene::Scene::load(path)?;
    let files = vec![
        loaded.value.path.clone(),
        loaded.value.geometry_path.clone(),
    ];
    Ok((SceneInput::from_scene(&loaded), files))
}

/// The scene's surfaces as occluders (face id = surface index).
pub fn occluders(scene: &SceneInput) -> scanlux_visibility::Occluders {
    scanlux_visibility::Occluders::new(scene.surfaces.iter().map(|s| s.vertices.clone()).collect())
}
