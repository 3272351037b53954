//! A serialisable report of a segmentation (`patches.json`): per patch its centre, pair,
//! self-symmetry, neighbours, core and grown members and thresholds, and the scores, timings
//! and front counts of the run (paper §5.1 measures, §3.2–4.2 costs).

use super::pairwise::PairwiseStats;
use super::pipeline::Segmentation;
use super::FrontStats;
use serde::Serialize;

/// One patch of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PatchReport {
    /// Patch index.
    pub id: usize,
    /// Centre vertex.
    pub centre: u32,
    /// Paired patch.
    pub pair: u32,
    /// Whether the patch is its own pair.
    pub self_symmetric: bool,
    /// Neighbouring patches (mirror-closed dual graph).
    pub neighbors: Vec<u32>,
    /// Growing threshold d̃_mn towards each neighbour, aligned with `neighbors` (eq 8).
    pub thresholds: Vec<f64>,
    /// Core members P_m.
    pub core: Vec<u32>,
    /// Grown members Q_m.
    pub grown: Vec<u32>,
}

/// Front counts per stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct FrontReport {
    /// Fronts updating D̃_l during sampling.
    pub sampling: FrontStats,
    /// Fronts computing pairwise distances D̃0.
    pub pairwise: FrontStats,
    /// Fronts of the growing stage.
    pub growing: FrontStats,
    /// How the pairwise distances were resolved.
    pub pairwise_counts: PairwiseStats,
}

/// The report of a whole segmentation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentReport {
    /// Number of patches.
    pub n_patches: usize,
    /// Random vertex of the random start, if any.
    pub random_start: Option<u32>,
    /// SU of the core patches, in % (eq 11).
    pub su_core_percent: f64,
    /// SU of the grown patches, in %.
    pub su_grown_percent: f64,
    /// SS of the core patches, in % (eq 12).
    pub ss_core_percent: f64,
    /// SS of the grown patches, in %.
    pub ss_grown_percent: f64,
    /// Seconds per stage, by stage name.
    pub timings: std::collections::BTreeMap<String, f64>,
    /// Front counts.
    pub fronts: FrontReport,
    /// The patches.
    pub patches: Vec<PatchReport>,
}

/// Builds the report of `seg`. Cost O(M + total membership).
pub fn report(seg: &Segmentation) -> SegmentReport {
    let p = &seg.patches;
    let patches = (0..p.len())
        .map(|m| {
            let start = p.neighbors.offset(m);
            let nb = p.neighbors.set(m);
            PatchReport {
                id: m,
                centre: p.centres[m],
                pair: p.pair_of[m],
                self_symmetric: p.is_self_symmetric(m),
                neighbors: nb.to_vec(),
                thresholds: seg.grown.thresholds[start..start + nb.len()].to_vec(),
                core: p.members.set(m).to_vec(),
                grown: seg.grown.members.set(m).to_vec(),
            }
        })
        .collect();
    let s = &seg.sampling.stats;
    SegmentReport {
        n_patches: p.len(),
        random_start: seg.sampling.random_start,
        su_core_percent: 100.0 * seg.su_core,
        su_grown_percent: 100.0 * seg.su_grown,
        ss_core_percent: 100.0 * seg.ss_core,
        ss_grown_percent: 100.0 * seg.ss_grown,
        timings: seg.timings.stages().iter().cloned().collect(),
        fronts: FrontReport {
            sampling: s.sampling,
            pairwise: s.pairwise,
            growing: seg.grown.stats,
            pairwise_counts: s.pairwise_counts,
        },
        patches,
    }
}
