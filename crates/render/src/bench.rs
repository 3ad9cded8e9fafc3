//! The measuring behind `scanlux bench`: timed renders (median of repeats),
//! the Gouraud tolerance ladder against exact shading, and the scaling
//! sweeps (pixels, polygon count and lights). Returns rows; the command line prints
//! them. Every render here is direct light only (ambient 0), so errors are
//! those of the illuminance the lights give, not diluted by a constant.

use scanlux_geom::DVec3;

use crate::RenderError;
use crate::frame::Frame;
use crate::input::{SceneInput, SceneLights};
use crate::pipeline::{Job, RenderStats, render};
use crate::progress::Quiet;
use crate::report::{ErrorSummary, relative_error};
use crate::scaling::{Split, split_surfaces};
use crate::settings::{Settings, Shading};
use crate::shading::{LightField, Surface, normal_toward};
use crate::shadows::ShadowedLights;
use scanlux_scene::Camera;

/// Median of a non-empty list of times.
pub fn median(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    let n = t.len();
    if n % 2 == 1 {
        t[n / 2]
    } else {
        0.5 * (t[n / 2 - 1] + t[n / 2])
    }
}

/// Render settings of every bench run. Direct light only (ambient 0): the
/// error is that of the illuminance the lights give, not diluted by a
/// constant.
pub(crate) fn bench_settings(shading: Shading, tolerance: f64) -> Settings {
    Settings {
        shading,
        tolerance,
        ambient: 0.0,
        samples: 1,
        light_skip: true,
        indirect_interpolation: 0.0,
    }
}

/// A bench job: `scene`'s emitters and `camera`, the given surfaces and lights,
/// direct light only ([`bench_settings`]).
fn bench_job<'a>(
    scene: &'a SceneInput,
    surfaces: &'a [Surface],
    lights: &'a dyn LightField,
    camera: Camera,
    shading: Shading,
    tolerance: f64,
) -> Job<'a> {
    Job {
        surfaces,
        emitters: &scene.emitters,
        lights,
        indirect: None,
        camera,
        settings: bench_settings(shading, tolerance),
    }
}

/// Renders `job` `repeat` times: the median time in seconds, and the last
/// render's frame and stats.
pub(crate) fn timed_render(job: &Job, repeat: u32) -> (f64, Frame, RenderStats) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..repeat {
        let t = std::time::Instant::now();
        let out = render(job, &Quiet);
        times.push(t.elapsed().as_secs_f64());
        last = Some(out);
    }
    let (frame, stats) = last.expect("repeat >= 1");
    (median(times), frame, stats)
}

/// One mode of the tolerance ladder: exact (the reference) or Gouraud at a
/// tolerance, with its median time and its error against exact.
#[derive(Debug, Clone)]
pub struct LadderRow {
    /// Gouraud tolerance, or `None` for the exact reference.
    pub tolerance: Option<f64>,
    /// Median render time, seconds.
    pub time_s: f64,
    /// Subdivision vertices (Gouraud only).
    pub vertices: Option<usize>,
    /// Illuminance evaluations (points × lights).
    pub evaluations: u64,
    /// Error against the exact render (Gouraud only).
    pub error: Option<ErrorSummary>,
}

/// Renders `scene` exactly (the first row, the reference) and with Gouraud
/// at each of `tolerances`, each `repeat` times (`repeat` ≥ 1), with the
/// planned `lights`.
pub fn ladder(
    scene: &SceneInput,
    lights: &ShadowedLights,
    tolerances: &[f64],
    repeat: u32,
) -> Vec<LadderRow> {
    let run = |shading: Shading, tolerance: f64| {
        let job = bench_job(
            scene,
            &scene.surfaces,
            lights,
            scene.camera,
            shading,
            tolerance,
        );
        timed_render(&job, repeat)
    };
    let (t_exact, exact, xs) = run(Shading::Exact, 0.01);
    let mut rows = vec![LadderRow {
        tolerance: None,
        time_s: t_exact,
        vertices: None,
        evaluations: xs.evaluations,
        error: None,
    }];
    for &tol in tolerances {
        let (t, g, st) = run(Shading::Gouraud, tol);
        rows.push(LadderRow {
            tolerance: Some(tol),
            time_s: t,
            vertices: Some(st.subdivision.map_or(0, |s| s.vertices)),
            evaluations: st.evaluations,
            error: Some(relative_error(&exact, &g, st.error_floor_lux)),
        });
    }
    rows
}

