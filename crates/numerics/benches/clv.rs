//! Covariant Lyapunov vectors against the spectrum of the same run: Lorenz-96 (N = 40,
//! F = 8) with all 40 vectors and with 4, and Lorenz, RK4 at dt = 0.01 with a QR every
//! step (the peers' setting: lyapynov and clvlib re-orthonormalise every step).
//!
//! The CLV run covers a window of 10⁴ QR intervals after a forward span of 10³ and
//! integrates 2 × 10³ after it (the backward span and the check's doubled one).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_numerics::clv::ClvConfig;
use tetherlyap_numerics::reference_systems::{Lorenz, Lorenz96};
use tetherlyap_numerics::{Flow, IntegratorConfig, SpectrumConfig, flow_clv, flow_spectrum};

const DT: f64 = 0.01;

fn spectrum_config(k: usize, time: f64) -> SpectrumConfig {
    SpectrumConfig {
        transient: 10.0,
        time,
        tau: DT,
        exponents: Some(k),
        ..SpectrumConfig::default()
    }
}

fn bench_pair<S: Flow>(c: &mut Criterion, group: &str, sys: &S, x0: &[f64], k: usize) {
    let rk4 = IntegratorConfig::Rk4 { dt: DT };
    let time = 1e4 * DT;
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    let sc = spectrum_config(k, time);
    g.bench_function(format!("spectrum_k{k}"), |b| {
        b.iter(|| flow_spectrum(black_box(sys), 0.0, x0, &sc, &rk4, &mut ()).unwrap())
    });
    if k > 12 {
        // The CLV run's own tangents at this size (no trace: directional).
        let sd = SpectrumConfig {
            tangents: tetherlyap_numerics::Tangents::Directional,
            ..sc.clone()
        };
        g.bench_function(format!("spectrum_k{k}_directional"), |b| {
            b.iter(|| flow_spectrum(black_box(sys), 0.0, x0, &sd, &rk4, &mut ()).unwrap())
        });
    }
    let cc = ClvConfig {
        spectrum: sc.clone(),
        forward: Some(10.0),
        backward: Some(10.0),
        ..ClvConfig::default()
    };
    g.bench_function(format!("clv_k{k}"), |b| {
        b.iter(|| flow_clv(black_box(sys), 0.0, x0, &cc, &rk4, &mut ()).unwrap())
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    let l96 = Lorenz96::default();
    let mut x0 = vec![8.0; 40];
    x0[0] += 0.01;
    bench_pair(c, "lorenz96_n40_1e4_intervals", &l96, &x0, 40);
    bench_pair(c, "lorenz96_n40_1e4_intervals", &l96, &x0, 4);
    bench_pair(
        c,
        "lorenz_1e4_intervals",
        &Lorenz::default(),
        &[1.0, 1.0, 20.0],
        3,
    );
}

/// One QR of a 40 × 40 frame near the identity (as after an RK4 step at dt = 0.01), with
/// the packed `R` the backward pass needs: the forward pass takes one per interval.
fn qr(c: &mut Criterion) {
    let n = 40;
    let mut qr = tetherlyap_numerics::linalg::Householder::new(n, n);
    let frame: Vec<f64> = (0..n * n)
        .map(|i| {
            f64::from(u8::from(i % (n + 1) == 0)) + 0.01 * ((i * 7919 % 101) as f64 / 50.0 - 1.0)
        })
        .collect();
    let (mut a, mut d, mut rp) = (frame.clone(), vec![0.0; n], vec![0.0; n * (n + 1) / 2]);
    c.bench_function("householder_40x40_full", |b| {
        b.iter(|| {
            a.copy_from_slice(black_box(&frame));
            qr.factor_full(&mut a, &mut d, &mut rp);
            d[0]
        })
    });
}

criterion_group!(clv, benches, qr);
criterion_main!(clv);
