//! Completing a mirror matching so that symmetric sampling can use it (paper §1.4, §3.1).
//!
//! The first round of [`super::mirror`] keeps mutual nearest mirror matches only. On an
//! irregularly sampled scan that leaves many vertices unmatched, and on a mesh of several
//! components (eyes, teeth, UV-seam pieces) it may pair the vertices of one component with
//! several others. Both hurt the sampling of §3.1:
//! - a vertex mapped to itself away from the plane is far from every sample near it, since its
//!   partner term D(i', s') in eq 2 is D(i, s'), the distance to the other side; it becomes a
//!   sample of its own with a patch of a few vertices;
//! - a vertex whose partner lies in another component than its neighbours' partners is at
//!   D̃ = ∞ from every sample of its component (eq 2), so it also takes a sample of its own.
//!
//! So [`complete`] first pairs the components (greedily, by the number of first-round matches
//! between them; a component without a mirror component pairs with itself) and undoes the
//! matches that go elsewhere. Then it matches the unmatched vertices of each pair in rounds of
//! mutual nearest mirror matches:
//! - within a self-paired component, among all its unmatched vertices. A vertex whose mirror
//!   image is nearest to itself stays mapped to itself (its mirror error 2·|distance to the
//!   plane| is smaller than any remaining partner's) and leaves the set, so that the vertices
//!   that wanted it may match their next nearest. The rounds stop when one settles nothing,
//!   or at the round limit. Measured on the shared scans (docs/benchmarks.md), the limit
//!   matters: running the matching to completion (greedily, in increasing mirror error) pairs
//!   the last vertices with far ones, up to half the diagonal apart, and gives less uniform
//!   patches; so does matching across the plane only, or capping later matches at the first
//!   round's largest error (then more vertices keep themselves);
//! - between two paired components, across (a vertex of one with a vertex of the other). Each
//!   round includes the closest remaining pair, because reflection is an isometry
//!   (|R a − b| = |R b − a|), so the rounds go on until a side is empty (or the tolerance, or
//!   the round limit). Two paired components whose vertices do not all pair up are left
//!   unpaired, every vertex mapped to itself: a vertex left over would need a sample of its
//!   own, and each component alone is a consistent (if not mirrored) class.

use std::collections::HashMap;

use super::mirror::PointIndex;
use super::plane::Plane;
use crate::mesh::TriMesh;
use rayon::prelude::*;

/// What [`complete`] changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Completion {
    /// Pairs of distinct components left unpaired because their vertices do not match one to
    /// one.
    pub unpaired_component_pairs: usize,
}

/// Completes the first-round matching `map` / `error` of `mesh` for `plane` (see the module
/// doc). `map[i]` is i' (i itself when unmatched) and `error[i]` the mirror error of a matched
/// vertex, NaN for an unmatched one; both are updated in place and stay an involution. Matches
/// further apart than `limit` (position units) are refused; at most `max_rounds` rounds run per
/// component pair. Deterministic. Cost per round: two k-d tree builds and queries over the
/// unmatched vertices of the pair, O(k log k).
pub(crate) fn complete(
    mesh: &TriMesh,
    plane: &Plane,
    limit: f64,
    max_rounds: usize,
    map: &mut [u32],
    error: &mut [f64],
) -> Completion {
    let comp = mesh.components();
    let partner = pair_components(comp, mesh.n_components(), map, error);
    undo_inconsistent(comp, &partner, map, error);
    let mut unpaired = vec![false; mesh.n_components()];
    let mut slot = vec![u32::MAX; map.len()];
    let mut done = Completion::default();
    let rounds = Rounds {
        positions: mesh.positions(),
        plane,
        limit,
        max: max_rounds,
    };
    for (first, a, b) in groups(&partner, comp, error) {
        let other = partner[first as usize];
        if other == first {
            match_within(&rounds, a, map, error, &mut slot);
            continue;
        }
        let mut sides = (a, b);
        match_across(&rounds, &mut sides, map, error);
        if !(sides.0.is_empty() && sides.1.is_empty()) {
            unpaired[first as usize] = true;
            unpaired[other as usize] = true;
            done.unpaired_component_pairs += 1;
        }
    }
    for i in 0..map.len() {
        if unpaired[comp[i] as usize] {
            map[i] = i as u32;
            error[i] = f64::NAN;
        }
    }
    done
}

