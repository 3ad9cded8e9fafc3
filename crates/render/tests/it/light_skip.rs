//! Light selection in whole frames of the room (exact shadows, five lights
//! of every kind): exact mode leaves out only what its budget allows, pixel
//! by pixel against the same frame with every light evaluated, and Gouraud
//! leaves lights out only at the pixels it shades exactly, within the share
//! of its tolerance it gives them.

use scanlux_render::frame::Frame;
use scanlux_render::light_skip::{EXACT_SKIP_RELATIVE, GOURAUD_SKIP_SHARE};
use scanlux_render::pipeline::RenderStats;
use scanlux_render::report::relative_error;
use scanlux_render::settings::{Settings, Shading};

use crate::common::room::render_room_with;

const W: u32 = 160;
const H: u32 = 120;

/// Sums of the same terms in light order, some left out: rounding of a few
/// ulps of the total on top of what was left out.
const SUM_ROUNDING: f64 = 64.0 * f64::EPSILON;

fn room(shading: Shading, tolerance: f64, light_skip: bool) -> (Frame, RenderStats) {
    let settings = Settings {
        shading,
        tolerance,
        ambient: 0.0,
        samples: 1,
        light_skip,
        indirect_interpolation: 0.0,
    };
    render_room_with(settings, W, H)
}

#[test]
fn exact_mode_leaves_out_at_most_its_budget_at_every_pixel() {
    let (all, all_stats) = room(Shading::Exact, 0.01, false);
    let (kept, stats) = room(Shading::Exact, 0.01, true);
    assert_eq!(all_stats.skipped_evaluations, 0);
    // The room has lights behind faces and outside the downlight's cone:
    // the budget has something to leave out.
    assert!(stats.skipped_evaluations > 0, "{stats:?}");
    assert!(stats.skipped_bound_max <= EXACT_SKIP_RELATIVE, "{stats:?}");
    assert_eq!(all.face, kept.face);
    let mut same = 0;
    for (k, (&a, &b)) in all.illuminance.iter().zip(&kept.illuminance).enumerate() {
        assert!(b <= a * (1.0 + SUM_ROUNDING), "pixel {k}: {b} > {a}");
        assert!(
            a - b <= (EXACT_SKIP_RELATIVE + SUM_ROUNDING) * a,
            "pixel {k}: {b} is short of {a} by more than the budget"
        );
        for c in 0..3 {
            let (la, lb) = (all.luminance[k][c], kept.luminance[k][c]);
            assert!((la - lb).abs() <= (EXACT_SKIP_RELATIVE + SUM_ROUNDING) * la.abs());
        }
        same += usize::from(a == b);
    }
    // Most pixels skip nothing but lights that add exactly nothing.
    assert!(same > all.illuminance.len() / 2, "{same} identical pixels");
}

#[test]
fn gouraud_leaves_out_lights_only_at_pixels_it_shades_exactly() {
    let (exact, _) = room(Shading::Exact, 0.01, false);
    for tolerance in [0.05, 0.01] {
        let (all, all_stats) = room(Shading::Gouraud, tolerance, false);
        let (frame, stats) = room(Shading::Gouraud, tolerance, true);
        assert!(stats.skipped_evaluations > 0, "{stats:?}");
        assert!(
            stats.skipped_bound_max <= GOURAUD_SKIP_SHARE * tolerance,
            "{stats:?}"
        );
        // The same subdivision: interpolated values leave nothing out.
        assert_eq!(
            stats.subdivision.as_ref().map(|s| s.vertices),
            all_stats.subdivision.as_ref().map(|s| s.vertices)
        );
        let floor = stats.error_floor_lux;
        let allowed = GOURAUD_SKIP_SHARE * tolerance + SUM_ROUNDING;
        let mut differ = 0;
        for (k, (&a, &b)) in all.illuminance.iter().zip(&frame.illuminance).enumerate() {
            assert!(
                (a - b).abs() <= allowed * a.max(floor),
                "tolerance {tolerance}, pixel {k}: {b} against {a}"
            );
            differ += usize::from(a != b);
        }
        assert!(
            differ as u64 <= stats.exact_fallback_pixels,
            "{differ} pixels changed, {} shaded exactly",
            stats.exact_fallback_pixels
        );
        let err = relative_error(&exact, &frame, floor);
        assert!(
            err.max_rel <= tolerance,
            "tolerance {tolerance}: max relative error {}",
            err.max_rel
        );
    }
}
