//! The rendered frame: linear luminance and illuminance per pixel.

/// A rendered frame in linear photometric units. Pixels are stored row-major,
/// row 0 at the top; pixel (i, j) is sampled at its centre (design §2).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Reflected (or emitted) luminance per pixel, linear RGB, cd/m².
    /// Background pixels (no surface) are 0.
    pub luminance: Vec<[f64; 3]>,
    /// Illuminance on the surface seen through the pixel, lux (lights plus the
    /// scene's ambient term, without light colours). 0 for background and for
    /// pixels showing an area source.
    pub illuminance: Vec<f64>,
    /// What the pixel shows: `Some(id)` a surface (ids below the scene's
    /// surface count) or an area source (ids from there on), `None` the
    /// background. Supersampled frames keep the first covered sample's id.
    pub face: Vec<Option<u32>>,
}

/// The `q`-quantile (`q` in [0, 1]) of `values` by the nearest-rank rule
/// on the sorted list (index round((n − 1)·q)), or `None` for no values.
/// Ordering by `total_cmp` makes it deterministic for any input. The k-th
/// value is found by selection (linear time) instead of sorting the list;
/// values equal under `total_cmp` are equal bit for bit, so it is the
/// sorted list's k-th.
pub fn percentile(mut values: Vec<f64>, q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let k = ((values.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
    Some(*values.select_nth_unstable_by(k, f64::total_cmp).1)
}

impl Frame {
    /// A black, uncovered frame.
    pub fn new(width: u32, height: u32) -> Self {
        let n = width as usize * height as usize;
        Frame {
            width,
            height,
            luminance: vec![[0.0; 3]; n],
            illuminance: vec![0.0; n],
            face: vec![None; n],
        }
    }

    /// Whether pixel `k` shows anything.
    pub fn covered(&self, k: usize) -> bool {
        self.face[k].is_some()
    }

    /// Box-filters `factor × factor` blocks into one pixel (supersampling).
    /// A pixel counts as covered when any of its samples is.
    pub(crate) fn downsample(&self, factor: u32) -> Frame {
        if factor <= 1 {
            return self.clone();
        }
        let w = self.width / factor;
        let h = self.height / factor;
        let mut out = Frame::new(w, h);
        let inv = 1.0 / f64::from(factor * factor);
        for j in 0..h {
            for i in 0..w {
                let mut l = [0.0; 3];
                let mut e = 0.0;
                let mut c = None;
                // Fixed summation order: rows then columns of the block.
                for sj in 0..factor {
                    for si in 0..factor {
                        let k = ((j * factor + sj) * self.width + i * factor + si) as usize;
                        for ch in 0..3 {
                            l[ch] += self.luminance[k][ch];
                        }
                        e += self.illuminance[k];
                        c = c.or(self.face[k]);
                    }
                }
                let o = (j * w + i) as usize;
                out.luminance[o] = l.map(|v| v * inv);
                out.illuminance[o] = e * inv;
                out.face[o] = c;
            }
        }
        out
    }
}

/// Photometric luminance Y of a linear Rec. 709 / sRGB triple.
pub use scanlux_photometry::luminance as luma;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downsampling_averages_blocks_in_a_fixed_order() {
        let mut f = Frame::new(4, 2);
        for k in 0..8 {
            f.luminance[k] = [k as f64, 2.0 * k as f64, 1.0];
            f.illuminance[k] = 10.0 * k as f64;
        }
        f.face[5] = Some(3);
        let d = f.downsample(2);
        assert_eq!((d.width, d.height), (2, 1));
        // Left block: pixels 0, 1, 4, 5; right block: 2, 3, 6, 7.
        assert_eq!(d.luminance[0], [2.5, 5.0, 1.0]);
        assert_eq!(d.luminance[1], [4.5, 9.0, 1.0]);
        assert_eq!(d.illuminance, vec![25.0, 45.0]);
        assert_eq!(d.face, vec![Some(3), None]);
        assert_eq!(f.downsample(1), f);
    }
}
