//! The hierarchical solve: the sides and their root elements, root links,
//! and the rounds of refinement ([`crate::refine`]) and Jacobi iteration
//! with push–pull ([`crate::jacobi`]).

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;

use rayon::prelude::*;
use scanlux_geom::DVec3;
use scanlux_visibility::Occluders;
use scanlux_visibility::tolerance::COINCIDENCE_REL;

use crate::element::Element;
use crate::link::{self, Link, SideInfo};
use crate::settings::{MIN_ELEMENT_REL, Settings};
use crate::solution::{Solution, SolveStats};
use crate::surface::{self, DirectField, Reflectance, Surface};
use crate::{RadiosityError, lux};

/// One side of a surface.
#[derive(Clone, Debug)]
pub(crate) struct Side {
    /// Occluder face and the side's unit normal.
    pub info: SideInfo,
    /// Reflectance, RGB (the surface's mean when textured).
    pub rho: [f64; 3],
    /// The surface's varying reflectance, if any.
    pub texture: Option<Arc<dyn Reflectance>>,
    /// Root element.
    pub root: u32,
    /// Root links from this side as an emitter exist.
    pub linked: bool,
}

/// The state of a solve (becomes the [`Solution`]).
pub(crate) struct Hierarchy {
    pub sides: Vec<Side>,
    pub elems: Vec<Element>,
    /// Links into each element (index = receiver element).
    pub in_links: Vec<Vec<Link>>,
    /// Indirect illuminance gathered by each element's own links, RGB lux.
    pub gathered: Vec<[f64; 3]>,
    /// Indirect illuminance: at leaves the sum over the path from the root,
    /// at inner elements the area average of the children. RGB lux.
    pub e_ind: Vec<[f64; 3]>,
    /// Luminance (cd/m²), RGB: ρ(E_d + E_i)/π at leaves, area averages above.
    pub lum: Vec<[f64; 3]>,
    /// The dark floor (lux).
    pub floor: f64,
    /// Coincidence tolerance (m).
    pub tol: f64,
    /// Smallest element area (m²).
    pub min_area: f64,
    /// Largest reflectance of any channel of any element.
    pub rho_max: f64,
    /// Interned occluder lists of the links (ascending primitive ids), by
    /// `Link::occluders`; entry [`link::CLEAR`] is the empty list. Children
    /// of a link mostly keep its list (or lose entries), so interning keeps
    /// one copy per distinct list.
    pub lists: Vec<Box<[u32]>>,
    /// Where each list is in `lists` (used while links are added).
    list_ids: HashMap<Box<[u32]>, u32>,
}

/// Solves for the indirect illuminance.
///
/// `surfaces` are the reflecting polygons (each names its occluder face);
/// `occluders` are the scene's faces for visibility (usually the same
/// polygons); `direct` gives the direct light; `progress(done, total)` is
/// called after each refinement round.
pub fn solve<'o>(
    surfaces: &[Surface],
    occluders: &'o Occluders,
    direct: &dyn DirectField,
    settings: &Settings,
    progress: &dyn Fn(u64, u64),
) -> Result<Solution<'o>, RadiosityError> {
    settings.check()?;
    check_size(surfaces.len(), settings)?;
    let t0 = Instant::now();
    let mut h = Hierarchy::new(surfaces, occluders.face_count())?;
    let ids: Vec<u32> = (0..h.elems.len() as u32).collect();
    h.sample_direct(&ids, direct);
    h.push_pull();
    let t_setup = t0.elapsed().as_secs_f64();
    let mut stats = h.run_rounds(occluders, direct, settings, progress);
    stats.seconds_setup = t_setup;
    h.list_ids = HashMap::new(); // only needed while links are added
    Ok(Solution::new(
        h,
        surfaces,
        occluders,
        settings.tolerance,
        stats,
    ))
}

/// The two sides of every surface (front, then back with the vertices
/// reversed) and their root elements, and the largest reflectance of any
/// channel; each surface is checked against the `faces` occluder faces.
fn root_sides(
    surfaces: &[Surface],
    faces: usize,
) -> Result<(Vec<Side>, Vec<Element>, f64), RadiosityError> {
    let mut sides = Vec::with_capacity(2 * surfaces.len());
    let mut elems = Vec::with_capacity(2 * surfaces.len());
    let mut rho_max: f64 = 0.0;
    for (i, s) in surfaces.iter().enumerate() {
        let plane = surface::check(i, s, faces)?;
        rho_max = s.rho.iter().copied().fold(rho_max, f64::max);
        for back in [false, true] {
            let mut poly = s.vertices.clone();
            let normal = if back {
                poly.reverse();
                -plane.normal
            } else {
                plane.normal
            };
            let side = sides.len() as u32;
            sides.push(Side {
                info: SideInfo {
                    face: s.face,
                    normal,
                },
                rho: s.rho,
                texture: s.texture.clone(),
                root: elems.len() as u32,
                linked: false,
            });
            let mut root = Element::new(side, poly, 0);
            root.set_reflectance(s.rho, s.texture.as_deref());
            rho_max = root.rho.iter().copied().fold(rho_max, f64::max);
            elems.push(root);
        }
    }
    Ok((sides, elems, rho_max))
}

