//! The band algebra of SDIRK2's sparse path at the size of a 40-node cable with the
//! vehicle (252 states, bandwidths 14 and 11, every entry of the band present: an upper
//! bound on the cable's own pattern): factoring `I − cJ`, one solve (a Newton iteration),
//! a 12-vector solve and the 12-vector product `J·Q` (the tangents of one stage). Then
//! the cable's own pattern (40 nodes of position and velocity, `ṙ = v`, each node's
//! acceleration on its neighbours, 12 vehicle states on the last node): the band LU
//! against the reduced block-tridiagonal one on the same matrix.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_numerics::reference_systems::white_noise;
use tetherlyap_numerics::sparse::{BandLu, Pattern, ReducedLu, Sparsity};

const N: usize = 252;
const LOWER: usize = 14;
const UPPER: usize = 11;
const K: usize = 12;

fn bench(c: &mut Criterion) {
    let rows: Vec<Vec<usize>> = (0..N)
        .map(|i| (i.saturating_sub(LOWER)..(i + UPPER + 1).min(N)).collect())
        .collect();
    let pattern = Pattern::from_rows(&rows).unwrap();
    let noise = white_noise(pattern.nnz() + N * K, 7);
    let values: Vec<f64> = noise[..pattern.nnz()].iter().map(|v| v - 0.5).collect();
    let q: Vec<f64> = noise[pattern.nnz()..].to_vec();
    let sparsity = Sparsity::natural(pattern);
    let mut lu = BandLu::new(&sparsity);
    // c as for h = 2 ms: the matrix is near the identity, as the Newton matrix is.
    let shift = 0.002 * (1.0 - std::f64::consts::FRAC_1_SQRT_2);
    let mut g = c.benchmark_group("band_n252_l14_u11");
    g.bench_function("factor", |b| {
        b.iter(|| lu.factor_shifted(&sparsity.pattern, black_box(&values), shift))
    });
    lu.factor_shifted(&sparsity.pattern, &values, shift)
        .unwrap();
    let mut x = q[..N].to_vec();
    g.bench_function("solve_1", |b| b.iter(|| lu.solve(black_box(&mut x))));
    let mut xs = q.clone();
    g.bench_function("solve_12", |b| {
        b.iter(|| lu.solve_many(black_box(&mut xs), K))
    });
    let mut out = vec![0.0; N * K];
    g.bench_function("product_12", |b| {
        b.iter(|| sparsity.pattern.product(&values, black_box(&q), &mut out))
    });
    g.finish();
    cable(c);
}

/// Node `i`'s position `6i..6i + 3` and velocity `6i + 3..6i + 6`, the vehicle last.
fn cable_sparsity(nodes: usize, vehicle: usize) -> Sparsity {
    let n = 6 * nodes + vehicle;
    let (pos, vel) = (|i: usize| 6 * i..6 * i + 3, |i: usize| 6 * i + 3..6 * i + 6);
    let mut rows = vec![Vec::new(); n];
    for i in 0..nodes {
        for (r, v) in pos(i).zip(vel(i)) {
            rows[r].push(v);
        }
        for r in vel(i) {
            for j in i.saturating_sub(1)..(i + 2).min(nodes) {
                rows[r].extend(pos(j).chain(vel(j)));
            }
        }
    }
    let body = 6 * nodes..n;
    for r in body.clone() {
        rows[r].extend(body.clone());
        rows[r].extend(pos(nodes - 1).chain(vel(nodes - 1)));
    }
    for r in vel(nodes - 1) {
        rows[r].extend(body.clone().take(9));
    }
    let pairs = (0..nodes).flat_map(|i| pos(i).zip(vel(i))).collect();
    Sparsity::natural(Pattern::from_rows(&rows).unwrap())
        .with_second_order(pairs)
        .unwrap()
}

fn cable(c: &mut Criterion) {
    let sparsity = cable_sparsity(40, 12);
    let (p, n) = (&sparsity.pattern, sparsity.pattern.dim());
    let noise = white_noise(p.nnz() + n * K, 8);
    let position: Vec<bool> = {
        let mut v = vec![false; n];
        sparsity.second_order.iter().for_each(|&(q, _)| v[q] = true);
        v
    };
    // Positions' rows e_v; accelerations stiff (−10⁵ on the diagonal, as k/m) and damped.
    let mut values = vec![0.0; p.nnz()];
    for (i, &is_position) in position.iter().enumerate() {
        for (k, &j) in p.row_range(i).zip(p.row(i)) {
            values[k] = if is_position {
                if j == i { 0.0 } else { 1.0 }
            } else if j == i {
                -1e5
            } else {
                1e3 * (noise[k] - 0.5)
            };
        }
    }
    let q = noise[p.nnz()..].to_vec();
    let shift = 0.002 * (1.0 - std::f64::consts::FRAC_1_SQRT_2);
    let mut band = BandLu::new(&sparsity);
    let mut reduced = ReducedLu::new(&sparsity);
    let mut g = c.benchmark_group("cable_n40");
    g.bench_function("band_factor", |b| {
        b.iter(|| band.factor_shifted(p, black_box(&values), shift))
    });
    g.bench_function("reduced_factor", |b| {
        b.iter(|| reduced.factor_shifted(black_box(&values), shift))
    });
    band.factor_shifted(p, &values, shift).unwrap();
    reduced.factor_shifted(&values, shift).unwrap();
    let mut x = q[..n].to_vec();
    g.bench_function("band_solve_1", |b| b.iter(|| band.solve(black_box(&mut x))));
    g.bench_function("reduced_solve_1", |b| {
        b.iter(|| reduced.solve(black_box(&mut x)))
    });
    let mut xs = q.clone();
    g.bench_function("band_solve_12", |b| {
        b.iter(|| band.solve_many(black_box(&mut xs), K))
    });
    g.bench_function("reduced_solve_12", |b| {
        b.iter(|| reduced.solve_many(black_box(&mut xs), K))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
