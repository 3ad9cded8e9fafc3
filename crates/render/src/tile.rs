//! Tile files: one part of a frame, rendered on its own (a farm node) and
//! put back together by `scanlux assemble` ([`crate::assemble`]).
//!
//! # Bands
//! `--tile I/N` renders band `I` (0-based) of `N` horizontal bands of whole
//! rows: band `I` holds rows `⌊I·H/N⌋ .. ⌊(I+1)·H/N⌋` of an image `H` rows
//! high ([`PixelBounds::band`]), so band heights differ by at most one row
//! and every band is non-empty when `N ≤ H`. `--pixel-bounds x0,x1,y0,y1`
//! renders any rectangle (`x0 ≤ x < x1`, `y0 ≤ y < y1`, output pixels, row 0
//! at the top).
//!
//! # File layout (version 1)
//! All integers and floats little-endian.
//!
//! | bytes            | content                                              |
//! |------------------|------------------------------------------------------|
//! | 0..8             | magic `SCANTILE`                                     |
//! | 8..12            | format version, u32 (1)                              |
//! | 12..20           | header length `L` in bytes, u64                      |
//! | 20..20+L         | header, UTF-8 JSON ([`TileHeader`])                  |
//! | 20+L..           | pixels: (x1−x0)·(y1−y0) records of 36 bytes          |
//!
//! Pixel records run row by row from `(x0, y0)`; each holds the frame's
//! values ([`Frame`]) exactly: luminance R, G, B (cd/m², f64), illuminance
//! (lux, f64), and what the pixel shows (u32 face or source id,
//! `0xFFFF_FFFF` for the background). f64, so that the assembled frame is
//! the whole render's frame bit for bit and its PNG/EXR are the same bytes.
//! The header carries the SHA-256 of the pixel records, so a garbled file is
//! an error rather than a wrong image.
//!
//! # Hashes
//! - Scene ([`scene_sha256`]): the bytes of the scene file and of its
//!   geometry file, and the scene as loaded (every surface's vertices and
//!   reflectance, every area source as drawn, every light with its
//!   intensity table and colour, in exact `{:?}` form), which covers the
//!   `.mtl`, `.bin`, `.ies` and `.ldt` files the scene refers to through
//!   what was read from them. Paths are not hashed: nodes may mount the
//!   shared directory at different places.
//! - Settings ([`TileSettings::sha256`]): everything else the pixels depend
//!   on: shading, tolerance, ambient, samples, exposure, image size,
//!   shadows on/off, the camera, and the scanlux version.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::error::RenderError;
use crate::frame::Frame;
use crate::input::SceneInput;
use crate::limits::{MAX_IMAGE_SIDE, read_capped};
use crate::output::write_atomic;
use crate::shading::LightField;
use crate::window::{PixelBounds, TileIndex};

/// The first bytes of every tile file.
pub(crate) const MAGIC: &[u8; 8] = b"SCANTILE";

/// The layout version this build writes and reads.
pub(crate) const FORMAT_VERSION: u32 = 1;

/// Bytes per pixel record: 4 f64 and one u32.
const PIXEL_BYTES: usize = 4 * 8 + 4;

/// Bytes before the header: magic, version, header length.
const PREAMBLE_BYTES: usize = 8 + 4 + 8;

/// Headers longer than this are refused as garbled (real ones are < 2 kB).
const MAX_HEADER_BYTES: u64 = 1 << 20;

/// The face id written for background pixels.
const NO_FACE: u32 = u32::MAX;

/// The camera as the pixels depend on it (the frame of the scene's [`scanlux_scene::Camera`]
/// without the size, which [`TileSettings`] holds).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TileCamera {
    /// Eye position, metres.
    pub eye: [f64; 3],
    /// Unit viewing direction.
    pub forward: [f64; 3],
    /// Unit right vector.
    pub right: [f64; 3],
    /// Unit up vector.
    pub up: [f64; 3],
    /// tan(fov_y / 2).
    pub tan_half_fov: f64,
}

/// Everything besides the scene that a tile's pixels depend on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TileSettings {
    /// The scanlux version that rendered the tile.
    pub scanlux: String,
    /// `gouraud` or `exact`.
    pub shading: crate::settings::Shading,
    /// Gouraud tolerance (relative).
    pub tolerance: f64,
    /// Ambient illuminance, lux.
    pub ambient: f64,
    /// Supersampling factor per axis.
    pub samples: u32,
    /// The luminance (cd/m²) that maps to white, or `None` for `auto`.
    pub exposure: Option<f64>,
    /// Whole image width, pixels.
    pub width: u32,
    /// Whole image height, pixels.
    pub height: u32,
    /// Occlusion ignored.
    pub no_shadows: bool,
    /// Lights left out within the shading's budget
    /// ([`crate::settings::Settings::light_skip`]); tiles written before
    /// the setting existed were rendered without it.
    #[serde(default)]
    pub light_skip: bool,
    /// The interreflection tolerance, or `None` for direct light only.
    #[serde(default)]
    pub interreflection: Option<f64>,
    /// The indirect light's interpolation tolerance
    /// ([`crate::settings::Settings::indirect_interpolation`]); tiles
    /// written before the setting existed gathered it at every pixel (0).
    #[serde(default)]
    pub indirect_interpolation: f64,
    /// The camera.
    pub camera: TileCamera,
}

