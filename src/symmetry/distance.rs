//! The symmetry-aware distance of paper §2 (eq 2): D̃(i, j) = √(D(i, j)² + D(i', j')²), the
//! geodesic distance on the product manifold S × S between the pairs (i, i') and (j, j'),
//! computed with two fronts (one when i is self-symmetric), optionally confined to induced
//! sub-surfaces R and R' (§2.2). The segmentation combines the same two fronts inside its own
//! confined updates (`segment::symmetric_fps`); this is the stand-alone map.

use crate::geodesic::{fast_marching, FmmGeometry, FmmOptions, GeodesicError, Source, Workspace};
use crate::mesh::TriMesh;

/// D̃(i, ·) for every vertex j (#V, mesh units, `+inf` where either front does not reach).
///
/// - `partner`: the symmetry map (#V); `source`: the vertex i.
/// - `regions`: optional masks (#V each) confining the front from i to R and the front from i'
///   to R' (§2.2); `None` propagates on the whole mesh.
/// - `ws`: two reusable workspaces.
///
/// Errors: a source out of range or masks of the wrong length. Cost: two fast marchings, one
/// when i = i'.
pub fn symmetric_distance(
    mesh: &TriMesh,
    geom: &FmmGeometry,
    partner: &[u32],
    source: u32,
    regions: Option<(&[bool], &[bool])>,
    ws: &mut [Workspace; 2],
) -> Result<Vec<f64>, GeodesicError> {
    let mirror = partner.get(source as usize).copied().unwrap_or(source);
    let [ws_a, ws_b] = ws;
    let opts = |mask| FmmOptions {
        mask,
        ..FmmOptions::default()
    };
    fast_marching(
        mesh,
        geom,
        &[Source::at(source)],
        &opts(regions.map(|r| r.0)),
        ws_a,
    )?;
    let b = if mirror == source && regions.is_none() {
        ws_a.distances()
    } else {
        fast_marching(
            mesh,
            geom,
            &[Source::at(mirror)],
            &opts(regions.map(|r| r.1)),
            ws_b,
        )?;
        ws_b.distances()
    };
    let a = ws_a.distances();
    Ok((0..mesh.n_vertices())
        .map(|j| {
            let (x, y) = (a[j], b[partner[j] as usize]);
            (x * x + y * y).sqrt()
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geodesic::geodesic_distances;
    use crate::shapes::{creature, posed_creature};

    fn workspaces(n: usize) -> [Workspace; 2] {
        [Workspace::new(n), Workspace::new(n)]
    }

    #[test]
    fn exact_mirror_mesh_gives_sqrt2_times_geodesic() {
        let c = creature(0);
        let geom = FmmGeometry::new(&c.mesh);
        let mut ws = workspaces(c.mesh.n_vertices());
        let d = symmetric_distance(&c.mesh, &geom, &c.symmetry, 17, None, &mut ws).expect("runs");
        let g = geodesic_distances(&c.mesh, &[17]).expect("runs");
        for (j, (dj, gj)) in d.iter().zip(&g).enumerate() {
            let want = std::f64::consts::SQRT_2 * gj;
            // Mirrored fronts agree up to the single-precision corner geometry of the solver.
            assert!(
                (dj - want).abs() <= 1e-6 * want.max(1.0),
                "vertex {j}: {dj} vs {want}"
            );
        }
    }

    #[test]
    fn symmetric_by_construction_on_a_posed_mesh() {
        // D̃(i, j) = D̃(i', j') exactly even when the pose breaks the extrinsic symmetry.
        let c = posed_creature(0, 1.0);
        let geom = FmmGeometry::new(&c.mesh);
        let mut ws = workspaces(c.mesh.n_vertices());
        let i = 40u32;
        let ip = c.symmetry[i as usize];
        assert_ne!(i, ip);
        let d = symmetric_distance(&c.mesh, &geom, &c.symmetry, i, None, &mut ws).expect("runs");
        let dp = symmetric_distance(&c.mesh, &geom, &c.symmetry, ip, None, &mut ws).expect("runs");
        for j in 0..c.mesh.n_vertices() {
            assert_eq!(d[j], dp[c.symmetry[j] as usize], "vertex {j}");
        }
    }

    #[test]
    fn confined_fronts_stay_in_their_regions() {
        let c = creature(0);
        let geom = FmmGeometry::new(&c.mesh);
        let n = c.mesh.n_vertices();
        let side: Vec<bool> = c.mesh.positions().iter().map(|p| p[0] >= 0.0).collect();
        let other: Vec<bool> = c.mesh.positions().iter().map(|p| p[0] <= 0.0).collect();
        let i = (0..n as u32)
            .find(|&v| c.mesh.position(v)[0] > 0.1)
            .expect("a right vertex");
        let mut ws = workspaces(n);
        let d = symmetric_distance(
            &c.mesh,
            &geom,
            &c.symmetry,
            i,
            Some((&side, &other)),
            &mut ws,
        )
        .expect("runs");
        for j in 0..n {
            assert_eq!(d[j].is_finite(), side[j], "vertex {j}");
        }
    }
}
