//! Reader for Geomview OFF files and their variants (`OFF`, `COFF`, `NOFF`, `CNOFF`, `STOFF`,
//! `STCOFF`, ...), the format of the paper's TOSCA evaluation meshes (paper §5.1).
//!
//! Layout: the header keyword (optional), then `#V #F #E` (possibly on the keyword's line),
//! then #V vertex records `x y z [nx ny nz] [r g b [a]] [s t]` and #F face records
//! `n i1 .. in [colour...]`, with `#` comments and blank lines anywhere and tokens separated by
//! any whitespace. Extra values on a vertex line are read from that line only: normals are
//! ignored, `C` colours become [`Attributes::vertex_colors`](crate::mesh::Attributes) (integers
//! 0–255 or floats 0–1), `ST` texture coordinates become `vertex_uvs`. Polygons are
//! fan-triangulated without new vertices (one reader warning counts them); face colours are
//! ignored. The binary OFF variant and dimensions other than 3 are not supported.
//!
//! Write: [`encode_off`] / [`write_off`] emit `OFF` (or `COFF` with 0–255 colours) with
//! shortest round-trip numbers; UVs and scalar fields are not written (use PLY).

use super::assemble::{fan, finish, fits_u32, repeated_vertex, safe_capacity, RawMesh};
use super::atomic::write_atomic;
use super::text::{parse_error, parse_f64, parse_i64, show, Lexer};
use crate::error::MeshError;
use crate::mesh::{Attributes, LoadedMesh, TriMesh};
use std::fmt::Write as _;
use std::path::Path;

/// Which optional per-vertex values the header keyword announces.
#[derive(Debug, Clone, Copy, Default)]
struct Header {
    texcoords: bool,
    colors: bool,
    normals: bool,
}

/// Most values a vertex line may carry after x y z (3 normal + 4 colour + 2 texcoord).
const MAX_EXTRA: usize = 9;

/// Parses OFF data. `bytes`: the whole file; `path`: names the input in messages only.
///
/// Returns the mesh with vertices in file order, colours/UVs when the header announces them,
/// and warnings (polygons triangulated, ignored values, then [`crate::mesh::validate()`]'s).
/// Errors ([`MeshError::Parse`] with the line): unknown header, bad number, non-finite
/// coordinate, end of file before #V vertices or #F faces, a face with fewer than 3 vertices,
/// an index out of range, a repeated vertex within a face, counts of 2^32 or more.
/// Cost: O(bytes.len()) plus [`crate::TriMesh::new`]; memory never exceeds what the data holds.
pub fn parse_off(bytes: &[u8], path: &Path) -> Result<LoadedMesh, MeshError> {
    let raw = read_off(bytes, path)?;
    finish(raw, path)
}

/// Reads the syntax of an OFF file into a [`RawMesh`].
fn read_off(bytes: &[u8], path: &Path) -> Result<RawMesh, MeshError> {
    let mut lx = Lexer::new(bytes, Some(b'#'));
    let first = lx
        .next()
        .ok_or_else(|| parse_error(path, lx.line(), "empty file: no OFF header"))?;
    // The keyword is optional: a file may start with the counts.
    let mut pending = parse_i64(first).map(|_| first);
    let header = match pending {
        Some(_) => Header::default(),
        None => parse_keyword(first, lx.line(), path)?,
    };
    if pending.is_none() {
        pending = lx.next_on_line();
        if pending.is_some_and(|t| t.eq_ignore_ascii_case(b"BINARY")) {
            return Err(MeshError::Unsupported {
                path: path.to_path_buf(),
                message: "binary OFF is not supported".to_string(),
            });
        }
    }
    read_body(lx, pending, header, path)
}

