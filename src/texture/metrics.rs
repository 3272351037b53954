//! Quality measures of a stitched texture (paper §6.1 evaluates visually; we add numbers):
//! the mean colour error against a known texture, the seam energy across patch boundaries
//! compared with the truth, and the PSNR of a render against a photo inside the mesh silhouette
//! (leave-one-view-out evaluation).

use super::views::ViewImage;
use crate::render::{render_depth, Camera};
use crate::TriMesh;

/// Mean over vertices of the Euclidean RGB distance between `colors` and `truth` (both #V,
/// RGB in 0..=1); in 0..=√3. Cost: O(#V).
pub fn mean_color_error(colors: &[[f32; 3]], truth: &[[f32; 3]]) -> f64 {
    let sum: f64 = colors.iter().zip(truth).map(|(a, b)| dist(*a, *b)).sum();
    sum / colors.len().max(1) as f64
}

fn dist(a: [f32; 3], b: [f32; 3]) -> f64 {
    (0..3)
        .map(|c| ((a[c] - b[c]) as f64).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Seam energy: the mean, over the mesh edges whose endpoints have different `labels` (#V,
/// e.g. the core patch of each vertex), of |(f_i − f_j) − (t_i − t_j)| (Euclidean RGB), with
/// f = `colors` and t = `truth` (#V each): how much the colour jumps across patch boundaries
/// differ from the true texture's. 0 when there is no such edge. Cost: O(#E).
pub fn seam_energy(mesh: &TriMesh, labels: &[u32], colors: &[[f32; 3]], truth: &[[f32; 3]]) -> f64 {
    let mut sum = 0.0;
    let mut n = 0usize;
    for &[i, j] in mesh.edges() {
        let (i, j) = (i as usize, j as usize);
        if labels[i] == labels[j] {
            continue;
        }
        let d = [0, 1, 2].map(|c| (colors[i][c] - colors[j][c]) - (truth[i][c] - truth[j][c]));
        sum += dist(d, [0.0; 3]);
        n += 1;
    }
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

/// Renders `mesh` with per-vertex `colors` (#V, RGB 0..=1) into `camera`, unshaded
/// (barycentric interpolation of the vertex colours), with `background` elsewhere. Returns the
/// image and the silhouette mask (row-major, true where a face is visible). Cost: O(#F + pixels).
pub fn render_colors(
    mesh: &TriMesh,
    camera: &Camera,
    colors: &[[f32; 3]],
    background: [f32; 3],
) -> (ViewImage, Vec<bool>) {
    let buffer = render_depth(mesh, camera);
    let tris = mesh.triangles();
    let mut pixels = vec![background; buffer.face.len()];
    let mut mask = vec![false; buffer.face.len()];
    for (p, (&f, b)) in buffer.face.iter().zip(&buffer.bary).enumerate() {
        if let Some(t) = tris.get(f as usize) {
            pixels[p] =
                [0, 1, 2].map(|c| (0..3).map(|k| b[k] * colors[t[k] as usize][c]).sum::<f32>());
            mask[p] = true;
        }
    }
    (
        ViewImage {
            width: camera.width,
            height: camera.height,
            pixels,
            valid: None,
        },
        mask,
    )
}

/// PSNR in dB of `rendered` against `photo` (same size) over the pixels where `mask` is true,
/// peak 1: 10 log10(1 / MSE) with the MSE over the masked pixels and channels. `None` when the
/// sizes differ or the mask is empty; +inf for identical images. Cost: O(pixels).
pub fn psnr(rendered: &ViewImage, photo: &ViewImage, mask: &[bool]) -> Option<f64> {
    if rendered.pixels.len() != photo.pixels.len() || mask.len() != photo.pixels.len() {
        return None;
    }
    let mut sum = 0.0;
    let mut n = 0usize;
    for ((a, b), &m) in rendered.pixels.iter().zip(&photo.pixels).zip(mask) {
        if m {
            sum += (0..3).map(|c| ((a[c] - b[c]) as f64).powi(2)).sum::<f64>();
            n += 3;
        }
    }
    (n > 0).then(|| 10.0 * (n as f64 / sum).log10())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psnr_and_colour_error_match_hand_values() {
        let img = |v: f32| ViewImage {
            width: 2,
            height: 1,
            pixels: vec![[v; 3], [0.0; 3]],
            valid: None,
        };
        // One masked pixel, every channel off by 0.1: MSE 0.01, PSNR 20 dB.
        let p = psnr(&img(0.6), &img(0.5), &[true, false]).expect("non-empty mask");
        assert!((p - 20.0).abs() < 1e-4, "{p}");
        assert_eq!(psnr(&img(0.6), &img(0.5), &[false, false]), None);
        // Distances 0.3·√3 and 0: mean 0.15·√3.
        let e = mean_color_error(&[[0.3; 3], [0.0; 3]], &[[0.0; 3], [0.0; 3]]);
        assert!((e - 0.15 * 3f64.sqrt()).abs() < 1e-6);
    }
}
