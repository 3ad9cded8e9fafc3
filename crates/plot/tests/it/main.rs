//! Charts from pixels: polar curves against their formulas and the files'
//! numbers, the error-against-time chart, and curves from scene lights and
//! photometric files. One test binary.

mod error_time;
mod polar;
mod source;
