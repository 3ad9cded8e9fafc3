//! Culling never changes the answer: plans against the unplanned path,
//! BVH against brute force, in rooms with clutter.

use crate::common::*;
use scanlux_geom::{DVec3, polygon};
use scanlux_visibility::{
    Acceleration, LitCone, Occluders, RegionShadow, SourceGeometry, SourcePlan, VisiblePart,
};

/// Answers must agree to rounding.
const SAME: f64 = 1e-12;

fn assert_same(a: &VisiblePart, b: &VisiblePart, what: &str) {
    match (a, b) {
        (VisiblePart::Whole(x), VisiblePart::Whole(y)) => assert_eq!(x, y, "{what}"),
        (VisiblePart::Intervals(x), VisiblePart::Intervals(y)) => {
            assert_eq!(x.len(), y.len(), "{what}: {x:?} vs {y:?}");
            for (p, q) in x.iter().zip(y) {
                assert!(
                    (p.0 - q.0).abs() <= SAME && (p.1 - q.1).abs() <= SAME,
                    "{what}: {x:?} vs {y:?}"
                );
            }
        }
        (VisiblePart::Pieces(x), VisiblePart::Pieces(y)) => {
            let ax: f64 = x.iter().map(|p| polygon::area(p)).sum();
            let ay: f64 = y.iter().map(|p| polygon::area(p)).sum();
            assert!(
                (ax - ay).abs() <= SAME * ax.max(1.0),
                "{what}: area {ax} vs {ay}"
            );
        }
        _ => panic!("{what}: different kinds {a:?} vs {b:?}"),
    }
}

fn sources() -> Vec<(SourceGeometry, Option<LitCone>)> {
    vec![
        (
            SourceGeometry::Linear {
                a: DVec3::new(2.0, 2.85, 3.0),
                b: DVec3::new(7.0, 2.85, 3.5),
            },
            None,
        ),
        (
            SourceGeometry::Area(vec![
                DVec3::new(4.0, 2.9, 5.0),
                DVec3::new(5.2, 2.9, 5.0),
                DVec3::new(5.2, 2.9, 6.0),
                DVec3::new(4.0, 2.9, 6.0),
            ]),
            None,
        ),
        (
            SourceGeometry::Point(DVec3::new(6.0, 2.8, 2.0)),
            Some(LitCone {
                axis: DVec3::NEG_Y,
                half_angle: 50f64.to_radians(),
            }),
        ),
        // A wall-washer: a linear source crossing the planes of the clutter.
        (
            SourceGeometry::Linear {
                a: DVec3::new(0.3, 0.5, 1.0),
                b: DVec3::new(0.3, 2.5, 7.0),
            },
            None,
        ),
    ]
}

#[test]
fn plans_give_the_same_answers_as_the_unplanned_and_brute_force_paths() {
    let mut rng = Rng::new(2024);
    let faces = room(&mut rng, DVec3::new(10.0, 3.0, 8.0), 1.0, 25);
    let occ = Occluders::new(faces.clone());
    let brute = Occluders::with_acceleration(faces.clone(), Acceleration::BruteForce);
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    let mut total = scanlux_visibility::PlanStats::default();
    for (k, (source, cone)) in sources().into_iter().enumerate() {
        let plan = SourcePlan::new(&occ, source.clone(), &normals, cone);
        for q in 0..600 {
            let face = (rng.next_u64() as usize % faces.len()) as u32;
            let p = point_on(&mut rng, &faces[face as usize]);
            let n = normals[face as usize];
            let planned = plan.visible_part(face, p, n);
            let unplanned = occ.visible_part(p, n, &source, Some(face));
            let reference = brute.visible_part(p, n, &source, Some(face));
            let what = format!("source {k} query {q} face {face}");
            // Outside a lit cone the plan says "dark": no light arrives
            // (I(θ) = 0) whatever the geometry says.
            if let (Some(c), SourceGeometry::Point(s)) = (cone, &source)
                && planned == VisiblePart::Whole(false)
                && unplanned == VisiblePart::Whole(true)
            {
                let angle = scanlux_geom::angle_between(c.axis, p - *s);
                assert!(angle >= c.half_angle, "{what}: culled inside the cone");
                continue;
            }
            assert_same(&planned, &unplanned, &what);
            assert_same(&planned, &reference, &what);
        }
        let s = plan.stats();
        assert_eq!(s.queries, 600);
        assert_eq!(
            s.queries_fallback, 0,
            "receivers on their faces stay on plan"
        );
        assert_eq!(
            s.queries_unlit
                + s.queries_unoccluded
                + s.queries_umbra_face
                + s.queries_umbra
                + s.queries_exact,
            s.queries
        );
        total = total.merged(s);
    }
    eprintln!("room with clutter, 4 sources:\n{total}");
    assert!(total.faces_source_behind > 0 && total.faces_outside_cone > 0);
    assert!(total.faces_without_occluders > 0 && total.faces_source_split > 0);
    assert!(total.faces_in_umbra > 0 && total.queries_umbra_face > 0);
}

