//! Pairwise distances D̃0(i) = D̃(i, i') between symmetric partners (paper eq 4), computed
//! lazily with the heuristics of §3.3: fronts stop when the partner is reached, are abandoned
//! once they exceed the current D̃_l(i), and are skipped altogether when the Euclidean lower
//! bound √2·‖s_i − s_i'‖ already exceeds D̃_l(i).
//!
//! Every value kept is either exact or an absolute lower bound of D̃0(i), so it stays valid as
//! D̃_l decreases over the iterations; a lower bound that no longer exceeds D̃_l(i) is simply
//! recomputed when needed.

use super::fronts::Marcher;
use crate::geodesic::{FmmOptions, GeodesicError, Workspace};
use serde::Serialize;

const UNKNOWN: u8 = 0;
const EXACT: u8 = 1;
const AT_LEAST: u8 = 2;

/// Counters of the pairwise stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct PairwiseStats {
    /// Pairs whose D̃0 was computed exactly.
    pub exact: usize,
    /// Pairs skipped by the Euclidean lower bound.
    pub skipped_by_bound: usize,
    /// Pairs whose fronts were abandoned once they exceeded D̃_l.
    pub abandoned: usize,
}

/// D̃0 per vertex (#V) with its state: unknown, exact, or a lower bound.
pub(crate) struct Pairwise<'a> {
    positions: &'a [[f64; 3]],
    value: Vec<f64>,
    state: Vec<u8>,
    pub stats: PairwiseStats,
}

impl<'a> Pairwise<'a> {
    /// All pairs unknown; self-symmetric vertices get D̃0 = +inf exactly (eq 4).
    /// `positions` (#V) give the Euclidean lower bound.
    pub fn new(partner: &[u32], positions: &'a [[f64; 3]]) -> Pairwise<'a> {
        let n = partner.len();
        let mut p = Pairwise {
            positions,
            value: vec![f64::NAN; n],
            state: vec![UNKNOWN; n],
            stats: PairwiseStats::default(),
        };
        for (i, &j) in partner.iter().enumerate() {
            if j as usize == i {
                p.value[i] = f64::INFINITY;
                p.state[i] = EXACT;
            }
        }
        p
    }

    /// Upper bound of the FPS criterion min{D̃0(i), D̃_l(i)} (eq 5) from what is known, and
    /// whether it is exact.
    pub fn criterion_bound(&self, i: usize, dl: f64) -> (f64, bool) {
        match self.state[i] {
            EXACT => (self.value[i].min(dl), true),
            AT_LEAST if self.value[i] >= dl => (dl, true),
            _ => (dl, false),
        }
    }

    fn set(&mut self, i: u32, j: u32, value: f64, state: u8) {
        for v in [i, j] {
            self.value[v as usize] = value;
            self.state[v as usize] = state;
        }
    }

    /// The exact criterion min{D̃0(i), D̃_l(i)} for vertex `i` with partner `j`, computing
    /// D̃0(i) = √(D(i,i')² + D(i',i)²) only as far as needed (§3.3). D̃0(i') = D̃0(i), so both
    /// entries are filled. Two fronts at most, each stopped at the partner and capped by dl.
    pub fn exact_criterion(
        &mut self,
        i: u32,
        j: u32,
        dl: f64,
        marcher: &mut Marcher,
        base: &FmmOptions,
        ws: &mut Workspace,
    ) -> Result<f64, GeodesicError> {
        let (bound, exact) = self.criterion_bound(i as usize, dl);
        if exact {
            return Ok(bound);
        }
        let (pi, pj) = (self.positions[i as usize], self.positions[j as usize]);
        let lower = std::f64::consts::SQRT_2 * euclid(pi, pj);
        if lower >= dl {
            self.set(i, j, lower, AT_LEAST);
            self.stats.skipped_by_bound += 1;
            return Ok(dl);
        }
        let capped = FmmOptions {
            max_distance: dl,
            ..*base
        };
        let a = marcher.point_to_point(i, j, &capped, ws)?;
        if a >= dl {
            let lower = if a.is_finite() { a } else { dl };
            self.abandon(i, j, lower, dl);
            return Ok(dl);
        }
        let rest = (dl * dl - a * a).max(0.0).sqrt();
        let capped = FmmOptions {
            max_distance: rest,
            ..*base
        };
        let b = marcher.point_to_point(j, i, &capped, ws)?;
        if !b.is_finite() {
            self.abandon(i, j, dl, dl);
            return Ok(dl);
        }
        let d0 = (a * a + b * b).sqrt();
        self.set(i, j, d0, EXACT);
        self.stats.exact += 1;
        Ok(d0.min(dl))
    }

    fn abandon(&mut self, i: u32, j: u32, lower: f64, dl: f64) {
        if dl.is_infinite() {
            // Unreachable partner on an unbounded front: D̃0 is exactly +inf.
            self.set(i, j, f64::INFINITY, EXACT);
        } else {
            self.set(i, j, lower, AT_LEAST);
        }
        self.stats.abandoned += 1;
    }

    /// Computes D̃0 exactly for every proper pair with full fronts (the `--exact-naive`
    /// reference mode). Cost: two full fronts per proper pair.
    pub fn compute_all(
        &mut self,
        partner: &[u32],
        marcher: &mut Marcher,
        base: &FmmOptions,
        ws: &mut Workspace,
    ) -> Result<(), GeodesicError> {
        for i in 0..partner.len() as u32 {
            let j = partner[i as usize];
            if i >= j {
                continue;
            }
            marcher.run(&[crate::geodesic::Source::at(i)], base, ws)?;
            let a = ws.distances()[j as usize];
            marcher.run(&[crate::geodesic::Source::at(j)], base, ws)?;
            let b = ws.distances()[i as usize];
            self.set(i, j, (a * a + b * b).sqrt(), EXACT);
            self.stats.exact += 1;
        }
        Ok(())
    }
}

fn euclid(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
