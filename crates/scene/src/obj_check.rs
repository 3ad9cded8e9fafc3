//! A validating pass over OBJ and MTL text before tobj sees it.
//!
//! tobj parses well-formed files correctly but panics on some malformed
//! ones (an MTL colour with fewer than three numbers, relative texture or
//! normal indices before the start) and reports errors without a line. This
//! pass reads every statement scanlux uses, refuses bad ones with the file,
//! line and offending text, enforces the coordinate and count limits, and
//! hands tobj a normalised text with one output line per input line:
//! - `v x y z [w | r g b]` → `v x' y' z'` (w applied), finite and within
//!   [`MAX_COORDINATE_M`] after `scale`;
//! - `vt u [v [w]]` → `vt u v` (v = 0 when absent), finite;
//! - `f a/b/c …` → `f a/b …` when every corner names a texture vertex, else
//!   `f a …`: absolute 1-based indices, each referring to a vertex (and
//!   texture vertex) defined above the line; normal references are dropped
//!   (scanlux uses none), faces of 1 or 2 vertices (points, lines) are
//!   dropped and counted; materials with a face lacking texture vertices
//!   are recorded (tobj makes up UVs for it, so no texture is applied there);
//! - `o`, `g`, `usemtl`, `mtllib` are kept; every other statement (`vn`,
//!   `s`, `l`, `p`, comments, unknown words) becomes a blank line.
//!
//! MTL: `newmtl NAME` and `Kd` are kept (`Kd r` means grey r, as the MTL
//! specification says; `Kd r g b`); a `Kd` of two numbers, more than three,
//! non-numbers, non-finite values or the `spectral`/`xyz` forms is an error.
//! `map_Kd [-o u [v [w]]] [-s u [v [w]]] [-clamp on|off] FILE` is read into
//! a [`DiffuseMap`] per material (other options are refused with the line:
//! scanlux would draw the texture wrongly without them).
//! Malformed `Ka`, `Ks`, `Ke` and `Tf` lines are harmless (scanlux reads
//! only Kd), so they are dropped with one warning per file; everything else
//! becomes a blank line.

use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::Path;

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::limits::{
    MAX_COORDINATE_M, MAX_FACE_CORNERS, MAX_FACE_VERTICES, MAX_FACES, MAX_VERTICES,
};
use crate::num::Num;

/// Characters of an offending line quoted in a message.
const QUOTE_CHARS: usize = 80;

/// The offending text of a line for a message, cut at [`QUOTE_CHARS`].
fn quote(line: &str) -> String {
    let t = line.trim();
    if t.chars().count() > QUOTE_CHARS {
        let cut: String = t.chars().take(QUOTE_CHARS).collect();
        format!("{cut}…")
    } else {
        t.to_owned()
    }
}

fn line_error(path: &Path, line: usize, text: &str, message: String) -> SceneError {
    SceneError::ObjLine {
        path: path.to_path_buf(),
        line,
        text: quote(text),
        message,
    }
}

/// Normalised OBJ text and what the pass found.
#[derive(Debug)]
pub(crate) struct CheckedObj {
    /// One line per input line (see the module docs).
    pub(crate) text: String,
    /// `mtllib` names in order, as tobj will ask for them.
    pub(crate) mtllibs: Vec<String>,
    /// Materials (`usemtl` names; "" before any) with a face that names no
    /// texture vertex: tobj makes up UVs for such faces, so a texture on
    /// these materials is not applied.
    pub(crate) uvless_materials: HashSet<String>,
}

