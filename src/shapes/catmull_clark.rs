//! Catmull–Clark subdivision of a closed quad mesh that carries an exact mirror symmetry map
//! (x ↦ −x), keeping the map exact through every level.
//!
//! Subdivision is combinatorial, so the map of the refined mesh follows from the coarse one:
//! old vertex v ↦ v', face point of f ↦ face point of the mirror face, edge point of (a, b) ↦
//! edge point of (a', b'). Floating-point sums taken in mirrored order can differ in the last
//! bit, so after each level one vertex of every pair is computed and the other set to its exact
//! mirror ([`enforce_mirror`]). Used by [`super::creature`].

use crate::vec3::{add, scale};

/// A closed manifold quad mesh with its mirror map (`sym[i]` = partner of vertex i).
pub(crate) struct QuadMesh {
    /// Vertex positions, #V.
    pub positions: Vec<[f64; 3]>,
    /// Quads, #Q × 4 corners, counter-clockwise seen from outside.
    pub quads: Vec<[u32; 4]>,
    /// Mirror partner of each vertex, #V, an involution.
    pub sym: Vec<u32>,
}

/// One Catmull–Clark step: every quad `[v0, v1, v2, v3]` becomes four quads
/// `[v_k, edge(v_k, v_k+1), face, edge(v_k-1, v_k)]`, corner order kept. New vertices are
/// numbered old vertices first, then one face point per quad, then one edge point per sorted
/// edge. Requires a closed manifold input (every edge in exactly two quads). Cost: O(#Q log #Q).
pub(crate) fn subdivide(m: &QuadMesh) -> QuadMesh {
    let nv = m.positions.len();
    let nq = m.quads.len();
    let edges = sorted_edges(&m.quads);
    let edge_id = |a: u32, b: u32| -> u32 {
        // Invariant: every quad side was inserted into the sorted edge table.
        edges
            .binary_search(&(a.min(b), a.max(b)))
            .expect("edge is in the table") as u32
    };
    let face_base = nv as u32;
    let edge_base = (nv + nq) as u32;

    let face_points: Vec<[f64; 3]> = m
        .quads
        .iter()
        .map(|q| scale(add4(q.map(|v| m.positions[v as usize])), 0.25))
        .collect();
    // Per edge: sum of the two adjacent face points. Per vertex: sums of adjacent face points
    // and edge midpoints, and the valence.
    let mut edge_face_sum = vec![[0.0; 3]; edges.len()];
    let mut face_sum = vec![[0.0; 3]; nv];
    let mut mid_sum = vec![[0.0; 3]; nv];
    let mut valence = vec![0u32; nv];
    let mut quads = Vec::with_capacity(4 * nq);
    for (f, q) in m.quads.iter().enumerate() {
        for k in 0..4 {
            let (v, next, prev) = (q[k], q[(k + 1) % 4], q[(k + 3) % 4]);
            let e = edge_id(v, next);
            edge_face_sum[e as usize] = add(edge_face_sum[e as usize], face_points[f]);
            face_sum[v as usize] = add(face_sum[v as usize], face_points[f]);
            quads.push([
                v,
                edge_base + e,
                face_base + f as u32,
                edge_base + edge_id(prev, v),
            ]);
        }
    }
    for &(a, b) in &edges {
        let mid = scale(add(m.positions[a as usize], m.positions[b as usize]), 0.5);
        for v in [a, b] {
            mid_sum[v as usize] = add(mid_sum[v as usize], mid);
            valence[v as usize] += 1;
        }
    }
    let mut positions = Vec::with_capacity(nv + nq + edges.len());
    for v in 0..nv {
        // Closed manifold: as many faces as edges around v, so both sums have `valence` terms.
        let n = valence[v].max(1) as f64;
        let q = scale(face_sum[v], 1.0 / n);
        let r = scale(mid_sum[v], 1.0 / n);
        let p = m.positions[v];
        positions.push(scale(
            add(add(q, scale(r, 2.0)), scale(p, n - 3.0)),
            1.0 / n,
        ));
    }
    positions.extend_from_slice(&face_points);
    for (e, &(a, b)) in edges.iter().enumerate() {
        let ends = add(m.positions[a as usize], m.positions[b as usize]);
        positions.push(scale(add(ends, edge_face_sum[e]), 0.25));
    }

    let mut sym = Vec::with_capacity(positions.len());
    sym.extend_from_slice(&m.sym);
    let face_keys = sorted_face_keys(&m.quads);
    for q in &m.quads {
        let key = sorted4(q.map(|v| m.sym[v as usize]));
        // Invariant: the coarse mesh is mirror-symmetric, so the mirrored quad exists.
        let i = face_keys
            .binary_search_by(|(k, _)| k.cmp(&key))
            .expect("mirror face exists");
        sym.push(face_base + face_keys[i].1);
    }
    for &(a, b) in &edges {
        sym.push(edge_base + edge_id(m.sym[a as usize], m.sym[b as usize]));
    }
    enforce_mirror(&mut positions, &sym);
    QuadMesh {
        positions,
        quads,
        sym,
    }
}

