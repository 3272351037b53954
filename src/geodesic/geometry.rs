//! Per-mesh precomputation for fast marching (paper §2.2): the local update frame of every face
//! corner and, for obtuse corners, the unfolded virtual vertex (see [`super::unfold`]).
//!
//! Computed once per mesh by [`FmmGeometry::new`] and shared by every call of
//! [`super::fast_marching()`]. The hot loop freezes a vertex and visits its incident faces, so the
//! data is stored vertex-major: a CSR row per vertex with one 40-byte `Wedge` (a face seen
//! from that vertex) per incident face, read sequentially. Obtuse corners that found a virtual
//! vertex have an entry in a side table.

use super::unfold::unfold_obtuse;
use super::update::Frame;
use crate::mesh::{TriMesh, NONE};

/// An update [`Frame`] stored in single precision (relative rounding 6e-8, far below the
/// discretisation error) to halve the memory the front streams through.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame32 {
    c: f32,
    x: f32,
    y: f32,
}

impl Frame32 {
    fn new(f: &Frame) -> Frame32 {
        Frame32 {
            c: f.c as f32,
            x: f.x as f32,
            y: f.y as f32,
        }
    }
    /// |AB| in double precision.
    #[inline]
    pub fn c(&self) -> f64 {
        f64::from(self.c)
    }
    /// The frame in double precision.
    #[inline]
    pub fn get(&self) -> Frame {
        Frame {
            c: f64::from(self.c),
            x: f64::from(self.x),
            y: f64::from(self.y),
        }
    }
}

/// Face f seen from one of its vertices v: the other two corners j (next after v in the face's
/// order) and k (previous), with the update frames of j and k (40 bytes).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Wedge {
    /// Next corner after v.
    pub j: u32,
    /// Corner before v.
    pub k: u32,
    /// Virtual-corner index (into [`FmmGeometry::virtuals`]) of j and of k, or [`NONE`].
    pub virt: [u32; 2],
    /// j as C over the edge A = k → B = v; `fj.c` = |kv|.
    pub fj: Frame32,
    /// k as C over the edge A = v → B = j; `fk.c` = |vj|.
    pub fk: Frame32,
}

/// An obtuse corner C split by the virtual vertex D: C is updated from (A, D) and (D, B), where
/// A → B is the edge of C's frame.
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

/// Precomputed per-mesh data of fast marching: per-corner update frames in vertex-major order
/// and the unfolded virtual vertices of obtuse corners. Build once with [`FmmGeometry::new`].
#[derive(Debug, Clone)]
pub struct FmmGeometry {
    n_faces: usize,
    /// CSR offsets into `wedges`, #V + 1.
    pub(crate) offsets: Vec<u32>,
    /// One wedge per (vertex, incident face), 3·#F.
    pub(crate) wedges: Vec<Wedge>,
    pub(crate) virtuals: Vec<VirtualCorner>,
    /// Concatenated unfolded-strip vertices of the virtual corners.
    pub(crate) strips: Vec<u32>,
    /// Per vertex, twice the longest edge of the faces around it ([`FmmGeometry::margins`]).
    margins: Vec<f64>,
}

/// Relative margin above a right angle for a corner to count as obtuse (keeps exact right
/// angles, e.g. of grids, from being unfolded because of rounding).
const OBTUSE_MARGIN: f64 = 1e-9;

impl FmmGeometry {
    /// Precomputes the fast-marching data of `mesh`: for each of the 3·#F corners its update
    /// frame (edge lengths in mesh units) and, for each obtuse corner, the virtual vertex found
    /// by unfolding at most [`super::unfold::MAX_UNFOLD_STEPS`] faces across the opposite edge.
    /// Cost O(#F) time (sequential: measured faster than a parallel build, which is dominated
    /// by memory traffic; the per-face frames are kept in single precision for the same
    /// reason); memory 120 bytes per face plus the side table.
    pub fn new(mesh: &TriMesh) -> FmmGeometry {
        let mut virtuals = Vec::new();
        let mut strips = Vec::new();
        let mut frames = Vec::with_capacity(mesh.n_faces());
        let mut virt = Vec::with_capacity(mesh.n_faces());
        for (f, &tri) in mesh.triangles().iter().enumerate() {
            let fr = face_frames(mesh, tri);
            virt.push(obtuse_corners(mesh, f, &fr, &mut virtuals, &mut strips));
            frames.push(fr.map(|x| Frame32::new(&x)));
        }
        let n = mesh.n_vertices();
        let margins = margins(mesh);
        let mut offsets = Vec::with_capacity(n + 1);
        let mut wedges = Vec::with_capacity(3 * mesh.n_faces());
        offsets.push(0);
        for v in 0..n as u32 {
            for &f in mesh.vertex_faces(v) {
                let (t, fr, vi) = (
                    mesh.triangles()[f as usize],
                    &frames[f as usize],
                    &virt[f as usize],
                );
                // Invariant: v is a vertex of each of its incident faces.
                let i = t.iter().position(|&u| u == v).unwrap_or(0);
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                wedges.push(Wedge {
                    j: t[j],
                    k: t[k],
                    virt: [vi[j], vi[k]],
                    fj: fr[j],
                    fk: fr[k],
                });
            }
            offsets.push(wedges.len() as u32);
        }
        FmmGeometry {
            n_faces: mesh.n_faces(),
            offsets,
            wedges,
            virtuals,
            strips,
            margins,
        }
    }

