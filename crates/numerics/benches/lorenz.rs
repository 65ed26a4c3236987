//! The reference workload of the engine: the full Lorenz spectrum, T = 1e4 after a
//! transient of 100, RK4 at dt = 0.01, re-orthonormalised every 0.1 — once with the
//! built-in Rust system, and with the same equations from text: compiled to native code
//! (the default) and interpreted (`--no-jit`).
//! Peer: `python3 benches/peers/jitcode_lorenz.py` (jitcode's `jitcode_lyap`).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_numerics::expr::{Backend, ExprSystem, SystemKind};
use tetherlyap_numerics::linalg::Householder;
use tetherlyap_numerics::reference_systems::Lorenz;
use tetherlyap_numerics::{Flow, IntegratorConfig, SpectrumConfig, Tangents, flow_spectrum};

fn lorenz_text() -> ExprSystem {
    ExprSystem::new(
        SystemKind::Flow,
        vec!["x".into(), "y".into(), "z".into()],
        vec![
            ("sigma".into(), 10.0),
            ("rho".into(), 28.0),
            ("beta".into(), 8.0 / 3.0),
        ],
        &[
            ("x", "sigma * (y - x)"),
            ("y", "x * (rho - z) - y"),
            ("z", "x * y - beta * z"),
        ],
    )
    .unwrap()
}

fn run<S: Flow>(sys: &S, integ: &IntegratorConfig) -> f64 {
    run_with(sys, integ, Tangents::Auto)
}

fn run_with<S: Flow>(sys: &S, integ: &IntegratorConfig, tangents: Tangents) -> f64 {
    let cfg = SpectrumConfig {
        transient: 100.0,
        time: 1e4,
        tau: 0.1,
        tangents,
        ..Default::default()
    };
    flow_spectrum(sys, 0.0, &[1.0, 1.0, 1.0], &cfg, integ, &mut ())
        .unwrap()
        .exponents[0]
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("lorenz_spectrum_T1e4");
    g.sample_size(10);
    let rk4 = IntegratorConfig::Rk4 { dt: 0.01 };
    let dopri = IntegratorConfig::Dopri5 {
        rtol: 1e-6,
        atol: 1e-9,
        h_max: f64::INFINITY,
    };
    let text = lorenz_text();
    g.bench_function("rk4_dt0.01/builtin", |b| {
        b.iter(|| run(black_box(&Lorenz::default()), &rk4))
    });
    g.bench_function("rk4_dt0.01/builtin_directional", |b| {
        b.iter(|| run_with(black_box(&Lorenz::default()), &rk4, Tangents::Directional))
    });
    g.bench_function("rk4_dt0.01/toml_expressions", |b| {
        b.iter(|| run(black_box(&text), &rk4))
    });
    let interpreted = text.clone().with_backend(Backend::Interpreted);
    g.bench_function("rk4_dt0.01/toml_interpreted", |b| {
        b.iter(|| run(black_box(&interpreted), &rk4))
    });
    g.bench_function("dopri5_rtol1e-6/builtin", |b| {
        b.iter(|| run(black_box(&Lorenz::default()), &dopri))
    });
    g.finish();
}

/// One re-orthonormalisation of a 3 × 3 frame (the Lorenz run takes 10⁵ of them).
fn qr(c: &mut Criterion) {
    let mut qr = Householder::new(3, 3);
    let frame = [1.3, -0.2, 0.7, 0.4, 2.1, -0.9, -0.5, 0.8, 0.3];
    let (mut a, mut r) = ([0.0; 9], [0.0; 3]);
    c.bench_function("householder_3x3", |b| {
        b.iter(|| {
            a = black_box(frame);
            qr.factor(&mut a, &mut r);
            r[0]
        })
    });
}

criterion_group!(benches, bench, qr);
criterion_main!(benches);