/// Validates and normalises OBJ bytes; `scale` is metres per model unit.
pub(crate) fn check_obj(
    path: &Path,
    bytes: &[u8],
    scale: f64,
    warnings: &mut Vec<LoadWarning>,
) -> Result<CheckedObj, SceneError> {
    let source = String::from_utf8_lossy(bytes);
    let mut out = String::with_capacity(source.len().min(bytes.len()));
    let mut mtllibs = Vec::new();
    let (mut vertices, mut faces, mut short_faces, mut corners) = (0usize, 0usize, 0usize, 0usize);
    let mut tex_vertices = 0usize;
    let mut material = String::new();
    let mut uvless_materials = HashSet::new();
    for (k, raw) in source.split('\n').enumerate() {
        let n = k + 1;
        let line = raw.trim_end_matches('\r');
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let rest = line.trim_start().get(keyword.len()..).unwrap_or("").trim();
        let err = |message: String| line_error(path, n, line, message);
        match keyword {
            "v" => {
                let mut c = Vec::with_capacity(6);
                for w in words {
                    c.push(w.parse::<f64>().map_err(|_| {
                        err(format!(
                            "vertex coordinate \"{}\" is not a number; write `v x y z`",
                            quote(w)
                        ))
                    })?);
                }
                let w = match c.len() {
                    3 | 6 => 1.0,
                    4 => c[3],
                    m => {
                        return Err(err(format!(
                            "a vertex has {m} number(s); write `v x y z` (optionally followed by w, or by r g b)"
                        )));
                    }
                };
                if !(w.is_finite() && w != 0.0) {
                    return Err(err(format!(
                        "vertex weight w = {} must be a finite non-zero number; drop it or write 1",
                        Num(w)
                    )));
                }
                vertices += 1;
                if vertices > MAX_VERTICES {
                    return Err(err(format!(
                        "vertex {vertices} is more than the {MAX_VERTICES} a geometry file may hold (MAX_VERTICES); simplify the model"
                    )));
                }
                let p = [c[0] / w, c[1] / w, c[2] / w];
                for (axis, &x) in ["x", "y", "z"].iter().zip(&p) {
                    if !x.is_finite() {
                        return Err(err(format!(
                            "vertex {vertices}: coordinate {axis} = {} is not a finite number; fix the vertex",
                            Num(x)
                        )));
                    }
                    if !((x * scale).abs() <= MAX_COORDINATE_M) {
                        return Err(err(format!(
                            "vertex {vertices}: coordinate {axis} = {} is {} m after scale {}, beyond the ±{} m limit (MAX_COORDINATE_M); fix the vertex or the scale",
                            Num(x),
                            Num(x * scale),
                            Num(scale),
                            Num(MAX_COORDINATE_M)
                        )));
                    }
                }
                let _ = write!(out, "v {:e} {:e} {:e}", p[0], p[1], p[2]);
            }
            "vt" => {
                let mut c = Vec::with_capacity(3);
                for w in words {
                    match w.parse::<f64>() {
                        Ok(x) if x.is_finite() => c.push(x),
                        _ => {
                            return Err(err(format!(
                                "texture coordinate \"{}\" is not a finite number; write `vt u v`",
                                quote(w)
                            )));
                        }
                    }
                }
                if c.is_empty() || c.len() > 3 {
                    return Err(err(format!(
                        "a texture vertex has {} number(s); write `vt u v` (optionally followed by w)",
                        c.len()
                    )));
                }
                tex_vertices += 1;
                if tex_vertices > MAX_VERTICES {
                    return Err(err(format!(
                        "texture vertex {tex_vertices} is more than the {MAX_VERTICES} a geometry file may hold (MAX_VERTICES); simplify the model"
                    )));
                }
                let _ = write!(out, "vt {:e} {:e}", c[0], c.get(1).copied().unwrap_or(0.0));
            }
            "f" => {
                let mut idx = Vec::new();
                let mut uv_idx = Vec::new();
                for t in words {
                    if idx.len() == MAX_FACE_VERTICES {
                        return Err(err(format!(
                            "the face has more than {MAX_FACE_VERTICES} vertices (MAX_FACE_VERTICES); split it into smaller faces"
                        )));
                    }
                    let mut parts = t.split('/');
                    let first = parts.next().unwrap_or("");
                    if let Some(vt) = parts.next().filter(|s| !s.is_empty()) {
                        let j: i64 = vt.parse().map_err(|_| {
                            err(format!(
                                "face vertex \"{}\": texture vertex \"{}\" is not a number; write `f v/vt …`",
                                quote(t),
                                quote(vt)
                            ))
                        })?;
                        let a = if j < 0 {
                            (tex_vertices as i64).checked_add(j).map(|a| a + 1)
                        } else {
                            Some(j)
                        };
                        match a {
                            Some(a) if a >= 1 && a <= tex_vertices as i64 => uv_idx.push(a),
                            _ => {
                                return Err(err(format!(
                                    "texture vertex index {j} is out of range: {tex_vertices} texture vertices are defined above this line; fix the face"
                                )));
                            }
                        }
                    }
                    let i: i64 = first.parse().map_err(|_| {
                        err(format!(
                            "face vertex \"{}\" does not start with a vertex number; write `f 1 2 3` (1-based, or negative to count back)",
                            quote(t)
                        ))
                    })?;
                    let absolute = if i < 0 {
                        (vertices as i64).checked_add(i).map(|a| a + 1)
                    } else {
                        Some(i)
                    };
                    match absolute {
                        Some(a) if a >= 1 && a <= vertices as i64 => idx.push(a),
                        _ if i == 0 => {
                            return Err(err(
                                "vertex index 0: OBJ vertex numbers start at 1; fix the face"
                                    .to_owned(),
                            ));
                        }
                        _ => {
                            return Err(err(format!(
                                "vertex index {i} is out of range: {vertices} vertices are defined above this line; fix the face"
                            )));
                        }
                    }
                }
                if idx.len() < 3 {
                    short_faces += 1;
                } else {
                    faces += 1;
                    corners += idx.len();
                    if corners > MAX_FACE_CORNERS {
                        return Err(err(format!(
                            "the faces up to this line have {corners} corners in all, more than {MAX_FACE_CORNERS} (MAX_FACE_CORNERS); simplify the model"
                        )));
                    }
                    if faces > MAX_FACES {
                        return Err(err(format!(
                            "face {faces} is more than the {MAX_FACES} a geometry file may hold (MAX_FACES); simplify the model"
                        )));
                    }
                    out.push('f');
                    if uv_idx.len() == idx.len() {
                        for (a, t) in idx.iter().zip(&uv_idx) {
                            let _ = write!(out, " {a}/{t}");
                        }
                    } else {
                        uvless_materials.insert(material.clone());
                        for a in idx {
                            let _ = write!(out, " {a}");
                        }
                    }
                }
            }
            "o" | "g" => out.push_str(&format!("{keyword} {rest}")),
            "usemtl" => {
                if rest.is_empty() {
                    return Err(err(
                        "usemtl needs a material name; write `usemtl NAME` or delete the line"
                            .to_owned(),
                    ));
                }
                material = rest.to_owned();
                out.push_str(&format!("usemtl {rest}"));
            }
            "mtllib" if !rest.is_empty() => {
                mtllibs.push(rest.to_owned());
                out.push_str(&format!("mtllib {rest}"));
            }
            _ => {}
        }
        out.push('\n');
    }
    if short_faces > 0 {
        warnings.push(LoadWarning::new(
            WarningKind::DegenerateFacesDropped,
            path.display().to_string(),
            format!(
                "{short_faces} face line(s) with fewer than 3 vertices (points or lines) ignored"
            ),
        ));
    }
    Ok(CheckedObj {
        text: out,
        mtllibs,
        uvless_materials,
    })
}

