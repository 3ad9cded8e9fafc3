//! The bench scenes (shared by `benches/solve.rs` and `examples/speed.rs`):
//! a closed box with each wall split k×k, and a furnished room (a 6 × 3 × 8 m
//! room with table tops and a partition, walls split k×k).

#![allow(dead_code)]

use scanlux_geom::DVec3;
use scanlux_radiosity::{DirectField, Surface};
use scanlux_visibility::Occluders;

fn grid(origin: DVec3, u: DVec3, v: DVec3, k: usize, out: &mut Vec<Vec<DVec3>>) {
    for i in 0..k {
        for j in 0..k {
            let p =
                |a: usize, b: usize| origin + u * (a as f64 / k as f64) + v * (b as f64 / k as f64);
            out.push(vec![p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
}

pub fn box_walls(size: DVec3, k: usize, out: &mut Vec<Vec<DVec3>>) {
    let (x, y, z) = (DVec3::X * size.x, DVec3::Y * size.y, DVec3::Z * size.z);
    let o = DVec3::ZERO;
    for (origin, u, v) in [
        (o, z, x),
        (y, x, z),
        (o, y, z),
        (x, z, y),
        (o, x, y),
        (z, y, x),
    ] {
        grid(origin, u, v, k, out);
    }
}

/// The furnished room: walls k×k, `tables` table tops (both sides reflect)
/// and a partition wall (a two-sided quad) across part of the room.
pub fn furnished(k: usize, tables: usize) -> Vec<Vec<DVec3>> {
    let mut polys = Vec::new();
    box_walls(DVec3::new(6.0, 3.0, 8.0), k, &mut polys);
    for t in 0..tables {
        let (cx, cz) = (1.0 + 1.3 * (t % 4) as f64, 1.0 + 1.6 * (t / 4) as f64);
        polys.push(vec![
            DVec3::new(cx, 0.75, cz),
            DVec3::new(cx, 0.75, cz + 0.8),
            DVec3::new(cx + 0.9, 0.75, cz + 0.8),
            DVec3::new(cx + 0.9, 0.75, cz),
        ]);
    }
    polys.push(vec![
        DVec3::new(0.0, 0.0, 5.5),
        DVec3::new(3.5, 0.0, 5.5),
        DVec3::new(3.5, 2.2, 5.5),
        DVec3::new(0.0, 2.2, 5.5),
    ]);
    polys
}

pub struct Lights<'a> {
    pub at: Vec<DVec3>,
    pub occ: &'a Occluders,
}

impl DirectField for Lights<'_> {
    fn direct(&self, face: u32, p: DVec3, n: DVec3) -> [f64; 3] {
        let mut e = 0.0;
        for &s in &self.at {
            let d = s - p;
            if n.dot(d) > 0.0 && self.occ.point_visible(p, n, s, Some(face)) {
                e += 300.0 * n.dot(d) / d.length().powi(3);
            }
        }
        [e; 3]
    }
}

pub fn scene(polys: &[Vec<DVec3>]) -> Vec<Surface> {
    polys
        .iter()
        .enumerate()
        .map(|(i, v)| Surface {
            face: i as u32,
            vertices: v.clone(),
            rho: [0.6, 0.55, 0.5],
            texture: None,
        })
        .collect()
}

/// (name, polygons, point lights): boxes of 6, 24, 96 faces, furnished
/// rooms of 11, 33, 67 faces.
pub fn cases() -> Vec<(String, Vec<Vec<DVec3>>, Vec<DVec3>)> {
    [1, 2, 4]
        .into_iter()
        .map(|k| {
            let mut p = Vec::new();
            box_walls(DVec3::new(4.0, 3.0, 5.0), k, &mut p);
            (
                format!("closed_box/{}_faces", p.len()),
                p,
                vec![DVec3::new(1.3, 2.1, 3.4)],
            )
        })
        .chain([(1, 4), (2, 8), (3, 12)].into_iter().map(|(k, t)| {
            let p = furnished(k, t);
            (
                format!("furnished_room/{}_faces", p.len()),
                p,
                vec![
                    DVec3::new(1.5, 2.8, 2.0),
                    DVec3::new(4.5, 2.8, 2.0),
                    DVec3::new(3.0, 2.8, 6.5),
                ],
            )
        }))
        .collect()
}

/// A 32 × 32 grid of floor points of a furnished room, with their faces.
pub fn floor_points(polys: &[Vec<DVec3>]) -> Vec<(u32, DVec3)> {
    (0..32 * 32)
        .map(|i| {
            let p = DVec3::new(
                6.0 * ((i % 32) as f64 + 0.5) / 32.0,
                0.0,
                8.0 * ((i / 32) as f64 + 0.5) / 32.0,
            );
            // The floor faces are the first k×k of the room.
            let face = (0..polys.len()).find(|&f| {
                let v = &polys[f];
                v.iter().all(|q| q.y == 0.0)
                    && (v.iter().map(|q| q.x).fold(f64::INFINITY, f64::min)
                        ..=v.iter().map(|q| q.x).fold(0.0, f64::max))
                        .contains(&p.x)
                    && (v.iter().map(|q| q.z).fold(f64::INFINITY, f64::min)
                        ..=v.iter().map(|q| q.z).fold(0.0, f64::max))
                        .contains(&p.z)
            });
            (face.unwrap() as u32, p)
        })
        .collect()
}

/// Polygons, their reflectances and the point lights (position, cd).
pub type ShippedRoom = (Vec<Vec<DVec3>>, Vec<[f64; 3]>, Vec<(DVec3, f64)>);

/// The shipped room (`assets/room/room.obj`, 230 triangles, ρ from
/// `room.mtl`) as surfaces, and its four lights as point sources of about
/// the same flux (a proxy: the tube and the panel as points at their
/// centres, the spots without their cones), for timing the solve.
pub fn shipped_room() -> Option<ShippedRoom> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/room");
    let obj = std::fs::read_to_string(dir.join("room.obj")).ok()?;
    let mtl = std::fs::read_to_string(dir.join("room.mtl")).ok()?;
    let mut kd = std::collections::HashMap::new();
    let mut name = String::new();
    for line in mtl.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.as_slice() {
            ["newmtl", n] => name = (*n).to_string(),
            ["Kd", r, g, b] => {
                kd.insert(name.clone(), [r, g, b].map(|x| x.parse::<f64>().unwrap()));
            }
            _ => {}
        }
    }
    let (mut v, mut polys, mut rho) = (Vec::new(), Vec::new(), Vec::new());
    let mut current = [0.5; 3];
    for line in obj.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first() {
            Some(&"v") => v.push(DVec3::new(
                w[1].parse().unwrap(),
                w[2].parse().unwrap(),
                w[3].parse().unwrap(),
            )),
            Some(&"usemtl") => current = kd[w[1]],
            Some(&"f") => {
                polys.push(
                    w[1..]
                        .iter()
                        .map(|i| v[i.split('/').next().unwrap().parse::<usize>().unwrap() - 1])
                        .collect(),
                );
                rho.push(current);
            }
            _ => {}
        }
    }
    let lights = vec![
        (DVec3::new(2.5, 2.7, 3.0), 300.0),
        (DVec3::new(3.6, 2.78, 2.0), 1080.0),
        (DVec3::new(1.25, 2.75, 0.5), 500.0),
        (DVec3::new(3.75, 2.75, 0.5), 500.0),
    ];
    Some((polys, rho, lights))
}

/// Point lights of given intensities (cd), lighting only what is below
/// them (the proxy for the shipped room's downward lights).
pub struct DownLights<'a> {
    pub at: Vec<(DVec3, f64)>,
    pub occ: &'a Occluders,
}

impl DirectField for DownLights<'_> {
    fn direct(&self, face: u32, p: DVec3, n: DVec3) -> [f64; 3] {
        let mut e = 0.0;
        for &(s, i) in &self.at {
            let d = s - p;
            if d.y > 0.0 && n.dot(d) > 0.0 && self.occ.point_visible(p, n, s, Some(face)) {
                e += i * n.dot(d) / d.length().powi(3);
            }
        }
        [e; 3]
    }
}
