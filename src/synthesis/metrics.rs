//! Quality measures of a synthesized texture (paper §6.2, Fig. 8, made quantitative): imported
//! detail as high-frequency energy, visible seams as low-pass gradient disagreement across the
//! boundaries between gradient sources, and fidelity as the low-pass difference to the target.
//!
//! - High-frequency energy of f: ∫ |Δf|² / area = Σ_i (L f)_i² / a_i / Σ_i a_i with the cotangent
//!   Laplacian L and the vertex areas a_i, averaged over the three channels.
//! - Low pass at length scale ℓ: u minimising Σ_t A_t |∇u|² + ℓ⁻² Σ_i a_i (u_i − f_i)², the
//!   screened Poisson equation with zero guidance (an implicit heat step of time ℓ²), solved by
//!   the shared solver of [`crate::poisson`].
//! - Seam disagreement: over the mesh edges between two faces whose gradients come from
//!   different subjects A and B, Σ (A_t |∇ū_A − ∇ū_B|²_t + A_u |∇ū_A − ∇ū_B|²_u) / 2 · ℓ² / area
//!   with ū the low-passed subject textures: the large-scale colour change that one side has
//!   and the other lacks, which Poisson blending can only spread out (a constant offset it
//!   removes, a kink it cannot). Summed, not averaged, so fewer seams also count.

use super::texture::Texture;
use crate::mesh::NONE;
use crate::poisson::{screened_poisson, CgOptions, ScreenedPoisson};
use crate::TriMesh;
use rayon::prelude::*;
use serde::Serialize;
use sprs::CsMat;

/// ∫ |Δf|² / area averaged over the channels of `tex` (#V), with `laplacian` the cotangent
/// Laplacian (#V × #V) and `mass` the vertex areas (#V). Vertices of zero area are skipped.
/// Units colour² / length⁴. Cost O(nnz(L)).
pub fn high_frequency_energy(laplacian: &CsMat<f64>, mass: &[f64], tex: &Texture) -> f64 {
    let area: f64 = mass.iter().sum();
    if area <= 0.0 {
        return 0.0;
    }
    let mut total = 0.0;
    for f in &tex.channels {
        for (i, row) in laplacian.outer_iterator().enumerate() {
            if mass[i] <= 0.0 {
                continue;
            }
            let lf: f64 = row.iter().map(|(j, w)| w * f[j]).sum();
            total += lf * lf / mass[i];
        }
    }
    total / (3.0 * area)
}

/// The low pass of `f` (#V) at length scale ℓ (see the module doc); `system` must be
/// `op.system(ℓ⁻²)`. Cost: one conjugate-gradient solve (well conditioned for ℓ of a few
/// edge lengths or more).
pub fn low_pass(
    op: &ScreenedPoisson,
    system: &CsMat<f64>,
    scale: f64,
    f: &[f64],
    cg: &CgOptions,
) -> Vec<f64> {
    let zero = vec![[0.0; 3]; op.gradients().n_faces()];
    screened_poisson(op, system, &zero, f, 1.0 / (scale * scale), cg).0
}

/// Root-mean-square (area-weighted, over the three channels) of the low pass at scale `scale`
/// of `a − b` (textures of #V); `system` is `op.system(scale⁻²)`, `mass` the vertex areas.
/// Colour units. Cost: three solves, in parallel.
pub fn low_pass_difference(
    op: &ScreenedPoisson,
    system: &CsMat<f64>,
    scale: f64,
    mass: &[f64],
    a: &Texture,
    b: &Texture,
    cg: &CgOptions,
) -> f64 {
    let area: f64 = mass.iter().sum();
    let sum: f64 = (0..3)
        .into_par_iter()
        .map(|c| {
            let d: Vec<f64> = a.channels[c]
                .iter()
                .zip(&b.channels[c])
                .map(|(x, y)| x - y)
                .collect();
            let u = low_pass(op, system, scale, &d, cg);
            u.iter().zip(mass).map(|(u, m)| m * u * u).sum::<f64>()
        })
        .sum();
    if area > 0.0 {
        (sum / (3.0 * area)).sqrt()
    } else {
        0.0
    }
}

/// Seams between gradient sources and their disagreement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeamReport {
    /// Mesh edges between faces whose gradients come from different subjects.
    pub seam_edges: usize,
    /// The seam disagreement of the module doc (colour², dimensionless per unit area).
    pub disagreement: f64,
}

/// The seams of `face_subject` (#F subject indices into `textures`, `u32::MAX` for none) and
/// their disagreement at low-pass scale `scale` (`system` = `op.system(scale⁻²)`), see the
/// module doc. Cost: a low pass of every channel of every subject used, in parallel, then
/// O(#F).
pub fn seam_disagreement(
    mesh: &TriMesh,
    op: &ScreenedPoisson,
    system: &CsMat<f64>,
    scale: f64,
    textures: &[Texture],
    face_subject: &[u32],
    cg: &CgOptions,
) -> SeamReport {
    let mut used: Vec<u32> = face_subject
        .iter()
        .copied()
        .filter(|s| *s != u32::MAX)
        .collect();
    used.sort_unstable();
    used.dedup();
    // Low-passed gradients of each used subject and channel: slot of subject s is its rank.
    let jobs: Vec<(usize, usize)> = used
        .iter()
        .flat_map(|&s| (0..3).map(move |c| (s as usize, c)))
        .collect();
    let grads: Vec<Vec<[f64; 3]>> = jobs
        .par_iter()
        .map(|&(s, c)| {
            let u = low_pass(op, system, scale, &textures[s].channels[c], cg);
            op.gradients().gradient(&u)
        })
        .collect();
    let slot = |s: u32| used.binary_search(&s).ok();
    let areas = mesh.face_areas();
    let diff = |a: usize, b: usize, t: usize| -> f64 {
        (0..3)
            .map(|c| {
                let (ga, gb) = (grads[3 * a + c][t], grads[3 * b + c][t]);
                (0..3).map(|k| (ga[k] - gb[k]).powi(2)).sum::<f64>()
            })
            .sum::<f64>()
    };
    let mut seam_edges = 0;
    let mut total = 0.0;
    for (t, nb) in mesh.face_neighbors().iter().enumerate() {
        for &u in nb {
            if u == NONE || (u as usize) <= t {
                continue;
            }
            let u = u as usize;
            let (Some(a), Some(b)) = (slot(face_subject[t]), slot(face_subject[u])) else {
                continue;
            };
            if a == b {
                continue;
            }
            seam_edges += 1;
            total += 0.5 * (areas[t] * diff(a, b, t) + areas[u] * diff(a, b, u));
        }
    }
    let area: f64 = areas.iter().sum();
    SeamReport {
        seam_edges,
        disagreement: if area > 0.0 {
            total * scale * scale / area
        } else {
            0.0
        },
    }
}