#[test]
fn off_plan_receivers_fall_back_to_the_exact_path() {
    let mut rng = Rng::new(9);
    let faces = room(&mut rng, DVec3::new(6.0, 3.0, 5.0), 1.5, 6);
    let occ = Occluders::new(faces.clone());
    let source = SourceGeometry::Linear {
        a: DVec3::new(1.0, 2.8, 2.0),
        b: DVec3::new(5.0, 2.8, 2.5),
    };
    let plan = SourcePlan::new(&occ, source.clone(), &[], None);
    // The floor tile 0 seen from below (wrong side) and a point off the face.
    let p = point_on(&mut rng, &faces[0]);
    let n = normal_of(&faces[0]);
    assert_same(
        &plan.visible_part(0, p, -n),
        &occ.visible_part(p, -n, &source, Some(0)),
        "flipped",
    );
    let off = p + DVec3::new(0.0, 1.0, 0.0);
    assert_same(
        &plan.visible_part(0, off, n),
        &occ.visible_part(off, n, &source, Some(0)),
        "off",
    );
    assert_eq!(plan.stats().queries_fallback, 2);
    // Planned from below, every floor tile is unlit; asked from above, the
    // plan must not answer "dark".
    let down: Vec<DVec3> = faces.iter().map(|f| -normal_of(f)).collect();
    let below = SourcePlan::new(&occ, source.clone(), &down, None);
    assert!(below.face_unlit(0));
    let part = below.visible_part(0, p, n);
    assert_same(
        &part,
        &occ.visible_part(p, n, &source, Some(0)),
        "planned other side",
    );
    assert!(!part.is_dark());
    assert_eq!(below.stats().queries_fallback, 1);
}

#[test]
fn occluders_and_plans_can_be_shared_between_threads() {
    fn shared<T: Send + Sync>() {}
    shared::<Occluders>();
    shared::<SourcePlan<'static>>();
}

#[test]
fn plans_do_not_depend_on_the_thread_count() {
    let mut rng = Rng::new(123);
    let faces = room(&mut rng, DVec3::new(8.0, 3.0, 6.0), 1.0, 15);
    let occ = Occluders::new(faces.clone());
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    let receivers: Vec<(u32, DVec3)> = (0..300)
        .map(|_| {
            let f = (rng.next_u64() as usize % faces.len()) as u32;
            (f, point_on(&mut rng, &faces[f as usize]))
        })
        .collect();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut out = Vec::new();
            for (source, cone) in sources() {
                let plan = SourcePlan::new(&occ, source, &normals, cone);
                for &(f, p) in &receivers {
                    out.push(format!(
                        "{:?}",
                        plan.visible_part(f, p, normals[f as usize])
                    ));
                }
                out.push(format!("{:?}", plan.stats()));
            }
            out
        })
    };
    assert_eq!(run(1), run(2));
}

/// A plan plans only the faces it is asked about: queries on three faces of
/// a room plan those three (blocks of consecutive faces planned the
/// neighbours too), and asking again plans nothing more.
#[test]
fn a_plan_plans_only_the_faces_it_is_asked_about() {
    let mut rng = Rng::new(321);
    let faces = room(&mut rng, DVec3::new(8.0, 3.0, 6.0), 1.0, 15);
    assert!(faces.len() > 40, "{} faces", faces.len());
    let occ = Occluders::new(faces.clone());
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    for (source, cone) in sources() {
        let plan = SourcePlan::new(&occ, source, &normals, cone);
        assert_eq!(plan.stats().faces, 0);
        for round in 0..2 {
            for f in [0u32, 1, 17] {
                let p = point_on(&mut rng, &faces[f as usize]);
                plan.visible_part(f, p, normals[f as usize]);
            }
            assert_eq!(plan.stats().faces, 3, "round {round}");
        }
    }
}

