//! Records 1 and 2 of an IES file, after the tilt data: read as numbers,
//! then checked.

use super::Parser;
use crate::error::SceneError;
use crate::num::Num;
use crate::photometric::PhotometricType;

/// Records 1 and 2 of the file, each number with the 1-based line it came
/// from (a count's line is 0 when the file ended before it).
pub(super) struct Header {
    lamps: f64,
    lamps_line: usize,
    /// Lumens per lamp, −1 for absolute photometry.
    lumens: f64,
    lumens_line: usize,
    pub(super) multiplier: f64,
    multiplier_line: usize,
    /// Number of vertical angles.
    pub(super) nv: usize,
    nv_line: usize,
    /// Number of horizontal angles.
    pub(super) nh: usize,
    nh_line: usize,
    /// Photometric type as written (1 = C, 2 = B, 3 = A).
    ptype: f64,
    ptype_line: usize,
    /// Units type as written (1 = feet, 2 = metres).
    units: f64,
    units_line: usize,
    pub(super) ballast: f64,
    ballast_line: usize,
    /// Ballast-lamp photometric factor (1986/1991) or file-generation type.
    pub(super) old_factor: f64,
    old_factor_line: usize,
}

impl Parser<'_> {
    /// Reads records 1 and 2 (checked afterwards by [`Self::check_header`]).
    pub(super) fn header(&mut self) -> Result<Header, SceneError> {
        // Record 1.
        let (lamps, lamps_line) = self.number("the number of lamps")?;
        let (lumens, lumens_line) = self.number("the lumens per lamp")?;
        let (multiplier, multiplier_line) = self.number("the candela multiplier")?;
        let nv_line = self.tokens.items.get(self.tokens.next).map_or(0, |t| t.1);
        let nv = self.count("the number of vertical angles")?;
        let nh_line = self.tokens.items.get(self.tokens.next).map_or(0, |t| t.1);
        let nh = self.count("the number of horizontal angles")?;
        let (ptype, ptype_line) = self.number("the photometric type")?;
        let (units, units_line) = self.number("the units type")?;
        for what in [
            "the luminous opening width",
            "the luminous opening length",
            "the luminous opening height",
        ] {
            self.number(what)?;
        }
        // Record 2.
        let (ballast, ballast_line) = self.number("the ballast factor")?;
        let (old_factor, old_factor_line) =
            self.number("the ballast-lamp photometric factor / file generation type")?;
        self.number("the input watts")?;
        Ok(Header {
            lamps,
            lamps_line,
            lumens,
            lumens_line,
            multiplier,
            multiplier_line,
            nv,
            nv_line,
            nh,
            nh_line,
            ptype,
            ptype_line,
            units,
            units_line,
            ballast,
            ballast_line,
            old_factor,
            old_factor_line,
        })
    }

    /// Checks the photometric type, polar angle count, units, multiplier and
    /// ballast factors of `h`, in that order; returns the photometric type.
    pub(super) fn check_header(
        &self,
        h: &Header,
        old_factor_applies: bool,
    ) -> Result<PhotometricType, SceneError> {
        let photometric_type = self.photometric_type(h.ptype, h.ptype_line)?;
        // The polar (γ) angles of the table: vertical for type C, horizontal
        // for type B (γ = 90° − H); interpolation needs two of them.
        let (polar_count, polar_what, polar_line) = match photometric_type {
            PhotometricType::C => (h.nv, "vertical", h.nv_line),
            PhotometricType::B => (h.nh, "horizontal", h.nh_line),
        };
        if polar_count < 2 {
            return Err(self.err(
                polar_line,
                format!(
                    "{polar_count} {polar_what} angle: the intensity table needs at least 2 to interpolate between; \
                     give the file's full angle list"
                ),
            ));
        }
        if h.units != 1.0 && h.units != 2.0 {
            return Err(self.err(
                h.units_line,
                format!("units type {} must be 1 (feet) or 2 (metres)", Num(h.units)),
            ));
        }
        if !(h.multiplier > 0.0) {
            return Err(self.err(
                h.multiplier_line,
                format!("candela multiplier {} must be positive", Num(h.multiplier)),
            ));
        }
        if !(h.ballast > 0.0) {
            return Err(self.err(
                h.ballast_line,
                format!("ballast factor {} must be positive", Num(h.ballast)),
            ));
        }
        if old_factor_applies && !(h.old_factor > 0.0) {
            return Err(self.err(
                h.old_factor_line,
                format!(
                    "ballast-lamp photometric factor {} must be positive",
                    Num(h.old_factor)
                ),
            ));
        }
        Ok(photometric_type)
    }

    /// The photometric type written as `ptype` on line `tl` (type A is rejected).
    fn photometric_type(&self, ptype: f64, tl: usize) -> Result<PhotometricType, SceneError> {
        Ok(match ptype {
            1.0 => PhotometricType::C,
            2.0 => PhotometricType::B,
            3.0 => {
                return Err(self.err(
                    tl,
                    "photometric type 3 (type A, automotive) is not supported; use a type C or B file"
                        .into(),
                ));
            }
            v => {
                return Err(self.err(
                    tl,
                    format!("photometric type {} must be 1 (C), 2 (B) or 3 (A)", Num(v)),
                ));
            }
        })
    }

    /// The luminaire's lamp lumens from the header, lm (lamps × lumens per
    /// lamp), or `None` for absolute photometry (lumens −1).
    pub(super) fn header_lumens(&self, h: &Header) -> Result<Option<f64>, SceneError> {
        let (lamps, lumens) = (h.lamps, h.lumens);
        if lumens == -1.0 {
            Ok(None)
        } else if lumens > 0.0 && lamps >= 1.0 {
            Ok(Some(lamps * lumens))
        } else {
            Err(self.err(
                if lumens > 0.0 { h.lamps_line } else { h.lumens_line },
                format!(
                    "{lamps} lamps of {lumens} lm: lamps must be at least 1 and lumens positive (or −1 for absolute photometry)"
                ),
            ))
        }
    }
}