    /// The fast-marching margin h(v) per vertex (#V, mesh units): twice the longest edge of
    /// the faces around v, the reach of the triangle updates that give v its value. Fronts
    /// that are confined or pruned (§3.2, §4.2) widen their tests by it so that the values
    /// they keep are those of an unconfined front. (A global margin of twice the mesh's
    /// longest edge chose bitwise the same samples, labels and distances on the TOSCA meshes
    /// tried, with up to 1.6× more visited vertices; one longest edge per face was not
    /// enough.) 0 for a vertex of no face.
    pub fn margins(&self) -> &[f64] {
        &self.margins
    }

    /// Number of vertices of the mesh this was built for.
    pub fn n_vertices(&self) -> usize {
        self.offsets.len() - 1
    }
    /// Number of faces of the mesh this was built for.
    pub fn n_faces(&self) -> usize {
        self.n_faces
    }
    /// Number of obtuse corners that found a virtual vertex.
    pub fn n_unfolded(&self) -> usize {
        self.virtuals.len()
    }

    /// The wedges of vertex `v` (one per incident face).
    #[inline]
    pub(crate) fn wedges(&self, v: u32) -> &[Wedge] {
        let v = v as usize;
        &self.wedges[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }
}

/// `frame[k]`: corner k as C over the edge from A = corner k+1 to B = corner k+2.
fn face_frames(mesh: &TriMesh, tri: [u32; 3]) -> [Frame; 3] {
    // len[k]: edge opposite corner k.
    let len = [0, 1, 2].map(|k| mesh.distance(tri[(k + 1) % 3], tri[(k + 2) % 3]));
    [0, 1, 2].map(|k| Frame::from_lengths(len[k], len[(k + 2) % 3], len[(k + 1) % 3]))
}

/// [`FmmGeometry::margins`], O(#F).
fn margins(mesh: &TriMesh) -> Vec<f64> {
    let mut h = vec![0.0f64; mesh.n_vertices()];
    for &[a, b, c] in mesh.triangles() {
        let longest = mesh
            .distance(a, b)
            .max(mesh.distance(b, c))
            .max(mesh.distance(c, a));
        for v in [a, b, c] {
            h[v as usize] = h[v as usize].max(2.0 * longest);
        }
    }
    h
}

/// Unfolds the obtuse corners of face `f`; returns their virtual-corner indices or [`NONE`].
fn obtuse_corners(
    mesh: &TriMesh,
    f: usize,
    frame: &[Frame; 3],
    virtuals: &mut Vec<VirtualCorner>,
    strips: &mut Vec<u32>,
) -> [u32; 3] {
    let mut virt = [NONE; 3];
    for k in 0..3 {
        let fr = frame[k];
        // Obtuse at C: |AB|² > |AC|² + |BC|², with |AC| = len[k+2] and |BC| = len[k+1].
        let (ac, bc) = (frame[(k + 2) % 3].c, frame[(k + 1) % 3].c);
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
    virt
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::grid_plane;

    #[test]
    fn right_angles_are_not_unfolded() {
        let g = FmmGeometry::new(&grid_plane(6, 4, 1.0, 1.0));
        assert_eq!(g.n_unfolded(), 0);
        assert_eq!(g.wedges.len(), 3 * g.n_faces());
        assert_eq!(g.n_vertices(), 35);
    }

    #[test]
    fn obtuse_corner_gets_its_virtual_vertex() {
        // Obtuse triangle (C=2 over A=0, B=1) with a vertex 3 straight below C.
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 0.1, 0.0],
            [0.5, -0.8, 0.0],
        ];
        let mesh = TriMesh::new(p, vec![[2, 0, 1], [0, 3, 1]]).expect("valid mesh");
        let g = FmmGeometry::new(&mesh);
        assert_eq!(g.n_unfolded(), 1);
        let vc = g.virtuals[0];
        assert_eq!(vc.d, 3);
        // C over A → D: |AD| = √(0.25 + 0.64); C is 0.9 from D.
        assert!((vc.ad.c - 0.89f64.sqrt()).abs() < 1e-12);
        let cd = ((vc.ad.x - vc.ad.c).powi(2) + vc.ad.y.powi(2)).sqrt();
        assert!((cd - 0.9).abs() < 1e-12);
        // Wedge of vertex 2 in face 0: j = 0, k = 1; fj is 0 over 1 → 2.
        let w = g.wedges(2)[0];
        assert_eq!((w.j, w.k), (0, 1));
        assert!((w.fk.c() - 0.26f64.sqrt()).abs() < 1e-7);
    }
}
