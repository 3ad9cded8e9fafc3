//! Which faces a frame shows, found before the Gouraud subdivision so that
//! faces no sample sees are not refined (issue 14: in the large office 4.3k
//! of 96.8k faces are on screen; the rest are behind desks, partitions and
//! chairs or outside the view).

use scanlux_scene::Camera;

use super::{Job, emitter_polys, face_polys};
use crate::raster_pass::face_ids_pass;

/// For every surface of `job`, whether it is the nearest polygon at some
/// sample of `view` (the supersampled camera) with clip range
/// `(near, far)` (metres), among the surfaces and the drawn area sources.
///
/// The pass walks the whole image, band by band of
/// [`crate::limits::band_rows`] sample rows, whatever window is rendered,
/// so every tile of a frame culls the same faces. A face with no sample
/// here shows none after subdivision either, up to rounding where two
/// faces meet at equal depth (its triangles' depths are interpolated from
/// the same plane); there the face that wins the unsubdivided pass, the
/// one exact mode shows, is kept.
pub(super) fn faces_on_screen(job: &Job, view: &Camera, (near, far): (f64, f64)) -> Vec<bool> {
    let n = job.surfaces.len();
    let mut polys = face_polys(job);
    polys.extend(emitter_polys(job));
    let mut shown = vec![false; n];
    let band = crate::limits::band_rows(view.width(), 1);
    let mut y = 0;
    while y < view.height() {
        let end = view.height().min(y.saturating_add(band));
        let ids = face_ids_pass(view, near, far, &polys, y..end);
        for id in ids.iter().flatten() {
            if let Some(s) = shown.get_mut(*id as usize) {
                *s = true;
            }
        }
        y = end;
    }
    shown
}
