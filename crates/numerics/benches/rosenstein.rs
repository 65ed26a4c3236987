//! Rosenstein's method on Lorenz x (dt = 0.01): 100,000 samples at m = 10, and 10,000
//! samples with the settings used for the nolds comparison
//! (`python3 benches/peers/nolds_rosenstein.py`); on a million samples of white noise at
//! m = 10 (issue 29's aim: under 10 s, the search bounded to 20,000 reference points);
//! Eckmann's spectrum on the 4,000-sample fixture with nolds's `lyap_e` settings
//! (`python3 benches/peers/nolds_eckmann.py`).

use criterion::{Criterion, criterion_group, criterion_main};
use tetherlyap_numerics::series::{EckmannSettings, RosensteinSettings, eckmann, rosenstein};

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
    // nolds.lyap_r's settings of the end-to-end comparison (issue 11): m = 10, lag 10,
    // Theiler 100, 300 steps.
    let nolds = RosensteinSettings {
        dim: 10,
        lag: 10,
        theiler: 100,
        trajectory_len: 300,
        fit_range: None,
    };
    g.bench_function("lorenz_x_10k_nolds_lyap_r_settings", |b| {
        b.iter(|| rosenstein(&small, &nolds).unwrap().per_sample)
    });
    let noise = tetherlyap_numerics::reference_systems::white_noise(1_000_000, 7);
    let noise_settings = RosensteinSettings {
        lag: 1,
        theiler: 10,
        fit_range: None,
        ..settings
    };
    g.bench_function("white_noise_1m_m10", |b| {
        b.iter(|| rosenstein(&noise, &noise_settings).unwrap().per_sample)
    });
    g.finish();
    let mut g = c.benchmark_group("eckmann");
    g.sample_size(10);
    let fixture: Vec<f64> = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/lorenz_x_4000.csv"
    ))
    .unwrap()
    .lines()
    .map(|l| l.trim().parse().unwrap())
    .collect();
    let nolds = EckmannSettings::nolds(10, 4, Some(8), 160).unwrap();
    g.bench_function("lorenz_x_4000_nolds_settings", |b| {
        b.iter(|| eckmann(&fixture, &nolds).unwrap().per_sample[0])
    });
    let ours = EckmannSettings::new(3, 5, 100);
    g.bench_function("lorenz_x_100k_d3", |b| {
        b.iter(|| eckmann(&big, &ours).unwrap().per_sample[0])
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
