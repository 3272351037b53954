//! Per-face gradients of piecewise-linear (P1) functions on a triangle mesh and their
//! divergence, the other half of the screened Poisson equation (paper §6.1–6.2, supplementary
//! material): the target gradient field g lives on faces, the unknown f on vertices.

use crate::mesh::TriMesh;
use crate::vec3::{cross, dot, sub};

/// The gradients of the three hat functions of every face (#F × 3 corners × xyz, in 1/length)
/// and the face areas. Built once per mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceGradients {
    basis: Vec<[[f64; 3]; 3]>,
    areas: Vec<f64>,
    triangles: Vec<[u32; 3]>,
    n_vertices: usize,
}

/// Precomputes the hat-function gradients of `mesh`: ∇φ_i = n × e_i / (2A) for the edge e_i
/// opposite corner i (zero on degenerate faces). Cost O(#F).
pub fn face_gradients(mesh: &TriMesh) -> FaceGradients {
    let p = mesh.positions();
    let basis = mesh
        .triangles()
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| p[v as usize]);
            let n = cross(sub(b, a), sub(c, a));
            let twice_area_sq = dot(n, n);
            if twice_area_sq <= f64::MIN_POSITIVE {
                return [[0.0; 3]; 3];
            }
            // ∇φ_k = (n × e_k) / |n|², e_k the edge opposite corner k, counter-clockwise.
            let edges = [sub(c, b), sub(a, c), sub(b, a)];
            edges.map(|e| cross(n, e).map(|x| x / twice_area_sq))
        })
        .collect();
    FaceGradients {
        basis,
        areas: mesh.face_areas().to_vec(),
        triangles: mesh.triangles().to_vec(),
        n_vertices: mesh.n_vertices(),
    }
}

impl FaceGradients {
    /// Gradient of the P1 function `f` (#V) on each face (#F × xyz).
    pub fn gradient(&self, f: &[f64]) -> Vec<[f64; 3]> {
        self.triangles
            .iter()
            .zip(&self.basis)
            .map(|(t, g)| {
                let mut out = [0.0; 3];
                for k in 0..3 {
                    let v = f[t[k] as usize];
                    for d in 0..3 {
                        out[d] += v * g[k][d];
                    }
                }
                out
            })
            .collect()
    }

    /// Integrated divergence Gᵀ A g of a face field `g` (#F × xyz): one value per vertex (#V),
    /// Σ over incident faces t of A_t ∇φ_i · g_t. For g = ∇f it equals L f with the cotangent
    /// Laplacian L. Cost O(#F).
    pub fn divergence(&self, g: &[[f64; 3]]) -> Vec<f64> {
        let mut out = vec![0.0; self.n_vertices];
        for ((t, basis), (gt, &area)) in self
            .triangles
            .iter()
            .zip(&self.basis)
            .zip(g.iter().zip(&self.areas))
        {
            for k in 0..3 {
                out[t[k] as usize] += area * dot(basis[k], *gt);
            }
        }
        out
    }

    /// Hat-function gradients of each face (#F × corner × xyz).
    pub fn basis(&self) -> &[[[f64; 3]; 3]] {
        &self.basis
    }

    /// Face areas (#F).
    pub fn areas(&self) -> &[f64] {
        &self.areas
    }

    /// Number of faces.
    pub fn n_faces(&self) -> usize {
        self.triangles.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poisson::cotangent_laplacian;
    use crate::shapes::{grid_plane, icosphere};

    #[test]
    fn gradient_of_a_linear_function_is_exact() {
        let g = grid_plane(3, 3, 1.0, 2.0);
        let fg = face_gradients(&g);
        let f: Vec<f64> = g
            .positions()
            .iter()
            .map(|p| 3.0 * p[0] - 0.5 * p[1])
            .collect();
        for gr in fg.gradient(&f) {
            assert!(
                (gr[0] - 3.0).abs() < 1e-12 && (gr[1] + 0.5).abs() < 1e-12 && gr[2].abs() < 1e-12
            );
        }
    }

    #[test]
    fn divergence_of_gradient_is_the_cotangent_laplacian() {
        let s = icosphere(2, 1.5);
        let fg = face_gradients(&s);
        let l = cotangent_laplacian(&s);
        let f: Vec<f64> = s.positions().iter().map(|p| p[0] * p[1] + p[2]).collect();
        let div = fg.divergence(&fg.gradient(&f));
        for (i, row) in l.outer_iterator().enumerate() {
            let lf: f64 = row.iter().map(|(j, v)| v * f[j]).sum();
            assert!(
                (lf - div[i]).abs() < 1e-12,
                "vertex {i}: {lf} vs {}",
                div[i]
            );
        }
    }
}