impl Hierarchy {
    /// The hierarchy of the root elements of `surfaces` (checked against the
    /// `faces` occluder faces), with no links and no light yet; the
    /// coincidence tolerance (m) and the smallest element area (m²) follow
    /// from the surfaces' bounds.
    fn new(surfaces: &[Surface], faces: usize) -> Result<Self, RadiosityError> {
        let (sides, elems, rho_max) = root_sides(surfaces, faces)?;
        let bounds = scanlux_geom::Bounds3::from_points(
            surfaces.iter().flat_map(|s| s.vertices.iter().copied()),
        );
        let scale = bounds.magnitude().max(bounds.extent().max_element());
        let diameter = bounds.extent().length();
        let n = elems.len();
        Ok(Hierarchy {
            sides,
            elems,
            in_links: vec![Vec::new(); n],
            gathered: vec![[0.0; 3]; n],
            e_ind: vec![[0.0; 3]; n],
            lum: vec![[0.0; 3]; n],
            floor: 0.0,
            tol: COINCIDENCE_REL * scale.max(f64::MIN_POSITIVE),
            min_area: (MIN_ELEMENT_REL * diameter).powi(2),
            rho_max,
            lists: vec![Box::from([])],
            list_ids: HashMap::from([(Box::from([]), link::CLEAR)]),
        })
    }

    /// The root links and first iteration, then up to `settings.max_rounds`
    /// rounds of refinement, linking and iteration (until the link budget is
    /// reached or a round refines nothing); `progress(done, total)` after
    /// each round. The statistics' link, refine and iterate times are
    /// filled in (seconds), not the set-up time.
    fn run_rounds(
        &mut self,
        occluders: &Occluders,
        direct: &dyn DirectField,
        settings: &Settings,
        progress: &dyn Fn(u64, u64),
    ) -> SolveStats {
        let mut stats = SolveStats::default();
        let t1 = Instant::now();
        self.link_lit_sides(occluders);
        let mut t_link = t1.elapsed().as_secs_f64();
        let t2 = Instant::now();
        let (it, res) = self.iterate(settings);
        let mut t_iterate = t2.elapsed().as_secs_f64();
        stats.iterations += it;
        stats.residual_bound = res;
        let mut t_refine = 0.0;
        let total = u64::from(settings.max_rounds);
        progress(0, total);
        for round in 0..settings.max_rounds {
            if self.link_count() >= settings.max_links {
                stats.link_budget_hit = true;
                break;
            }
            let t = Instant::now();
            let refined = self.refine_round(occluders, direct, settings);
            self.push_pull();
            t_refine += t.elapsed().as_secs_f64();
            let t = Instant::now();
            self.link_lit_sides(occluders);
            t_link += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let (it, res) = self.iterate(settings);
            t_iterate += t.elapsed().as_secs_f64();
            stats.iterations += it;
            stats.residual_bound = res;
            stats.rounds = round + 1;
            progress(u64::from(round + 1), total);
            if refined == 0 {
                break;
            }
        }
        progress(total, total);
        stats.seconds_link = t_link;
        stats.seconds_refine = t_refine;
        stats.seconds_iterate = t_iterate;
        stats
    }
}

/// Refuses `surfaces` surfaces whose root links alone could exceed
/// `max_links` ([`RadiosityError::TooManySurfaces`]): every lit side links
/// to every other side, and a side lit by no source at first is lit by the
/// indirect light after a round, so S(S − 1) for S sides is what the rounds
/// can reach. Checked before anything is allocated.
///
/// [`solve`] checks it first; callers that choose whether to solve at all
/// (interreflection on by default where the solve takes the scene) ask it
/// without building anything.
pub fn check_size(surfaces: usize, settings: &Settings) -> Result<(), RadiosityError> {
    check_root_links(surfaces, settings.max_links)
}

/// [`check_size`] against a link budget.
fn check_root_links(surfaces: usize, max_links: usize) -> Result<(), RadiosityError> {
    let sides = (surfaces as u64).saturating_mul(2);
    let root_links = sides.saturating_mul(sides.saturating_sub(1));
    if root_links <= max_links as u64 {
        return Ok(());
    }
    // The largest n with 2n(2n − 1) ≤ max_links.
    let mut most = ((max_links as f64).sqrt() / 2.0) as u64 + 1;
    while most > 0 && (2 * most).saturating_mul(2 * most - 1) > max_links as u64 {
        most -= 1;
    }
    Err(RadiosityError::TooManySurfaces {
        surfaces,
        sides,
        root_links,
        max_links,
        most,
    })
}

impl Hierarchy {
    /// Total number of links.
    pub fn link_count(&self) -> usize {
        self.in_links.iter().map(Vec::len).sum()
    }

