//! `--false-color`: the illuminance seen through each pixel as a colour map
//! with a legend (lux, linear or logarithmic) and isolux contour lines, the
//! way the 1985 paper displayed illuminance on its images.
//!
//! Scale: from 0 (linear) or `max / 10^LOG_DECADES` (log) to `max`, where
//! `max` is given (`--max-lux`) or else the 99th percentile of the surface
//! pixels' illuminance ([`SCALE_PERCENTILE`]; brighter pixels saturate)
//! rounded up to 1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 × 10^k. Background pixels are dark grey, pixels
//! showing an area source white. Contours are drawn in black on the pixels
//! whose value reaches a level while a 4-neighbour on the same face does
//! not (the brighter side of each crossing).

use font8x8::legacy::BASIC_LEGACY;

use crate::frame::{Frame, percentile};

/// Decades a logarithmic scale spans below its maximum.
pub(crate) const LOG_DECADES: f64 = 3.0;
/// Width of the legend strip, pixels.
const LEGEND_WIDTH: u32 = 96;
/// Colour-map stops (8-bit sRGB), from low to high: navy, blue, cyan, green,
/// yellow, orange, red.
const STOPS: [[f64; 3]; 7] = [
    [0.0, 0.0, 100.0],
    [0.0, 70.0, 255.0],
    [0.0, 210.0, 210.0],
    [40.0, 200.0, 30.0],
    [255.0, 230.0, 0.0],
    [255.0, 110.0, 0.0],
    [200.0, 0.0, 0.0],
];
const BACKGROUND: [u8; 3] = [40, 40, 40];
const EMITTER: [u8; 3] = [255, 255, 255];
const CONTOUR: [u8; 3] = [0, 0, 0];

/// The colour of `t` ∈ [0, 1] on the map.
pub fn ramp(t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    std::array::from_fn(|c| (STOPS[k][c] * (1.0 - f) + STOPS[k + 1][c] * f).round() as u8)
}

/// The scale of a false-colour image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    /// Top of the scale, lux.
    pub max: f64,
    /// Logarithmic (true) or linear.
    pub log: bool,
}

impl Scale {
    /// Position of `lux` on the scale, in [0, 1].
    pub fn position(&self, lux: f64) -> f64 {
        if self.log {
            let min = self.max / 10f64.powf(LOG_DECADES);
            ((lux.max(min) / min).log10() / LOG_DECADES).clamp(0.0, 1.0)
        } else {
            (lux / self.max).clamp(0.0, 1.0)
        }
    }
    /// Legend tick values, from the top of the scale down: the maximum and
    /// five even steps (linear), or the maximum and every 1, 2, 5 × 10^k
    /// inside the scale (log).
    pub(crate) fn ticks(&self) -> Vec<f64> {
        if self.log {
            let min = self.max / 10f64.powf(LOG_DECADES);
            let mut out = vec![self.max];
            let mut decade = 10f64.powf(self.max.log10().floor());
            while decade >= min * (1.0 - 1e-12) {
                for m in [5.0, 2.0, 1.0] {
                    let v = m * decade;
                    if v < self.max * (1.0 - 1e-9) && v >= min * (1.0 - 1e-12) {
                        out.push(v);
                    }
                }
                decade /= 10.0;
            }
            out
        } else {
            (0..=5)
                .rev()
                .map(|k| self.max * f64::from(k) / 5.0)
                .collect()
        }
    }

    /// The illuminance at position `t` ∈ [0, 1].
    pub fn value(&self, t: f64) -> f64 {
        if self.log {
            self.max * 10f64.powf(LOG_DECADES * (t - 1.0))
        } else {
            self.max * t
        }
    }
}

/// The smallest of 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k at or above `x` (> 0).
pub(crate) fn nice_ceiling(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    for m in [1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0] {
        if m * p >= x * (1.0 - 1e-12) {
            return m * p;
        }
    }
    10.0 * p
}

/// Quantile of the surface illuminance that sets the default scale top:
/// the brightest 1 % of surface pixels (the ceiling next to a tube) would
/// otherwise squeeze the whole room into the bottom colour, so they saturate
/// instead, as they clip in the `auto`-exposed image.
pub const SCALE_PERCENTILE: f64 = 0.99;

/// The default scale top for a frame: the [`SCALE_PERCENTILE`] of its
/// surface illuminance, rounded up to a nice number (`--max-lux` fixes it).
pub fn default_max(frame: &Frame, surfaces: u32) -> f64 {
    let lux: Vec<f64> = frame
        .illuminance
        .iter()
        .zip(&frame.face)
        .filter(|(_, f)| f.is_some_and(|id| id < surfaces))
        .map(|(e, _)| *e)
        .collect();
    nice_ceiling(percentile(lux, SCALE_PERCENTILE).unwrap_or(0.0))
}