/// Everything a plan tells about every face (decisions, candidate counts,
/// answers at receivers, region answers) and its counts, as text.
fn describe(
    plan: &SourcePlan<'_>,
    faces: &[Vec<DVec3>],
    probes: &[(u32, DVec3)],
    normals: &[DVec3],
) -> Vec<String> {
    let mut out: Vec<String> = (0..faces.len() as u32)
        .map(|f| {
            format!(
                "{f}: unlit {} candidates {:?} region {:?}",
                plan.face_unlit(f),
                plan.candidate_count(f),
                plan.region_shadow(f, &faces[f as usize])
            )
        })
        .collect();
    for &(f, p) in probes {
        out.push(format!(
            "{:?}",
            plan.visible_part(f, p, normals[f as usize])
        ));
    }
    out.push(format!("{:?}", plan.stats()));
    out
}

#[test]
fn plans_built_together_do_not_depend_on_the_thread_count() {
    // More faces than one block, so several (source, block) jobs run at once;
    // every plan of `new_many` equals the one `new` builds alone, for 1 and
    // 2 threads.
    let mut rng = Rng::new(321);
    let faces = room(&mut rng, DVec3::new(12.0, 3.0, 9.0), 0.5, 200);
    assert!(faces.len() > 2048, "{} faces", faces.len());
    let occ = Occluders::new(faces.clone());
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    let probes: Vec<(u32, DVec3)> = (0..300)
        .map(|_| {
            let f = (rng.next_u64() as usize % faces.len()) as u32;
            (f, point_on(&mut rng, &faces[f as usize]))
        })
        .collect();
    let mut all = sources();
    all.push((SourceGeometry::Directional(DVec3::new(0.3, 1.0, 0.2)), None));
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let together = SourcePlan::new_many(&occ, all.clone(), &normals);
            assert_eq!(together.len(), all.len());
            let mut out = Vec::new();
            for (plan, (source, cone)) in together.iter().zip(&all) {
                let alone = SourcePlan::new(&occ, source.clone(), &normals, *cone);
                let a = describe(plan, &faces, &probes, &normals);
                let b = describe(&alone, &faces, &probes, &normals);
                assert_eq!(a, b, "new_many vs new, {threads} threads");
                out.extend(a);
            }
            out
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn a_tilted_receiver_normal_is_not_answered_from_the_face_plan() {
    // A floor square (normal +y) and a point source just below the floor's
    // plane, far to the side: the plan finds the face unlit. A receiver on
    // the floor whose normal leans toward the source does see it (there is
    // no occluder); the plan must not answer it as its face.
    let floor = vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::new(1.0, 0.0, 0.0),
    ];
    let occ = Occluders::new(vec![floor]);
    let sources = [
        SourceGeometry::Point(DVec3::new(5.0, -0.1, 0.5)),
        SourceGeometry::Linear {
            a: DVec3::new(5.0, -0.1, 0.0),
            b: DVec3::new(5.0, -0.1, 1.0),
        },
    ];
    let p = DVec3::new(0.5, 0.0, 0.5);
    let n = DVec3::new(0.5, 1.0, 0.0).normalize();
    for source in sources {
        let plan = SourcePlan::new(&occ, source.clone(), &[DVec3::Y], None);
        assert!(plan.face_unlit(0));
        let planned = plan.visible_part(0, p, n);
        let direct = occ.visible_part(p, n, &source, Some(0));
        assert!(!direct.is_dark(), "{source:?}");
        assert_same(&planned, &direct, &format!("{source:?}"));
    }
}

