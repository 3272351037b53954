//! Z-buffer triangle rasterization: for every pixel, the nearest triangle, its depth and the
//! perspective-correct barycentric coordinates of the visible point. This is the visibility
//! test behind previews and, in texture stitching (paper §4), behind deciding which surface
//! point a photograph's pixel sees.
//!
//! Pixel centres are sampled (the centre of column i, row j is `(u, v) = (i, j)`, see
//! [`super::camera`]). Projected vertices are snapped to a fixed-point grid of 1/256 pixel and
//! edge functions are evaluated exactly in integers, with a top-left style tie rule: a pixel
//! centre exactly on an edge belongs to the triangle on the side it would fall into if moved
//! by an infinitesimal (−ε, −ε²). So a watertight mesh covers every pixel inside its silhouette
//! exactly once per layer — no cracks along shared edges, no double counting. Depth is the
//! camera-space z, interpolated as 1/z (exact for planar triangles). Triangles with a vertex
//! at z ≤ 0 (behind or on the camera plane) or projecting beyond ±2²⁰ pixels are skipped, not
//! clipped. Faces of both windings are drawn (no back-face culling). Ties in depth keep the
//! face with the lower index, so output is deterministic.

use super::camera::Camera;
use crate::mesh::{TriMesh, NONE};

/// Sub-pixel precision: positions are snapped to 1 / 2^SUBPIXEL_BITS pixel.
const SUBPIXEL_BITS: u32 = 8;
/// Projected coordinates beyond this many pixels make a triangle be skipped, which keeps every
/// edge-function product inside i64.
const MAX_PIXELS: f64 = (1u64 << 20) as f64;

/// Per-pixel result of rasterizing a mesh, row-major (`index = row * width + column`).
#[derive(Debug, Clone, PartialEq)]
pub struct DepthBuffer {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Camera-space depth z of the visible surface, world units; `+inf` where empty.
    pub depth: Vec<f32>,
    /// Index of the visible face; [`NONE`] where empty.
    pub face: Vec<u32>,
    /// Perspective-correct barycentric coordinates of the visible point with respect to the
    /// face's corners in `triangles()` order (sum 1); zero where empty.
    pub bary: Vec<[f32; 3]>,
}

impl DepthBuffer {
    /// An empty buffer of `width` × `height` pixels.
    pub fn new(width: u32, height: u32) -> DepthBuffer {
        let n = width as usize * height as usize;
        DepthBuffer {
            width,
            height,
            depth: vec![f32::INFINITY; n],
            face: vec![NONE; n],
            bary: vec![[0.0; 3]; n],
        }
    }

    /// Row-major index of pixel (`column`, `row`); both must be inside the image.
    pub fn index(&self, column: u32, row: u32) -> usize {
        row as usize * self.width as usize + column as usize
    }

    /// Number of pixels showing some face.
    pub fn covered(&self) -> usize {
        self.face.iter().filter(|&&f| f != NONE).count()
    }
}

/// Rasterizes every triangle of `mesh` seen by `camera` into a [`DepthBuffer`] of the camera's
/// image size. Cost: O(#F + covered bounding-box pixels), one buffer allocation.
pub fn render_depth(mesh: &TriMesh, camera: &Camera) -> DepthBuffer {
    let mut buffer = DepthBuffer::new(camera.width, camera.height);
    let camera_positions: Vec<[f64; 3]> = mesh
        .positions()
        .iter()
        .map(|&p| camera.to_camera(p))
        .collect();
    for (f, t) in mesh.triangles().iter().enumerate() {
        let corners = t.map(|v| camera_positions[v as usize]);
        draw_triangle(&mut buffer, camera, f as u32, corners);
    }
    buffer
}

/// A triangle corner on the fixed-point screen grid with its depth.
#[derive(Clone, Copy)]
struct ScreenVertex {
    x: i64,
    y: i64,
    z: f64,
}

