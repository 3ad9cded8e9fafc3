//! Integration tests of scanlux-scene: fixtures, photometric files, geometry
//! loaders, the scene file, bad inputs and robustness.

mod generate;

mod bad_inputs;
mod corpus;
mod emissive;
mod fixtures;
mod fuzz;
mod geometry;
mod gltf_ext;
mod hostile;
mod obj_textures;
mod office_asset;
mod photometry_files;
mod report;
mod robustness;
mod room_asset;
mod scene_file;
