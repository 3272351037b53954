//! Baking per-vertex colours into a texture atlas (output of paper §6.1's stitching when the
//! mesh has UVs): every face's UV triangle is filled with the barycentric interpolation of its
//! vertex colours, then a gutter of a few pixels is grown around the charts (dilation) so that
//! bilinear filtering and mipmapping do not pull in the background at chart borders.

use super::views::ViewImage;
use crate::error::MeshError;
use crate::TriMesh;

/// Bakes `colors` (#V, RGB 0..=1) of `mesh` into a `size` × `size` image through `corner_uvs`
/// (3·#F, OBJ convention: v up, image row 0 at v = 1), then dilates the charts by `gutter`
/// pixels; pixels still empty are black. Returns the image and the number of pixels the faces
/// cover. Errors: [`MeshError::Invalid`] for UVs or colours of the wrong length or `size == 0`.
/// Cost: O(#F + covered pixels + gutter · size²).
pub fn bake_atlas(
    mesh: &TriMesh,
    corner_uvs: &[[f64; 2]],
    colors: &[[f32; 3]],
    size: u32,
    gutter: u32,
) -> Result<(ViewImage, usize), MeshError> {
    if corner_uvs.len() != 3 * mesh.n_faces() || colors.len() != mesh.n_vertices() || size == 0 {
        return Err(MeshError::Invalid(format!(
            "atlas needs 3·#F = {} UVs, #V = {} colours and a positive size; got {}, {}, {size}",
            3 * mesh.n_faces(),
            mesh.n_vertices(),
            corner_uvs.len(),
            colors.len()
        )));
    }
    let s = size as usize;
    let mut pixels = vec![[0.0f32; 3]; s * s];
    let mut filled = vec![false; s * s];
    for (f, t) in mesh.triangles().iter().enumerate() {
        let p = [0, 1, 2].map(|k| {
            let uv = corner_uvs[3 * f + k];
            [uv[0] * s as f64 - 0.5, (1.0 - uv[1]) * s as f64 - 0.5]
        });
        let c = t.map(|v| colors[v as usize]);
        fill_triangle(&p, &c, s, &mut pixels, &mut filled);
    }
    let covered = filled.iter().filter(|&&x| x).count();
    for _ in 0..gutter {
        dilate(s, &mut pixels, &mut filled);
    }
    Ok((
        ViewImage {
            width: size,
            height: size,
            pixels,
            valid: None,
        },
        covered,
    ))
}

/// Fills the pixel centres inside triangle `p` (pixel coordinates) with the interpolation of
/// the corner colours `c`; a small tolerance closes hairline cracks between charts' faces.
fn fill_triangle(
    p: &[[f64; 2]; 3],
    c: &[[f32; 3]; 3],
    s: usize,
    pixels: &mut [[f32; 3]],
    filled: &mut [bool],
) {
    let area =
        (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
    if area.is_nan() || area.abs() <= 1e-12 {
        return;
    }
    let lo = |d: usize| {
        p.iter()
            .map(|q| q[d])
            .fold(f64::INFINITY, f64::min)
            .floor()
            .max(0.0) as usize
    };
    let hi = |d: usize| {
        (p.iter()
            .map(|q| q[d])
            .fold(f64::NEG_INFINITY, f64::max)
            .ceil()
            .max(0.0) as usize)
            .min(s - 1)
    };
    let eps = 1e-3;
    for y in lo(1)..=hi(1) {
        for x in lo(0)..=hi(0) {
            let (px, py) = (x as f64, y as f64);
            let w = [0, 1, 2].map(|k| {
                let (a, b) = (p[(k + 1) % 3], p[(k + 2) % 3]);
                ((b[0] - a[0]) * (py - a[1]) - (px - a[0]) * (b[1] - a[1])) / area
            });
            if w.iter().all(|&x| x >= -eps) {
                let i = y * s + x;
                pixels[i] = [0, 1, 2].map(|ch| (0..3).map(|k| w[k] as f32 * c[k][ch]).sum());
                filled[i] = true;
            }
        }
    }
}

/// One dilation step: each empty pixel with filled 4-neighbours takes their mean.
fn dilate(s: usize, pixels: &mut [[f32; 3]], filled: &mut [bool]) {
    let before = filled.to_vec();
    for y in 0..s {
        for x in 0..s {
            let i = y * s + x;
            if before[i] {
                continue;
            }
            let mut sum = [0.0f32; 3];
            let mut n = 0;
            let neighbours = [
                (x > 0).then(|| i - 1),
                (x + 1 < s).then(|| i + 1),
                (y > 0).then(|| i - s),
                (y + 1 < s).then(|| i + s),
            ];
            for j in neighbours.into_iter().flatten().filter(|&j| before[j]) {
                (0..3).for_each(|c| sum[c] += pixels[j][c]);
                n += 1;
            }
            if n > 0 {
                pixels[i] = sum.map(|v| v / n as f32);
                filled[i] = true;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bakes_a_constant_triangle_and_grows_a_gutter() {
        let mesh = TriMesh::new(
            vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2]],
        )
        .expect("valid triangle");
        let uvs = [[0.0, 0.0], [0.5, 0.0], [0.0, 0.5]];
        let colors = [[0.2, 0.4, 0.6]; 3];
        let (img, covered) = bake_atlas(&mesh, &uvs, &colors, 8, 0).expect("valid input");
        // Lower-left quarter triangle of an 8×8 image: centres (x, y) with x + (7 − y) ≤ 3,
        // y ≥ 3.5 in pixel coordinates: rows 4..7 hold 1, 2, 3, 4 pixels → 10.
        assert_eq!(covered, 10);
        assert!((img.pixels[7 * 8][2] - 0.6).abs() < 1e-6);
        let (grown, _) = bake_atlas(&mesh, &uvs, &colors, 8, 2).expect("valid input");
        assert!((grown.pixels[7 * 8 + 5][1] - 0.4).abs() < 1e-6);
        assert_eq!(grown.pixels[0], [0.0; 3]);
    }
}
