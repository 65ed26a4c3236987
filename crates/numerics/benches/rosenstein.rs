//! Rosenstein's method on Lorenz x (dt = 0.01): 100,000 samples at m = 10, and 10,000
//! samples with the settings used for the nolds comparison
//! (`python3 benches/peers/nolds_rosenstein.py`).

use criterion::{Criterion, criterion_group, criterion_main};
use tetherlyap_numerics::series::{RosensteinSettings, rosenstein};

fn lorenz_x(n: usize) -> Vec<f64> {
    tetherlyap_numerics::reference_systems::lorenz_x(n, 0.01)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("rosenstein");
    g.sample_size(10);
    let settings = RosensteinSettings {
        dim: 10,
        lag: 10,
        theiler: 160,
        trajectory_len: 20,
        fit_range: Some((0, 20)),
    };
    let big = lorenz_x(100_000);
    g.bench_function("lorenz_x_100k_m10", |b| {
        b.iter(|| rosenstein(&big, &settings).unwrap().per_sample)
    });
    let small = lorenz_x(10_000);
    g.bench_function("lorenz_x_10k_m10", |b| {
        b.iter(|| rosenstein(&small, &settings).unwrap().per_sample)
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
