//! Fast marching on triangle meshes with front controls (paper §2.2; Kimmel & Sethian,
//! "Computing geodesic paths on manifolds", PNAS 1998), used for the symmetry-aware distances of
//! §2 and the confined fronts of furthest-point sampling (§3.2–3.3) and patch growing (§4.2).
//!
//! Hand-written because no crate offers fast marching on triangle meshes with what the
//! segmentation needs: several labelled sources with initial distances, a vertex mask, a
//! distance cap, early stop at targets, a per-vertex upper bound (the FPS confinement of §3.2,
//! "we stop propagation as soon as the front distance exceeds D̃_{l−1}(i)"), goal-directed
//! pruning towards where the values are needed ([`Prune`]), and a reusable [`Workspace`]
//! whose reset costs O(front) rather than O(#V).
//!
//! The front is a Dijkstra-like sweep: the vertex with the smallest tentative distance is frozen
//! and updates its unfrozen neighbours, through every incident face whose other vertex is frozen
//! with the same label (the triangle update of [`super::update`], with obtuse corners split by
//! the virtual vertices of [`super::unfold`]) and along every incident edge. A triangle update
//! is raised to at least max(T(A), T(B)), so values are final when frozen and `frozen()` is in
//! non-decreasing order.
//!
//! Fronts of different sources never mix in a triangle update, so a multi-source map is the
//! element-wise minimum of the single-source maps (labels = argmin) except on the band where
//! fronts meet, where a vertex may keep an edge update instead of a cross-front triangle update
//! (measured: within 2%, and bitwise equal on 89–100% of the vertices of the test meshes).
//! With [`FmmOptions::mix_sources`] they do mix: the map is then the distance to the set of
//! sources, without that band (on many close sources, e.g. a symmetry line, the band covers
//! everything).
//!
//! The hot loop reads, for the frozen vertex, its row of [`FmmGeometry`] wedges (one per
//! incident face, both update frames inline) and the packed nodes of the two other corners;
//! it allocates nothing and does no hashing.

use super::geometry::{FmmGeometry, Frame32, Wedge};
use super::update::{update, UpdateRule};
use super::workspace::{Node, Workspace, FROZEN, OPEN};
use super::GeodesicError;
use crate::mesh::{TriMesh, NONE};

/// A source of the front: a vertex with an initial distance (≥ 0, mesh units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    /// Vertex index.
    pub vertex: u32,
    /// Initial distance at the vertex.
    pub distance: f64,
}

impl Source {
    /// A source at `vertex` with initial distance 0.
    pub fn at(vertex: u32) -> Source {
        Source {
            vertex,
            distance: 0.0,
        }
    }
}

/// Controls of one fast-marching run. `Default`: circular update, no mask, no cap, no targets,
/// no bound.
#[derive(Debug, Clone, Copy)]
pub struct FmmOptions<'a> {
    /// Triangle update rule.
    pub rule: UpdateRule,
    /// #V flags: propagate only on the faces whose three vertices are `true`; other vertices
    /// never get a value (a masked-out source is ignored).
    pub mask: Option<&'a [bool]>,
    /// Tentative distances above this are never accepted: vertices beyond stay `+inf`.
    pub max_distance: f64,
    /// Stop as soon as all these vertices are frozen (or the front dies out).
    pub targets: Option<&'a [u32]>,
    /// #V bounds: a vertex is only given a tentative distance strictly below its bound, so
    /// vertices whose distance would reach their bound stay `+inf` and do not expand.
    pub upper_bound: Option<&'a [f64]>,
    /// A per-vertex bound that leaves room for a second distance (see [`PairBound`]).
    pub pair_bound: Option<PairBound<'a>>,
    /// Goal-directed pruning (as in A*, but keeping the fast-marching order): a vertex v is
    /// only given a tentative distance d with d + `remaining[v]` < `budget`.
    pub prune: Option<Prune<'a>>,
    /// Let the fronts of different sources combine in triangle updates: the result is the
    /// distance to the set of sources (no collision band), and a label names the source
    /// whose front gave the vertex its value through the last update.
    pub mix_sources: bool,
}

/// Goal-directed pruning of a front ([`FmmOptions::prune`]): `remaining` is a lower bound of
/// the distance still to go from each vertex to where the front is needed, `budget` the
/// largest total distance of interest. Vertices that cannot lie on a path within the budget
/// never expand, so the front stays in an ellipse-like corridor around its shortest paths
/// instead of a disc. The order of the front (by distance) is unchanged.
#[derive(Debug, Clone, Copy)]
pub struct Prune<'a> {
    /// Lower bounds of the distance still to go.
    pub remaining: Remaining<'a>,
    /// Largest distance + remaining of interest (mesh units).
    pub budget: f64,
}

