//! scanlux scenes: the TOML scene file, OBJ and glTF rooms, IES LM-63 and
//! EULUMDAT photometry, validated once at load into one model.
//!
//! # Loading
//! [`Scene::load`] reads a scene file and everything it names and returns
//! [`Loaded<Scene>`]: the scene plus the [`LoadWarning`]s (data, not log
//! lines). Errors are one [`SceneError`] enum; each names the file and line,
//! column or element, and says what to write instead.
//!
//! # Hostile input
//! Every file is read with a size cap for its kind ([`MAX_SCENE_FILE_BYTES`],
//! [`MAX_PHOTOMETRY_FILE_BYTES`], [`MAX_MTL_FILE_BYTES`],
//! [`MAX_GEOMETRY_FILE_BYTES`]); a device such as `/dev/zero` fails after at
//! most the cap ([`SceneError::TooLarge`]). Counts are capped before the
//! work they cause ([`MAX_VERTICES`], [`MAX_FACES`], [`MAX_FACE_VERTICES`],
//! [`MAX_LIGHTS`], [`MAX_PIXELS`]) and coordinates lie within
//! [`MAX_COORDINATE_M`]. OBJ and MTL text is validated line by line before
//! tobj sees it (tobj panics on short MTL colours and reports no lines):
//! errors are [`SceneError::ObjLine`] with file, line and text; tobj, on the
//! design card, still splits objects and materials. Exact duplicate faces
//! are removed with a warning. The crate README has the limits table.
//!
//! # Units and frames
//! Metres, right-handed, y up; cd, cd/m (linear sources), cd/m² (area
//! sources), lux (directional), lm. `[scene] scale` (metres per model unit)
//! applies to the geometry file (and glTF light positions); scene-file light
//! positions are in metres.
//!
//! # Geometry
//! [`Scene::meshes`] hold world-space positions (node transforms and scale
//! applied) and planar convex [`Polygon`]s (counter-clockwise about their
//! Newell normal), each with a [`MaterialId`] into [`Scene::materials`]
//! (diffuse ρ, linear RGB). Faces from files are checked once: non-finite
//! coordinates and out-of-range indices are errors; repeated vertices are
//! removed, zero-area faces dropped, non-planar and non-convex faces split
//! into triangles by ear clipping, faces repeating an earlier one (same
//! vertices, any rotation or winding) removed, each counted in a warning.
//! [`Scene::faces`] iterates the faces in world space with a face id (their
//! position in that order), vertices and material.
//!
//! # glTF
//! Beyond the core: KHR_mesh_quantization, sparse accessors,
//! EXT_mesh_gpu_instancing, KHR_lights_punctual, KHR_texture_transform,
//! KHR_materials_emissive_strength, EXT_meshopt_compression
//! ([`HANDLED_EXTENSIONS`]); a scene other
//! than the default (`[scene] gltf_scene`) and the file's perspective
//! cameras (`[camera] gltf`, or the first when there is no `[camera]`).
//! Emissive materials (glTF emissiveFactor, OBJ Ke) become area sources with `[scene]
//! emissive_luminance` (module `emissive`: luminance L·Y(emissive), the
//! faces leave the geometry); without it they are a warning.
//! EXT_meshopt_compression views are decoded at load with the
//! `meshoptimizer-rs` crate (pure Rust, byte-identical to meshoptimizer
//! 1.3's decoder; module `gltf_meshopt`). Draco compression is refused with
//! the command that writes the file uncompressed ([`refusal`]): there is no
//! maintained Rust Draco decoder. Materials: ρ =
//! baseColor·(1 − metallic), the diffuse lobe of the glTF BRDF; a channel
//! above 1 is an error, ρ ≥ [`HIGH_REFLECTANCE`] a warning; metallic,
//! roughness and emission are kept in [`Scene::material_pbr`]. Base-colour
//! textures ([`texture::Texture`]) hold linear ρ per texel; meshes carry the
//! UV set their material names ([`Mesh::uvs`]); see
//! [`Scene::face_texture`], [`Scene::face_uvs`], [`Scene::face_mean_rho`].
//!
//! # Lights
//! [`Scene::lights`] are [`SceneLight`]s: a `scanlux_photometry::Light` plus
//! colour (images only), name, origin, and for photometric files the header
//! and table flux. Lights of the scene file come first, then glTF
//! KHR_lights_punctual lights (point: isotropic cd; spot: the extension's
//! smooth falloff about the node's −Z, I(θ) = I0·clamp((cos θ − cos θo) /
//! (cos θi − cos θo), 0, 1)²; directional: lux along −Z).
//!
//! # Photometric files
//! [`ies::parse_ies`] and [`ldt::parse_ldt`] (or [`parse_photometric`] with a
//! [`photometric::PhotometricFormat`], which `PhotometricFormat::from_path`
//! reads off a file name) parse into a
//! [`photometric::PhotometricFile`]: absolute candela on the file's own
//! C–γ grid with the symmetry unfolded. A rotationally symmetric type C file
//! becomes a `Tabulated` distribution on its γ grid (no resampling); any
//! other a `CGammaTable` (bilinear in C, γ). The scene's `axis` is γ = 0 and
//! `up` the C0 direction. File C angles run counter-clockwise seen from above
//! a downward luminaire, photometry's from C0 toward `axis × C0`, so a file
//! angle C becomes 360° − C ([`to_distribution`]). The table's flux is
//! compared with the header: EULUMDAT lamp flux × LOR must agree within
//! 3 %; an IES table may not exceed its lamp lumens.
//!
//! # Writing files
//! [`write_atomic`] and [`AtomicFile`] write outputs all or nothing (a
//! temporary beside the destination, renamed into place once complete; a
//! replaced file keeps its permissions, a new one gets 0644 on Unix), for
//! every crate that writes files (render's images and tiles, plot's charts);
//! [`parent_dir`] is the folder a path lies in (`.` for a bare name).
//!
//! # Camera
//! [`Camera`]: eye, look-at, up, vertical fov, image size, validated once
//! and its frame (forward, right, up) derived once; it is the one camera
//! model: the renderer and every test project with it. The pixel mapping of
//! design §2 (pixel (i, j), j = 0 the top row, looks along forward +
//! x·right + y·up with x = (2(i+½)/W − 1)·tan(fov/2)·W/H, y = (1 −
//! 2(j+½)/H)·tan(fov/2)) is written once, in [`Camera::pixel_ray`];
//! [`Camera::clip_from_world`] is the matching OpenGL-style view-projection
//! for the rasterizer, with the clip range of [`Camera::clip_range`] (the
//! one rule, from the bounds of what is drawn). Without a `[camera]` the
//! view frames the geometry's bounds from +z.
//!
//! Hand-written parts and why: the IES and EULUMDAT parsers (the crates found
//! either skip IES records by line counts, which breaks real files, or are
//! AGPL) and the ear-clipping of the few non-convex faces (a dependency for
//! 60 lines is not worth it).

