//! Non-rigid poses of the [`creature`]: same connectivity and symmetry map, but the mirror
//! symmetry of the embedding is broken (tail bent sideways, head turned, one front leg lifted),
//! as in the TOSCA poses the paper evaluates on (§5.1): the map stays valid intrinsically while
//! x ↦ −x no longer maps the surface to itself.

use super::creature::{creature, SymmetricShape};

/// The creature at `resolution` (see [`creature`]) deformed by `pose` (0 = rest, 1 = full pose,
/// clamped to [−1, 1]; negative values bend the other way): the tail bends sideways by up to
/// 0.8·pose rad, the head and neck turn by 0.6·pose rad about the vertical axis, and the front
/// leg on the +x side swings forward by 0.7·pose rad about its hip. Each part rotates about its
/// joint with a weight that ramps smoothly from 0 at the joint, so the surface stays smooth and
/// no face degenerates. Vertex order, triangles and `symmetry` are those of
/// `creature(resolution)`; `pose == 0` (or NaN) returns exactly `creature(resolution)`.
/// Cost: O(#V) after building the creature.
pub fn posed_creature(resolution: u32, pose: f64) -> SymmetricShape {
    let shape = creature(resolution);
    if pose == 0.0 || pose.is_nan() {
        return shape;
    }
    let pose = pose.clamp(-1.0, 1.0);
    let positions: Vec<[f64; 3]> = shape
        .mesh
        .positions()
        .iter()
        .map(|&p| lift_leg(turn_head(bend_tail(p, pose), pose), pose))
        .collect();
    let triangles = shape.mesh.triangles().to_vec();
    // Invariant: same triangles as a valid mesh, finite rotated positions.
    let mesh = crate::mesh::TriMesh::new(positions, triangles).expect("posed creature is valid");
    SymmetricShape {
        mesh,
        symmetry: shape.symmetry,
    }
}

/// Tail (behind the rump at z = −0.5): rotation about the vertical axis through the tail root,
/// by an angle growing from 0 at z = −0.5 to its full value at z = −0.65.
fn bend_tail(p: [f64; 3], pose: f64) -> [f64; 3] {
    let w = smoothstep(-0.5, -0.65, p[2]);
    rotate_y(p, [0.0, 0.0, -0.5], 0.8 * pose * w)
}

/// Neck and head (y above the back, z in the front half): rotation about the vertical axis
/// through the neck, ramping up from the top of the back to the base of the head.
fn turn_head(p: [f64; 3], pose: f64) -> [f64; 3] {
    let w = smoothstep(0.8, 1.0, p[1]) * smoothstep(-0.1, 0.1, p[2]);
    rotate_y(p, [0.0, 0.0, 0.35], 0.6 * pose * w)
}

/// Front leg on the +x side (weight ramps over x ∈ [−0.03, 0.03], inside the gap between the
/// legs, and z ∈ [0.1, 0.2], behind the front legs): rotation about the lateral axis through
/// the hip, ramping up from the belly (y = 0.42) to the lower leg (y = 0.1).
fn lift_leg(p: [f64; 3], pose: f64) -> [f64; 3] {
    let w =
        smoothstep(0.42, 0.1, p[1]) * smoothstep(-0.03, 0.03, p[0]) * smoothstep(0.1, 0.2, p[2]);
    rotate_x(p, [0.0, 0.4, 0.35], -0.7 * pose * w)
}

/// 0 at `a`, 1 at `b` (either order), C¹ cubic in between.
fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Rotates `p` by `angle` about the y axis through `c`, returned as `p + displacement` so that a
/// zero angle returns `p` exactly.
fn rotate_y(p: [f64; 3], c: [f64; 3], angle: f64) -> [f64; 3] {
    let (s, co) = angle.sin_cos();
    let (x, z) = (p[0] - c[0], p[2] - c[2]);
    let (dx, dz) = (co * x + s * z - x, -s * x + co * z - z);
    [p[0] + dx, p[1], p[2] + dz]
}

/// Rotates `p` by `angle` about the x axis through `c` (a positive angle turns +y towards +z),
/// as a displacement like [`rotate_y`].
fn rotate_x(p: [f64; 3], c: [f64; 3], angle: f64) -> [f64; 3] {
    let (s, co) = angle.sin_cos();
    let (y, z) = (p[1] - c[1], p[2] - c[2]);
    let (dy, dz) = (co * y - s * z - y, s * y + co * z - z);
    [p[0], p[1] + dy, p[2] + dz]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vec3::{cross, dot, sub};

    fn mirror_error(s: &SymmetricShape) -> f64 {
        let m = &s.mesh;
        (0..m.n_vertices())
            .map(|i| {
                let (p, q) = (m.position(i as u32), m.position(s.symmetry[i]));
                ((p[0] + q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn pose_zero_is_the_creature() {
        let (a, b) = (creature(1), posed_creature(1, 0.0));
        assert_eq!(a.mesh.positions(), b.mesh.positions());
        assert_eq!(mirror_error(&b), 0.0);
    }

    #[test]
    fn posed_creature_keeps_connectivity_and_breaks_mirror() {
        let rest = creature(1);
        for pose in [0.5, 1.0, -1.0, 3.0] {
            let s = posed_creature(1, pose);
            assert_eq!(s.mesh.triangles(), rest.mesh.triangles());
            assert_eq!(s.symmetry, rest.symmetry);
            let crossings = crate::shapes::creature::checks::self_intersections(&s.mesh);
            assert_eq!(crossings, 0, "pose {pose}");
            let err = mirror_error(&s);
            assert!(err > 0.05 * pose.abs(), "pose {pose}: mirror error {err}");
            let min_area = s
                .mesh
                .face_areas()
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min);
            assert!(min_area > 1e-5, "pose {pose}: smallest face {min_area}");
            // Non-rigid but gentle: areas change by a few percent at most overall.
            let ratio = s.mesh.total_area() / rest.mesh.total_area();
            assert!(
                (ratio - 1.0).abs() < 0.05,
                "pose {pose}: area ratio {ratio}"
            );
            // Orientation kept: every face normal stays within 90° of its rest normal.
            for f in 0..s.mesh.n_faces() {
                let [a, b, c] = s.mesh.triangles()[f].map(|v| s.mesh.position(v));
                let [d, e, g] = rest.mesh.triangles()[f].map(|v| rest.mesh.position(v));
                let n1 = cross(sub(b, a), sub(c, a));
                let n0 = cross(sub(e, d), sub(g, d));
                assert!(dot(n1, n0) > 0.0, "pose {pose}: face {f} flipped");
            }
        }
        let a = posed_creature(1, 0.7);
        let b = posed_creature(1, 0.7);
        assert_eq!(a.mesh.positions(), b.mesh.positions());
    }
}
