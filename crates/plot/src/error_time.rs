//! Error against time, log–log: the time-against-error report as a chart.
//!
//! Each point is one run (a gouraud tolerance of the ladder): its time in
//! seconds and its max and RMS relative error against the exact reference.
//! Both errors are drawn per run (circle = max, triangle = RMS), joined in
//! order of time, with the run's label beside its max-error marker; the
//! exact reference's time can be drawn as a vertical dashed line.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::bitmap::{Bitmap, write_file};
use crate::error::{PlotError, draw_error};
use crate::font::{FAMILY, ensure_font};
use crate::palette::colour;
use crate::polar::check_size;

/// Factor by which the log axes extend beyond the data on each side, so
/// markers and labels at the extremes stay inside the chart.
pub const AXIS_PAD_FACTOR: f64 = 1.6;

/// Most labelled ticks on a log axis; longer runs of decades are thinned
/// to every n-th decade so the labels do not collide.
pub const MAX_LOG_TICKS: usize = 8;

/// Room the legend takes in a corner of the plot area, pixels (its three
/// entries at 14 px, the longest "exact reference time", plus its margin).
pub const LEGEND_PX: (i32, i32) = (200, 80);

/// Width per character of a run label (13 px DejaVu Sans, a little over
/// its mean advance), pixels; with [`LABEL_H_PX`] the box a label covers.
const LABEL_CHAR_PX: i32 = 8;

/// Height of a run label's box, pixels.
const LABEL_H_PX: i32 = 16;

/// Gap between a marker and its label, pixels.
const LABEL_GAP_PX: i32 = 6;

/// Marker radius in pixels.
const MARKER_PX: i32 = 4;

/// One run of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorPoint {
    /// Label drawn beside the point (e.g. `tol 0.01`).
    pub label: String,
    /// Wall-clock time of the run in seconds (> 0).
    pub seconds: f64,
    /// Largest relative error against the reference (> 0).
    pub max_rel_error: f64,
    /// RMS relative error against the reference (> 0).
    pub rms_rel_error: f64,
}

/// Size, title and reference line of an error plot.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorPlotOptions {
    /// Image width in pixels (≥ [`crate::MIN_SIZE`].0).
    pub width: u32,
    /// Image height in pixels (≥ [`crate::MIN_SIZE`].1).
    pub height: u32,
    /// Title drawn above the chart.
    pub title: String,
    /// Time of the exact reference run in seconds, drawn as a vertical
    /// dashed line (must be > 0 when given).
    pub reference_seconds: Option<f64>,
}

impl Default for ErrorPlotOptions {
    fn default() -> Self {
        Self {
            width: 800,
            height: 600,
            title: "Relative error against time (gouraud vs exact)".to_owned(),
            reference_seconds: None,
        }
    }
}

/// Checks a log-axis value.
fn positive(index: usize, label: &str, field: &'static str, value: f64) -> Result<f64, PlotError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(PlotError::NotPositive {
            index,
            label: label.to_owned(),
            field,
            value,
        })
    }
}

/// Checks every point: finite values > 0 on both axes.
pub fn validate(points: &[ErrorPoint], opts: &ErrorPlotOptions) -> Result<(), PlotError> {
    check_size(opts.width, opts.height)?;
    if points.is_empty() {
        return Err(PlotError::NoPoints);
    }
    for (i, p) in points.iter().enumerate() {
        positive(i, &p.label, "seconds", p.seconds)?;
        positive(i, &p.label, "max_rel_error", p.max_rel_error)?;
        positive(i, &p.label, "rms_rel_error", p.rms_rel_error)?;
    }
    if let Some(t) = opts.reference_seconds {
        positive(usize::MAX, "exact reference", "reference_seconds", t)?;
    }
    Ok(())
}

/// The log axis range covering `values`, padded by [`AXIS_PAD_FACTOR`].
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    (lo / AXIS_PAD_FACTOR, hi * AXIS_PAD_FACTOR)
}

