//! Per-view exposure compensation before selection and blending (paper §6.1 assumes a constant
//! appearance across views; its conclusion names colour correction as the improvement, and the
//! views of issue 5 "disagree in exposure").
//!
//! Each view k gets one gain a_k,c per colour channel c, fitted by least squares against the
//! other views on the vertices they observe in common: with r_i,c the mean colour of the other
//! views at vertex i, a_k,c = Σ_i s_k,i,c r_i,c / Σ_i s_k,i,c², i over the vertices view k shares
//! with at least one other view. The fit is repeated a few times on the corrected colours (a
//! Gauss–Seidel sweep over the views) and the gains are normalised to a geometric mean of one
//! per channel, so the overall brightness stays that of the views on average. Gains are clamped
//! to [1/4, 4] and a view sharing no vertex keeps gain 1.

use super::views::ViewSamples;

/// Number of sweeps over the views (the fit converges in a few on ring-like view sets).
const SWEEPS: usize = 4;

/// Fits and applies per-view, per-channel gains to `samples` (one entry per view, same #V)
/// in place (module doc); returns the gains (views × RGB) that were applied. Observed flags and
/// angles are unchanged. Cost: O(SWEEPS · views · #V).
pub fn compensate_exposure(samples: &mut [ViewSamples]) -> Vec<[f32; 3]> {
    let n_views = samples.len();
    let mut gains = vec![[1.0f64; 3]; n_views];
    if n_views < 2 {
        return vec![[1.0; 3]; n_views];
    }
    let n = samples[0].observed.len();
    // Per-vertex sum of the corrected colours and count over all views.
    let mut sum = vec![[0.0f64; 3]; n];
    let mut count = vec![0u32; n];
    for s in samples.iter() {
        for i in (0..n).filter(|&i| s.observed[i]) {
            (0..3).for_each(|c| sum[i][c] += s.colors[i][c] as f64);
            count[i] += 1;
        }
    }
    for _ in 0..SWEEPS {
        for k in 0..n_views {
            let s = &samples[k];
            let mut num = [0.0f64; 3];
            let mut den = [0.0f64; 3];
            for i in (0..n).filter(|&i| s.observed[i] && count[i] > 1) {
                for c in 0..3 {
                    let own = s.colors[i][c] as f64 * gains[k][c];
                    let others = (sum[i][c] - own) / (count[i] - 1) as f64;
                    let raw = s.colors[i][c] as f64;
                    num[c] += raw * others;
                    den[c] += raw * raw;
                }
            }
            for c in 0..3 {
                let g = if den[c] > 0.0 {
                    (num[c] / den[c]).clamp(0.25, 4.0)
                } else {
                    1.0
                };
                for i in (0..n).filter(|&i| s.observed[i]) {
                    sum[i][c] += s.colors[i][c] as f64 * (g - gains[k][c]);
                }
                gains[k][c] = g;
            }
        }
    }
    for c in 0..3 {
        let log_mean = gains.iter().map(|g| g[c].ln()).sum::<f64>() / n_views as f64;
        let norm = (-log_mean).exp();
        gains.iter_mut().for_each(|g| g[c] *= norm);
    }
    for (s, g) in samples.iter_mut().zip(&gains) {
        for (col, &o) in s.colors.iter_mut().zip(&s.observed) {
            if o {
                *col = [0, 1, 2].map(|c| (col[c] as f64 * g[c]) as f32);
            }
        }
    }
    gains.iter().map(|g| g.map(|x| x as f32)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(colors: &[[f32; 3]], observed: &[bool]) -> ViewSamples {
        ViewSamples {
            colors: colors.to_vec(),
            angles: vec![0.5; colors.len()],
            observed: observed.to_vec(),
        }
    }

    #[test]
    fn recovers_relative_gains_with_unit_geometric_mean() {
        // The same texture seen at gains 2 and 0.5 (geometric mean 1): compensation must bring
        // both back to the texture itself, gains 1/2 and 2.
        let truth = [[0.2f32, 0.4, 0.1], [0.3, 0.1, 0.2], [0.1, 0.2, 0.3]];
        let a: Vec<[f32; 3]> = truth.iter().map(|c| c.map(|x| 2.0 * x)).collect();
        let b: Vec<[f32; 3]> = truth.iter().map(|c| c.map(|x| 0.5 * x)).collect();
        let mut samples = vec![view(&a, &[true; 3]), view(&b, &[true; 3])];
        let gains = compensate_exposure(&mut samples);
        for c in 0..3 {
            assert!((gains[0][c] - 0.5).abs() < 1e-4, "{gains:?}");
            assert!((gains[1][c] - 2.0).abs() < 1e-4, "{gains:?}");
        }
        for s in &samples {
            for (x, t) in s.colors.iter().zip(&truth) {
                (0..3).for_each(|c| assert!((x[c] - t[c]).abs() < 1e-4));
            }
        }
    }

    #[test]
    fn a_view_sharing_nothing_keeps_its_colours() {
        let mut samples = vec![
            view(&[[0.5; 3], [0.0; 3]], &[true, false]),
            view(&[[0.0; 3], [0.8; 3]], &[false, true]),
        ];
        let gains = compensate_exposure(&mut samples);
        assert_eq!(gains, vec![[1.0; 3]; 2]);
        assert_eq!(samples[0].colors[0], [0.5; 3]);
    }
}
