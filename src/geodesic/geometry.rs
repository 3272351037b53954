//! Per-mesh precomputation for fast marching (paper §2.2): the local update frame of every face
//! corner and, for obtuse corners, the unfolded virtual vertex (see [`super::unfold`]).
//!
//! Computed once per mesh by [`FmmGeometry::new`] and shared by every call of
//! [`super::fast_marching`]; stored flat, one record per face plus a side table for the
//! obtuse corners that found a virtual vertex.

use super::unfold::unfold_obtuse;
use super::update::Frame;
use crate::mesh::{TriMesh, NONE};

/// One face's data for the hot loop: its vertices and the update frame of each corner.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FaceGeom {
    /// The face's vertices (as in the mesh).
    pub tri: [u32; 3],
    /// `frame[k]`: corner k as C over the edge from A = corner k+1 to B = corner k+2;
    /// `frame[k].c` is the length of local edge k.
    pub frame: [Frame; 3],
    /// `virt[k]`: index into the virtual-corner table, or [`NONE`].
    pub virt: [u32; 3],
}

/// An obtuse corner C split by the virtual vertex D: C is updated from (A, D) and (D, B).
#[derive(Debug, Clone, Copy)]
pub(crate) struct VirtualCorner {
    /// The vertex D.
    pub d: u32,
    /// C over the virtual edge A → D.
    pub ad: Frame,
    /// C over the virtual edge D → B.
    pub db: Frame,
    /// Range in [`FmmGeometry::strips`] of the vertices unfolded to reach D (D last).
    pub strip: [u32; 2],
}

/// Precomputed per-mesh data of fast marching: per-corner update frames and the unfolded
/// virtual vertices of obtuse corners. Build once with [`FmmGeometry::new`].
#[derive(Debug, Clone)]
pub struct FmmGeometry {
    n_vertices: usize,
    pub(crate) faces: Vec<FaceGeom>,
    pub(crate) virtuals: Vec<VirtualCorner>,
    /// Concatenated unfolded-strip vertices of the virtual corners.
    pub(crate) strips: Vec<u32>,
}

impl FmmGeometry {
    /// Precomputes the fast-marching data of `mesh`: for each of the 3·#F corners its update
    /// frame (edge lengths in mesh units) and, for each obtuse corner, the virtual vertex found
    /// by unfolding at most [`super::unfold::MAX_UNFOLD_STEPS`] faces across the opposite edge.
    /// Cost O(#F) time and memory (about 130 bytes per face).
    pub fn new(mesh: &TriMesh) -> FmmGeometry {
        let mut virtuals = Vec::new();
        let mut strips = Vec::new();
        let faces = mesh
            .triangles()
            .iter()
            .enumerate()
            .map(|(f, &tri)| face_geom(mesh, f, tri, &mut virtuals, &mut strips))
            .collect();
        FmmGeometry {
            n_vertices: mesh.n_vertices(),
            faces,
            virtuals,
            strips,
        }
    }

    /// Number of vertices of the mesh this was built for.
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }
    /// Number of faces of the mesh this was built for.
    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }
    /// Number of obtuse corners that found a virtual vertex.
    pub fn n_unfolded(&self) -> usize {
        self.virtuals.len()
    }
}

/// Relative margin above a right angle for a corner to count as obtuse (keeps exact right
/// angles, e.g. of grids, from being unfolded because of rounding).
const OBTUSE_MARGIN: f64 = 1e-9;

fn face_geom(
    mesh: &TriMesh,
    f: usize,
    tri: [u32; 3],
    virtuals: &mut Vec<VirtualCorner>,
    strips: &mut Vec<u32>,
) -> FaceGeom {
    // len[k]: edge opposite corner k.
    let len = [0, 1, 2].map(|k| mesh.distance(tri[(k + 1) % 3], tri[(k + 2) % 3]));
    let frame = [0, 1, 2].map(|k| Frame::from_lengths(len[k], len[(k + 2) % 3], len[(k + 1) % 3]));
    let mut virt = [NONE; 3];
    for k in 0..3 {
        let fr = frame[k];
        // Obtuse at C: |AB|² > |AC|² + |BC|².
        let (ac, bc) = (len[(k + 2) % 3], len[(k + 1) % 3]);
        if fr.y <= 0.0 || fr.c * fr.c <= (ac * ac + bc * bc) * (1.0 + OBTUSE_MARGIN) {
            continue;
        }
        let start = strips.len();
        match unfold_obtuse(mesh, f, k, [fr.x, fr.y], strips) {
            Some((d, dxy)) => {
                let c = [fr.x, fr.y];
                virt[k] = virtuals.len() as u32;
                virtuals.push(VirtualCorner {
                    d,
                    ad: Frame::from_points([0.0, 0.0], dxy, c),
                    db: Frame::from_points(dxy, [fr.c, 0.0], c),
                    strip: [start as u32, strips.len() as u32],
                });
            }
            None => strips.truncate(start),
        }
    }
    FaceGeom { tri, frame, virt }
}
