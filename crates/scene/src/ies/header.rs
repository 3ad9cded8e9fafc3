//! Records 1 and 2 of an IES file, after the tilt data: read as numbers,
//! then checked.

use super::{Located, Parser};
use crate::error::SceneError;
use crate::num::Num;
use crate::photometric::PhotometricType;

/// Records 1 and 2 of the file, each number with the 1-based line it came
/// from.
pub(super) struct Header {
    lamps: Located<f64>,
    /// Lumens per lamp, −1 for absolute photometry.
    lumens: Located<f64>,
    pub(super) multiplier: Located<f64>,
    /// Number of vertical angles.
    pub(super) nv: Located<usize>,
    /// Number of horizontal angles.
    pub(super) nh: Located<usize>,
    /// Photometric type as written (1 = C, 2 = B, 3 = A).
    ptype: Located<f64>,
    /// Units type as written (1 = feet, 2 = metres).
    units: Located<f64>,
    pub(super) ballast: Located<f64>,
    /// Ballast-lamp photometric factor (1986/1991) or file-generation type.
    pub(super) old_factor: Located<f64>,
}

impl Parser<'_> {
    /// Reads records 1 and 2 (checked afterwards by [`Self::check_header`]).
    pub(super) fn header(&mut self) -> Result<Header, SceneError> {
        // Record 1.
        let lamps = self.number("the number of lamps")?;
        let lumens = self.number("the lumens per lamp")?;
        let multiplier = self.number("the candela multiplier")?;
        let nv = self.count("the number of vertical angles")?;
        let nh = self.count("the number of horizontal angles")?;
        let ptype = self.number("the photometric type")?;
        let units = self.number("the units type")?;
        for what in [
            "the luminous opening width",
            "the luminous opening length",
            "the luminous opening height",
        ] {
            self.number(what)?;
        }
        // Record 2.
        let ballast = self.number("the ballast factor")?;
        let old_factor =
            self.number("the ballast-lamp photometric factor / file generation type")?;
        self.number("the input watts")?;
        Ok(Header {
            lamps,
            lumens,
            multiplier,
            nv,
            nh,
            ptype,
            units,
            ballast,
            old_factor,
        })
    }

    /// Checks the photometric type, polar angle count, units, multiplier and
    /// ballast factors of `h`, in that order; returns the photometric type.
    pub(super) fn check_header(
        &self,
        h: &Header,
        old_factor_applies: bool,
    ) -> Result<PhotometricType, SceneError> {
        let photometric_type = self.photometric_type(h.ptype)?;
        // The polar (γ) angles of the table: vertical for type C, horizontal
        // for type B (γ = 90° − H); interpolation needs two of them.
        let (polar, polar_what) = match photometric_type {
            PhotometricType::C => (h.nv, "vertical"),
            PhotometricType::B => (h.nh, "horizontal"),
        };
        if polar.value < 2 {
            return Err(self.err(
                polar.line,
                format!(
                    "{} {polar_what} angle: the intensity table needs at least 2 to interpolate between; \
                     give the file's full angle list",
                    polar.value
                ),
            ));
        }
        let units = h.units.value;
        if units != 1.0 && units != 2.0 {
            return Err(self.err(
                h.units.line,
                format!("units type {} must be 1 (feet) or 2 (metres)", Num(units)),
            ));
        }
        self.positive(h.multiplier, "candela multiplier")?;
        self.positive(h.ballast, "ballast factor")?;
        if old_factor_applies {
            self.positive(h.old_factor, "ballast-lamp photometric factor")?;
        }
        Ok(photometric_type)
    }

    /// Refuses a header factor `v` that is not positive (`what` names it).
    fn positive(&self, v: Located<f64>, what: &str) -> Result<(), SceneError> {
        if !(v.value > 0.0) {
            return Err(self.err(v.line, format!("{what} {} must be positive", Num(v.value))));
        }
        Ok(())
    }

    /// The photometric type as written (type A is rejected).
    fn photometric_type(&self, ptype: Located<f64>) -> Result<PhotometricType, SceneError> {
        Ok(match ptype.value {
            1.0 => PhotometricType::C,
            2.0 => PhotometricType::B,
            3.0 => {
                return Err(self.err(
                    ptype.line,
                    "photometric type 3 (type A, automotive) is not supported; use a type C or B file"
                        .into(),
                ));
            }
            v => {
                return Err(self.err(
                    ptype.line,
                    format!("photometric type {} must be 1 (C), 2 (B) or 3 (A)", Num(v)),
                ));
            }
        })
    }

    /// The luminaire's lamp lumens from the header, lm (lamps × lumens per
    /// lamp), or `None` for absolute photometry (lumens −1).
    pub(super) fn header_lumens(&self, h: &Header) -> Result<Option<f64>, SceneError> {
        let (lamps, lumens) = (h.lamps.value, h.lumens.value);
        if lumens == -1.0 {
            Ok(None)
        } else if lumens > 0.0 && lamps >= 1.0 {
            Ok(Some(lamps * lumens))
        } else {
            Err(self.err(
                if lumens > 0.0 {
                    h.lamps.line
                } else {
                    h.lumens.line
                },
                format!(
                    "{lamps} lamps of {lumens} lm: lamps must be at least 1 and lumens positive (or −1 for absolute photometry)"
                ),
            ))
        }
    }
}
