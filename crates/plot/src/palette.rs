//! Curve colours: the Okabe–Ito colour-blind-safe set (yellow left out,
//! it is unreadable on white), cycled.

use plotters::style::RGBColor;

const COLOURS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
];

/// The colour of curve (or series) `i`.
pub(crate) fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

/// The colours as RGB bytes, in order (for tests and callers that match
/// pixels to curves).
pub fn colours() -> Vec<[u8; 3]> {
    COLOURS.iter().map(|c| [c.0, c.1, c.2]).collect()
}
