//! Discrete differential operators and the screened Poisson solver shared by texture stitching
//! (paper §6.1) and texture synthesis (§6.2): the cotangent Laplacian and lumped mass matrix of a
//! triangle mesh, per-face gradients of piecewise-linear functions and their divergence, and a
//! preconditioned conjugate-gradient solve of (L + λM) f = b.

pub mod gradient;
pub mod laplacian;
pub mod screened;

pub use gradient::{face_gradients, FaceGradients};
pub use laplacian::{cotangent_laplacian, lumped_mass};
pub use screened::{conjugate_gradient, screened_poisson, CgOptions, CgReport, ScreenedPoisson};
