//! Identical delay vectors gathered into groups, so that neighbour searches see each
//! distinct vector once: a flat stretch of a series (or coarsely quantised data) holds
//! thousands of copies of one vector, and a search that enumerated every copy would take
//! time quadratic in the length of the stretch.

use std::collections::HashMap;

/// Distinct vectors and, for each, the indices of the points equal to it (ascending).
pub(crate) struct Groups<const K: usize> {
    /// One vector per group, in order of first appearance.
    pub unique: Vec<[f64; K]>,
    /// Group `g`'s members are `members[start[g]..start[g + 1]]`.
    start: Vec<usize>,
    members: Vec<usize>,
}

impl<const K: usize> Groups<K> {
    /// Groups the points (`-0.0` and `0.0` are one value).
    pub fn new(pts: &[[f64; K]]) -> Self {
        let mut ids: HashMap<[u64; K], usize> = HashMap::with_capacity(pts.len());
        let mut unique = Vec::new();
        let group_of: Vec<usize> = pts
            .iter()
            .map(|p| {
                let key = p.map(|v| (v + 0.0).to_bits());
                *ids.entry(key).or_insert_with(|| {
                    unique.push(*p);
                    unique.len() - 1
                })
            })
            .collect();
        let mut start = vec![0usize; unique.len() + 1];
        for &g in &group_of {
            start[g + 1] += 1;
        }
        for g in 0..unique.len() {
            start[g + 1] += start[g];
        }
        let mut fill = start.clone();
        let mut members = vec![0usize; pts.len()];
        for (i, &g) in group_of.iter().enumerate() {
            members[fill[g]] = i;
            fill[g] += 1;
        }
        Groups {
            unique,
            start,
            members,
        }
    }

    /// Group `g`'s members with `|i − j| > w`: those before the window and those after.
    fn outside(&self, g: usize, i: usize, w: usize) -> (&[usize], &[usize]) {
        let m = &self.members[self.start[g]..self.start[g + 1]];
        let lo = m.partition_point(|&j| j + w < i);
        let hi = m.partition_point(|&j| j <= i + w);
        (&m[..lo], &m[hi..])
    }

    /// The smallest member of group `g` outside the Theiler window of point `i`.
    pub fn first_outside(&self, g: usize, i: usize, w: usize) -> Option<usize> {
        let (before, after) = self.outside(g, i, w);
        before.first().or(after.first()).copied()
    }

    /// Calls `f` on group `g`'s members outside the window of `i`, ascending, at most
    /// `limit` of them.
    pub fn each_outside(&self, g: usize, i: usize, w: usize, limit: usize, f: impl FnMut(usize)) {
        let (before, after) = self.outside(g, i, w);
        before.iter().chain(after).take(limit).copied().for_each(f);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_hold_equal_points_in_order() {
        let pts = [[1.0], [2.0], [1.0], [-0.0], [0.0], [1.0]];
        let g = Groups::new(&pts);
        assert_eq!(g.unique, vec![[1.0], [2.0], [-0.0]]);
        let mut v = Vec::new();
        g.each_outside(0, 2, 1, 10, |j| v.push(j));
        assert_eq!(v, vec![0, 5]);
        assert_eq!(g.first_outside(0, 0, 2), Some(5));
        assert_eq!(g.first_outside(0, 2, 3), None);
        v.clear();
        g.each_outside(0, 5, 0, 2, |j| v.push(j));
        assert_eq!(v, vec![0, 2]);
    }
}
