//! Lens distortion of calibrated views, and undistorting their images (input of paper §6.1:
//! the views are projected as pinhole cameras, so photos taken through a lens with radial and
//! tangential distortion are resampled first, as COLMAP's `image_undistorter` and
//! mvs-texturing's own undistortion do).
//!
//! The model is OpenCV's, which holds COLMAP's `SIMPLE_RADIAL`, `RADIAL`, `OPENCV` and
//! `FULL_OPENCV` as special cases: for normalised image coordinates (x, y) of the ideal
//! pinhole and r² = x² + y²,
//!
//! x_d = x·ρ + 2 p1 x y + p2 (r² + 2x²),  y_d = y·ρ + p1 (r² + 2y²) + 2 p2 x y,
//! ρ = (1 + k1 r² + k2 r⁴ + k3 r⁶) / (1 + k4 r² + k5 r⁴ + k6 r⁶).
//!
//! Undistorting keeps the camera's intrinsics: each pixel of the result is the pinhole pixel
//! (u, v) = K (x, y), and takes the bilinear value of the photo at K (x_d, y_d). Pixels whose
//! source lies outside the photo, or on a masked pixel, are masked out.

use super::views::ViewImage;
use crate::render::Camera;
use rayon::prelude::*;

/// Radial (k1…k6) and tangential (p1, p2) distortion coefficients (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LensDistortion {
    /// Radial coefficients: k1, k2, k3 of the numerator, k4, k5, k6 of the denominator.
    pub k: [f64; 6],
    /// Tangential coefficients p1, p2.
    pub p: [f64; 2],
}

impl LensDistortion {
    /// Whether every coefficient is 0 (a pinhole).
    pub fn is_zero(&self) -> bool {
        self.k.iter().chain(&self.p).all(|&c| c == 0.0)
    }

    /// Whether every coefficient is finite.
    pub fn is_finite(&self) -> bool {
        self.k.iter().chain(&self.p).all(|c| c.is_finite())
    }

    /// The distorted normalised coordinates of the ideal ones (`x`, `y`) (module doc).
    pub fn distort(&self, x: f64, y: f64) -> (f64, f64) {
        let [k1, k2, k3, k4, k5, k6] = self.k;
        let [p1, p2] = self.p;
        let r2 = x * x + y * y;
        let num = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
        let den = 1.0 + r2 * (k4 + r2 * (k5 + r2 * k6));
        let rho = num / den;
        let xd = x * rho + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
        let yd = y * rho + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
        (xd, yd)
    }
}

