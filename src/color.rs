//! Colour ramps for visualising per-vertex scalar fields (distances, patch labels) in PLY files
//! and previews. Not part of the paper; used by every application's outputs.

/// Control points of the ramp (dark blue → teal → green → yellow), sampled from a
/// perceptually ordered sequence.
const RAMP: [[f32; 3]; 5] = [
    [0.267, 0.005, 0.329],
    [0.230, 0.322, 0.546],
    [0.128, 0.567, 0.551],
    [0.369, 0.789, 0.383],
    [0.993, 0.906, 0.144],
];

/// Colour for a value `t` in [0, 1] (clamped; NaN gives the first colour), RGB in 0..=1.
pub fn ramp(t: f64) -> [f32; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (RAMP.len() - 1) as f64;
    let i = x.floor() as usize;
    if i + 1 >= RAMP.len() {
        return RAMP[RAMP.len() - 1];
    }
    let w = (x - i as f64) as f32;
    let (a, b) = (RAMP[i], RAMP[i + 1]);
    [
        a[0] + w * (b[0] - a[0]),
        a[1] + w * (b[1] - a[1]),
        a[2] + w * (b[2] - a[2]),
    ]
}

/// Colour used for values that are not finite (e.g. unreached vertices at +inf).
pub const UNREACHED: [f32; 3] = [0.6, 0.6, 0.6];

/// Colours for a scalar field: `values` (#V) are mapped linearly from [0, max finite value] onto
/// [`ramp`]; non-finite values get [`UNREACHED`]. Returns #V colours. Cost: O(#V).
pub fn scalar_colors(values: &[f64]) -> Vec<[f32; 3]> {
    let max = values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let scale = if max > 0.0 { 1.0 / max } else { 0.0 };
    values
        .iter()
        .map(|&v| {
            if v.is_finite() {
                ramp(v * scale)
            } else {
                UNREACHED
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_ends_and_midpoint() {
        assert_eq!(ramp(0.0), RAMP[0]);
        assert_eq!(ramp(1.0), RAMP[4]);
        assert_eq!(ramp(0.5), RAMP[2]);
        assert_eq!(ramp(-3.0), RAMP[0]);
        assert_eq!(ramp(f64::NAN), RAMP[0]);
    }

    #[test]
    fn scalar_colors_scale_to_max_and_mark_unreached() {
        let c = scalar_colors(&[0.0, 2.0, 4.0, f64::INFINITY]);
        assert_eq!(c[0], RAMP[0]);
        assert_eq!(c[1], RAMP[2]);
        assert_eq!(c[2], RAMP[4]);
        assert_eq!(c[3], UNREACHED);
    }
}
