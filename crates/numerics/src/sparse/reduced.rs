//! The Newton matrix `I − cJ` of a system with second-order states, reduced to the rest.
//! A position `p` whose rate is a velocity, `ṗ = x_v` (a lumped-mass node's `ṙ = v`),
//! makes row `p` of `J` the unit vector `e_v`. Then `(I − cJ) x = b` gives
//! `x_p = b_p + c x_v`, and the other states `R` solve
//!
//! `(I − c J_RR − c² J_RP E) x_R = b_R + c J_RP b_P`
//!
//! (`E` takes each position to its velocity). For a chain of nodes this is half the size
//! and block tridiagonal in the levels of a breadth-first search from the chain's end
//! (node after node, 3 × 3 blocks), where the full matrix is banded with the widest
//! coupling (the vehicle's) setting the band everywhere.

use super::Sparsity;
use super::block_tridiagonal::{BlockTridiagonal, Entry};

/// Not a position (in [`ReducedLu`]'s map from states to velocities).
const NONE: usize = usize::MAX;

/// The factorisation of `I − cJ` for a [`Sparsity`] with second-order states, reused
/// like [`BandLu`](super::BandLu): `factor_shifted` once, then any number of solves.
#[derive(Debug, Clone)]
pub struct ReducedLu {
    n: usize,
    /// `reduced[a]`: the state at reduced position `a` (block after block).
    reduced: Vec<usize>,
    /// The positions' `(p, v)`.
    pairs: Vec<(usize, usize)>,
    /// Storage indices of `J` entering the reduced matrix times `c` (`J_RR`) and times
    /// `c²` (`J_RP E`), with where they go.
    linear: Vec<(usize, Entry)>,
    square: Vec<(usize, Entry)>,
    /// The reduced diagonal (the identity).
    ones: Vec<Entry>,
    /// `J_RP` for the right-hand side, by reduced rows (`coupling_start`, one more than
    /// rows): each entry's position and storage index in `J`.
    coupling_start: Vec<usize>,
    coupling: Vec<(usize, usize)>,
    /// `c J` at the coupling's entries, and `c`, from the last factorisation.
    coupling_values: Vec<f64>,
    c: f64,
    blocks: BlockTridiagonal,
    x: Vec<f64>,
    /// The right-hand sides as rows (`n × k`), for `solve_many`.
    rows: Vec<f64>,
}

impl ReducedLu {
    /// The reduced matrix of `sparsity` (which names its second-order states), its blocks
    /// from a breadth-first search in the sparsity's order.
    pub fn new(sparsity: &Sparsity) -> Self {
        let pattern = &sparsity.pattern;
        let n = pattern.dim();
        let mut velocity = vec![NONE; n];
        for &(p, v) in &sparsity.second_order {
            velocity[p] = v;
        }
        let target = |j: usize| if velocity[j] == NONE { j } else { velocity[j] };
        // The reduced matrix's graph, symmetrised.
        let mut adjacent = vec![Vec::new(); n];
        for r in (0..n).filter(|&r| velocity[r] == NONE) {
            for &j in pattern.row(r) {
                let t = target(j);
                if t != r {
                    adjacent[r].push(t);
                    adjacent[t].push(r);
                }
            }
        }
        let (reduced, sizes) = levels(&sparsity.order, &velocity, &adjacent);
        let blocks = BlockTridiagonal::new(&sizes);
        let mut position = vec![NONE; n];
        for (a, &s) in reduced.iter().enumerate() {
            position[s] = a;
        }
        let place = |r: usize, j: usize| {
            blocks
                .entry(position[r], position[j])
                .expect("breadth-first levels couple only neighbouring blocks")
        };
        let (mut linear, mut square, mut coupling) = (Vec::new(), Vec::new(), Vec::new());
        let mut coupling_start = vec![0];
        for &r in &reduced {
            for (k, &j) in pattern.row_range(r).zip(pattern.row(r)) {
                if velocity[j] == NONE {
                    linear.push((k, place(r, j)));
                } else {
                    square.push((k, place(r, velocity[j])));
                    coupling.push((j, k));
                }
            }
            coupling_start.push(coupling.len());
        }
        Self {
            n,
            ones: (0..reduced.len())
                .map(|a| place(reduced[a], reduced[a]))
                .collect(),
            coupling_values: vec![0.0; coupling.len()],
            x: vec![0.0; reduced.len()],
            rows: Vec::new(),
            reduced,
            pairs: sparsity.second_order.clone(),
            linear,
            square,
            coupling_start,
            coupling,
            c: 0.0,
            blocks,
        }
    }

    /// Number of unknowns after the reduction.
    pub fn reduced_dim(&self) -> usize {
        self.reduced.len()
    }

