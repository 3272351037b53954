//! A square grid with two mirror-image bumps, mirrored across its middle between two columns of
//! vertices: a bilateral symmetry with no self-symmetric vertex, like a scan whose mirror plane
//! passes between its vertices. A test and benchmark input for the pairwise bounds of paper
//! §3.3 when there is no symmetry line to bound them through.

use super::creature::SymmetricShape;
use super::primitives::grid_plane;
use crate::mesh::TriMesh;

/// The grid of `cells` × `cells` cells over [0, 2]², rows of `cells + 1` vertices, lifted by
/// z = 0.2·exp(−8((|x − 1| − 0.4)² + (y − 1)²)), with its mirror x ↦ 2 − x: vertex (i, j)
/// (index j·(cells + 1) + i) is the partner of (cells − i, j). With `cells` odd no vertex is
/// its own partner. `cells` is clamped to at least 1. Cost: O(#V).
pub fn mirrored_bumps(cells: usize) -> SymmetricShape {
    let cells = cells.max(1);
    let flat = grid_plane(cells, cells, 2.0, 2.0);
    let positions: Vec<[f64; 3]> = flat
        .positions()
        .iter()
        .map(|&[x, y, _]| {
            let (u, v) = ((x - 1.0).abs() - 0.4, y - 1.0);
            [x, y, 0.2 * (-8.0 * (u * u + v * v)).exp()]
        })
        .collect();
    let row = cells + 1;
    let symmetry = (0..positions.len())
        .map(|v| ((v / row) * row + (cells - v % row)) as u32)
        .collect();
    // The grid's triangles are valid and the lifted positions finite, so this cannot fail;
    // the flat grid is the fallback all the same.
    let mesh = TriMesh::new(positions, flat.triangles().to_vec()).unwrap_or(flat);
    SymmetricShape { mesh, symmetry }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mirror_is_exact_and_has_no_fixed_vertex() {
        let s = mirrored_bumps(5);
        assert_eq!(s.mesh.n_vertices(), 36);
        for (v, &p) in s.symmetry.iter().enumerate() {
            let (a, b) = (s.mesh.positions()[v], s.mesh.positions()[p as usize]);
            assert_ne!(p as usize, v);
            assert_eq!(s.symmetry[p as usize] as usize, v);
            assert!((a[0] + b[0] - 2.0).abs() < 1e-12 && a[1] == b[1]);
            assert!(
                (a[2] - b[2]).abs() < 1e-12,
                "vertex {v}: {} vs {}",
                a[2],
                b[2]
            );
        }
    }
}
