//! A validating pass over OBJ text before tobj sees it (MTL text:
//! [`crate::mtl_check`]).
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
pub(crate) fn quote(line: &str) -> String {
    let t = line.trim();
    if t.chars().count() > QUOTE_CHARS {
        let cut: String = t.chars().take(QUOTE_CHARS).collect();
        format!("{cut}…")
    } else {
        t.to_owned()
    }
}

pub(crate) fn line_error(path: &Path, line: usize, text: &str, message: String) -> SceneError {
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

/// The OBJ pass's output and counters.
#[derive(Default)]
struct ObjPass {
    /// The normalised text (one line per input line).
    out: String,
    vertices: usize,
    tex_vertices: usize,
    faces: usize,
    short_faces: usize,
    corners: usize,
    /// The current `usemtl` name ("" before any).
    material: String,
    /// See [`CheckedObj::uvless_materials`].
    uvless_materials: HashSet<String>,
}

impl ObjPass {
    /// `v x y z [w | r g b]`: checked, w applied, written as `v x y z`.
    fn vertex(&mut self, words: std::str::SplitWhitespace<'_>, scale: f64) -> Result<(), String> {
        let mut c = Vec::with_capacity(6);
        for w in words {
            c.push(w.parse::<f64>().map_err(|_| {
                format!(
                    "vertex coordinate \"{}\" is not a number; write `v x y z`",
                    quote(w)
                )
            })?);
        }
        let w = match c.len() {
            3 | 6 => 1.0,
            4 => c[3],
            m => {
                return Err(format!(
                    "a vertex has {m} number(s); write `v x y z` (optionally followed by w, or by r g b)"
                ));
            }
        };
        if !(w.is_finite() && w != 0.0) {
            return Err(format!(
                "vertex weight w = {} must be a finite non-zero number; drop it or write 1",
                Num(w)
            ));
        }
        self.vertices += 1;
        let vertices = self.vertices;
        if self.vertices > MAX_VERTICES {
            return Err(format!(
                "vertex {vertices} is more than the {MAX_VERTICES} a geometry file may hold (MAX_VERTICES); simplify the model"
            ));
        }
        let p = [c[0] / w, c[1] / w, c[2] / w];
        for (axis, &x) in ["x", "y", "z"].iter().zip(&p) {
            if !x.is_finite() {
                return Err(format!(
                    "vertex {vertices}: coordinate {axis} = {} is not a finite number; fix the vertex",
                    Num(x)
                ));
            }
            if !((x * scale).abs() <= MAX_COORDINATE_M) {
                return Err(format!(
                    "vertex {vertices}: coordinate {axis} = {} is {} m after scale {}, beyond the ±{} m limit (MAX_COORDINATE_M); fix the vertex or the scale",
                    Num(x),
                    Num(x * scale),
                    Num(scale),
                    Num(MAX_COORDINATE_M)
                ));
            }
        }
        let _ = write!(self.out, "v {:e} {:e} {:e}", p[0], p[1], p[2]);
        Ok(())
    }

    /// `vt u [v [w]]`: checked, written as `vt u v`.
    fn tex_vertex(&mut self, words: std::str::SplitWhitespace<'_>) -> Result<(), String> {
        let mut c = Vec::with_capacity(3);
        for w in words {
            match w.parse::<f64>() {
                Ok(x) if x.is_finite() => c.push(x),
                _ => {
                    return Err(format!(
                        "texture coordinate \"{}\" is not a finite number; write `vt u v`",
                        quote(w)
                    ));
                }
            }
        }
        if c.is_empty() || c.len() > 3 {
            return Err(format!(
                "a texture vertex has {} number(s); write `vt u v` (optionally followed by w)",
                c.len()
            ));
        }
        self.tex_vertices += 1;
        let tex_vertices = self.tex_vertices;
        if self.tex_vertices > MAX_VERTICES {
            return Err(format!(
                "texture vertex {tex_vertices} is more than the {MAX_VERTICES} a geometry file may hold (MAX_VERTICES); simplify the model"
            ));
        }
        let _ = write!(
            self.out,
            "vt {:e} {:e}",
            c[0],
            c.get(1).copied().unwrap_or(0.0)
        );
        Ok(())
    }

    /// `f a[/b[/c]] …`: indices made absolute and range-checked; written as
    /// `f a/b …` when every corner names a texture vertex, else `f a …`.
    fn face(&mut self, words: std::str::SplitWhitespace<'_>) -> Result<(), String> {
        let mut idx = Vec::new();
        let mut uv_idx = Vec::new();
        for t in words {
            if idx.len() == MAX_FACE_VERTICES {
                return Err(format!(
                    "the face has more than {MAX_FACE_VERTICES} vertices (MAX_FACE_VERTICES); split it into smaller faces"
                ));
            }
            let mut parts = t.split('/');
            let first = parts.next().unwrap_or("");
            if let Some(vt) = parts.next().filter(|s| !s.is_empty()) {
                uv_idx.push(self.tex_vertex_index(t, vt)?);
            }
            idx.push(self.vertex_index(t, first)?);
        }
        if idx.len() < 3 {
            self.short_faces += 1;
            return Ok(());
        }
        self.count_face(idx.len())?;
        self.out.push('f');
        if uv_idx.len() == idx.len() {
            for (a, t) in idx.iter().zip(&uv_idx) {
                let _ = write!(self.out, " {a}/{t}");
            }
        } else {
            self.uvless_materials.insert(self.material.clone());
            for a in idx {
                let _ = write!(self.out, " {a}");
            }
        }
        Ok(())
    }

    /// The absolute 1-based index of texture vertex `vt` of face vertex `t`
    /// (negative: counted back from the last defined), checked to be defined.
    fn tex_vertex_index(&self, t: &str, vt: &str) -> Result<i64, String> {
        let tex_vertices = self.tex_vertices;
        let j: i64 = vt.parse().map_err(|_| {
            format!(
                "face vertex \"{}\": texture vertex \"{}\" is not a number; write `f v/vt …`",
                quote(t),
                quote(vt)
            )
        })?;
        match absolute(j, tex_vertices) {
            Some(a) if a >= 1 && a <= tex_vertices as i64 => Ok(a),
            _ => Err(format!(
                "texture vertex index {j} is out of range: {tex_vertices} texture vertices are defined above this line; fix the face"
            )),
        }
    }

    /// The absolute 1-based index of vertex `first`, the first part of face
    /// vertex `t` (negative: counted back from the last defined), checked
    /// to be defined.
    fn vertex_index(&self, t: &str, first: &str) -> Result<i64, String> {
        let vertices = self.vertices;
        let i: i64 = first.parse().map_err(|_| {
            format!(
                "face vertex \"{}\" does not start with a vertex number; write `f 1 2 3` (1-based, or negative to count back)",
                quote(t)
            )
        })?;
        match absolute(i, vertices) {
            Some(a) if a >= 1 && a <= vertices as i64 => Ok(a),
            _ if i == 0 => {
                Err("vertex index 0: OBJ vertex numbers start at 1; fix the face".to_owned())
            }
            _ => Err(format!(
                "vertex index {i} is out of range: {vertices} vertices are defined above this line; fix the face"
            )),
        }
    }

    /// Counts a face of `corners` vertices against [`MAX_FACE_CORNERS`]
    /// and [`MAX_FACES`].
    fn count_face(&mut self, corners: usize) -> Result<(), String> {
        self.faces += 1;
        self.corners += corners;
        let (faces, corners) = (self.faces, self.corners);
        if self.corners > MAX_FACE_CORNERS {
            return Err(format!(
                "the faces up to this line have {corners} corners in all, more than {MAX_FACE_CORNERS} (MAX_FACE_CORNERS); simplify the model"
            ));
        }
        if self.faces > MAX_FACES {
            return Err(format!(
                "face {faces} is more than the {MAX_FACES} a geometry file may hold (MAX_FACES); simplify the model"
            ));
        }
        Ok(())
    }
}

/// OBJ index `index` made absolute among `defined` elements: a negative
/// index counts back from the last (−1 is the last); `None` on overflow.
fn absolute(index: i64, defined: usize) -> Option<i64> {
    if index < 0 {
        (defined as i64).checked_add(index).map(|a| a + 1)
    } else {
        Some(index)
    }
}

/// One statement of an OBJ or MTL text: its 1-based line number, the line
/// (without `\r`), its keyword, the words after it and the rest trimmed.
pub(crate) struct Statement<'a> {
    pub(crate) n: usize,
    pub(crate) line: &'a str,
    pub(crate) keyword: &'a str,
    pub(crate) words: std::str::SplitWhitespace<'a>,
    pub(crate) rest: &'a str,
}