impl TileSettings {
    /// SHA-256 (hex) of the settings' JSON form (fields in declaration
    /// order, floats in shortest round-trip form).
    pub fn sha256(&self) -> String {
        let json = serde_json::to_vec(self).expect("settings serialise");
        hex(&Sha256::digest(json))
    }

    /// The first field that differs from `other`, as `name a vs b`.
    pub(crate) fn first_difference(&self, other: &TileSettings) -> Option<String> {
        let a = serde_json::to_value(self).expect("settings serialise");
        let b = serde_json::to_value(other).expect("settings serialise");
        let (serde_json::Value::Object(a), serde_json::Value::Object(b)) = (a, b) else {
            return None;
        };
        a.iter()
            .find(|(k, v)| b.get(*k) != Some(v))
            .map(|(k, v)| format!("{k} {v} vs {}", b.get(k).cloned().unwrap_or_default()))
    }
}

/// A tile file's header (stored as JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TileHeader {
    /// The output pixels this tile holds.
    pub bounds: PixelBounds,
    /// The band, for `--tile I/N` tiles; `None` for `--pixel-bounds` tiles.
    pub tile: Option<TileIndex>,
    /// The scene's surface count (ids from there on are area sources; the
    /// false-colour map needs it).
    pub surfaces: u32,
    /// [`scene_sha256`] of the scene.
    pub scene_sha256: String,
    /// [`TileSettings::sha256`] of `settings`.
    pub settings_sha256: String,
    /// The settings, readable.
    pub settings: TileSettings,
    /// SHA-256 of the pixel records.
    pub pixels_sha256: String,
}

/// A tile: its header and its pixels as a frame of the bounds' size.
#[derive(Debug, Clone, PartialEq)]
pub struct Tile {
    /// The header.
    pub header: TileHeader,
    /// The pixels, `bounds.width() × bounds.height()`.
    pub frame: Frame,
}

impl Tile {
    /// A tile of `frame` (sized as `bounds`); fills in the hashes.
    pub fn new(
        bounds: PixelBounds,
        tile: Option<TileIndex>,
        surfaces: u32,
        scene_sha256: String,
        settings: TileSettings,
        frame: Frame,
    ) -> Self {
        assert_eq!(
            (frame.width, frame.height),
            (bounds.width(), bounds.height()),
            "the frame is the tile's size"
        );
        let pixels = pixel_bytes(&frame);
        Tile {
            header: TileHeader {
                bounds,
                tile,
                surfaces,
                scene_sha256,
                settings_sha256: settings.sha256(),
                settings,
                pixels_sha256: hex(&Sha256::digest(&pixels)),
            },
            frame,
        }
    }

    /// The file's bytes (module docs).
    pub(crate) fn to_bytes(&self) -> Vec<u8> {
        let header = serde_json::to_vec(&self.header).expect("header serialises");
        let pixels = pixel_bytes(&self.frame);
        let mut out = Vec::with_capacity(PREAMBLE_BYTES + header.len() + pixels.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(header.len() as u64).to_le_bytes());
        out.extend_from_slice(&header);
        out.extend_from_slice(&pixels);
        out
    }