/// A bound on a root-sum-square of the front's distance and a second distance
/// ([`FmmOptions::pair_bound`]): the confinement of the sample fronts of §3.2 for the
/// symmetry-aware distance of eq 2, D̃(i, s)² = D(i, s)² + D(i', s')². A vertex v is only given
/// a tentative distance d with
///
/// d² + (weight · (|partner_positions\[v\] − point| − slack\[v\]))₊² < (cap\[v\] + slack\[v\])².
///
/// The straight line from the partner to `point` is a lower bound of the second distance, so
/// a vertex left out cannot bring the root-sum-square below its cap. The slack widens both
/// sides by the reach of a fast-marching update: the cap changes by up to √2 edges from a
/// vertex to its neighbour, the partner's position by one edge. With weight 0 this is
/// `upper_bound = cap + slack`.
#[derive(Debug, Clone, Copy)]
pub struct PairBound<'a> {
    /// #V caps of the root-sum-square (mesh units; `+inf` admits every distance).
    pub cap: &'a [f64],
    /// #V allowances (mesh units), e.g. the fast-marching margin.
    pub slack: &'a [f64],
    /// #V points whose straight-line distance to `point` bounds the second distance (for
    /// eq 2: the position of each vertex's partner), stored per vertex so that the test reads
    /// them in the order of the vertices.
    pub partner_positions: &'a [[f64; 3]],
    /// Where the second distance is measured from.
    pub point: [f64; 3],
    /// Factor in \[0, 1\] on the straight-line distance: below 1 it leaves room for a second
    /// distance that is a little shorter than the first one's mirror would be.
    pub weight: f64,
    /// Every tentative distance below this radius is admitted whatever the caps (0: none). A
    /// front stopped at a radius is exact within it, so this keeps the front exact out to
    /// vertices whose caps cannot be trusted to leave a path open.
    pub ball: f64,
}

impl PairBound<'_> {
    /// Whether vertex `v` may take the tentative distance `d`.
    #[inline]
    fn admits(&self, v: usize, d: f64) -> bool {
        if d < self.ball {
            return true;
        }
        let slack = self.slack[v];
        let cap = self.cap[v] + slack;
        if d >= cap {
            return false;
        }
        let e =
            self.weight * (crate::vec3::distance(self.partner_positions[v], self.point) - slack);
        e <= 0.0 || d * d + e * e < cap * cap
    }
}

/// Lower bounds of the distance still to go from a vertex ([`Prune`]).
#[derive(Debug, Clone, Copy)]
pub enum Remaining<'a> {
    /// #V bounds (mesh units); `+inf` keeps a vertex out.
    PerVertex(&'a [f64]),
    /// The straight-line distance to `point` (a lower bound of the geodesic distance to a
    /// target there) minus `slack` (#V, mesh units, e.g. the fast-marching margin).
    EuclideanTo {
        /// Where the front is needed.
        point: [f64; 3],
        /// Per-vertex allowance subtracted from the straight-line distance.
        slack: &'a [f64],
    },
}

impl Default for FmmOptions<'_> {
    fn default() -> Self {
        FmmOptions {
            rule: UpdateRule::Circular,
            mask: None,
            max_distance: f64::INFINITY,
            targets: None,
            upper_bound: None,
            pair_bound: None,
            prune: None,
            mix_sources: false,
        }
    }
}

/// Counters of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FmmStats {
    /// Vertices given a tentative value (sources included).
    pub visited: usize,
    /// Vertices frozen (final values).
    pub frozen: usize,
}

/// Geodesic distances from `sources` by fast marching, written into `ws`.
///
/// - `mesh`: the surface; `geom`: `FmmGeometry::new(mesh)`.
/// - `sources`: vertices with initial distances (≥ 0, finite); a vertex listed twice keeps the
///   smaller distance. Fronts of different sources do not mix: a vertex's value comes from a
///   single source's front, and `ws.labels()` holds that source's index in `sources`.
/// - `opts`: update rule and front controls (see [`FmmOptions`]).
///
/// After the call `ws.distances()` (#V, mesh units) holds the final distance of every frozen
/// vertex and `+inf` elsewhere (unreachable, masked out, beyond `max_distance` or the bound, or
/// not yet frozen when all targets were); `ws.frozen()` lists the frozen vertices in order.
/// Errors: a source or target out of range, a bad initial distance, a mask, bound or pruning
/// array of the wrong length, or `geom` built for another mesh. Cost O(k log k) for the k
/// vertices the front visits, plus O(previous front) to reset `ws`; no allocation once `ws` is
/// warm.
pub fn fast_marching(
    mesh: &TriMesh,
    geom: &FmmGeometry,
    sources: &[Source],
    opts: &FmmOptions,
    ws: &mut Workspace,
) -> Result<FmmStats, GeodesicError> {
    check_arguments(mesh, geom, sources, opts)?;
    ws.prepare(mesh.n_vertices());
    let mut march = March {
        geom,
        positions: mesh.positions(),
        opts,
        ws,
        visited: 0,
    };
    march.seed(sources);
    let remaining = march.mark_targets();
    march.run(remaining);
    march.finish();
    Ok(FmmStats {
        visited: march.visited,
        frozen: march.ws.frozen.len(),
    })
}

