//! Triangle update rules of fast marching (paper §2.2; Kimmel & Sethian 1998, §3).
//!
//! Every rule works in the local frame of one triangle: the two frozen vertices at
//! A = (0, 0) and B = (c, 0), the vertex C to update at (x, y) with y > 0. Given the frozen
//! values `ta = T(A)` and `tb = T(B)` it returns the tentative value of C through the face, or
//! `+inf` when the front does not reach C through the inside of the edge AB (the caller then
//! keeps the edge updates `T(A) + |AC|`, `T(B) + |BC|`, which it computes anyway).
//!
//! - [`UpdateRule::Circular`]: the distance from a virtual point source S below AB with
//!   |S − A| = T(A) and |S − B| = T(B); exact when the front really is a circle in the unfolding
//!   (so exact on flat meshes). Accepted when the segment S→C crosses AB.
//! - [`UpdateRule::Planar`]: the classic planar-front update: the plane wave of unit slowness that
//!   passes A at T(A) and B at T(B), accepted when its characteristic through C crosses AB.

/// Which triangle update fast marching uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpdateRule {
    /// Virtual point-source update (default; 0.2–0.8% mean relative error on the references).
    #[default]
    Circular,
    /// Kimmel–Sethian planar-front update (kept for comparison; about 2–3× less accurate).
    Planar,
}

/// Local frame of a triangle update: the edge AB of length `c` along the x axis and the
/// updated vertex C at (`x`, `y`), `y ≥ 0`; `c = 0` marks a degenerate edge, whose updates
/// always fail. Lengths in mesh units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// |AB|.
    pub c: f64,
    /// x coordinate of C.
    pub x: f64,
    /// y coordinate of C (≥ 0).
    pub y: f64,
}