    /// Parses a tile file's bytes; errors name `path`.
    pub(crate) fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, RenderError> {
        let bad = |message: String| RenderError::Tile {
            path: path.to_path_buf(),
            message,
        };
        if bytes.len() < PREAMBLE_BYTES || &bytes[..8] != MAGIC {
            return Err(bad(
                "not a scanlux tile file (no SCANTILE magic); tiles come from `scanlux render --tile`"
                    .into(),
            ));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != FORMAT_VERSION {
            return Err(bad(format!(
                "tile format version {version}; this scanlux reads version {FORMAT_VERSION}: render the tiles again with this build"
            )));
        }
        let header_len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        if header_len > MAX_HEADER_BYTES || header_len as usize > bytes.len() - PREAMBLE_BYTES {
            return Err(bad(format!(
                "truncated or garbled: header of {header_len} bytes in a file of {} bytes",
                bytes.len()
            )));
        }
        let header_end = PREAMBLE_BYTES + header_len as usize;
        let header: TileHeader = serde_json::from_slice(&bytes[PREAMBLE_BYTES..header_end])
            .map_err(|e| bad(format!("garbled header: {e}")))?;
        let b = header.bounds;
        let s = &header.settings;
        // Validated before anything is allocated from these numbers.
        if !(1..=MAX_IMAGE_SIDE).contains(&s.width) || !(1..=MAX_IMAGE_SIDE).contains(&s.height) {
            return Err(bad(format!(
                "garbled header: image size {}x{}; sides are between 1 and {MAX_IMAGE_SIDE}",
                s.width, s.height
            )));
        }
        if let Some(t) = header.tile
            && TileIndex::new(t.index, t.count, s.height).is_err()
        {
            return Err(bad(format!(
                "garbled header: tile {}/{} of an image {} rows high",
                t.index, t.count, s.height
            )));
        }
        if !(b.x0 < b.x1 && b.x1 <= s.width && b.y0 < b.y1 && b.y1 <= s.height) {
            return Err(bad(format!(
                "garbled header: bounds {b} outside the {}x{} image",
                s.width, s.height
            )));
        }
        let pixels = &bytes[header_end..];
        let expected = b.pixels() * PIXEL_BYTES;
        if pixels.len() != expected {
            return Err(bad(format!(
                "truncated or garbled: {} bytes of pixels, the header's bounds {b} need {expected}",
                pixels.len()
            )));
        }
        if hex(&Sha256::digest(pixels)) != header.pixels_sha256 {
            return Err(bad(
                "garbled: the pixels do not match the checksum in the header".into(),
            ));
        }
        let mut frame = Frame::new(b.width(), b.height());
        for (k, rec) in pixels.chunks_exact(PIXEL_BYTES).enumerate() {
            let f = |i: usize| f64::from_le_bytes(rec[8 * i..8 * i + 8].try_into().expect("8"));
            frame.luminance[k] = [f(0), f(1), f(2)];
            frame.illuminance[k] = f(3);
            let id = u32::from_le_bytes(rec[32..36].try_into().expect("4 bytes"));
            frame.face[k] = (id != NO_FACE).then_some(id);
        }
        Ok(Tile { header, frame })
    }

    /// Writes the tile to `path` (through a temporary file, as every output).
    pub fn write(&self, path: &Path) -> Result<(), RenderError> {
        let bytes = self.to_bytes();
        write_atomic(path, |w| w.write_all(&bytes).map_err(|e| e.to_string()))
    }

    /// Reads a tile file of at most `max_bytes` bytes (a longer file, or
    /// one that never ends, is an error naming the cap).
    pub fn read(path: &Path, max_bytes: u64) -> Result<Self, RenderError> {
        let bytes = read_capped(path, max_bytes)?;
        Self::from_bytes(&bytes, path)
    }

    /// Memory the tile's pixels hold, bytes (for budgets).
    pub fn bytes(&self) -> u64 {
        self.header.bounds.pixels() as u64 * crate::limits::FRAME_BYTES_PER_SAMPLE
    }
}

fn pixel_bytes(frame: &Frame) -> Vec<u8> {
    let mut out = Vec::with_capacity(frame.face.len() * PIXEL_BYTES);
    for k in 0..frame.face.len() {
        for v in frame.luminance[k] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&frame.illuminance[k].to_le_bytes());
        out.extend_from_slice(&frame.face[k].unwrap_or(NO_FACE).to_le_bytes());
    }
    out
}

/// Lower-case hex of bytes.
fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// SHA-256 (hex) of a scene: the bytes of `files` (the scene file and its
/// geometry file) and the loaded scene in exact `{:?}` form (module docs).
pub fn scene_sha256(files: &[PathBuf], scene: &SceneInput) -> Result<String, RenderError> {
    let mut h = Sha256::new();
    for f in files {
        let bytes = std::fs::read(f).map_err(|e| RenderError::io(f, e))?;
        h.update((bytes.len() as u64).to_le_bytes());
        h.update(&bytes);
    }
    let mut field = |label: &str, text: String| {
        h.update(label.as_bytes());
        h.update((text.len() as u64).to_le_bytes());
        h.update(text.as_bytes());
    };
    field("surfaces", format!("{:?}", scene.surfaces));
    field("emitters", format!("{:?}", scene.emitters));
    field("lights", format!("{:?}", scene.lights.lights()));
    let colors: Vec<[f64; 3]> = (0..scene.lights.len())
        .map(|l| scene.lights.color(l))
        .collect();
    field("colors", format!("{colors:?}"));
    Ok(hex(&h.finalize()))
}

#[cfg(test)]
mod tests;
