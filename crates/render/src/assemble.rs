//! Putting tiles ([`crate::tile`]) back together into the whole frame.
//!
//! [`assemble`] checks that the tiles make exactly one image: the same
//! scanlux version, scene hash and settings hash (so the same image size and
//! exposure); for `--tile I/N` tiles the same `N`, each band once and each
//! holding the rows of its band; and, for any mix of tiles, every pixel in
//! exactly one tile. The frame it returns holds the tiles' f64 values as
//! rendered, so exposure (`auto` is decided here, over the whole frame, as
//! the whole render decides it) and the outputs are those of the whole
//! render, byte for byte.

use std::path::PathBuf;

use crate::error::RenderError;
use crate::frame::Frame;
use crate::tile::{Tile, TileSettings};
use crate::window::{PixelBounds, TileIndex};

/// The whole frame put back together.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembled {
    /// The frame, as the whole render would have produced it.
    pub frame: Frame,
    /// The settings every tile shares (exposure among them).
    pub settings: TileSettings,
    /// The scene's surface count (for the false-colour map).
    pub surfaces: u32,
}

/// Checks and joins `tiles` (each with the file it came from, for messages).
pub fn assemble(tiles: &[(PathBuf, Tile)]) -> Result<Assembled, RenderError> {
    let err = |m: String| Err(RenderError::Tiles(m));
    let Some((first_path, first)) = tiles.first() else {
        return err("no tiles given".into());
    };
    let a = &first.header;
    let name = |p: &PathBuf| p.display().to_string();
    for (path, t) in &tiles[1..] {
        let b = &t.header;
        if b.settings.scanlux != a.settings.scanlux {
            return err(format!(
                "{} was rendered by scanlux {}, {} by scanlux {}: render every tile with the same build",
                name(path),
                b.settings.scanlux,
                name(first_path),
                a.settings.scanlux
            ));
        }
        if b.scene_sha256 != a.scene_sha256 {
            return err(format!(
                "{} is from another scene (hash {}…) than {} (hash {}…): render every tile from the same scene files",
                name(path),
                &b.scene_sha256[..b.scene_sha256.len().min(12)],
                name(first_path),
                &a.scene_sha256[..a.scene_sha256.len().min(12)]
            ));
        }
        if b.settings_sha256 != a.settings_sha256 || b.settings != a.settings {
            let what = b
                .settings
                .first_difference(&a.settings)
                .unwrap_or_else(|| "the settings hash".into());
            return err(format!(
                "{} was rendered with other settings than {} ({what}): render every tile with the same options",
                name(path),
                name(first_path)
            ));
        }
        if b.surfaces != a.surfaces {
            return err(format!(
                "{} holds a scene of {} surfaces, {} one of {}",
                name(path),
                b.surfaces,
                name(first_path),
                a.surfaces
            ));
        }
    }
    let (width, height) = (a.settings.width, a.settings.height);
    check_bands(tiles, width, height)?;
    check_coverage(tiles, width, height)?;
    let mut frame = Frame::new(width, height);
    for (_, t) in tiles {
        let b = t.header.bounds;
        let tw = b.width() as usize;
        for (r, y) in (b.y0..b.y1).enumerate() {
            let dst = y as usize * width as usize + b.x0 as usize;
            let src = r * tw;
            frame.luminance[dst..dst + tw].copy_from_slice(&t.frame.luminance[src..src + tw]);
            frame.illuminance[dst..dst + tw].copy_from_slice(&t.frame.illuminance[src..src + tw]);
            frame.face[dst..dst + tw].copy_from_slice(&t.frame.face[src..src + tw]);
        }
    }
    Ok(Assembled {
        frame,
        settings: a.settings.clone(),
        surfaces: a.surfaces,
    })
}

