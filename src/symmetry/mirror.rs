//! Deriving the vertex symmetry map from a mirror plane (paper §1.4: every vertex i has a
//! partner i'; for a bilaterally symmetric mesh i' is the vertex at i's mirror image).
//!
//! Each vertex is reflected about the plane and matched to its nearest vertex with an exact
//! k-d tree query (`kiddo`). Only mutual matches (i → j and j → i) are kept, which makes the map
//! an involution; a vertex without a mutual match (or whose match is further than the tolerance)
//! maps to itself and is counted as unmatched. A vertex whose reflection is nearest to itself
//! lies on the plane and is self-symmetric. On meshes that are only approximately symmetric
//! (irregular sampling, duplicated seam vertices) many vertices lose their mutual match, and on
//! meshes of several components a component's matches may land in several others; the
//! completion of `completion.rs` pairs the components and matches the rest across the plane in
//! further rounds ([`DeriveOptions::rounds`]), which keeps the map an involution.

use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use rayon::prelude::*;

use super::completion::complete;
use super::map::SymmetryMap;
use super::plane::Plane;
use super::plane_fit::PlaneFitOptions;
use crate::mesh::TriMesh;

/// Options for deriving a symmetry map from a plane ([`derive_from_plane`]) or from an
/// automatically fitted plane ([`super::derive_auto`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DeriveOptions {
    /// Largest accepted distance between a vertex's mirror image and its partner, as a fraction
    /// of the bounding-box diagonal; mutual matches further apart are rejected (the vertices map
    /// to themselves). `None` accepts every mutual match. Default `None`.
    pub tolerance: Option<f64>,
    /// Most matching rounds per component pair: round 1 matches every vertex; each further
    /// round matches the vertices still unmatched across the plane (or across two mirror
    /// components) by mutual nearest mirror neighbours, and the rounds stop early when a side
    /// is empty or a round adds nothing. 0 counts as 1. Default [`DEFAULT_ROUNDS`].
    pub rounds: usize,
    /// How [`super::derive_auto`] fits the plane (unused by [`derive_from_plane`]).
    pub fit: PlaneFitOptions,
}

impl Default for DeriveOptions {
    fn default() -> Self {
        DeriveOptions {
            tolerance: None,
            rounds: DEFAULT_ROUNDS,
            fit: PlaneFitOptions::default(),
        }
    }
}

/// Default of [`DeriveOptions::rounds`]. Each round at least pairs the closest remaining
/// vertices, and usually most of them; on the scans measured (docs/benchmarks.md) the rounds
/// ran out of vertices long before this limit, which only bounds adversarial inputs.
pub const DEFAULT_ROUNDS: usize = 200;

/// A symmetry map derived from a mirror plane, with its quality.
#[derive(Debug, Clone, PartialEq)]
pub struct DerivedSymmetry {
    /// The map: mutual nearest mirror matches, every other vertex mapped to itself.
    pub map: SymmetryMap,
    /// The mirror plane used.
    pub plane: Plane,
    /// Median over matched vertices of |reflect(x_i) − x_i'|, as a fraction of the bounding-box
    /// diagonal (the lower median for an even count; +inf when no vertex is matched).
    pub median_error: f64,
    /// Largest such distance over matched vertices, same unit (+inf when none is matched).
    pub max_error: f64,
    /// Vertices without an accepted mutual match (they map to themselves).
    pub n_unmatched: usize,
    /// Matched vertices whose reflection is nearest to themselves (on the plane); together with
    /// the unmatched ones they are the map's self-symmetric vertices.
    pub n_on_plane: usize,
    /// Pairs of distinct connected components that mirror each other but whose vertices do not
    /// match one to one; their vertices are left unmatched (mapped to themselves), since a
    /// vertex left over would be at infinite symmetric distance (eq 2) from its component.
    pub n_unpaired_components: usize,
}

/// Derives the symmetry map of `mesh` for the mirror `plane`: each vertex is reflected, matched
/// to its nearest vertex (exact k-d tree query), and mutual matches within `opts.tolerance` are
/// kept; `opts.rounds − 1` further rounds match the remaining vertices among themselves; every
/// other vertex maps to itself (see the module doc). `plane.normal` must be a unit vector (as
/// made by [`Plane::through`] and [`Plane::axis`]).
///
/// Returns the map with its median and maximum mirror error (fractions of the bounding-box
/// diagonal) and the number of unmatched vertices. Deterministic. Cost: O(#V log #V) to build
/// the tree plus about O(log #V) per vertex query, run in parallel with rayon.
pub fn derive_from_plane(mesh: &TriMesh, plane: &Plane, opts: &DeriveOptions) -> DerivedSymmetry {
    let index = PointIndex::new(mesh.positions());
    let mut ws = MatchBuffers::new(mesh.n_vertices());
    derive_with_index(mesh, &index, plane, opts, &mut ws)
}