#[test]
fn region_answers_hold_at_every_point_of_the_region() {
    // Random triangles inside random faces of a cluttered room: wherever the
    // plan says `Dark` or `Unoccluded`, the brute-force path must agree at
    // every sample point of the triangle (`Partial` promises nothing).
    // Tiled faces (short candidate lists, scanned) and large untiled faces
    // under heavy clutter (lists longer than a query scans: the region test
    // asks the BVH instead).
    let mut rng = Rng::new(77);
    let mut counts = [0usize; 3];
    let mut long_settled = 0;
    let mut narrowed_settled = 0;
    for (tile, clutter) in [(1.0, 25), (20.0, 60)] {
        let faces = room(&mut rng, DVec3::new(10.0, 3.0, 8.0), tile, clutter);
        let occ = Occluders::new(faces.clone());
        let brute = Occluders::with_acceleration(faces.clone(), Acceleration::BruteForce);
        let nothing = Occluders::new(Vec::new());
        let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
        let mut all = sources();
        all.push((SourceGeometry::Directional(DVec3::new(0.3, 1.0, 0.2)), None));
        for (k, (source, cone)) in all.into_iter().enumerate() {
            let plan = SourcePlan::new(&occ, source.clone(), &normals, cone);
            for q in 0..150 {
                // With untiled faces, the room's shell (floor, ceiling,
                // walls: the long lists) every other region.
                let face = if tile > 1.0 && q % 2 == 0 {
                    (q / 2 % 6) as u32
                } else {
                    (rng.next_u64() as usize % faces.len()) as u32
                };
                let poly = &faces[face as usize];
                // Small and large regions alike.
                let shrink = [1.0, 0.3, 0.05][q % 3];
                let c = point_on(&mut rng, poly);
                let region: Vec<DVec3> = (0..3)
                    .map(|_| c + (point_on(&mut rng, poly) - c) * shrink)
                    .collect();
                let n = normals[face as usize];
                let test = plan.region_test(face, &region, None);
                let answer = test.shadow;
                assert_eq!(answer, plan.region_shadow(face, &region));
                counts[answer as usize] += 1;
                if answer != RegionShadow::Partial
                    && plan.candidate_count(face).is_some_and(|c| c > 48)
                {
                    long_settled += 1;
                }
                let mut checks = vec![(region.clone(), answer, "")];
                // A partial answer's narrowed list, given to a test of a
                // part of the region, must keep that test certain.
                if let Some(near) = &test.near {
                    let m = |i: usize| region[0] + (region[i] - region[0]) * 0.5;
                    let part = vec![region[0], m(1), m(2)];
                    let narrowed = plan.region_test(face, &part, Some(near)).shadow;
                    // The list is what the test scans: an empty one leaves
                    // nothing that could shadow the part.
                    let none = plan.region_test(face, &part, Some(&[])).shadow;
                    assert_eq!(none, RegionShadow::Unoccluded, "source {k} region {q}");
                    if narrowed != RegionShadow::Partial {
                        narrowed_settled += 1;
                    }
                    checks.push((part, narrowed, " (narrowed)"));
                }
                for (region, answer, how) in checks {
                    for s in 0..30 {
                        let (mut u, mut v) = (rng.f(), rng.f());
                        if u + v > 1.0 {
                            (u, v) = (1.0 - u, 1.0 - v);
                        }
                        let p =
                            region[0] + (region[1] - region[0]) * u + (region[2] - region[0]) * v;
                        let what = format!(
                            "source {k} region {q}{how} face {face} sample {s}: {answer:?}"
                        );
                        let truth = brute.visible_part(p, n, &source, Some(face));
                        match answer {
                            RegionShadow::Dark => {
                                let outside_cone = match (cone, &source) {
                                    (Some(c), SourceGeometry::Point(s)) => {
                                        scanlux_geom::angle_between(c.axis, p - *s) >= c.half_angle
                                    }
                                    _ => false,
                                };
                                assert!(truth.is_dark() || outside_cone, "{what}: {truth:?}");
                            }
                            RegionShadow::Unoccluded => {
                                let free = nothing.visible_part(p, n, &source, None);
                                assert_same(&truth, &free, &what);
                            }
                            RegionShadow::Partial => {}
                        }
                    }
                }
            }
        }
    }
    eprintln!(
        "dark / unoccluded / partial regions: {counts:?}, {long_settled} settled on long lists, \
         {narrowed_settled} parts settled from a narrowed list"
    );
    // The answers are informative, not all `Partial`.
    assert!(counts[0] > 50 && counts[1] > 50, "{counts:?}");
    assert!(
        long_settled > 20,
        "{long_settled} regions of long-list faces settled"
    );
    assert!(
        narrowed_settled > 20,
        "{narrowed_settled} parts settled from a narrowed list"
    );
}

