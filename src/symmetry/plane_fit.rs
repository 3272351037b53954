//! Automatic mirror plane (paper §1.4 assumes a bilaterally symmetric shape with a given vertex
//! symmetry; this finds the plane when only the mesh is given, `--mirror auto`).
//!
//! Candidates are the three planes through the area-weighted centroid normal to the principal
//! axes of the area-weighted vertex covariance Σ A_i (x_i − c)(x_i − c)ᵀ (a mirror plane's
//! normal is always a principal axis of a symmetric shape), and those normal to the
//! coordinate axes (the principal axes of a coarse mesh with an asymmetric triangulation are
//! tilted by its vertex areas). Each candidate is refined by an
//! ICP-like loop: reflect every vertex, match it to its nearest vertex, keep the best-matching
//! fraction of the pairs (robust trimming), and re-fit the plane to them in closed form, until
//! the plane stops moving or the trimmed error stops falling (a nearly symmetric scan has a
//! flat valley of planes that the loop would otherwise slide along). For
//! pairs (x_i, x_j) with midpoints m and differences v, the mirror error
//! Σ w |R(x_i) − x_j|² equals Σ w (|v|² − (n·v)²) + 4 Σ w (n·m − d)², so the best plane has
//! d = n·m̄ and n the eigenvector of the smallest eigenvalue of 4 Σ w (m − m̄)(m − m̄)ᵀ − Σ w v vᵀ.
//! The candidate with the smallest median mirror error wins; candidates that map most vertices
//! to themselves (the plane containing a flat mesh) are taken only when nothing else is left.
//! The candidate search queries a subsample of at most [`SEARCH_SAMPLES`] vertices, matched
//! against at most [`SEARCH_TREE_POINTS`] of them; the winner is then refined with every
//! vertex, and the plane with its normal through the centroid replaces it when that matches
//! the vertices better (a subsample of a symmetric mesh need not be symmetric).

use super::eigen3::symmetric_eigen;
use super::mirror::{
    derive_with_index, diagonal_unit, lower_median, DeriveOptions, DerivedSymmetry, MatchBuffers,
    PointIndex,
};
use super::plane::{centroid, Plane};
use crate::mesh::TriMesh;
use crate::vec3::norm;
use crate::vec3::{dot, sub};

/// Options for [`fit_mirror_plane`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneFitOptions {
    /// Most refinement iterations per candidate plane (each is one nearest-neighbour query per
    /// vertex). Default 20.
    pub iterations: usize,
    /// Fraction of the vertices, those with the closest mirror matches, used in each re-fit
    /// (robust trimming), in (0, 1]. Default 0.9.
    pub keep_fraction: f64,
}

impl Default for PlaneFitOptions {
    fn default() -> Self {
        PlaneFitOptions {
            iterations: 20,
            keep_fraction: 0.9,
        }
    }
}

/// Most vertices queried per refinement step while the three candidates are compared.
pub const SEARCH_SAMPLES: usize = 4096;

/// Most vertices indexed while the candidates are compared: meshes with more are matched
/// against every k-th vertex (k = ⌈#V / this⌉) until the winner is refined with all of them.
pub const SEARCH_TREE_POINTS: usize = 1 << 16;

/// Fits the mirror plane of `mesh` (see the module doc): the principal-axis candidate with the
/// smallest median mirror error after refinement.
///
/// Returns a plane with a unit normal. Deterministic. Cost: one k-d tree build, O(#V log #V)
/// (and one of ≤ [`SEARCH_TREE_POINTS`] vertices on larger meshes), plus at most
/// 6 · `iterations` queries of ≤ [`SEARCH_SAMPLES`] vertices, `iterations` of ≤
/// [`SEARCH_TREE_POINTS`] (larger meshes) and `iterations` of all #V vertices, O(log #V)
/// each, in parallel.
pub fn fit_mirror_plane(mesh: &TriMesh, opts: &PlaneFitOptions) -> Plane {
    let index = PointIndex::new(mesh.positions());
    let mut ws = MatchBuffers::new(mesh.n_vertices());
    fit_with_index(mesh, &index, opts, &mut ws)
}

/// Fits the mirror plane of `mesh` with `opts.fit` ([`fit_mirror_plane`]) and derives the symmetry
/// map from it with `opts` ([`super::derive_from_plane`]).
///
/// Returns the map, the plane and its errors. Cost: that of [`fit_mirror_plane`] plus one query
/// per vertex; the k-d tree is built once.
pub fn derive_auto(mesh: &TriMesh, opts: &DeriveOptions) -> DerivedSymmetry {
    let index = PointIndex::new(mesh.positions());
    let mut ws = MatchBuffers::new(mesh.n_vertices());
    let plane = fit_with_index(mesh, &index, &opts.fit, &mut ws);
    derive_with_index(mesh, &index, &plane, opts, &mut ws)
}