/// Plans the shadows of `scene`'s lights for the frame's camera: the
/// occluders must outlive the plans.
pub fn plan_lights<'a>(
    scene: &'a SceneInput,
    occluders: &'a scanlux_visibility::Occluders,
) -> ShadowedLights<'a> {
    let normals = normals_toward(&scene.surfaces, scene.camera.eye());
    ShadowedLights::planned(&scene.lights, occluders, &normals)
}

/// Image sizes of the pixel sweep, as fractions (numerator, denominator) of
/// the bench's image size, both sides scaled (the camera's aspect kept):
/// ×4 pixels per step.
pub const SCALING_SIZES: [(u32, u32); 4] = [(1, 4), (1, 2), (1, 1), (2, 1)];

/// Split levels of the polygon-count sweep: every face split into 4^k
/// pieces (×1, ×4, ×16, ×64 for triangles and quadrilaterals).
pub const SCALING_LEVELS: std::ops::RangeInclusive<u32> = 0..=3;

/// The light counts of the lights sweep for a scene of `n` lights: 1, 2,
/// 4, … while below `n`, then `n` (×16 in lights from 1 to 16, and so on).
pub fn light_counts(n: usize) -> Vec<usize> {
    let mut out: Vec<usize> = std::iter::successors(Some(1usize), |k| k.checked_mul(2))
        .take_while(|&k| k < n)
        .collect();
    if n > 0 {
        out.push(n);
    }
    out
}

/// A sweep of `bench --scaling`: what is varied while the rest stays as
/// the scene has it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sweep {
    /// Image size ([`SCALING_SIZES`]).
    Pixels,
    /// Every face split into 4^k pieces ([`SCALING_LEVELS`]).
    Faces,
    /// The first 1, 2, 4, … of the scene's lights ([`light_counts`]).
    Lights,
}

impl Sweep {
    /// All sweeps, in the table's order.
    pub const ALL: [Sweep; 3] = [Sweep::Pixels, Sweep::Faces, Sweep::Lights];

