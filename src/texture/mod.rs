//! Multi-view texture stitching with uniform overlapping patches and a screened Poisson blend
//! (paper §6.1).
//!
//! A mesh is seen by several calibrated views that disagree in exposure, lighting, specularity
//! and registration; the pipeline samples each view on the vertices ([`views`]), segments the
//! mesh into uniform overlapping patches without symmetry ([`crate::segment`]), chooses views per
//! patch by mean viewing angle, with a resolution floor against grazing views and optionally
//! a photo-consistency check ([`selection`], [`consistency`]), and blends the selected
//! textures by a screened Poisson equation whose face gradients are the patch textures'
//! mean, scaled by their agreement ([`stitch()`]). [`pipeline`] chains the
//! stages, after per-view exposure compensation ([`exposure`]); [`cameras`] reads calibrations, [`synthetic`] makes views with a known texture,
//! [`metrics`] scores results and [`atlas`] bakes per-vertex colours into a UV texture image;
//! [`outputs`], [`textured`] (atlases, OBJ and MTL) and [`report`] assemble the output files
//! and tables in memory.

pub mod atlas;
pub mod cameras;
pub mod colmap;
pub mod consistency;
pub mod distortion;
pub mod error;
pub mod exposure;
pub mod image_file;
pub mod metrics;
pub mod outputs;
pub mod pipeline;
pub mod report;
pub mod selection;
pub mod stitch;
pub mod synthetic;
pub mod textured;
pub mod views;

pub use cameras::{read_views, ViewSpec};
pub use consistency::Consistency;
pub use error::TextureError;
pub use pipeline::{prepare, PipelineOptions, Prepared};
pub use selection::{select_views, select_views_with, Selection};
pub use stitch::{stitch, GradientRule, Method, StitchInputs, StitchOptions, Stitched};
pub use views::{sample_view, sample_views, SampleOptions, ViewImage, ViewSamples};
