//! Generators of the shipped fixtures and photometric assets, from analytic
//! definitions (so tests know the expected values independently of the
//! parsers). `fixtures_are_up_to_date` compares the committed files with
//! these; run with `SCANLUX_BLESS=1` to rewrite them.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::PathBuf;

use scanlux_geom::DVec3;

pub fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn fixtures_dir() -> PathBuf {
    crate_dir().join("tests/fixtures")
}

pub fn assets_dir() -> PathBuf {
    crate_dir().join("../../assets/photometry")
}

// ---------------------------------------------------------------- geometry

/// A named object: faces (world metres) and a material index into MATERIALS.
pub struct Object {
    pub name: &'static str,
    pub faces: Vec<(usize, Vec<DVec3>)>,
}

/// (name, ρ) of the fixture materials.
pub const MATERIALS: [(&str, [f64; 3]); 4] = [
    ("walls", [0.7, 0.7, 0.7]),
    ("floor", [0.3, 0.25, 0.2]),
    ("ceiling", [0.85, 0.85, 0.85]),
    ("wood", [0.5, 0.35, 0.2]),
];

/// The six outward faces of an axis-aligned box, CCW seen from outside.
pub fn box_faces(lo: DVec3, hi: DVec3) -> Vec<Vec<DVec3>> {
    let v = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let (a, b) = (lo, hi);
    vec![
        vec![
            v(a.x, a.y, a.z),
            v(b.x, a.y, a.z),
            v(b.x, a.y, b.z),
            v(a.x, a.y, b.z),
        ], // -y
        vec![
            v(a.x, b.y, a.z),
            v(a.x, b.y, b.z),
            v(b.x, b.y, b.z),
            v(b.x, b.y, a.z),
        ], // +y
        vec![
            v(a.x, a.y, a.z),
            v(a.x, b.y, a.z),
            v(b.x, b.y, a.z),
            v(b.x, a.y, a.z),
        ], // -z
        vec![
            v(a.x, a.y, b.z),
            v(b.x, a.y, b.z),
            v(b.x, b.y, b.z),
            v(a.x, b.y, b.z),
        ], // +z
        vec![
            v(a.x, a.y, a.z),
            v(a.x, a.y, b.z),
            v(a.x, b.y, b.z),
            v(a.x, b.y, a.z),
        ], // -x
        vec![
            v(b.x, a.y, a.z),
            v(b.x, b.y, a.z),
            v(b.x, b.y, b.z),
            v(b.x, a.y, b.z),
        ], // +x
    ]
}

/// The 5 × 3 × 6 m room, faces wound to face inward.
pub fn room() -> Object {
    let faces = box_faces(DVec3::ZERO, DVec3::new(5.0, 3.0, 6.0))
        .into_iter()
        .enumerate()
        .map(|(k, mut f)| {
            f.reverse();
            let material = match k {
                0 => 1,
                1 => 2,
                _ => 0,
            };
            (material, f)
        })
        .collect();
    Object {
        name: "room",
        faces,
    }
}

/// A table (top and four legs) centred at (2.5, ·, 3).
pub fn table() -> Object {
    let mut faces = Vec::new();
    let top = box_faces(DVec3::new(1.9, 0.72, 2.6), DVec3::new(3.1, 0.76, 3.4));
    faces.extend(top.into_iter().map(|f| (3, f)));
    for (x, z) in [(1.95, 2.65), (3.0, 2.65), (1.95, 3.3), (3.0, 3.3)] {
        let leg = box_faces(DVec3::new(x, 0.0, z), DVec3::new(x + 0.05, 0.72, z + 0.05));
        faces.extend(leg.into_iter().map(|f| (3, f)));
    }
    Object {
        name: "table",
        faces,
    }
}

fn fan(f: &[DVec3]) -> Vec<Vec<DVec3>> {
    (1..f.len() - 1)
        .map(|k| vec![f[0], f[k], f[k + 1]])
        .collect()
}