/// For `--tile I/N` tiles: one `N`, each band at most once and holding its
/// band's rows, none missing.
fn check_bands(tiles: &[(PathBuf, Tile)], width: u32, height: u32) -> Result<(), RenderError> {
    let banded: Vec<(&PathBuf, TileIndex, PixelBounds)> = tiles
        .iter()
        .filter_map(|(p, t)| t.header.tile.map(|i| (p, i, t.header.bounds)))
        .collect();
    let Some(&(p0, i0, _)) = banded.first() else {
        return Ok(());
    };
    let n = i0.count;
    let mut holder: Vec<Option<&PathBuf>> = vec![None; n as usize];
    for &(p, i, b) in &banded {
        if i.count != n {
            return Err(RenderError::Tiles(format!(
                "{} is tile {i} but {} is tile {i0}: render every tile with the same --tile N",
                p.display(),
                p0.display()
            )));
        }
        let band = PixelBounds::band(i, width, height);
        if b != band {
            return Err(RenderError::Tiles(format!(
                "{} says it is tile {i} but holds pixels {b}, not the band's {band}",
                p.display()
            )));
        }
        if let Some(other) = holder[i.index as usize] {
            return Err(RenderError::Tiles(format!(
                "tiles {} and {} both hold {i}",
                other.display(),
                p.display()
            )));
        }
        holder[i.index as usize] = Some(p);
    }
    let missing: Vec<String> = (0..n)
        .filter(|&k| holder[k as usize].is_none())
        .map(|k| format!("{k}/{n}"))
        .collect();
    match missing.len() {
        0 => Ok(()),
        1 => Err(RenderError::Tiles(format!("tile {} missing", missing[0]))),
        _ => Err(RenderError::Tiles(format!(
            "tiles {} missing",
            missing.join(", ")
        ))),
    }
}

