//! Compressed lists of vertex sets (patches, grown patches, dual-graph rows): one flat array of
//! members and one of offsets, as in CSR matrices.

use serde::Serialize;

/// `len()` sets of `u32` indices stored flat; set `k` is `members[offsets[k]..offsets[k+1]]`,
/// sorted ascending without duplicates.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct IndexSets {
    offsets: Vec<u32>,
    members: Vec<u32>,
}

impl IndexSets {
    /// Builds sets from `(set, member)` pairs in any order; duplicates are dropped.
    /// `n_sets` fixes the number of sets (pairs with `set >= n_sets` are ignored).
    /// Cost O(P log P) for P pairs.
    pub fn from_pairs(n_sets: usize, mut pairs: Vec<(u32, u32)>) -> IndexSets {
        pairs.retain(|&(s, _)| (s as usize) < n_sets);
        pairs.sort_unstable();
        pairs.dedup();
        let mut offsets = vec![0u32; n_sets + 1];
        for &(s, _) in &pairs {
            offsets[s as usize + 1] += 1;
        }
        for k in 0..n_sets {
            offsets[k + 1] += offsets[k];
        }
        let members = pairs.into_iter().map(|(_, m)| m).collect();
        IndexSets { offsets, members }
    }

    /// Number of sets.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Whether there are no sets.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Members of set `k`, ascending.
    pub fn set(&self, k: usize) -> &[u32] {
        &self.members[self.offsets[k] as usize..self.offsets[k + 1] as usize]
    }

    /// Position of set `k`'s first member in the flat member array (sum of the earlier sets'
    /// sizes).
    pub fn offset(&self, k: usize) -> usize {
        self.offsets[k] as usize
    }

    /// Whether set `k` contains `v` (binary search).
    pub fn contains(&self, k: usize, v: u32) -> bool {
        self.set(k).binary_search(&v).is_ok()
    }

    /// Total number of memberships over all sets.
    pub fn total(&self) -> usize {
        self.members.len()
    }

    /// The transpose: for each of `n` elements, the sets that contain it (ascending).
    /// Cost O(total log total).
    pub fn transpose(&self, n: usize) -> IndexSets {
        let mut pairs = Vec::with_capacity(self.total());
        for (k, set) in self.iter().enumerate() {
            pairs.extend(set.iter().map(|&v| (v, k as u32)));
        }
        IndexSets::from_pairs(n, pairs)
    }

    /// Iterates over the sets in order.
    pub fn iter(&self) -> impl Iterator<Item = &[u32]> + '_ {
        (0..self.len()).map(move |k| self.set(k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_become_sorted_unique_sets() {
        let s = IndexSets::from_pairs(3, vec![(2, 5), (0, 3), (2, 1), (0, 3), (7, 1)]);
        assert_eq!(s.len(), 3);
        assert_eq!(s.set(0), &[3]);
        assert_eq!(s.set(1), &[] as &[u32]);
        assert_eq!(s.set(2), &[1, 5]);
        assert!(s.contains(2, 5) && !s.contains(2, 4));
        assert_eq!(s.total(), 3);
        let t = s.transpose(6);
        assert_eq!(
            (t.set(1), t.set(3), t.set(5), t.set(0)),
            (&[2][..], &[0][..], &[2][..], &[][..])
        );
    }
}