/// The statements of `source`, one per line (blank lines have keyword "").
pub(crate) fn statements(source: &str) -> impl Iterator<Item = Statement<'_>> {
    source.split('\n').enumerate().map(|(k, raw)| {
        let line = raw.trim_end_matches('\r');
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let rest = line.trim_start().get(keyword.len()..).unwrap_or("").trim();
        Statement {
            n: k + 1,
            line,
            keyword,
            words,
            rest,
        }
    })
}

/// Validates and normalises OBJ bytes; `scale` is metres per model unit.
pub(crate) fn check_obj(
    path: &Path,
    bytes: &[u8],
    scale: f64,
    warnings: &mut Vec<LoadWarning>,
) -> Result<CheckedObj, SceneError> {
    let source = String::from_utf8_lossy(bytes);
    let mut pass = ObjPass {
        out: String::with_capacity(source.len().min(bytes.len())),
        ..ObjPass::default()
    };
    let mut mtllibs = Vec::new();
    for Statement {
        n,
        line,
        keyword,
        words,
        rest,
    } in statements(&source)
    {
        let err = |message: String| line_error(path, n, line, message);
        match keyword {
            "v" => pass.vertex(words, scale).map_err(err)?,
            "vt" => pass.tex_vertex(words).map_err(err)?,
            "f" => pass.face(words).map_err(err)?,
            "o" | "g" => pass.out.push_str(&format!("{keyword} {rest}")),
            "usemtl" => {
                if rest.is_empty() {
                    return Err(err(
                        "usemtl needs a material name; write `usemtl NAME` or delete the line"
                            .to_owned(),
                    ));
                }
                pass.material = rest.to_owned();
                pass.out.push_str(&format!("usemtl {rest}"));
            }
            "mtllib" if !rest.is_empty() => {
                mtllibs.push(rest.to_owned());
                pass.out.push_str(&format!("mtllib {rest}"));
            }
            _ => {}
        }
        pass.out.push('\n');
    }
    let short_faces = pass.short_faces;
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
        text: pass.out,
        mtllibs,
        uvless_materials: pass.uvless_materials,
    })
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
}
