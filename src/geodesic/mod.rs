//! Geodesic distances on triangle meshes by fast marching (paper §2.2), with the front controls
//! the segmentation needs (§3.2–3.3 confinement and early abandon, §4.2 patch growing).
//!
//! - [`fast_marching()`]: the solver, with labelled multi-source fronts, mask, distance cap,
//!   targets and per-vertex upper bound, writing into a reusable [`Workspace`].
//! - [`FmmGeometry`]: per-mesh precomputation (corner frames, obtuse-corner unfolding).
//! - [`UpdateRule`]: circular (virtual point source, default) or planar triangle update.
//! - [`geodesic_distances`]: one-call convenience.

pub mod error;
pub mod fast_marching;
pub mod geometry;
pub mod heap;
pub mod unfold;
pub mod update;
pub mod workspace;

pub use error::GeodesicError;
pub use fast_marching::{fast_marching, FmmOptions, FmmStats, PairBound, Prune, Remaining, Source};
pub use geometry::FmmGeometry;
pub use update::UpdateRule;
pub use workspace::Workspace;

use crate::mesh::TriMesh;

/// Geodesic distance from the nearest of the vertices `sources` (initial distance 0) to every
/// vertex of `mesh`, #V in mesh units, `+inf` on components without a source. Builds the
/// geometry and a workspace for one call; reuse [`FmmGeometry`] and [`Workspace`] with
/// [`fast_marching()`] for repeated calls. Errors: a source out of range.
/// Cost O(#F) setup plus O(#V log #V).
pub fn geodesic_distances(mesh: &TriMesh, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
    let geom = FmmGeometry::new(mesh);
    let mut ws = Workspace::new(mesh.n_vertices());
    let sources: Vec<Source> = sources.iter().map(|&v| Source::at(v)).collect();
    fast_marching(mesh, &geom, &sources, &FmmOptions::default(), &mut ws)?;
    Ok(ws.distances().to_vec())
}
