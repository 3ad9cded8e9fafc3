//! Pixel windows: the rectangle of output pixels a render covers
//! ([`PixelBounds`]) and the horizontal bands a tiled render is cut into
//! ([`TileIndex`]; band `I` of `N` holds rows `⌊I·H/N⌋ .. ⌊(I+1)·H/N⌋`).

use serde::{Deserialize, Serialize};

use crate::error::RenderError;

/// A rectangle of output pixels: columns `x0..x1`, rows `y0..y1` (row 0 at
/// the top, ends exclusive).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct PixelBounds {
    /// First column.
    pub x0: u32,
    /// One past the last column.
    pub x1: u32,
    /// First row.
    pub y0: u32,
    /// One past the last row.
    pub y1: u32,
}

impl PixelBounds {
    /// The whole `width × height` image.
    pub fn full(width: u32, height: u32) -> Self {
        PixelBounds {
            x0: 0,
            x1: width,
            y0: 0,
            y1: height,
        }
    }

    /// Band `index` of `count` horizontal bands of whole rows (module docs):
    /// rows `⌊index·H/count⌋ .. ⌊(index+1)·H/count⌋`.
    pub fn band(tile: TileIndex, width: u32, height: u32) -> Self {
        let row = |k: u32| (u64::from(k) * u64::from(height) / u64::from(tile.count)) as u32;
        PixelBounds {
            x0: 0,
            x1: width,
            y0: row(tile.index),
            y1: row(tile.index + 1),
        }
    }

    /// Parses `x0,x1,y0,y1` and checks it against a `width × height` image.
    pub fn parse(s: &str, width: u32, height: u32) -> Result<Self, RenderError> {
        let bad = |message: String| RenderError::Option {
            option: "--pixel-bounds",
            message,
        };
        let v: Vec<u32> = s
            .split(',')
            .map(|t| t.trim().parse::<u32>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad(format!("{s:?}: write four whole numbers `x0,x1,y0,y1`")))?;
        let [x0, x1, y0, y1] = v[..] else {
            return Err(bad(format!(
                "{s:?}: write four whole numbers `x0,x1,y0,y1`"
            )));
        };
        if !(x0 < x1 && x1 <= width && y0 < y1 && y1 <= height) {
            return Err(bad(format!(
                "{s:?}: need x0 < x1 <= {width} and y0 < y1 <= {height} (the image is {width}x{height})"
            )));
        }
        Ok(PixelBounds { x0, x1, y0, y1 })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// Number of pixels.
    pub fn pixels(&self) -> usize {
        self.width() as usize * self.height() as usize
    }

    /// The same rectangle in a frame supersampled `factor × factor`.
    pub(crate) fn scaled(&self, factor: u32) -> Self {
        PixelBounds {
            x0: self.x0 * factor,
            x1: self.x1 * factor,
            y0: self.y0 * factor,
            y1: self.y1 * factor,
        }
    }
}

impl std::fmt::Display for PixelBounds {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{},{},{}", self.x0, self.x1, self.y0, self.y1)
    }
}

/// Band `index` (0-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct TileIndex {
    /// 0-based band number, below `count`.
    pub index: u32,
    /// Number of bands.
    pub count: u32,
}

impl TileIndex {
    /// Parses `I/N` (0 ≤ I < N ≤ `height`, so that every band holds a row).
    pub fn parse(s: &str, height: u32) -> Result<Self, RenderError> {
        let bad = |message: String| RenderError::Option {
            option: "--tile",
            message,
        };
        let (i, n) = s
            .split_once('/')
            .and_then(|(i, n)| Some((i.trim().parse::<u32>().ok()?, n.trim().parse().ok()?)))
            .ok_or_else(|| bad(format!("{s:?}: write `I/N`, e.g. `0/8` (I from 0)")))?;
        Self::new(i, n, height).map_err(bad)
    }

    /// Band `index` of `count` for an image `height` rows high, or what is wrong.
    pub fn new(index: u32, count: u32, height: u32) -> Result<Self, String> {
        if count == 0 || count > height {
            return Err(format!(
                "the tile count must be between 1 and the image height {height}, not {count}"
            ));
        }
        if index >= count {
            return Err(format!(
                "tile {index} of {count}: tiles are numbered 0 to {}",
                count - 1
            ));
        }
        Ok(TileIndex { index, count })
    }
}

impl std::fmt::Display for TileIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}