/// Draws the error-against-time chart into an RGB image.
pub fn render_error_time(
    points: &[ErrorPoint],
    opts: &ErrorPlotOptions,
) -> Result<Bitmap, PlotError> {
    validate(points, opts)?;
    ensure_font()?;
    let mut bitmap = Bitmap::white(opts.width, opts.height);
    {
        let root = BitMapBackend::with_buffer(&mut bitmap.rgb, (opts.width, opts.height))
            .into_drawing_area();
        draw_error_time(&root, points, opts)?;
        root.present().map_err(draw_error)?;
    }
    Ok(bitmap)
}

/// [`render_error_time`] encoded as PNG bytes.
pub fn error_time_png(
    points: &[ErrorPoint],
    opts: &ErrorPlotOptions,
) -> Result<Vec<u8>, PlotError> {
    render_error_time(points, opts)?.to_png()
}

/// [`error_time_png`] written to `path` (temporary file + rename: no
/// partial file on failure).
pub fn write_error_time_png(
    path: &Path,
    points: &[ErrorPoint],
    opts: &ErrorPlotOptions,
) -> Result<(), PlotError> {
    write_file(path, &error_time_png(points, opts)?)
}

/// Tick label for a log axis: plain decimals in [0.001, 10⁴), else
/// scientific.
fn tick(v: f64) -> String {
    if (1e-3..1e4).contains(&v.abs()) {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        format!("{v:.0e}")
    }
}

/// The values m·10^e (m in `mantissas`) inside `[lo, hi]`, ascending.
fn log_candidates(lo: f64, hi: f64, mantissas: &[f64]) -> Vec<f64> {
    let (e_lo, e_hi) = (lo.log10().floor() as i32 - 1, hi.log10().ceil() as i32 + 1);
    let mut out = Vec::new();
    for e in e_lo..=e_hi {
        for &m in mantissas {
            // Parse the decimal text so 0.1 is the f64 nearest 0.1, not 10^-1
            // computed by powi (which can be off by an ulp and miss `lo`).
            let v: f64 = format!("{m}e{e}").parse().expect("a decimal literal");
            if (lo..=hi).contains(&v) {
                out.push(v);
            }
        }
    }
    out
}

/// Labelled ticks for a log axis over `[lo, hi]` (0 < lo < hi): the
/// decades inside it (every n-th, at most [`MAX_LOG_TICKS`]); when fewer than
/// two decades fall inside, 1-2-5 steps; then 1…9 steps; and for a range
/// narrower than that, evenly spaced round values. Always at least two
/// ticks, so the axis can be read whatever the range.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let decades = log_candidates(lo, hi, &[1.0]);
    if decades.len() >= 2 {
        let every = decades.len().div_ceil(MAX_LOG_TICKS);
        return decades.into_iter().step_by(every).collect();
    }
    for mantissas in [
        &[1.0, 2.0, 5.0][..],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    ] {
        let t = log_candidates(lo, hi, mantissas);
        if t.len() >= 2 {
            return t;
        }
    }
    // Narrower than two consecutive 1…9 steps: the coarsest round linear
    // step (5, 2, 1, 0.5, 0.2, 0.1 × 10^k, 10^k ≤ hi − lo) that puts two
    // ticks inside; the last always does, being at most half the range.
    let k = (hi - lo).log10().floor() as i32;
    for m in [5.0, 2.0, 1.0, 0.5, 0.2, 0.1] {
        let step: f64 = format!("{m}e{k}").parse().expect("a decimal literal");
        let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
        let t: Vec<f64> = (first..=last)
            .map(|i| i as f64 * step)
            .filter(|v| (lo..=hi).contains(v))
            .collect();
        if t.len() >= 2 {
            return t;
        }
    }
    vec![lo, hi]
}