/// [`derive_from_plane`] with a prebuilt index over `mesh.positions()` and reusable buffers.
pub(crate) fn derive_with_index(
    mesh: &TriMesh,
    index: &PointIndex,
    plane: &Plane,
    opts: &DeriveOptions,
    ws: &mut MatchBuffers,
) -> DerivedSymmetry {
    let positions = mesh.positions();
    let n = positions.len();
    let unit = diagonal_unit(mesh);
    let limit = opts.tolerance.map_or(f64::INFINITY, |t| t * unit);
    index.match_reflected(positions, plane, &mut ws.nearest, &mut ws.distance);
    let mut map: Vec<u32> = (0..n as u32).collect();
    // Mirror error of each matched vertex (position units); NaN while unmatched.
    let mut error = vec![f64::NAN; n];
    accept_mutual(&ws.nearest, &ws.distance, limit, &mut map, &mut error);
    let completion = complete(
        mesh,
        plane,
        limit,
        opts.rounds.saturating_sub(1),
        &mut map,
        &mut error,
    );
    let n_on_plane = (0..n)
        .filter(|&i| map[i] as usize == i && !error[i].is_nan())
        .count();
    ws.scratch.clear();
    ws.scratch
        .extend(error.iter().filter(|e| !e.is_nan()).map(|e| e / unit));
    let n_unmatched = n - ws.scratch.len();
    let max_error = ws.scratch.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let median_error = lower_median(&mut ws.scratch);
    DerivedSymmetry {
        // Invariant: accept_mutual and complete pair vertices two by two (or fix one), each at
        // most once, and leave every other vertex mapped to itself: an involution in range.
        map: SymmetryMap::from_vec_unchecked(map),
        plane: *plane,
        median_error,
        max_error: if max_error.is_finite() {
            max_error
        } else {
            f64::INFINITY
        },
        n_unmatched,
        n_on_plane,
        n_unpaired_components: completion.unpaired_component_pairs,
    }
}

/// Accepts the mutual matches of the first round: vertex a pairs with b = `nearest[a]` (a
/// itself when a lies on the plane) when `nearest[b] == a` and both distances are within
/// `limit`. Writes `map` and `error` of accepted vertices (#V each). O(#V).
fn accept_mutual(
    nearest: &[u32],
    distance: &[f64],
    limit: f64,
    map: &mut [u32],
    error: &mut [f64],
) {
    for a in 0..nearest.len() {
        let b = nearest[a] as usize;
        if nearest[b] as usize == a && distance[a] <= limit && distance[b] <= limit {
            map[a] = b as u32;
            error[a] = distance[a];
        }
    }
}

/// The bounding-box diagonal of `mesh`, or 1 for a mesh with a single point, so errors can be
/// divided by it.
pub(crate) fn diagonal_unit(mesh: &TriMesh) -> f64 {
    let d = mesh.diagonal();
    if d > 0.0 {
        d
    } else {
        1.0
    }
}

/// The lower median of `values` (reordered in place), +inf when empty. O(len).
pub(crate) fn lower_median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::INFINITY;
    }
    let k = (values.len() - 1) / 2;
    *values.select_nth_unstable_by(k, f64::total_cmp).1
}

/// Per-vertex buffers for nearest mirror matches, allocated once and reused across queries.
pub(crate) struct MatchBuffers {
    /// #V: nearest vertex to each vertex's reflection.
    pub nearest: Vec<u32>,
    /// #V: distance from each vertex's reflection to that nearest vertex (position units).
    pub distance: Vec<f64>,
    /// Scratch values (at most #V).
    pub scratch: Vec<f64>,
}

impl MatchBuffers {
    pub fn new(n: usize) -> MatchBuffers {
        MatchBuffers {
            nearest: vec![0; n],
            distance: vec![0.0; n],
            scratch: Vec::with_capacity(n),
        }
    }
}

/// An exact nearest-neighbour index over a fixed point set (k-d tree, `kiddo`), or over every
/// `stride`-th point of it ([`PointIndex::every`]).
pub(crate) struct PointIndex {
    tree: ImmutableKdTree<f64, u32, 3, 32>,
    /// Item q of the tree is point q · stride of the set.
    stride: usize,
}

/// Queries per rayon task: below this, splitting costs more than it saves.
const MIN_QUERIES_PER_TASK: usize = 1024;

impl PointIndex {
    /// Builds the index over `points` (#V, xyz); item k is point k. O(#V log #V).
    pub fn new(points: &[[f64; 3]]) -> PointIndex {
        PointIndex {
            tree: ImmutableKdTree::new_from_slice(points),
            stride: 1,
        }
    }

    /// An index over the points `0, stride, 2·stride, …` of `points` only; queries answer with
    /// indices into `points`. O((#V / stride) log(#V / stride)).
    pub fn every(points: &[[f64; 3]], stride: usize) -> PointIndex {
        let stride = stride.max(1);
        if stride == 1 {
            return PointIndex::new(points);
        }
        let kept: Vec<[f64; 3]> = points.iter().step_by(stride).copied().collect();
        PointIndex {
            tree: ImmutableKdTree::new_from_slice(&kept),
            stride,
        }
    }