fn fit_with_index(
    mesh: &TriMesh,
    index: &PointIndex,
    opts: &PlaneFitOptions,
    ws: &mut MatchBuffers,
) -> Plane {
    let n = mesh.n_vertices();
    let c = centroid(mesh);
    // The candidates are matched against every `tree_stride`-th vertex only: reflections
    // through a wrong plane land far from the surface, where a nearest-neighbour query
    // visits many leaves, and the cost of that grows with the tree (1.78M vertices: 6 s of
    // candidate search with the full tree). The queried vertices are among the indexed ones,
    // so a vertex on the plane still finds itself.
    let tree_stride = n.div_ceil(SEARCH_TREE_POINTS).max(1);
    let search_stride = n.div_ceil(SEARCH_SAMPLES).max(1).div_ceil(tree_stride) * tree_stride;
    let coarse;
    let search_index = if tree_stride == 1 {
        index
    } else {
        coarse = PointIndex::every(mesh.positions(), tree_stride);
        &coarse
    };
    let mut best: Option<((bool, f64), Plane)> = None;
    for axis in candidate_normals(mesh, c) {
        let start = Plane {
            normal: axis,
            offset: dot(axis, c),
        };
        let plane = refine(mesh, search_index, start, search_stride, opts, ws);
        let key = score(mesh, search_index, &plane, search_stride, ws);
        if best.as_ref().is_none_or(|(k, _)| key < *k) {
            best = Some((key, plane));
        }
    }
    // Invariant: candidate_normals returns at least three axes, so `best` was set.
    let (_, plane) = best.expect("three candidates were scored");
    if search_stride == 1 {
        return plane;
    }
    // One more stage on a finer subsample before every vertex: ICP converges linearly, and
    // each of its full-resolution steps queries every vertex (1.78M vertices with noise: 14
    // steps of 0.28 s from the candidate's plane, 9 after this stage).
    let plane = if tree_stride > 1 {
        refine(mesh, index, plane, tree_stride, opts, ws)
    } else {
        plane
    };
    let refined = refine(mesh, index, plane, 1, opts, ws);
    through_centroid_if_better(mesh, index, refined, c, opts, ws)
}

/// `refined`, or the plane with its normal through the centroid `c` refined with every
/// vertex, whichever has the smaller median mirror error over every vertex. The subsample of
/// the candidate search need not be mirror symmetric when the mesh is (every k-th vertex of a
/// grid whose width is not a multiple of k), so its plane can settle a whole vertex spacing
/// off, and ICP with every vertex cannot leave such a plane: each vertex's reflection lands on
/// another vertex (a 701 × 701 grid: every vertex paired with the column next to its mirror).
/// The centroid of a mirror-symmetric mesh lies on its plane. Cost: two queries of every
/// vertex, and a refinement when the centroid's plane scores better.
fn through_centroid_if_better(
    mesh: &TriMesh,
    index: &PointIndex,
    refined: Plane,
    c: [f64; 3],
    opts: &PlaneFitOptions,
    ws: &mut MatchBuffers,
) -> Plane {
    let centred = Plane {
        normal: refined.normal,
        offset: dot(refined.normal, c),
    };
    let key = score(mesh, index, &refined, 1, ws);
    if score(mesh, index, &centred, 1, ws) >= key {
        return refined;
    }
    let alternative = refine(mesh, index, centred, 1, opts, ws);
    if score(mesh, index, &alternative, 1, ws) < key {
        alternative
    } else {
        refined
    }
}

/// The candidate plane normals: the principal axes, then the coordinate axes not already
/// among them. The coordinate axes catch what the area weights hide: a coarse mesh whose
/// triangulation is not mirror symmetric (a grid with all its diagonals one way) has
/// asymmetric vertex areas, which tilt its principal axes off the mirror normal by more than
/// the refinement recovers, while scans and models are usually built along an axis.
fn candidate_normals(mesh: &TriMesh, c: [f64; 3]) -> Vec<[f64; 3]> {
    let mut normals = principal_axes(mesh, c).to_vec();
    for k in 0..3 {
        let mut e = [0.0; 3];
        e[k] = 1.0;
        if normals.iter().all(|n| dot(*n, e).abs() < 1.0 - 1e-9) {
            normals.push(e);
        }
    }
    normals
}