/// The objects with every face split into a triangle fan (the glTF form).
pub fn triangulated(objects: &[Object]) -> Vec<Object> {
    objects
        .iter()
        .map(|o| Object {
            name: o.name,
            faces: o
                .faces
                .iter()
                .flat_map(|(m, f)| fan(f).into_iter().map(move |t| (*m, t)))
                .collect(),
        })
        .collect()
}

pub fn mtl() -> String {
    let mut s = String::from("# scanlux fixture materials\n");
    for (name, rho) in MATERIALS {
        writeln!(s, "newmtl {name}\nKd {} {} {}\n", rho[0], rho[1], rho[2]).unwrap();
    }
    s
}

pub fn obj(objects: &[Object], mtllib: &str) -> String {
    let mut s = format!("# scanlux fixture\nmtllib {mtllib}\n");
    let mut base = 1;
    for o in objects {
        writeln!(s, "o {}", o.name).unwrap();
        let mut current = usize::MAX;
        for (m, f) in &o.faces {
            for p in f {
                writeln!(s, "v {} {} {}", p.x, p.y, p.z).unwrap();
            }
            if *m != current {
                writeln!(s, "usemtl {}", MATERIALS[*m].0).unwrap();
                current = *m;
            }
            let idx: Vec<String> = (0..f.len()).map(|k| (base + k).to_string()).collect();
            writeln!(s, "f {}", idx.join(" ")).unwrap();
            base += f.len();
        }
    }
    s
}

// -------------------------------------------------------------------- glTF

/// World transform of the glTF "table" node: translation (2.5, 0, 3),
/// rotation 90° about +y, uniform scale 2 (root (1, 0, 2) + child (1.5, 0, 1)).
pub fn table_world_from_local(p: DVec3) -> DVec3 {
    // R_y(90°): (x, y, z) -> (z, y, -x)
    DVec3::new(2.5, 0.0, 3.0) + 2.0 * DVec3::new(p.z, p.y, -p.x)
}

fn table_local_from_world(w: DVec3) -> DVec3 {
    let q = (w - DVec3::new(2.5, 0.0, 3.0)) / 2.0;
    // inverse of (x, y, z) -> (z, y, -x) is (x, y, z) -> (-z, y, x)
    DVec3::new(-q.z, q.y, q.x)
}

/// The point light of the glTF: world position, cd, colour.
pub const GLTF_POINT: ([f64; 3], f64, [f64; 3]) = ([2.5, 2.9, 2.0], 100.0, [1.0, 0.9, 0.8]);
/// The spot of the glTF: world position, cd, inner and outer cone (degrees).
pub const GLTF_SPOT: ([f64; 3], f64, f64, f64) = ([2.5, 2.9, 4.0], 500.0, 20.0, 30.0);

