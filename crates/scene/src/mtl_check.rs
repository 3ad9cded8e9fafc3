//! A validating pass over MTL text before tobj sees it.
//!
//! `newmtl NAME` and `Kd` are kept (`Kd r` means grey r, as the MTL
//! specification says; `Kd r g b`); a `Kd` of two numbers, more than three,
//! non-numbers, non-finite values or the `spectral`/`xyz` forms is an error
//! naming the line (tobj panicked on colours with fewer than three numbers).
//! `map_Kd [-o u [v [w]]] [-s u [v [w]]] [-clamp on|off] FILE` is read into
//! a [`DiffuseMap`] per material (options that change colours are refused
//! with the line: scanlux would draw the texture wrongly without them).
//! `Ke r g b` (emission, for `[scene] emissive_luminance`; negative
//! channels read as 0) is kept too. Malformed `Ka`, `Ks`, `Ke` and `Tf`
//! lines are harmless (scanlux reads only Kd and Ke), so they are dropped
//! with one warning per file; everything else becomes a blank line.

use std::path::Path;

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::num::Num;
use crate::obj_check::{line_error, quote, statements};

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

/// What the pass over an MTL text has produced so far.
#[derive(Default)]
struct MtlPass {
    /// The text for tobj.
    out: String,
    /// Lines of the malformed `Ka`, `Ks`, `Ke` and `Tf` statements dropped.
    ignored: Vec<usize>,
    /// The `map_Kd` statements read.
    maps: Vec<DiffuseMap>,
    /// The material being read (the last `newmtl` name).
    material: Option<String>,
    /// The first line whose `map_Kd` options were read past.
    ignored_options: Option<usize>,
}

impl MtlPass {
    /// `newmtl NAME`: starts material `rest`.
    fn newmtl(&mut self, rest: &str) -> Result<(), String> {
        if rest.is_empty() {
            return Err("newmtl needs a material name; write `newmtl NAME`".to_owned());
        }
        self.material = Some(rest.to_owned());
        self.out.push_str(&format!("newmtl {rest}"));
        Ok(())
    }

    /// `Kd r g b` (or `Kd r`): the diffuse colour, written out as three
    /// numbers.
    fn kd(&mut self, words: std::str::SplitWhitespace<'_>) -> Result<(), String> {
        let [r, g, b] = colour(words).map_err(|m| {
            format!("Kd: {m}; write `Kd r g b` (three numbers in [0, 1], or one for grey)")
        })?;
        self.out.push_str(&format!("Kd {r:e} {g:e} {b:e}"));
        Ok(())
    }

    /// `Ke r g b` on line `n`: emission, read for `[scene]
    /// emissive_luminance` (negative values emit nothing); a malformed one
    /// is dropped.
    fn ke(&mut self, words: std::str::SplitWhitespace<'_>, n: usize) {
        match colour(words) {
            Ok([r, g, b]) => {
                let [r, g, b] = [r, g, b].map(|c| c.max(0.0));
                self.out.push_str(&format!("Ke {r:e} {g:e} {b:e}"));
            }
            Err(_) => self.ignored.push(n),
        }
    }

    /// `map_Kd` with the words `rest` on line `n`: the current material's
    /// [`DiffuseMap`].
    fn map_kd(&mut self, rest: &str, n: usize) -> Result<(), String> {
        let Some(m) = &self.material else {
            return Err("map_Kd before any newmtl; put it inside a material".to_owned());
        };
        let mut skipped = false;
        let (offset, scale, clamp, file) = diffuse_map(rest, &mut skipped).map_err(|message| {
            format!("map_Kd: {message}; write `map_Kd [-s u v] [-o u v] [-clamp on] FILE`")
        })?;
        if skipped {
            self.ignored_options.get_or_insert(n);
        }
        self.maps.push(DiffuseMap {
            material: m.clone(),
            file,
            offset,
            scale,
            clamp,
            line: n,
        });
        Ok(())
    }

    /// The warnings of the pass over `path`: `map_Kd` options read past,
    /// malformed colour lines dropped (one each, naming the first line).
    fn warnings(&self, path: &Path, warnings: &mut Vec<LoadWarning>) {
        if let Some(first) = self.ignored_options {
            warnings.push(LoadWarning::new(
                WarningKind::MalformedLineIgnored,
                format!("{}:{first}", path.display()),
                "map_Kd options -blendu/-blendv/-cc/-texres/-boost/-imfchan/-bm ignored (they do not change the colour scanlux uses)".to_owned(),
            ));
        }
        if let Some(first) = self.ignored.first() {
            warnings.push(LoadWarning::new(
                WarningKind::MalformedLineIgnored,
                format!("{}:{first}", path.display()),
                format!(
                    "{} malformed Ka/Ks/Ke/Tf line(s) ignored (scanlux reads only Kd and Ke; write three numbers `Ke r g b`), first at line {first}",
                    self.ignored.len()
                ),
            ));
        }
    }
}

/// Validates and normalises MTL bytes (see the module docs); returns the
/// text for tobj and the `map_Kd` statements.
pub(crate) fn check_mtl(
    path: &Path,
    bytes: &[u8],
    warnings: &mut Vec<LoadWarning>,
) -> Result<(String, Vec<DiffuseMap>), SceneError> {
    let source = String::from_utf8_lossy(bytes);
    let mut pass = MtlPass {
        out: String::with_capacity(source.len().min(bytes.len())),
        ..MtlPass::default()
    };
    for s in statements(&source) {
        let err = |message: String| line_error(path, s.n, s.line, message);
        match s.keyword {
            "newmtl" => pass.newmtl(s.rest).map_err(err)?,
            "Kd" => pass.kd(s.words).map_err(err)?,
            "Ke" => pass.ke(s.words, s.n),
            "Ka" | "Ks" | "Tf" if colour(s.words.clone()).is_err() => pass.ignored.push(s.n),
            "map_Kd" => pass.map_kd(s.rest, s.n).map_err(err)?,
            _ => {}
        }
        pass.out.push('\n');
    }
    pass.warnings(path, warnings);
    Ok((pass.out, pass.maps))
}

#[cfg(test)]
mod tests {
    use super::*;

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
