//! Writing images: 8-bit sRGB PNG, linear EXR and PFM.
//!
//! Every writer goes through [`stage`] (or [`write_atomic`], stage and
//! commit), the render-error face of `scanlux_scene::AtomicFile`: the bytes
//! go to a temporary file in the destination's directory, which is renamed
//! over the destination only once it is complete, so an error never leaves a
//! partial or truncated file behind (the temporary is removed when dropped).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use scanlux_scene::AtomicFile;

use crate::error::RenderError;
use crate::frame::Frame;

/// Image file formats scanlux writes and reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    /// 8-bit sRGB PNG.
    Png,
    /// OpenEXR, 32-bit float linear channels.
    Exr,
    /// Portable float map (linear RGB, little-endian).
    Pfm,
}

impl ImageFormat {
    /// The format named by a path's extension (case-insensitive).
    pub fn from_path(path: &Path) -> Result<Self, RenderError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(ImageFormat::Png),
            Some("exr") => Ok(ImageFormat::Exr),
            Some("pfm") => Ok(ImageFormat::Pfm),
            _ => Err(RenderError::UnknownImageFormat {
                path: path.to_path_buf(),
            }),
        }
    }
}

/// A complete output in a temporary file beside its destination, not yet
/// renamed into place: several outputs of one command are all staged first
/// and committed only when every one was written, so a failure leaves none
/// of them replaced. Dropping it removes the temporary.
#[derive(Debug)]
pub struct Staged {
    file: AtomicFile,
}

impl Staged {
    /// Renames the temporary over the destination.
    pub fn commit(self) -> Result<(), RenderError> {
        let path = self.file.path().to_path_buf();
        self.file.commit().map_err(|e| RenderError::io(&path, e))
    }
}

/// Writes a temporary file in `path`'s directory with `write` and syncs it;
/// [`Staged::commit`] renames it to `path`. On error nothing is left behind.
/// The temporary and its permissions are [`AtomicFile`]'s: a replaced file
/// keeps its permissions, a new one gets 0644 on Unix.
pub fn stage(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&File>) -> Result<(), String>,
) -> Result<Staged, RenderError> {
    let file = AtomicFile::create(path).map_err(|e| RenderError::io(path, e))?;
    {
        let mut w = BufWriter::new(file.file());
        write(&mut w).map_err(|m| RenderError::image(path, m))?;
        w.flush().map_err(|e| RenderError::io(path, e))?;
    }
    file.sync().map_err(|e| RenderError::io(path, e))?;
    Ok(Staged { file })
}

/// Writes `path` through a temporary file in the same directory and renames
/// it into place when `write` succeeded ([`stage`], then commit). On error
/// nothing is left behind.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&File>) -> Result<(), String>,
) -> Result<(), RenderError> {
    stage(path, write)?.commit()
}

/// Writes 8-bit RGB bytes (row 0 at the top) as a PNG.
pub fn write_png(path: &Path, width: u32, height: u32, rgb8: &[u8]) -> Result<(), RenderError> {
    stage_png(path, width, height, rgb8)?.commit()
}

/// [`write_png`], staged (not yet renamed into place).
pub fn stage_png(path: &Path, width: u32, height: u32, rgb8: &[u8]) -> Result<Staged, RenderError> {
    use image::ImageEncoder;
    stage(path, |w| {
        image::codecs::png::PngEncoder::new(w)
            .write_image(rgb8, width, height, image::ExtendedColorType::Rgb8)
            .map_err(|e| e.to_string())
    })
}

/// Stages the frame's linear luminance (cd/m², channels R, G, B) and
/// illuminance (lux, channel `illuminance`) as EXR or, for a `.pfm` path,
/// its luminance as a PFM (which holds RGB only); [`Staged::commit`] puts
/// it in place.
pub fn stage_hdr(path: &Path, frame: &Frame) -> Result<Staged, RenderError> {
    match ImageFormat::from_path(path)? {
        ImageFormat::Exr => stage_exr(path, frame),
        ImageFormat::Pfm => stage_pfm(path, frame),
        ImageFormat::Png => Err(RenderError::Option {
            option: "--hdr",
            message: format!(
                "{} is a PNG; the linear output needs a .exr or .pfm file name",
                path.display()
            ),
        }),
    }
}