/// Every pixel in exactly one tile (what [`check_bands`] implies for band
/// tiles, checked directly for `--pixel-bounds` tiles and mixes).
fn check_coverage(tiles: &[(PathBuf, Tile)], width: u32, height: u32) -> Result<(), RenderError> {
    let mut owner: Vec<Option<usize>> = vec![None; width as usize * height as usize];
    for (k, (p, t)) in tiles.iter().enumerate() {
        let b = t.header.bounds;
        for y in b.y0..b.y1 {
            for x in b.x0..b.x1 {
                let o = &mut owner[y as usize * width as usize + x as usize];
                if let Some(other) = *o {
                    return Err(RenderError::Tiles(format!(
                        "tiles {} and {} both hold pixel ({x}, {y})",
                        tiles[other].0.display(),
                        p.display()
                    )));
                }
                *o = Some(k);
            }
        }
    }
    let uncovered = owner.iter().filter(|o| o.is_none()).count();
    if let Some(k) = owner.iter().position(Option::is_none) {
        let (x, y) = (k % width as usize, k / width as usize);
        return Err(RenderError::Tiles(format!(
            "{uncovered} pixels are in no tile, the first at ({x}, {y}): a tile is missing"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::Shading;
    use crate::tile::TileCamera;

    fn settings(tolerance: f64) -> TileSettings {
        TileSettings {
            scanlux: "test".into(),
            shading: Shading::Gouraud,
            tolerance,
            ambient: 0.0,
            samples: 1,
            exposure: Some(10.0),
            width: 4,
            height: 5,
            no_shadows: false,
            light_skip: true,
            interreflection: None,
            indirect_interpolation: 0.0,
            camera: TileCamera {
                eye: [0.0; 3],
                forward: [0.0, 0.0, -1.0],
                right: [1.0, 0.0, 0.0],
                up: [0.0, 1.0, 0.0],
                tan_half_fov: 1.0,
            },
        }
    }

    /// The whole test frame: pixel k has luminance k and face k % 3.
    fn whole() -> Frame {
        let mut f = Frame::new(4, 5);
        for k in 0..20 {
            f.luminance[k] = [k as f64 + 0.25, 2.0 * k as f64, 1.0 / (k as f64 + 1.0)];
            f.illuminance[k] = 3.0 * k as f64;
            f.face[k] = (k % 3 != 0).then_some(k as u32 % 3);
        }
        f
    }

    fn cut(b: PixelBounds, tile: Option<TileIndex>, s: TileSettings, scene: &str) -> Tile {
        let w = whole();
        let mut f = Frame::new(b.width(), b.height());
        let mut k = 0;
        for y in b.y0..b.y1 {
            for x in b.x0..b.x1 {
                let src = (y * 4 + x) as usize;
                f.luminance[k] = w.luminance[src];
                f.illuminance[k] = w.illuminance[src];
                f.face[k] = w.face[src];
                k += 1;
            }
        }
        Tile::new(b, tile, 2, scene.into(), s, f)
    }

    fn band(i: u32, n: u32) -> (PathBuf, Tile) {
        let t = TileIndex { index: i, count: n };
        (
            PathBuf::from(format!("t{i}.tile")),
            cut(PixelBounds::band(t, 4, 5), Some(t), settings(0.01), "s"),
        )
    }

    fn message(tiles: &[(PathBuf, Tile)]) -> String {
        assemble(tiles).unwrap_err().to_string()
    }

    #[test]
    fn bands_in_any_order_give_back_the_whole_frame() {
        for n in 1..=5 {
            let mut tiles: Vec<_> = (0..n).map(|i| band(i, n)).collect();
            tiles.reverse();
            let a = assemble(&tiles).unwrap();
            assert_eq!(a.frame, whole(), "n = {n}");
            assert_eq!(a.surfaces, 2);
            assert_eq!(a.settings.exposure, Some(10.0));
        }
    }

    #[test]
    fn pixel_bounds_tiles_assemble_and_gaps_or_overlaps_are_named() {
        let b = |x0, x1, y0, y1| PixelBounds { x0, x1, y0, y1 };
        let t = |name: &str, bounds| (PathBuf::from(name), cut(bounds, None, settings(0.01), "s"));
        let tiles = vec![
            t("a", b(0, 3, 0, 5)),
            t("b", b(3, 4, 0, 2)),
            t("c", b(3, 4, 2, 5)),
        ];
        assert_eq!(assemble(&tiles).unwrap().frame, whole());
        assert_eq!(
            message(&tiles[..2]),
            "3 pixels are in no tile, the first at (3, 2): a tile is missing"
        );
        let overlap = vec![tiles[0].clone(), t("d", b(2, 4, 0, 5))];
        assert_eq!(message(&overlap), "tiles a and d both hold pixel (2, 0)");
    }

    #[test]
    fn missing_doubled_and_foreign_tiles_are_named() {
        let all: Vec<_> = (0..5).map(|i| band(i, 5)).collect();
        let mut v = all.clone();
        v.remove(3);
        assert_eq!(message(&v), "tile 3/5 missing");
        v.remove(0);
        assert_eq!(message(&v), "tiles 0/5, 3/5 missing");
        let mut v = all.clone();
        v.push((PathBuf::from("again.tile"), all[2].1.clone()));
        assert_eq!(message(&v), "tiles t2.tile and again.tile both hold 2/5");
        let mut v = all.clone();
        v[4].1.header.scene_sha256 = "0123456789abcdef".into();
        let e = message(&v);
        assert!(
            e.starts_with("t4.tile is from another scene (hash 0123456789ab…)"),
            "{e}"
        );
        let mut v = all.clone();
        let other = TileIndex { index: 1, count: 5 };
        v[1] = (
            PathBuf::from("other.tile"),
            cut(
                PixelBounds::band(other, 4, 5),
                Some(other),
                settings(0.05),
                "s",
            ),
        );
        let e = message(&v);
        assert!(
            e.contains(
                "other.tile was rendered with other settings than t0.tile (tolerance 0.05 vs 0.01)"
            ),
            "{e}"
        );
        let mut v = all.clone();
        v[1] = band(1, 4);
        assert!(message(&v).contains("is tile 1/4 but t0.tile is tile 0/5"));
        let mut v = all;
        v[1].1.header.bounds = PixelBounds::band(TileIndex { index: 2, count: 5 }, 4, 5);
        assert!(message(&v).contains("says it is tile 1/5 but holds pixels"));
        assert_eq!(message(&[]), "no tiles given");
    }
}