/// The principal axes (unit, largest variance first) of the area-weighted vertex covariance
/// about `c`; uniform weights when the surface has zero area. O(#V).
fn principal_axes(mesh: &TriMesh, c: [f64; 3]) -> [[f64; 3]; 3] {
    let mut cov = [[0.0; 3]; 3];
    let uniform = mesh.total_area() <= 0.0;
    for (k, p) in mesh.positions().iter().enumerate() {
        let w = if uniform { 1.0 } else { mesh.vertex_areas()[k] };
        add_outer(&mut cov, w, sub(*p, c), sub(*p, c));
    }
    let (_, vecs) = symmetric_eigen(cov);
    [vecs[2], vecs[1], vecs[0]]
}

/// Refines `start` by trimmed ICP over the vertices `0, stride, 2·stride, …` (see the module
/// doc). Stops when the plane moves less than 1e-12 (normal) and 1e-12 diagonals (offset), or
/// when the trimmed mirror error (the weighted mean of the kept pairs' squared distances, what
/// each re-fit minimises) has stayed above the last value that counted as progress, less
/// [`STALL_DECREASE`] of it, for [`STALL_STEPS`] steps: on a shape that is only nearly
/// symmetric the error has a flat valley
/// that the plane keeps sliding along (the Lee Perry-Smith bust subdivided to 143k vertices:
/// 1e-4 rad per full-resolution step for all 20 steps, the error within 0.1%).
fn refine(
    mesh: &TriMesh,
    index: &PointIndex,
    start: Plane,
    stride: usize,
    opts: &PlaneFitOptions,
    ws: &mut MatchBuffers,
) -> Plane {
    let positions = mesh.positions();
    let m = positions.len().div_ceil(stride);
    let unit = diagonal_unit(mesh);
    let uniform = mesh.total_area() <= 0.0;
    let c = centroid(mesh);
    let keep = opts.keep_fraction.clamp(f64::MIN_POSITIVE, 1.0);
    let mut plane = start;
    let mut stall = Stall::default();
    for _ in 0..opts.iterations {
        index.match_reflected_strided(
            positions,
            stride,
            &plane,
            &mut ws.nearest[..m],
            &mut ws.distance[..m],
        );
        let threshold = quantile(&ws.distance[..m], keep, &mut ws.scratch);
        let mut sums = PairSums::default();
        for q in 0..m {
            if ws.distance[q] > threshold {
                continue;
            }
            let i = q * stride;
            let w = if uniform { 1.0 } else { mesh.vertex_areas()[i] };
            let (xi, xj) = (positions[i], positions[ws.nearest[q] as usize]);
            sums.add(w, sub(xi, c), sub(xj, c), ws.distance[q]);
        }
        let stalled = stall.stalled(sums.mean_error());
        let Some(next) = sums.best_plane(c, plane.normal) else {
            break;
        };
        let moved = norm(sub(next.normal, plane.normal));
        let shifted = (next.offset - plane.offset).abs();
        plane = next;
        if stalled || (moved <= 1e-12 && shifted <= 1e-12 * unit) {
            break;
        }
    }
    plane
}

/// Relative decrease of the trimmed mirror error, below the last step that made progress,
/// that counts as progress in the ICP refinement of [`fit_mirror_plane`].
pub const STALL_DECREASE: f64 = 1e-3;

/// Steps without progress after which the ICP refinement of [`fit_mirror_plane`] stops.
pub const STALL_STEPS: usize = 3;

/// The stall test of [`refine`]: the error of the last step that made progress, and the
/// steps since.
#[derive(Default)]
struct Stall {
    reference: Option<f64>,
    steps: usize,
}

impl Stall {
    /// Records this step's `error`; true once [`STALL_STEPS`] steps in a row have not brought
    /// it [`STALL_DECREASE`] below the last step that did. A non-finite error never stalls.
    fn stalled(&mut self, error: f64) -> bool {
        if !error.is_finite() {
            return false;
        }
        match self.reference {
            Some(r) if error >= r * (1.0 - STALL_DECREASE) => self.steps += 1,
            _ => {
                self.reference = Some(error);
                self.steps = 0;
            }
        }
        self.steps >= STALL_STEPS
    }
}

/// Ranking key of a candidate (smaller is better): whether most queried vertices are their own
/// nearest mirror match (a degenerate plane), then the median mirror error in diagonals.
fn score(
    mesh: &TriMesh,
    index: &PointIndex,
    plane: &Plane,
    stride: usize,
    ws: &mut MatchBuffers,
) -> (bool, f64) {
    let positions = mesh.positions();
    let m = positions.len().div_ceil(stride);
    index.match_reflected_strided(
        positions,
        stride,
        plane,
        &mut ws.nearest[..m],
        &mut ws.distance[..m],
    );
    let on_plane = (0..m)
        .filter(|&q| ws.nearest[q] as usize == q * stride)
        .count();
    let unit = diagonal_unit(mesh);
    ws.scratch.clear();
    ws.scratch.extend(ws.distance[..m].iter().map(|d| d / unit));
    (2 * on_plane > m, lower_median(&mut ws.scratch))
}

