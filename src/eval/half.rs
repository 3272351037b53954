//! One half of a bilaterally symmetric mesh (paper §5.2, the FPS-NS baseline): exactly one
//! member of every proper symmetric pair (i ≠ i') and every self-symmetric vertex (i = i').
//!
//! Posed TOSCA meshes have no mirror plane, so the side of a plane is not a robust rule. We use
//! two geodesic fronts instead, from a seed vertex s and its mirror s' (the proper pair furthest
//! apart in space): with f(i) = D(i, s) − D(i, s'), vertex i is kept when f(i) < f(i'). The rule
//! is antisymmetric under the map (f(i) − f(i') changes sign with i ↔ i'), so exactly one member
//! of each pair is kept, and the kept side is the one nearer s along the surface in every pose.
//! Exact ties keep the smaller index; swapping s and s' gives exactly the other half.

use crate::geodesic::{fast_marching, FmmGeometry, FmmOptions, GeodesicError, Source, Workspace};
use crate::mesh::TriMesh;

/// Which of the two halves of [`symmetric_half`] to keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HalfSide {
    /// The side of the seed s (the proper vertex furthest from its mirror; lowest index on ties).
    Seed,
    /// The side of its mirror s'.
    Mirror,
}

/// The seed of [`symmetric_half`]: the proper vertex i maximising ‖p_i − p_i'‖ with i < i'
/// (lowest index on ties), or `None` when every vertex is self-symmetric. `partner`: #V.
/// Cost O(#V).
pub fn half_seed(mesh: &TriMesh, partner: &[u32]) -> Option<u32> {
    let p = mesh.positions();
    let mut best: Option<(f64, u32)> = None;
    for (i, &j) in partner.iter().enumerate() {
        if (j as usize) <= i {
            continue;
        }
        let d = dist2(p[i], p[j as usize]);
        if best.map_or(true, |(b, _)| d > b) {
            best = Some((d, i as u32));
        }
    }
    best.map(|(_, i)| i)
}

/// One half of `mesh` under the involution `partner` (#V): #V flags, `true` for the kept
/// vertices. Every self-symmetric vertex is kept, and exactly one member of each proper pair;
/// [`HalfSide::Mirror`] keeps exactly the proper vertices that [`HalfSide::Seed`] drops.
///
/// `geom`: `FmmGeometry::new(mesh)`. Vertices not reached by the fronts (other components)
/// are split by index (i < i' kept on the seed side). With no proper pair, every vertex is
/// kept. Errors: only an internal fast-marching inconsistency. Cost: two full fast marchings,
/// O(#V log #V).
pub fn symmetric_half(
    mesh: &TriMesh,
    geom: &FmmGeometry,
    partner: &[u32],
    side: HalfSide,
) -> Result<Vec<bool>, GeodesicError> {
    let n = mesh.n_vertices();
    let Some(s) = half_seed(mesh, partner) else {
        return Ok(vec![true; n]);
    };
    let (from, other) = match side {
        HalfSide::Seed => (s, partner[s as usize]),
        HalfSide::Mirror => (partner[s as usize], s),
    };
    let mut ws = Workspace::new(n);
    let opts = FmmOptions::default();
    fast_marching(mesh, geom, &[Source::at(from)], &opts, &mut ws)?;
    let a = ws.distances().to_vec();
    fast_marching(mesh, geom, &[Source::at(other)], &opts, &mut ws)?;
    let b = ws.distances();
    let f = |i: usize| {
        let d = a[i] - b[i];
        if d.is_nan() {
            0.0
        } else {
            d
        }
    };
    let lower_kept = side == HalfSide::Seed;
    Ok((0..n)
        .map(|i| {
            let j = partner[i] as usize;
            if i == j {
                return true;
            }
            let g = f(i) - f(j);
            if g.is_nan() || g == 0.0 {
                (i < j) == lower_kept
            } else {
                g < 0.0
            }
        })
        .collect())
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{creature, posed_creature};

    fn check_half(mesh: &TriMesh, partner: &[u32]) {
        let geom = FmmGeometry::new(mesh);
        let a = symmetric_half(mesh, &geom, partner, HalfSide::Seed).unwrap();
        let b = symmetric_half(mesh, &geom, partner, HalfSide::Mirror).unwrap();
        let mut kept = 0;
        for (i, &j) in partner.iter().enumerate() {
            let j = j as usize;
            if i == j {
                assert!(a[i] && b[i], "self-symmetric vertex {i} dropped");
                kept += 1;
            } else {
                assert!(a[i] != a[j], "pair {i}-{j}: not exactly one member kept");
                assert_eq!(a[i], !b[i], "vertex {i}: the halves are not complementary");
                kept += a[i] as usize;
            }
        }
        let proper = partner
            .iter()
            .enumerate()
            .filter(|&(i, &j)| i != j as usize);
        let n_self = mesh.n_vertices() - proper.count();
        assert_eq!(kept, n_self + (mesh.n_vertices() - n_self) / 2);
    }

    #[test]
    fn half_keeps_one_member_per_pair() {
        let c = creature(1);
        check_half(&c.mesh, &c.symmetry);
        let p = posed_creature(1, 0.8);
        check_half(&p.mesh, &p.symmetry);
    }

    #[test]
    fn half_of_the_creature_is_one_side_of_its_mirror_plane() {
        // The creature mirrors x ↦ −x: the fronts must pick one side of x = 0 entirely.
        let c = creature(1);
        let geom = FmmGeometry::new(&c.mesh);
        let half = symmetric_half(&c.mesh, &geom, &c.symmetry, HalfSide::Seed).unwrap();
        let sides: Vec<bool> = c
            .mesh
            .positions()
            .iter()
            .zip(&half)
            .filter(|&(p, &k)| k && p[0].abs() > 1e-9)
            .map(|(p, _)| p[0] > 0.0)
            .collect();
        assert!(!sides.is_empty());
        assert!(sides.iter().all(|&s| s == sides[0]));
    }
}
