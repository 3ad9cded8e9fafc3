//! glTF as tools write it: KHR_mesh_quantization, sparse accessors, one mesh
//! under several nodes, EXT_mesh_gpu_instancing, non-default scenes, the
//! file's own camera, and the refusal of compressed geometry.
//!
//! The files are built here from analytic geometry (a grid of points whose
//! coordinates are fractions of the room size that no integer grid
//! represents exactly), in the style of `generate.rs`, so the expected world
//! positions are known independently of the loader.

use std::path::Path;

use scanlux_geom::DVec3;
use scanlux_scene::{Loaded, Scene, SceneError};

// glTF component types (§3.6.2.2).
const BYTE: u32 = 5120;
const UNSIGNED_BYTE: u32 = 5121;
const SHORT: u32 = 5122;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const FLOAT: u32 = 5126;

/// A glTF under construction: one binary buffer and JSON arrays.
#[derive(Default)]
pub struct Builder {
    pub bin: Vec<u8>,
    pub views: Vec<String>,
    pub accessors: Vec<String>,
    pub meshes: Vec<String>,
    pub nodes: Vec<String>,
    pub scenes: Vec<String>,
    pub cameras: Vec<String>,
    pub required: Vec<&'static str>,
}

impl Builder {
    /// Appends `bytes` as a buffer view (4-byte aligned); returns its index.
    pub fn view(&mut self, bytes: &[u8], stride: Option<usize>) -> usize {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        let stride = stride.map_or(String::new(), |s| format!(r#","byteStride":{s}"#));
        self.views.push(format!(
            r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{}{stride}}}"#,
            bytes.len()
        ));
        self.views.len() - 1
    }

    /// Adds an accessor (raw JSON fields after `bufferView`); returns its index.
    pub fn accessor(&mut self, json: String) -> usize {
        self.accessors.push(json);
        self.accessors.len() - 1
    }