/// The mirror component of each component: pairs are taken greedily by decreasing number of
/// matched vertices between them (ties by component ids); a component left over is its own.
fn pair_components(comp: &[u32], n_components: usize, map: &[u32], error: &[f64]) -> Vec<u32> {
    let mut counts: HashMap<(u32, u32), usize> = HashMap::new();
    for (i, &j) in map.iter().enumerate() {
        if !error[i].is_nan() {
            let (a, b) = (comp[i], comp[j as usize]);
            *counts.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    let mut order: Vec<((u32, u32), usize)> = counts.into_iter().collect();
    order.sort_unstable_by(|x, y| y.1.cmp(&x.1).then(x.0.cmp(&y.0)));
    let mut partner = vec![u32::MAX; n_components];
    for ((a, b), _) in order {
        if partner[a as usize] == u32::MAX && partner[b as usize] == u32::MAX {
            partner[a as usize] = b;
            partner[b as usize] = a;
        }
    }
    for (c, p) in partner.iter_mut().enumerate() {
        if *p == u32::MAX {
            *p = c as u32;
        }
    }
    partner
}

/// Unmatches every vertex whose partner is not in its component's mirror component. The
/// pairing is symmetric, so both ends of a match are undone together.
fn undo_inconsistent(comp: &[u32], partner: &[u32], map: &mut [u32], error: &mut [f64]) {
    for i in 0..map.len() {
        let j = map[i] as usize;
        if !error[i].is_nan() && partner[comp[i] as usize] != comp[j] {
            map[i] = i as u32;
            error[i] = f64::NAN;
        }
    }
}

/// The unmatched vertices of each component pair, as (smaller component id, side A, side B):
/// for a self-paired component all of them in A, for two paired components the vertices of
/// each. In increasing component order.
fn groups(partner: &[u32], comp: &[u32], error: &[f64]) -> Vec<(u32, Vec<u32>, Vec<u32>)> {
    let mut keyed: Vec<(u32, bool, u32)> = Vec::new();
    for (i, e) in error.iter().enumerate() {
        if e.is_nan() {
            let (c, d) = (comp[i], partner[comp[i] as usize]);
            keyed.push((c.min(d), c > d, i as u32));
        }
    }
    keyed.sort_unstable();
    let mut out: Vec<(u32, Vec<u32>, Vec<u32>)> = Vec::new();
    for (g, second, i) in keyed {
        if out.last().is_none_or(|(last, _, _)| *last != g) {
            out.push((g, Vec::new(), Vec::new()));
        }
        // Invariant: a group was pushed for `g` just above.
        let (_, a, b) = out.last_mut().expect("group pushed");
        if second {
            b.push(i);
        } else {
            a.push(i);
        }
    }
    out
}

/// The geometry and limits of the matching rounds.
struct Rounds<'a> {
    positions: &'a [[f64; 3]],
    plane: &'a Plane,
    /// Largest accepted mirror error (position units).
    limit: f64,
    /// Most rounds per component pair.
    max: usize,
}

/// Matches the vertices of `set` among themselves in rounds of mutual nearest mirror matches;
/// a vertex whose mirror image is nearest to itself stays unmatched and leaves the set (see the
/// module doc). `slot` (#V, any content) is scratch space.
fn match_within(
    r: &Rounds,
    mut set: Vec<u32>,
    map: &mut [u32],
    error: &mut [f64],
    slot: &mut [u32],
) {
    let limit = r.limit;
    // Per vertex of `set` (aligned): its nearest mirror match in the set and that distance.
    // A vertex's nearest stays its nearest while that one remains (the set only shrinks), so
    // each round looks again only for the vertices whose nearest has left, first among the
    // next entries of their list of nearest matches (`NearLists`).
    let mut near: Vec<u32> = vec![u32::MAX; set.len()];
    let mut dist: Vec<f64> = vec![f64::INFINITY; set.len()];
    let mut lists = NearLists::new(set.len());
    for _ in 0..r.max {
        if set.len() < 2 {
            return;
        }
        for (q, &v) in set.iter().enumerate() {
            slot[v as usize] = q as u32;
        }
        let in_set = |n: u32| n != u32::MAX && set.get(slot[n as usize] as usize) == Some(&n);
        let dirty: Vec<usize> = (0..set.len()).filter(|&q| !in_set(near[q])).collect();
        lists.update(r, &set, &dirty, &in_set, &mut near, &mut dist);
        let mut settled = 0;
        for q in 0..set.len() {
            let (v, w) = (set[q], near[q]);
            let back = near[slot[w as usize] as usize];
            if w != v && back == v && dist[q] <= limit && dist[slot[w as usize] as usize] <= limit {
                map[v as usize] = w;
                error[v as usize] = dist[q];
            }
            settled += usize::from(w == v || !error[v as usize].is_nan());
        }
        if settled == 0 {
            return;
        }
        // A vertex nearest to its own mirror image stays so while the set shrinks: it keeps
        // itself, and leaves the set so that the others may match their next nearest.
        let keep: Vec<bool> = (0..set.len())
            .map(|q| near[q] != set[q] && error[set[q] as usize].is_nan())
            .collect();
        retain_marked(&mut set, &keep);
        retain_marked(&mut near, &keep);
        retain_marked(&mut dist, &keep);
        retain_marked(&mut lists.lists, &keep);
    }
}

/// Nearest mirror matches kept per vertex of a shrinking set ([`match_within`]), aligned with
/// it: the [`NEAR_LIST`] nearest members of the set when the list was made, by distance, then
/// vertex, and the distance below which the list holds every member (that of its last entry
/// when it was cut at [`NEAR_LIST`], else infinity). While the set only shrinks, the first
/// entry still in the set is the vertex's nearest match in it if it lies below that distance
/// (ties between members go to the smaller vertex, unless more of them tie than a list
/// holds); otherwise the list is made again against the set of that round. Without the lists
/// every round queried a new k-d tree of the set for every vertex whose match had left: on
/// the bunny with `--mirror auto`, 777k queries in 199 rounds, most of them mirror images far
/// from the surface, where a query is slow (the matching rounds took 26 G of the run's 48 G
/// instructions; with lists of 64, 70k lists and 6 G, the maps the same).
struct NearLists {
    lists: Vec<NearList>,
}

/// One vertex's list in [`NearLists`].
#[derive(Clone, Default)]
struct NearList {
    /// (mirror distance, vertex), sorted.
    entries: Vec<(f64, u32)>,
    /// Every member of the set closer than this is in `entries`.
    complete_below: f64,
}

/// Entries per list of [`NearLists`].
const NEAR_LIST: usize = 64;

impl NearLists {
    fn new(n: usize) -> NearLists {
        NearLists {
            lists: vec![NearList::default(); n],
        }
    }

    /// Sets `near[q]` and `dist[q]` of the `dirty` positions of `set` to their nearest
    /// mirror match in `set` (`in_set` tells members), from their lists where these decide,
    /// else from new lists made with a k-d tree of `set` (in parallel).
    fn update(
        &mut self,
        r: &Rounds,
        set: &[u32],
        dirty: &[usize],
        in_set: &dyn Fn(u32) -> bool,
        near: &mut [u32],
        dist: &mut [f64],
    ) {
        let mut stale = Vec::new();
        for &q in dirty {
            let list = &mut self.lists[q];
            list.entries.retain(|&(_, w)| in_set(w));
            match list.entries.first() {
                Some(&(d, w)) if d < list.complete_below => {
                    near[q] = w;
                    dist[q] = d;
                }
                _ => stale.push(q),
            }
        }
        if stale.is_empty() {
            return;
        }
        let index = PointIndex::new(&points(r.positions, set));
        let fresh: Vec<NearList> = stale
            .par_iter()
            .map(|&q| near_list(&index, r, set, set[q]))
            .collect();
        for (&q, list) in stale.iter().zip(fresh) {
            if let Some(&(d, w)) = list.entries.first() {
                near[q] = w;
                dist[q] = d;
            }
            self.lists[q] = list;
        }
    }
}

/// The [`NearList`] of vertex `v` among `set`, indexed by `index` (position q of the index is
/// `set[q]`).
fn near_list(index: &PointIndex, r: &Rounds, set: &[u32], v: u32) -> NearList {
    let mut entries = index.nearest_reflected(r.positions[v as usize], r.plane, NEAR_LIST);
    for entry in &mut entries {
        entry.1 = set[entry.1 as usize];
    }
    entries.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let complete_below = match entries.last() {
        Some(&(d, _)) if entries.len() == NEAR_LIST => d,
        _ => f64::INFINITY,
    };
    NearList {
        entries,
        complete_below,
    }
}

/// Keeps the entries `values[q]` with `keep[q]`, in order.
fn retain_marked<T>(values: &mut Vec<T>, keep: &[bool]) {
    let mut q = 0;
    values.retain(|_| {
        q += 1;
        keep[q - 1]
    });
}

/// Matches the vertices of `sides.0` with those of `sides.1` in rounds of mutual nearest mirror
/// matches (see the module doc), removing matched vertices from both sides.
fn match_across(r: &Rounds, sides: &mut (Vec<u32>, Vec<u32>), map: &mut [u32], error: &mut [f64]) {
    let (positions, plane, limit) = (r.positions, r.plane, r.limit);
    for _ in 0..r.max {
        let (a, b) = (&sides.0, &sides.1);
        if a.is_empty() || b.is_empty() {
            return;
        }
        let (pa, pb) = (points(positions, a), points(positions, b));
        let (near_b, dist_b) = nearest(&pb, &pa, plane);
        let (near_a, dist_a) = nearest(&pa, &pb, plane);
        let mut accepted = 0;
        for (ka, &kb) in near_b.iter().enumerate() {
            let kb = kb as usize;
            if near_a[kb] as usize == ka && dist_b[ka] <= limit && dist_a[kb] <= limit {
                let (i, j) = (a[ka] as usize, b[kb] as usize);
                map[i] = j as u32;
                map[j] = i as u32;
                error[i] = dist_b[ka];
                error[j] = dist_a[kb];
                accepted += 1;
            }
        }
        if accepted == 0 {
            return;
        }
        sides.0.retain(|&i| error[i as usize].is_nan());
        sides.1.retain(|&i| error[i as usize].is_nan());
    }
}

fn points(positions: &[[f64; 3]], ids: &[u32]) -> Vec<[f64; 3]> {
    ids.iter().map(|&i| positions[i as usize]).collect()
}

/// For each of `queries`, the nearest of `targets` to its mirror image and that distance.
fn nearest(targets: &[[f64; 3]], queries: &[[f64; 3]], plane: &Plane) -> (Vec<u32>, Vec<f64>) {
    let index = PointIndex::new(targets);
    let (mut near, mut dist) = (vec![0; queries.len()], vec![0.0; queries.len()]);
    index.match_reflected(queries, plane, &mut near, &mut dist);
    (near, dist)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::{RngCore, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The nearest mirror match of `v` in `set` by brute force: smallest distance, then vertex.
    fn brute(positions: &[[f64; 3]], plane: &Plane, set: &[u32], v: u32) -> (f64, u32) {
        let x = plane.reflect(positions[v as usize]);
        set.iter()
            .map(|&w| (crate::vec3::distance(x, positions[w as usize]), w))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .unwrap_or((f64::INFINITY, u32::MAX))
    }

    #[test]
    fn near_lists_give_the_nearest_match_in_a_shrinking_set() {
        // 150 points on a 0.25 grid (many equal distances, so ties by vertex are exercised),
        // mirrored about x = 0.1.
        let mut rng = ChaCha8Rng::seed_from_u64(12345);
        let mut next = || (rng.next_u64() % 9) as f64 * 0.25 - 1.0;
        let positions: Vec<[f64; 3]> = (0..150).map(|_| [next(), next(), next()]).collect();
        let plane = Plane::through([0.1, 0.0, 0.0], [1.0, 0.0, 0.0]).expect("unit normal");
        let rounds = Rounds {
            positions: &positions,
            plane: &plane,
            limit: f64::INFINITY,
            max: 1,
        };
        let mut set: Vec<u32> = (0..150).collect();
        let mut lists = NearLists::new(set.len());
        let (mut near, mut dist) = (vec![u32::MAX; set.len()], vec![f64::INFINITY; set.len()]);
        let mut slot = vec![u32::MAX; positions.len()];
        for round in 0..12 {
            for (q, &v) in set.iter().enumerate() {
                slot[v as usize] = q as u32;
            }
            let in_set = |n: u32| n != u32::MAX && set.get(slot[n as usize] as usize) == Some(&n);
            let dirty: Vec<usize> = (0..set.len()).filter(|&q| !in_set(near[q])).collect();
            lists.update(&rounds, &set, &dirty, &in_set, &mut near, &mut dist);
            for (q, &v) in set.iter().enumerate() {
                let (d, w) = brute(&positions, &plane, &set, v);
                assert_eq!(near[q], w, "round {round}, vertex {v}");
                assert!((dist[q] - d).abs() <= 1e-12, "round {round}, vertex {v}");
            }
            // Drop every third member (shifting with the round) and its list.
            let keep: Vec<bool> = (0..set.len()).map(|q| (q + round) % 3 != 0).collect();
            retain_marked(&mut set, &keep);
            retain_marked(&mut near, &keep);
            retain_marked(&mut dist, &keep);
            retain_marked(&mut lists.lists, &keep);
        }
        assert!(set.len() < 5);
    }
}