/// The numbers of a colour statement (`Kd`, `Ka`…): `Ok` with r, g, b for
/// one or three finite numbers, `Err` with what is wrong otherwise.
fn colour(words: std::str::SplitWhitespace<'_>) -> Result<[f64; 3], String> {
    let words: Vec<&str> = words.collect();
    if matches!(words.first(), Some(&"spectral" | &"xyz")) {
        return Err(format!(
            "the `{}` form is not read; scanlux reads RGB colours",
            words[0]
        ));
    }
    let mut v = Vec::with_capacity(3);
    for w in &words {
        match w.parse::<f64>() {
            Ok(x) if x.is_finite() => v.push(x),
            Ok(x) => return Err(format!("{} is not a finite number", Num(x))),
            Err(_) => return Err(format!("\"{}\" is not a number", quote(w))),
        }
    }
    match v[..] {
        [r] => Ok([r; 3]),
        [r, g, b] => Ok([r, g, b]),
        _ => Err(format!("{} number(s) given", v.len())),
    }
}

/// A material's `map_Kd` statement, as read.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DiffuseMap {
    /// The material (`newmtl` name) it belongs to.
    pub(crate) material: String,
    /// The image file, relative to the MTL file's folder.
    pub(crate) file: String,
    /// `-o u v`: added to the texture coordinates after `-s`.
    pub(crate) offset: [f64; 2],
    /// `-s u v`: multiplies the texture coordinates.
    pub(crate) scale: [f64; 2],
    /// `-clamp on`: coordinates outside [0, 1] take the edge texels.
    pub(crate) clamp: bool,
    /// The statement's line in the MTL file.
    pub(crate) line: usize,
}

