//! glTF as tools write it: KHR_mesh_quantization, sparse accessors, one mesh
//! under several nodes, EXT_mesh_gpu_instancing, non-default scenes, the
//! file's own camera, and the refusal of compressed geometry.
//!
//! The files are built here from analytic geometry (a grid of points whose
//! coordinates are fractions of the room size that no integer grid
//! represents exactly), in the style of `generate.rs`, so the expected world
//! positions are known independently of the loader.

use std::path::Path;

use proptest::prelude::*;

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
    /// Extra top-level JSON members, e.g. `"materials":[…]`.
    pub top: Vec<String>,
}

impl Builder {
    /// Appends `bytes` as a buffer view (4-byte aligned); returns its index.
    pub fn view(&mut self, bytes: &[u8], stride: Option<usize>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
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
        let top: String = self.top.iter().map(|t| format!(",{t}")).collect();
        format!(
            r#"{{"asset":{{"version":"2.0","generator":"scanlux test builder"}},"extensionsUsed":[{req}],"extensionsRequired":[{req}],"scene":0,"scenes":{scenes},"nodes":[{}],"meshes":[{}],"accessors":[{}],"bufferViews":[{}],"buffers":[{{"byteLength":{},"uri":"{uri}"}}]{cameras}{top}}}"#,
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
fn draco_geometry_is_refused_in_one_line_with_the_command_to_run() {
    let d = tempfile::tempdir().unwrap();
    let (ext, command) = (
        "KHR_draco_mesh_compression",
        "npx @gltf-transform/cli copy in.glb out.glb",
    );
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

/// EXT_meshopt_compression is read (tests/it/corpus.rs decodes real
/// files): required by a file without compressed views, it changes nothing.
#[test]
fn meshopt_required_without_compressed_views_loads_as_without() {
    let d = tempfile::tempdir().unwrap();
    let plain = grid_gltf(None).write(d.path(), "plain");
    let mut b = grid_gltf(None);
    b.required.push("EXT_meshopt_compression");
    let f = b.write(d.path(), "m");
    let (a, b) = (
        load(d.path(), &plain, "").unwrap(),
        load(d.path(), &f, "").unwrap(),
    );
    assert_eq!(a.value.meshes, b.value.meshes);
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
    // A parent moved by (10, 0, 0) with two children using the mesh (b also
    // moved 1 in z, so a's triangle is not inside b's on one plane), and a
    // third root node using it mirrored (scale −1 in x: winding reversed).
    b.nodes
        .push(r#"{"translation":[10,0,0],"children":[1,2]}"#.to_owned());
    b.nodes
        .push(r#"{"name":"a","mesh":0,"translation":[0,1,0]}"#.to_owned());
    b.nodes
        .push(r#"{"name":"b","mesh":0,"translation":[0,0,1],"scale":[2,2,2]}"#.to_owned());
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
        vec![v(10., 0., 1.), v(12., 0., 1.), v(10., 2., 1.)]
    );
    // Mirrored: the same three points, wound so the normal stays +z.
    let n = scanlux_geom::unit_normal(&faces[2]).unwrap();
    assert!((n - DVec3::Z).length() < 1e-12, "{n}");
    let mut c = faces[2].clone();
    c.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    assert_eq!(c, vec![v(-1., 0., 0.), v(0., 0., 0.), v(0., 1., 0.)]);
}

/// The triangle under one node (translated +y) with three
/// EXT_mesh_gpu_instancing instances: f32 translations (0, 0, 0), (5, 0, 0),
/// (0, 0, 5); i16-normalized rotations identity, 90° about +z, 90° about +y;
/// f32 scales 1, 2, (1, 3, 1).
fn gpu_instanced() -> Builder {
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
    b
}

#[test]
fn gpu_instancing_places_the_mesh_once_per_instance() {
    let d = tempfile::tempdir().unwrap();
    let f = gpu_instanced().write(d.path(), "gpu");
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
            (c.eye() - DVec3::new(1., 2., 3.)).length() < 1e-6,
            "{extra}: {c:?}"
        );
        let dir = (c.look_at() - c.eye()).normalize();
        assert!((dir - DVec3::NEG_X).length() < 1e-6, "{extra}: {dir}");
        assert!(
            (c.up_given() - DVec3::Y).length() < 1e-6,
            "{extra}: {}",
            c.up_given()
        );
        assert!(
            (c.fov_y_deg() - 0.8f64.to_degrees()).abs() < 1e-5,
            "{extra}"
        );
        // aspectRatio 2 at the default height of 480 px.
        assert_eq!((c.width(), c.height()), (960, 480), "{extra}");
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
    assert_eq!((c.width(), c.height(), c.fov_y_deg()), (200, 100, 30.0));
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
            && t.contains("0 \"view\" (node 2 \"cam node\"), 1 \"plan\" (node 3 \"top\")"),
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
    assert_eq!(l.value.camera.fov_y_deg(), scanlux_scene::DEFAULT_FOV_Y_DEG);
}

/// The sRGB bytes of the 2 × 2 test image, row-major from the top row.
const TEXELS: [[u8; 3]; 4] = [[255, 0, 0], [0, 255, 0], [0, 0, 255], [188, 188, 188]];

/// A PNG of `TEXELS`.
fn png() -> Vec<u8> {
    let mut img = image::RgbImage::new(2, 2);
    for (k, t) in TEXELS.iter().enumerate() {
        img.put_pixel((k % 2) as u32, (k / 2) as u32, image::Rgb(*t));
    }
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// Linear ρ of texel k times `factor`.
fn texel_rho(k: usize, factor: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|c| {
        scanlux_scene::texture::srgb_to_linear(f64::from(TEXELS[k][c]) / 255.0) * factor[c]
    })
}

/// How the test image is stored.
enum ImageAt {
    View,
    DataUri,
    File(&'static str),
}

/// A unit quad at y = 0 (two triangles) with TEXCOORD_1 spanning the image
/// once, a material with `factor_json` (RGBA) as baseColorFactor and the
/// test image as base-colour texture read through TEXCOORD_1, with a
/// nearest/clamp sampler and a KHR_texture_transform offset of 0
/// (`transform`: extra JSON for the transform).
fn textured(at: ImageAt, material_json: &str) -> Builder {
    let mut b = Builder::default();
    let v = b.view(
        &f32_bytes(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
        ]),
        None,
    );
    let pos = b.accessor(format!(
        r#"{{"bufferView":{v},"componentType":{FLOAT},"count":4,"type":"VEC3","min":[0,0,0],"max":[1,0,1]}}"#
    ));
    // TEXCOORD_0 is deliberately wrong (all zero) to show set 1 is read;
    // TEXCOORD_1 as normalized u16 (core glTF): u = x, v = z.
    let t0 = b.view(&[0u8; 32], None);
    let uv0 = b.accessor(format!(
        r#"{{"bufferView":{t0},"componentType":{FLOAT},"count":4,"type":"VEC2"}}"#
    ));
    let uv: Vec<u8> = [[0u16, 0], [0, 65535], [65535, 65535], [65535, 0]]
        .iter()
        .flatten()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    let t1 = b.view(&uv, None);
    let uv1 = b.accessor(format!(
        r#"{{"bufferView":{t1},"componentType":{UNSIGNED_SHORT},"normalized":true,"count":4,"type":"VEC2"}}"#
    ));
    let iv = b.view(&u32_bytes(&[0, 1, 2, 0, 2, 3]), None);
    let ia = b.accessor(format!(
        r#"{{"bufferView":{iv},"componentType":{UNSIGNED_INT},"count":6,"type":"SCALAR"}}"#
    ));
    b.meshes.push(format!(
        r#"{{"name":"quad","primitives":[{{"attributes":{{"POSITION":{pos},"TEXCOORD_0":{uv0},"TEXCOORD_1":{uv1}}},"indices":{ia},"material":0}}]}}"#
    ));
    b.nodes.push(r#"{"mesh":0}"#.to_owned());
    let image = match at {
        ImageAt::View => {
            let pv = b.view(&png(), None);
            format!(r#"{{"bufferView":{pv},"mimeType":"image/png"}}"#)
        }
        ImageAt::DataUri => format!(
            r#"{{"uri":"data:image/png;base64,{}"}}"#,
            base64_encode(&png())
        ),
        ImageAt::File(name) => format!(r#"{{"uri":"{name}"}}"#),
    };
    b.top.push(format!(r#""images":[{image}]"#));
    b.top.push(
        r#""samplers":[{"magFilter":9728,"minFilter":9728,"wrapS":33071,"wrapT":33648}]"#
            .to_owned(),
    );
    b.top
        .push(r#""textures":[{"sampler":0,"source":0}]"#.to_owned());
    b.top.push(format!(r#""materials":[{material_json}]"#));
    b
}

/// Standard base64 (RFC 4648) for the data-URI case.
fn base64_encode(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in data.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

const TEXTURED_MATERIAL: &str = r#"{"name":"tiles","pbrMetallicRoughness":{"baseColorFactor":[0.8,0.5,1.0,1.0],"metallicFactor":0.0,"roughnessFactor":0.7,"baseColorTexture":{"index":0,"texCoord":1}}}"#;
const FACTOR: [f64; 3] = [0.8, 0.5, 1.0];

#[test]
fn base_color_textures_load_from_views_data_uris_and_files() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("tiles.png"), png()).unwrap();
    for at in [ImageAt::View, ImageAt::DataUri, ImageAt::File("tiles.png")] {
        let f = textured(at, TEXTURED_MATERIAL).write(d.path(), "tex");
        let l = load(d.path(), &f, "").unwrap();
        let s = &l.value;
        assert_eq!(s.textures.len(), 1);
        let t = &s.textures[0];
        assert_eq!((t.width, t.height, t.tex_coord), (2, 2, 1));
        use scanlux_scene::texture::{Filter, Wrap};
        assert_eq!(
            (t.sampler.wrap_s, t.sampler.wrap_t, t.sampler.mag_filter),
            (Wrap::ClampToEdge, Wrap::MirroredRepeat, Filter::Nearest)
        );
        // Texel (i, j) covers [i/2, (i+1)/2) × [j/2, (j+1)/2) of (u, v).
        for (k, uv) in [[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75]]
            .iter()
            .enumerate()
        {
            let got = t.sample(*uv);
            let want = texel_rho(k, FACTOR);
            for c in 0..3 {
                assert!(
                    (got[c] - want[c]).abs() < 1e-6,
                    "texel {k}: {got:?} vs {want:?}"
                );
            }
        }
        // The mesh carries TEXCOORD_1 (not the zero TEXCOORD_0).
        assert_eq!(s.meshes[0].uvs.as_ref().unwrap()[2], [1.0, 1.0]);
        // The two faces together cover the image once: their area-weighted
        // mean ρ is the image mean, which is also the material's ρ.
        let mean: Vec<f64> = (0..3)
            .map(|c| (0..4).map(|k| texel_rho(k, FACTOR)[c]).sum::<f64>() / 4.0)
            .collect();
        let faces: Vec<_> = s.faces().collect();
        assert_eq!(faces.len(), 2);
        let mut avg = [0.0; 3];
        for f in &faces {
            let m = s.face_mean_rho(f);
            let a = scanlux_geom::area(&f.vertex_vec());
            for c in 0..3 {
                avg[c] += m[c] * a;
            }
        }
        for c in 0..3 {
            assert!((avg[c] - mean[c]).abs() < 1e-6, "{avg:?} vs {mean:?}");
            assert!((s.materials[0].rho[c] - mean[c]).abs() < 1e-6);
        }
        let pbr = s.material_pbr[0].as_ref().unwrap();
        assert_eq!((pbr.metallic, pbr.texture), (0.0, Some(0)));
        assert!((pbr.roughness - 0.7).abs() < 1e-6);
        let report = scanlux_scene::SceneReport::from_loaded(&l).to_string();
        assert!(
            report.contains("texture") && report.contains("TEXCOORD_1"),
            "{report}"
        );
    }
}

#[test]
fn texture_transform_and_missing_texcoords_are_honoured() {
    let d = tempfile::tempdir().unwrap();
    let m = r#"{"name":"t","pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"baseColorTexture":{"index":0,"texCoord":1,"extensions":{"KHR_texture_transform":{"offset":[0.5,0],"scale":[1,1],"rotation":0}}}}}"#;
    let f = textured(ImageAt::View, m).write(d.path(), "tt");
    let s = load(d.path(), &f, "").unwrap().value;
    // uv (0.25, 0.25) + offset (0.5, 0) reads texel (1, 0).
    let got = s.textures[0].sample([0.25, 0.25]);
    let want = texel_rho(1, [1.0; 3]);
    assert!(
        (got[1] - want[1]).abs() < 1e-6 && got[0].abs() < 1e-6,
        "{got:?}"
    );
    // A material reading TEXCOORD_3, which the primitive lacks: a warning,
    // no UVs, the texture mean as ρ.
    let m = r#"{"name":"t","pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"baseColorTexture":{"index":0,"texCoord":3}}}"#;
    let f = textured(ImageAt::View, m).write(d.path(), "nouv");
    let l = load(d.path(), &f, "").unwrap();
    assert!(
        l.warnings
            .iter()
            .any(|w| w.kind == scanlux_scene::WarningKind::MissingTexCoords)
    );
    assert!(l.value.meshes[0].uvs.is_none());
    let face = l.value.faces().next().unwrap();
    assert!(l.value.face_texture(&face).is_none());
}

#[test]
fn unreadable_textures_are_errors_naming_texture_image_and_file() {
    let d = tempfile::tempdir().unwrap();
    let f = textured(ImageAt::File("gone.png"), TEXTURED_MATERIAL).write(d.path(), "gone");
    let e = load(d.path(), &f, "").unwrap_err().to_string();
    assert!(
        e.contains("gone.gltf") && e.contains("material 0 \"tiles\"") && e.contains("gone.png"),
        "{e}"
    );
    std::fs::write(d.path().join("bad.png"), b"not an image at all").unwrap();
    let f = textured(ImageAt::File("bad.png"), TEXTURED_MATERIAL).write(d.path(), "bad");
    let e = load(d.path(), &f, "").unwrap_err().to_string();
    assert!(e.contains("bad.gltf") && e.contains("texture 0"), "{e}");
}

/// The quad with an untextured material.
fn plain(material_json: &str) -> Builder {
    let mut b = Builder::default();
    let pos = triangle(&mut b, "");
    b.meshes.push(format!(
        r#"{{"name":"tri","primitives":[{{"attributes":{{"POSITION":{pos}}},"material":0}}]}}"#
    ));
    b.nodes.push(r#"{"mesh":0}"#.to_owned());
    b.top.push(format!(r#""materials":[{material_json}]"#));
    b
}

#[test]
fn reflectance_rules_error_above_one_and_warn_at_095_metal_and_emission() {
    use scanlux_scene::WarningKind as W;
    let d = tempfile::tempdir().unwrap();
    let f = plain(r#"{"name":"hot","pbrMetallicRoughness":{"baseColorFactor":[1.2,0.5,0.5,1],"metallicFactor":0}}"#)
        .write(d.path(), "over");
    let e = load(d.path(), &f, "").unwrap_err();
    let t = e.to_string();
    assert!(matches!(e, SceneError::Geometry { .. }), "{t}");
    assert!(
        t.contains("over.gltf") && t.contains("material 0 \"hot\"") && t.contains("[0, 1]"),
        "{t}"
    );
    let kinds = |json: &str| {
        let f = plain(json).write(d.path(), "m");
        let l = load(d.path(), &f, "").unwrap();
        (
            l.warnings.iter().map(|w| w.kind).collect::<Vec<_>>(),
            l.value,
        )
    };
    let (w, _) = kinds(
        r#"{"name":"snow","pbrMetallicRoughness":{"baseColorFactor":[0.96,0.9,0.9,1],"metallicFactor":0}}"#,
    );
    assert!(w.contains(&W::HighReflectance), "{w:?}");
    let (w, _) = kinds(
        r#"{"name":"paint","pbrMetallicRoughness":{"baseColorFactor":[0.9,0.9,0.9,1],"metallicFactor":0}}"#,
    );
    assert!(w.is_empty(), "{w:?}");
    // metallicFactor absent = 1 (glTF default): ρ_diffuse = 0, warned.
    let (w, s) = kinds(
        r#"{"name":"steel","pbrMetallicRoughness":{"baseColorFactor":[0.6,0.6,0.6,1],"metallicFactor":0.25}}"#,
    );
    assert!(w.contains(&W::MetallicMaterial), "{w:?}");
    assert!(
        (s.materials[0].rho[0] - 0.45).abs() < 1e-6,
        "{:?}",
        s.materials[0].rho
    );
    let (w, s) =
        kinds(r#"{"name":"chrome","pbrMetallicRoughness":{"baseColorFactor":[0.6,0.6,0.6,1]}}"#);
    assert!(
        w.contains(&W::MetallicMaterial) && s.materials[0].rho == [0.0; 3],
        "{w:?}"
    );
    let (w, s) = kinds(
        r#"{"name":"sign","emissiveFactor":[1,0.5,0],"extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":4}},"pbrMetallicRoughness":{"metallicFactor":0}}"#,
    );
    assert!(w.contains(&W::EmissiveMaterial), "{w:?}");
    assert_eq!(
        s.material_pbr[0].as_ref().unwrap().emissive,
        [4.0, 2.0, 0.0]
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Digit and punctuation edits of the JSON, and byte edits of the
    /// buffer, of the quantized, sparse-free instanced and textured files:
    /// the loader returns (Ok or Err) and never panics.
    #[test]
    fn mutated_extended_gltf_never_panics(
        which in 0usize..3,
        json_edits in prop::collection::vec((any::<usize>(), prop::sample::select(b"0123456789-.,e[]{}\"".to_vec())), 0..4),
        bin_edits in prop::collection::vec((any::<usize>(), any::<u8>()), 0..4),
    ) {
        let b = match which {
            0 => grid_gltf(Some(&ENCODINGS[1])),
            1 => gpu_instanced(),
            _ => textured(ImageAt::View, TEXTURED_MATERIAL),
        };
        let mut json = b.json("m.bin").into_bytes();
        for (i, c) in json_edits {
            let k = i % json.len();
            json[k] = c;
        }
        let mut bin = b.bin.clone();
        for (i, c) in bin_edits {
            let k = i % bin.len();
            bin[k] = c;
        }
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("m.gltf"), &json).unwrap();
        std::fs::write(d.path().join("m.bin"), &bin).unwrap();
        let _ = load(d.path(), "m.gltf", "");
    }
}

#[test]
fn gpu_instancing_beyond_the_face_cap_is_an_error_before_expanding() {
    let d = tempfile::tempdir().unwrap();
    let mut b = gpu_instanced();
    // A translation accessor of 2²² view-less (zero but one sparse entry)
    // instances: a few bytes asking for 4 M copies of a 16-triangle mesh,
    // 64 M faces, over the cap.
    let pos = b.accessors.len();
    let v = b.view(&f32_bytes(&[[0.0, 0.0, 0.0]; 48]), None);
    b.accessors.push(format!(
        r#"{{"bufferView":{v},"componentType":{FLOAT},"count":48,"type":"VEC3","min":[0,0,0],"max":[0,0,0]}}"#
    ));
    let si = b.view(&u32_bytes(&[0]), None);
    let sv = b.view(&f32_bytes(&[[1.0, 0.0, 0.0]]), None);
    let many = b.accessor(format!(
        r#"{{"componentType":{FLOAT},"count":{},"type":"VEC3","sparse":{{"count":1,"indices":{{"bufferView":{si},"componentType":{UNSIGNED_INT}}},"values":{{"bufferView":{sv}}}}}}}"#,
        1 << 22
    ));
    b.meshes[0] = format!(
        r#"{{"name":"big","primitives":[{{"attributes":{{"POSITION":{pos}}},"mode":4}}]}}"#
    );
    b.nodes[0] = format!(
        r#"{{"name":"crowd","mesh":0,"extensions":{{"EXT_mesh_gpu_instancing":{{"attributes":{{"TRANSLATION":{many}}}}}}}}}"#
    );
    let f = b.write(d.path(), "crowd");
    let e = load(d.path(), &f, "").unwrap_err().to_string();
    assert!(
        e.contains("crowd.gltf") && e.contains("node 0 \"crowd\"") && e.contains("instances"),
        "{e}"
    );
}

#[test]
fn jpeg_base_color_textures_load() {
    let d = tempfile::tempdir().unwrap();
    // A uniform 8 × 8 JPEG: baseline JPEG reproduces a flat block to ±2.
    let img = image::RgbImage::from_pixel(8, 8, image::Rgb([200, 100, 50]));
    let mut jpg = std::io::Cursor::new(Vec::new());
    img.write_to(&mut jpg, image::ImageFormat::Jpeg).unwrap();
    std::fs::write(d.path().join("wood.jpg"), jpg.into_inner()).unwrap();
    let f = textured(ImageAt::File("wood.jpg"), TEXTURED_MATERIAL).write(d.path(), "jpg");
    let s = load(d.path(), &f, "").unwrap().value;
    let got = s.textures[0].sample([0.5, 0.5]);
    for (c, byte) in [200.0, 100.0, 50.0].into_iter().enumerate() {
        let lo = scanlux_scene::texture::srgb_to_linear((byte - 3.0) / 255.0) * FACTOR[c];
        let hi = scanlux_scene::texture::srgb_to_linear((byte + 3.0) / 255.0) * FACTOR[c];
        assert!(got[c] >= lo && got[c] <= hi, "{c}: {got:?}");
    }
}

#[test]
fn images_without_mime_type_or_source_are_errors_not_panics() {
    // The gltf crate's Image::source unwraps both (found by the proptest).
    let d = tempfile::tempdir().unwrap();
    let json = textured(ImageAt::View, TEXTURED_MATERIAL).json("m.bin");
    let b = textured(ImageAt::View, TEXTURED_MATERIAL);
    std::fs::write(d.path().join("m.bin"), &b.bin).unwrap();
    let view = json.split(r#""images":[{"bufferView":"#).nth(1).unwrap();
    let view = &view[..view.find(',').unwrap()];
    let whole = format!(r#""bufferView":{view},"mimeType":"image/png""#);
    for (from, to, part) in [
        (r#","mimeType":"image/png""#, "", "mimeType"),
        (whole.as_str(), r#""name":"x""#, "neither"),
    ] {
        assert!(json.contains(from), "{from}");
        std::fs::write(d.path().join("m.gltf"), json.replace(from, to)).unwrap();
        let e = load(d.path(), "m.gltf", "").unwrap_err().to_string();
        assert!(
            e.contains("m.gltf") && e.contains("image 0") && e.contains(part),
            "{e}"
        );
    }
}

#[test]
fn gltf_camera_eye_follows_the_scene_scale() {
    let d = tempfile::tempdir().unwrap();
    let f = with_cameras().write(d.path(), "cams");
    // [scene] scale applies to the camera's node transform like to meshes.
    let c = load(d.path(), &f, "scale = 2.0").unwrap().value.camera;
    assert!((c.eye() - DVec3::new(2., 4., 6.)).length() < 1e-6, "{c:?}");
    assert!(((c.look_at() - c.eye()).normalize() - DVec3::NEG_X).length() < 1e-6);
}

#[test]
fn texture_transform_tex_coord_overrides_the_texture_reference() {
    let d = tempfile::tempdir().unwrap();
    // texCoord 0 on the reference (the all-zero set), 1 in the transform:
    // KHR_texture_transform's texCoord wins, so the mesh gets set 1.
    let m = r#"{"name":"t","pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"baseColorTexture":{"index":0,"texCoord":0,"extensions":{"KHR_texture_transform":{"texCoord":1}}}}}"#;
    let f = textured(ImageAt::View, m).write(d.path(), "over");
    let s = load(d.path(), &f, "").unwrap().value;
    assert_eq!(s.textures[0].tex_coord, 1);
    assert_eq!(s.meshes[0].uvs.as_ref().unwrap()[2], [1.0, 1.0]);
}
