//! FPS-NS, the naive symmetric adaptation of classical FPS that paper §5.2 compares with: keep
//! one half of the mesh (self-symmetric vertices retained, see [`super::half`]), segment that
//! half by classical geodesic FPS with its Voronoi patches, and copy the segmentation to the
//! discarded half through the symmetry map.
//!
//! The half is the sub-mesh of the faces whose three vertices are kept. Its number of samples
//! is the shortest FPS prefix whose copy reaches M patches: a sample on the symmetry line
//! gives one self-symmetric patch, any other sample a pair. A kept vertex outside the sub-mesh
//! (all its faces straddle the line) takes the patch of a kept neighbour, so the result is
//! exactly mirror-symmetric on proper pairs.

use super::half::{symmetric_half, HalfSide};
use crate::geodesic::FmmGeometry;
use crate::mesh::{TriMesh, NONE};
use crate::segment::{
    symmetric_fps, FpsOptions, FrontStats, IndexSets, Patches, Sampling, SegmentError,
};

/// FPS-NS patches of one half and the cost of computing them.
#[derive(Debug, Clone, PartialEq)]
pub struct HalfSegmentation {
    /// The patches on the whole mesh (pairs by construction: the copy of a patch is its pair).
    pub patches: Patches,
    /// Samples drawn on the half (distinct FPS samples; each off-line one gives two patches).
    pub half_samples: usize,
    /// Fronts run (sampling on the half, twice: the prefix search and the final run).
    pub stats: FrontStats,
}

/// FPS-NS (paper §5.2) on the half `side` of `mesh` under the involution `partner` (#V), with
/// about `opts.n_samples` = M patches in total (at least M, at most M + 1), random start
/// `opts.seed`. `geom`: `FmmGeometry::new(mesh)`.
///
/// Errors: M = 0, a map of the wrong length, a keypoint out of range (keypoints in
/// `opts.seeds` must lie on the kept half, else they are dropped), or a fast-marching failure.
/// Cost: two full fast marchings for the half, plus two classical FPS runs on about #V/2
/// vertices.
pub fn fps_ns(
    mesh: &TriMesh,
    geom: &FmmGeometry,
    partner: &[u32],
    side: HalfSide,
    opts: &FpsOptions,
) -> Result<HalfSegmentation, SegmentError> {
    let n = mesh.n_vertices();
    if partner.len() != n {
        return Err(SegmentError::SymmetryMismatch {
            map: partner.len(),
            n_vertices: n,
        });
    }
    if opts.n_samples == 0 {
        return Err(SegmentError::NoPatches);
    }
    let kept = symmetric_half(mesh, geom, partner, side)?;
    let Some(sub) = SubMesh::new(mesh, &kept) else {
        return Err(SegmentError::NoPatches);
    };
    let sub_geom = FmmGeometry::new(&sub.mesh);
    let identity: Vec<u32> = (0..sub.mesh.n_vertices() as u32).collect();
    let mut sub_opts = opts.clone();
    sub_opts.seeds = opts
        .seeds
        .iter()
        .filter_map(|&s| sub.new_index.get(s as usize).copied())
        .filter(|&s| s != NONE)
        .collect();
    let mut stats = FrontStats::default();
    let first = symmetric_fps(&sub.mesh, &sub_geom, &identity, &sub_opts, &mut |_| {})?;
    add_stats(&mut stats, &first);
    let k = prefix_len(&first.centres, &sub.old_index, partner, opts.n_samples);
    let sampling = if k == first.centres.len() {
        first
    } else {
        sub_opts.n_samples = k;
        let s = symmetric_fps(&sub.mesh, &sub_geom, &identity, &sub_opts, &mut |_| {})?;
        add_stats(&mut stats, &s);
        s
    };
    let patches = copy_to_mirror(mesh, partner, &kept, &sub, &sampling);
    Ok(HalfSegmentation {
        patches,
        half_samples: sampling.centres.len(),
        stats,
    })
}

fn add_stats(stats: &mut FrontStats, s: &Sampling) {
    stats.add(s.stats.sampling);
    stats.add(s.stats.pairwise);
}