    /// A mesh of one TRIANGLES primitive; returns its index.
    pub fn mesh(&mut self, name: &str, position: usize, indices: Option<usize>) -> usize {
        let idx = indices.map_or(String::new(), |i| format!(r#","indices":{i}"#));
        self.meshes.push(format!(
            r#"{{"name":"{name}","primitives":[{{"attributes":{{"POSITION":{position}}}{idx},"mode":4}}]}}"#
        ));
        self.meshes.len() - 1
    }

    /// The .gltf JSON with the buffer as `uri`.
    pub fn json(&self, uri: &str) -> String {
        let scenes = if self.scenes.is_empty() {
            let roots: Vec<String> = (0..self.nodes.len()).map(|i| i.to_string()).collect();
            format!(r#"[{{"nodes":[{}]}}]"#, roots.join(","))
        } else {
            format!("[{}]", self.scenes.join(","))
        };
        let req: Vec<String> = self.required.iter().map(|r| format!("\"{r}\"")).collect();
        let req = req.join(",");
        let cameras = if self.cameras.is_empty() {
            String::new()
        } else {
            format!(r#","cameras":[{}]"#, self.cameras.join(","))
        };
        format!(
            r#"{{"asset":{{"version":"2.0","generator":"scanlux test builder"}},"extensionsUsed":[{req}],"extensionsRequired":[{req}],"scene":0,"scenes":{scenes},"nodes":[{}],"meshes":[{}],"accessors":[{}],"bufferViews":[{}],"buffers":[{{"byteLength":{},"uri":"{uri}"}}]{cameras}}}"#,
            self.nodes.join(","),
            self.meshes.join(","),
            self.accessors.join(","),
            self.views.join(","),
            self.bin.len()
        )
    }

    /// Writes `name.gltf` + `name.bin` into `dir`; returns the .gltf name.
    pub fn write(&self, dir: &Path, name: &str) -> String {
        let bin = format!("{name}.bin");
        std::fs::write(dir.join(&bin), &self.bin).unwrap();
        let gltf = format!("{name}.gltf");
        std::fs::write(dir.join(&gltf), self.json(&bin)).unwrap();
        gltf
    }
}

/// A scene file loading `geometry` with one light and `extra` TOML.
pub fn load(dir: &Path, geometry: &str, extra: &str) -> Result<Loaded<Scene>, SceneError> {
    let toml = format!(
        "[scene]\ngeometry = \"{geometry}\"\n{extra}\n[[light]]\nkind = \"point\"\nposition = [1, 20, 1]\nintensity = 1.0\n"
    );
    Scene::from_toml_str(&toml, &dir.join("s.toml"))
}

/// Room size of the test grid, metres.
const SIZE: DVec3 = DVec3::new(5.0, 3.0, 6.0);
/// Grid divisions: 7 along x and 11 along z, so the vertex coordinates
/// (5·i/7, 6·k/11) fall between the points of every integer grid used.
const NX: usize = 7;
const NZ: usize = 11;

/// The analytic grid: a sloped plane y = 3·(i/7 + k/11)/2 over the floor,
/// vertices row by row, in metres.
fn grid_points() -> Vec<DVec3> {
    let mut v = Vec::new();
    for k in 0..=NZ {
        for i in 0..=NX {
            let (u, w) = (i as f64 / NX as f64, k as f64 / NZ as f64);
            v.push(DVec3::new(SIZE.x * u, SIZE.y * (u + w) / 2.0, SIZE.z * w));
        }
    }
    v
}

/// Two triangles per grid cell, counter-clockwise seen from above.
fn grid_indices() -> Vec<u32> {
    let row = (NX + 1) as u32;
    let mut t = Vec::new();
    for k in 0..NZ as u32 {
        for i in 0..NX as u32 {
            let a = k * row + i;
            let (b, c, d) = (a + 1, a + row + 1, a + row);
            t.extend_from_slice(&[a, d, c, a, c, b]);
        }
    }
    t
}

fn u32_bytes(v: &[u32]) -> Vec<u8> {
    v.iter().flat_map(|i| i.to_le_bytes()).collect()
}

/// One quantized encoding of the grid positions.
struct Encoding {
    name: &'static str,
    component: u32,
    normalized: bool,
    /// Largest integer (the grid's [0, 1] maps to 0..=max, or to −max..=max
    /// when `centred`).
    max: f64,
    /// Whether the integer range is centred on zero (signed types).
    centred: bool,
    /// Component size, bytes.
    size: usize,
}

const ENCODINGS: [Encoding; 5] = [
    Encoding {
        name: "u16 normalized",
        component: UNSIGNED_SHORT,
        normalized: true,
        max: 65535.0,
        centred: false,
        size: 2,
    },
    Encoding {
        name: "i16 normalized",
        component: SHORT,
        normalized: true,
        max: 32767.0,
        centred: true,
        size: 2,
    },
    Encoding {
        name: "u16 integer",
        component: UNSIGNED_SHORT,
        normalized: false,
        max: 16383.0,
        centred: false,
        size: 2,
    },
    Encoding {
        name: "u8 normalized",
        component: UNSIGNED_BYTE,
        normalized: true,
        max: 255.0,
        centred: false,
        size: 1,
    },
    Encoding {
        name: "i8 integer",
        component: BYTE,
        normalized: false,
        max: 127.0,
        centred: true,
        size: 1,
    },
];

/// A glTF of the grid with positions in `enc` (None: f32) and the node
/// transform that dequantizes them, as gltfpack writes it: normalized or
/// integer components, a node scale of size / max (integer) or size
/// (normalized), and, for a centred range, a translation of half the size.
fn grid_gltf(enc: Option<&Encoding>) -> Builder {
    let pts = grid_points();
    let mut b = Builder::default();
    let (pos, node) = match enc {
        None => {
            let bytes: Vec<u8> = pts
                .iter()
                .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
                .flat_map(f32::to_le_bytes)
                .collect();
            let v = b.view(&bytes, None);
            let a = b.accessor(format!(
                r#"{{"bufferView":{v},"componentType":{FLOAT},"count":{},"type":"VEC3","min":[0,0,0],"max":[5,3,6]}}"#,
                pts.len()
            ));
            (a, r#"{"mesh":0}"#.to_owned())
        }
        Some(e) => {
            b.required.push("KHR_mesh_quantization");
            // Vertex attributes are 4-byte aligned: pad each VEC3 element.
            let stride = (3 * e.size).next_multiple_of(4);
            let mut bytes = Vec::new();
            let (mut lo, mut hi) = ([i64::MAX; 3], [i64::MIN; 3]);
            for p in &pts {
                let unit = p / SIZE; // in [0, 1]
                for (c, u) in unit.to_array().into_iter().enumerate() {
                    let q = if e.centred {
                        ((2.0 * u - 1.0) * e.max).round()
                    } else {
                        (u * e.max).round()
                    } as i64;
                    lo[c] = lo[c].min(q);
                    hi[c] = hi[c].max(q);
                    bytes.extend_from_slice(&q.to_le_bytes()[..e.size]);
                }
                bytes.resize(bytes.len() + stride - 3 * e.size, 0);
            }
            let v = b.view(&bytes, Some(stride));
            let a = b.accessor(format!(
                r#"{{"bufferView":{v},"componentType":{},"normalized":{},"count":{},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}}"#,
                e.component,
                e.normalized,
                pts.len(),
                lo[0],
                lo[1],
                lo[2],
                hi[0],
                hi[1],
                hi[2]
            ));
            // Model = node_scale · q (+ translation): undo the encoding.
            let per_unit = if e.normalized { 1.0 } else { e.max };
            let (scale, shift) = if e.centred {
                (SIZE / (2.0 * per_unit), SIZE / 2.0)
            } else {
                (SIZE / per_unit, DVec3::ZERO)
            };
            let node = format!(
                r#"{{"mesh":0,"translation":[{},{},{}],"scale":[{},{},{}]}}"#,
                shift.x, shift.y, shift.z, scale.x, scale.y, scale.z
            );
            (a, node)
        }
    };
    let iv = b.view(&u32_bytes(&grid_indices()), None);
    let ia = b.accessor(format!(
        r#"{{"bufferView":{iv},"componentType":{UNSIGNED_INT},"count":{},"type":"SCALAR"}}"#,
        grid_indices().len()
    ));
    b.mesh("grid", pos, Some(ia));
    b.nodes.push(node);
    b
}

/// World positions of the first mesh.
fn positions(s: &Scene) -> &[DVec3] {
    &s.meshes[0].positions
}

#[test]
fn quantized_positions_match_the_float_grid_within_half_a_step() {
    let d = tempfile::tempdir().unwrap();
    let f = grid_gltf(None).write(d.path(), "float");
    let float = load(d.path(), &f, "").unwrap().value;
    let exact = grid_points();
    // f32 storage: within 1 ulp of 6 m (4.8e-7 m) of the analytic points.
    for (p, e) in positions(&float).iter().zip(&exact) {
        assert!((*p - *e).abs().max_element() < 1e-6, "{p} vs {e}");
    }
    for enc in &ENCODINGS {
        let name = enc.name.replace(' ', "_");
        let q = grid_gltf(Some(enc)).write(d.path(), &name);
        let loaded = load(d.path(), &q, "").unwrap_or_else(|e| panic!("{}: {e}", enc.name));
        let s = loaded.value;
        assert_eq!(s.face_count(), float.face_count(), "{}", enc.name);
        // The bound: rounding to the nearest integer moves a coordinate by
        // at most half a quantization step, step = extent / (number of
        // intervals): size / max, or size / (2·max) for a centred range;
        // plus f32 rounding of the node scale (2⁻²⁴ relative).
        let steps = if enc.centred {
            SIZE / (2.0 * enc.max)
        } else {
            SIZE / enc.max
        };
        let bound = steps / 2.0 + SIZE * 2f64.powi(-23);
        let mut worst = DVec3::ZERO;
        for (p, e) in positions(&s).iter().zip(&exact) {
            let err = (*p - *e).abs();
            worst = worst.max(err);
            assert!(
                err.cmple(bound).all(),
                "{}: {p} vs {e}: error {err} over {bound}",
                enc.name
            );
        }
        // The grid really is off the integer lattice: the error is not zero.
        assert!(worst.max_element() > 0.0, "{}", enc.name);
    }
}

#[test]
fn unknown_required_extensions_are_refused_by_name() {
    let d = tempfile::tempdir().unwrap();
    let mut b = grid_gltf(Some(&ENCODINGS[0]));
    b.required.push("KHR_materials_volume_scatter_unknown");
    let f = b.write(d.path(), "unknown");
    let e = load(d.path(), &f, "").unwrap_err().to_string();
    assert!(
        e.contains("unknown.gltf")
            && e.contains("KHR_materials_volume_scatter_unknown")
            && e.contains("KHR_mesh_quantization"),
        "{e}"
    );
    assert_eq!(e.lines().count(), 1, "{e}");
}

#[test]
fn compressed_geometry_is_refused_in_one_line_with_the_command_to_run() {
    let d = tempfile::tempdir().unwrap();
    for (ext, command) in [
        (
            "KHR_draco_mesh_compression",
            "npx @gltf-transform/cli copy in.glb out.glb",
        ),
        ("EXT_meshopt_compression", "gltfpack -i in.glb -o out.glb"),
    ] {
        let mut b = grid_gltf(None);
        b.required.push(ext);
        let f = b.write(d.path(), "c");
        let e = load(d.path(), &f, "").unwrap_err();
        let t = e.to_string();
        assert!(matches!(e, SceneError::Gltf { .. }), "{t}");
        assert!(
            t.contains("c.gltf") && t.contains(ext) && t.contains(command),
            "{t}"
        );
        assert_eq!(t.lines().count(), 1, "{t}");
    }
}

fn f32_bytes(v: &[[f32; 3]]) -> Vec<u8> {
    v.iter().flatten().flat_map(|c| c.to_le_bytes()).collect()
}

/// The unit right triangle in the z = 0 plane, f32, as accessor 0, with
/// `extra` accessor JSON fields (e.g. a sparse block).
fn triangle(b: &mut Builder, extra: &str) -> usize {
    let v = b.view(
        &f32_bytes(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
        None,
    );
    b.accessor(format!(
        r#"{{"bufferView":{v},"componentType":{FLOAT},"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]{extra}}}"#
    ))
}

#[test]
fn sparse_positions_and_indices_replace_the_named_elements() {
    let d = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    // Positions: a 4-vertex base of zeros (no bufferView) with all four
    // given sparsely, the unit square at height 2.
    let idx = b.view(&u32_bytes(&[0, 1, 2, 3]), None);
    let vals = b.view(
        &f32_bytes(&[
            [0.0, 2.0, 0.0],
            [0.0, 2.0, 1.0],
            [1.0, 2.0, 1.0],
            [1.0, 2.0, 0.0],
        ]),
        None,
    );
    let pos = b.accessor(format!(
        r#"{{"componentType":{FLOAT},"count":4,"type":"VEC3","min":[0,2,0],"max":[1,2,1],"sparse":{{"count":4,"indices":{{"bufferView":{idx},"componentType":{UNSIGNED_INT}}},"values":{{"bufferView":{vals}}}}}}}"#
    ));
    // Indices: base [0, 1, 2, 0, 1, 2] with entries 4 and 5 replaced by 2, 3
    // (u16 sparse indices): triangles (0, 1, 2) and (0, 2, 3).
    let base = b.view(
        &[0u16, 1, 2, 0, 1, 2]
            .iter()
            .flat_map(|i| i.to_le_bytes())
            .collect::<Vec<u8>>(),
        None,
    );
    let sidx = b.view(
        &[4u16, 5]
            .iter()
            .flat_map(|i| i.to_le_bytes())
            .collect::<Vec<u8>>(),
        None,
    );
    let svals = b.view(
        &[2u16, 3]
            .iter()
            .flat_map(|i| i.to_le_bytes())
            .collect::<Vec<u8>>(),
        None,
    );
    let ind = b.accessor(format!(
        r#"{{"bufferView":{base},"componentType":{UNSIGNED_SHORT},"count":6,"type":"SCALAR","sparse":{{"count":2,"indices":{{"bufferView":{sidx},"componentType":{UNSIGNED_SHORT}}},"values":{{"bufferView":{svals}}}}}}}"#
    ));
    b.mesh("square", pos, Some(ind));
    b.nodes.push(r#"{"mesh":0}"#.to_owned());
    let f = b.write(d.path(), "sparse");
    let s = load(d.path(), &f, "").unwrap().value;
    let faces: Vec<Vec<DVec3>> = s.face_polygons();
    assert_eq!(s.face_count(), 2);
    assert_eq!(
        faces[0],
        vec![
            DVec3::new(0., 2., 0.),
            DVec3::new(0., 2., 1.),
            DVec3::new(1., 2., 1.)
        ]
    );
    assert_eq!(
        faces[1],
        vec![
            DVec3::new(0., 2., 0.),
            DVec3::new(1., 2., 1.),
            DVec3::new(1., 2., 0.)
        ]
    );
}

#[test]
fn bad_sparse_blocks_are_errors_naming_the_accessor() {
    let d = tempfile::tempdir().unwrap();
    for (indices, count, part) in [
        ([2u32, 1], 2, "not increasing"),
        ([0, 7], 2, "out of range"),
        ([0, 1], 9, "sparse count 9"),
    ] {
        let mut b = Builder::default();
        let idx = b.view(&u32_bytes(&indices), None);
        let vals = b.view(&f32_bytes(&[[5.0, 0.0, 0.0], [6.0, 0.0, 0.0]]), None);
        let extra = format!(
            r#","sparse":{{"count":{count},"indices":{{"bufferView":{idx},"componentType":{UNSIGNED_INT}}},"values":{{"bufferView":{vals}}}}}"#
        );
        // Accessor 0: `triangle` appends its view after the sparse ones.
        let pos = triangle(&mut b, &extra);
        b.mesh("t", pos, None);
        b.nodes.push(r#"{"mesh":0}"#.to_owned());
        let f = b.write(d.path(), "bad");
        let e = load(d.path(), &f, "").unwrap_err().to_string();
        assert!(
            e.contains("bad.gltf") && e.contains("POSITION accessor 0") && e.contains(part),
            "{part}: {e}"
        );
    }
}

#[test]
fn one_mesh_under_several_nodes_is_placed_once_per_node() {
    let d = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    let pos = triangle(&mut b, "");
    b.mesh("tri", pos, None);
    // A parent moved by (10, 0, 0) with two children using the mesh, and a
    // third root node using it mirrored (scale −1 in x: winding reversed).
    b.nodes
        .push(r#"{"translation":[10,0,0],"children":[1,2]}"#.to_owned());
    b.nodes
        .push(r#"{"name":"a","mesh":0,"translation":[0,1,0]}"#.to_owned());
    b.nodes
        .push(r#"{"name":"b","mesh":0,"scale":[2,2,2]}"#.to_owned());
    b.nodes
        .push(r#"{"name":"c","mesh":0,"scale":[-1,1,1]}"#.to_owned());
    b.scenes.push(r#"{"nodes":[0,3]}"#.to_owned());
    let f = b.write(d.path(), "inst");
    let s = load(d.path(), &f, "").unwrap().value;
    assert_eq!(s.meshes.len(), 3);
    let v = |x, y, z| DVec3::new(x, y, z);
    let faces = s.face_polygons();
    assert_eq!(
        faces[0],
        vec![v(10., 1., 0.), v(11., 1., 0.), v(10., 2., 0.)]
    );
    assert_eq!(
        faces[1],
        vec![v(10., 0., 0.), v(12., 0., 0.), v(10., 2., 0.)]
    );
    // Mirrored: the same three points, wound so the normal stays +z.
    let n = scanlux_geom::unit_normal(&faces[2]).unwrap();
    assert!((n - DVec3::Z).length() < 1e-12, "{n}");
    let mut c = faces[2].clone();
    c.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    assert_eq!(c, vec![v(-1., 0., 0.), v(0., 0., 0.), v(0., 1., 0.)]);
}

#[test]
fn gpu_instancing_places_the_mesh_once_per_instance() {
    let d = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    let pos = triangle(&mut b, "");
    b.mesh("tri", pos, None);
    let s45 = std::f32::consts::FRAC_1_SQRT_2;
    let t = b.view(
        &f32_bytes(&[[0.0, 0.0, 0.0], [5.0, 0.0, 0.0], [0.0, 0.0, 5.0]]),
        None,
    );
    // Rotations as normalized i16 (KHR_mesh_quantization): identity, 90°
    // about +z, 90° about +y; x, y, z, w.
    let q = |v: f32| (v * 32767.0).round() as i16;
    let rot: Vec<u8> = [
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, s45, s45],
        [0.0, s45, 0.0, s45],
    ]
    .iter()
    .flatten()
    .flat_map(|&c| q(c).to_le_bytes())
    .collect();
    let r = b.view(&rot, None);
    let sc = b.view(
        &f32_bytes(&[[1.0, 1.0, 1.0], [2.0, 2.0, 2.0], [1.0, 3.0, 1.0]]),
        None,
    );
    let ta = b.accessor(format!(
        r#"{{"bufferView":{t},"componentType":{FLOAT},"count":3,"type":"VEC3"}}"#
    ));
    let ra = b.accessor(format!(
        r#"{{"bufferView":{r},"componentType":{SHORT},"normalized":true,"count":3,"type":"VEC4"}}"#
    ));
    let sa = b.accessor(format!(
        r#"{{"bufferView":{sc},"componentType":{FLOAT},"count":3,"type":"VEC3"}}"#
    ));
    b.nodes.push(format!(
        r#"{{"name":"chairs","mesh":0,"translation":[0,1,0],"extensions":{{"EXT_mesh_gpu_instancing":{{"attributes":{{"TRANSLATION":{ta},"ROTATION":{ra},"SCALE":{sa}}}}}}}}}"#
    ));
    b.required.push("EXT_mesh_gpu_instancing");
    b.required.push("KHR_mesh_quantization");
    let f = b.write(d.path(), "gpu");
    let s = load(d.path(), &f, "").unwrap().value;
    assert_eq!(s.meshes.len(), 3);
    assert!(
        s.meshes[1].name.contains("instance 1"),
        "{}",
        s.meshes[1].name
    );
    let v = |x, y, z| DVec3::new(x, y, z);
    // world = node (translate +y) · T · R · S · p, worked by hand:
    let expected = [
        [v(0., 1., 0.), v(1., 1., 0.), v(0., 2., 0.)],
        // scale 2, R_z(90°): (x, y) → (−y, x), then +(5, 1, 0).
        [v(5., 1., 0.), v(5., 3., 0.), v(3., 1., 0.)],
        // scale (1, 3, 1), R_y(90°): (x, y, z) → (z, y, −x), then +(0, 1, 5).
        [v(0., 1., 5.), v(0., 1., 4.), v(0., 4., 5.)],
    ];
    // The i16 quaternion is off by ≤ 1/32767 per component: ≤ 1e-4 m here.
    for (m, e) in s.meshes.iter().zip(expected) {
        for (p, q) in m.positions.iter().zip(e) {
            assert!((*p - q).length() < 1e-4, "{}: {p} vs {q}", m.name);
        }
    }
}

#[test]
fn gpu_instancing_with_mismatched_counts_is_an_error() {
    let d = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    let pos = triangle(&mut b, "");
    b.mesh("tri", pos, None);
    let t = b.view(&f32_bytes(&[[0.0; 3], [1.0; 3]]), None);
    let sc = b.view(&f32_bytes(&[[1.0; 3]]), None);
    let ta = b.accessor(format!(
        r#"{{"bufferView":{t},"componentType":{FLOAT},"count":2,"type":"VEC3"}}"#
    ));
    let sa = b.accessor(format!(
        r#"{{"bufferView":{sc},"componentType":{FLOAT},"count":1,"type":"VEC3"}}"#
    ));
    b.nodes.push(format!(
        r#"{{"name":"n","mesh":0,"extensions":{{"EXT_mesh_gpu_instancing":{{"attributes":{{"TRANSLATION":{ta},"SCALE":{sa}}}}}}}}}"#
    ));
    let f = b.write(d.path(), "gpu");
    let e = load(d.path(), &f, "").unwrap_err().to_string();
    assert!(
        e.contains("gpu.gltf") && e.contains("node 0 \"n\"") && e.contains("different counts"),
        "{e}"
    );
}

/// Two scenes: "near" with the triangle at the origin, "far" at x = 100.
fn two_scenes() -> Builder {
    let mut b = Builder::default();
    let pos = triangle(&mut b, "");
    b.mesh("tri", pos, None);
    b.nodes.push(r#"{"mesh":0}"#.to_owned());
    b.nodes
        .push(r#"{"mesh":0,"translation":[100,0,0]}"#.to_owned());
    b.scenes.push(r#"{"name":"near","nodes":[0]}"#.to_owned());
    b.scenes.push(r#"{"name":"far","nodes":[1]}"#.to_owned());
    b
}

#[test]
fn gltf_scene_picks_a_scene_by_index_or_name() {
    let d = tempfile::tempdir().unwrap();
    let f = two_scenes().write(d.path(), "scenes");
    let x = |extra: &str| load(d.path(), &f, extra).unwrap().value.bounds().min.x;
    assert_eq!(x(""), 0.0, "the default scene (\"scene\": 0)");
    assert_eq!(x("gltf_scene = 1"), 100.0);
    assert_eq!(x("gltf_scene = \"far\""), 100.0);
    assert_eq!(x("gltf_scene = \"near\""), 0.0);
}

#[test]
fn unknown_gltf_scene_names_the_available_ones() {
    let d = tempfile::tempdir().unwrap();
    let f = two_scenes().write(d.path(), "scenes");
    for wanted in ["2", "\"middle\""] {
        let e = load(d.path(), &f, &format!("gltf_scene = {wanted}"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("scenes.gltf")
                && e.contains(&format!("gltf_scene = {wanted}"))
                && e.contains("0 \"near\", 1 \"far\""),
            "{e}"
        );
    }
    let e = load(d.path(), &f, "gltf_scene = -1").unwrap_err();
    assert!(matches!(e, SceneError::Syntax { line: 3, .. }), "{e}");
}

/// A triangle and two cameras: a perspective one on node "rig/cam"
/// (translation (1, 2, 3), turned 90° about +y, so it looks down −x) and an
/// orthographic one.
fn with_cameras() -> Builder {
    let mut b = Builder::default();
    let pos = triangle(&mut b, "");
    b.mesh("tri", pos, None);
    let s45 = std::f64::consts::FRAC_1_SQRT_2;
    b.nodes.push(r#"{"mesh":0}"#.to_owned());
    b.nodes.push(format!(
        r#"{{"name":"rig","translation":[1,2,3],"rotation":[0,{s45},0,{s45}],"children":[2]}}"#
    ));
    b.nodes.push(r#"{"name":"cam node","camera":0}"#.to_owned());
    b.nodes
        .push(r#"{"name":"top","camera":1,"translation":[0,10,0]}"#.to_owned());
    b.scenes.push(r#"{"nodes":[0,1,3]}"#.to_owned());
    b.cameras.push(
        r#"{"name":"view","type":"perspective","perspective":{"yfov":0.8,"aspectRatio":2.0,"znear":0.1}}"#
            .to_owned(),
    );
    b.cameras.push(
        r#"{"name":"plan","type":"orthographic","orthographic":{"xmag":5,"ymag":5,"znear":0.1,"zfar":50}}"#
            .to_owned(),
    );
    b
}

#[test]
fn the_gltf_camera_is_used_when_the_scene_file_gives_none() {
    let d = tempfile::tempdir().unwrap();
    let f = with_cameras().write(d.path(), "cams");
    for extra in [
        "",
        "[camera]\ngltf = 0",
        "[camera]\ngltf = \"view\"",
        "[camera]\ngltf = \"cam node\"",
    ] {
        let c = load(d.path(), &f, extra).unwrap().value.camera;
        assert!(
            (c.eye - DVec3::new(1., 2., 3.)).length() < 1e-6,
            "{extra}: {c:?}"
        );
        let dir = (c.look_at - c.eye).normalize();
        assert!((dir - DVec3::NEG_X).length() < 1e-6, "{extra}: {dir}");
        assert!((c.up - DVec3::Y).length() < 1e-6, "{extra}: {}", c.up);
        assert!((c.fov_y_deg - 0.8f64.to_degrees()).abs() < 1e-5, "{extra}");
        // aspectRatio 2 at the default height of 480 px.
        assert_eq!((c.width, c.height), (960, 480), "{extra}");
    }
    // Keys given in [camera] override the glTF's.
    let c = load(
        d.path(),
        &f,
        "[camera]\ngltf = 0\nheight = 100\nfov_y_deg = 30",
    )
    .unwrap()
    .value
    .camera;
    assert_eq!((c.width, c.height, c.fov_y_deg), (200, 100, 30.0));
}

#[test]
fn unknown_or_orthographic_gltf_cameras_are_errors_at_the_key() {
    let d = tempfile::tempdir().unwrap();
    let f = with_cameras().write(d.path(), "cams");
    let e = load(d.path(), &f, "[camera]\ngltf = \"side\"").unwrap_err();
    let t = e.to_string();
    assert!(matches!(e, SceneError::Invalid { line: 4, .. }), "{t}");
    assert!(
        t.contains("cams.gltf")
            && t.contains("0 \"view\" (node \"cam node\"), 1 \"plan\" (node \"top\")"),
        "{t}"
    );
    let t = load(d.path(), &f, "[camera]\ngltf = \"plan\"")
        .unwrap_err()
        .to_string();
    assert!(
        t.contains("orthographic") && t.contains("perspective"),
        "{t}"
    );
}

#[test]
fn orthographic_only_gltf_cameras_are_skipped_with_a_warning() {
    let d = tempfile::tempdir().unwrap();
    let mut b = with_cameras();
    b.nodes[2] = r#"{"name":"cam node"}"#.to_owned();
    let f = b.write(d.path(), "ortho");
    let l = load(d.path(), &f, "").unwrap();
    assert!(
        l.warnings
            .iter()
            .any(|w| w.kind == scanlux_scene::WarningKind::GltfCameraIgnored),
        "{:?}",
        l.warnings
    );
    assert_eq!(l.value.camera.fov_y_deg, scanlux_scene::DEFAULT_FOV_Y_DEG);
}
