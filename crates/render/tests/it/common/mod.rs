//! Shared test fixtures.

pub mod room;