    /// Samples the direct light at the elements `ids` (in parallel, each
    /// element's mean and spread in a fixed order).
    pub(crate) fn sample_direct(&mut self, ids: &[u32], direct: &dyn DirectField) {
        let results: Vec<([f64; 3], [f64; 3])> = ids
            .par_iter()
            .map(|&e| {
                let el = &self.elems[e as usize];
                let side = &self.sides[el.side as usize];
                let (mut mean, mut lo, mut hi) = ([0.0; 3], [f64::INFINITY; 3], [0.0f64; 3]);
                for &(x, w) in &el.samples {
                    let d = direct.direct(side.info.face, x, side.info.normal);
                    for c in 0..3 {
                        let v = if d[c].is_finite() { d[c].max(0.0) } else { 0.0 };
                        mean[c] += w * v;
                        lo[c] = lo[c].min(v);
                        hi[c] = hi[c].max(v);
                    }
                }
                let spread = [0, 1, 2].map(|c| (hi[c] - lo[c]).max(0.0));
                (mean, spread)
            })
            .collect();
        for (&e, (mean, spread)) in ids.iter().zip(results) {
            self.elems[e as usize].direct = mean;
            self.elems[e as usize].direct_spread = spread;
        }
    }

    /// Root links from every side that now emits (luminance > 0) and has
    /// none yet, to every side it can light.
    fn link_lit_sides(&mut self, occluders: &Occluders) {
        let mut jobs = Vec::new();
        for s in 0..self.sides.len() {
            let root = self.sides[s].root;
            if self.sides[s].linked || lux(self.lum[root as usize]) <= 0.0 {
                continue;
            }
            self.sides[s].linked = true;
            for r in 0..self.sides.len() {
                if r != s {
                    jobs.push((self.sides[r].root, root, None));
                }
            }
        }
        self.add_links(occluders, &jobs);
    }

    /// Evaluates the links (receiver, emitter, occluder list of the parent
    /// link if any) in parallel and files them in job order (the lists are
    /// interned in that order too: deterministic).
    pub(crate) fn add_links(&mut self, occluders: &Occluders, jobs: &[(u32, u32, Option<u32>)]) {
        let links: Vec<Option<(Link, Vec<u32>)>> = jobs
            .par_iter()
            .map(|&(r, s, parent)| {
                let (re, se) = (&self.elems[r as usize], &self.elems[s as usize]);
                let (ri, si) = (
                    self.sides[re.side as usize].info,
                    self.sides[se.side as usize].info,
                );
                let within = parent.map(|i| &*self.lists[i as usize]);
                link::evaluate(occluders, re, ri, se, si, self.tol, within).map(|(mut l, list)| {
                    l.emitter = s;
                    (l, list)
                })
            })
            .collect();
        for (&(r, _, _), l) in jobs.iter().zip(links) {
            if let Some((mut l, list)) = l {
                l.occluders = self.intern(list);
                self.in_links[r as usize].push(l);
            }
        }
    }

    /// The index of `list` in the table of occluder lists (added if new).
    fn intern(&mut self, list: Vec<u32>) -> u32 {
        if list.is_empty() {
            return link::CLEAR;
        }
        let list = list.into_boxed_slice();
        if let Some(&i) = self.list_ids.get(&list) {
            return i;
        }
        let i = self.lists.len() as u32;
        self.lists.push(list.clone());
        self.list_ids.insert(list, i);
        i
    }
}

/// The leaf of side tree `root` holding point `p` (by the split planes).
pub(crate) fn leaf_path(elems: &[Element], root: u32, p: DVec3, mut visit: impl FnMut(u32)) -> u32 {
    let mut e = root;
    loop {
        visit(e);
        match elems[e as usize].children {
            None => return e,
            Some([a, b]) => {
                let (n, o) = elems[e as usize].split;
                e = if n.dot(p - o) >= 0.0 { a } else { b };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn root_links_are_checked_against_the_budget_before_anything_is_made() {
        // 3 surfaces: 6 sides, 30 ordered pairs.
        assert_eq!(check_root_links(3, 30), Ok(()));
        let e = check_root_links(4, 30).unwrap_err();
        assert_eq!(
            e,
            RadiosityError::TooManySurfaces {
                surfaces: 4,
                sides: 8,
                root_links: 56,
                max_links: 30,
                most: 3,
            }
        );
        let text = e.to_string();
        assert!(
            text.contains("up to about 3 surfaces") && text.contains("without interreflection")
        );
        // The default budget: 1000 surfaces (2000 sides, 3 998 000 pairs).
        let most = match check_root_links(1001, Settings::default().max_links) {
            Err(RadiosityError::TooManySurfaces { most, .. }) => most,
            other => panic!("{other:?}"),
        };
        assert_eq!(most, 1000);
        assert_eq!(
            check_root_links(1000, Settings::default().max_links),
            Ok(())
        );
        // Counts that would overflow are refused, not wrapped.
        assert!(check_root_links(usize::MAX, 4_000_000).is_err());
    }
}
