//! A closed torus (genus 1, Euler characteristic 0): the simplest closed test surface that is
//! not a sphere, for checking that nothing in the pipeline assumes genus 0.

use crate::error::MeshError;
use crate::mesh::TriMesh;
use std::f64::consts::TAU;

/// A torus around the z axis, centred at the origin: the tube of radius `minor_radius` swept
/// along the circle of radius `major_radius` in the z = 0 plane (lengths in any unit).
///
/// Vertex `(i, j)` — `i` along the major circle (`n_major` steps), `j` around the tube
/// (`n_minor` steps) — has index `i * n_minor + j` and position
/// `((R + r cos v) cos u, (R + r cos v) sin u, r sin v)` with `u = 2π i / n_major`,
/// `v = 2π j / n_minor`. Returns `n_major · n_minor` vertices and `2 n_major n_minor` triangles
/// wound outwards. `n_major` and `n_minor` are clamped to at least 3. Cost: O(#V).
///
/// Errors: [`MeshError::Invalid`] unless `0 < minor_radius < major_radius` (both finite), the
/// condition for the surface not to intersect itself.
pub fn torus(
    major_radius: f64,
    minor_radius: f64,
    n_major: usize,
    n_minor: usize,
) -> Result<TriMesh, MeshError> {
    let valid = major_radius.is_finite()
        && minor_radius.is_finite()
        && minor_radius > 0.0
        && minor_radius < major_radius;
    if !valid {
        return Err(MeshError::Invalid(format!(
            "torus radii must satisfy 0 < minor < major, got major {major_radius}, minor {minor_radius}"
        )));
    }
    let (nu, nv) = (n_major.max(3), n_minor.max(3));
    let mut positions = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let u = TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let v = TAU * j as f64 / nv as f64;
            let ring = major_radius + minor_radius * v.cos();
            positions.push([ring * u.cos(), ring * u.sin(), minor_radius * v.sin()]);
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + j % nv) as u32;
    let mut triangles = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            // d/du × d/dv points outwards, so (i,j) → (i+1,j) → (i+1,j+1) is outward winding.
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(positions, triangles)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn torus_is_closed_genus_one() {
        let t = torus(2.0, 0.5, 48, 16).expect("valid radii");
        assert_eq!(t.n_vertices(), 768);
        assert_eq!(t.n_faces(), 1536);
        assert_eq!(t.n_edges(), 2304);
        assert_eq!(t.euler_characteristic(), 0);
        assert_eq!(t.n_boundary_loops(), 0);
        assert_eq!(t.n_components(), 1);
        // Every edge has exactly two faces.
        assert!((0..t.n_edges() as u32).all(|e| t.edge_faces(e).len() == 2));
        // Inscribed polyhedron: area a little below 4π² R r.
        let exact = 4.0 * PI * PI * 2.0 * 0.5;
        assert!(t.total_area() < exact && t.total_area() > 0.98 * exact);
        assert_eq!(t.position(0), [2.5, 0.0, 0.0]);
        // Outward winding: at vertex 0 = (R + r, 0, 0) the normal is +x.
        let n = t.vertex_normals()[0];
        assert!(n[0] > 0.999, "normal {n:?}");
    }

    #[test]
    fn torus_rejects_bad_radii() {
        assert!(torus(1.0, 1.0, 8, 8).is_err());
        assert!(torus(1.0, -0.1, 8, 8).is_err());
        assert!(torus(f64::NAN, 0.1, 8, 8).is_err());
        assert_eq!(torus(1.0, 0.3, 1, 1).map(|t| t.n_vertices()).ok(), Some(9));
    }
}
