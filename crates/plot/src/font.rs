//! The one font every chart uses, bundled so no system font library is
//! needed: DejaVu Sans from the `dejavu` crate, registered with plotters'
//! `ab_glyph` text backend under the family name [`FAMILY`].

use std::sync::OnceLock;

use plotters::style::FontStyle;

use crate::error::PlotError;

/// Font family name used by every text element (plotters' default family,
/// so legend and axis labels find the font too).
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers DejaVu Sans once per process.
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw {
            message: "the bundled DejaVu Sans font did not load".to_owned(),
        })
    }
}