/// The shortest prefix of `centres` (sub-mesh indices) whose mirrored copy has ≥ `m` patches.
fn prefix_len(centres: &[u32], old_index: &[u32], partner: &[u32], m: usize) -> usize {
    let mut total = 0;
    for (k, &c) in centres.iter().enumerate() {
        let v = old_index[c as usize];
        total += if partner[v as usize] == v { 1 } else { 2 };
        if total >= m {
            return k + 1;
        }
    }
    centres.len()
}

/// The sub-mesh induced by kept vertices: the faces whose three vertices are kept, with the
/// vertices they use renumbered in increasing order.
pub struct SubMesh {
    /// The sub-mesh.
    pub mesh: TriMesh,
    /// Original vertex of each sub-mesh vertex.
    pub old_index: Vec<u32>,
    /// Sub-mesh vertex of each original vertex, [`NONE`] when not used.
    pub new_index: Vec<u32>,
}

impl SubMesh {
    /// The sub-mesh of `mesh` on the faces whose vertices are all `kept` (#V flags); `None`
    /// when no face qualifies. Cost O(#V + #F) plus the topology of the sub-mesh.
    pub fn new(mesh: &TriMesh, kept: &[bool]) -> Option<SubMesh> {
        let faces: Vec<[u32; 3]> = mesh
            .triangles()
            .iter()
            .filter(|t| t.iter().all(|&v| kept[v as usize]))
            .copied()
            .collect();
        let mut new_index = vec![NONE; mesh.n_vertices()];
        for t in &faces {
            for &v in t {
                new_index[v as usize] = 0;
            }
        }
        let mut old_index = Vec::new();
        for (v, slot) in new_index.iter_mut().enumerate() {
            if *slot == 0 {
                *slot = old_index.len() as u32;
                old_index.push(v as u32);
            }
        }
        let positions = old_index.iter().map(|&v| mesh.position(v)).collect();
        let triangles = faces
            .iter()
            .map(|t| t.map(|v| new_index[v as usize]))
            .collect();
        let mesh = TriMesh::new(positions, triangles).ok()?;
        Some(SubMesh {
            mesh,
            old_index,
            new_index,
        })
    }
}

/// Copies the Voronoi patches of the half to the other half: sample k becomes patch p_k (and,
/// off the line, its mirror q_k), kept vertex v of sample k joins p_k and v' joins q_k.
fn copy_to_mirror(
    mesh: &TriMesh,
    partner: &[u32],
    kept: &[bool],
    sub: &SubMesh,
    sampling: &Sampling,
) -> Patches {
    let mut centres = Vec::new();
    let mut pair_of = Vec::new();
    let mut first_of = Vec::with_capacity(sampling.centres.len());
    for &c in &sampling.centres {
        let v = sub.old_index[c as usize];
        let k = centres.len() as u32;
        first_of.push(k);
        centres.push(v);
        if partner[v as usize] == v {
            pair_of.push(k);
        } else {
            centres.push(partner[v as usize]);
            pair_of.extend_from_slice(&[k + 1, k]);
        }
    }
    let half_label = fill_labels(mesh, kept, sub, &sampling.labels);
    let mut pairs = Vec::with_capacity(mesh.n_vertices() + 64);
    for (v, &l) in half_label.iter().enumerate() {
        if l == NONE || !kept[v] {
            continue;
        }
        let p = first_of[l as usize];
        let q = pair_of[p as usize];
        pairs.push((p, v as u32));
        pairs.push((q, partner[v]));
    }
    let members = IndexSets::from_pairs(centres.len(), pairs);
    let neighbors = dual_graph(mesh, &members);
    Patches {
        centres,
        pair_of,
        members,
        neighbors,
    }
}