/// `count` contour levels spread evenly over the scale (in position).
pub fn even_levels(scale: &Scale, count: u32) -> Vec<f64> {
    (1..=count)
        .map(|k| scale.value(f64::from(k) / f64::from(count + 1)))
        .collect()
}

fn label(v: f64) -> String {
    // Tick values are round numbers: print them without trailing zeros.
    let s = format!("{v:.3}");
    let t = s.trim_end_matches('0').trim_end_matches('.');
    if t.is_empty() { "0".into() } else { t.into() }
}

fn draw_text(img: &mut [u8], width: u32, x0: u32, y0: u32, text: &str, color: [u8; 3]) {
    for (k, ch) in text.chars().enumerate() {
        let glyph = BASIC_LEGACY[(ch as usize).min(127)];
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits >> col & 1 == 1 {
                    let x = x0 + k as u32 * 8 + col;
                    let y = y0 + row as u32;
                    let o = ((y * width + x) * 3) as usize;
                    if o + 2 < img.len() && x < width {
                        img[o..o + 3].copy_from_slice(&color);
                    }
                }
            }
        }
    }
}

/// Draws the false-colour image: the frame (`surfaces` = number of surface
/// ids; ids from there on are area sources) with contours at `levels`, and
/// the legend on the right. Returns (width, height, 8-bit RGB).
pub fn render_false_color(
    frame: &Frame,
    surfaces: u32,
    scale: &Scale,
    levels: &[f64],
) -> (u32, u32, Vec<u8>) {
    let (w, h) = (frame.width, frame.height);
    let out_w = w + LEGEND_WIDTH;
    let mut img = vec![0u8; (out_w * h * 3) as usize];
    for j in 0..h {
        for i in 0..w {
            let c = pixel_color(frame, surfaces, scale, levels, i, j);
            let o = ((j * out_w + i) * 3) as usize;
            img[o..o + 3].copy_from_slice(&c);
        }
    }
    draw_legend(&mut img, w, h, scale);
    (out_w, h, img)
}

/// The colour of pixel (`i`, `j`) of `frame`: background, an area source
/// (face ids from `surfaces` on), a contour at one of `levels`, or the
/// illuminance on `scale`.
fn pixel_color(
    frame: &Frame,
    surfaces: u32,
    scale: &Scale,
    levels: &[f64],
    i: u32,
    j: u32,
) -> [u8; 3] {
    let k = (j * frame.width + i) as usize;
    match frame.face[k] {
        None => BACKGROUND,
        Some(id) if id >= surfaces => EMITTER,
        Some(id) => {
            if on_contour(frame, i, j, id, levels) {
                CONTOUR
            } else {
                ramp(scale.position(frame.illuminance[k]))
            }
        }
    }
}

/// Whether pixel (`i`, `j`), showing face `id`, reaches one of `levels`
/// (lux) while a 4-neighbour on the same face does not: the brighter side
/// of a crossing.
fn on_contour(frame: &Frame, i: u32, j: u32, id: u32, levels: &[f64]) -> bool {
    let (w, h) = (frame.width, frame.height);
    let at = |i: u32, j: u32| (j * w + i) as usize;
    let e = frame.illuminance[at(i, j)];
    levels.iter().any(|&lv| {
        let mut hit = false;
        for k2 in [
            (i + 1 < w).then(|| at(i + 1, j)),
            (j + 1 < h).then(|| at(i, j + 1)),
            (i > 0).then(|| at(i - 1, j)),
            (j > 0).then(|| at(i, j - 1)),
        ]
        .into_iter()
        .flatten()
        {
            let e2 = frame.illuminance[k2];
            // Mark the brighter side of the crossing only.
            hit |= frame.face[k2] == Some(id) && e >= lv && e2 < lv;
        }
        hit
    })
}