    /// For every point k of `points` (the indexed set or any other), the nearest indexed point
    /// to `plane.reflect(points[k])` into `nearest[k]` and its distance into `distance[k]`.
    /// `nearest` and `distance` have one entry per point. Parallel; allocates nothing per query.
    pub fn match_reflected(
        &self,
        points: &[[f64; 3]],
        plane: &Plane,
        nearest: &mut [u32],
        distance: &mut [f64],
    ) {
        self.match_reflected_strided(points, 1, plane, nearest, distance);
    }

    /// The `k` (at least 1) indexed points nearest to `plane.reflect(point)`, as (distance,
    /// index into the indexed set) sorted by distance, then index; all of them when there are
    /// fewer. Every point closer than the last one returned is among them (which of several
    /// points tied with the last one are returned depends on the tree). O(k log #V).
    pub fn nearest_reflected(&self, point: [f64; 3], plane: &Plane, k: usize) -> Vec<(f64, u32)> {
        let k = std::num::NonZeroUsize::new(k).unwrap_or(std::num::NonZeroUsize::MIN);
        let mut near: Vec<(f64, u32)> = self
            .tree
            .nearest_n::<SquaredEuclidean>(&plane.reflect(point), k)
            .into_iter()
            .map(|hit| (hit.distance.sqrt(), hit.item * self.stride as u32))
            .collect();
        near.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        near
    }

    /// Like [`PointIndex::match_reflected`] for the points `0, stride, 2·stride, …` only:
    /// entry q of `nearest` and `distance` (each ⌈#V / stride⌉ long) is for point q·stride.
    pub fn match_reflected_strided(
        &self,
        points: &[[f64; 3]],
        stride: usize,
        plane: &Plane,
        nearest: &mut [u32],
        distance: &mut [f64],
    ) {
        nearest
            .par_iter_mut()
            .zip(distance.par_iter_mut())
            .zip(points.par_iter().step_by(stride.max(1)))
            .with_min_len(MIN_QUERIES_PER_TASK)
            .for_each(|((nn, d), p)| {
                let hit = self
                    .tree
                    .nearest_one::<SquaredEuclidean>(&plane.reflect(*p));
                *nn = hit.item * self.stride as u32;
                *d = hit.distance.sqrt();
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_matches_brute_force() {
        // A sphere, and a flat grid (many equal coordinates), with a plane through neither's
        // symmetry.
        let plane = Plane::through([0.1, 0.0, 0.0], [1.0, 0.2, 0.0]).unwrap();
        for mesh in [
            crate::shapes::icosphere(2, 1.0),
            crate::shapes::grid_plane(30, 20, 1.0, 1.0),
        ] {
            let pts = mesh.positions();
            let index = PointIndex::new(pts);
            let mut nn = vec![0; pts.len()];
            let mut d = vec![0.0; pts.len()];
            index.match_reflected(pts, &plane, &mut nn, &mut d);
            for (k, p) in pts.iter().enumerate() {
                let q = plane.reflect(*p);
                let dist = |x: &[f64; 3]| {
                    let v = crate::vec3::sub(*x, q);
                    crate::vec3::norm(v)
                };
                let best = pts.iter().map(dist).fold(f64::INFINITY, f64::min);
                assert!((d[k] - best).abs() < 1e-12, "point {k}: {} vs {best}", d[k]);
                assert!((dist(&pts[nn[k] as usize]) - best).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn strided_index_answers_with_indices_of_the_whole_set() {
        let plane = Plane::through([0.1, 0.0, 0.0], [1.0, 0.2, 0.0]).unwrap();
        let mesh = crate::shapes::icosphere(3, 1.0);
        let pts = mesh.positions();
        let index = PointIndex::every(pts, 7);
        let mut nn = vec![0; pts.len()];
        let mut d = vec![0.0; pts.len()];
        index.match_reflected(pts, &plane, &mut nn, &mut d);
        for (k, p) in pts.iter().enumerate() {
            let q = plane.reflect(*p);
            let dist = |x: &[f64; 3]| crate::vec3::norm(crate::vec3::sub(*x, q));
            let best = pts
                .iter()
                .step_by(7)
                .map(dist)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(nn[k] % 7, 0, "point {k}: {} is not indexed", nn[k]);
            assert!((d[k] - best).abs() < 1e-12, "point {k}: {} vs {best}", d[k]);
            assert!((dist(&pts[nn[k] as usize]) - best).abs() < 1e-12);
        }
    }

    #[test]
    fn lower_median_values() {
        assert_eq!(lower_median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(lower_median(&mut [4.0, 1.0, 3.0, 2.0]), 2.0);
        assert_eq!(lower_median(&mut []), f64::INFINITY);
    }
}
