//! Unfolding of obtuse triangles for fast marching (paper §2.2: "unfolding of obtuse triangles
//! for numerical stability"; Kimmel & Sethian 1998, §4).
//!
//! At an obtuse corner C of triangle (A, B, C) a front coming through AB may reach C from a
//! direction no update through A and B can represent. Kimmel & Sethian split the angle at C by a
//! virtual edge to a vertex D found by unfolding the faces beyond AB into the plane of the
//! triangle, walking along the bisector of the angle at C until the unfolded vertex D lies in the
//! sector where both ∠ACD and ∠DCB are acute. C is then updated from (A, D) and (D, B).

use crate::mesh::{TriMesh, NONE};

/// Most faces crossed while looking for D; beyond this the plain triangle is kept.
pub const MAX_UNFOLD_STEPS: usize = 12;

/// For the obtuse corner `k` of face `f`, the vertex D and its position in the plane of the
/// triangle, in the frame A = (0, 0), B = (|AB|, 0), C = (`c_xy`), where A and B are corners
/// `k+1` and `k+2`. `c_xy` must have y > 0. Every vertex unfolded on the way (D last) is
/// appended to `strip`, so a masked run can check that the unfolded strip lies in the mask.
/// Returns `None` when the walk meets a boundary or non-manifold edge, returns to C, or takes
/// more than [`MAX_UNFOLD_STEPS`] faces (`strip` may then hold the vertices tried).
/// Cost O([`MAX_UNFOLD_STEPS`]).
pub fn unfold_obtuse(
    mesh: &TriMesh,
    f: usize,
    k: usize,
    c_xy: [f64; 2],
    strip: &mut Vec<u32>,
) -> Option<(u32, [f64; 2])> {
    let t = mesh.triangles()[f];
    let (vc, va, vb) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
    let ab = mesh.distance(va, vb);
    let (a2, b2) = ([0.0, 0.0], [ab, 0.0]);
    // Bisector of the angle at C: the walk direction.
    let ua = unit(sub(a2, c_xy))?;
    let ub = unit(sub(b2, c_xy))?;
    let m = [ua[0] + ub[0], ua[1] + ub[1]];
    let (mut p, mut q) = ((va, a2), (vb, b2));
    let mut g = mesh.face_neighbors()[f][k];
    for _ in 0..MAX_UNFOLD_STEPS {
        if g == NONE {
            return None;
        }
        let tg = mesh.triangles()[g as usize];
        let ir = tg.iter().position(|&v| v != p.0 && v != q.0)?;
        let vd = tg[ir];
        if vd == vc {
            return None;
        }
        strip.push(vd);
        let d2 = place(
            p.1,
            q.1,
            mesh.distance(p.0, vd),
            mesh.distance(q.0, vd),
            c_xy,
        )?;
        let cd = sub(d2, c_xy);
        if dot(cd, ua) > 0.0 && dot(cd, ub) > 0.0 {
            return Some((vd, d2));
        }
        // D on A's side of the bisector: the ray leaves through (D, Q), else through (P, D).
        let a_side = cross(m, ua) * cross(m, cd) > 0.0;
        let ip = tg.iter().position(|&v| v == p.0)?;
        let iq = tg.iter().position(|&v| v == q.0)?;
        if a_side {
            g = mesh.face_neighbors()[g as usize][ip];
            p = (vd, d2);
        } else {
            g = mesh.face_neighbors()[g as usize][iq];
            q = (vd, d2);
        }
    }
    None
}

/// The point at distances `pd` from `p` and `qd` from `q`, on the side of line PQ away from `c`.
fn place(p: [f64; 2], q: [f64; 2], pd: f64, qd: f64, c: [f64; 2]) -> Option<[f64; 2]> {
    let e = sub(q, p);
    let len = dot(e, e).sqrt();
    if len <= 0.0 {
        return None;
    }
    let x = (pd * pd - qd * qd + len * len) / (2.0 * len);
    let h = (pd * pd - x * x).max(0.0).sqrt();
    let (u, n) = ([e[0] / len, e[1] / len], [-e[1] / len, e[0] / len]);
    let side = if dot(n, sub(c, p)) > 0.0 { -1.0 } else { 1.0 };
    Some([
        p[0] + x * u[0] + side * h * n[0],
        p[1] + x * u[1] + side * h * n[1],
    ])
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn unit(a: [f64; 2]) -> Option<[f64; 2]> {
    let l = dot(a, a).sqrt();
    (l > 0.0).then(|| [a[0] / l, a[1] / l])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat strip: the obtuse triangle (0, 1, 2) with C = 2 at (0.5, 0.1) over AB, and below
    /// AB a fan of faces ending in a vertex straight below C.
    #[test]
    fn finds_the_vertex_below_a_flat_obtuse_corner() {
        let p = vec![
            [0.0, 0.0, 0.0],  // A
            [1.0, 0.0, 0.0],  // B
            [0.5, 0.1, 0.0],  // C, angle at C ≈ 157°
            [0.5, -0.8, 0.0], // D
        ];
        let t = vec![[2, 0, 1], [0, 3, 1]];
        let mesh = TriMesh::new(p, t).expect("valid mesh");
        let mut strip = Vec::new();
        let (d, xy) = unfold_obtuse(&mesh, 0, 0, [0.5, 0.1], &mut strip).expect("D found");
        assert_eq!(d, 3);
        assert_eq!(strip, [3]);
        assert!((xy[0] - 0.5).abs() < 1e-12 && (xy[1] + 0.8).abs() < 1e-12);
    }

    #[test]
    fn stops_at_a_boundary() {
        let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 0.1, 0.0]];
        let mesh = TriMesh::new(p, vec![[2, 0, 1]]).expect("valid mesh");
        assert_eq!(
            unfold_obtuse(&mesh, 0, 0, [0.5, 0.1], &mut Vec::new()),
            None
        );
    }
}
