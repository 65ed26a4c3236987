//! One hover point of an envelope (the paper-flight preset's hover, 60 s flown, the
//! `hover` phase 30–60 s, constant tension 18 N): the full 12-exponent spectrum at the
//! preset's 2 ms step against what λ1 alone needs — one exponent (`analyze.exponents = 1`)
//! and a 10 ms step (`sim.dt = 0.01`), whose λ1 agrees with the 1 ms and 5 ms runs to
//! 1e-3 1/s, a fiftieth of its standard error (docs/cli/envelope.md, "Cheaper points").

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use tetherlyap_sweep::{ScenarioCompute, Sweep, evaluate};

const SWEEP: &str = r#"
[base]
preset = "paper-flight"
compute = "analyze"
window = "hover"
set = { "tether.model" = "constant-tension", "tether.tension" = 18.0, "sim.duration" = 60.0, "phase" = [{ name = "hover", start = 30.0, end = 60.0 }] }
[[axis]]
key = "analyze.exponents"
values = [12, 1]
[[axis]]
key = "sim.dt"
values = [0.002, 0.01]
"#;

fn bench(c: &mut Criterion) {
    let sweep = Sweep::from_toml(SWEEP, "bench.toml", Path::new(".")).unwrap();
    let compute = ScenarioCompute::new(&sweep).unwrap();
    let mut g = c.benchmark_group("hover_point");
    g.sample_size(10);
    for (name, index) in [
        ("spectrum12_dt2ms", 0),
        ("lambda1_dt2ms", 2),
        ("lambda1_dt10ms", 3),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| black_box(evaluate(&sweep, &compute, index)).quantities[0])
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