/// Draws the legend into the [`LEGEND_WIDTH`] columns right of the `w` ×
/// `h` image in `img` (8-bit RGB rows of `w` + [`LEGEND_WIDTH`] pixels):
/// background, the colour bar of `scale`, its ticks and labels, and "lux".
fn draw_legend(img: &mut [u8], w: u32, h: u32, scale: &Scale) {
    let out_w = w + LEGEND_WIDTH;
    let bar_x = w + 8;
    let (top, bottom) = (16u32.min(h / 4), h.saturating_sub(8u32.min(h / 8)));
    for j in 0..h {
        for i in w..out_w {
            let o = ((j * out_w + i) * 3) as usize;
            img[o..o + 3].copy_from_slice(&[20, 20, 20]);
        }
    }
    if bottom > top + 1 {
        for j in top..bottom {
            let t = 1.0 - f64::from(j - top) / f64::from(bottom - top - 1);
            let c = ramp(t);
            for i in bar_x..bar_x + 16 {
                let o = ((j * out_w + i) * 3) as usize;
                img[o..o + 3].copy_from_slice(&c);
            }
        }
        let span = f64::from(bottom - top - 1);
        let mut last_y: Option<u32> = None;
        for v in scale.ticks() {
            let y = bottom - 1 - (span * scale.position(v)).round() as u32;
            // Keep labels at least one glyph height apart.
            if last_y.is_some_and(|l| l.abs_diff(y) < 10) {
                continue;
            }
            last_y = Some(y);
            for i in bar_x + 16..bar_x + 19 {
                let o = ((y * out_w + i) * 3) as usize;
                img[o..o + 3].copy_from_slice(&[230; 3]);
            }
            draw_text(
                img,
                out_w,
                bar_x + 20,
                y.saturating_sub(3),
                &label(v),
                [230; 3],
            );
        }
        draw_text(img, out_w, bar_x, top.saturating_sub(12), "lux", [230; 3]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_few_bright_pixels_do_not_set_the_default_scale() {
        // 1000 pixels at 100..=199 lux, 5 next to a tube at 50 000 lux.
        let mut f = Frame::new(1005, 1);
        for k in 0..1005 {
            f.face[k] = Some(0);
            f.illuminance[k] = if k < 1000 {
                100.0 + (k % 100) as f64
            } else {
                5e4
            };
        }
        // The 99th percentile is 199 lux (rank round(1004·0.99) = 994).
        assert_eq!(default_max(&f, 1), 200.0);
        // Pixels of other ids (sources, background) never count.
        f.face[0] = None;
        f.illuminance[0] = 1e9;
        assert_eq!(default_max(&f, 1), 200.0);
    }

    #[test]
    fn scale_and_nice_numbers() {
        assert_eq!(nice_ceiling(370.0), 400.0);
        assert_eq!(nice_ceiling(590.0), 600.0);
        assert_eq!(nice_ceiling(200.0), 200.0);
        assert_eq!(nice_ceiling(2.1), 2.5);
        assert_eq!(nice_ceiling(0.0), 1.0);
        let lin = Scale {
            max: 500.0,
            log: false,
        };
        assert_eq!(lin.position(250.0), 0.5);
        let log = Scale {
            max: 1000.0,
            log: true,
        };
        assert!((log.position(10.0) - 1.0 / 3.0).abs() < 1e-12);
        assert!((log.value(log.position(31.6)) - 31.6).abs() < 1e-9);
        assert_eq!(lin.ticks(), vec![500.0, 400.0, 300.0, 200.0, 100.0, 0.0]);
        assert_eq!(
            Scale {
                max: 800.0,
                log: true
            }
            .ticks(),
            vec![800.0, 500.0, 200.0, 100.0, 50.0, 20.0, 10.0, 5.0, 2.0, 1.0]
        );
        assert_eq!(label(0.5), "0.5");
        assert_eq!(label(200.0), "200");
        assert_eq!(label(0.0), "0");
        assert_eq!(ramp(0.0), [0, 0, 100]);
        assert_eq!(ramp(1.0), [200, 0, 0]);
    }

    #[test]
    fn contours_follow_the_level_on_a_gradient() {
        // A horizontal gradient 0..99 lux on one face: the 50 lux line is the
        // column whose value first reaches 50, and nothing else is black.
        let mut f = Frame::new(100, 4);
        for j in 0..4 {
            for i in 0..100 {
                let k = j * 100 + i;
                f.illuminance[k] = i as f64;
                f.face[k] = Some(0);
            }
        }
        let scale = Scale {
            max: 100.0,
            log: false,
        };
        let (w, h, img) = render_false_color(&f, 1, &scale, &[50.0]);
        assert_eq!((w, h), (100 + LEGEND_WIDTH, 4));
        for j in 0..4 {
            for i in 0..100 {
                let o = ((j * w + i) * 3) as usize;
                let black = img[o..o + 3] == CONTOUR;
                assert_eq!(black, i == 50, "pixel ({i}, {j})");
            }
        }
    }
}
