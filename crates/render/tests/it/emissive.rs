//! An emissive glTF panel made a source by `[scene] emissive_luminance`
//! renders the same frame, bit for bit, as the same panel written as an
//! area `[[light]]` table over the same floor (its two triangles merged
//! into the rectangle they tile).

use scanlux_render::pipeline::render;
use scanlux_render::progress::Quiet;
use scanlux_render::settings::Shading;

use crate::common::{camera_lights, scene_at, scene_job};

/// The floor (material 0) and, with `panel`, a 1 × 2 m panel 3 m above it
/// facing down (material 1, emissiveFactor [1, 0.5, 0] × strength 4), as a
/// .gltf + .bin pair named `name` in `dir`.
fn write_gltf(dir: &std::path::Path, name: &str, panel: bool) {
    let floor = [
        [0.0f32, 0.0, 0.0],
        [0.0, 0.0, 4.0],
        [4.0, 0.0, 4.0],
        [0.0, 0.0, 0.0],
        [4.0, 0.0, 4.0],
        [4.0, 0.0, 0.0],
    ];
    let p = |x: f32, z: f32| [x, 3.0, z];
    let lamp = [
        p(1.5, 1.0),
        p(2.5, 1.0),
        p(2.5, 3.0),
        p(1.5, 1.0),
        p(2.5, 3.0),
        p(1.5, 3.0),
    ];
    let mut parts: Vec<(&str, &[[f32; 3]], usize)> = vec![("floor", &floor, 0)];
    if panel {
        parts.push(("panel", &lamp, 1));
    }
    let (mut bin, mut views, mut accessors, mut meshes, mut nodes) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (k, (mesh, pts, material)) in parts.iter().enumerate() {
        let offset = bin.len();
        bin.extend(pts.iter().flatten().flat_map(|c| c.to_le_bytes()));
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{}}}"#,
            pts.len() * 12
        ));
        let bound = |f: fn(f32, f32) -> f32| {
            (0..3)
                .map(|c| pts.iter().map(|q| q[c]).reduce(f).unwrap().to_string())
                .collect::<Vec<_>>()
                .join(",")
        };
        accessors.push(format!(
            r#"{{"bufferView":{k},"componentType":5126,"count":{},"type":"VEC3","min":[{}],"max":[{}]}}"#,
            pts.len(),
            bound(f32::min),
            bound(f32::max)
        ));
        meshes.push(format!(
            r#"{{"name":"{mesh}","primitives":[{{"attributes":{{"POSITION":{k}}},"material":{material}}}]}}"#
        ));
        nodes.push(format!(r#"{{"mesh":{k}}}"#));
    }
    let roots: Vec<String> = (0..nodes.len()).map(|i| i.to_string()).collect();
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"extensionsUsed":["KHR_materials_emissive_strength"],"scene":0,"scenes":[{{"nodes":[{}]}}],"nodes":[{}],"meshes":[{}],"accessors":[{}],"bufferViews":[{}],"buffers":[{{"byteLength":{},"uri":"{name}.bin"}}],"materials":[{{"name":"grey","pbrMetallicRoughness":{{"baseColorFactor":[0.5,0.5,0.5,1],"metallicFactor":0}}}},{{"name":"sign","emissiveFactor":[1,0.5,0],"extensions":{{"KHR_materials_emissive_strength":{{"emissiveStrength":4}}}},"pbrMetallicRoughness":{{"metallicFactor":0}}}}]}}"#,
        roots.join(","),
        nodes.join(","),
        meshes.join(","),
        accessors.join(","),
        views.join(","),
        bin.len()
    );
    std::fs::write(dir.join(format!("{name}.gltf")), json).unwrap();
    std::fs::write(dir.join(format!("{name}.bin")), bin).unwrap();
}

const CAMERA: &str = "[camera]\neye = [2, 1.5, 7]\nlook_at = [2, 1, 2]\nwidth = 64\nheight = 48\n";

#[test]
fn an_emissive_panel_renders_as_its_area_light_tables() {
    let d = tempfile::tempdir().unwrap();
    write_gltf(d.path(), "with_panel", true);
    write_gltf(d.path(), "floor", false);
    let emissive = d.path().join("emissive.toml");
    std::fs::write(
        &emissive,
        format!("[scene]\ngeometry = \"with_panel.gltf\"\nemissive_luminance = 250.0\n{CAMERA}"),
    )
    .unwrap();
    // Y([4, 2, 0]) = 2.2808, so 570.2 cd/m², tinted [4, 2, 0] / 2.2808.
    let (l, y) = (250.0 * 2.2808, 2.2808);
    let table = |v: &str| {
        format!(
            "[[light]]\nkind = \"area\"\nvertices = {v}\nluminance = {l:?}\ncolor = [{:?}, {:?}, 0.0]\n",
            4.0 / y,
            2.0 / y
        )
    };
    let tables = d.path().join("tables.toml");
    std::fs::write(
        &tables,
        format!(
            "[scene]\ngeometry = \"floor.gltf\"\n{CAMERA}{}",
            // The panel's two triangles share an edge: one convex source,
            // its outline from the first triangle's first vertex.
            table("[[1.5, 3, 1], [2.5, 3, 1], [2.5, 3, 3], [1.5, 3, 3]]")
        ),
    )
    .unwrap();
    for shading in [Shading::Exact, Shading::Gouraud] {
        let frame = |path: &std::path::Path| {
            let scene = scene_at(path.to_str().unwrap(), (64, 48));
            render(&scene_job(&scene, shading, 0.01, 0.0), &Quiet).0
        };
        let (a, b) = (frame(&emissive), frame(&tables));
        assert!(
            a.illuminance.iter().any(|&e| e > 0.0),
            "{shading:?}: the floor is lit"
        );
        assert_eq!(a.illuminance, b.illuminance, "{shading:?}");
        assert_eq!(a.luminance, b.luminance, "{shading:?}");
    }
}

/// A pixel centre on the edge where the floor meets a wall: the ray's
/// point on the floor's plane could lie a hair past the floor, beyond the
/// wall, where the panel is hidden (the shipped emissive room's bottom
/// corners at 320×240 were black in exact mode: pixels (16, 219) and
/// (303, 219), direct light 0 between neighbours of 19 and 27 lx·ρ/π).
/// Every pixel of the lower half sees the panel.
#[test]
fn pixels_on_an_edge_between_two_faces_are_lit_like_their_neighbours() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/emissive/scene.toml"
    );
    let scene = scene_at(path, (320, 240));
    // With shadows, as `scanlux render` has them: the wall hides the panel
    // from a point past it.
    let occluders = scanlux_render::occluders(&scene);
    let lights = camera_lights(&scene, &occluders);
    let mut job = scene_job(&scene, Shading::Exact, scene.tolerance, 0.0);
    job.lights = &lights;
    let (frame, _) = render(&job, &Quiet);
    let dark: Vec<(usize, usize)> = (120..240)
        .flat_map(|j| (0..320).map(move |i| (i, j)))
        .filter(|&(i, j)| frame.illuminance[j * 320 + i] <= 0.0)
        .collect();
    assert!(dark.is_empty(), "unlit pixels {dark:?}");
}