/// Parses the header keyword `[ST][C][N]OFF`.
fn parse_keyword(tok: &[u8], line: usize, path: &Path) -> Result<Header, MeshError> {
    let mut h = Header::default();
    let mut rest = tok;
    if let Some(r) = rest.strip_prefix(b"ST") {
        h.texcoords = true;
        rest = r;
    }
    if let Some(r) = rest.strip_prefix(b"C") {
        h.colors = true;
        rest = r;
    }
    if let Some(r) = rest.strip_prefix(b"N") {
        h.normals = true;
        rest = r;
    }
    match rest {
        b"OFF" => Ok(h),
        b"4OFF" | b"nOFF" | b"4nOFF" => Err(MeshError::Unsupported {
            path: path.to_path_buf(),
            message: format!("'{}' (dimension other than 3) is not supported", show(tok)),
        }),
        _ => Err(parse_error(
            path,
            line,
            format!(
                "expected an OFF header keyword (OFF, COFF, NOFF, STOFF...), found '{}'",
                show(tok)
            ),
        )),
    }
}

/// Reads a count token (the header's #V, #F, #E).
fn read_count(
    lx: &mut Lexer,
    pending: &mut Option<&[u8]>,
    what: &str,
    path: &Path,
) -> Result<u64, MeshError> {
    let tok = match pending.take().or_else(|| lx.next()) {
        Some(t) => t,
        None => {
            return Err(parse_error(
                path,
                lx.line(),
                format!("end of file before the {what} count"),
            ))
        }
    };
    match parse_i64(tok) {
        Some(n) if n >= 0 => Ok(n as u64),
        _ => Err(parse_error(
            path,
            lx.line(),
            format!(
                "expected the {what} count (a non-negative integer), found '{}'",
                show(tok)
            ),
        )),
    }
}

/// Reads the counts, vertices and faces after the header keyword.
fn read_body(
    mut lx: Lexer,
    mut pending: Option<&[u8]>,
    header: Header,
    path: &Path,
) -> Result<RawMesh, MeshError> {
    let n_vertices = read_count(&mut lx, &mut pending, "vertex", path)?;
    let n_faces = read_count(&mut lx, &mut pending, "face", path)?;
    let count_line = lx.line();
    // The edge count is optional in practice; it is only taken from the same line.
    let _edges = lx.next_on_line();
    check_counts(n_vertices, n_faces, count_line, path)?;
    let mut raw = RawMesh::default();
    read_vertices(&mut lx, n_vertices, header, &mut raw, path)?;
    read_faces(&mut lx, n_faces, n_vertices as u32, &mut raw, path)?;
    if lx.next().is_some() {
        raw.warn(format!(
            "data after the last face (line {}) ignored",
            lx.line()
        ));
    }
    Ok(raw)
}

/// Rejects counts that do not fit `u32` indices. (Counts larger than the data are caught when
/// the data ends; reservations are capped by the file size.)
fn check_counts(n_vertices: u64, n_faces: u64, line: usize, path: &Path) -> Result<(), MeshError> {
    if !fits_u32(n_vertices) || !fits_u32(n_faces) {
        return Err(parse_error(
            path,
            line,
            format!("{n_vertices} vertices and {n_faces} faces exceed the 2^32 limit"),
        ));
    }
    Ok(())
}

/// The next token of vertex or face record `index`, or an end-of-file error.
fn expect_token<'a>(
    lx: &mut Lexer<'a>,
    what: &str,
    index: u64,
    count: u64,
    path: &Path,
) -> Result<&'a [u8], MeshError> {
    let plural = if what == "vertex" {
        "vertices"
    } else {
        "faces"
    };
    lx.next().ok_or_else(|| {
        parse_error(
            path,
            lx.line(),
            format!("end of file in {what} {index}: the header announced {count} {plural}"),
        )
    })
}