/// Draws face `face` with corners in camera coordinates into `buffer`.
fn draw_triangle(buffer: &mut DepthBuffer, camera: &Camera, face: u32, corners: [[f64; 3]; 3]) {
    let mut s = [ScreenVertex { x: 0, y: 0, z: 0.0 }; 3];
    for k in 0..3 {
        let c = corners[k];
        // Also rejects NaN depths.
        if c[2].is_nan() || c[2] <= 0.0 {
            return;
        }
        let (u, v) = camera.camera_to_pixel(c);
        if !(u.abs() < MAX_PIXELS && v.abs() < MAX_PIXELS) {
            return;
        }
        let scale = (1u64 << SUBPIXEL_BITS) as f64;
        s[k] = ScreenVertex {
            x: (u * scale).round() as i64,
            y: (v * scale).round() as i64,
            z: c[2],
        };
    }
    // Corner order with positive signed area; `order[k]` is the original corner of s[k].
    let mut order = [0usize, 1, 2];
    let area = edge(s[0], s[1], s[2].x, s[2].y);
    if area == 0 {
        return;
    }
    if area < 0 {
        s.swap(1, 2);
        order.swap(1, 2);
    }
    let area = area.abs() as f64;
    let (w, h) = (buffer.width as i64, buffer.height as i64);
    let one = 1i64 << SUBPIXEL_BITS;
    let min_x = s.iter().map(|p| p.x).min().unwrap_or(0);
    let max_x = s.iter().map(|p| p.x).max().unwrap_or(0);
    let min_y = s.iter().map(|p| p.y).min().unwrap_or(0);
    let max_y = s.iter().map(|p| p.y).max().unwrap_or(0);
    let (x0, x1) = (
        ceil_div(min_x, one).max(0),
        (max_x >> SUBPIXEL_BITS).min(w - 1),
    );
    let (y0, y1) = (
        ceil_div(min_y, one).max(0),
        (max_y >> SUBPIXEL_BITS).min(h - 1),
    );
    let bias = [
        owns_ties(s[1], s[2]),
        owns_ties(s[2], s[0]),
        owns_ties(s[0], s[1]),
    ];
    for row in y0..=y1 {
        for column in x0..=x1 {
            let (px, py) = (column << SUBPIXEL_BITS, row << SUBPIXEL_BITS);
            let e = [
                edge(s[1], s[2], px, py),
                edge(s[2], s[0], px, py),
                edge(s[0], s[1], px, py),
            ];
            let inside = (0..3).all(|k| e[k] > 0 || (e[k] == 0 && bias[k]));
            if !inside {
                continue;
            }
            // Screen-space weights → perspective-correct ones via 1/z.
            let l = e.map(|x| x as f64 / area);
            let inv = [l[0] / s[0].z, l[1] / s[1].z, l[2] / s[2].z];
            let sum = inv[0] + inv[1] + inv[2];
            let depth = (1.0 / sum) as f32;
            let i = (row * w + column) as usize;
            if depth < buffer.depth[i] {
                buffer.depth[i] = depth;
                buffer.face[i] = face;
                let mut b = [0.0f32; 3];
                for k in 0..3 {
                    b[order[k]] = (inv[k] / sum) as f32;
                }
                buffer.bary[i] = b;
            }
        }
    }
}

/// Edge function of the directed edge a → b at point (x, y): twice the signed area of
/// (a, b, p); positive inside a positively oriented triangle. Exact in i64 for |coordinates|
/// below 2^28.
fn edge(a: ScreenVertex, b: ScreenVertex, x: i64, y: i64) -> i64 {
    (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)
}

/// Whether points exactly on the directed edge a → b belong to the triangle: true when moving
/// the point by (−ε, −ε²) brings it inside. Exactly one of an edge and its reverse owns them.
fn owns_ties(a: ScreenVertex, b: ScreenVertex) -> bool {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    dy > 0 || (dy == 0 && dx < 0)
}

