//! Fast-marching calls with the segmentation's bookkeeping: one place that runs a front and
//! counts fronts and visited vertices, so every stage can report its cost (paper §3.2–3.3, §4.2
//! are all about how many fronts are run and how far they go).

use crate::geodesic::{fast_marching, FmmGeometry, FmmOptions, GeodesicError, Source, Workspace};
use crate::mesh::TriMesh;
use serde::Serialize;

/// Counts of fast-marching fronts run by a stage and the vertices they visited.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct FrontStats {
    /// Fronts propagated.
    pub fronts: usize,
    /// Vertices given a tentative distance, summed over the fronts.
    pub visited: usize,
}

impl FrontStats {
    /// Component-wise sum.
    pub fn add(&mut self, other: FrontStats) {
        self.fronts += other.fronts;
        self.visited += other.visited;
    }
}

/// The mesh and its fast-marching geometry, with the counters of the fronts run on them.
pub(crate) struct Marcher<'a> {
    pub mesh: &'a TriMesh,
    pub geom: &'a FmmGeometry,
    pub stats: FrontStats,
}

impl<'a> Marcher<'a> {
    pub fn new(mesh: &'a TriMesh, geom: &'a FmmGeometry) -> Marcher<'a> {
        Marcher {
            mesh,
            geom,
            stats: FrontStats::default(),
        }
    }

    /// Runs one front from `sources` with `opts` into `ws` and counts it.
    pub fn run(
        &mut self,
        sources: &[Source],
        opts: &FmmOptions,
        ws: &mut Workspace,
    ) -> Result<(), GeodesicError> {
        let s = fast_marching(self.mesh, self.geom, sources, opts, ws)?;
        self.stats.fronts += 1;
        self.stats.visited += s.visited;
        Ok(())
    }

    /// Distance from `from` to `to` (stopping when `to` is frozen), `+inf` if unreachable
    /// within `max_distance` or the mask.
    pub fn point_to_point(
        &mut self,
        from: u32,
        to: u32,
        base: &FmmOptions,
        ws: &mut Workspace,
    ) -> Result<f64, GeodesicError> {
        let targets = [to];
        let opts = FmmOptions {
            targets: Some(&targets),
            ..*base
        };
        self.run(&[Source::at(from)], &opts, ws)?;
        Ok(ws.distances()[to as usize])
    }
}
