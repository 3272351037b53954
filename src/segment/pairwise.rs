//! Pairwise distances D̃0(i) = D̃(i, i') between symmetric partners (paper eq 4), computed
//! lazily with the heuristics of §3.3: fronts stop when the partner is reached, are abandoned
//! once they exceed the current D̃_l(i), and are skipped when the Euclidean lower bound
//! √2·‖s_i − s_i'‖ already exceeds D̃_l(i).
//!
//! Beyond the paper, every pair of fronts run for one vertex i also bounds D̃0 near it: for a
//! vertex k reached by the front from i with k' reached by the front from i', the triangle
//! inequality gives D(k, k') ≤ D(k, i) + D(i, i') + D(i', k') and
//! D(k, k') ≥ D(i, i') − D(k, i) − D(i', k'). These bounds (widened by a safety margin for the
//! fast-marching error) let the greedy selection skip most candidates without a front.
//!
//! Each vertex keeps an interval [lo, hi] that contains D̃0; it is exact when lo = hi. The
//! intervals only shrink, so they stay valid as D̃_l decreases over the iterations.

use super::fronts::Marcher;
use crate::geodesic::{FmmOptions, GeodesicError, Workspace};
use serde::Serialize;

/// Relative widening of the propagated bounds, covering the fast-marching error.
const RELATIVE_SLACK: f64 = 0.03;

/// Counters of the pairwise stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct PairwiseStats {
    /// Pairs whose D̃0 was computed exactly.
    pub exact: usize,
    /// Pairs whose fronts were abandoned once they exceeded D̃_l.
    pub abandoned: usize,
}

/// Bounds [lo, hi] of D̃0 per vertex (#V), and the buffers of its fronts.
pub(crate) struct Pairwise<'a> {
    partner: &'a [u32],
    lo: Vec<f64>,
    hi: Vec<f64>,
    slack: f64,
    ws_a: Workspace,
    ws_b: Workspace,
    pub stats: PairwiseStats,
}

