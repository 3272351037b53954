//! A per-vertex RGB texture stored channel by channel, the unit of data of texture synthesis
//! (paper §6.2): database subjects, targets and results all share the database's vertices.

/// Per-vertex colour of one mesh, three channels of #V values each (R, G, B, nominally 0..=1).
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// R, G and B, each #V.
    pub channels: [Vec<f64>; 3],
}

impl Texture {
    /// A texture from per-vertex colours (#V RGB). Cost O(#V).
    pub fn from_colors(colors: &[[f32; 3]]) -> Texture {
        let channel = |c: usize| colors.iter().map(|x| x[c] as f64).collect();
        Texture {
            channels: [channel(0), channel(1), channel(2)],
        }
    }

    /// The texture as per-vertex colours (#V RGB), clamped to 0..=1 for writing. Cost O(#V).
    pub fn to_colors(&self) -> Vec<[f32; 3]> {
        (0..self.len())
            .map(|v| self.color(v).map(|x| x.clamp(0.0, 1.0) as f32))
            .collect()
    }

    /// Colour of vertex `v` (must be < [`Texture::len`]).
    pub fn color(&self, v: usize) -> [f64; 3] {
        [
            self.channels[0][v],
            self.channels[1][v],
            self.channels[2][v],
        ]
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.channels[0].len()
    }

    /// Whether the texture has no vertex.
    pub fn is_empty(&self) -> bool {
        self.channels[0].is_empty()
    }
}