/// Reads `n` vertex records with their optional extra values.
fn read_vertices(
    lx: &mut Lexer,
    n: u64,
    header: Header,
    raw: &mut RawMesh,
    path: &Path,
) -> Result<(), MeshError> {
    raw.positions
        .reserve(safe_capacity(n, 6, lx.remaining() + 1));
    let mut colors = Vec::new();
    let mut uvs = Vec::new();
    let mut ignored_extra = 0usize;
    for i in 0..n {
        let mut p = [0.0; 3];
        for c in &mut p {
            let tok = expect_token(lx, "vertex", i, n, path)?;
            *c = parse_f64(tok).ok_or_else(|| {
                parse_error(
                    path,
                    lx.line(),
                    format!("vertex {i}: expected a coordinate, found '{}'", show(tok)),
                )
            })?;
            if !c.is_finite() {
                return Err(parse_error(
                    path,
                    lx.line(),
                    format!("vertex {i} has a non-finite coordinate {}", show(tok)),
                ));
            }
        }
        raw.positions.push(p);
        let mut extra: [&[u8]; MAX_EXTRA] = [&[]; MAX_EXTRA];
        let mut n_extra = 0;
        while let Some(tok) = lx.next_on_line() {
            if n_extra == MAX_EXTRA {
                return Err(parse_error(
                    path,
                    lx.line(),
                    format!("vertex {i}: more than {MAX_EXTRA} values after x y z"),
                ));
            }
            extra[n_extra] = tok;
            n_extra += 1;
        }
        let extra = &extra[..n_extra];
        if !(header.colors || header.normals || header.texcoords) {
            ignored_extra += usize::from(!extra.is_empty());
            continue;
        }
        read_extras(extra, header, i, lx.line(), &mut colors, &mut uvs, path)?;
    }
    if header.colors {
        raw.attributes.vertex_colors = Some(colors);
    }
    if header.texcoords {
        raw.attributes.vertex_uvs = Some(uvs);
    }
    if ignored_extra > 0 {
        raw.warn(format!(
            "{ignored_extra} vertex line(s) carry values after x y z that the plain OFF header \
             does not announce; ignored"
        ));
    }
    Ok(())
}

/// Splits the values after x y z into normal (ignored), colour and texture coordinates.
fn read_extras(
    extra: &[&[u8]],
    header: Header,
    vertex: u64,
    line: usize,
    colors: &mut Vec<[f32; 3]>,
    uvs: &mut Vec<[f64; 2]>,
    path: &Path,
) -> Result<(), MeshError> {
    let n_normal = if header.normals { 3 } else { 0 };
    let n_tex = if header.texcoords { 2 } else { 0 };
    let n_color = extra.len() as isize - n_normal - n_tex;
    let color_ok = if header.colors {
        n_color == 3 || n_color == 4
    } else {
        n_color == 0
    };
    if !color_ok {
        let want = match (header.colors, n_normal + n_tex) {
            (true, k) => format!("{} or {}", k + 3, k + 4),
            (false, k) => k.to_string(),
        };
        return Err(parse_error(
            path,
            line,
            format!(
                "vertex {vertex}: {} values after x y z, the header announces {want}",
                extra.len()
            ),
        ));
    }
    let color_part = &extra[n_normal as usize..extra.len() - n_tex as usize];
    if header.colors {
        colors.push(parse_color(color_part, vertex, line, path)?);
    }
    if header.texcoords {
        let mut uv = [0.0; 2];
        for (k, tok) in extra[extra.len() - 2..].iter().enumerate() {
            uv[k] = parse_f64(tok).filter(|x| x.is_finite()).ok_or_else(|| {
                parse_error(
                    path,
                    line,
                    format!("vertex {vertex}: bad texture coordinate '{}'", show(tok)),
                )
            })?;
        }
        uvs.push(uv);
    }
    Ok(())
}

/// Parses `r g b [a]`: integers 0–255 (scaled by 1/255) or, when any value has a decimal
/// point or exponent, floats 0–1. Alpha is ignored.
fn parse_color(
    vals: &[&[u8]],
    vertex: u64,
    line: usize,
    path: &Path,
) -> Result<[f32; 3], MeshError> {
    let is_float = vals
        .iter()
        .any(|t| t.iter().any(|&b| matches!(b, b'.' | b'e' | b'E')));
    let mut rgb = [0.0f32; 3];
    for (k, tok) in vals.iter().take(3).enumerate() {
        let value = if is_float {
            parse_f64(tok).filter(|x| (0.0..=1.0).contains(x))
        } else {
            parse_i64(tok)
                .filter(|x| (0..=255).contains(x))
                .map(|x| x as f64 / 255.0)
        };
        rgb[k] = value.ok_or_else(|| {
            let range = if is_float {
                "a float in 0..1"
            } else {
                "an integer in 0..255"
            };
            parse_error(
                path,
                line,
                format!(
                    "vertex {vertex}: colour value '{}' is not {range}",
                    show(tok)
                ),
            )
        })? as f32;
    }
    Ok(rgb)
}

