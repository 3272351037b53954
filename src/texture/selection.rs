//! Per-patch view selection (paper §6.1, third step): for each patch, the views sorted by their
//! mean viewing angle over the patch's vertices (π/2 counting for unobserved vertices); the
//! patch takes its texture from the first, and vertices that view misses are filled from the
//! next views in that order.

use super::views::ViewSamples;
use crate::segment::IndexSets;
use rayon::prelude::*;

/// The view order of every patch.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    n_views: usize,
    /// Patch-major: `order[m * n_views + r]` is the view of rank r for patch m.
    order: Vec<u32>,
    /// Patch-major mean viewing angle (radians) of each view over each patch.
    mean_angles: Vec<f64>,
}

/// Sorts the views of `samples` for each patch of `patches` (vertex sets) by mean viewing
/// angle, ties broken by view index. Cost: O(Σ |patch| · views + patches · views log views),
/// patches in parallel.
pub fn select_views(samples: &[ViewSamples], patches: &IndexSets) -> Selection {
    let n_views = samples.len();
    let per_patch: Vec<(Vec<u32>, Vec<f64>)> = (0..patches.len())
        .into_par_iter()
        .map(|m| {
            let members = patches.set(m);
            let means: Vec<f64> = samples
                .iter()
                .map(|s| {
                    let sum: f64 = members.iter().map(|&i| s.angles[i as usize] as f64).sum();
                    sum / members.len().max(1) as f64
                })
                .collect();
            let mut order: Vec<u32> = (0..n_views as u32).collect();
            order.sort_by(|&a, &b| {
                means[a as usize]
                    .total_cmp(&means[b as usize])
                    .then(a.cmp(&b))
            });
            (order, means)
        })
        .collect();
    let mut sel = Selection {
        n_views,
        order: Vec::with_capacity(patches.len() * n_views),
        mean_angles: Vec::with_capacity(patches.len() * n_views),
    };
    for (o, a) in per_patch {
        sel.order.extend(o);
        sel.mean_angles.extend(a);
    }
    sel
}

impl Selection {
    /// Number of patches.
    pub fn n_patches(&self) -> usize {
        self.order.len() / self.n_views.max(1)
    }

    /// Views of patch `m` (< [`Selection::n_patches`]) from best to worst.
    pub fn order(&self, m: usize) -> &[u32] {
        &self.order[m * self.n_views..(m + 1) * self.n_views]
    }

    /// The view chosen for patch `m` (its best), `None` when there are no views.
    pub fn chosen(&self, m: usize) -> Option<u32> {
        self.order(m).first().copied()
    }

    /// Mean viewing angle (radians) of view `view` over patch `m`.
    pub fn mean_angle(&self, m: usize, view: usize) -> f64 {
        self.mean_angles[m * self.n_views + view]
    }

    /// The view patch `m`'s texture takes vertex `v` from: the first view in the patch's order
    /// that observes it, `None` when no view does. Cost: O(views).
    pub fn source(&self, m: usize, v: u32, samples: &[ViewSamples]) -> Option<u32> {
        self.order(m)
            .iter()
            .copied()
            .find(|&k| samples[k as usize].observed[v as usize])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(angles: &[f32]) -> ViewSamples {
        ViewSamples {
            colors: vec![[0.0; 3]; angles.len()],
            angles: angles.to_vec(),
            observed: angles
                .iter()
                .map(|&a| a < std::f32::consts::FRAC_PI_2)
                .collect(),
        }
    }

    #[test]
    fn orders_views_by_mean_angle_and_fills_from_the_next() {
        let h = std::f32::consts::FRAC_PI_2;
        // Patch 0 = {0, 1}: view 0 means (0.1 + π/2)/2 ≈ 0.84, view 1 means 0.55 → [1, 0].
        // Patch 1 = {2}: view 0 0.2, view 1 0.3 → [0, 1].
        let samples = [view(&[0.1, h, 0.2]), view(&[0.6, 0.5, 0.3])];
        let patches = IndexSets::from_pairs(2, vec![(0, 0), (0, 1), (1, 2)]);
        let sel = select_views(&samples, &patches);
        assert!((sel.mean_angle(0, 0) - (0.1 + h as f64) / 2.0).abs() < 1e-6);
        assert!((sel.mean_angle(0, 1) - 0.55).abs() < 1e-6);
        assert_eq!(sel.order(0), &[1, 0]);
        assert_eq!(sel.order(1), &[0, 1]);
        assert_eq!(sel.chosen(1), Some(0));
        // Vertex 1 is unobserved by view 0 but observed by view 1: patch 1 fills it from view 1.
        assert_eq!(sel.source(1, 1, &samples), Some(1));
        assert_eq!(sel.source(0, 0, &samples), Some(1));
    }
}
