//! The cotangent Laplacian and the lumped (barycentric) mass matrix of a triangle mesh, the
//! operators of the screened Poisson equation (paper §6.1, supplementary material; the
//! discretisation of Pinkall & Polthier 1993 / Meyer et al. 2003).

use crate::mesh::TriMesh;
use sprs::{CsMat, TriMat};

/// Cotangent weight of the corner opposite to the edge: cot of the angle at `c` in (a, b, c).
fn cotangent(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let u = [a[0] - c[0], a[1] - c[1], a[2] - c[2]];
    let v = [b[0] - c[0], b[1] - c[1], b[2] - c[2]];
    let dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let cr = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let sin = (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
    if sin <= f64::MIN_POSITIVE {
        0.0
    } else {
        dot / sin
    }
}

/// The positive semi-definite cotangent Laplacian L (#V × #V, CSR): for an edge (i, j),
/// L_ij = −(cot α_ij + cot β_ij)/2 over the corners opposite the edge, and L_ii = −Σ_j L_ij.
/// Then fᵀ L f = Σ_faces A_t |∇f|² for a piecewise-linear f (the Dirichlet energy).
/// Degenerate (zero-area) faces contribute nothing. Cost O(#F log #F).
pub fn cotangent_laplacian(mesh: &TriMesh) -> CsMat<f64> {
    let n = mesh.n_vertices();
    let p = mesh.positions();
    let mut t = TriMat::with_capacity((n, n), 12 * mesh.n_faces());
    for tri in mesh.triangles() {
        for k in 0..3 {
            let (i, j, o) = (tri[(k + 1) % 3], tri[(k + 2) % 3], tri[k]);
            let w = 0.5 * cotangent(p[i as usize], p[j as usize], p[o as usize]);
            let (i, j) = (i as usize, j as usize);
            t.add_triplet(i, j, -w);
            t.add_triplet(j, i, -w);
            t.add_triplet(i, i, w);
            t.add_triplet(j, j, w);
        }
    }
    t.to_csr()
}

/// Lumped mass: the barycentric area of each vertex (#V), the diagonal of M.
pub fn lumped_mass(mesh: &TriMesh) -> Vec<f64> {
    mesh.vertex_areas().to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{grid_plane, icosphere};

    fn apply(l: &CsMat<f64>, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; x.len()];
        for (row, vec) in l.outer_iterator().enumerate() {
            y[row] = vec.iter().map(|(c, v)| v * x[c]).sum();
        }
        y
    }

    #[test]
    fn linear_functions_are_harmonic_inside_a_plane() {
        let g = grid_plane(6, 5, 3.0, 2.0);
        let l = cotangent_laplacian(&g);
        let f: Vec<f64> = g
            .positions()
            .iter()
            .map(|p| 2.0 * p[0] - 3.0 * p[1] + 1.0)
            .collect();
        let lf = apply(&l, &f);
        let boundary: std::collections::HashSet<u32> = (0..g.n_boundary_loops())
            .flat_map(|k| g.boundary_loop(k).to_vec())
            .collect();
        for (v, x) in lf.iter().enumerate() {
            if !boundary.contains(&(v as u32)) {
                assert!(x.abs() < 1e-12, "vertex {v}: {x}");
            }
        }
        // Constants are in the kernel everywhere.
        let ones = apply(&l, &vec![1.0; g.n_vertices()]);
        assert!(ones.iter().all(|x| x.abs() < 1e-12));
    }

    #[test]
    fn dirichlet_energy_of_a_linear_function_is_area_times_gradient_squared() {
        // f = x on a 3 × 2 rectangle: |∇f|² = 1, energy = area = 6.
        let g = grid_plane(4, 3, 3.0, 2.0);
        let l = cotangent_laplacian(&g);
        let f: Vec<f64> = g.positions().iter().map(|p| p[0]).collect();
        let e: f64 = f.iter().zip(apply(&l, &f)).map(|(a, b)| a * b).sum();
        assert!((e - 6.0).abs() < 1e-12, "energy {e}");
        let m = lumped_mass(&g);
        assert!((m.iter().sum::<f64>() - 6.0).abs() < 1e-12);
    }

    #[test]
    fn sphere_laplacian_is_symmetric_with_zero_row_sums() {
        let s = icosphere(2, 1.0);
        let l = cotangent_laplacian(&s);
        for (i, row) in l.outer_iterator().enumerate() {
            assert!(row.iter().map(|(_, v)| v).sum::<f64>().abs() < 1e-12);
            for (j, v) in row.iter() {
                let t = l.get(j, i).copied().unwrap_or(f64::NAN);
                assert!((v - t).abs() < 1e-14);
            }
        }
    }
}