/// Reads `n` face records and fan-triangulates them.
fn read_faces(
    lx: &mut Lexer,
    n: u64,
    n_vertices: u32,
    raw: &mut RawMesh,
    path: &Path,
) -> Result<(), MeshError> {
    raw.triangles
        .reserve(safe_capacity(n, 8, lx.remaining() + 1));
    let mut poly: Vec<u32> = Vec::new();
    let mut scratch = Vec::new();
    let mut n_polygons = 0usize;
    for f in 0..n {
        let tok = expect_token(lx, "face", f, n, path)?;
        let line = lx.line();
        let count = match parse_i64(tok) {
            Some(c) if c >= 3 && c <= n_vertices as i64 => c as usize,
            Some(c) if c < 3 => {
                return Err(parse_error(
                    path,
                    line,
                    format!("face {f} has {c} vertices, at least 3 are needed"),
                ))
            }
            Some(c) => {
                return Err(parse_error(
                    path,
                    line,
                    format!("face {f} has {c} vertices but there are only {n_vertices}"),
                ))
            }
            None => {
                return Err(parse_error(
                    path,
                    line,
                    format!("face {f}: expected a vertex count, found '{}'", show(tok)),
                ))
            }
        };
        poly.clear();
        for _ in 0..count {
            let tok = expect_token(lx, "face", f, n, path)?;
            poly.push(parse_index(tok, f, n_vertices, lx.line(), path)?);
        }
        // Face colours and anything else up to the end of the line are ignored.
        while lx.next_on_line().is_some() {}
        if let Some(v) = repeated_vertex(&poly, &mut scratch) {
            return Err(parse_error(
                path,
                line,
                format!("face {f} repeats vertex {v}"),
            ));
        }
        n_polygons += usize::from(count > 3);
        fan(&poly, &mut raw.triangles);
    }
    if n_polygons > 0 {
        raw.warn(format!(
            "{n_polygons} polygon(s) with more than 3 vertices fan-triangulated"
        ));
    }
    Ok(())
}

/// Parses a 0-based vertex index of face `f` and checks its range.
fn parse_index(
    tok: &[u8],
    f: u64,
    n_vertices: u32,
    line: usize,
    path: &Path,
) -> Result<u32, MeshError> {
    match parse_i64(tok) {
        Some(i) if i >= 0 && i < n_vertices as i64 => Ok(i as u32),
        Some(i) => Err(parse_error(
            path,
            line,
            format!("face {f} refers to vertex {i} but there are {n_vertices} vertices"),
        )),
        None => Err(parse_error(
            path,
            line,
            format!("face {f}: expected a vertex index, found '{}'", show(tok)),
        )),
    }
}

/// Encodes `mesh` as OFF text, `COFF` with integer colours 0–255 when `attrs.vertex_colors`
/// is set (other attributes are not written). Positions use Rust's shortest round-trip
/// formatting, so they read back bit-identically.
///
/// Errors: [`MeshError::Invalid`] when an attribute has the wrong length.
/// Cost: O(#V + #F) time and output size.
pub fn encode_off(mesh: &TriMesh, attrs: &Attributes) -> Result<String, MeshError> {
    attrs.check(mesh.n_vertices(), mesh.n_faces())?;
    let colors = attrs.vertex_colors.as_deref();
    let mut out = String::with_capacity(40 * mesh.n_vertices() + 20 * mesh.n_faces());
    // Writing to a String cannot fail.
    let keyword = if colors.is_some() { "COFF" } else { "OFF" };
    let _ = writeln!(out, "{keyword}\n{} {} 0", mesh.n_vertices(), mesh.n_faces());
    for (i, p) in mesh.positions().iter().enumerate() {
        let _ = write!(out, "{} {} {}", p[0], p[1], p[2]);
        if let Some(c) = colors {
            let [r, g, b] = c[i].map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8);
            let _ = write!(out, " {r} {g} {b} 255");
        }
        out.push('\n');
    }
    for t in mesh.triangles() {
        let _ = writeln!(out, "3 {} {} {}", t[0], t[1], t[2]);
    }
    Ok(out)
}