/// The value below which a fraction `keep` of `values` lies (the ⌈keep·len⌉-th smallest);
/// `scratch` is reused. O(len).
fn quantile(values: &[f64], keep: f64, scratch: &mut Vec<f64>) -> f64 {
    if values.is_empty() {
        return f64::INFINITY;
    }
    scratch.clear();
    scratch.extend_from_slice(values);
    let k = ((keep * values.len() as f64).ceil() as usize).clamp(1, values.len()) - 1;
    *scratch.select_nth_unstable_by(k, f64::total_cmp).1
}

/// Weighted sums over matched pairs (x_i, x_j), coordinates relative to the centroid.
#[derive(Default)]
struct PairSums {
    weight: f64,
    /// Σ w d² over the pairs, d = |R(x_i) − x_j| as matched.
    error: f64,
    mid: [f64; 3],
    mid_mid: [[f64; 3]; 3],
    diff_diff: [[f64; 3]; 3],
}

impl PairSums {
    /// The weighted mean squared mirror distance of the pairs (NaN without weight).
    fn mean_error(&self) -> f64 {
        self.error / self.weight
    }

    /// Adds the pair (x_i, x_j) with weight `w`, matched at mirror distance `d`.
    fn add(&mut self, w: f64, xi: [f64; 3], xj: [f64; 3], d: f64) {
        self.error += w * d * d;
        let m = [
            (xi[0] + xj[0]) / 2.0,
            (xi[1] + xj[1]) / 2.0,
            (xi[2] + xj[2]) / 2.0,
        ];
        let v = sub(xi, xj);
        self.weight += w;
        self.mid = [
            self.mid[0] + w * m[0],
            self.mid[1] + w * m[1],
            self.mid[2] + w * m[2],
        ];
        add_outer(&mut self.mid_mid, w, m, m);
        add_outer(&mut self.diff_diff, w, v, v);
    }

    /// The plane minimising the pairs' mirror error (module doc), with its normal on the side of
    /// `previous`; `None` when the pairs have no weight. `c` is the centroid the sums are
    /// relative to.
    fn best_plane(&self, c: [f64; 3], previous: [f64; 3]) -> Option<Plane> {
        if self.weight.is_nan() || self.weight <= 0.0 {
            return None;
        }
        let mean = self.mid.map(|x| x / self.weight);
        let mut a = [[0.0; 3]; 3];
        for r in 0..3 {
            for s in 0..3 {
                let mid_cov = self.mid_mid[r][s] - self.weight * mean[r] * mean[s];
                a[r][s] = 4.0 * mid_cov - self.diff_diff[r][s];
            }
        }
        let (_, vecs) = symmetric_eigen(a);
        let mut n = vecs[0];
        if dot(n, previous) < 0.0 {
            n = n.map(|x| -x);
        }
        let through = [c[0] + mean[0], c[1] + mean[1], c[2] + mean[2]];
        Plane::through(through, n)
    }
}

fn add_outer(acc: &mut [[f64; 3]; 3], w: f64, a: [f64; 3], b: [f64; 3]) {
    for r in 0..3 {
        for s in 0..3 {
            acc[r][s] += w * a[r] * b[s];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(errors: &[f64]) -> Vec<bool> {
        let mut stall = Stall::default();
        errors.iter().map(|&e| stall.stalled(e)).collect()
    }

    #[test]
    fn a_falling_error_never_stalls() {
        assert_eq!(run(&[1.0, 0.5, 0.25, 0.125, 0.0625]), [false; 5]);
    }

    #[test]
    fn three_steps_within_a_thousandth_stall() {
        // 0.9995, 0.9992 and 0.9991 are all above 1.0 · (1 − 1e-3) = 0.999.
        assert_eq!(
            run(&[1.0, 0.9995, 0.9992, 0.9991]),
            [false, false, false, true]
        );
    }

    #[test]
    fn progress_resets_the_count() {
        // 0.998 < 0.999 is progress and becomes the reference; then three steps above
        // 0.998 · 0.999 = 0.997002.
        assert_eq!(
            run(&[1.0, 0.9995, 0.998, 0.9975, 0.9971, 0.99701]),
            [false, false, false, false, false, true]
        );
    }

    #[test]
    fn a_rising_error_stalls_and_non_finite_errors_are_skipped() {
        assert_eq!(
            run(&[1.0, f64::NAN, 1.1, 1.2, f64::INFINITY, 1.3]),
            [false, false, false, false, false, true]
        );
        assert_eq!(run(&[0.0, 0.0, 0.0, 0.0]), [false, false, false, true]);
    }
}
