//! Errors of the geodesic solvers (paper §2.2): bad sources, targets or option arrays.
//!
//! Every variant names the offending element and the size it was checked against. Disconnected
//! components and unreachable vertices are not errors: they get `+inf`.

/// An invalid argument to [`crate::geodesic::fast_marching()`] or its helpers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeodesicError {
    /// A source refers to a vertex that does not exist.
    #[error("source {source_index} is vertex {vertex}, but the mesh has {n_vertices} vertices")]
    SourceOutOfRange {
        /// Position of the source in the `sources` slice.
        source_index: usize,
        /// The offending vertex index.
        vertex: u32,
        /// Number of vertices in the mesh.
        n_vertices: usize,
    },
    /// A source's initial distance is negative, NaN or infinite.
    #[error("source {source_index} (vertex {vertex}) has initial distance {distance}; it must be finite and >= 0")]
    BadSourceDistance {
        /// Position of the source in the `sources` slice.
        source_index: usize,
        /// The source's vertex.
        vertex: u32,
        /// The offending initial distance.
        distance: f64,
    },
    /// A target refers to a vertex that does not exist.
    #[error("target {target_index} is vertex {vertex}, but the mesh has {n_vertices} vertices")]
    TargetOutOfRange {
        /// Position of the target in the `targets` slice.
        target_index: usize,
        /// The offending vertex index.
        vertex: u32,
        /// Number of vertices in the mesh.
        n_vertices: usize,
    },
    /// A per-vertex option array (mask, upper bound, pair bound, pruning) has the wrong length.
    #[error("{what} has {len} entries, but the mesh has {n_vertices} vertices")]
    LengthMismatch {
        /// Which array ("mask", "upper_bound", "pair_bound cap", ..., "prune").
        what: &'static str,
        /// Its length.
        len: usize,
        /// Number of vertices in the mesh.
        n_vertices: usize,
    },
    /// The precomputed [`crate::geodesic::FmmGeometry`] was built for another mesh.
    #[error("fast-marching geometry was built for {geom_vertices} vertices and {geom_faces} faces, but the mesh has {n_vertices} and {n_faces}")]
    GeometryMismatch {
        /// Vertex count the geometry was built for.
        geom_vertices: usize,
        /// Face count the geometry was built for.
        geom_faces: usize,
        /// Vertex count of the mesh passed in.
        n_vertices: usize,
        /// Face count of the mesh passed in.
        n_faces: usize,
    },
}
