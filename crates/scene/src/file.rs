//! The TOML scene file as plain serde structs (unknown keys are errors), and
//! the mapping of byte spans to line and column.
//!
//! Lights are one flat table with a `kind` key rather than a serde-tagged
//! enum: tagged enums buffer their content and lose the positions that
//! `toml::Spanned` records, and a flat table lets the loader say "`vertices`
//! is not a key of a point light" at the right line.

use std::fmt;
use std::ops::Range;
use std::path::{Component, Path, PathBuf};

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, de::value::MapAccessDeserializer};
use toml::Spanned;

use crate::error::SceneError;
use crate::gltf_file::GltfRef;

/// A 3-vector as written in the file.
pub(crate) type Vec3 = [f64; 3];

/// The whole scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneFile {
    pub(crate) scene: SceneSection,
    pub(crate) camera: Option<CameraSection>,
    pub(crate) render: Option<RenderSection>,
    #[serde(default)]
    pub(crate) light: Vec<Spanned<LightEntry>>,
}

/// `[scene]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneSection {
    pub(crate) geometry: Spanned<String>,
    pub(crate) scale: Option<Spanned<f64>>,
    /// glTF only: the scene to load, by index or name.
    pub(crate) gltf_scene: Option<Spanned<GltfRef>>,
    /// Luminance (cd/m²) per unit of glTF emissive: emissive faces become
    /// area sources (module `emissive`).
    pub(crate) emissive_luminance: Option<Spanned<f64>>,
}

/// `[camera]`; every key optional.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CameraSection {
    pub(crate) eye: Option<Spanned<Vec3>>,
    pub(crate) look_at: Option<Spanned<Vec3>>,
    pub(crate) up: Option<Spanned<Vec3>>,
    pub(crate) fov_y_deg: Option<Spanned<f64>>,
    pub(crate) width: Option<Spanned<u32>>,
    pub(crate) height: Option<Spanned<u32>>,
    /// glTF only: the file's camera to use, by index or name.
    pub(crate) gltf: Option<Spanned<GltfRef>>,
}

/// `[render]`; every key optional.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RenderSection {
    pub(crate) shading: Option<Spanned<String>>,
    pub(crate) tolerance: Option<Spanned<f64>>,
    pub(crate) exposure: Option<Spanned<ExposureEntry>>,
    pub(crate) ambient: Option<Spanned<f64>>,
    pub(crate) interreflection: Option<Spanned<bool>>,
    pub(crate) indirect_tolerance: Option<Spanned<f64>>,
    pub(crate) indirect_interpolation: Option<Spanned<f64>>,
}

/// `exposure = "auto"` or a luminance.
#[derive(Debug)]
pub(crate) enum ExposureEntry {
    Word(String),
    Luminance(f64),
}

impl<'de> Deserialize<'de> for ExposureEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = ExposureEntry;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("\"auto\" or a luminance in cd/m² (a number)")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(ExposureEntry::Word(v.to_owned()))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(ExposureEntry::Luminance(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(ExposureEntry::Luminance(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for GltfRef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = GltfRef;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an index (integer ≥ 0) or a name (string) in the glTF file")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(GltfRef::Name(v.to_owned()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                usize::try_from(v)
                    .map(GltfRef::Index)
                    .map_err(|_| E::custom(format!("{v} is not an index (integer ≥ 0)")))
            }
        }
        d.deserialize_any(V)
    }
}

/// One `[[light]]` table: every key any kind uses; the loader checks that
/// only the keys of the given `kind` are present.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LightEntry {
    pub(crate) kind: Spanned<String>,
    pub(crate) name: Option<Spanned<String>>,
    pub(crate) color: Option<Spanned<Vec3>>,
    // point
    pub(crate) position: Option<Spanned<Vec3>>,
    pub(crate) axis: Option<Spanned<Vec3>>,
    pub(crate) up: Option<Spanned<Vec3>>,
    pub(crate) distribution: Option<Spanned<DistributionEntry>>,
    // point, linear
    pub(crate) intensity: Option<Spanned<f64>>,
    // linear
    pub(crate) from: Option<Spanned<Vec3>>,
    pub(crate) to: Option<Spanned<Vec3>>,
    // area
    pub(crate) vertices: Option<Spanned<Vec<Vec3>>>,
    pub(crate) luminance: Option<Spanned<f64>>,
    // directional
    pub(crate) direction: Option<Spanned<Vec3>>,
    pub(crate) illuminance: Option<Spanned<f64>>,
}

/// `distribution = "nishita"` or one of the inline tables.
#[derive(Debug)]
pub(crate) enum DistributionEntry {
    Word(String),
    Table(DistributionTable),
}

/// The table forms of `distribution`; exactly one form's keys may be given.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DistributionTable {
    pub(crate) cosine_power: Option<f64>,
    pub(crate) step_deg: Option<f64>,
    pub(crate) angles_deg: Option<Vec<f64>>,
    pub(crate) relative: Option<Vec<f64>>,
    pub(crate) ies: Option<String>,
    pub(crate) ldt: Option<String>,
    pub(crate) spot: Option<SpotEntry>,
}

/// `{ spot = { inner_deg = 20, outer_deg = 30 } }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SpotEntry {
    pub(crate) inner_deg: f64,
    pub(crate) outer_deg: f64,
}