fn ceil_div(a: i64, b: i64) -> i64 {
    -((-a).div_euclid(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Camera at the origin looking down +z, f = 100 px, principal point (49.5, 49.5), 100².
    fn front_camera() -> Camera {
        let k = [[100.0, 0.0, 49.5], [0.0, 100.0, 49.5], [0.0, 0.0, 1.0]];
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        Camera::from_krt(k, id, [0.0; 3], 100, 100).expect("valid camera")
    }

    fn mesh(p: Vec<[f64; 3]>, t: Vec<[u32; 3]>) -> TriMesh {
        TriMesh::new(p, t).expect("valid test mesh")
    }

    #[test]
    fn single_triangle_area_and_depth() {
        // At z = 2 a triangle with legs 0.8 maps to legs of 40 px: area 800 px².
        let m = mesh(
            vec![[-0.4, -0.4, 2.0], [0.4, -0.4, 2.0], [-0.4, 0.4, 2.0]],
            vec![[0, 1, 2]],
        );
        let d = render_depth(&m, &front_camera());
        let n = d.covered();
        assert!((n as f64 - 800.0).abs() < 0.03 * 800.0, "covered {n}");
        let i = d.index(40, 40);
        assert_eq!(d.face[i], 0);
        assert_eq!(d.depth[i], 2.0);
        // Pixel (40, 40) is at (−0.19, −0.19, 2) = corners weighted (0.0125·… ): check the sum
        // and the position the barycentrics reproduce.
        let b = d.bary[i];
        let x = -0.4 * b[0] + 0.4 * b[1] - 0.4 * b[2];
        assert!((x - (40.0 - 49.5) / 100.0 * 2.0).abs() < 1e-6, "x {x}");
        assert!((b.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert_eq!(d.face[d.index(0, 0)], NONE);
        assert_eq!(d.depth[d.index(0, 0)], f32::INFINITY);
    }

    #[test]
    fn perspective_correct_depth_on_a_slanted_triangle() {
        // Plane z = 2 + x: depth at the pixel of camera ray (a, b, 1) is 2 / (1 − a).
        let m = mesh(
            vec![[-0.5, -0.5, 1.5], [0.5, -0.5, 2.5], [0.0, 0.6, 2.0]],
            vec![[0, 1, 2]],
        );
        let d = render_depth(&m, &front_camera());
        let i = d.index(55, 45);
        let a = (55.0 - 49.5) / 100.0;
        assert_eq!(d.face[i], 0);
        assert!(
            (d.depth[i] as f64 - 2.0 / (1.0 - a)).abs() < 1e-5,
            "{}",
            d.depth[i]
        );
    }

    #[test]
    fn shared_edges_cover_each_pixel_once() {
        // A 7×5 grid plane at z = 3 spanning 70 × 50 px. Offset 0: the diagonals pass through
        // pixel centres; offset 0.5 px: the vertical and horizontal edges do as well.
        let grid = crate::shapes::grid_plane(7, 5, 2.1, 1.5);
        let cam = front_camera();
        for shift in [0.0, 0.015] {
            let p: Vec<[f64; 3]> = grid
                .positions()
                .iter()
                .map(|q| [q[0] - 1.05 + shift, q[1] - 0.75 + shift, 3.0])
                .collect();
            let m = mesh(p, grid.triangles().to_vec());
            // How many triangles claim each pixel, drawing each face into its own buffer.
            let mut claims = vec![0u32; 100 * 100];
            for (f, t) in m.triangles().iter().enumerate() {
                let mut b = DepthBuffer::new(100, 100);
                draw_triangle(&mut b, &cam, f as u32, t.map(|v| m.position(v)));
                for (c, &face) in claims.iter_mut().zip(&b.face) {
                    *c += (face != NONE) as u32;
                }
            }
            assert!(
                claims.iter().all(|&c| c <= 1),
                "double count at shift {shift}"
            );
            assert_eq!(claims.iter().sum::<u32>(), 70 * 50, "shift {shift}");
            if shift == 0.0 {
                // u, v ∈ 49.5 ± 35 and 49.5 ± 25: columns 15..=84, rows 25..=74.
                for row in 0..100usize {
                    for column in 0..100usize {
                        let inside = (15..=84).contains(&column) && (25..=74).contains(&row);
                        assert_eq!(claims[row * 100 + column], inside as u32, "{column} {row}");
                    }
                }
            }
            assert_eq!(render_depth(&m, &cam).covered(), 70 * 50);
        }
    }

    #[test]
    fn nearer_triangle_wins_and_face_ids_are_kept() {
        let far = [[-1.0, -1.0, 4.0], [1.0, -1.0, 4.0], [0.0, 1.0, 4.0]];
        let near = [[-0.2, -0.2, 2.0], [0.2, -0.2, 2.0], [0.0, 0.2, 2.0]];
        let p: Vec<[f64; 3]> = far.iter().chain(near.iter()).cloned().collect();
        // Near face drawn first, then far face: order must not matter.
        let m = mesh(p, vec![[3, 4, 5], [0, 1, 2]]);
        let d = render_depth(&m, &front_camera());
        let centre = d.index(50, 50);
        assert_eq!((d.face[centre], d.depth[centre]), (0, 2.0));
        let side = d.index(50, 65);
        assert_eq!((d.face[side], d.depth[side]), (1, 4.0));
        assert_eq!(render_depth(&m, &front_camera()), d);
    }
}
