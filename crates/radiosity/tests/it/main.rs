//! The radiosity crate end to end: energy balance, closed-form form factors,
//! the independent Monte-Carlo oracle, the uniformly lit box and robustness.
//! One test binary.

mod closed_box;
mod common;
mod form_factors;
mod monte_carlo;
mod robustness;
mod textured;
mod uniform_box;