impl<'de> Deserialize<'de> for DistributionEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = DistributionEntry;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(
                    "\"nishita\", \"isotropic\", or a table such as { cosine_power = 2.0 }, \
                     { step_deg = 10.0, relative = [...] }, { angles_deg = [...], relative = [...] }, \
                     { ies = \"lamp.ies\" }, { ldt = \"lamp.ldt\" }, { spot = { inner_deg = 20, outer_deg = 30 } }",
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(DistributionEntry::Word(v.to_owned()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                DistributionTable::deserialize(MapAccessDeserializer::new(map))
                    .map(DistributionEntry::Table)
            }
        }
        d.deserialize_any(V)
    }
}

/// The scene file's text and name, to turn spans into positions.
pub(crate) struct Source<'a> {
    pub(crate) path: &'a Path,
    pub(crate) text: &'a str,
}

impl Source<'_> {
    /// 1-based (line, column in characters) of a byte offset.
    pub(crate) fn line_column(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = self.text.get(..offset).unwrap_or(self.text);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        (line, column)
    }

    /// A semantic error at `span`.
    pub(crate) fn invalid(
        &self,
        span: Range<usize>,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) -> SceneError {
        let (line, column) = self.line_column(span.start);
        SceneError::Invalid {
            path: self.path.to_path_buf(),
            line,
            column,
            message: message.into(),
            hint: hint.into(),
        }
    }

    /// Parses the text into the schema, mapping toml's error to a position.
    pub(crate) fn parse(&self) -> Result<SceneFile, SceneError> {
        toml::from_str::<SceneFile>(self.text).map_err(|e| {
            let (line, column) = e.span().map_or((1, 1), |s| self.line_column(s.start));
            SceneError::Syntax {
                path: self.path.to_path_buf(),
                line,
                column,
                message: e.message().trim().to_owned(),
            }
        })
    }

    /// A path written in the file, resolved against the file's folder.
    /// `..` components are folded lexically (no file system access), so
    /// messages show `assets/lamp.ies` rather than `scenes/../assets/lamp.ies`.
    pub(crate) fn resolve(&self, relative: &str) -> PathBuf {
        let joined = self.path.parent().unwrap_or(Path::new("")).join(relative);
        let mut out = PathBuf::new();
        for c in joined.components() {
            match c {
                Component::ParentDir
                    if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
                {
                    out.pop();
                }
                other => out.push(other.as_os_str()),
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn src(text: &str) -> Result<SceneFile, SceneError> {
        Source {
            path: Path::new("s.toml"),
            text,
        }
        .parse()
    }

    #[test]
    fn unknown_key_is_an_error_with_position() {
        let e = src("[scene]\ngeometry = \"a.obj\"\nscael = 2.0\n").unwrap_err();
        let SceneError::Syntax {
            line,
            column,
            message,
            ..
        } = e
        else {
            panic!("{e}")
        };
        assert_eq!((line, column), (3, 1));
        assert!(message.contains("unknown field `scael`"), "{message}");
    }

    #[test]
    fn unknown_key_in_light_and_distribution_is_an_error() {
        let e =
            src("[scene]\ngeometry = \"a.obj\"\n[[light]]\nkind = \"point\"\npositon = [0,0,0]\n")
                .unwrap_err();
        assert!(matches!(e, SceneError::Syntax { line: 5, .. }), "{e}");
        let e = src("[scene]\ngeometry = \"a.obj\"\n[[light]]\nkind = \"point\"\ndistribution = { cosine_pow = 2 }\n")
            .unwrap_err();
        let SceneError::Syntax { line, message, .. } = e else {
            panic!()
        };
        assert_eq!(line, 5);
        assert!(message.contains("cosine_pow"), "{message}");
    }

    #[test]
    fn wrong_type_names_the_line() {
        let e = src("[scene]\ngeometry = \"a.obj\"\n[camera]\nwidth = \"wide\"\n").unwrap_err();
        assert!(matches!(e, SceneError::Syntax { line: 4, .. }), "{e}");
    }

    #[test]
    fn distribution_forms_parse() {
        let f = src(
            "[scene]\ngeometry = \"a.obj\"\n[[light]]\nkind = \"point\"\ndistribution = \"nishita\"\n\
             [[light]]\nkind = \"point\"\ndistribution = { spot = { inner_deg = 20, outer_deg = 30 } }\n",
        )
        .unwrap();
        assert!(
            matches!(f.light[0].get_ref().distribution.as_ref().unwrap().get_ref(), DistributionEntry::Word(w) if w == "nishita")
        );
        let DistributionEntry::Table(t) = f.light[1]
            .get_ref()
            .distribution
            .as_ref()
            .unwrap()
            .get_ref()
        else {
            panic!()
        };
        assert_eq!(t.spot.as_ref().unwrap().outer_deg, 30.0);
    }

    #[test]
    fn line_column_counts_characters() {
        let s = Source {
            path: Path::new("x"),
            text: "ab\nγδx\n",
        };
        assert_eq!(s.line_column(0), (1, 1));
        assert_eq!(s.line_column(3), (2, 1));
        assert_eq!(s.line_column(7), (2, 3));
    }
}
