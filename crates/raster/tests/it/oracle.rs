//! Brute-force coverage oracle on the 1/256 px grid: for each pixel centre,
//! the winding number of the outline counted with the documented half-open
//! rule (an edge from `y_a` to `y_b` counts on row centres `y_a ≤ y_c < y_b`;
//! it is left of the centre when its crossing is at or before `x_c`). Exact
//! integer arithmetic, evaluated pixel by pixel — no edge stepping, no active
//! list, no span pairing.

/// One unit of the fixed-point grid per pixel.
pub const ONE: i64 = 256;

/// A polygon outline in 1/256 px.
pub type Outline = Vec<(i64, i64)>;

/// Whether the centre of pixel `(i, j)` is inside `outline` (non-zero winding).
pub fn centre_inside(outline: &[(i64, i64)], i: i64, j: i64) -> bool {
    let (xc, yc) = (i * ONE + ONE / 2, j * ONE + ONE / 2);
    let n = outline.len();
    let mut winding = 0;
    for k in 0..n {
        let (p, q) = (outline[k], outline[(k + 1) % n]);
        let (top, bottom, w) = match p.1.cmp(&q.1) {
            std::cmp::Ordering::Equal => continue,
            std::cmp::Ordering::Less => (p, q, 1),
            std::cmp::Ordering::Greater => (q, p, -1),
        };
        if !(top.1 <= yc && yc < bottom.1) {
            continue;
        }
        // crossing ≤ xc  ⇔  (top.x − xc)·Δy + Δx·(yc − top.y) ≤ 0, Δy > 0.
        let dy = i128::from(bottom.1 - top.1);
        let dx = i128::from(bottom.0 - top.0);
        let lhs = i128::from(top.0 - xc) * dy + dx * i128::from(yc - top.1);
        if lhs <= 0 {
            winding += w;
        }
    }
    winding != 0
}

/// Per-pixel coverage of a `w`×`h` image, row-major.
pub fn coverage(outline: &[(i64, i64)], w: u32, h: u32) -> Vec<bool> {
    let mut out = Vec::with_capacity(w as usize * h as usize);
    for j in 0..i64::from(h) {
        for i in 0..i64::from(w) {
            out.push(centre_inside(outline, i, j));
        }
    }
    out
}