    /// The sizes of the diagonal blocks, in order.
    pub fn block_sizes(&self) -> Vec<usize> {
        (0..self.blocks.blocks())
            .map(|i| self.blocks.size(i))
            .collect()
    }

    /// Multiply–add operations of one factorisation.
    pub fn factor_cost(&self) -> usize {
        self.blocks.factor_cost() + self.linear.len() + self.square.len()
    }

    /// Factors `I − c J`, `J` given by its `values` on the pattern of the [`Sparsity`] this
    /// was made for (the positions' rows are taken to be `e_v`); `Err(s)` if the pivot of
    /// state `s` is zero or not finite.
    pub fn factor_shifted(&mut self, values: &[f64], c: f64) -> Result<(), usize> {
        let m = &mut self.blocks;
        m.clear();
        for &e in &self.ones {
            m.add(e, 1.0);
        }
        for &(k, e) in &self.linear {
            m.add(e, -c * values[k]);
        }
        let c2 = c * c;
        for &(k, e) in &self.square {
            m.add(e, -c2 * values[k]);
        }
        for (w, &(_, k)) in self.coupling_values.iter_mut().zip(&self.coupling) {
            *w = c * values[k];
        }
        self.c = c;
        m.factor().map_err(|a| self.reduced[a])
    }

    /// Solves `(I − c J) x = b` in place (`b` becomes `x`), in the system's state order.
    pub fn solve(&mut self, b: &mut [f64]) {
        let mut x = std::mem::take(&mut self.x);
        x.resize(self.reduced.len(), 0.0);
        let (start, coupling, w) = (&self.coupling_start, &self.coupling, &self.coupling_values);
        for (a, (xa, &s)) in x.iter_mut().zip(&self.reduced).enumerate() {
            let (mut u, mut v) = (b[s], 0.0);
            let (e0, e1) = (start[a], start[a + 1]);
            let (cs, ws) = (&coupling[e0..e1], &w[e0..e1]);
            let (pairs, rest) = (cs.len() / 2, cs.len() % 2);
            for j in 0..pairs {
                u += ws[2 * j] * b[cs[2 * j].0];
                v += ws[2 * j + 1] * b[cs[2 * j + 1].0];
            }
            if rest == 1 {
                u += ws[cs.len() - 1] * b[cs[cs.len() - 1].0];
            }
            *xa = u + v;
        }
        self.blocks.solve_rows(&mut x, 1);
        for (&v, &s) in x.iter().zip(&self.reduced) {
            b[s] = v;
        }
        for &(p, v) in &self.pairs {
            b[p] += self.c * b[v];
        }
        self.x = x;
    }

    /// Solves for `k` right-hand sides at once, `b` column-major `n × k` (each column a
    /// vector in the system's state order), in place: the vectors are moved into rows
    /// (`k` components of one state together), so each operation is a `k`-long update.
    pub fn solve_many(&mut self, b: &mut [f64], k: usize) {
        if k == 1 {
            return self.solve(b);
        }
        let n = self.n;
        let (mut x, mut rows) = (std::mem::take(&mut self.x), std::mem::take(&mut self.rows));
        rows.clear();
        rows.resize(n * k, 0.0);
        for (c, col) in b.chunks_exact(n).enumerate() {
            for (s, &v) in col.iter().enumerate() {
                rows[s * k + c] = v;
            }
        }
        x.clear();
        x.resize(self.reduced.len() * k, 0.0);
        for (xa, &s) in x.chunks_exact_mut(k).zip(&self.reduced) {
            xa.copy_from_slice(&rows[s * k..(s + 1) * k]);
        }
        for (a, xa) in x.chunks_exact_mut(k).enumerate() {
            let e = self.coupling_start[a]..self.coupling_start[a + 1];
            for (&(p, _), &w) in self.coupling[e.clone()]
                .iter()
                .zip(&self.coupling_values[e])
            {
                let bp = &rows[p * k..(p + 1) * k];
                xa.iter_mut().zip(bp).for_each(|(u, v)| *u += w * v);
            }
        }
        self.blocks.solve_rows(&mut x, k);
        for (xa, &s) in x.chunks_exact(k).zip(&self.reduced) {
            rows[s * k..(s + 1) * k].copy_from_slice(xa);
        }
        let c = self.c;
        for &(p, v) in &self.pairs {
            for j in 0..k {
                rows[p * k + j] += c * rows[v * k + j];
            }
        }
        for (c, col) in b.chunks_exact_mut(n).enumerate() {
            for (s, v) in col.iter_mut().enumerate() {
                *v = rows[s * k + c];
            }
        }
        self.x = x;
        self.rows = rows;
    }
}