/// Writes `mesh` (and vertex colours) to `path` as OFF ([`encode_off`]), atomically
/// ([`write_atomic`]).
///
/// Errors: [`MeshError::Invalid`] for attributes of the wrong length, [`MeshError::Io`] naming
/// `path` when writing fails (no partial file remains). Cost: O(#V + #F).
pub fn write_off(path: &Path, mesh: &TriMesh, attrs: &Attributes) -> Result<(), MeshError> {
    let text = encode_off(mesh, attrs).map_err(|e| e.in_file(path))?;
    write_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::MeshWarning;

    fn parse(s: &str) -> Result<LoadedMesh, MeshError> {
        parse_off(s.as_bytes(), Path::new("t.off"))
    }

    #[test]
    fn counts_on_header_line_comments_and_quad() {
        let m = parse("OFF 4 1 0 # square\n0 0 0\n1 0 0\n\n1 1 0\n0 1 0\n4 0 1 2 3 # quad\n")
            .expect("valid");
        assert_eq!(m.mesh.triangles(), &[[0, 1, 2], [0, 2, 3]]);
        assert_eq!(
            m.warnings[0],
            MeshWarning::Reader(
                "1 polygon(s) with more than 3 vertices fan-triangulated".to_string()
            )
        );
    }

    #[test]
    fn coff_integer_and_float_colours() {
        let m =
            parse("COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 51 0\n0 1 0 0.5 0.25 1.0 1\n3 0 1 2\n")
                .expect("valid");
        let c = m.attributes.vertex_colors.expect("colours");
        assert_eq!(c, vec![[1.0, 0.0, 0.0], [0.0, 0.2, 0.0], [0.5, 0.25, 1.0]]);
    }

    #[test]
    fn stnoff_reads_uvs_and_skips_normals() {
        let m = parse("STNOFF\n3 1 0\n0 0 0 0 0 1 0.1 0.2\n1 0 0 0 0 1 0.3 0.4\n0 1 0 0 0 1 0.5 0.6\n3 0 1 2\n")
            .expect("valid");
        assert_eq!(
            m.attributes.vertex_uvs.expect("uvs"),
            vec![[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]]
        );
    }

    #[test]
    fn writes_coff_that_reads_back() {
        let m = parse("OFF\n3 1 0\n0 0 0\n1 0 0\n0 0.1 0.7\n3 0 1 2\n").expect("valid");
        let attrs = Attributes {
            vertex_colors: Some(vec![[1.0, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 1.0]]),
            ..Attributes::default()
        };
        let text = encode_off(&m.mesh, &attrs).expect("encode");
        assert!(
            text.starts_with("COFF\n3 1 0\n0 0 0 255 0 0 255\n"),
            "{text}"
        );
        let back = parse(&text).expect("read back");
        assert_eq!(back.mesh.positions(), m.mesh.positions());
        assert_eq!(back.attributes, attrs);
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n").expect_err("bad index");
        assert_eq!(
            e.to_string(),
            "t.off:6: face 0 refers to vertex 7 but there are 3 vertices"
        );
        let e = parse("OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n").expect_err("bad number");
        assert!(e.to_string().starts_with("t.off:4: vertex 1"), "{e}");
        let e = parse("OFF\n1000000000000 1 0\n0 0 0\n").expect_err("absurd");
        assert!(e.to_string().starts_with("t.off:2:"), "{e}");
        let e = parse("OFF\n100000000 1 0\n0 0 0\n").expect_err("absurd");
        assert_eq!(
            e.to_string(),
            "t.off:4: end of file in vertex 1: the header announced 100000000 vertices"
        );
        let e = parse("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n").expect_err("repeat");
        assert_eq!(e.to_string(), "t.off:6: face 0 repeats vertex 1");
    }
}
