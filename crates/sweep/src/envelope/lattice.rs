//! The refinement of an envelope: boxes on the index lattice of the dense grid (`n[k]`
//! points on axis k), split in two along every continuous axis while the points they hold
//! are not all of one class, down to boxes one lattice step wide. A categorical axis is
//! never split: each of its values is a slice of its own.

use super::Class;
use std::collections::HashMap;

/// A box of the lattice: `lo[k] ≤ c[k] ≤ hi[k]` (equal on a categorical axis).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cell {
    /// Lowest index on each axis.
    pub lo: Vec<usize>,
    /// Highest index on each axis.
    pub hi: Vec<usize>,
}

impl Cell {
    /// Whether some continuous axis is still more than one step wide.
    fn splittable(&self) -> bool {
        self.lo.iter().zip(&self.hi).any(|(l, h)| h - l > 1)
    }

    /// The corners (every combination of `lo`/`hi`), as lattice coordinates.
    pub fn corners(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::with_capacity(self.lo.len())];
        for k in 0..self.lo.len() {
            let ends: &[usize] = if self.lo[k] == self.hi[k] {
                &self.lo[k..=k]
            } else {
                &[self.lo[k], self.hi[k]]
            };
            let mut next = Vec::with_capacity(out.len() * ends.len());
            for c in &out {
                for &e in ends {
                    let mut c = c.clone();
                    c.push(e);
                    next.push(c);
                }
            }
            out = next;
        }
        out
    }

    /// The two halves along every axis wider than one step (2^m children).
    fn split(&self) -> Vec<Cell> {
        let mut out = vec![Cell {
            lo: Vec::new(),
            hi: Vec::new(),
        }];
        for k in 0..self.lo.len() {
            let (l, h) = (self.lo[k], self.hi[k]);
            let parts: Vec<(usize, usize)> = if h - l > 1 {
                let m = l + (h - l) / 2;
                vec![(l, m), (m, h)]
            } else {
                vec![(l, h)]
            };
            let mut next = Vec::with_capacity(out.len() * parts.len());
            for c in &out {
                for &(a, b) in &parts {
                    let mut c = c.clone();
                    c.lo.push(a);
                    c.hi.push(b);
                    next.push(c);
                }
            }
            out = next;
        }
        out
    }
}

/// The lattice, its boxes and the classes known so far.
#[derive(Debug, Clone)]
pub struct Refinement {
    /// Points per axis of the dense grid.
    pub n: Vec<usize>,
    /// Whether each axis is continuous (refined) or categorical.
    pub continuous: Vec<bool>,
    /// The boxes (leaves of the refinement tree).
    pub cells: Vec<Cell>,
    /// The class of every point evaluated, by point index.
    pub known: HashMap<usize, Class>,
    /// The coarse stride (lattice steps per coarse cell) on each continuous axis.
    pub stride: Vec<usize>,
}

/// The breakpoints of a continuous axis of `n` points at stride `s`: 0, s, 2s, …, n − 1.
pub fn breakpoints(n: usize, s: usize) -> Vec<usize> {
    let mut b: Vec<usize> = (0..n).step_by(s.max(1)).collect();
    if *b.last().unwrap_or(&0) != n - 1 {
        b.push(n - 1);
    }
    b
}

impl Refinement {
    /// The coarse boxes: about `coarse` cells per continuous axis, their width a power of
    /// two in lattice steps (so that halving ends at one step), the last one narrower.
    pub fn new(n: Vec<usize>, continuous: Vec<bool>, coarse: usize) -> Self {
        let stride: Vec<usize> = n
            .iter()
            .zip(&continuous)
            .map(|(&m, &c)| {
                if !c || m < 2 {
                    return 1;
                }
                let want = ((m - 1) as f64 / coarse.max(1) as f64).max(1.0);
                // The power of two nearest to the wanted width (in log).
                1usize << (want.log2().round() as u32).min(40)
            })
            .collect();
        let per_axis: Vec<Vec<(usize, usize)>> = n
            .iter()
            .zip(&continuous)
            .zip(&stride)
            .map(|((&m, &c), &s)| {
                if !c || m < 2 {
                    (0..m).map(|i| (i, i)).collect()
                } else {
                    breakpoints(m, s).windows(2).map(|w| (w[0], w[1])).collect()
                }
            })
            .collect();
        let mut cells = vec![Cell {
            lo: Vec::new(),
            hi: Vec::new(),
        }];
        for parts in &per_axis {
            let mut next = Vec::with_capacity(cells.len() * parts.len());
            for c in &cells {
                for &(a, b) in parts {
                    let mut c = c.clone();
                    c.lo.push(a);
                    c.hi.push(b);
                    next.push(c);
                }
            }
            cells = next;
        }
        Self {
            n,
            continuous,
            cells,
            known: HashMap::new(),
            stride,
        }
    }

