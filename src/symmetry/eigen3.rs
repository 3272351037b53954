//! Eigen-decomposition of symmetric 3 × 3 matrices by cyclic Jacobi rotations, for the
//! principal axes and the mirror-plane fit of [`super::plane_fit`].

/// Eigenvalues (ascending) and unit eigenvectors of the symmetric matrix `a` (row-major; only
/// symmetric input is meaningful). `vectors[k]` is the eigenvector of `values[k]`. Converges to
/// machine precision in a handful of sweeps; at most 64 sweeps. O(1).
pub(crate) fn symmetric_eigen(a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut a = a;
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let frob: f64 = a.iter().flatten().map(|x| x * x).sum();
    for _ in 0..64 {
        let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        if off <= 1e-32 * frob || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] != 0.0 {
                rotate(&mut a, &mut v, p, q);
            }
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let values = order.map(|k| a[k][k]);
    let vectors = order.map(|k| [v[0][k], v[1][k], v[2][k]]);
    (values, vectors)
}

/// One Jacobi rotation zeroing `a[p][q]`: A ← Pᵀ A P, V ← V P.
fn rotate(a: &mut [[f64; 3]; 3], v: &mut [[f64; 3]; 3], p: usize, q: usize) {
    let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    for row in a.iter_mut() {
        let (kp, kq) = (row[p], row[q]);
        row[p] = c * kp - s * kq;
        row[q] = s * kp + c * kq;
    }
    let (row_p, row_q) = (a[p], a[q]);
    for k in 0..3 {
        a[p][k] = c * row_p[k] - s * row_q[k];
        a[q][k] = s * row_p[k] + c * row_q[k];
    }
    for row in v.iter_mut() {
        let (kp, kq) = (row[p], row[q]);
        row[p] = c * kp - s * kq;
        row[q] = s * kp + c * kq;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenpairs_of_a_full_matrix() {
        let a = [[4.0, 1.0, -2.0], [1.0, 2.0, 0.5], [-2.0, 0.5, 3.0]];
        let (vals, vecs) = symmetric_eigen(a);
        assert!(vals[0] <= vals[1] && vals[1] <= vals[2]);
        // Trace and A v = λ v.
        assert!((vals.iter().sum::<f64>() - 9.0).abs() < 1e-12);
        for k in 0..3 {
            for r in 0..3 {
                let av: f64 = (0..3).map(|c| a[r][c] * vecs[k][c]).sum();
                assert!((av - vals[k] * vecs[k][r]).abs() < 1e-12);
            }
            let len: f64 = vecs[k].iter().map(|x| x * x).sum();
            assert!((len - 1.0).abs() < 1e-12);
        }
        let (d, _) = symmetric_eigen([[2.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 5.0]]);
        assert_eq!(d, [-1.0, 2.0, 5.0]);
    }
}