/// `map_Kd` options that do not change which texel a point shows or its
/// colour, with their argument counts: read past, with one warning per file.
const IGNORED_MAP_OPTIONS: [(&str, usize); 7] = [
    ("-blendu", 1),
    ("-blendv", 1),
    ("-cc", 1),
    ("-texres", 1),
    ("-boost", 1),
    ("-imfchan", 1),
    ("-bm", 1),
];

/// Parses the words after `map_Kd` (see the module docs); `ignored` is set
/// when an option of [`IGNORED_MAP_OPTIONS`] was read past.
fn diffuse_map(
    rest: &str,
    ignored: &mut bool,
) -> Result<([f64; 2], [f64; 2], bool, String), String> {
    let (mut offset, mut scale, mut clamp) = ([0.0; 2], [1.0; 2], false);
    let words: Vec<&str> = rest.split_whitespace().collect();
    let mut k = 0;
    while let Some(&w) = words.get(k).filter(|w| w.starts_with('-')) {
        k += 1;
        match w {
            "-o" | "-s" => {
                let mut v = Vec::new();
                while let Some(x) = words.get(k).and_then(|s| s.parse::<f64>().ok()) {
                    if v.len() == 3 {
                        break;
                    }
                    if !x.is_finite() {
                        return Err(format!("{w} takes finite numbers"));
                    }
                    v.push(x);
                    k += 1;
                }
                if v.is_empty() {
                    return Err(format!("{w} needs one to three numbers (u [v [w]])"));
                }
                let uv = [
                    v[0],
                    v.get(1)
                        .copied()
                        .unwrap_or(if w == "-s" { 1.0 } else { 0.0 }),
                ];
                if w == "-o" {
                    offset = uv;
                } else {
                    scale = uv;
                }
            }
            "-clamp" => {
                clamp = match words.get(k).copied() {
                    Some("on") => true,
                    Some("off") => false,
                    _ => return Err("-clamp takes on or off".to_owned()),
                };
                k += 1;
            }
            _ => match IGNORED_MAP_OPTIONS.iter().find(|(o, _)| *o == w) {
                Some(&(_, n)) => {
                    *ignored = true;
                    k += n;
                }
                None => {
                    return Err(format!(
                        "option {} is not supported (it would change the texture's colours); remove it",
                        quote(w)
                    ));
                }
            },
        }
    }
    let file = words.get(k..).unwrap_or(&[]).join(" ");
    if file.is_empty() {
        return Err("no image file is named".to_owned());
    }
    Ok((offset, scale, clamp, file))
}

