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
//!
//! Candidates are resolved a small batch at a time, their fronts in parallel, and the results
//! applied in order, so the intervals are the same as if a sequential run had resolved the
//! same candidates.

use super::fronts::{FrontStats, Marcher};
use crate::geodesic::{FmmOptions, GeodesicError, Source, Workspace};
use rayon::prelude::*;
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

/// What the two fronts of one candidate found.
#[derive(Debug, Clone, Copy)]
enum Outcome {
    /// A = D(i, i') and B = D(i', i), both below the caps.
    Exact(f64, f64),
    /// D̃0 ≥ the value (≥ D̃_l(i)): the fronts were abandoned.
    Abandoned(f64),
}

/// One pairwise computation of a batch: the candidate i, its partner j, D̃_l(i), the
/// workspaces of its two fronts and what they found.
struct Slot {
    i: u32,
    j: u32,
    dl: f64,
    ws_a: Workspace,
    ws_b: Workspace,
    stats: FrontStats,
    outcome: Result<Outcome, GeodesicError>,
}

impl Slot {
    fn new(n: usize) -> Slot {
        Slot {
            i: 0,
            j: 0,
            dl: 0.0,
            ws_a: Workspace::new(n),
            ws_b: Workspace::new(n),
            stats: FrontStats::default(),
            outcome: Ok(Outcome::Abandoned(0.0)),
        }
    }

    /// Runs the front from i to i' capped at D̃_l(i), then (unless abandoned) the front from
    /// i' to i capped at √(D̃_l² − A²) (§3.3).
    fn run(&mut self, template: &Marcher, base: &FmmOptions) {
        let mut marcher = Marcher::new(template.mesh, template.geom);
        self.outcome = self.fronts(&mut marcher, base);
        self.stats = marcher.stats;
    }

    fn fronts(
        &mut self,
        marcher: &mut Marcher,
        base: &FmmOptions,
    ) -> Result<Outcome, GeodesicError> {
        let (i, j, dl) = (self.i, self.j, self.dl);
        let capped = FmmOptions {
            max_distance: dl,
            ..*base
        };
        let a = marcher.point_to_point(i, j, &capped, &mut self.ws_a)?;
        if a >= dl {
            return Ok(Outcome::Abandoned(if a.is_finite() { a } else { dl }));
        }
        let capped = FmmOptions {
            max_distance: (dl * dl - a * a).max(0.0).sqrt(),
            ..*base
        };
        let b = marcher.point_to_point(j, i, &capped, &mut self.ws_b)?;
        if !b.is_finite() {
            return Ok(Outcome::Abandoned(dl));
        }
        Ok(Outcome::Exact(a, b))
    }
}

/// Bounds [lo, hi] of D̃0 per vertex (#V), and the buffers of its fronts.
pub(crate) struct Pairwise<'a> {
    partner: &'a [u32],
    lo: Vec<f64>,
    hi: Vec<f64>,
    slack: f64,
    slots: Vec<Slot>,
    pub stats: PairwiseStats,
}

impl<'a> Pairwise<'a> {
    /// Self-symmetric vertices get D̃0 = +inf exactly (eq 4); the others start from the
    /// Euclidean lower bound. `slack` (mesh units) widens propagated bounds. `batch`: how
    /// many candidates [`Pairwise::exact_criteria`] resolves at once (in parallel).
    pub fn new(
        partner: &'a [u32],
        positions: &'a [[f64; 3]],
        slack: f64,
        batch: usize,
    ) -> Pairwise<'a> {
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
            slots: (0..batch.max(1)).map(|_| Slot::new(n)).collect(),
            stats: PairwiseStats::default(),
        }
    }

    /// How many candidates one call of [`Pairwise::exact_criteria`] takes.
    pub fn batch(&self) -> usize {
        self.slots.len()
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

    /// The exact criteria min{D̃0(i), D̃_l(i)} (eq 5) of the candidates `(i, D̃_l(i))` (at
    /// most [`Pairwise::batch`] of them, none exact yet), written to `out` in order. Each
    /// computes D̃0(i) = √(D(i,i')² + D(i',i)²) only as far as needed (§3.3), with two fronts
    /// at most, each stopped at the partner and capped by D̃_l; the candidates run in
    /// parallel, and their results are applied in order: D̃0(i') = D̃0(i) is recorded for
    /// both, and the fronts' values bound D̃0 at the vertices they reached.
    pub fn exact_criteria(
        &mut self,
        candidates: &[(u32, f64)],
        marcher: &mut Marcher,
        base: &FmmOptions,
        out: &mut Vec<f64>,
    ) -> Result<(), GeodesicError> {
        let used = candidates.len().min(self.slots.len());
        for (slot, &(i, dl)) in self.slots.iter_mut().zip(candidates) {
            (slot.i, slot.j, slot.dl) = (i, self.partner[i as usize], dl);
        }
        let template = &*marcher;
        if used == 1 {
            self.slots[0].run(template, base);
        } else {
            self.slots[..used]
                .par_iter_mut()
                .for_each(|slot| slot.run(template, base));
        }
        out.clear();
        for k in 0..used {
            let slot = &self.slots[k];
            marcher.stats.add(slot.stats);
            let (i, j, dl) = (slot.i, slot.j, slot.dl);
            let criterion = match slot.outcome.clone() {
                Err(e) => return Err(e),
                Ok(Outcome::Abandoned(lower)) => self.abandon(i, j, lower, dl),
                Ok(Outcome::Exact(a, b)) => {
                    let d0 = (a * a + b * b).sqrt();
                    self.set_exact(i, j, d0);
                    self.stats.exact += 1;
                    self.propagate(k, a, b);
                    d0.min(dl)
                }
            };
            out.push(criterion);
        }
        Ok(())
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

    /// Bounds D̃0 at the vertices k reached by the front from i (distances in slot `slot`'s
    /// `ws_a`) whose partner k' was reached by the front from i' (`ws_b`), given A = D(i, i'),
    /// B = D(i', i).
    fn propagate(&mut self, slot: usize, big_a: f64, big_b: f64) {
        let slot = &self.slots[slot];
        let (da, db) = (slot.ws_a.distances(), slot.ws_b.distances());
        for &k in slot.ws_a.frozen() {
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
            let slot = &mut self.slots[0];
            marcher.run(&[Source::at(i)], base, &mut slot.ws_a)?;
            let a = slot.ws_a.distances()[j as usize];
            marcher.run(&[Source::at(j)], base, &mut slot.ws_b)?;
            let b = slot.ws_b.distances()[i as usize];
            self.set_exact(i, j, (a * a + b * b).sqrt());
            self.stats.exact += 1;
        }
        Ok(())
    }
}

fn euclid(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
