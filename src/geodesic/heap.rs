//! The priority queue of fast marching (paper §2.2): a 4-ary min-heap of (distance, vertex)
//! with lazy deletion (measured faster than a binary heap: half the depth, and the four children
//! of a node share a cache line).
//!
//! A vertex whose tentative distance decreases is pushed again; the stale entry is skipped when
//! popped (the caller compares the key with the vertex's current distance). Distances are
//! non-negative `f64`, whose IEEE bit patterns order like the values, so keys are `u64` and
//! comparisons are integer comparisons.

/// 4-ary min-heap of `(key, vertex)` pairs; keys are `f64::to_bits` of non-negative distances.
#[derive(Debug, Clone, Default)]
pub struct MinHeap {
    items: Vec<(u64, u32)>,
}

impl MinHeap {
    /// Removes every entry, keeping the allocation. Cost O(1).
    pub fn clear(&mut self) {
        self.items.clear();
    }

    /// Number of entries (stale ones included).
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether the heap is empty.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Inserts `vertex` with distance `dist` (≥ 0, not NaN). Cost O(log n).
    #[inline]
    pub fn push(&mut self, dist: f64, vertex: u32) {
        let item = (dist.to_bits(), vertex);
        let mut i = self.items.len();
        self.items.push(item);
        while i > 0 {
            let parent = (i - 1) / ARITY;
            if self.items[parent].0 <= item.0 {
                break;
            }
            self.items[i] = self.items[parent];
            i = parent;
        }
        self.items[i] = item;
    }

    /// Removes and returns the entry with the smallest distance, as `(dist, vertex)`.
    /// Cost O(log n).
    #[inline]
    pub fn pop(&mut self) -> Option<(f64, u32)> {
        let top = *self.items.first()?;
        // Invariant: the heap is non-empty here.
        let last = self.items.pop().unwrap_or(top);
        let n = self.items.len();
        if n > 0 {
            self.sift_down(last, n);
        }
        Some((f64::from_bits(top.0), top.1))
    }

    /// Places `item` at the root and moves it down to its place among `n` entries.
    #[inline]
    fn sift_down(&mut self, item: (u64, u32), n: usize) {
        let mut i = 0;
        loop {
            let first = ARITY * i + 1;
            if first >= n {
                break;
            }
            let last = (first + ARITY).min(n);
            let mut child = first;
            let mut key = self.items[first].0;
            for c in first + 1..last {
                let k = self.items[c].0;
                if k < key {
                    key = k;
                    child = c;
                }
            }
            if key >= item.0 {
                break;
            }
            self.items[i] = self.items[child];
            i = child;
        }
        self.items[i] = item;
    }
}

/// Children per node.
const ARITY: usize = 4;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_increasing_order() {
        let mut h = MinHeap::default();
        let values = [3.5, 0.0, 2.25, 7.0, 2.25, 1.0, 9.5, 0.5];
        for (i, &d) in values.iter().enumerate() {
            h.push(d, i as u32);
        }
        let mut out = Vec::new();
        while let Some((d, _)) = h.pop() {
            out.push(d);
        }
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        assert_eq!(out, sorted);
        assert!(h.is_empty());
    }

    #[test]
    fn interleaved_pushes_and_pops_stay_ordered() {
        // Deterministic pseudo-random values (64-bit LCG), popping every third push.
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut h, mut kept) = (MinHeap::default(), Vec::new());
        for i in 0..3000u32 {
            let d = next();
            h.push(d, i);
            kept.push(d);
            if i % 3 == 2 {
                let (d, _) = h.pop().expect("non-empty");
                let min = kept.iter().cloned().fold(f64::INFINITY, f64::min);
                assert_eq!(d, min);
                let at = kept.iter().position(|&x| x == d).expect("present");
                kept.swap_remove(at);
            }
        }
        assert_eq!(h.len(), kept.len());
    }
}
