//! The Jacobi iteration: sweeps in which every element gathers Σ L_s·ḡ
//! over its links, then push–pull through each side's tree.

use rayon::prelude::*;

use crate::lux;
use crate::settings::{DARK_FLOOR_REL, ITERATION_SHARE, Settings};
use crate::solve::Hierarchy;

impl Hierarchy {
    /// Jacobi sweeps until the geometric-series bound on the remaining
    /// iteration error is below its share of the tolerance. Returns the
    /// sweeps done and that bound relative to the dark floor.
    pub(crate) fn iterate(&mut self, settings: &Settings) -> (u32, f64) {
        let factor = if self.rho_max > 0.0 {
            self.rho_max / (1.0 - self.rho_max)
        } else {
            0.0
        };
        let mut bound = 0.0;
        for it in 1..=settings.max_iterations {
            let gathered: Vec<[f64; 3]> = self
                .in_links
                .par_iter()
                .map(|links| {
                    let mut e = [0.0; 3];
                    for l in links {
                        let ls = self.lum[l.emitter as usize];
                        for c in 0..3 {
                            e[c] += ls[c] * l.g;
                        }
                    }
                    e
                })
                .collect();
            self.gathered = gathered;
            let delta = self.push_pull();
            let limit = ITERATION_SHARE * settings.tolerance * self.floor;
            bound = factor * delta;
            if bound <= limit || delta == 0.0 {
                return (
                    it,
                    if self.floor > 0.0 {
                        bound / self.floor
                    } else {
                        0.0
                    },
                );
            }
        }
        (
            settings.max_iterations,
            if self.floor > 0.0 {
                bound / self.floor
            } else {
                0.0
            },
        )
    }

    /// Push the gathered illuminance down each side's tree and pull the
    /// luminances up; updates the dark floor. Returns the largest change of
    /// any leaf's indirect illuminance (lux, any channel).
    pub fn push_pull(&mut self) -> f64 {
        let mut delta: f64 = 0.0;
        let (mut lit_area, mut lit_sum) = (0.0, 0.0);
        for s in 0..self.sides.len() {
            let root = self.sides[s].root;
            let (_, e, d) = self.pp(root, [0.0; 3], &mut delta);
            let total = lux(e) + lux(d);
            if total > 0.0 {
                let a = self.elems[root as usize].area;
                lit_area += a;
                lit_sum += a * total;
            }
        }
        self.floor = if lit_area > 0.0 {
            DARK_FLOOR_REL * lit_sum / lit_area
        } else {
            0.0
        };
        delta
    }

    /// Returns the element's (luminance, indirect, direct), area averages;
    /// a leaf's luminance is its own ρ(E_d + E_i)/π.
    fn pp(&mut self, el: u32, down: [f64; 3], delta: &mut f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let i = el as usize;
        let g = self.gathered[i];
        let e = [0, 1, 2].map(|c| down[c] + g[c]);
        match self.elems[i].children {
            None => {
                let (d, rho) = (self.elems[i].direct, self.elems[i].rho);
                for c in 0..3 {
                    *delta = delta.max((e[c] - self.e_ind[i][c]).abs());
                }
                self.e_ind[i] = e;
                self.lum[i] = [0, 1, 2].map(|c| rho[c] * (d[c] + e[c]) / std::f64::consts::PI);
                (self.lum[i], e, d)
            }
            Some([a, b]) => {
                let (la, ea, da) = self.pp(a, e, delta);
                let (lb, eb, db) = self.pp(b, e, delta);
                let (wa, wb) = (self.elems[a as usize].area, self.elems[b as usize].area);
                let w = wa + wb;
                let avg = |x: [f64; 3], y: [f64; 3]| [0, 1, 2].map(|c| (wa * x[c] + wb * y[c]) / w);
                self.lum[i] = avg(la, lb);
                self.e_ind[i] = avg(ea, eb);
                (self.lum[i], self.e_ind[i], avg(da, db))
            }
        }
    }
}