/// glTF JSON and its binary buffer for the room with a table (triangles),
/// with a node hierarchy and a point and a spot light. `uri` is the buffer's
/// URI (None for GLB).
pub fn gltf(uri: Option<&str>) -> (String, Vec<u8>) {
    let objects = triangulated(&[room(), table()]);
    let mut bin: Vec<u8> = Vec::new();
    let mut accessors = Vec::new();
    let mut views = Vec::new();
    let mut meshes = Vec::new();
    for o in &objects {
        let mut prims = Vec::new();
        for m in 0..MATERIALS.len() {
            let tris: Vec<&Vec<DVec3>> =
                o.faces.iter().filter(|f| f.0 == m).map(|f| &f.1).collect();
            if tris.is_empty() {
                continue;
            }
            let pts: Vec<DVec3> = tris
                .iter()
                .flat_map(|t| {
                    t.iter().map(|&p| {
                        if o.name == "table" {
                            table_local_from_world(p)
                        } else {
                            p
                        }
                    })
                })
                .collect();
            let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
            let pos_offset = bin.len();
            for p in &pts {
                for (k, c) in [p.x as f32, p.y as f32, p.z as f32].into_iter().enumerate() {
                    bin.extend_from_slice(&c.to_le_bytes());
                    lo[k] = lo[k].min(c);
                    hi[k] = hi[k].max(c);
                }
            }
            let idx_offset = bin.len();
            for i in 0..pts.len() as u32 {
                bin.extend_from_slice(&i.to_le_bytes());
            }
            let pv = views.len();
            views.push(format!(
                r#"{{"buffer":0,"byteOffset":{pos_offset},"byteLength":{},"target":34962}}"#,
                pts.len() * 12
            ));
            views.push(format!(
                r#"{{"buffer":0,"byteOffset":{idx_offset},"byteLength":{},"target":34963}}"#,
                pts.len() * 4
            ));
            let pa = accessors.len();
            accessors.push(format!(
                r#"{{"bufferView":{pv},"componentType":5126,"count":{},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}}"#,
                pts.len(),
                lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
            ));
            accessors.push(format!(
                r#"{{"bufferView":{},"componentType":5125,"count":{},"type":"SCALAR"}}"#,
                pv + 1,
                pts.len()
            ));
            prims.push(format!(
                r#"{{"attributes":{{"POSITION":{pa}}},"indices":{},"material":{m},"mode":4}}"#,
                pa + 1
            ));
        }
        meshes.push(format!(
            r#"{{"name":"{}","primitives":[{}]}}"#,
            o.name,
            prims.join(",")
        ));
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let materials: Vec<String> = MATERIALS
        .iter()
        .map(|(n, r)| {
            format!(
                r#"{{"name":"{n}","pbrMetallicRoughness":{{"baseColorFactor":[{},{},{},1.0],"metallicFactor":0.0}}}}"#,
                r[0], r[1], r[2]
            )
        })
        .collect();
    let s45 = std::f64::consts::FRAC_1_SQRT_2;
    let (pp, pi, pc) = GLTF_POINT;
    let (sp, si, sin, sout) = GLTF_SPOT;
    let nodes = [
        r#"{"name":"root","translation":[1.0,0.0,2.0],"children":[1,2,3,4]}"#.to_owned(),
        r#"{"name":"room","mesh":0,"translation":[-1.0,0.0,-2.0]}"#.to_owned(),
        format!(
            r#"{{"name":"table","mesh":1,"translation":[1.5,0.0,1.0],"rotation":[0.0,{s45},0.0,{s45}],"scale":[2.0,2.0,2.0]}}"#
        ),
        format!(
            r#"{{"name":"lamp","translation":[{},{},{}],"extensions":{{"KHR_lights_punctual":{{"light":0}}}}}}"#,
            pp[0] - 1.0,
            pp[1],
            pp[2] - 2.0
        ),
        format!(
            r#"{{"name":"spot rig","translation":[{},{},{}],"rotation":[{},0.0,0.0,{s45}],"children":[5]}}"#,
            sp[0] - 1.0,
            sp[1],
            sp[2] - 2.0,
            -s45
        ),
        r#"{"name":"spot","extensions":{"KHR_lights_punctual":{"light":1}}}"#.to_owned(),
    ];
    let lights = format!(
        r#"[{{"name":"lamp","type":"point","intensity":{pi},"color":[{},{},{}]}},{{"name":"spot","type":"spot","intensity":{si},"spot":{{"innerConeAngle":{},"outerConeAngle":{}}}}}]"#,
        pc[0],
        pc[1],
        pc[2],
        sin.to_radians(),
        sout.to_radians()
    );
    let buffer = match uri {
        Some(u) => format!(r#"{{"byteLength":{},"uri":"{u}"}}"#, bin.len()),
        None => format!(r#"{{"byteLength":{}}}"#, bin.len()),
    };
    let json = format!(
        r#"{{"asset":{{"version":"2.0","generator":"scanlux fixture generator"}},"extensionsUsed":["KHR_lights_punctual"],"extensions":{{"KHR_lights_punctual":{{"lights":{lights}}}}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{}],"meshes":[{}],"materials":[{}],"accessors":[{}],"bufferViews":[{}],"buffers":[{buffer}]}}"#,
        nodes.join(","),
        meshes.join(","),
        materials.join(","),
        accessors.join(","),
        views.join(",")
    );
    (json, bin)
}

pub fn glb() -> Vec<u8> {
    let (json, bin) = gltf(None);
    glb_of(json.as_bytes(), &bin)
}

/// A GLB file of `json` (padded with spaces to 4 bytes) and the binary
/// chunk `bin` (whose length the caller keeps a multiple of 4).
pub fn glb_of(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let mut j = json.to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let total = 12 + 8 + j.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    out
}

// ------------------------------------------------------------- photometry

/// Design values of the photometric assets, used by the tests as the
/// independent expectation.
pub mod design {
    use super::PI;
    /// Downlight: I(γ) = I0 cos γ below the horizon; flux π I0.
    /// Lamp 1000 lm, luminaire efficiency 0.8 → I0 = 800/π cd.
    pub const DOWNLIGHT_LAMP_LM: f64 = 1000.0;
    pub const DOWNLIGHT_FLUX_LM: f64 = 800.0;
    pub fn downlight(gamma_deg: f64) -> f64 {
        if gamma_deg > 90.0 {
            0.0
        } else {
            DOWNLIGHT_FLUX_LM / PI * gamma_deg.to_radians().cos()
        }
    }
    /// Wall-washer: I(C, γ) = I0 cos γ (1 + 0.8 sin γ sin C), C
    /// counter-clockwise seen from above from C0: its peak is in the C90
    /// plane; single-valued at the pole. Flux π I0 (the sin C term
    /// integrates to zero).
    /// Lamp 1500 lm, LOR 70 % → I0 = 1050/π cd.
    pub const WALLWASHER_LAMP_LM: f64 = 1500.0;
    pub const WALLWASHER_FLUX_LM: f64 = 1050.0;
    pub fn wallwasher(c_deg: f64, gamma_deg: f64) -> f64 {
        if gamma_deg > 90.0 {
            0.0
        } else {
            WALLWASHER_FLUX_LM / PI
                * gamma_deg.to_radians().cos()
                * (1.0 + 0.8 * gamma_deg.to_radians().sin() * c_deg.to_radians().sin())
        }
    }
    /// Batwing: I(γ) = I0 cos γ (1 + 3 sin² γ); flux 2π I0 (1/2 + 3/4) = 2.5 π I0.
    /// Absolute photometry in the IES file, 1200 lm; LDT: lamp 2000 lm, LOR 60 %.
    pub const BATWING_FLUX_LM: f64 = 1200.0;
    pub const BATWING_LDT_LAMP_LM: f64 = 2000.0;
    pub fn batwing(gamma_deg: f64) -> f64 {
        if gamma_deg > 90.0 {
            0.0
        } else {
            let g = gamma_deg.to_radians();
            BATWING_FLUX_LM / (2.5 * PI) * g.cos() * (1.0 + 3.0 * g.sin().powi(2))
        }
    }
}

pub fn grid(step: f64, last: f64) -> Vec<f64> {
    let n = (last / step).round() as usize;
    (0..=n).map(|k| k as f64 * step).collect()
}

fn wrap_numbers(s: &mut String, values: &[f64]) {
    for chunk in values.chunks(8) {
        let line: Vec<String> = chunk.iter().map(|v| format!("{v:.3}")).collect();
        writeln!(s, "{}", line.join(" ")).unwrap();
    }
}

/// An IES file: `version` line, keywords, record 1 fields, angles, table.
pub fn ies(
    version: &str,
    keywords: &[&str],
    lumens: f64,
    multiplier: f64,
    v: &[f64],
    h: &[f64],
    cd: impl Fn(f64, f64) -> f64,
) -> String {
    let mut s = String::new();
    if !version.is_empty() {
        writeln!(s, "{version}").unwrap();
    }
    for k in keywords {
        writeln!(s, "{k}").unwrap();
    }
    writeln!(s, "TILT=NONE").unwrap();
    writeln!(
        s,
        "1 {lumens} {multiplier} {} {} 1 2 0.1 0.1 0.05",
        v.len(),
        h.len()
    )
    .unwrap();
    let gen_code = if version.starts_with("IES:LM-63-2019") {
        "1.10000"
    } else {
        "1"
    };
    writeln!(s, "1.0 {gen_code} 20").unwrap();
    wrap_numbers(&mut s, v);
    wrap_numbers(&mut s, h);
    for &c in h {
        let row: Vec<f64> = v.iter().map(|&g| cd(c, g) / multiplier).collect();
        wrap_numbers(&mut s, &row);
    }
    s
}

pub fn downlight_ies() -> String {
    ies(
        "IESNA:LM-63-2002",
        &[
            "[TEST] scanlux fixture",
            "[MANUFAC] scanlux",
            "[LUMCAT] DL-1",
            "[LUMINAIRE] symmetric downlight, I = I0 cos(gamma)",
        ],
        design::DOWNLIGHT_LAMP_LM,
        1.0,
        &grid(5.0, 90.0),
        &[0.0],
        |_, g| design::downlight(g),
    )
}

pub fn wallwasher_ies() -> String {
    ies(
        "IESNA:LM-63-1995",
        &[
            "[TEST] scanlux fixture",
            "[MANUFAC] scanlux",
            "[LUMINAIRE] asymmetric wall-washer, peak in the C90 plane",
        ],
        design::WALLWASHER_LAMP_LM,
        1.0,
        &grid(5.0, 90.0),
        &grid(15.0, 360.0),
        design::wallwasher,
    )
}

pub fn batwing_ies() -> String {
    // Absolute photometry, written with a candela multiplier of 2.
    ies(
        "IES:LM-63-2019",
        &[
            "[TEST] scanlux fixture",
            "[TESTLAB] scanlux",
            "[ISSUEDATE] 2026-12-15",
            "[MANUFAC] scanlux",
            "[LUMINAIRE] batwing, I = I0 cos(g)(1 + 3 sin^2 g)",
        ],
        -1.0,
        2.0,
        &grid(2.5, 90.0),
        &[0.0],
        |_, g| design::batwing(g),
    )
}

/// A EULUMDAT file: `isym`, the C planes (all Mc listed), γ grid, lamp flux,
/// LOR %, and the absolute candela function.
pub fn ldt(
    name: &str,
    isym: u32,
    mc: usize,
    ng: usize,
    lamp_lm: f64,
    lor: f64,
    cd: impl Fn(f64, f64) -> f64,
) -> String {
    let dc = 360.0 / mc as f64;
    let dg = 180.0 / (ng - 1) as f64;
    let c: Vec<f64> = (0..mc).map(|k| k as f64 * dc).collect();
    let g: Vec<f64> = (0..ng).map(|k| k as f64 * dg).collect();
    let ityp = if isym == 1 { 1 } else { 3 };
    let mut s = String::new();
    for line in [
        "scanlux test fixtures".to_owned(),
        ityp.to_string(),
        isym.to_string(),
        mc.to_string(),
        dc.to_string(),
        ng.to_string(),
        dg.to_string(),
        "scanlux-fixture".to_owned(),
        name.to_owned(),
        "1".to_owned(),
        format!("{}.ldt", name.replace(' ', "_")),
        "2026-12-15 scanlux".to_owned(),
        "600".to_owned(),
        "100".to_owned(),
        "80".to_owned(),
        "580".to_owned(),
        "80".to_owned(),
        "0".to_owned(),
        "0".to_owned(),
        "0".to_owned(),
        "0".to_owned(),
        "100".to_owned(),
        lor.to_string(),
        "1.0".to_owned(),
        "0".to_owned(),
        "1".to_owned(),
        "1".to_owned(),
        "LED".to_owned(),
        lamp_lm.to_string(),
        "3000K".to_owned(),
        "1B".to_owned(),
        "20".to_owned(),
    ] {
        writeln!(s, "{line}").unwrap();
    }
    for k in 0..10 {
        writeln!(s, "{:.3}", 0.4 + 0.05 * k as f64).unwrap();
    }
    for v in &c {
        writeln!(s, "{v}").unwrap();
    }
    for v in &g {
        writeln!(s, "{v}").unwrap();
    }
    let stored: Vec<f64> = match isym {
        0 => c.clone(),
        1 => vec![0.0],
        2 => c[..=mc / 2].to_vec(),
        3 => (0..=mc / 2).map(|k| c[(3 * mc / 4 + k) % mc]).collect(),
        _ => c[..=mc / 4].to_vec(),
    };
    for cc in stored {
        for &gg in &g {
            writeln!(s, "{:.3}", cd(cc, gg) * 1000.0 / lamp_lm).unwrap();
        }
    }
    s
}

pub fn downlight_ldt() -> String {
    // Quadrant symmetry (Isym 4) of a rotationally symmetric curve.
    ldt(
        "symmetric downlight",
        4,
        24,
        37,
        design::DOWNLIGHT_LAMP_LM,
        80.0,
        |_, g| design::downlight(g),
    )
}

pub fn wallwasher_ldt() -> String {
    ldt(
        "asymmetric wall-washer",
        0,
        24,
        37,
        design::WALLWASHER_LAMP_LM,
        70.0,
        design::wallwasher,
    )
}

pub fn batwing_ldt() -> String {
    ldt(
        "batwing",
        1,
        1,
        73,
        design::BATWING_LDT_LAMP_LM,
        60.0,
        |_, g| design::batwing(g),
    )
}

// ------------------------------------------------------------------ scenes

pub const BOX_ROOM_TOML: &str = r#"# A 5 × 3 × 6 m box room with one light of every kind.
[scene]
geometry = "box_room.obj"
scale = 1.0

[camera]
eye = [2.5, 1.5, 5.9]
look_at = [2.5, 1.3, 0.0]
up = [0.0, 1.0, 0.0]
fov_y_deg = 60.0
width = 320
height = 240

[render]
shading = "gouraud"
tolerance = 0.01
exposure = "auto"
ambient = 0.0

[[light]]
kind = "point"
name = "pendant"
position = [2.5, 2.9, 2.0]
axis = [0.0, -1.0, 0.0]
intensity = 800.0
distribution = "nishita"

[[light]]
kind = "linear"
name = "tube"
from = [1.0, 2.9, 1.0]
to = [4.0, 2.9, 1.0]
intensity = 120.0

[[light]]
kind = "area"
name = "panel"
vertices = [[2.0, 2.99, 4.0], [3.0, 2.99, 4.0], [3.0, 2.99, 5.0], [2.0, 2.99, 5.0]]
luminance = 2000.0
color = [1.0, 0.95, 0.9]

[[light]]
kind = "directional"
name = "sun"
direction = [0.3, -1.0, 0.2]
illuminance = 10000.0
"#;

pub fn table_room_toml(geometry: &str) -> String {
    format!(
        r#"# The room with a table; the glTF forms add a point and a spot light.
[scene]
geometry = "{geometry}"

[[light]]
kind = "point"
name = "wall-washer"
position = [0.3, 2.9, 3.0]
axis = [0.0, -1.0, 0.0]
up = [0.0, 0.0, 1.0]
distribution = {{ ldt = "../../../../assets/photometry/wallwasher.ldt" }}
"#
    )
}

pub const PHOTOMETRY_TOML: &str = r#"# Every shipped photometric file in the box room.
[scene]
geometry = "box_room.obj"

[[light]]
kind = "point"
name = "downlight ies"
position = [1.0, 2.9, 1.5]
distribution = { ies = "../../../../assets/photometry/downlight.ies" }

[[light]]
kind = "point"
name = "downlight ldt"
position = [4.0, 2.9, 1.5]
distribution = { ldt = "../../../../assets/photometry/downlight.ldt" }

[[light]]
kind = "point"
name = "washer ies"
position = [0.3, 2.9, 3.0]
up = [0.0, 0.0, 1.0]
distribution = { ies = "../../../../assets/photometry/wallwasher.ies" }

[[light]]
kind = "point"
name = "washer ldt"
position = [4.7, 2.9, 3.0]
up = [0.0, 0.0, -1.0]
distribution = { ldt = "../../../../assets/photometry/wallwasher.ldt" }

[[light]]
kind = "point"
name = "batwing ies"
position = [1.0, 2.9, 4.5]
intensity = 0.5
distribution = { ies = "../../../../assets/photometry/batwing.ies" }

[[light]]
kind = "point"
name = "batwing ldt"
position = [4.0, 2.9, 4.5]
distribution = { ldt = "../../../../assets/photometry/batwing.ldt" }
"#;

pub const DISTRIBUTIONS_TOML: &str = r#"# One point light per distribution form.
[scene]
geometry = "box_room.obj"

[[light]]
kind = "point"
position = [1.0, 2.9, 1.0]
intensity = 800.0
distribution = "nishita"

[[light]]
kind = "point"
position = [2.0, 2.9, 1.0]
intensity = 100.0
distribution = "isotropic"

[[light]]
kind = "point"
position = [3.0, 2.9, 1.0]
intensity = 500.0
distribution = { cosine_power = 2.0 }

[[light]]
kind = "point"
position = [4.0, 2.9, 1.0]
intensity = 600.0
distribution = { step_deg = 10.0, relative = [1.0, 0.97, 0.9, 0.8, 0.65, 0.5, 0.3, 0.15, 0.05, 0.0] }

[[light]]
kind = "point"
position = [1.0, 2.9, 3.0]
intensity = 400.0
distribution = { angles_deg = [0.0, 15.0, 40.0, 90.0], relative = [1.0, 0.9, 0.4, 0.0] }

[[light]]
kind = "point"
position = [2.0, 2.9, 3.0]
intensity = 1000.0
distribution = { spot = { inner_deg = 20.0, outer_deg = 30.0 } }

[[light]]
kind = "point"
position = [3.0, 2.9, 3.0]
distribution = { ies = "../../../../assets/photometry/downlight.ies" }

[[light]]
kind = "point"
position = [4.0, 2.9, 3.0]
intensity = 2.0
distribution = { ldt = "../../../../assets/photometry/batwing.ldt" }
"#;

/// Every generated file: (path, bytes).
pub fn all_files() -> Vec<(PathBuf, Vec<u8>)> {
    let f = fixtures_dir();
    let a = assets_dir();
    let (gltf_json, gltf_bin) = gltf(Some("table_room.bin"));
    let tri = triangulated(&[room(), table()]);
    vec![
        (f.join("rooms.mtl"), mtl().into_bytes()),
        (
            f.join("box_room.obj"),
            obj(&[room()], "rooms.mtl").into_bytes(),
        ),
        (
            f.join("table_room.obj"),
            obj(&[room(), table()], "rooms.mtl").into_bytes(),
        ),
        (
            f.join("table_room_tri.obj"),
            obj(&tri, "rooms.mtl").into_bytes(),
        ),
        (f.join("table_room.gltf"), gltf_json.into_bytes()),
        (f.join("table_room.bin"), gltf_bin),
        (f.join("table_room.glb"), glb()),
        (f.join("box_room.toml"), BOX_ROOM_TOML.as_bytes().to_vec()),
        (
            f.join("table_room_obj.toml"),
            table_room_toml("table_room.obj").into_bytes(),
        ),
        (
            f.join("table_room_gltf.toml"),
            table_room_toml("table_room.gltf").into_bytes(),
        ),
        (
            f.join("table_room_glb.toml"),
            table_room_toml("table_room.glb").into_bytes(),
        ),
        (
            f.join("photometry.toml"),
            PHOTOMETRY_TOML.as_bytes().to_vec(),
        ),
        (
            f.join("distributions.toml"),
            DISTRIBUTIONS_TOML.as_bytes().to_vec(),
        ),
        (a.join("downlight.ies"), downlight_ies().into_bytes()),
        (a.join("wallwasher.ies"), wallwasher_ies().into_bytes()),
        (a.join("batwing.ies"), batwing_ies().into_bytes()),
        (a.join("downlight.ldt"), downlight_ldt().into_bytes()),
        (a.join("wallwasher.ldt"), wallwasher_ldt().into_bytes()),
        (a.join("batwing.ldt"), batwing_ldt().into_bytes()),
    ]
}