#[test]
fn regions_off_their_face_are_partial() {
    let mut rng = Rng::new(5);
    let faces = room(&mut rng, DVec3::new(6.0, 3.0, 5.0), 1.5, 6);
    let occ = Occluders::new(faces.clone());
    let source = SourceGeometry::Point(DVec3::new(3.0, 2.9, 2.5));
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    let plan = SourcePlan::new(&occ, source, &normals, None);
    let lifted: Vec<DVec3> = faces[0].iter().map(|&p| p + DVec3::Y * 0.5).collect();
    assert_eq!(plan.region_shadow(0, &lifted), RegionShadow::Partial);
    assert_eq!(plan.region_shadow(0, &faces[0][..2]), RegionShadow::Partial);
    assert_eq!(plan.region_shadow(9999, &faces[0]), RegionShadow::Partial);
}

#[test]
fn occluders_touching_the_hull_are_dropped_without_changing_answers() {
    // A box on a floor, and sources lying exactly in the planes of its
    // faces (a tube along its top face's plane, a panel in its side's
    // plane, a point on its top plane): the box's faces then only touch the
    // hull of a floor face and the source, and the plan drops them. Every
    // answer must still equal the brute-force one.
    let mut faces = box_faces(DVec3::new(0.0, -1.0, 0.0), DVec3::new(6.0, 0.0, 6.0));
    faces.retain(|f| normal_of(f).y > 0.5); // the floor: the box's top face
    let floor = faces.len();
    faces.extend(box_faces(
        DVec3::new(2.0, 0.0, 2.0),
        DVec3::new(3.0, 1.0, 3.0),
    ));
    let occ = Occluders::new(faces.clone());
    let brute = Occluders::with_acceleration(faces.clone(), Acceleration::BruteForce);
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    let sources = [
        SourceGeometry::Linear {
            a: DVec3::new(1.0, 1.0, 4.0),
            b: DVec3::new(5.0, 1.0, 4.5),
        },
        SourceGeometry::Area(vec![
            DVec3::new(3.0, 0.2, 2.2),
            DVec3::new(3.0, 0.2, 2.8),
            DVec3::new(3.0, 0.8, 2.8),
            DVec3::new(3.0, 0.8, 2.2),
        ]),
        SourceGeometry::Point(DVec3::new(4.0, 1.0, 1.0)),
    ];
    let mut rng = Rng::new(31);
    for (k, source) in sources.into_iter().enumerate() {
        let plan = SourcePlan::new(&occ, source.clone(), &normals, None);
        for q in 0..400 {
            let face = (rng.next_u64() as usize % faces.len()) as u32;
            let p = point_on(&mut rng, &faces[face as usize]);
            let n = normals[face as usize];
            let what = format!("source {k} query {q} face {face} (floor faces: {floor})");
            assert_same(
                &plan.visible_part(face, p, n),
                &brute.visible_part(p, n, &source, Some(face)),
                &what,
            );
        }
    }
}

/// `faces_crossing_hull` lists a blocker between two patches (in both
/// acceleration modes) and never an ignored face or one that only touches
/// the hull; the BVH drops a face far from the hull.
#[test]
fn faces_crossing_hull_lists_blockers_only() {
    let quad = |z: f64, x0: f64, s: f64| {
        vec![
            DVec3::new(x0, 0.0, z),
            DVec3::new(x0 + s, 0.0, z),
            DVec3::new(x0 + s, s, z),
            DVec3::new(x0, s, z),
        ]
    };
    // 0: bottom patch, 1: top patch, 2: blocker between, 3: far away,
    // 4: a wall touching the hull along its side x = 0.
    let faces = vec![
        quad(0.0, 0.0, 1.0),
        quad(2.0, 0.0, 1.0),
        quad(1.0, 0.25, 0.5),
        quad(1.0, 10.0, 1.0),
        vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 2.0),
            DVec3::new(0.0, 0.0, 2.0),
        ],
    ];
    let mut hull = faces[0].clone();
    hull.extend_from_slice(&faces[1]);
    for mode in [Acceleration::Bvh, Acceleration::BruteForce] {
        let occ = Occluders::with_acceleration(faces.clone(), mode);
        let listed = occ.faces_crossing_hull(&hull, &[0, 1]);
        // Brute force may keep a far face whose plane cuts the hull.
        match mode {
            Acceleration::Bvh => assert_eq!(listed, vec![2]),
            Acceleration::BruteForce => assert_eq!(listed, vec![2, 3]),
        }
        assert!(!occ.faces_crossing_hull(&hull, &[0, 1, 2]).contains(&2));
        // The patches themselves only touch the hull (their planes support it).
        assert!(!occ.faces_crossing_hull(&hull, &[]).contains(&0));
    }
}