/// The image a pinhole `camera` would have taken of what `photo` (taken through the lens
/// `distortion` with the same intrinsics, `photo` of the camera's size) shows. Pixels whose
/// source is outside the photo or masked are masked. Deterministic; rows in parallel. Cost:
/// O(pixels).
pub fn undistort(photo: &ViewImage, camera: &Camera, distortion: &LensDistortion) -> ViewImage {
    let (w, h) = (photo.width as usize, photo.height as usize);
    let source = |u: usize, v: usize| -> Option<(f64, f64)> {
        // Ideal pinhole coordinates, then their place in the photo (skew kept).
        let y = (v as f64 - camera.cy) / camera.fy;
        let x = (u as f64 - camera.cx - camera.skew * y) / camera.fx;
        let (xd, yd) = distortion.distort(x, y);
        let (us, vs) = (
            camera.fx * xd + camera.skew * yd + camera.cx,
            camera.fy * yd + camera.cy,
        );
        let inside = (-0.5..w as f64 - 0.5).contains(&us) && (-0.5..h as f64 - 0.5).contains(&vs);
        inside.then_some((us, vs))
    };
    if w == 0 || h == 0 {
        return photo.clone();
    }
    let mut pixels = vec![[0.0f32; 3]; w * h];
    let mut valid = vec![false; w * h];
    pixels
        .par_chunks_mut(w)
        .zip(valid.par_chunks_mut(w))
        .enumerate()
        .for_each(|(v, (row, row_valid))| {
            for u in 0..w {
                if let Some((us, vs)) = source(u, v) {
                    let nearest =
                        (vs.round() as usize).min(h - 1) * w + (us.round() as usize).min(w - 1);
                    row[u] = photo.bilinear(us, vs);
                    row_valid[u] = photo.is_valid(nearest, None);
                }
            }
        });
    ViewImage {
        width: photo.width,
        height: photo.height,
        pixels,
        valid: Some(valid),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distortion_matches_hand_computed_values() {
        // SIMPLE_RADIAL k = 0.1 at (0.5, 0): r² = 0.25, x_d = 0.5 · 1.025.
        let radial = LensDistortion {
            k: [0.1, 0.0, 0.0, 0.0, 0.0, 0.0],
            p: [0.0; 2],
        };
        assert_eq!(radial.distort(0.5, 0.0), (0.5125, 0.0));
        // Tangential p1 = 0.01, p2 = 0.02 at (0.2, 0.1): r² = 0.05,
        // x_d = 0.2 + 2·0.01·0.02 + 0.02·(0.05 + 0.08) = 0.2030,
        // y_d = 0.1 + 0.01·(0.05 + 0.02) + 2·0.02·0.02 = 0.1015.
        let tangential = LensDistortion {
            k: [0.0; 6],
            p: [0.01, 0.02],
        };
        let (xd, yd) = tangential.distort(0.2, 0.1);
        assert!((xd - 0.2030).abs() < 1e-15 && (yd - 0.1015).abs() < 1e-15);
        // The rational model: k1 = k4 cancel to first order, ρ = (1 + r²)/(1 + r²) = 1.
        let rational = LensDistortion {
            k: [0.3, 0.0, 0.0, 0.3, 0.0, 0.0],
            p: [0.0; 2],
        };
        assert_eq!(rational.distort(0.4, -0.3), (0.4, -0.3));
        assert!(LensDistortion::default().is_zero());
        assert!(!radial.is_zero());
    }

    /// A photo made through a lens (each photo pixel takes the pinhole image at its ideal
    /// position) comes back to the pinhole image once undistorted, away from the border.
    #[test]
    fn undistorting_a_distorted_photo_gives_the_pinhole_image_back() {
        let (w, h) = (64u32, 48u32);
        let camera = Camera::from_krt(
            [[50.0, 0.0, 31.5], [0.0, 52.0, 23.5], [0.0, 0.0, 1.0]],
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            [0.0; 3],
            w,
            h,
        )
        .expect("valid camera");
        let lens = LensDistortion {
            k: [-0.08, 0.01, 0.0, 0.0, 0.0, 0.0],
            p: [0.002, -0.001],
        };
        // A smooth pinhole image: colour linear in the normalised coordinates.
        let ideal = |x: f64, y: f64| [(0.5 + 0.4 * x) as f32, (0.5 + 0.4 * y) as f32, 0.25];
        let inverse = |xd: f64, yd: f64| {
            // Fixed-point iteration of the distortion (converges for mild lenses).
            let (mut x, mut y) = (xd, yd);
            for _ in 0..50 {
                let (dx, dy) = lens.distort(x, y);
                x += xd - dx;
                y += yd - dy;
            }
            (x, y)
        };
        let mut pixels = Vec::new();
        for v in 0..h {
            for u in 0..w {
                let xd = (u as f64 - camera.cx) / camera.fx;
                let yd = (v as f64 - camera.cy) / camera.fy;
                let (x, y) = inverse(xd, yd);
                pixels.push(ideal(x, y));
            }
        }
        let photo = ViewImage {
            width: w,
            height: h,
            pixels,
            valid: None,
        };
        let out = undistort(&photo, &camera, &lens);
        let mut checked = 0;
        for v in 4..h - 4 {
            for u in 4..w - 4 {
                let i = (v * w + u) as usize;
                let x = (u as f64 - camera.cx) / camera.fx;
                let y = (v as f64 - camera.cy) / camera.fy;
                let want = ideal(x, y);
                assert!(out.valid.as_ref().expect("mask")[i], "({u}, {v})");
                for (got, want) in out.pixels[i].iter().zip(want) {
                    assert!((got - want).abs() < 2e-3, "({u}, {v})");
                }
                checked += 1;
            }
        }
        assert_eq!(checked, 56 * 40);
        // With k1 > 0 the pinhole's corners come from outside the photo and are masked.
        let corner_lens = LensDistortion {
            k: [0.3, 0.0, 0.0, 0.0, 0.0, 0.0],
            p: [0.0; 2],
        };
        let out = undistort(&photo, &camera, &corner_lens);
        assert!(!out.valid.as_ref().expect("mask")[0]);
        assert!(out.valid.as_ref().expect("mask")[(24 * w + 32) as usize]);
    }
}
