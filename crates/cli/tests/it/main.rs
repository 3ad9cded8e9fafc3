//! The `scanlux` command line, end to end: one test binary for every
//! command (render, illuminance, info, curve, diff, bench, tiles and
//! assemble), run as a separate process on shipped and generated scenes.

mod cli_bench;
mod cli_curve;
mod cli_diff;
mod cli_render;
mod cli_tiles;
mod hostile;
mod interreflection;
mod room_obj_vs_gltf;
mod shadowed_probes;