    /// The sweep's name in the table and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Sweep::Pixels => "pixels",
            Sweep::Faces => "faces",
            Sweep::Lights => "lights",
        }
    }

    /// The sweep named `name` ([`Sweep::name`]), if any.
    pub fn from_name(name: &str) -> Option<Sweep> {
        Sweep::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// One row of the scaling table.
#[derive(Debug, Clone)]
pub struct ScalingRow {
    /// `pixels`, `faces` or `lights` ([`Sweep::name`]).
    pub sweep: &'static str,
    /// Shading mode.
    pub shading: Shading,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Pieces per input face.
    pub split: u32,
    /// Faces rendered.
    pub faces: usize,
    /// Lights rendered.
    pub lights: usize,
    /// Shadow-plan time of that scene, seconds (not in `time_s`).
    pub plan_s: f64,
    /// Median render time, seconds.
    pub time_s: f64,
    /// Illuminance evaluations (points × lights).
    pub evaluations: u64,
    /// Subdivision vertices (Gouraud only).
    pub vertices: Option<usize>,
}

/// `bench --scaling`: rows of time against pixels at the scene's polygon count,
/// against polygon count at the bench's image size, and against the number
/// of lights (the first 1, 2, 4, … of the scene's, [`light_counts`]) at the
/// scene's geometry and image size, each for exact and for gouraud at the
/// scene's tolerance; only the `sweeps` asked for are built and rendered
/// (the ×64 split of a 100k-triangle office would not fit in memory, its
/// lights sweep does). `lights` are the unsplit scene's
/// planned lights (planned in `t_plan` s). The repeats run round-robin over
/// all rows (every row once, then again), so a slow spell of a shared
/// machine slows every row alike instead of a few.
pub fn scaling_rows(
    scene: &SceneInput,
    lights: &ShadowedLights,
    t_plan: f64,
    repeat: u32,
    sweeps: &[Sweep],
) -> Result<Vec<ScalingRow>, RenderError> {
    // The split scenes, their occluders, and the shadow plans (timed); the
    // unsplit level always (the lights sweep plans on it).
    let splits = split_levels(scene, sweeps);
    let occluders = timed_occluders(&splits);
    let planned = split_plans(scene, &splits, &occluders);
    // The lights sweep's subsets, planned on the unsplit scene (timed).
    let counts = if sweeps.contains(&Sweep::Lights) {
        light_counts(scene.lights.len())
    } else {
        Vec::new()
    };
    let subsets: Vec<SceneLights> = counts.into_iter().map(|k| scene.lights.first(k)).collect();
    let subset_plans = subset_plans(scene, &subsets, &occluders[0]);
    let face_levels = if sweeps.contains(&Sweep::Faces) {
        &splits[..]
    } else {
        &[]
    };
    let mut jobs = pixel_jobs(scene, lights, t_plan, sweeps)?;
    jobs.extend(face_jobs(scene, face_levels, &planned));
    jobs.extend(light_jobs(scene, &subset_plans));
    Ok(round_robin(&jobs, repeat))
}

/// The shading modes of every scaling sweep, in the table's order.
const SCALING_MODES: [Shading; 2] = [Shading::Exact, Shading::Gouraud];

/// One row's render of the scaling table, before it is timed.
struct ScalingJob<'a> {
    /// [`Sweep::name`].
    sweep: &'static str,
    /// Pieces per input face.
    split: u32,
    /// Shadow-plan time of the row's scene, seconds.
    plan_s: f64,
    /// The render.
    job: Job<'a>,
}

/// The unit normals of `surfaces`, each turned toward `eye`.
fn normals_toward(surfaces: &[Surface], eye: DVec3) -> Vec<DVec3> {
    surfaces.iter().map(|s| normal_toward(s, eye)).collect()
}

/// `scene`'s surfaces split at each level of the faces sweep (only the
/// unsplit level without it), with the pieces per face (4^level).
fn split_levels(scene: &SceneInput, sweeps: &[Sweep]) -> Vec<(u32, Split)> {
    let levels = if sweeps.contains(&Sweep::Faces) {
        SCALING_LEVELS
    } else {
        0..=0
    };
    levels
        .map(|level| {
            let split = split_surfaces(&scene.surfaces, level);
            (4u32.pow(level), split)
        })
        .collect()
}

/// The occluders of each split scene and the seconds each took to build.
fn timed_occluders(splits: &[(u32, Split)]) -> Vec<(scanlux_visibility::Occluders, f64)> {
    splits
        .iter()
        .map(|(_, split)| {
            let t0 = std::time::Instant::now();
            let o = scanlux_visibility::Occluders::new(
                split.surfaces.iter().map(|s| s.vertices.clone()).collect(),
            );
            (o, t0.elapsed().as_secs_f64())
        })
        .collect()
}

/// `scene`'s lights planned for the camera over each split scene's
/// `occluders`, with the plan's seconds (the occluders' included).
fn split_plans<'a>(
    scene: &'a SceneInput,
    splits: &[(u32, Split)],
    occluders: &'a [(scanlux_visibility::Occluders, f64)],
) -> Vec<(ShadowedLights<'a>, f64)> {
    splits
        .iter()
        .zip(occluders)
        .map(|((_, split), (o, t_occluders))| {
            let t0 = std::time::Instant::now();
            let normals = normals_toward(&split.surfaces, scene.camera.eye());
            let l = ShadowedLights::planned(&scene.lights, o, &normals);
            (l, t_occluders + t0.elapsed().as_secs_f64())
        })
        .collect()
}