/// Makes positions exactly mirror-symmetric: for each pair (i, i') with i < i', vertex i' is set
/// to vertex i with x negated; a self-symmetric vertex gets x = 0. Cost: O(#V).
pub(crate) fn enforce_mirror(positions: &mut [[f64; 3]], sym: &[u32]) {
    for i in 0..positions.len() {
        let s = sym[i] as usize;
        if s == i {
            positions[i][0] = 0.0;
        } else if s > i {
            let p = positions[i];
            positions[s] = [-p[0], p[1], p[2]];
        }
    }
}

fn sorted_edges(quads: &[[u32; 4]]) -> Vec<(u32, u32)> {
    let mut edges: Vec<(u32, u32)> = quads
        .iter()
        .flat_map(|q| (0..4).map(move |k| (q[k], q[(k + 1) % 4])))
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}

fn sorted_face_keys(quads: &[[u32; 4]]) -> Vec<([u32; 4], u32)> {
    let mut keys: Vec<([u32; 4], u32)> = quads
        .iter()
        .enumerate()
        .map(|(f, q)| (sorted4(*q), f as u32))
        .collect();
    keys.sort_unstable();
    keys
}

fn sorted4(mut q: [u32; 4]) -> [u32; 4] {
    q.sort_unstable();
    q
}

fn add4(p: [[f64; 3]; 4]) -> [f64; 3] {
    add(add(p[0], p[1]), add(p[2], p[3]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cube [-1, 1]³ as six outward quads; mirror x ↦ −x pairs vertex i with i ^ 1.
    fn cube() -> QuadMesh {
        let positions: Vec<[f64; 3]> = (0..8)
            .map(|i| {
                let c = |bit: u32| if i >> bit & 1 == 1 { 1.0 } else { -1.0 };
                [c(0), c(1), c(2)]
            })
            .collect();
        let quads = vec![
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let sym = (0..8).map(|i| i ^ 1).collect();
        QuadMesh {
            positions,
            quads,
            sym,
        }
    }

    #[test]
    fn cube_subdivision_counts_and_known_points() {
        let s = subdivide(&cube());
        // 8 vertices + 6 face points + 12 edge points; 24 quads.
        assert_eq!(s.positions.len(), 26);
        assert_eq!(s.quads.len(), 24);
        // Corner (−1,−1,−1), valence 3: Q = −1/3·(1,1,1)... (Q + 2R + 0·P)/3 = −5/9 per axis.
        let p = s.positions[0];
        for c in p {
            assert!((c + 5.0 / 9.0).abs() < 1e-15, "{p:?}");
        }
        // Face point of face 0 (z = −1) stays at the face centre.
        assert_eq!(s.positions[8], [0.0, 0.0, -1.0]);
        // Edge point of edge (0, 1) (y = z = −1): (ends + two face points) / 4 = (0, −3/4, −3/4).
        assert_eq!(s.positions[14], [0.0, -0.75, -0.75]);
        for (i, &j) in s.sym.iter().enumerate() {
            assert_eq!(s.sym[j as usize] as usize, i);
            let (a, b) = (s.positions[i], s.positions[j as usize]);
            assert_eq!([-a[0], a[1], a[2]], b);
        }
    }
}