impl Frame {
    /// The frame of C = (x, y) over the edge from `a` to `b`, all three given as planar points.
    /// C's side of the line AB becomes y ≥ 0. Cost O(1).
    pub fn from_points(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Frame {
        let e = [b[0] - a[0], b[1] - a[1]];
        let len = (e[0] * e[0] + e[1] * e[1]).sqrt();
        let p = [c[0] - a[0], c[1] - a[1]];
        if len <= 0.0 {
            return Frame::degenerate();
        }
        let x = (p[0] * e[0] + p[1] * e[1]) / len;
        let y = ((e[0] * p[1] - e[1] * p[0]) / len).abs();
        Frame { c: len, x, y }
    }

    /// The frame of a triangle given by its side lengths: `ab` = |AB|, `ac` = |AC|, `bc` = |BC|.
    /// Cost O(1).
    pub fn from_lengths(ab: f64, ac: f64, bc: f64) -> Frame {
        if ab <= 0.0 {
            return Frame::degenerate();
        }
        let x = (ac * ac + ab * ab - bc * bc) / (2.0 * ab);
        let y = (ac * ac - x * x).max(0.0).sqrt();
        Frame { c: ab, x, y }
    }

    /// A frame whose updates always fail (zero-length edge): only edge updates apply.
    fn degenerate() -> Frame {
        Frame {
            c: 0.0,
            x: 0.0,
            y: 0.0,
        }
    }
}

/// Relative slack allowed when the virtual source barely fails to exist (rounding).
const SLACK: f64 = 1e-9;

/// Circular (virtual point source) update of C from `ta = T(A)` and `tb = T(B)`, both ≥ 0, in
/// frame `f`. Returns `|S − C|`, or `+inf` when S does not exist or S→C misses the edge AB.
/// Cost: one square root for S, one for the distance.
#[inline]
pub fn circular(f: &Frame, ta: f64, tb: f64) -> f64 {
    if f.c <= 0.0 || f.y <= 0.0 {
        return f64::INFINITY;
    }
    let xs = 0.5 * ((ta * ta - tb * tb) / f.c + f.c);
    let h2 = ta * ta - xs * xs;
    if h2 < -SLACK * ta * ta {
        return f64::INFINITY;
    }
    let ys = h2.max(0.0).sqrt(); // S = (xs, -ys)
    let dy = f.y + ys;
    let dx = f.x - xs;
    // Crossing of S→C with y = 0, relative to S: xs + dx * ys / dy must lie in [0, c].
    let cross = xs * dy + dx * ys;
    if cross < 0.0 || cross > f.c * dy {
        return f64::INFINITY;
    }
    (dx * dx + dy * dy).sqrt()
}

/// Planar-front update (Kimmel & Sethian 1998) of C from `ta`, `tb` in frame `f`: the plane wave
/// with unit gradient g, g·(B − A) = T(B) − T(A), moving towards C. Returns `T(A) + g·(C − A)`,
/// or `+inf` when |T(B) − T(A)| > |AB| or the characteristic through C misses AB. Cost O(1).
#[inline]
pub fn planar(f: &Frame, ta: f64, tb: f64) -> f64 {
    if f.c <= 0.0 || f.y <= 0.0 {
        return f64::INFINITY;
    }
    let gx = (tb - ta) / f.c;
    if gx.abs() >= 1.0 {
        return f64::INFINITY;
    }
    let gy = (1.0 - gx * gx).sqrt();
    // Backward characteristic C − s g hits y = 0 at x − gx y / gy.
    let hit = f.x * gy - gx * f.y;
    if hit < 0.0 || hit > f.c * gy {
        return f64::INFINITY;
    }
    ta + gx * f.x + gy * f.y
}

/// The update of `rule`; see [`circular`] and [`planar`].
#[inline]
pub fn update(rule: UpdateRule, f: &Frame, ta: f64, tb: f64) -> f64 {
    match rule {
        UpdateRule::Circular => circular(f, ta, tb),
        UpdateRule::Planar => planar(f, ta, tb),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance from a point source at `s` to `p`.
    fn dist(s: [f64; 2], p: [f64; 2]) -> f64 {
        ((s[0] - p[0]).powi(2) + (s[1] - p[1]).powi(2)).sqrt()
    }

    #[test]
    fn circular_is_exact_for_a_point_source() {
        let (a, b, c) = ([0.0, 0.0], [1.0, 0.0], [0.4, 0.9]);
        let s = [0.3, -2.0];
        let f = Frame::from_points(a, b, c);
        let t = circular(&f, dist(s, a), dist(s, b));
        assert!((t - dist(s, c)).abs() < 1e-12, "{t} vs {}", dist(s, c));
    }

    #[test]
    fn circular_rejects_a_path_outside_the_edge() {
        // Source far to the left: S→C passes left of A.
        let (a, b, c) = ([0.0, 0.0], [1.0, 0.0], [0.1, 1.0]);
        let s = [-3.0, -0.2];
        let f = Frame::from_points(a, b, c);
        assert_eq!(circular(&f, dist(s, a), dist(s, b)), f64::INFINITY);
    }

    #[test]
    fn planar_is_exact_for_a_plane_wave() {
        let f = Frame::from_lengths(1.0, 0.8, 0.9);
        // Plane wave with direction (0.28, 0.96) and T = 1 at A.
        let g = [0.28, 0.96];
        let t = |p: [f64; 2]| 1.0 + g[0] * p[0] + g[1] * p[1];
        let got = planar(&f, t([0.0, 0.0]), t([1.0, 0.0]));
        assert!((got - t([f.x, f.y])).abs() < 1e-12);
    }

    #[test]
    fn frames_from_lengths_and_points_agree() {
        let (a, b, c) = ([0.2, 0.1], [1.4, -0.3], [0.5, 1.0]);
        let p = Frame::from_points(a, b, c);
        let l = Frame::from_lengths(dist(a, b), dist(a, c), dist(b, c));
        assert!((p.c - l.c).abs() < 1e-12 && (p.x - l.x).abs() < 1e-12);
        assert!((p.y - l.y).abs() < 1e-12);
    }
}
