//! Mirror planes for bilateral symmetry (paper §1.4: the symmetry i ↦ i' of a bilaterally
//! symmetric shape is a reflection about a plane). A [`Plane`] holds the points x with
//! n·x = offset; [`Plane::reflect`] is the mirror map x ↦ x − 2(n·x − offset) n.

use crate::mesh::TriMesh;
use crate::vec3::{dot, sub};

/// A coordinate axis, naming the plane through the mesh centroid normal to it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// The x axis (plane x = const).
    X,
    /// The y axis (plane y = const).
    Y,
    /// The z axis (plane z = const).
    Z,
}

impl std::str::FromStr for Axis {
    type Err = String;
    /// Parses `x`, `y` or `z` (any case).
    fn from_str(s: &str) -> Result<Axis, String> {
        match s.to_ascii_lowercase().as_str() {
            "x" => Ok(Axis::X),
            "y" => Ok(Axis::Y),
            "z" => Ok(Axis::Z),
            _ => Err(format!("'{s}' is not an axis (expected x, y or z)")),
        }
    }
}

/// A plane: the points x with `normal · x = offset`. `normal` is a unit vector: build planes
/// with [`Plane::through`] or [`Plane::axis`], which guarantee it; with a non-unit normal
/// [`Plane::reflect`] is not a reflection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Unit normal.
    pub normal: [f64; 3],
    /// Signed distance of the plane from the origin along `normal` (position units).
    pub offset: f64,
}

impl Plane {
    /// The plane through `point` (xyz) with normal along `normal` (any non-zero length; it is
    /// normalised). Returns `None` when `normal` is zero or not finite. O(1).
    pub fn through(point: [f64; 3], normal: [f64; 3]) -> Option<Plane> {
        let len = dot(normal, normal).sqrt();
        if !(len.is_finite() && len > 0.0) {
            return None;
        }
        let n = scale(normal, 1.0 / len);
        Some(Plane {
            normal: n,
            offset: dot(n, point),
        })
    }

    /// The plane normal to `axis` through the area-weighted centroid of `mesh` (the centroid of
    /// its surface, Σ A_i x_i / Σ A_i with barycentric vertex areas A_i; the vertex mean when
    /// the surface has zero area). O(#V).
    pub fn axis(axis: Axis, mesh: &TriMesh) -> Plane {
        let mut normal = [0.0; 3];
        normal[axis as usize] = 1.0;
        let c = centroid(mesh);
        Plane {
            normal,
            offset: dot(normal, c),
        }
    }

    /// The mirror image of `p` (xyz): p − 2 (n·p − offset) n. O(1).
    pub fn reflect(&self, p: [f64; 3]) -> [f64; 3] {
        let s = 2.0 * self.signed_distance(p);
        [
            p[0] - s * self.normal[0],
            p[1] - s * self.normal[1],
            p[2] - s * self.normal[2],
        ]
    }

    /// Signed distance n·p − offset of `p` (xyz) from the plane, positive on the normal's side.
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        dot(self.normal, p) - self.offset
    }

    /// The same plane with the opposite orientation (−n, −offset).
    pub fn flipped(&self) -> Plane {
        Plane {
            normal: scale(self.normal, -1.0),
            offset: -self.offset,
        }
    }

    /// Whether `other` is the same set of points up to `tol`, in either orientation: the normals
    /// differ by at most `tol` (Euclidean) and the offsets by at most `tol` (position units).
    pub fn approx_eq(&self, other: &Plane, tol: f64) -> bool {
        let close = |o: &Plane| {
            let d = sub(self.normal, o.normal);
            dot(d, d).sqrt() <= tol && (self.offset - o.offset).abs() <= tol
        };
        close(other) || close(&other.flipped())
    }
}

/// Area-weighted centroid of `mesh` (barycentric vertex areas), or the vertex mean when the
/// total area is zero. O(#V).
pub(crate) fn centroid(mesh: &TriMesh) -> [f64; 3] {
    let areas = mesh.vertex_areas();
    let total: f64 = areas.iter().sum();
    let mut c = [0.0; 3];
    if total > 0.0 {
        for (p, &a) in mesh.positions().iter().zip(areas) {
            for k in 0..3 {
                c[k] += a * p[k];
            }
        }
        scale(c, 1.0 / total)
    } else {
        for p in mesh.positions() {
            for k in 0..3 {
                c[k] += p[k];
            }
        }
        scale(c, 1.0 / mesh.n_vertices().max(1) as f64)
    }
}

pub(crate) fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflect_about_oblique_plane() {
        // Plane x + y = 2 (normal (1,1)/√2, offset √2): (0,0,5) ↦ (2,2,5).
        let p = Plane::through([1.0, 1.0, 0.0], [1.0, 1.0, 0.0]).unwrap();
        assert!((p.offset - 2f64.sqrt()).abs() < 1e-15);
        let r = p.reflect([0.0, 0.0, 5.0]);
        assert!((r[0] - 2.0).abs() < 1e-14 && (r[1] - 2.0).abs() < 1e-14 && r[2] == 5.0);
        assert!(p.approx_eq(&p.flipped(), 0.0));
        assert!(Plane::through([0.0; 3], [0.0; 3]).is_none());
        assert_eq!("Y".parse::<Axis>(), Ok(Axis::Y));
    }

    #[test]
    fn axis_plane_through_area_centroid() {
        // Unit grid translated to [3,4]×[0,1]: centroid x = 3.5.
        let g = crate::shapes::grid_plane(4, 4, 1.0, 1.0);
        let moved: Vec<[f64; 3]> = g
            .positions()
            .iter()
            .map(|p| [p[0] + 3.0, p[1], p[2]])
            .collect();
        let m = TriMesh::new(moved, g.triangles().to_vec()).unwrap();
        let p = Plane::axis(Axis::X, &m);
        assert_eq!(p.normal, [1.0, 0.0, 0.0]);
        assert!((p.offset - 3.5).abs() < 1e-14);
    }
}
