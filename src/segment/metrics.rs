//! Segmentation quality measures of paper §5.1: size uniformity SU (eq 11) and segmentation
//! symmetry SS (eq 12). Both are returned as fractions (multiply by 100 for the paper's %).

use super::sets::IndexSets;
use crate::mesh::TriMesh;

/// Patch sizes: the total area of the faces whose three vertices all belong to the patch
/// (eq 11's "sum of areas for all faces contained within the patch"), one per set.
/// Cost O(Σ patch sizes × vertex degree).
pub fn patch_areas(mesh: &TriMesh, patches: &IndexSets) -> Vec<f64> {
    let mut inside = vec![false; mesh.n_vertices()];
    let tris = mesh.triangles();
    let areas = mesh.face_areas();
    patches
        .iter()
        .map(|set| {
            for &v in set {
                inside[v as usize] = true;
            }
            let mut total = 0.0;
            for &v in set {
                for &f in mesh.vertex_faces(v) {
                    let t = tris[f as usize];
                    // Count each face once: from its first corner.
                    if t[0] == v && t.iter().all(|&w| inside[w as usize]) {
                        total += areas[f as usize];
                    }
                }
            }
            for &v in set {
                inside[v as usize] = false;
            }
            total
        })
        .collect()
}

/// Size uniformity SU (eq 11): the population standard deviation of the patch sizes divided
/// by their mean and by √(M − 1). 0 for identical sizes, 1 when all patches but one are
/// empty; 0 for M ≤ 1 or when every patch is empty.
pub fn size_uniformity(mesh: &TriMesh, patches: &IndexSets) -> f64 {
    uniformity_of(&patch_areas(mesh, patches))
}

/// SU of given patch sizes (eq 11).
pub fn uniformity_of(sizes: &[f64]) -> f64 {
    let m = sizes.len();
    if m <= 1 {
        return 0.0;
    }
    let mean = sizes.iter().sum::<f64>() / m as f64;
    if mean <= 0.0 {
        return 0.0;
    }
    let var = sizes.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / m as f64;
    var.sqrt() / mean / ((m - 1) as f64).sqrt()
}

/// Segmentation symmetry SS (eq 12): the fraction of the `n_vertices` vertices i that belong to
/// some patch P_k while i' is not in the paired patch P_pair(k). `pair_of` (#patches) gives
/// each patch's pair (the patch whose centre is its centre's mirror), `partner` (#V) the
/// vertex symmetry. 0 for a perfectly symmetric segmentation. Cost O(Σ patch sizes).
pub fn segmentation_symmetry(patches: &IndexSets, pair_of: &[u32], partner: &[u32]) -> f64 {
    let n = partner.len();
    if n == 0 {
        return 0.0;
    }
    let mut mirrored = vec![false; n];
    let mut violating = vec![false; n];
    for (k, set) in patches.iter().enumerate() {
        let paired = patches.set(pair_of[k] as usize);
        for &v in paired {
            mirrored[partner[v as usize] as usize] = true;
        }
        for &v in set {
            if !mirrored[v as usize] {
                violating[v as usize] = true;
            }
        }
        for &v in paired {
            mirrored[partner[v as usize] as usize] = false;
        }
    }
    violating.iter().filter(|&&b| b).count() as f64 / n as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::grid_plane;

    #[test]
    fn su_worst_and_best_cases() {
        assert_eq!(uniformity_of(&[2.0, 2.0, 2.0]), 0.0);
        assert!((uniformity_of(&[5.0, 0.0, 0.0, 0.0]) - 1.0).abs() < 1e-15);
        // sizes 1 and 3: mean 2, population stdev 1, M − 1 = 1 → 0.5.
        assert!((uniformity_of(&[1.0, 3.0]) - 0.5).abs() < 1e-15);
        assert_eq!(uniformity_of(&[4.0]), 0.0);
    }

    #[test]
    fn patch_area_counts_only_faces_inside() {
        // 2×1 grid of unit squares: vertices 0 1 2 / 3 4 5; faces of the left square are
        // inside {0, 1, 3, 4}.
        let g = grid_plane(2, 1, 2.0, 1.0);
        let sets = IndexSets::from_pairs(2, vec![(0, 0), (0, 1), (0, 3), (0, 4), (1, 1), (1, 2)]);
        let a = patch_areas(&g, &sets);
        assert!((a[0] - 1.0).abs() < 1e-15);
        assert_eq!(a[1], 0.0);
    }

    #[test]
    fn ss_counts_vertices_whose_mirror_is_missing() {
        // Four vertices, mirror 0↔1, 2↔3; patches 0 and 1 are a pair.
        let partner = [1, 0, 3, 2];
        let sym = IndexSets::from_pairs(2, vec![(0, 0), (0, 2), (1, 1), (1, 3)]);
        assert_eq!(segmentation_symmetry(&sym, &[1, 0], &partner), 0.0);
        // Patch 0 grows to vertex 3 but patch 1 does not grow to 2: vertex 3 violates.
        let asym = IndexSets::from_pairs(2, vec![(0, 0), (0, 2), (0, 3), (1, 1), (1, 3)]);
        assert_eq!(segmentation_symmetry(&asym, &[1, 0], &partner), 0.25);
    }
}