/// Light grid lines on a log axis: 1…9 × 10^e inside `[lo, hi]` that are not
/// labelled ticks.
fn log_grid(lo: f64, hi: f64, ticks: &[f64]) -> Vec<f64> {
    log_candidates(lo, hi, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
        .into_iter()
        .filter(|v| !ticks.contains(v))
        .collect()
}

/// An axis-aligned box in pixels, y down, `x0 <= x1`, `y0 <= y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

impl Rect {
    fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
}

/// Where each run label goes relative to its marker at `anchors[i]`
/// (pixels, in the order drawn): above right, or below right when that
/// would cover the label before it (runs close in time). Returns the
/// offsets and the boxes the labels cover.
fn place_labels(anchors: &[(i32, i32)], labels: &[&str]) -> (Vec<(i32, i32)>, Vec<Rect>) {
    let above = (LABEL_GAP_PX, -LABEL_H_PX);
    let below = (LABEL_GAP_PX, LABEL_GAP_PX);
    let mut offsets = Vec::new();
    let mut boxes: Vec<Rect> = Vec::new();
    for (&(x, y), label) in anchors.iter().zip(labels) {
        let w = LABEL_CHAR_PX * label.chars().count() as i32;
        let at = |(dx, dy): (i32, i32)| Rect {
            x0: x + dx,
            y0: y + dy,
            x1: x + dx + w,
            y1: y + dy + LABEL_H_PX,
        };
        let clash = |r: &Rect| boxes.last().is_some_and(|b| b.overlaps(r));
        let off = if clash(&at(above)) && !clash(&at(below)) {
            below
        } else {
            above
        };
        offsets.push(off);
        boxes.push(at(off));
    }
    (offsets, boxes)
}

/// The corner of the plot area `area` for the legend: of upper right, lower
/// left, upper left and lower right (in that order of preference), the
/// first whose [`LEGEND_PX`] box covers the fewest of `obstacles` (markers
/// and labels). Error usually falls with time, leaving the upper right
/// free; a flat error curve at the top does not.
fn legend_corner(area: Rect, obstacles: &[Rect]) -> SeriesLabelPosition {
    let (w, h) = LEGEND_PX;
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::LowerLeft, false, false),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
    ];
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, right, upper) in corners {
        let (x0, y0) = (
            if right { area.x1 - w } else { area.x0 },
            if upper { area.y0 } else { area.y1 - h },
        );
        let legend = Rect {
            x0,
            y0,
            x1: x0 + w,
            y1: y0 + h,
        };
        let n = obstacles.iter().filter(|o| o.overlaps(&legend)).count();
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

fn draw_error_time(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    points: &[ErrorPoint],
    opts: &ErrorPlotOptions,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(draw_error)?;
    let (x_lo, x_hi) = log_range(
        points
            .iter()
            .map(|p| p.seconds)
            .chain(opts.reference_seconds),
    );
    let (y_lo, y_hi) = log_range(
        points
            .iter()
            .flat_map(|p| [p.max_rel_error, p.rms_rel_error]),
    );
    let (x_ticks, y_ticks) = (log_ticks(x_lo, x_hi), log_ticks(y_lo, y_hi));
    let x_axis = (x_lo..x_hi)
        .log_scale()
        .with_key_points(x_ticks.clone())
        .with_light_points(log_grid(x_lo, x_hi, &x_ticks));
    let y_axis = (y_lo..y_hi)
        .log_scale()
        .with_key_points(y_ticks.clone())
        .with_light_points(log_grid(y_lo, y_hi, &y_ticks));
    let mut chart = ChartBuilder::on(root)
        .caption(opts.title.as_str(), (FAMILY, 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x_axis, y_axis)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("relative error")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(200, 200, 200))
        .draw()
        .map_err(draw_error)?;

    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].seconds.total_cmp(&points[b].seconds));
    let max_colour = colour(0);
    let rms_colour = colour(1);
    let max_pts: Vec<(f64, f64)> = order
        .iter()
        .map(|&i| (points[i].seconds, points[i].max_rel_error))
        .collect();
    let rms_pts: Vec<(f64, f64)> = order
        .iter()
        .map(|&i| (points[i].seconds, points[i].rms_rel_error))
        .collect();

    chart
        .draw_series(LineSeries::new(max_pts.clone(), max_colour.stroke_width(2)))
        .map_err(draw_error)?
        .label("max relative error")
        .legend(move |(x, y)| {
            EmptyElement::at((x + 10, y))
                + PathElement::new(vec![(-10, 0), (10, 0)], max_colour.stroke_width(2))
                + Circle::new((0, 0), MARKER_PX, max_colour.filled())
        });
    chart
        .draw_series(
            max_pts
                .iter()
                .map(|&p| Circle::new(p, MARKER_PX, max_colour.filled())),
        )
        .map_err(draw_error)?;
    chart
        .draw_series(LineSeries::new(rms_pts.clone(), rms_colour.stroke_width(2)))
        .map_err(draw_error)?
        .label("RMS relative error")
        .legend(move |(x, y)| {
            EmptyElement::at((x + 10, y))
                + PathElement::new(vec![(-10, 0), (10, 0)], rms_colour.stroke_width(2))
                + TriangleMarker::new((0, 0), MARKER_PX + 1, rms_colour.filled())
        });
    chart
        .draw_series(
            rms_pts
                .iter()
                .map(|&p| TriangleMarker::new(p, MARKER_PX + 1, rms_colour.filled())),
        )
        .map_err(draw_error)?;
    let marker_px: Vec<(i32, i32)> = max_pts
        .iter()
        .chain(&rms_pts)
        .map(|p| chart.backend_coord(p))
        .collect();
    let labels: Vec<&str> = order.iter().map(|&i| points[i].label.as_str()).collect();
    let (offsets, label_boxes) = place_labels(&marker_px[..max_pts.len()], &labels);
    chart
        .draw_series(order.iter().zip(&offsets).map(|(&i, &off)| {
            let p = &points[i];
            EmptyElement::at((p.seconds, p.max_rel_error))
                + Text::new(p.label.clone(), off, (FAMILY, 13).into_font().color(&BLACK))
        }))
        .map_err(draw_error)?;
    if let Some(t) = opts.reference_seconds {
        let grey = RGBColor(90, 90, 90);
        chart
            .draw_series(DashedLineSeries::new(
                [(t, y_lo), (t, y_hi)],
                6,
                4,
                grey.stroke_width(1),
            ))
            .map_err(draw_error)?
            .label("exact reference time")
            .legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (7, 0)], grey.stroke_width(1))
                    + PathElement::new(vec![(12, 0), (19, 0)], grey.stroke_width(1))
            });
    }
    let r = MARKER_PX + 1;
    let obstacles: Vec<Rect> = marker_px
        .iter()
        .map(|&(x, y)| Rect {
            x0: x - r,
            y0: y - r,
            x1: x + r,
            y1: y + r,
        })
        .chain(label_boxes)
        .collect();
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let area = Rect {
        x0: xr.start,
        y0: yr.start,
        x1: xr.end,
        y1: yr.end,
    };
    chart
        .configure_series_labels()
        .position(legend_corner(area, &obstacles))
        .background_style(WHITE)
        .border_style(BLACK)
        .label_font((FAMILY, 14))
        .draw()
        .map_err(draw_error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_read_naturally() {
        assert_eq!(tick(0.01), "0.01");
        assert_eq!(tick(2.0), "2");
        assert_eq!(tick(1e-5), "1e-5");
    }

    /// Ranges a bench run gives: all below 1 s, within one decade, across
    /// many decades, and very narrow.
    #[test]
    fn log_ticks_label_at_least_two_values_whatever_the_range() {
        // Decades when two or more fall inside.
        assert_eq!(log_ticks(0.004, 2.0), vec![0.01, 0.1, 1.0]);
        // Sub-second, inside one decade: 1-2-5 steps.
        assert_eq!(log_ticks(0.03, 0.3), vec![0.05, 0.1, 0.2]);
        assert_eq!(log_ticks(0.12, 0.9), vec![0.2, 0.5]);
        // Less than a 1-2-5 step apart: 1…9 steps.
        assert_eq!(log_ticks(0.21, 0.45), vec![0.3, 0.4]);
        // Narrower still: round linear steps.
        let t = log_ticks(0.51, 0.58); // 0.52 … 0.58 by 0.02
        assert!(
            (3..=4).contains(&t.len()) && (t[1] - t[0] - 0.02).abs() < 1e-12,
            "{t:?}"
        );
        let narrow = log_ticks(0.512, 0.518);
        assert!(narrow.len() >= 2, "{narrow:?}");
        assert!(narrow.iter().all(|v| (0.512..=0.518).contains(v)));
        // Many decades are thinned to at most MAX_LOG_TICKS, still decades.
        let wide = log_ticks(1e-9, 1e9);
        assert!(wide.len() >= 2 && wide.len() <= MAX_LOG_TICKS, "{wide:?}");
        assert!(
            wide.iter()
                .all(|v| (v.log10() - v.log10().round()).abs() < 1e-12)
        );
        // Every range from the plot's padded data: ≥ 2 ticks inside, ascending.
        for k in 0..400 {
            let lo = 10f64.powf(-6.0 + 0.023 * f64::from(k));
            for ratio in [1.01, 1.3, AXIS_PAD_FACTOR * AXIS_PAD_FACTOR, 7.0, 40.0] {
                let t = log_ticks(lo, lo * ratio);
                assert!(t.len() >= 2, "{lo} x{ratio}: {t:?}");
                assert!(t.windows(2).all(|w| w[0] < w[1]), "{t:?}");
                assert!(t.iter().all(|v| (lo..=lo * ratio).contains(v)), "{t:?}");
            }
        }
    }

    #[test]
    fn the_legend_goes_to_the_emptiest_corner() {
        let area = Rect {
            x0: 0,
            y0: 0,
            x1: 700,
            y1: 500,
        };
        let dot = |x: i32, y: i32| Rect {
            x0: x - 5,
            y0: y - 5,
            x1: x + 5,
            y1: y + 5,
        };
        // Error falling with time (y down): the upper right is free.
        let falling = [dot(50, 50), dot(350, 250), dot(650, 450), dot(50, 200)];
        assert!(matches!(
            legend_corner(area, &falling),
            SeriesLabelPosition::UpperRight
        ));
        // A flat max error at the top (the room's shadow-edge maximum) and
        // a falling RMS: lower left.
        let flat = [
            dot(300, 30),
            dot(450, 30),
            dot(600, 30),
            dot(300, 400),
            dot(650, 480),
        ];
        assert!(matches!(
            legend_corner(area, &flat),
            SeriesLabelPosition::LowerLeft
        ));
        // Upper right, lower left and upper left taken: lower right.
        let busy = [dot(650, 30), dot(50, 480), dot(50, 30)];
        assert!(matches!(
            legend_corner(area, &busy),
            SeriesLabelPosition::LowerRight
        ));
    }

    #[test]
    fn close_runs_put_the_next_label_below() {
        let labels = ["tol 0.05", "tol 0.01", "tol 0.002"];
        // The first two markers 15 px apart, the third far off.
        let (off, boxes) = place_labels(&[(100, 50), (115, 52), (400, 60)], &labels);
        assert_eq!(off[0], (LABEL_GAP_PX, -LABEL_H_PX));
        assert_eq!(off[1], (LABEL_GAP_PX, LABEL_GAP_PX));
        assert_eq!(off[2], (LABEL_GAP_PX, -LABEL_H_PX));
        assert!(!boxes[0].overlaps(&boxes[1]));
        assert!(!boxes[1].overlaps(&boxes[2]));
    }

    #[test]
    fn light_grid_lines_skip_the_labelled_ticks() {
        let ticks = log_ticks(0.004, 2.0);
        let grid = log_grid(0.004, 2.0, &ticks);
        // 0.004…0.009, 0.01…0.09, 0.1…0.9, 1, 2, less the three decades.
        assert_eq!(grid.len(), 6 + 9 + 9 + 2 - 3);
        assert!(grid.iter().all(|v| !ticks.contains(v)));
    }
}
