//! The band algebra of SDIRK2's sparse path at the size of a 40-node cable with the
//! vehicle (252 states, bandwidths 14 and 11, every entry of the band present: an upper
//! bound on the cable's own pattern): factoring `I − cJ`, one solve (a Newton iteration),
//! a 12-vector solve and the 12-vector product `J·Q` (the tangents of one stage).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_numerics::reference_systems::white_noise;
use tetherlyap_numerics::sparse::{BandLu, Pattern, Sparsity};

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
}

criterion_group!(benches, bench);
criterion_main!(benches);
