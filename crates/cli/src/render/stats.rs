//! The `--stats` report of `scanlux render` on standard error, and the
//! interreflection solve's lines it shares with `scanlux illuminance`.

use scanlux_render::interreflection;
use scanlux_render::pipeline::RenderStats;
use scanlux_render::shadows::ShadowedLights;

use super::{Planned, Validated};

/// The `--stats` report on standard error.
pub(super) fn report(
    v: &Validated,
    planned: &Planned<'_>,
    stats: &RenderStats,
    white: Option<f64>,
    t_render: std::time::Duration,
) {
    let s = &v.settings;
    eprintln!(
        "render      {:.3} s total ({:?} shading, tolerance {})",
        t_render.as_secs_f64(),
        s.shading,
        s.tolerance
    );
    if let Some((b, index)) = v.window {
        match index {
            Some(i) => eprintln!("tile        {i}: pixels {b} (x0,x1,y0,y1)"),
            None => eprintln!("tile        pixels {b} (x0,x1,y0,y1)"),
        }
    }
    match stats.faces_on_screen {
        Some(n) => eprintln!("faces       {} ({n} on screen, subdivided)", stats.faces),
        None => eprintln!("faces       {}", stats.faces),
    }
    if let Some(s) = &stats.subdivision {
        eprintln!(
            "subdivided  {} triangles, {} vertices, {} re-fanned for T-junctions",
            s.triangles, s.vertices, s.conformed
        );
        eprintln!(
            "exact tris  {} ({} may hold a shadow boundary, of {} tested; {} small on screen); {} pixels shaded exactly",
            s.unresolved,
            s.shadowed_leaves,
            s.shadow_tests,
            s.small_leaves,
            stats.exact_fallback_pixels
        );
        eprintln!("error floor {} lux", stats.error_floor_lux);
    }
    eprintln!("evaluations {} (points x lights)", stats.evaluations);
    eprintln!(
        "lights skipped {} (point, light) evaluations, bound of what they add at most {:.3e} of the local total",
        stats.skipped_evaluations, stats.skipped_bound_max
    );
    eprintln!(
        "raster      {} polygons, {} dropped, {} span pixels; {} pixels covered",
        stats.raster_polygons, stats.raster_dropped, stats.raster_pixels, stats.covered_pixels
    );
    eprintln!(
        "time        subdivide {:.3} s, raster {:.3} s, shade {:.3} s",
        stats.time_subdivide_s, stats.time_raster_s, stats.time_shade_s
    );
    match &planned.solution {
        Some(s) => {
            print_solve_stats(s.stats(), planned.t_solve.as_secs_f64());
            eprintln!(
                "indirect    {} gathers, {} pixels interpolated between them (--indirect-interpolation)",
                stats.indirect_gathers, stats.indirect_interpolated_pixels
            );
        }
        None => eprintln!("indirect    off (direct light only)"),
    }
    match white {
        Some(white) => eprintln!("exposure    white = {white} cd/m²"),
        None => eprintln!("exposure    decided by `scanlux assemble`"),
    }
    match planned.shadowed.as_ref().and_then(ShadowedLights::stats) {
        Some(p) => {
            eprintln!(
                "shadows     planned in {:.3} s (set-up; faces are planned on demand within the subdivide and shade times), over all lights:",
                planned.t_plan.as_secs_f64()
            );
            eprintln!("{p}");
        }
        None => eprintln!("shadows     off"),
    }
}

/// `--stats` lines of the interreflection solve.
pub(crate) fn print_solve_stats(s: &interreflection::SolveStats, seconds: f64) {
    eprintln!(
        "indirect    solved in {seconds:.3} s: {} patches ({} elements), {} links ({} unoccluded), {} rounds, {} iterations",
        s.patches, s.elements, s.links, s.clear_links, s.rounds, s.iterations
    );
    eprintln!(
        "indirect    residual bound {:.2e}, estimated error max {:.2e} / mean {:.2e} (relative to local total illuminance){}",
        s.residual_bound,
        s.estimated_error,
        s.estimated_error_mean,
        if s.link_budget_hit {
            "; link budget reached"
        } else {
            ""
        }
    );
    eprintln!(
        "indirect    flux: direct {:.1} lm, indirect {:.1} lm onto surfaces; time setup {:.3} s, links {:.3} s, refine {:.3} s, iterate {:.3} s",
        s.direct_lumens,
        s.indirect_lumens,
        s.seconds_setup,
        s.seconds_link,
        s.seconds_refine,
        s.seconds_iterate
    );
}
