//! Accuracy tests of the photometry kernels against independent oracles
//! (the reference quadrature of `reference.rs`, analytic anchors and
//! physical laws). One test binary, so the oracle is compiled once.

mod anchors;
mod area;
mod distributions;
mod laws;
mod linear;
mod point;
mod reference;
mod stress;
mod support;