/// Half-sample label of every kept vertex: from the sub-mesh, else (kept vertices outside it)
/// from a labelled kept neighbour, breadth-first; [`NONE`] elsewhere.
fn fill_labels(mesh: &TriMesh, kept: &[bool], sub: &SubMesh, sub_labels: &[u32]) -> Vec<u32> {
    let mut label = vec![NONE; mesh.n_vertices()];
    for (s, &v) in sub.old_index.iter().enumerate() {
        label[v as usize] = sub_labels[s];
    }
    let mut pending: Vec<u32> = (0..mesh.n_vertices() as u32)
        .filter(|&v| kept[v as usize] && label[v as usize] == NONE)
        .collect();
    while !pending.is_empty() {
        let mut assigned = Vec::new();
        for &v in &pending {
            let from = mesh
                .vertex_neighbors(v)
                .iter()
                .find(|&&w| kept[w as usize] && label[w as usize] != NONE);
            if let Some(&w) = from {
                assigned.push((v, label[w as usize]));
            }
        }
        if assigned.is_empty() {
            break;
        }
        for &(v, l) in &assigned {
            label[v as usize] = l;
        }
        pending.retain(|&v| label[v as usize] == NONE);
    }
    label
}

/// Dual graph of vertex sets: m–n are neighbours when a mesh edge joins a vertex of each (or a
/// vertex lies in both). Cost O(#E × memberships per vertex²).
pub fn dual_graph(mesh: &TriMesh, members: &IndexSets) -> IndexSets {
    let of_vertex = members.transpose(mesh.n_vertices());
    let mut links = Vec::new();
    for &[a, b] in mesh.edges() {
        for &x in of_vertex.set(a as usize) {
            for &y in of_vertex.set(b as usize) {
                if x != y {
                    links.push((x, y));
                    links.push((y, x));
                }
            }
        }
    }
    for v in 0..mesh.n_vertices() {
        let ps = of_vertex.set(v);
        for &x in ps {
            for &y in ps {
                if x != y {
                    links.push((x, y));
                }
            }
        }
    }
    IndexSets::from_pairs(members.len(), links)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segment::{segmentation_symmetry, size_uniformity};
    use crate::shapes::creature;

    #[test]
    fn fps_ns_is_exactly_symmetric_and_covers_the_mesh() {
        let c = creature(1);
        let geom = FmmGeometry::new(&c.mesh);
        for side in [HalfSide::Seed, HalfSide::Mirror] {
            let opts = FpsOptions {
                n_samples: 20,
                ..FpsOptions::default()
            };
            let r = fps_ns(&c.mesh, &geom, &c.symmetry, side, &opts).unwrap();
            let p = &r.patches;
            assert!(p.len() == 20 || p.len() == 21, "{} patches", p.len());
            assert!(r.half_samples >= 10 && r.half_samples < 20);
            // The copy of every patch is its pair: SS is exactly 0.
            assert_eq!(
                segmentation_symmetry(&p.members, &p.pair_of, &c.symmetry),
                0.0
            );
            for (k, &pk) in p.pair_of.iter().enumerate() {
                assert_eq!(p.centres[pk as usize], c.symmetry[p.centres[k] as usize]);
            }
            // Every vertex is in a patch.
            let of_vertex = p.members.transpose(c.mesh.n_vertices());
            assert!((0..c.mesh.n_vertices()).all(|v| !of_vertex.set(v).is_empty()));
            let su = size_uniformity(&c.mesh, &p.members);
            assert!(su > 0.0 && su < 0.2, "SU {su}");
        }
    }

    #[test]
    fn prefix_counts_line_samples_once() {
        // Vertices 0 and 1 are self-symmetric, 2↔3.
        let partner = [0, 1, 3, 2];
        let old = [0, 1, 2, 3];
        assert_eq!(prefix_len(&[2, 0, 1], &old, &partner, 3), 2);
        assert_eq!(prefix_len(&[0, 1, 2], &old, &partner, 3), 3);
        assert_eq!(prefix_len(&[0, 1], &old, &partner, 5), 2);
    }

    #[test]
    fn sub_mesh_keeps_faces_with_all_vertices_kept() {
        let g = crate::shapes::grid_plane(2, 1, 2.0, 1.0);
        // Keep the left square: vertices 0 1 3 4.
        let kept = [true, true, false, true, true, false];
        let s = SubMesh::new(&g, &kept).unwrap();
        assert_eq!(s.mesh.n_faces(), 2);
        assert_eq!(s.old_index, vec![0, 1, 3, 4]);
        assert_eq!(s.new_index[2], NONE);
    }
}