/// The non-position states in breadth-first levels of `adjacent`, each search started
/// from the first state of `order` not yet reached: the states level after level (in
/// `order` within a level) and the levels' sizes. Every edge joins a level to itself or
/// to the next, so the matrix is block tridiagonal in these blocks.
fn levels(
    order: &[usize],
    velocity: &[usize],
    adjacent: &[Vec<usize>],
) -> (Vec<usize>, Vec<usize>) {
    let n = order.len();
    let mut rank = vec![0; n];
    for (a, &s) in order.iter().enumerate() {
        rank[s] = a;
    }
    let mut seen: Vec<bool> = velocity.iter().map(|&v| v != NONE).collect();
    let (mut reduced, mut sizes) = (Vec::new(), Vec::new());
    for &seed in order {
        if seen[seed] {
            continue;
        }
        seen[seed] = true;
        let mut level = vec![seed];
        while !level.is_empty() {
            level.sort_unstable_by_key(|&s| rank[s]);
            sizes.push(level.len());
            reduced.extend(&level);
            let mut next = Vec::new();
            for &s in &level {
                for &t in &adjacent[s] {
                    if !std::mem::replace(&mut seen[t], true) {
                        next.push(t);
                    }
                }
            }
            level = next;
        }
    }
    (reduced, sizes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference_systems::white_noise;
    use crate::sparse::{BandLu, Pattern};

    /// A chain of `m` nodes (position, velocity: 2 states each, states `2i`, `2i + 1`)
    /// coupled to neighbours, with a 3-state "vehicle" at the end coupled to the last
    /// node, and random values (the positions' rows `e_v`).
    fn chain(m: usize) -> (Sparsity, Vec<f64>) {
        let n = 2 * m + 3;
        let mut rows = vec![Vec::new(); n];
        for i in 0..m {
            rows[2 * i].push(2 * i + 1);
            for j in i.saturating_sub(1)..(i + 2).min(m) {
                rows[2 * i + 1].extend([2 * j, 2 * j + 1]);
            }
        }
        let vehicle = 2 * m..n;
        for r in vehicle.clone() {
            rows[r].extend(vehicle.clone());
            rows[r].extend([2 * m - 2, 2 * m - 1]);
        }
        rows[2 * m - 1].extend(vehicle.clone());
        let pattern = Pattern::from_rows(&rows).unwrap();
        let pairs = (0..m).map(|i| (2 * i, 2 * i + 1)).collect();
        let sparsity = Sparsity::natural(pattern).with_second_order(pairs).unwrap();
        let noise = white_noise(sparsity.pattern.nnz(), 5);
        let values = (0..n)
            .flat_map(|i| {
                let p = &sparsity.pattern;
                let (row, range) = (p.row(i).to_vec(), p.row_range(i));
                row.into_iter()
                    .zip(range)
                    .map(|(j, k)| {
                        if i % 2 == 0 && i < 2 * m {
                            if j == i + 1 { 1.0 } else { 0.0 }
                        } else {
                            // Stiff, damped: −50 on the diagonal, ±1 elsewhere.
                            noise[k] - 0.5 - if i == j { 50.0 } else { 0.0 }
                        }
                    })
                    .collect::<Vec<_>>()
            })
            .collect();
        (sparsity, values)
    }

    #[test]
    fn solves_like_the_band_lu_with_half_the_unknowns() {
        let (sparsity, values) = chain(12);
        let n = sparsity.pattern.dim();
        let mut reduced = ReducedLu::new(&sparsity);
        assert_eq!(reduced.reduced_dim(), 12 + 3);
        assert!(reduced.block_sizes().iter().all(|&s| s <= 3));
        let mut band = BandLu::new(&sparsity);
        for c in [1e-3, 0.3, 2.0] {
            reduced.factor_shifted(&values, c).unwrap();
            band.factor_shifted(&sparsity.pattern, &values, c).unwrap();
            for k in [1, 4, 7] {
                let b = white_noise(n * k, 9 + k as u64);
                let (mut x, mut want) = (b.clone(), b.clone());
                reduced.solve_many(&mut x, k);
                band.solve_many(&mut want, k);
                for (g, w) in x.iter().zip(&want) {
                    assert!(
                        (g - w).abs() < 1e-11 * (1.0 + w.abs()),
                        "c = {c} k = {k}: {g} {w}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_chain_falls_into_one_block_per_node() {
        let (sparsity, _) = chain(6);
        let reduced = ReducedLu::new(&sparsity);
        // From the first velocity: one velocity per level, then the vehicle.
        assert_eq!(reduced.block_sizes(), vec![1, 1, 1, 1, 1, 1, 3]);
    }
}
