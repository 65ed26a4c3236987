//! Compiled systems: Lorenz-96 (N = 40, F = 8, all 40 exponents, T = 200 after a transient
//! of 50, Dormand–Prince at tolerances 1e-8, re-orthonormalised every 1) built in, from the
//! indexed TOML compiled and interpreted; and the time to compile the 40 equations.
//! Peer: `python3 benches/peers/jitcode_lorenz96.py` (jitcode's `jitcode_lyap`, the same
//! workload).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_numerics::expr::Backend;
use tetherlyap_numerics::system_file::{self, LoadedSystem};
use tetherlyap_numerics::{IntegratorConfig, SpectrumConfig};

fn file() -> String {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::read_to_string(root.join("examples/lorenz96.toml")).unwrap()
}

fn run(sys: &LoadedSystem) -> f64 {
    let cfg = SpectrumConfig {
        transient: 50.0,
        time: 200.0,
        tau: 1.0,
        ..Default::default()
    };
    let integ = IntegratorConfig::Dopri5 {
        rtol: 1e-8,
        atol: 1e-8,
        h_max: f64::INFINITY,
    };
    sys.spectrum(&cfg, &integ, &sys.x0, &mut ())
        .unwrap()
        .exponents[0]
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("lorenz96_N40_T200_dopri5");
    g.sample_size(10);
    let text = file();
    let builtin = system_file::load("lorenz96", &[]).unwrap();
    let compiled = system_file::load_text(&text, "lorenz96.toml", &[]).unwrap();
    assert_eq!(compiled.backend(), Some(Backend::Compiled));
    let interpreted = compiled.clone().with_backend(Backend::Interpreted);
    g.bench_function("builtin", |b| b.iter(|| run(black_box(&builtin))));
    g.bench_function("toml_compiled", |b| b.iter(|| run(black_box(&compiled))));
    g.bench_function("toml_interpreted", |b| {
        b.iter(|| run(black_box(&interpreted)))
    });
    g.finish();
    // Loading the file and compiling its 40 equations (values, 8 lanes): each iteration's
    // equations differ by a constant, so none comes from the process's cache.
    let mut k = 0u64;
    c.bench_function("compile_lorenz96_N40", |b| {
        b.iter_batched(
            || {
                k += 1;
                text.replace("+ F\"", &format!("+ F + {k}e-300\""))
            },
            |t| system_file::load_text(&t, "lorenz96.toml", &[]).unwrap(),
            BatchSize::SmallInput,
        )
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