fn check_arguments(
    mesh: &TriMesh,
    geom: &FmmGeometry,
    sources: &[Source],
    opts: &FmmOptions,
) -> Result<(), GeodesicError> {
    let n = mesh.n_vertices();
    if geom.n_vertices() != n || geom.n_faces() != mesh.n_faces() {
        return Err(GeodesicError::GeometryMismatch {
            geom_vertices: geom.n_vertices(),
            geom_faces: geom.n_faces(),
            n_vertices: n,
            n_faces: mesh.n_faces(),
        });
    }
    for (i, s) in sources.iter().enumerate() {
        if s.vertex as usize >= n {
            return Err(GeodesicError::SourceOutOfRange {
                source_index: i,
                vertex: s.vertex,
                n_vertices: n,
            });
        }
        if !(s.distance.is_finite() && s.distance >= 0.0) {
            return Err(GeodesicError::BadSourceDistance {
                source_index: i,
                vertex: s.vertex,
                distance: s.distance,
            });
        }
    }
    for (i, &t) in opts.targets.unwrap_or(&[]).iter().enumerate() {
        if t as usize >= n {
            return Err(GeodesicError::TargetOutOfRange {
                target_index: i,
                vertex: t,
                n_vertices: n,
            });
        }
    }
    let check_len = |what: &'static str, len: Option<usize>| match len {
        Some(len) if len != n => Err(GeodesicError::LengthMismatch {
            what,
            len,
            n_vertices: n,
        }),
        _ => Ok(()),
    };
    check_len("mask", opts.mask.map(<[bool]>::len))?;
    check_len("upper_bound", opts.upper_bound.map(<[f64]>::len))?;
    if let Some(b) = opts.pair_bound {
        check_len("pair_bound cap", Some(b.cap.len()))?;
        check_len("pair_bound slack", Some(b.slack.len()))?;
        check_len(
            "pair_bound partner_positions",
            Some(b.partner_positions.len()),
        )?;
    }
    let per_vertex = |p: Prune| match p.remaining {
        Remaining::PerVertex(r) => Some(r.len()),
        Remaining::EuclideanTo { slack, .. } => Some(slack.len()),
    };
    check_len("prune", opts.prune.and_then(per_vertex))
}

/// One run: borrowed inputs and the workspace being filled.
struct March<'m, 'o, 'w> {
    geom: &'m FmmGeometry,
    positions: &'m [[f64; 3]],
    opts: &'o FmmOptions<'o>,
    ws: &'w mut Workspace,
    visited: usize,
}

