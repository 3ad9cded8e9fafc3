//! Drawing a polar plot: the title, the grid of rings and rays, the angle
//! and candela labels, the traces and the legend, in that order.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{PolarLayout, THETA_STEP_DEG, Trace, format_cd};
use crate::error::{PlotError, draw_error};
use crate::font::FAMILY;
use crate::palette::colour;

/// Half-extent of the drawn square in units of the outer ring radius:
/// leaves room for the angle labels outside the outer ring.
const EXTENT: f64 = 1.2;
/// Height of the title strip in pixels.
const TITLE_PX: u32 = 36;
/// Margin around the chart in pixels.
const MARGIN_PX: u32 = 8;
/// Radius, in outer-ring units, at which the angle labels are centred.
const ANGLE_LABEL_RADIUS: f64 = 1.09;
/// Grey of the polar grid.
const GRID: RGBColor = RGBColor(200, 200, 200);

/// Point of the chart (outer ring = 1) at intensity fraction `rho`, polar
/// angle `theta_deg`, on the right (`side` = 1) or left (−1) half.
fn at(rho: f64, theta_deg: f64, side: f64) -> (f64, f64) {
    let (s, c) = theta_deg.to_radians().sin_cos();
    (side * rho * s, -rho * c)
}

/// The polar chart's coordinates: outer ring = 1, y up.
type PolarChart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws the title, grid, labels, `traces` (rings every `step` cd up to
/// `scale` cd) and legend into `root`; says where the chart landed.
pub(super) fn draw_polar(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    traces: &[Trace],
    title: &str,
    step: f64,
    scale: f64,
) -> Result<PolarLayout, PlotError> {
    root.fill(&WHITE).map_err(draw_error)?;
    let (width, _) = root.dim_in_pixel();
    let (title_area, body) = root.split_vertically(TITLE_PX);
    let centred = Pos::new(HPos::Center, VPos::Center);
    title_area
        .draw(&Text::new(
            title.to_owned(),
            (width as i32 / 2, TITLE_PX as i32 / 2),
            (FAMILY, 20).into_font().color(&BLACK).pos(centred),
        ))
        .map_err(draw_error)?;
    let body = body.margin(MARGIN_PX, MARGIN_PX, MARGIN_PX, MARGIN_PX);
    let mut chart = polar_chart(&body)?;
    let rings = (scale / step).round() as usize;
    draw_grid(&mut chart, rings, step, scale)?;
    draw_angle_labels(&mut chart)?;
    draw_cd_labels(&mut chart, rings, step, scale)?;
    for t in traces {
        draw_trace(&mut chart, t, scale)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE)
        .border_style(BLACK)
        .label_font((FAMILY, 14))
        .draw()
        .map_err(draw_error)?;

    let (cx, cy) = chart.backend_coord(&(0.0, 0.0));
    let (rx, _) = chart.backend_coord(&(1.0, 0.0));
    let (_, ry) = chart.backend_coord(&(0.0, -1.0));
    Ok(PolarLayout {
        centre_px: (f64::from(cx), f64::from(cy)),
        radius_px: 0.5 * (f64::from(rx - cx) + f64::from(ry - cy)),
        scale_cd: scale,
        ring_step_cd: step,
    })
}

/// The chart on `body` at equal scale on both axes: the x range follows
/// the area's aspect, the extra width on the right holds the legend.
fn polar_chart<'a, 'b>(
    body: &'a DrawingArea<BitMapBackend<'b>, Shift>,
) -> Result<PolarChart<'a, 'b>, PlotError> {
    let (bw, bh) = body.dim_in_pixel();
    let px_per_unit = f64::from(bh) / (2.0 * EXTENT);
    let x_hi = (-EXTENT + f64::from(bw) / px_per_unit).max(EXTENT);
    ChartBuilder::on(body)
        .build_cartesian_2d(-EXTENT..x_hi, -EXTENT..EXTENT)
        .map_err(draw_error)
}

/// The grid: `rings` rings every `step` cd (outer ring `scale` cd), rays
/// every 30°.
fn draw_grid<'a, 'b: 'a>(
    chart: &mut PolarChart<'a, 'b>,
    rings: usize,
    step: f64,
    scale: f64,
) -> Result<(), PlotError> {
    for r in 1..=rings {
        let rho = r as f64 * step / scale;
        chart
            .draw_series(LineSeries::new(
                (0..=360).map(|d| at(rho, f64::from(d), 1.0)),
                GRID.stroke_width(1),
            ))
            .map_err(draw_error)?;
    }
    for d in (0..360).step_by(30) {
        chart
            .draw_series(LineSeries::new(
                [(0.0, 0.0), at(1.0, f64::from(d), 1.0)],
                GRID.stroke_width(1),
            ))
            .map_err(draw_error)?;
    }
    Ok(())
}

/// The angle labels (every 30°) outside the outer ring, both halves.
fn draw_angle_labels<'a, 'b: 'a>(chart: &mut PolarChart<'a, 'b>) -> Result<(), PlotError> {
    let centred = Pos::new(HPos::Center, VPos::Center);
    let label_font = (FAMILY, 14).into_font().color(&BLACK).pos(centred);
    for d in (0..=180).step_by(30) {
        let sides: &[f64] = if d == 0 || d == 180 {
            &[1.0]
        } else {
            &[1.0, -1.0]
        };
        for &side in sides {
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{d}°"),
                    at(ANGLE_LABEL_RADIUS, f64::from(d), side),
                    label_font.clone(),
                )))
                .map_err(draw_error)?;
        }
    }
    Ok(())
}

/// The ring values (cd) along the upward ray (θ = 180°), just right of it.
fn draw_cd_labels<'a, 'b: 'a>(
    chart: &mut PolarChart<'a, 'b>,
    rings: usize,
    step: f64,
    scale: f64,
) -> Result<(), PlotError> {
    let cd_font = (FAMILY, 12)
        .into_font()
        .color(&RGBColor(80, 80, 80))
        .pos(Pos::new(HPos::Left, VPos::Bottom));
    for r in 1..=rings {
        let v = r as f64 * step;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{} cd", format_cd(v)),
                (0.015, v / scale + 0.005),
                cd_font.clone(),
            )))
            .map_err(draw_error)?;
    }
    Ok(())
}

/// One trace with its legend entry: left half from θ = 180° down to 0°,
/// then the right half up; dashed for a curve's second plane pair.
fn draw_trace<'a, 'b: 'a>(
    chart: &mut PolarChart<'a, 'b>,
    t: &Trace,
    scale: f64,
) -> Result<(), PlotError> {
    let n = t.right.len();
    let points: Vec<(f64, f64)> = (0..n)
        .rev()
        .map(|k| at(t.left[k] / scale, k as f64 * THETA_STEP_DEG, -1.0))
        .chain((0..n).map(|k| at(t.right[k] / scale, k as f64 * THETA_STEP_DEG, 1.0)))
        .collect();
    let style = colour(t.curve).stroke_width(2);
    let legend_style = style;
    if t.second_pair {
        chart
            .draw_series(DashedLineSeries::new(points, 8, 5, style))
            .map_err(draw_error)?
            .label(t.legend.clone())
            .legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (7, 0)], legend_style)
                    + PathElement::new(vec![(12, 0), (19, 0)], legend_style)
            });
    } else {
        chart
            .draw_series(LineSeries::new(points, style))
            .map_err(draw_error)?
            .label(t.legend.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 19, y)], legend_style));
    }
    Ok(())
}
