//! Which connected component gets the next sample when there are more components than
//! samples (paper §3.1 on a disconnected surface).
//!
//! Between components the geodesic distance is infinite, so a component without a sample is
//! infinitely far from every sample (eqs 2–3) and plain FPS samples every component before
//! any component gets a second sample. The sampling does that when the M samples allow every
//! component one ([`ComponentQueue::cover_cost`]: two for a component whose first sample is
//! likely a proper pair). With more components than that (a scan with hundreds of floating
//! specks, a face model with eyes, teeth and lashes at small M) it would spend the samples on
//! the small components, in random order, and leave the surface itself with a few patches.
//! Then an unsampled component c instead counts as being at K_c = √2 · √(A_c / π) from the
//! samples: the radius of a disc of its area A_c, times √2 because D̃ = √2·D for the identity
//! map and on symmetric sides. A sampled region's criterion falls to about that radius when its
//! patches are as large as the component, so components take part in FPS by area: the largest
//! get samples, the smallest (smaller than a patch at this M) none. An area, unlike a diameter,
//! keeps long thin components (lashes) from taking samples early.
//!
//! Measured on the ICT face (56 components, `--mirror auto`): SU 6.1% at M = 20 and 5.1% at
//! M = 40, where one sample per component first left the face with 6 of 40 patches (SU 80%).

/// The unsampled components and their keys K_c (see the module doc).
pub(crate) struct ComponentQueue {
    /// Component of each vertex, #V.
    component: Vec<u32>,
    /// CSR over components: the candidate vertices of component c are
    /// `candidates[offsets[c]..offsets[c + 1]]`, in increasing order.
    offsets: Vec<usize>,
    candidates: Vec<u32>,
    /// K_c per component (0 for a component without candidates).
    key: Vec<f64>,
    sampled: Vec<bool>,
    /// Samples it takes to give every component with candidates one: 2 for a component with
    /// a candidate that is not its own partner (its first sample is likely a proper pair,
    /// which also covers the partner component), else 1.
    cover_cost: usize,
}

impl ComponentQueue {
    /// The queue over `components` (#V, ids in `0..n_components`), with the vertices for
    /// which `is_candidate` holds (one per symmetric pair, on a face), the symmetry map
    /// `partner` (#V) and keys from the `vertex_areas` (#V, barycentric). O(#V).
    pub fn new(
        components: &[u32],
        n_components: usize,
        vertex_areas: &[f64],
        partner: &[u32],
        is_candidate: impl Fn(usize) -> bool,
    ) -> ComponentQueue {
        let mut offsets = vec![0usize; n_components + 1];
        let candidate: Vec<bool> = (0..components.len()).map(is_candidate).collect();
        for (v, &c) in components.iter().enumerate() {
            offsets[c as usize + 1] += usize::from(candidate[v]);
        }
        for c in 0..n_components {
            offsets[c + 1] += offsets[c];
        }
        let mut fill = offsets.clone();
        let mut candidates = vec![0u32; offsets[n_components]];
        for (v, &c) in components.iter().enumerate() {
            if candidate[v] {
                candidates[fill[c as usize]] = v as u32;
                fill[c as usize] += 1;
            }
        }
        let key = area_keys(components, n_components, vertex_areas);
        let cover_cost = (0..n_components)
            .map(|c| {
                let own = &candidates[offsets[c]..offsets[c + 1]];
                match own.iter().any(|&v| partner[v as usize] != v) {
                    true => 2,
                    false => usize::from(!own.is_empty()),
                }
            })
            .sum();
        ComponentQueue {
            component: components.to_vec(),
            offsets,
            candidates,
            key,
            sampled: vec![false; n_components],
            cover_cost,
        }
    }

    /// Samples it takes to give every component a sample (an upper estimate: a component
    /// whose first sample is a proper pair takes two, which also cover its partner component).
    pub fn cover_cost(&self) -> usize {
        self.cover_cost
    }

    /// Marks the component of vertex `v` sampled; returns the positions of its candidates
    /// (for [`ComponentQueue::candidate`]) when it was not yet.
    pub fn mark_sampled(&mut self, v: u32) -> Option<std::ops::Range<usize>> {
        let c = self.component[v as usize] as usize;
        if std::mem::replace(&mut self.sampled[c], true) {
            return None;
        }
        Some(self.offsets[c]..self.offsets[c + 1])
    }

    /// The candidate at position `k` of the candidate list.
    pub fn candidate(&self, k: usize) -> u32 {
        self.candidates[k]
    }

    /// Whether the component of vertex `v` has a sample.
    pub fn is_sampled(&self, v: u32) -> bool {
        self.sampled[self.component[v as usize] as usize]
    }

    /// Marks every component unsampled.
    pub fn clear(&mut self) {
        self.sampled.fill(false);
    }

    /// The unsampled component with candidates of largest key (ties: smaller id), with that
    /// key and its candidates (sorted), or `None` when every such component is sampled.
    pub fn best(&self) -> Option<(f64, &[u32])> {
        let mut best: Option<(f64, usize)> = None;
        for c in 0..self.sampled.len() {
            let empty = self.offsets[c + 1] == self.offsets[c];
            if self.sampled[c] || empty {
                continue;
            }
            if best.is_none_or(|(k, _)| self.key[c] > k) {
                best = Some((self.key[c], c));
            }
        }
        best.map(|(k, c)| (k, &self.candidates[self.offsets[c]..self.offsets[c + 1]]))
    }
}

/// K_c = √2 · √(A_c / π) for each component (see the module doc): A_c is the area of its
/// faces (the sum of its vertices' barycentric areas). Depends only on areas, so a rigid motion
/// leaves it unchanged up to rounding. O(#V).
fn area_keys(components: &[u32], n_components: usize, vertex_areas: &[f64]) -> Vec<f64> {
    let mut area = vec![0.0f64; n_components];
    for (v, &c) in components.iter().enumerate() {
        area[c as usize] += vertex_areas[v];
    }
    area.iter()
        .map(|a| std::f64::consts::SQRT_2 * (a / std::f64::consts::PI).sqrt())
        .collect()
}
