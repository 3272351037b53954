//! Simple closed and open primitives: a flat grid (an open disc-like test fixture) and the
//! icosphere (genus 0, mirror-symmetric about every coordinate plane, the base of many tests).

use crate::mesh::TriMesh;

/// A flat `nx` × `ny` grid of squares in the z = 0 plane covering `[0, width] × [0, height]`,
/// each square split along the same diagonal. Vertex `(i, j)` (column i, row j) has index
/// `j * (nx + 1) + i`. Returns `(nx+1)(ny+1)` vertices and `2 nx ny` triangles wound
/// counter-clockwise seen from +z. `nx` and `ny` are clamped to at least 1.
pub fn grid_plane(nx: usize, ny: usize, width: f64, height: f64) -> TriMesh {
    let (nx, ny) = (nx.max(1), ny.max(1));
    let mut positions = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            positions.push([
                width * i as f64 / nx as f64,
                height * j as f64 / ny as f64,
                0.0,
            ]);
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut triangles = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    // Invariant: indices are in range and distinct, coordinates finite.
    TriMesh::new(positions, triangles).expect("grid_plane builds a valid mesh")
}

/// An icosphere of the given `radius` centred at the origin: the icosahedron subdivided
/// `subdivisions` times, with new vertices projected onto the sphere. It has
/// `10 · 4^s + 2` vertices (s = 6 gives 40,962) and `20 · 4^s` triangles, wound outwards.
/// The icosahedron is oriented so that the mesh is mirror-symmetric about each coordinate plane.
/// Cost: O(#F) with a sorted edge-midpoint table.
pub fn icosphere(subdivisions: u32, radius: f64) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut positions: Vec<[f64; 3]> = vec![
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for p in &mut positions {
        *p = on_sphere(*p, radius);
    }
    for _ in 0..subdivisions {
        triangles = subdivide(&mut positions, &triangles, radius);
    }
    // Invariant: subdivision of a valid closed mesh keeps indices in range and distinct.
    TriMesh::new(positions, triangles).expect("icosphere builds a valid mesh")
}

/// Splits every triangle into four, adding one vertex per edge at the edge midpoint projected
/// onto the sphere of `radius`.
fn subdivide(positions: &mut Vec<[f64; 3]>, triangles: &[[u32; 3]], radius: f64) -> Vec<[u32; 3]> {
    let mut edges: Vec<(u32, u32)> = triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let first_new = positions.len() as u32;
    for &(a, b) in &edges {
        let (p, q) = (positions[a as usize], positions[b as usize]);
        let mid = [
            (p[0] + q[0]) / 2.0,
            (p[1] + q[1]) / 2.0,
            (p[2] + q[2]) / 2.0,
        ];
        positions.push(on_sphere(mid, radius));
    }
    let midpoint = |a: u32, b: u32| -> u32 {
        let key = (a.min(b), a.max(b));
        // Invariant: every edge of every triangle was inserted above.
        first_new + edges.binary_search(&key).expect("edge is in the table") as u32
    };
    let mut out = Vec::with_capacity(4 * triangles.len());
    for &[a, b, c] in triangles {
        let (ab, bc, ca) = (midpoint(a, b), midpoint(b, c), midpoint(c, a));
        out.extend_from_slice(&[[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
    }
    out
}

fn on_sphere(p: [f64; 3], radius: f64) -> [f64; 3] {
    let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    [p[0] * radius / l, p[1] * radius / l, p[2] * radius / l]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_counts_and_area() {
        let g = grid_plane(4, 3, 2.0, 1.5);
        assert_eq!(g.n_vertices(), 20);
        assert_eq!(g.n_faces(), 24);
        assert!((g.total_area() - 3.0).abs() < 1e-12);
        assert_eq!(g.n_boundary_loops(), 1);
        assert_eq!(g.position(19), [2.0, 1.5, 0.0]);
        assert_eq!(g.vertex_normals()[7], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn icosphere_is_closed_and_round() {
        let s = icosphere(3, 2.0);
        assert_eq!(s.n_vertices(), 642);
        assert_eq!(s.n_faces(), 1280);
        assert_eq!(s.n_boundary_loops(), 0);
        assert_eq!(s.euler_characteristic(), 2);
        for p in s.positions() {
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            assert!((r - 2.0).abs() < 1e-12);
        }
        // Inscribed polyhedron: area slightly below the sphere's 16π.
        let sphere = 16.0 * std::f64::consts::PI;
        assert!(s.total_area() < sphere && s.total_area() > 0.99 * sphere);
        // Outward winding: the normal at each vertex points along its position.
        let p = s.position(0);
        let n = s.vertex_normals()[0];
        assert!(p[0] * n[0] + p[1] * n[1] + p[2] * n[2] > 0.0);
    }

    #[test]
    fn icosphere_is_exactly_mirror_symmetric_in_x() {
        let s = icosphere(3, 1.5);
        // Exact lookup of each vertex's mirror image by the bits of its coordinates.
        let key = |p: [f64; 3]| [p[0] + 0.0, p[1], p[2]].map(f64::to_bits);
        let mut sorted: Vec<([u64; 3], u32)> = (0..s.n_vertices() as u32)
            .map(|v| (key(s.position(v)), v))
            .collect();
        sorted.sort_unstable();
        let mirror: Vec<u32> = s
            .positions()
            .iter()
            .map(|p| {
                let k = key([-p[0], p[1], p[2]]);
                let i = sorted.binary_search_by(|(q, _)| q.cmp(&k));
                i.map(|i| sorted[i].1).unwrap_or(u32::MAX)
            })
            .collect();
        assert!(
            mirror.iter().all(|&m| m != u32::MAX),
            "a vertex has no exact mirror"
        );
        for (i, &m) in mirror.iter().enumerate() {
            assert_eq!(mirror[m as usize] as usize, i);
            assert_eq!(m as usize == i, s.position(m)[0] == 0.0);
        }
        let mut faces: Vec<[u32; 3]> = s.triangles().iter().map(|&t| rotate_min(t)).collect();
        faces.sort_unstable();
        for &[a, b, c] in s.triangles() {
            let m = |v: u32| mirror[v as usize];
            assert!(faces.binary_search(&rotate_min([m(c), m(b), m(a)])).is_ok());
        }
    }

    fn rotate_min(t: [u32; 3]) -> [u32; 3] {
        let k = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
        [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
    }
}
