//! Error against time, log–log: the time-against-error report as a chart.
//!
//! Each point is one run (a gouraud tolerance of the ladder): its time in
//! seconds and its max and RMS relative error against the exact reference.
//! Both errors are drawn per run (circle = max, triangle = RMS), joined in
//! order of time, with the run's label beside its max-error marker; the
//! exact reference's time can be drawn as a vertical dashed line. The log
//! axes come from [`crate::log_axis`], the places of the labels and the
//! legend from [`crate::label_layout`].

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::combinators::WithKeyPoints;
use plotters::prelude::*;

use crate::bitmap::{Bitmap, write_file};
use crate::error::{PlotError, draw_error};
use crate::font::{FAMILY, ensure_font};
use crate::label_layout::{Rect, legend_corner, place_labels};
use crate::log_axis::{log_grid, log_range, log_ticks, tick};
use crate::palette::colour;
use crate::polar::check_size;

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

/// A log axis with the ticks and grid of [`crate::log_axis`].
type LogAxis = WithKeyPoints<LogCoord<f64>>;

/// The chart: time (s) across, relative error up, both log.
type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<LogAxis, LogAxis>>;

/// How a series marks its runs.
#[derive(Debug, Clone, Copy)]
enum Marker {
    /// A filled circle (max error).
    Circle,
    /// A filled triangle (RMS error).
    Triangle,
}

/// Draws the chart of `points` into `root`: axes and grid, the max and RMS
/// error series, the run labels, the reference line and the legend.
fn draw_error_time(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    points: &[ErrorPoint],
    opts: &ErrorPlotOptions,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(draw_error)?;
    let errors = log_range(
        points
            .iter()
            .flat_map(|p| [p.max_rel_error, p.rms_rel_error]),
    );
    let mut chart = chart(root, points, opts, errors)?;
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].seconds.total_cmp(&points[b].seconds));
    let max_pts: Vec<(f64, f64)> = order
        .iter()
        .map(|&i| (points[i].seconds, points[i].max_rel_error))
        .collect();
    let rms_pts: Vec<(f64, f64)> = order
        .iter()
        .map(|&i| (points[i].seconds, points[i].rms_rel_error))
        .collect();
    draw_errors(
        &mut chart,
        &max_pts,
        colour(0),
        "max relative error",
        Marker::Circle,
    )?;
    draw_errors(
        &mut chart,
        &rms_pts,
        colour(1),
        "RMS relative error",
        Marker::Triangle,
    )?;
    let marker_px: Vec<(i32, i32)> = max_pts
        .iter()
        .chain(&rms_pts)
        .map(|p| chart.backend_coord(p))
        .collect();
    let label_boxes = draw_labels(&mut chart, points, &order, &marker_px[..max_pts.len()])?;
    if let Some(t) = opts.reference_seconds {
        draw_reference(&mut chart, t, errors)?;
    }
    draw_legend(&mut chart, &marker_px, label_boxes)
}

/// The chart with its caption, log axes (time of the runs and of the
/// reference; relative errors over `(y_lo, y_hi)`) and grid drawn.
fn chart<'a, 'b>(
    root: &'a DrawingArea<BitMapBackend<'b>, Shift>,
    points: &[ErrorPoint],
    opts: &ErrorPlotOptions,
    (y_lo, y_hi): (f64, f64),
) -> Result<Chart<'a, 'b>, PlotError> {
    let (x_lo, x_hi) = log_range(
        points
            .iter()
            .map(|p| p.seconds)
            .chain(opts.reference_seconds),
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
    Ok(chart)
}

/// One error series: the runs `pts` (time, error) joined in order, then a
/// marker on each, with its legend entry.
fn draw_errors<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    pts: &[(f64, f64)],
    colour: RGBColor,
    label: &str,
    marker: Marker,
) -> Result<(), PlotError> {
    let (line, fill) = (colour.stroke_width(2), colour.filled());
    let series = chart
        .draw_series(LineSeries::new(pts.to_vec(), line))
        .map_err(draw_error)?
        .label(label);
    let key = move |(x, y): (i32, i32)| {
        EmptyElement::at((x + 10, y)) + PathElement::new(vec![(-10, 0), (10, 0)], line)
    };
    match marker {
        Marker::Circle => {
            series.legend(move |at| key(at) + Circle::new((0, 0), MARKER_PX, fill));
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, MARKER_PX, fill)))
                .map_err(draw_error)?;
        }
        Marker::Triangle => {
            series.legend(move |at| key(at) + TriangleMarker::new((0, 0), MARKER_PX + 1, fill));
            chart
                .draw_series(
                    pts.iter()
                        .map(|&p| TriangleMarker::new(p, MARKER_PX + 1, fill)),
                )
                .map_err(draw_error)?;
        }
    }
    Ok(())
}

/// Each run's label beside its max-error marker (`max_px`, pixels, runs in
/// `order`), placed by [`place_labels`]; returns the boxes they cover.
fn draw_labels<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    points: &[ErrorPoint],
    order: &[usize],
    max_px: &[(i32, i32)],
) -> Result<Vec<Rect>, PlotError> {
    let labels: Vec<&str> = order.iter().map(|&i| points[i].label.as_str()).collect();
    let (offsets, label_boxes) = place_labels(max_px, &labels);
    chart
        .draw_series(order.iter().zip(&offsets).map(|(&i, &off)| {
            let p = &points[i];
            EmptyElement::at((p.seconds, p.max_rel_error))
                + Text::new(p.label.clone(), off, (FAMILY, 13).into_font().color(&BLACK))
        }))
        .map_err(draw_error)?;
    Ok(label_boxes)
}

/// The exact reference's time `t` (s) as a dashed vertical line over the
/// error range, with its legend entry.
fn draw_reference<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    t: f64,
    (y_lo, y_hi): (f64, f64),
) -> Result<(), PlotError> {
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
    Ok(())
}

/// The legend, in the corner of the plot area that covers none of the
/// markers (`marker_px`, pixels) and labels (`label_boxes`).
fn draw_legend<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    marker_px: &[(i32, i32)],
    label_boxes: Vec<Rect>,
) -> Result<(), PlotError> {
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