/// Each of the lights sweep's `subsets` planned over the `unsplit`
/// scene's occluders (built in the seconds it holds), with the plan's
/// seconds (the occluders' included).
fn subset_plans<'a>(
    scene: &SceneInput,
    subsets: &'a [SceneLights],
    unsplit: &'a (scanlux_visibility::Occluders, f64),
) -> Vec<(ShadowedLights<'a>, f64)> {
    let (unsplit, t_unsplit) = unsplit;
    let normals = normals_toward(&scene.surfaces, scene.camera.eye());
    subsets
        .iter()
        .map(|l| {
            let t0 = std::time::Instant::now();
            let planned = ShadowedLights::planned(l, unsplit, &normals);
            (planned, t_unsplit + t0.elapsed().as_secs_f64())
        })
        .collect()
}

/// The pixels sweep's jobs (none unless `sweeps` has it): the scene at
/// each of [`SCALING_SIZES`] with its planned `lights` (planned in
/// `t_plan` s), exact then Gouraud.
fn pixel_jobs<'a>(
    scene: &'a SceneInput,
    lights: &'a ShadowedLights,
    t_plan: f64,
    sweeps: &[Sweep],
) -> Result<Vec<ScalingJob<'a>>, RenderError> {
    let pixel_sizes: &[(u32, u32)] = if sweeps.contains(&Sweep::Pixels) {
        &SCALING_SIZES
    } else {
        &[]
    };
    let mut jobs = Vec::new();
    for shading in SCALING_MODES {
        for &(num, den) in pixel_sizes {
            let c = scene.camera;
            // The ×2 row of a camera wider than 32768 px is refused.
            let camera = c.with_size(
                (c.width() * num).div_ceil(den).max(1),
                (c.height() * num).div_ceil(den).max(1),
            )?;
            jobs.push(ScalingJob {
                sweep: Sweep::Pixels.name(),
                split: 1,
                plan_s: t_plan,
                job: bench_job(
                    scene,
                    &scene.surfaces,
                    lights,
                    camera,
                    shading,
                    scene.tolerance,
                ),
            });
        }
    }
    Ok(jobs)
}

/// The faces sweep's jobs: each split scene of `levels` with its
/// `planned` lights, exact then Gouraud.
fn face_jobs<'a>(
    scene: &'a SceneInput,
    levels: &'a [(u32, Split)],
    planned: &'a [(ShadowedLights, f64)],
) -> Vec<ScalingJob<'a>> {
    let mut jobs = Vec::new();
    for shading in SCALING_MODES {
        for ((factor, split), (split_lights, plan_s)) in levels.iter().zip(planned) {
            let job = bench_job(
                scene,
                &split.surfaces,
                split_lights,
                scene.camera,
                shading,
                scene.tolerance,
            );
            jobs.push(ScalingJob {
                sweep: Sweep::Faces.name(),
                split: *factor,
                plan_s: *plan_s,
                job,
            });
        }
    }
    jobs
}

/// The lights sweep's jobs: the scene with each of the `plans` of its
/// light subsets, exact then Gouraud.
fn light_jobs<'a>(
    scene: &'a SceneInput,
    plans: &'a [(ShadowedLights, f64)],
) -> Vec<ScalingJob<'a>> {
    let mut jobs = Vec::new();
    for shading in SCALING_MODES {
        for (lights, plan_s) in plans {
            let job = bench_job(
                scene,
                &scene.surfaces,
                lights,
                scene.camera,
                shading,
                scene.tolerance,
            );
            jobs.push(ScalingJob {
                sweep: Sweep::Lights.name(),
                split: 1,
                plan_s: *plan_s,
                job,
            });
        }
    }
    jobs
}