/// Validates and normalises MTL bytes (see the module docs); returns the
/// text for tobj and the `map_Kd` statements.
pub(crate) fn check_mtl(
    path: &Path,
    bytes: &[u8],
    warnings: &mut Vec<LoadWarning>,
) -> Result<(String, Vec<DiffuseMap>), SceneError> {
    let source = String::from_utf8_lossy(bytes);
    let mut out = String::with_capacity(source.len().min(bytes.len()));
    let mut ignored: Vec<usize> = Vec::new();
    let mut maps = Vec::new();
    let mut material: Option<String> = None;
    let mut ignored_options: Option<usize> = None;
    for (k, raw) in source.split('\n').enumerate() {
        let n = k + 1;
        let line = raw.trim_end_matches('\r');
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let rest = line.trim_start().get(keyword.len()..).unwrap_or("").trim();
        match keyword {
            "newmtl" => {
                if rest.is_empty() {
                    return Err(line_error(
                        path,
                        n,
                        line,
                        "newmtl needs a material name; write `newmtl NAME`".to_owned(),
                    ));
                }
                material = Some(rest.to_owned());
                out.push_str(&format!("newmtl {rest}"));
            }
            "Kd" => {
                let [r, g, b] = colour(words).map_err(|m| {
                    line_error(
                        path,
                        n,
                        line,
                        format!(
                            "Kd: {m}; write `Kd r g b` (three numbers in [0, 1], or one for grey)"
                        ),
                    )
                })?;
                out.push_str(&format!("Kd {r:e} {g:e} {b:e}"));
            }
            "Ka" | "Ks" | "Ke" | "Tf" if colour(words.clone()).is_err() => ignored.push(n),
            "map_Kd" => {
                let Some(m) = &material else {
                    return Err(line_error(
                        path,
                        n,
                        line,
                        "map_Kd before any newmtl; put it inside a material".to_owned(),
                    ));
                };
                let mut skipped = false;
                let (offset, scale, clamp, file) =
                    diffuse_map(rest, &mut skipped).map_err(|message| {
                        line_error(
                            path,
                            n,
                            line,
                            format!("map_Kd: {message}; write `map_Kd [-s u v] [-o u v] [-clamp on] FILE`"),
                        )
                    })?;
                if skipped {
                    ignored_options.get_or_insert(n);
                }
                maps.push(DiffuseMap {
                    material: m.clone(),
                    file,
                    offset,
                    scale,
                    clamp,
                    line: n,
                });
            }
            _ => {}
        }
        out.push('\n');
    }
    if let Some(first) = ignored_options {
        warnings.push(LoadWarning::new(
            WarningKind::MalformedLineIgnored,
            format!("{}:{first}", path.display()),
            "map_Kd options -blendu/-blendv/-cc/-texres/-boost/-imfchan/-bm ignored (they do not change the colour scanlux uses)".to_owned(),
        ));
    }
    if let Some(first) = ignored.first() {
        warnings.push(LoadWarning::new(
            WarningKind::MalformedLineIgnored,
            format!("{}:{first}", path.display()),
            format!(
                "{} malformed Ka/Ks/Ke/Tf line(s) ignored (scanlux reads only Kd; write three numbers `Ka r g b`), first at line {first}",
                ignored.len()
            ),
        ));
    }
    Ok((out, maps))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obj(text: &str) -> Result<CheckedObj, SceneError> {
        check_obj(Path::new("m.obj"), text.as_bytes(), 1.0, &mut Vec::new())
    }

    #[test]
    fn faces_become_absolute_positions_and_unused_lines_blank() {
        let c = obj("# c\nv 0 0 0\nv 1 0 0 2\nvt 0 0\nv 0 1 0 1 0 0\nf 1/1 -2//1 3/1/1\nl 1 2\n")
            .unwrap();
        let lines: Vec<&str> = c.text.split('\n').collect();
        assert_eq!(lines[0], "");
        assert_eq!(lines[2], "v 5e-1 0e0 0e0");
        assert_eq!(lines[5], "f 1 2 3");
        assert_eq!(lines[6], "");
    }

    #[test]
    fn bad_lines_name_the_line_and_text() {
        for (text, line, part) in [
            ("v 0 0\n", 1, "2 number(s)"),
            ("v 0 0 0\nv 1e300 0 0\n", 2, "MAX_COORDINATE_M"),
            ("v 0 0 0\nv nan 0 0\n", 2, "not a finite number"),
            ("v 0 0 0\nf 1 1 x\n", 2, "\"x\""),
            ("v 0 0 0\nf 1 0 1\n", 2, "start at 1"),
            ("v 0 0 0\nf 1 -5 1\n", 2, "out of range"),
            ("v 0 0 0 0\n", 1, "weight"),
            ("usemtl\n", 1, "usemtl needs"),
        ] {
            let e = obj(text).unwrap_err();
            let SceneError::ObjLine { line: l, .. } = e else {
                panic!("{e}")
            };
            assert_eq!(l, line, "{e}");
            let s = e.to_string();
            assert!(
                s.contains(part) && s.contains(&format!("m.obj:{line}")),
                "{s}"
            );
        }
    }

    #[test]
    fn mtl_colours_one_or_three_numbers() {
        let mut w = Vec::new();
        let t = check_mtl(
            Path::new("m.mtl"),
            b"newmtl a\nKd 0.5\nKa 0.1 0.2\nKs 1\nnewmtl b\nKd 0.1 0.2 0.3\n",
            &mut w,
        )
        .unwrap()
        .0;
        assert!(t.contains("Kd 5e-1 5e-1 5e-1"), "{t}");
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].to_string().contains("m.mtl:3"), "{}", w[0]);
        for bad in [
            "Kd 0.5 0.5",
            "Kd",
            "Kd a b c",
            "Kd nan 1 1",
            "Kd spectral x.rfl",
        ] {
            let e = check_mtl(
                Path::new("m.mtl"),
                format!("newmtl a\n{bad}\n").as_bytes(),
                &mut w,
            )
            .unwrap_err();
            assert!(matches!(e, SceneError::ObjLine { line: 2, .. }), "{e}");
            assert!(e.to_string().contains("Kd r g b"), "{e}");
        }
    }
}
