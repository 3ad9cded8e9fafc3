//! The kinds of `[[light]]` table and the keys each takes: [`LIGHT_KINDS`],
//! the one table the scene file's lights are checked against, so that a key
//! of another kind is an error at that key's line and column.

use std::ops::Range;

use crate::error::SceneError;
use crate::file::{LightEntry, Source};

/// The kinds of light a `[[light]]` table can be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LightKind {
    /// `kind = "point"`.
    Point,
    /// `kind = "linear"`.
    Linear,
    /// `kind = "area"`.
    Area,
    /// `kind = "directional"`.
    Directional,
}

/// The kind-specific keys of a `[[light]]` table (`kind`, `name` and
/// `color` belong to every kind). Each is a field of [`LightEntry`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LightKey {
    Position,
    Axis,
    Up,
    Distribution,
    Intensity,
    From,
    To,
    Vertices,
    Luminance,
    Direction,
    Illuminance,
}

/// Every light kind: its name in the file and the keys it takes, in the
/// order the hints list them. The loader checks tables against this list
/// only; a new key is a [`LightEntry`] field, a [`LightKey`] (whose
/// [`LightKey::span`] match is exhaustive) and its place here.
const LIGHT_KINDS: [(&str, LightKind, &[LightKey]); 4] = {
    use LightKey::*;
    [
        (
            "point",
            LightKind::Point,
            &[Position, Axis, Up, Distribution, Intensity],
        ),
        ("linear", LightKind::Linear, &[From, To, Intensity]),
        ("area", LightKind::Area, &[Vertices, Luminance]),
        (
            "directional",
            LightKind::Directional,
            &[Direction, Illuminance],
        ),
    ]
};

impl LightKey {
    /// The key as written in the file.
    fn name(self) -> &'static str {
        match self {
            LightKey::Position => "position",
            LightKey::Axis => "axis",
            LightKey::Up => "up",
            LightKey::Distribution => "distribution",
            LightKey::Intensity => "intensity",
            LightKey::From => "from",
            LightKey::To => "to",
            LightKey::Vertices => "vertices",
            LightKey::Luminance => "luminance",
            LightKey::Direction => "direction",
            LightKey::Illuminance => "illuminance",
        }
    }

    /// Where the key is written in `e`, if it is.
    fn span(self, e: &LightEntry) -> Option<Range<usize>> {
        match self {
            LightKey::Position => e.position.as_ref().map(|s| s.span()),
            LightKey::Axis => e.axis.as_ref().map(|s| s.span()),
            LightKey::Up => e.up.as_ref().map(|s| s.span()),
            LightKey::Distribution => e.distribution.as_ref().map(|s| s.span()),
            LightKey::Intensity => e.intensity.as_ref().map(|s| s.span()),
            LightKey::From => e.from.as_ref().map(|s| s.span()),
            LightKey::To => e.to.as_ref().map(|s| s.span()),
            LightKey::Vertices => e.vertices.as_ref().map(|s| s.span()),
            LightKey::Luminance => e.luminance.as_ref().map(|s| s.span()),
            LightKey::Direction => e.direction.as_ref().map(|s| s.span()),
            LightKey::Illuminance => e.illuminance.as_ref().map(|s| s.span()),
        }
    }
}

/// Every kind-specific key once, in the order of [`LIGHT_KINDS`] (the order
/// in which a table's stray keys are looked for: the first one is reported).
fn all_keys() -> impl Iterator<Item = LightKey> {
    LIGHT_KINDS
        .iter()
        .enumerate()
        .flat_map(|(i, (_, _, keys))| {
            keys.iter().copied().filter(move |k| {
                !LIGHT_KINDS[..i]
                    .iter()
                    .any(|(_, _, earlier)| earlier.contains(k))
            })
        })
}

/// `write kind = "point", "linear", "area" or "directional"`.
fn kind_hint() -> String {
    let names: Vec<String> = LIGHT_KINDS
        .iter()
        .map(|(name, ..)| format!("\"{name}\""))
        .collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => {
            format!("write kind = {} or {last}", rest.join(", "))
        }
        _ => format!("write kind = {}", names.join("")),
    }
}

/// The entry's kind, checked against [`LIGHT_KINDS`] together with its keys.
pub(crate) fn checked_kind(src: &Source<'_>, e: &LightEntry) -> Result<LightKind, SceneError> {
    let name = e.kind.get_ref().as_str();
    let Some(&(_, kind, allowed)) = LIGHT_KINDS.iter().find(|(n, ..)| *n == name) else {
        return Err(src.invalid(
            e.kind.span(),
            format!("light kind \"{name}\" is unknown"),
            kind_hint(),
        ));
    };
    for key in all_keys() {
        if let Some(s) = key.span(e)
            && !allowed.contains(&key)
        {
            let names: Vec<&str> = allowed.iter().map(|k| k.name()).collect();
            return Err(src.invalid(
                s,
                format!("`{}` is not a key of a {name} light", key.name()),
                format!(
                    "a {name} light takes {} (plus name, color)",
                    names.join(", ")
                ),
            ));
        }
    }
    Ok(kind)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_is_checked_once_in_the_table_order() {
        let names: Vec<&str> = all_keys().map(LightKey::name).collect();
        assert_eq!(
            names,
            [
                "position",
                "axis",
                "up",
                "distribution",
                "intensity",
                "from",
                "to",
                "vertices",
                "luminance",
                "direction",
                "illuminance"
            ]
        );
    }

    #[test]
    fn the_kind_hint_lists_the_table_kinds() {
        assert_eq!(
            kind_hint(),
            "write kind = \"point\", \"linear\", \"area\" or \"directional\""
        );
    }
}