/// Renders every job `repeat` times (`repeat` ≥ 1), round-robin: every job
/// once, then again. Returns the rows: median times, the last render's
/// counts.
fn round_robin(jobs: &[ScalingJob], repeat: u32) -> Vec<ScalingRow> {
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); jobs.len()];
    let mut stats = vec![None; jobs.len()];
    for _ in 0..repeat {
        for (k, j) in jobs.iter().enumerate() {
            let t = std::time::Instant::now();
            let (_, st) = render(&j.job, &Quiet);
            times[k].push(t.elapsed().as_secs_f64());
            stats[k] = Some(st);
        }
    }
    jobs.iter()
        .zip(times)
        .zip(stats)
        .map(|((j, t), st)| {
            let st = st.expect("repeat >= 1");
            ScalingRow {
                sweep: j.sweep,
                shading: j.job.settings.shading,
                width: j.job.camera.width(),
                height: j.job.camera.height(),
                split: j.split,
                faces: st.faces,
                lights: j.job.lights.len(),
                plan_s: j.plan_s,
                time_s: median(t),
                evaluations: st.evaluations,
                vertices: st.subdivision.map(|s| s.vertices),
            }
        })
        .collect()
}

/// The interreflection reference of [`indirect_ladder`] is solved this many
/// times tighter than the tightest tolerance measured: its own error (about
/// the tolerance, crate `scanlux-radiosity` README) is then a quarter of the
/// smallest error the table can show.
pub const INDIRECT_REFERENCE_FACTOR: f64 = 4.0;

/// One interreflection tolerance of [`indirect_ladder`]: the solve's median
/// time and stats, the exact render with it, and the error of that render
/// against the reference.
#[derive(Debug, Clone)]
pub struct IndirectRow {
    /// Interreflection tolerance (`indirect_tolerance`).
    pub tolerance: f64,
    /// Median solve time, seconds.
    pub solve_s: f64,
    /// Median exact render time with the solution (the gather), seconds.
    pub render_s: f64,
    /// The solve's counters.
    pub stats: crate::interreflection::SolveStats,
    /// Error of the total illuminance against the reference render (`None`
    /// for the reference itself).
    pub error: Option<ErrorSummary>,
}

/// Time against error of interreflection: solves `scene`'s interreflection
/// at each of `tolerances` and at the reference (the tightest divided by
/// [`INDIRECT_REFERENCE_FACTOR`], the first row), `repeat` times each,
/// and renders each exactly with `lights` (planned for the camera); the
/// solve's direct light is unplanned over `occluders` (both sides of every
/// surface). Errors are of the total (direct + indirect) illuminance. The
/// measured rows interpolate the indirect within `interpolation`
/// ([`crate::settings::Settings::indirect_interpolation`]); the reference
/// gathers it at every pixel.
pub fn indirect_ladder(
    scene: &SceneInput,
    occluders: &scanlux_visibility::Occluders,
    lights: &ShadowedLights,
    tolerances: &[f64],
    interpolation: f64,
    repeat: u32,
) -> Result<Vec<IndirectRow>, RenderError> {
    let direct = ShadowedLights::unplanned(&scene.lights, occluders);
    let tightest = tolerances.iter().copied().fold(f64::INFINITY, f64::min);
    let mut all = vec![tightest / INDIRECT_REFERENCE_FACTOR];
    all.extend_from_slice(tolerances);
    let mut rows = Vec::new();
    let mut reference: Option<Frame> = None;
    for tol in all {
        let mut solve_times = Vec::new();
        let mut solution = None;
        for _ in 0..repeat.max(1) {
            let t = std::time::Instant::now();
            let s = crate::interreflection::solve(
                &scene.surfaces,
                occluders,
                &direct,
                Some(tol),
                &Quiet,
            )?;
            solve_times.push(t.elapsed().as_secs_f64());
            solution = Some(s);
        }
        let solution = solution.expect("at least one solve");
        let mut job = bench_job(
            scene,
            &scene.surfaces,
            lights,
            scene.camera,
            Shading::Exact,
            scene.tolerance,
        );
        job.indirect = Some(&solution);
        if reference.is_some() {
            job.settings.indirect_interpolation = interpolation;
        }
        let (render_s, frame, st) = timed_render(&job, repeat.max(1));
        let error = reference
            .as_ref()
            .map(|r| relative_error(r, &frame, st.error_floor_lux));
        rows.push(IndirectRow {
            tolerance: tol,
            solve_s: median(solve_times),
            render_s,
            stats: solution.stats().clone(),
            error,
        });
        reference.get_or_insert(frame);
    }
    Ok(rows)
}
