//! What every parser shares once the syntax is read: fan triangulation of polygons, the
//! repeated-vertex check, capacity limits from the file size, and building the final
//! [`LoadedMesh`] (mesh, attribute check, validation warnings). (Paper §1.4: the mesh K.)

use crate::error::MeshError;
use crate::mesh::{validate, Attributes, LoadedMesh, MeshWarning, TriMesh};
use std::path::Path;

/// Parsed geometry before the mesh is built.
#[derive(Debug, Default)]
pub(crate) struct RawMesh {
    /// #V positions in file order.
    pub positions: Vec<[f64; 3]>,
    /// #F triangles after fan triangulation.
    pub triangles: Vec<[u32; 3]>,
    /// Attributes with the lengths [`Attributes::check`] requires.
    pub attributes: Attributes,
    /// Reader warnings, in the order found.
    pub warnings: Vec<MeshWarning>,
}

impl RawMesh {
    /// Adds a reader warning.
    pub fn warn(&mut self, message: String) {
        self.warnings.push(MeshWarning::Reader(message));
    }
}

/// Builds the [`LoadedMesh`]: [`TriMesh::new`] (errors wrapped with `path`), the attribute
/// lengths check, and [`validate`]'s warnings appended after the reader's.
/// Cost: that of [`TriMesh::new`] and [`validate`].
pub(crate) fn finish(raw: RawMesh, path: &Path) -> Result<LoadedMesh, MeshError> {
    let mesh = TriMesh::new(raw.positions, raw.triangles).map_err(|e| e.in_file(path))?;
    raw.attributes
        .check(mesh.n_vertices(), mesh.n_faces())
        .map_err(|e| e.in_file(path))?;
    let mut warnings = raw.warnings;
    warnings.extend(validate(&mesh));
    Ok(LoadedMesh {
        mesh,
        attributes: raw.attributes,
        warnings,
    })
}

/// Appends the fan triangulation of polygon `poly` (≥ 3 corners) to `out`:
/// (p0, p1, p2), (p0, p2, p3), ... — `poly.len() - 2` triangles, no new vertices.
pub(crate) fn fan<T: Copy>(poly: &[T], out: &mut Vec<[T; 3]>) {
    if let Some((&first, rest)) = poly.split_first() {
        for w in rest.windows(2) {
            out.push([first, w[0], w[1]]);
        }
    }
}

/// Like [`fan`], but appends the three corner values of each fan triangle flat (the layout of
/// [`Attributes::corner_uvs`]).
pub(crate) fn fan_corners<T: Copy>(poly: &[T], out: &mut Vec<T>) {
    if let Some((&first, rest)) = poly.split_first() {
        for w in rest.windows(2) {
            out.extend_from_slice(&[first, w[0], w[1]]);
        }
    }
}

/// The first vertex index that appears twice in `poly`, if any. `scratch` is reused for large
/// polygons (sorted copy); small ones are checked pairwise without allocating.
pub(crate) fn repeated_vertex(poly: &[u32], scratch: &mut Vec<u32>) -> Option<u32> {
    if poly.len() <= 32 {
        for (i, &a) in poly.iter().enumerate() {
            if poly[i + 1..].contains(&a) {
                return Some(a);
            }
        }
        return None;
    }
    scratch.clear();
    scratch.extend_from_slice(poly);
    scratch.sort_unstable();
    scratch.windows(2).find(|w| w[0] == w[1]).map(|w| w[0])
}

/// A capacity to reserve for `claimed` records when each takes at least `min_bytes` of the
/// `available` input bytes: never more than the input can hold, so a forged count cannot
/// exhaust memory.
pub(crate) fn safe_capacity(claimed: u64, min_bytes: usize, available: usize) -> usize {
    let fits = (available / min_bytes.max(1)) as u64;
    claimed.min(fits) as usize
}

/// Converts a counted index to `u32`, the index type of [`TriMesh`].
pub(crate) fn fits_u32(n: u64) -> bool {
    n <= u32::MAX as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fan_of_a_pentagon() {
        let mut t = Vec::new();
        fan(&[4u32, 5, 6, 7, 8], &mut t);
        assert_eq!(t, vec![[4, 5, 6], [4, 6, 7], [4, 7, 8]]);
        let mut c = Vec::new();
        fan_corners(&['a', 'b', 'c', 'd'], &mut c);
        assert_eq!(c, vec!['a', 'b', 'c', 'a', 'c', 'd']);
    }

    #[test]
    fn repeats_small_and_large() {
        let mut s = Vec::new();
        assert_eq!(repeated_vertex(&[1, 2, 3], &mut s), None);
        assert_eq!(repeated_vertex(&[1, 2, 1], &mut s), Some(1));
        let mut big: Vec<u32> = (0..100).collect();
        assert_eq!(repeated_vertex(&big, &mut s), None);
        big.push(57);
        assert_eq!(repeated_vertex(&big, &mut s), Some(57));
    }

    #[test]
    fn capacity_is_bounded_by_input_size() {
        assert_eq!(safe_capacity(1_000_000_000_000, 6, 600), 100);
        assert_eq!(safe_capacity(8, 6, 600), 8);
    }
}