// `!(x > 0.0)` is used on purpose throughout: it rejects NaN together with
// the out-of-range values, which `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod atomic;
mod camera;
mod coplanar;
mod dedup;
mod emissive;
mod error;
mod file;
mod geometry;
mod gltf_accessor;
mod gltf_file;
mod gltf_instancing;
mod gltf_meshopt;
mod gltf_texture;
mod gltf_walk;
pub mod ies;
pub mod ldt;
mod light;
mod light_checks;
mod light_gltf;
mod light_kinds;
mod light_photometric;
mod light_toml;
mod limits;
mod mesh;
mod mtl_check;
mod num;
mod obj;
mod obj_check;
pub mod photometric;
mod render_settings;
mod report;
mod scene;
mod scene_camera;
mod tessellate;
pub mod texture;

pub use atomic::{AtomicFile, parent_dir, write_atomic};
pub use camera::{
    Camera, DEFAULT_FOV_Y_DEG, DEFAULT_HEIGHT, DEFAULT_WIDTH, MAX_IMAGE_SIDE, MIN_UP_SINE,
    NEAR_FRACTION,
};
pub use error::{LoadWarning, Loaded, SceneError, WarningKind};
pub use gltf_file::{HANDLED_EXTENSIONS, refusal};
pub use gltf_texture::MAX_IMAGE_BYTES;
pub use gltf_walk::HIGH_REFLECTANCE;
pub use light::{DEFAULT_AXIS, LightOrigin, PhotometricSummary, SceneLight};
pub use light_photometric::{FLUX_MISMATCH_TOLERANCE, parse_photometric, to_distribution};
pub use limits::{
    LONG_CURVE_VALUES, MAX_COORDINATE_M, MAX_FACE_CORNERS, MAX_FACE_VERTICES, MAX_FACES,
    MAX_GEOMETRY_FILE_BYTES, MAX_LIGHTS, MAX_MTL_FILE_BYTES, MAX_PHOTOMETRY_FILE_BYTES, MAX_PIXELS,
    MAX_SCENE_FILE_BYTES, MAX_VERTICES, read_capped,
};
pub use mesh::{DEFAULT_REFLECTANCE, Face, Material, MaterialId, Mesh, Polygon};
pub use num::Num;
pub use render_settings::{DEFAULT_TOLERANCE, Exposure, RenderSettings, Shading};
pub use report::{
    CameraReport, GeometryReport, LightReport, MaterialReport, PbrReport, SceneReport,
    TextureReport,
};
pub use scanlux_geom::{AREA_TOLERANCE, CONVEXITY_TOLERANCE, PLANARITY_TOLERANCE};
pub use scene::Scene;
