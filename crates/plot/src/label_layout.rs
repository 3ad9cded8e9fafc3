//! Where the error-against-time chart puts its run labels (beside their
//! markers without covering each other) and its legend (the emptiest
//! corner).

use plotters::prelude::SeriesLabelPosition;

/// Room the legend takes in a corner of the plot area, pixels (its three
/// entries at 14 px, the longest "exact reference time", plus its margin).
pub(crate) const LEGEND_PX: (i32, i32) = (200, 80);

/// Width per character of a run label (13 px DejaVu Sans, a little over
/// its mean advance), pixels; with [`LABEL_H_PX`] the box a label covers.
const LABEL_CHAR_PX: i32 = 8;

/// Height of a run label's box, pixels.
const LABEL_H_PX: i32 = 16;

/// Gap between a marker and its label, pixels.
const LABEL_GAP_PX: i32 = 6;

/// An axis-aligned box in pixels, y down, `x0 <= x1`, `y0 <= y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub(crate) x0: i32,
    pub(crate) y0: i32,
    pub(crate) x1: i32,
    pub(crate) y1: i32,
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
pub(crate) fn place_labels(
    anchors: &[(i32, i32)],
    labels: &[&str],
) -> (Vec<(i32, i32)>, Vec<Rect>) {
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
pub(crate) fn legend_corner(area: Rect, obstacles: &[Rect]) -> SeriesLabelPosition {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
