//! Binary little-endian PLY writer: meshpatch's output format for meshes with per-vertex
//! fields (geodesic distances, patch labels; paper §3–5) that MeshLab, Blender and
//! [`super::ply::parse_ply`] read back exactly.
//!
//! Layout: `vertex` with `double x y z`, then `uchar red green blue` when the mesh has vertex
//! colours, `float u v` when it has vertex UVs, and one `double` property per named scalar
//! field; `face` with `list uchar int vertex_indices`, plus `list uchar float texcoord` (6
//! values per triangle, MeshLab's convention) when it has corner UVs.

use super::atomic::write_atomic;
use crate::error::MeshError;
use crate::mesh::{Attributes, TriMesh};
use std::path::Path;

/// Property names the writer uses itself, which a scalar field may not take.
const RESERVED: [&str; 8] = ["x", "y", "z", "red", "green", "blue", "u", "v"];

/// Checks that a scalar field name is a single printable PLY token not used otherwise.
fn check_field_name(name: &str, seen: &[(String, Vec<f64>)]) -> Result<(), MeshError> {
    let printable = !name.is_empty() && name.bytes().all(|b| b.is_ascii_graphic());
    if !printable || RESERVED.contains(&name) {
        return Err(MeshError::Invalid(format!(
            "scalar field name '{name}' cannot be a PLY property name (it must be printable \
             ASCII without spaces and not one of x y z red green blue u v)"
        )));
    }
    if seen.iter().filter(|(n, _)| n == name).count() > 1 {
        return Err(MeshError::Invalid(format!(
            "scalar field name '{name}' is used twice"
        )));
    }
    Ok(())
}

/// The header text for `mesh` and `attrs`.
fn header(mesh: &TriMesh, attrs: &Attributes) -> String {
    let mut h =
        String::from("ply\nformat binary_little_endian 1.0\ncomment written by meshpatch\n");
    h += &format!("element vertex {}\n", mesh.n_vertices());
    for c in ["x", "y", "z"] {
        h += &format!("property double {c}\n");
    }
    if attrs.vertex_colors.is_some() {
        for c in ["red", "green", "blue"] {
            h += &format!("property uchar {c}\n");
        }
    }
    if attrs.vertex_uvs.is_some() {
        h += "property float u\nproperty float v\n";
    }
    for (name, _) in &attrs.scalars {
        h += &format!("property double {name}\n");
    }
    h += &format!(
        "element face {}\nproperty list uchar int vertex_indices\n",
        mesh.n_faces()
    );
    if attrs.corner_uvs.is_some() {
        h += "property list uchar float texcoord\n";
    }
    h += "end_header\n";
    h
}

/// Encodes `mesh` and `attrs` as binary little-endian PLY (layout in the module doc).
/// Colours are rounded to the nearest of 0..=255; UVs are stored as `float`; positions and
/// scalar fields as `double`, so they read back bit-identically.
///
/// Errors: [`MeshError::Invalid`] when an attribute has the wrong length, a scalar field name is
/// not a valid PLY name or is used twice, or the mesh has more than 2^31 − 1 vertices.
/// Cost: O(#V·(3 + #fields) + #F) time and output bytes.
pub fn encode_ply(mesh: &TriMesh, attrs: &Attributes) -> Result<Vec<u8>, MeshError> {
    attrs.check(mesh.n_vertices(), mesh.n_faces())?;
    for (name, _) in &attrs.scalars {
        check_field_name(name, &attrs.scalars)?;
    }
    if mesh.n_vertices() > i32::MAX as usize {
        return Err(MeshError::Invalid(format!(
            "{} vertices do not fit PLY 'int' indices",
            mesh.n_vertices()
        )));
    }
    let head = header(mesh, attrs);
    let per_vertex = 24
        + 3 * usize::from(attrs.vertex_colors.is_some())
        + 8 * usize::from(attrs.vertex_uvs.is_some())
        + 8 * attrs.scalars.len();
    let per_face = 13 + if attrs.corner_uvs.is_some() { 25 } else { 0 };
    let mut out =
        Vec::with_capacity(head.len() + per_vertex * mesh.n_vertices() + per_face * mesh.n_faces());
    out.extend_from_slice(head.as_bytes());
    for (i, p) in mesh.positions().iter().enumerate() {
        for c in p {
            out.extend_from_slice(&c.to_le_bytes());
        }
        if let Some(colors) = &attrs.vertex_colors {
            out.extend(colors[i].map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8));
        }
        if let Some(uvs) = &attrs.vertex_uvs {
            for c in uvs[i] {
                out.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        for (_, field) in &attrs.scalars {
            out.extend_from_slice(&field[i].to_le_bytes());
        }
    }
    for (f, t) in mesh.triangles().iter().enumerate() {
        out.push(3);
        for &v in t {
            // v < n_vertices <= i32::MAX (checked above).
            out.extend_from_slice(&(v as i32).to_le_bytes());
        }
        if let Some(uvs) = &attrs.corner_uvs {
            out.push(6);
            for uv in &uvs[3 * f..3 * f + 3] {
                for c in uv {
                    out.extend_from_slice(&(*c as f32).to_le_bytes());
                }
            }
        }
    }
    Ok(out)
}

/// Writes `mesh` and `attrs` to `path` as binary little-endian PLY ([`encode_ply`]),
/// atomically ([`write_atomic`]).
///
/// Errors: those of [`encode_ply`] (wrapped with the file), [`MeshError::Io`] naming `path` when
/// writing fails (no partial file remains). Cost: O(#V + #F).
pub fn write_ply(path: &Path, mesh: &TriMesh, attrs: &Attributes) -> Result<(), MeshError> {
    let bytes = encode_ply(mesh, attrs).map_err(|e| e.in_file(path))?;
    write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_field_names() {
        let m = TriMesh::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2]],
        )
        .expect("valid");
        for bad in ["two words", "x", ""] {
            let attrs = Attributes {
                scalars: vec![(bad.to_string(), vec![0.0; 3])],
                ..Attributes::default()
            };
            assert!(encode_ply(&m, &attrs).is_err(), "{bad:?}");
        }
        let plain = encode_ply(&m, &Attributes::default()).expect("valid");
        // Header, then 3 vertices of 24 bytes and one face of 13 bytes.
        let head = header(&m, &Attributes::default());
        assert_eq!(plain.len(), head.len() + 3 * 24 + 13);
    }
}
