//! The engine library, end to end: exact mode against closed forms, Gouraud
//! against exact, and the golden images. One test binary.

mod bench;
mod common;
mod emissive;
mod exact_closed_forms;
mod golden;
mod gouraud_vs_exact;
mod interreflection;
mod light_skip;
mod textured;