fn stage_exr(path: &Path, frame: &Frame) -> Result<Staged, RenderError> {
    use exr::prelude::*;
    let w = frame.width as usize;
    let pixels = SpecificChannels::build()
        .with_channel("R")
        .with_channel("G")
        .with_channel("B")
        .with_channel("illuminance")
        .with_pixel_fn(|pos: Vec2<usize>| {
            let k = pos.y() * w + pos.x();
            let l = frame.luminance[k];
            (
                l[0] as f32,
                l[1] as f32,
                l[2] as f32,
                frame.illuminance[k] as f32,
            )
        });
    // ZIP over scan lines in increasing order: blocks are written in a fixed
    // order, so the file is the same bytes for any thread count (the
    // default encoding's "unspecified" line order is not).
    let image =
        Image::from_encoded_channels((w, frame.height as usize), Encoding::SMALL_LOSSLESS, pixels);
    stage(path, |out| {
        image.write().to_buffered(out).map_err(|e| e.to_string())
    })
}

fn stage_pfm(path: &Path, frame: &Frame) -> Result<Staged, RenderError> {
    stage(path, |out| {
        let io = |e: std::io::Error| e.to_string();
        // Negative scale = little-endian; rows run bottom to top.
        write!(out, "PF\n{} {}\n-1.0\n", frame.width, frame.height).map_err(io)?;
        let w = frame.width as usize;
        for j in (0..frame.height as usize).rev() {
            for l in &frame.luminance[j * w..(j + 1) * w] {
                for v in l {
                    out.write_all(&(*v as f32).to_le_bytes()).map_err(io)?;
                }
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_leaves_no_file_and_keeps_an_existing_one() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.png");
        let r = write_atomic(&p, |w| {
            w.write_all(b"half").unwrap();
            Err("codec failed".into())
        });
        assert!(r.is_err());
        assert!(!p.exists());
        std::fs::write(&p, b"old").unwrap();
        assert!(write_atomic(&p, |_| Err("again".into())).is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        // Only the destination remains in the directory: no temporaries.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn new_files_are_world_readable_and_replaced_files_keep_their_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.png");
        write_atomic(&p, |w| w.write_all(b"x").map_err(|e| e.to_string())).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&p), 0o644);
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o600)).unwrap();
        write_atomic(&p, |w| w.write_all(b"y").map_err(|e| e.to_string())).unwrap();
        assert_eq!(mode(&p), 0o600);
        assert_eq!(std::fs::read(&p).unwrap(), b"y");
    }

    #[test]
    fn exr_and_pfm_round_trip_the_linear_values() {
        let mut f = Frame::new(3, 2);
        for k in 0..6 {
            f.luminance[k] = [k as f64 * 0.5, 1e3 + k as f64, 1.0 / (k as f64 + 1.0)];
            f.illuminance[k] = 7.0 * k as f64;
        }
        let dir = tempfile::tempdir().unwrap();
        for name in ["a.exr", "a.pfm"] {
            let p = dir.path().join(name);
            stage_hdr(&p, &f).and_then(Staged::commit).unwrap();
            let img = crate::diff::load_image(&p).unwrap();
            assert_eq!((img.width, img.height, img.linear), (3, 2, true));
            for k in 0..6 {
                for c in 0..3 {
                    assert_eq!(
                        img.rgb[3 * k + c],
                        f64::from(f.luminance[k][c] as f32),
                        "{name}"
                    );
                }
            }
        }
        assert!(stage_hdr(&dir.path().join("a.png"), &f).is_err());
    }

    #[test]
    fn unknown_extension_is_an_error() {
        assert!(ImageFormat::from_path(Path::new("a.jpg")).is_err());
        assert_eq!(
            ImageFormat::from_path(Path::new("a.EXR")).unwrap(),
            ImageFormat::Exr
        );
    }
}