impl March<'_, '_, '_> {
    /// Gives each source its initial distance (and label) and queues it.
    fn seed(&mut self, sources: &[Source]) {
        for (i, s) in sources.iter().enumerate() {
            if self.in_mask(s.vertex) {
                self.offer(s.vertex, s.distance, i as u32);
            }
        }
    }

    /// Flags the targets; returns how many distinct ones there are (`usize::MAX` without targets).
    fn mark_targets(&mut self) -> usize {
        let Some(targets) = self.opts.targets else {
            return usize::MAX;
        };
        let mut count = 0;
        for &t in targets {
            let node = &mut self.ws.nodes[t as usize];
            if !node.target {
                node.target = true;
                count += 1;
            }
        }
        count
    }

    /// Freezes vertices in distance order until the queue empties or every target is frozen.
    fn run(&mut self, mut remaining: usize) {
        if remaining == 0 {
            return;
        }
        while let Some((d, v)) = self.ws.heap.pop() {
            let vi = v as usize;
            let node = &mut self.ws.nodes[vi];
            if node.state == FROZEN || d != node.dist {
                continue; // stale entry
            }
            node.state = FROZEN;
            let (label, target) = (node.label, node.target);
            self.ws.dist[vi] = d;
            self.ws.label[vi] = label;
            self.ws.frozen.push(v);
            if target {
                remaining -= 1;
                if remaining == 0 {
                    return;
                }
            }
            self.expand(v, d, label);
        }
    }

    /// Updates the unfrozen neighbours of `v`, just frozen at distance `tv` with `label`,
    /// through its incident faces.
    #[inline]
    fn expand(&mut self, v: u32, tv: f64, label: u32) {
        let geom = self.geom;
        for w in geom.wedges(v) {
            if !self.wedge_in_mask(v, w) {
                continue;
            }
            let (nj, nk) = (self.ws.nodes[w.j as usize], self.ws.nodes[w.k as usize]);
            if nj.state != FROZEN {
                // j over the edge k → v: edge v–j is fk.c.
                let best = self.relax(&w.fj, w.virt[0], tv + w.fk.c(), &nk, true, tv, label);
                self.offer(w.j, best, label);
            }
            if nk.state != FROZEN {
                // k over the edge v → j: edge v–k is fj.c.
                let best = self.relax(&w.fk, w.virt[1], tv + w.fj.c(), &nj, false, tv, label);
                self.offer(w.k, best, label);
            }
        }
    }

    /// Best tentative value of a corner C with frame `frame` (and virtual corner `virt`) after
    /// the corner at distance `tv` with `label` froze: `edge` (the edge update), improved by the
    /// triangle update when the third corner `other` is frozen with the same label.
    /// `other_is_a`: whether `other` is A of the frame (else it is B).
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn relax(
        &self,
        frame: &Frame32,
        virt: u32,
        edge: f64,
        other: &Node,
        other_is_a: bool,
        tv: f64,
        label: u32,
    ) -> f64 {
        if other.state != FROZEN || (other.label != label && !self.opts.mix_sources) {
            return edge;
        }
        let (ta, tb) = if other_is_a {
            (other.dist, tv)
        } else {
            (tv, other.dist)
        };
        let t = update(self.opts.rule, &frame.get(), ta, tb).max(ta.max(tb));
        let mut best = edge.min(t);
        if virt != NONE {
            best = best.min(self.virtual_update(virt, ta, tb, label));
        }
        best
    }

    /// Updates of the obtuse corner with virtual-corner index `virt` from (A, D) and (D, B),
    /// D its virtual vertex, when D is frozen with `label`; `+inf` otherwise.
    #[inline(never)]
    fn virtual_update(&self, virt: u32, ta: f64, tb: f64, label: u32) -> f64 {
        let vc = &self.geom.virtuals[virt as usize];
        let d = self.ws.nodes[vc.d as usize];
        let same = d.label == label || self.opts.mix_sources;
        if d.state != FROZEN || !same || !self.strip_in_mask(vc.strip) {
            return f64::INFINITY;
        }
        let td = d.dist;
        let t1 = update(self.opts.rule, &vc.ad, ta, td).max(ta.max(td));
        let t2 = update(self.opts.rule, &vc.db, td, tb).max(td.max(tb));
        t1.min(t2)
    }

    #[inline]
    fn in_mask(&self, v: u32) -> bool {
        match self.opts.mask {
            None => true,
            Some(m) => m[v as usize],
        }
    }

    /// Whether every vertex of an unfolded strip (a range of `geom.strips`) is in the mask.
    fn strip_in_mask(&self, range: [u32; 2]) -> bool {
        match self.opts.mask {
            None => true,
            Some(m) => self.geom.strips[range[0] as usize..range[1] as usize]
                .iter()
                .all(|&u| m[u as usize]),
        }
    }

    #[inline]
    fn wedge_in_mask(&self, v: u32, w: &Wedge) -> bool {
        match self.opts.mask {
            None => true,
            Some(m) => m[v as usize] && m[w.j as usize] && m[w.k as usize],
        }
    }

    /// Gives `v` the tentative distance `d` with `label` if it improves on the current one and
    /// stays within `max_distance` and below the vertex's bound.
    #[inline]
    fn offer(&mut self, v: u32, d: f64, label: u32) {
        let vi = v as usize;
        let ws = &mut *self.ws;
        let node = &mut ws.nodes[vi];
        if d >= node.dist || d > self.opts.max_distance {
            return;
        }
        if let Some(bound) = self.opts.upper_bound {
            if d >= bound[vi] {
                return;
            }
        }
        if let Some(b) = self.opts.pair_bound {
            if !b.admits(vi, d) {
                return;
            }
        }
        if let Some(p) = self.opts.prune {
            let remaining = match p.remaining {
                Remaining::PerVertex(r) => r[vi],
                Remaining::EuclideanTo { point, slack } => {
                    crate::vec3::distance(self.positions[vi], point) - slack[vi]
                }
            };
            if d + remaining >= p.budget {
                return;
            }
        }
        if node.state != OPEN {
            node.state = OPEN;
            ws.touched.push(v);
            self.visited += 1;
        }
        node.dist = d;
        node.label = label;
        ws.heap.push(d, v);
    }

    /// Clears the target flags (outputs of unfrozen vertices were never written).
    fn finish(&mut self) {
        for &t in self.opts.targets.unwrap_or(&[]) {
            self.ws.nodes[t as usize].target = false;
        }
    }
}
