//! The measuring behind `scanlux bench`, without the binary: the tolerance
//! ladder's rows and their errors, and the scaling sweeps' sizes.

use std::path::Path;

use scanlux_render::bench::{
    INDIRECT_REFERENCE_FACTOR, SCALING_LEVELS, SCALING_SIZES, Sweep, indirect_ladder, ladder,
    light_counts, plan_lights, scaling_rows,
};
use scanlux_render::settings::{DEFAULT_INDIRECT_INTERPOLATION, Shading};

const FIG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fig7_6/scene.toml"
);

fn small_fig() -> scanlux_render::input::SceneInput {
    let mut scene = scanlux_render::load_scene(Path::new(FIG)).unwrap();
    scene.camera = scene.camera.with_size(64, 48).unwrap();
    scene
}

#[test]
fn ladder_has_the_exact_reference_first_and_gouraud_within_each_tolerance() {
    let scene = small_fig();
    let occluders = scanlux_render::occluders(&scene);
    let lights = plan_lights(&scene, &occluders);
    let tolerances = [0.05, 0.01];
    let rows = ladder(&scene, &lights, &tolerances, 1);
    assert_eq!(rows.len(), 3);
    assert!(rows[0].tolerance.is_none() && rows[0].error.is_none());
    assert_eq!(
        rows[0].evaluations,
        64 * 48 * 4,
        "exact: every pixel x 4 lights"
    );
    for (row, tol) in rows[1..].iter().zip(tolerances) {
        assert_eq!(row.tolerance, Some(tol));
        let err = row.error.as_ref().unwrap();
        assert!(
            err.max_rel <= tol,
            "tolerance {tol}: max error {}",
            err.max_rel
        );
        assert!(row.vertices.unwrap() > 0 && row.time_s > 0.0);
    }
}

#[test]
fn indirect_ladder_has_its_tighter_reference_first_and_errors_against_it() {
    let mut scene = small_fig();
    scene.camera = scene.camera.with_size(32, 24).unwrap();
    let occluders = scanlux_render::occluders(&scene);
    let lights = plan_lights(&scene, &occluders);
    let rows = indirect_ladder(
        &scene,
        &occluders,
        &lights,
        &[0.2, 0.1],
        DEFAULT_INDIRECT_INTERPOLATION,
        1,
    )
    .unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[0].tolerance, 0.1 / INDIRECT_REFERENCE_FACTOR);
    assert!(rows[0].error.is_none());
    for (row, tol) in rows[1..].iter().zip([0.2, 0.1]) {
        assert_eq!(row.tolerance, tol);
        let err = row.error.as_ref().unwrap();
        assert!(err.pixels > 0 && err.rms_rel <= tol, "{tol}: {err:?}");
        assert!(row.stats.links > 0 && row.stats.links <= rows[0].stats.links);
        assert!(row.solve_s > 0.0 && row.render_s > 0.0);
    }
}

#[test]
fn scaling_rows_grow_pixels_and_faces_by_four_per_step() {
    let scene = small_fig();
    let occluders = scanlux_render::occluders(&scene);
    let lights = plan_lights(&scene, &occluders);
    let rows = scaling_rows(&scene, &lights, 0.0, 1, &Sweep::ALL).unwrap();
    // fig7_6 has 4 lights: the lights sweep renders the first 1, 2 and 4.
    assert_eq!(light_counts(4), [1, 2, 4]);
    assert_eq!(light_counts(72), [1, 2, 4, 8, 16, 32, 64, 72]);
    assert_eq!(light_counts(1), [1]);
    assert!(light_counts(0).is_empty());
    let per_mode = SCALING_SIZES.len() + SCALING_LEVELS.count() + 3;
    assert_eq!(rows.len(), 2 * per_mode, "two modes, three sweeps");
    let lights: Vec<usize> = rows
        .iter()
        .filter(|r| r.sweep == "lights" && r.shading == Shading::Exact)
        .map(|r| r.lights)
        .collect();
    assert_eq!(lights, [1, 2, 4]);
    let pixels: Vec<u64> = rows
        .iter()
        .filter(|r| r.sweep == "pixels" && r.shading == Shading::Exact)
        .map(|r| u64::from(r.width) * u64::from(r.height))
        .collect();
    assert_eq!(pixels, [16 * 12, 32 * 24, 64 * 48, 128 * 96]);
    let faces: Vec<usize> = rows
        .iter()
        .filter(|r| r.sweep == "faces" && r.shading == Shading::Gouraud)
        .map(|r| r.faces)
        .collect();
    assert_eq!(faces, [5, 20, 80, 320]);
    assert!(rows.iter().all(|r| r.time_s > 0.0));
}

#[test]
fn scaling_rows_render_only_the_sweeps_asked_for() {
    let scene = small_fig();
    let occluders = scanlux_render::occluders(&scene);
    let lights = plan_lights(&scene, &occluders);
    let rows = scaling_rows(&scene, &lights, 0.0, 1, &[Sweep::Lights]).unwrap();
    let seen: Vec<(&str, Shading, usize)> = rows
        .iter()
        .map(|r| (r.sweep, r.shading, r.lights))
        .collect();
    assert_eq!(
        seen,
        [
            ("lights", Shading::Exact, 1),
            ("lights", Shading::Exact, 2),
            ("lights", Shading::Exact, 4),
            ("lights", Shading::Gouraud, 1),
            ("lights", Shading::Gouraud, 2),
            ("lights", Shading::Gouraud, 4),
        ]
    );
    // Every row renders the unsplit scene.
    assert!(rows.iter().all(|r| r.faces == 5 && r.split == 1));
    let rows = scaling_rows(&scene, &lights, 0.0, 1, &[Sweep::Faces, Sweep::Pixels]).unwrap();
    assert!(rows.iter().all(|r| r.sweep != "lights"));
    assert_eq!(
        rows.len(),
        2 * (SCALING_SIZES.len() + SCALING_LEVELS.count())
    );
    for s in Sweep::ALL {
        assert_eq!(Sweep::from_name(s.name()), Some(s));
    }
    assert_eq!(Sweep::from_name("light"), None);
}
