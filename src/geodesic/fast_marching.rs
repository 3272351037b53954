//! Fast marching on triangle meshes with front controls (paper §2.2; Kimmel & Sethian,
//! "Computing geodesic paths on manifolds", PNAS 1998), used for the symmetry-aware distances of
//! §2 and the confined fronts of furthest-point sampling (§3.2–3.3) and patch growing (§4.2).
//!
//! Hand-written because no crate offers fast marching on triangle meshes with what the
//! segmentation needs: several labelled sources with initial distances, a vertex mask, a
//! distance cap, early stop at targets, a per-vertex upper bound (the FPS confinement of §3.2,
//! "we stop propagation as soon as the front distance exceeds D̃_{l−1}(i)"), and a reusable
//! [`Workspace`] whose reset costs O(front) rather than O(#V).
//!
//! The front is a Dijkstra-like sweep: the vertex with the smallest tentative distance is frozen
//! and updates its unfrozen neighbours, through every incident face whose other vertex is frozen
//! with the same label (the triangle update of [`super::update`], with obtuse corners split by
//! the virtual vertices of [`super::unfold`]) and along every incident edge.

use super::geometry::{FaceGeom, FmmGeometry};
use super::heap::MinHeap;
use super::update::{update, UpdateRule};
use super::workspace::{Workspace, FROZEN, OPEN};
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
}

impl Default for FmmOptions<'_> {
    fn default() -> Self {
        FmmOptions {
            rule: UpdateRule::Circular,
            mask: None,
            max_distance: f64::INFINITY,
            targets: None,
            upper_bound: None,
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
/// Errors: a source or target out of range, a bad initial distance, a mask or bound of the wrong
/// length, or `geom` built for another mesh. Cost O(k log k) for the k vertices the front
/// visits, plus O(previous front) to reset `ws`; no allocation once `ws` is warm.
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
        mesh,
        geom,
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
    check_len("upper_bound", opts.upper_bound.map(<[f64]>::len))
}

/// One run: borrowed inputs and the workspace being filled.
struct March<'m, 'o, 'w> {
    mesh: &'m TriMesh,
    geom: &'m FmmGeometry,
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
            if !self.ws.is_target[t as usize] {
                self.ws.is_target[t as usize] = true;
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
            if self.ws.state[vi] == FROZEN || d != self.ws.dist[vi] {
                continue; // stale entry
            }
            self.ws.state[vi] = FROZEN;
            self.ws.frozen.push(v);
            if self.ws.is_target[vi] {
                remaining -= 1;
                if remaining == 0 {
                    return;
                }
            }
            self.expand(v);
        }
    }

    /// Updates the unfrozen neighbours of the newly frozen `v` through its incident faces.
    #[inline]
    fn expand(&mut self, v: u32) {
        let geom = self.geom;
        for &f in self.mesh.vertex_faces(v) {
            let face = &geom.faces[f as usize];
            if !self.face_in_mask(face) {
                continue;
            }
            // Invariant: `v` is a vertex of each of its incident faces.
            let i = if face.tri[0] == v {
                0
            } else if face.tri[1] == v {
                1
            } else {
                2
            };
            self.relax(face, (i + 1) % 3, i);
            self.relax(face, (i + 2) % 3, i);
        }
    }

    /// Updates corner `j` of `face` after its corner `i` froze.
    #[inline]
    fn relax(&mut self, face: &FaceGeom, j: usize, i: usize) {
        let c = face.tri[j];
        let ws = &*self.ws;
        if ws.state[c as usize] == FROZEN {
            return;
        }
        let v = face.tri[i];
        let (tv, label) = (ws.dist[v as usize], ws.label[v as usize]);
        let o = 3 - i - j;
        // Edge v–C is local edge o.
        let mut best = tv + face.frame[o].c;
        let other = face.tri[o];
        if self.frozen_with(other, label) {
            let (a, b) = (face.tri[(j + 1) % 3], face.tri[(j + 2) % 3]);
            let (ta, tb) = (ws.dist[a as usize], ws.dist[b as usize]);
            let t = update(self.opts.rule, &face.frame[j], ta, tb);
            best = best.min(t.max(ta.max(tb)));
            if face.virt[j] != NONE {
                best = best.min(self.virtual_update(face, j, ta, tb, label));
            }
        }
        self.offer(c, best, label);
    }

    /// Updates of the obtuse corner `j` of `face` from (A, D) and (D, B), D its virtual vertex,
    /// when D is frozen with `label`; `+inf` otherwise.
    #[inline(never)]
    fn virtual_update(&self, face: &FaceGeom, j: usize, ta: f64, tb: f64, label: u32) -> f64 {
        let vc = &self.geom.virtuals[face.virt[j] as usize];
        if !self.frozen_with(vc.d, label) || !self.strip_in_mask(vc.strip) {
            return f64::INFINITY;
        }
        let td = self.ws.dist[vc.d as usize];
        let t1 = update(self.opts.rule, &vc.ad, ta, td).max(ta.max(td));
        let t2 = update(self.opts.rule, &vc.db, td, tb).max(td.max(tb));
        t1.min(t2)
    }

    #[inline]
    fn frozen_with(&self, v: u32, label: u32) -> bool {
        self.ws.state[v as usize] == FROZEN && self.ws.label[v as usize] == label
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
    fn face_in_mask(&self, face: &FaceGeom) -> bool {
        match self.opts.mask {
            None => true,
            Some(m) => face.tri.iter().all(|&u| m[u as usize]),
        }
    }

    /// Gives `v` the tentative distance `d` with `label` if it improves on the current one and
    /// stays within `max_distance` and below the vertex's bound.
    #[inline]
    fn offer(&mut self, v: u32, d: f64, label: u32) {
        let vi = v as usize;
        let ws = &mut *self.ws;
        if d >= ws.dist[vi] || d > self.opts.max_distance {
            return;
        }
        if let Some(bound) = self.opts.upper_bound {
            if d >= bound[vi] {
                return;
            }
        }
        if ws.state[vi] != OPEN {
            ws.state[vi] = OPEN;
            ws.touched.push(v);
            self.visited += 1;
        }
        ws.dist[vi] = d;
        ws.label[vi] = label;
        push(&mut ws.heap, d, v);
    }

    /// Clears the target flags and the values of vertices left tentative.
    fn finish(&mut self) {
        for &t in self.opts.targets.unwrap_or(&[]) {
            self.ws.is_target[t as usize] = false;
        }
        let ws = &mut *self.ws;
        for &v in &ws.touched {
            let vi = v as usize;
            if ws.state[vi] != FROZEN {
                ws.dist[vi] = f64::INFINITY;
                ws.label[vi] = NONE;
            }
        }
    }
}

#[inline]
fn push(heap: &mut MinHeap, d: f64, v: u32) {
    heap.push(d, v);
}
