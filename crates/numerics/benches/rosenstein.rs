//! Rosenstein's method on Lorenz x (dt = 0.01): 100,000 samples at m = 10, and 10,000
//! samples with the settings used for the nolds comparison
//! (`python3 benches/peers/nolds_rosenstein.py`).

use criterion::{Criterion, criterion_group, criterion_main};
use tetherlyap_numerics::integrate::{Rk4, StateOnly, Stepper};
use tetherlyap_numerics::reference_systems::Lorenz;
use tetherlyap_numerics::series::{RosensteinSettings, rosenstein};

fn lorenz_x(n: usize) -> Vec<f64> {
    let sys = Lorenz::default();
    let (mut x, mut t, mut d) = (vec![1.0, 1.0, 1.0], 0.0, 0.0);
    let mut st = Rk4::new(0.01);
    st.advance(
        &mut StateOnly::new(&sys),
        &mut t,
        &mut x,
        100.0,
        &mut d,
        1e9,
    )
    .unwrap();
    (0..n)
        .map(|i| {
            st.advance(
                &mut StateOnly::new(&sys),
                &mut t,
                &mut x,
                100.0 + (i + 1) as f64 * 0.01,
                &mut d,
                1e9,
            )
            .unwrap();
            x[0]
        })
        .collect()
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
