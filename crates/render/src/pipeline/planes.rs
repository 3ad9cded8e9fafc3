//! The scene's faces grouped by the plane the camera sees them on, for the
//! indirect light's interpolation ([`super::indirect_fill`]).

use std::collections::BTreeMap;

use scanlux_geom::DVec3;

use crate::shading::{Surface, normal_toward};

/// Planes are told apart by their camera-facing unit normal and offset
/// quantised to this (normal components; metres for the offset): 1e-6 is
/// above the rounding of f32 coordinates in a room-sized export and far
/// below any fold or step modelled on purpose. Planes that straddle a
/// quantisation step can fall in two groups; their faces then interpolate
/// apart, which costs gathers, not accuracy.
const PLANE_QUANTUM: f64 = 1e-6;

/// Faces by plane: each face's group and each group's faces (ascending).
pub(super) struct Planes {
    of_face: Vec<u32>,
    faces: Vec<Vec<u32>>,
}

impl Planes {
    /// Groups `surfaces` (index = face id) by the plane of their side
    /// facing `eye`. Groups are numbered in the order of their first face.
    pub(super) fn new(surfaces: &[Surface], eye: DVec3) -> Self {
        let mut index: BTreeMap<[i64; 4], u32> = BTreeMap::new();
        let mut of_face = Vec::with_capacity(surfaces.len());
        let mut faces: Vec<Vec<u32>> = Vec::new();
        for (f, s) in surfaces.iter().enumerate() {
            let n = normal_toward(s, eye);
            let offset = n.dot(s.vertices[0]);
            // Saturating casts: a non-finite plane gets a group of its own
            // kind, harmless (its faces interpolate only among themselves).
            let key = [n.x, n.y, n.z, offset].map(|v| (v / PLANE_QUANTUM).round() as i64);
            let g = *index.entry(key).or_insert_with(|| {
                faces.push(Vec::new());
                (faces.len() - 1) as u32
            });
            faces[g as usize].push(f as u32);
            of_face.push(g);
        }
        Self { of_face, faces }
    }

    /// The group of face `face`.
    pub(super) fn of(&self, face: u32) -> u32 {
        self.of_face[face as usize]
    }

    /// The faces of group `group`, ascending.
    pub(super) fn faces(&self, group: u32) -> &[u32] {
        &self.faces[group as usize]
    }
}
