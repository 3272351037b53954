//! Errors of the evaluation runner: a dataset that cannot be listed or read, named precisely.

use crate::options::OptionError;
use crate::segment::SegmentError;
use crate::spectral::SpectralError;
use crate::symmetry::SymmetryError;
use crate::FileError;
use crate::MeshError;
use std::path::PathBuf;

/// Why an evaluation could not run.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// A file or directory could not be read.
    #[error(transparent)]
    Io(#[from] FileError),
    /// The JSON manifest is malformed.
    #[error("{}: {message}", path.display())]
    Manifest {
        /// The manifest file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The dataset holds no mesh.
    #[error("{}: no mesh files (.off, .obj, .ply, .stl) found", path.display())]
    EmptyDataset {
        /// The directory.
        path: PathBuf,
    },
    /// A mesh file has no symmetry map beside it.
    #[error("{}: its symmetry map {} does not exist", mesh.display(), sym.display())]
    MissingSymmetry {
        /// The mesh file.
        mesh: PathBuf,
        /// The map looked for.
        sym: PathBuf,
    },
    /// A grid option is out of range (checked by [`crate::eval::GridOptions::check`] before
    /// any mesh is read).
    #[error(transparent)]
    Option(#[from] OptionError),
    /// A mesh listed in a JSON manifest does not exist.
    #[error("{}: mesh {} does not exist", manifest.display(), mesh.display())]
    MissingMesh {
        /// The manifest file.
        manifest: PathBuf,
        /// The mesh looked for (resolved against the manifest's directory).
        mesh: PathBuf,
    },
    /// A mesh could not be read.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A symmetry map could not be read or does not fit its mesh.
    #[error("{}: {source}", mesh.display())]
    Symmetry {
        /// The mesh file.
        mesh: PathBuf,
        /// The error.
        source: SymmetryError,
    },
    /// A segmentation failed.
    #[error("{}: {source}", mesh.display())]
    Segment {
        /// The mesh file.
        mesh: PathBuf,
        /// The error.
        source: MethodError,
    },
}

/// Why one method could not segment a mesh.
#[derive(Debug, thiserror::Error)]
pub enum MethodError {
    /// Sampling or growing failed.
    #[error(transparent)]
    Segment(#[from] SegmentError),
    /// The spectral embedding of SFE failed.
    #[error(transparent)]
    Spectral(#[from] SpectralError),
    /// The method cannot be used in that role (a growing method asked to sample, or the
    /// reverse).
    #[error("{method} is not a {role} method")]
    Role {
        /// The method's name.
        method: String,
        /// `sampling` or `growing`.
        role: &'static str,
    },
}