#[test]
fn region_lists_and_region_tests_give_the_per_receiver_answers_bit_for_bit() {
    // Large untiled faces under heavy clutter, so their plans list far more
    // candidates than a query scans, and clusters of receivers (as a pixel
    // tile sees them) that share one region list.
    // The densest room makes tiles whose narrowed lists are too long to
    // scan (more than 512 entries), which are split in halves.
    let mut rng = Rng::new(77);
    let mut used = 0;
    let mut settled = [0u64; 2];
    let mut splits = 0;
    for clutter in [60, 240, 960] {
        let faces = room(&mut rng, DVec3::new(10.0, 3.0, 8.0), 20.0, clutter);
        let occ = Occluders::new(faces.clone());
        let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
        for (k, (source, cone)) in sources().into_iter().enumerate() {
            let plan = SourcePlan::new(&occ, source.clone(), &normals, cone);
            for q in 0..200 {
                // The room's shell (floor, ceiling, walls) first, then any face.
                let face = if q % 2 == 0 {
                    (q / 2 % 6) as u32
                } else {
                    (rng.next_u64() as usize % faces.len()) as u32
                };
                let poly = &faces[face as usize];
                let centre = point_on(&mut rng, poly);
                let spread = rng.range(0.01, 0.5);
                let points: Vec<DVec3> = (0..32)
                    .map(|_| centre + (point_on(&mut rng, poly) - centre) * spread)
                    .collect();
                let n = normals[face as usize];
                let region = plan.region_candidates(face, &points);
                used += usize::from(region.is_some());
                let parts = plan.visible_parts(face, n, &points);
                for (i, &p) in points.iter().enumerate() {
                    let own = plan.visible_part(face, p, n);
                    let what = format!("source {k} cluster {q} point {i} face {face}");
                    assert_eq!(
                        plan.visible_part_in(face, p, n, region.as_deref()),
                        own,
                        "{what}"
                    );
                    assert_eq!(parts[i], own, "{what} (visible_parts)");
                }
            }
            let stats = plan.stats();
            settled[0] += stats.queries_unoccluded_region;
            settled[1] += stats.queries_umbra_region;
            splits += stats.region_splits;
        }
    }
    assert!(used > 50, "region lists were used {used} times");
    // Clusters whose narrowed list was too long were split in halves (each
    // tested against that list), and still gave every receiver its answer.
    eprintln!("region lists used {used} times, {splits} clusters split, settled {settled:?}");
    assert!(splits > 20, "{splits} clusters split");
    // Whole clusters were settled by one region test, both ways, and still
    // gave every receiver its own answer.
    assert!(
        settled.iter().all(|&c| c >= 32),
        "receivers settled by region tests (unoccluded, umbra): {settled:?}"
    );
}

#[test]
fn a_crowded_face_keeps_no_list_and_answers_as_the_unplanned_path() {
    // The shell of a room under heavy clutter: the floor's candidates run
    // far past what a query scans (48), so its plan stops looking at 49
    // (its recorded count) and keeps none; every answer on it is still the
    // unplanned path's, bit for bit.
    let mut rng = Rng::new(4242);
    let faces = room(&mut rng, DVec3::new(10.0, 3.0, 8.0), 20.0, 60);
    let occ = Occluders::new(faces.clone());
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    let mut crowded = 0;
    for (k, (source, cone)) in sources().into_iter().enumerate() {
        let plan = SourcePlan::new(&occ, source.clone(), &normals, cone);
        for face in 0..6u32 {
            if plan.candidate_count(face) != Some(49) {
                continue;
            }
            crowded += 1;
            let n = normals[face as usize];
            for q in 0..200 {
                let p = point_on(&mut rng, &faces[face as usize]);
                let planned = plan.visible_part(face, p, n);
                let unplanned = occ.visible_part(p, n, &source, Some(face));
                assert_eq!(planned, unplanned, "source {k} face {face} query {q}");
            }
        }
    }
    assert!(crowded >= 3, "{crowded} crowded (face, source) pairs");
}
