//! The tangents' `J·Q` three ways, all to the same bits: by gathers (`Pattern::product`),
//! by rows through two transposes (`Pattern::product_rows`), and by diagonals
//! (`Diagonals::product`, in its AVX2 copy where the processor has it). On Lorenz-96's
//! periodic pattern (N = 40, four non-zeros a row) with all 40 tangent vectors, the
//! workload of `lyap examples/lorenz96.toml`, and on a band of 252 states (three below and
//! three above the diagonal) with 12 vectors. (A band of 26 diagonals measured slower by
//! diagonals than by gathers, 30 µs against 22 µs, so rows wider than eight are left to
//! the other products.)

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_numerics::reference_systems::white_noise;
use tetherlyap_numerics::sparse::{Diagonals, Pattern};

fn three_ways(c: &mut Criterion, name: &str, pattern: &Pattern, k: usize) {
    let n = pattern.dim();
    let noise = white_noise(pattern.nnz() + n * k, 7);
    let values: Vec<f64> = noise[..pattern.nnz()].iter().map(|v| v - 0.5).collect();
    let q: Vec<f64> = noise[pattern.nnz()..].to_vec();
    let mut out = vec![0.0; n * k];
    let (mut qt, mut ot) = (Vec::new(), Vec::new());
    let mut diagonals = Diagonals::new(pattern).expect("a banded pattern");
    let mut g = c.benchmark_group(name);
    g.bench_function("gathers", |b| {
        b.iter(|| pattern.product(black_box(&values), black_box(&q), &mut out))
    });
    g.bench_function("rows", |b| {
        b.iter(|| {
            pattern.product_rows(
                black_box(&values),
                black_box(&q),
                &mut out,
                &mut qt,
                &mut ot,
            )
        })
    });
    g.bench_function("diagonals", |b| {
        b.iter(|| diagonals.product(pattern, black_box(&values), black_box(&q), &mut out))
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    let n = 40;
    let rows: Vec<Vec<usize>> = (0..n)
        .map(|i| vec![(i + n - 2) % n, (i + n - 1) % n, i, (i + 1) % n])
        .collect();
    three_ways(
        c,
        "lorenz96_n40_k40",
        &Pattern::from_rows(&rows).unwrap(),
        40,
    );
    let rows: Vec<Vec<usize>> = (0..252)
        .map(|i: usize| (i.saturating_sub(3)..(i + 4).min(252)).collect())
        .collect();
    three_ways(
        c,
        "band_n252_l3_u3_k12",
        &Pattern::from_rows(&rows).unwrap(),
        12,
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