impl<'a> Pairwise<'a> {
    /// Self-symmetric vertices get D̃0 = +inf exactly (eq 4); the others start from the
    /// Euclidean lower bound. `slack` (mesh units) widens propagated bounds.
    pub fn new(partner: &'a [u32], positions: &'a [[f64; 3]], slack: f64) -> Pairwise<'a> {
        let n = partner.len();
        let mut lo = vec![0.0; n];
        let hi = vec![f64::INFINITY; n];
        for (i, &j) in partner.iter().enumerate() {
            if j as usize == i {
                lo[i] = f64::INFINITY;
            } else {
                lo[i] = std::f64::consts::SQRT_2 * euclid(positions[i], positions[j as usize]);
            }
        }
        Pairwise {
            partner,
            lo,
            hi,
            slack,
            ws_a: Workspace::new(n),
            ws_b: Workspace::new(n),
            stats: PairwiseStats::default(),
        }
    }

    /// Upper bound of the FPS criterion min{D̃0(i), D̃_l(i)} (eq 5) from what is known, and
    /// whether it is exact.
    pub fn criterion_bound(&self, i: usize, dl: f64) -> (f64, bool) {
        let (lo, hi) = (self.lo[i], self.hi[i]);
        if lo >= dl {
            (dl, true)
        } else {
            (hi.min(dl), lo == hi)
        }
    }

    fn set_exact(&mut self, i: u32, j: u32, value: f64) {
        for v in [i as usize, j as usize] {
            self.lo[v] = value;
            self.hi[v] = value;
        }
    }

    fn raise_lower(&mut self, i: u32, j: u32, value: f64) {
        for v in [i as usize, j as usize] {
            self.lo[v] = self.lo[v].max(value);
        }
    }

    /// The exact criterion min{D̃0(i), D̃_l(i)} for vertex `i` with partner `j`, computing
    /// D̃0(i) = √(D(i,i')² + D(i',i)²) only as far as needed (§3.3). D̃0(i') = D̃0(i), so both
    /// entries are filled. Two fronts at most, each stopped at the partner and capped by dl;
    /// their values bound D̃0 at the vertices they reached.
    pub fn exact_criterion(
        &mut self,
        i: u32,
        j: u32,
        dl: f64,
        marcher: &mut Marcher,
        base: &FmmOptions,
    ) -> Result<f64, GeodesicError> {
        let (bound, exact) = self.criterion_bound(i as usize, dl);
        if exact {
            return Ok(bound);
        }
        let capped = FmmOptions {
            max_distance: dl,
            ..*base
        };
        let a = marcher.point_to_point(i, j, &capped, &mut self.ws_a)?;
        if a >= dl {
            return Ok(self.abandon(i, j, if a.is_finite() { a } else { dl }, dl));
        }
        let capped = FmmOptions {
            max_distance: (dl * dl - a * a).max(0.0).sqrt(),
            ..*base
        };
        let b = marcher.point_to_point(j, i, &capped, &mut self.ws_b)?;
        if !b.is_finite() {
            return Ok(self.abandon(i, j, dl, dl));
        }
        let d0 = (a * a + b * b).sqrt();
        self.set_exact(i, j, d0);
        self.stats.exact += 1;
        self.propagate(a, b);
        Ok(d0.min(dl))
    }

    /// Records that D̃0 ≥ `lower` (≥ dl); with an unbounded front an unreached partner means
    /// D̃0 = +inf exactly. Returns the criterion, dl.
    fn abandon(&mut self, i: u32, j: u32, lower: f64, dl: f64) -> f64 {
        if dl.is_infinite() {
            self.set_exact(i, j, f64::INFINITY);
        } else {
            self.raise_lower(i, j, lower);
        }
        self.stats.abandoned += 1;
        dl
    }

    /// Bounds D̃0 at the vertices k reached by the front from i (distances in `ws_a`) whose
    /// partner k' was reached by the front from i' (`ws_b`), given A = D(i, i'), B = D(i', i).
    fn propagate(&mut self, big_a: f64, big_b: f64) {
        let (da, db) = (self.ws_a.distances(), self.ws_b.distances());
        for &k in self.ws_a.frozen() {
            let kp = self.partner[k as usize];
            let (x, y) = (da[k as usize], db[kp as usize]);
            if !y.is_finite() || kp == k {
                continue;
            }
            let up = ((x + big_a + y).powi(2) + (y + big_b + x).powi(2)).sqrt();
            let up = up * (1.0 + RELATIVE_SLACK) + self.slack;
            let (l1, l2) = ((big_a - x - y).max(0.0), (big_b - x - y).max(0.0));
            let down = (l1 * l1 + l2 * l2).sqrt() * (1.0 - RELATIVE_SLACK) - self.slack;
            for v in [k as usize, kp as usize] {
                if self.lo[v] == self.hi[v] {
                    continue;
                }
                if up >= self.lo[v] {
                    self.hi[v] = self.hi[v].min(up);
                }
                if down <= self.hi[v] {
                    self.lo[v] = self.lo[v].max(down);
                }
            }
        }
    }

    /// Computes D̃0 exactly for every proper pair with full fronts (the `--exact-naive`
    /// reference mode). Cost: two full fronts per proper pair.
    pub fn compute_all(
        &mut self,
        marcher: &mut Marcher,
        base: &FmmOptions,
    ) -> Result<(), GeodesicError> {
        for i in 0..self.partner.len() as u32 {
            let j = self.partner[i as usize];
            if i >= j {
                continue;
            }
            marcher.run(&[crate::geodesic::Source::at(i)], base, &mut self.ws_a)?;
            let a = self.ws_a.distances()[j as usize];
            marcher.run(&[crate::geodesic::Source::at(j)], base, &mut self.ws_b)?;
            let b = self.ws_b.distances()[i as usize];
            self.set_exact(i, j, (a * a + b * b).sqrt());
            self.stats.exact += 1;
        }
        Ok(())
    }
}

fn euclid(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