    /// The point index of lattice coordinates (row-major, the last axis fastest).
    pub fn index(&self, c: &[usize]) -> usize {
        c.iter().zip(&self.n).fold(0, |i, (&ck, &nk)| i * nk + ck)
    }

    /// The lattice coordinates of a point index.
    pub fn coords(&self, mut i: usize) -> Vec<usize> {
        let mut c = vec![0; self.n.len()];
        for k in (0..self.n.len()).rev() {
            c[k] = i % self.n[k];
            i /= self.n[k];
        }
        c
    }

    /// The points the boxes' corners need that are not known yet, in index order.
    pub fn wanted(&self) -> Vec<usize> {
        let mut w: Vec<usize> = self
            .cells
            .iter()
            .flat_map(|c| c.corners())
            .map(|c| self.index(&c))
            .filter(|i| !self.known.contains_key(i))
            .collect();
        w.sort_unstable();
        w.dedup();
        w
    }

    /// Whether the known points in a box's closed extent are not all of one class.
    fn mixed(&self, cell: &Cell) -> bool {
        let d = self.n.len();
        let mut c = cell.lo.clone();
        let mut first: Option<Class> = None;
        loop {
            if let Some(&class) = self.known.get(&self.index(&c)) {
                match first {
                    None => first = Some(class),
                    Some(f) if f != class => return true,
                    _ => {}
                }
            }
            // The odometer over the box.
            let mut k = d;
            loop {
                if k == 0 {
                    return false;
                }
                k -= 1;
                if c[k] < cell.hi[k] {
                    c[k] += 1;
                    break;
                }
                c[k] = cell.lo[k];
            }
        }
    }

    /// Splits every box whose points are mixed and that is still wider than one step;
    /// whether any was split (none: the refinement is done).
    pub fn split(&mut self) -> bool {
        let mut any = false;
        let mut next = Vec::with_capacity(self.cells.len());
        for cell in std::mem::take(&mut self.cells) {
            if cell.splittable() && self.mixed(&cell) {
                any = true;
                next.extend(cell.split());
            } else {
                next.push(cell);
            }
        }
        self.cells = next;
        any
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coarse_cells_cover_the_axis_and_halve_down_to_one_step() {
        assert_eq!(breakpoints(64, 8), [0, 8, 16, 24, 32, 40, 48, 56, 63]);
        assert_eq!(breakpoints(5, 1), [0, 1, 2, 3, 4]);
        let r = Refinement::new(vec![64, 3], vec![true, false], 8);
        assert_eq!(r.stride, [8, 1]);
        // 8 cells along the first axis, one slice per category.
        assert_eq!(r.cells.len(), 24);
        let mut c = Cell {
            lo: vec![56, 1],
            hi: vec![63, 1],
        };
        let mut widths = vec![];
        while c.splittable() {
            c = c.split()[1].clone();
            widths.push(c.hi[0] - c.lo[0]);
        }
        assert_eq!(widths, [4, 2, 1]);
        assert_eq!(c.hi[0], 63);
    }

    #[test]
    fn index_and_coordinates_are_inverse() {
        let r = Refinement::new(vec![7, 5, 3], vec![true; 3], 2);
        for i in 0..105 {
            assert_eq!(r.index(&r.coords(i)), i);
        }
        assert_eq!(r.index(&[1, 0, 0]), 15);
    }

    /// A box whose corners agree but whose face holds a point of another class (put there
    /// by its neighbour's refinement) is split too.
    #[test]
    fn a_class_change_on_a_face_splits_the_box() {
        let mut r = Refinement::new(vec![9, 9], vec![true, true], 1);
        assert_eq!(r.cells.len(), 1);
        for i in r.wanted() {
            r.known.insert(i, Class::Stable);
        }
        assert!(!r.split());
        r.known.insert(r.index(&[4, 8]), Class::Unstable);
        assert!(r.split());
        assert_eq!(r.cells.len(), 4);
    }
}
