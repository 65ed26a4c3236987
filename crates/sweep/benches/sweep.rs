//! The sweep machinery's overhead per point: one point of a 2-axis sweep of the
//! paper-flight preset through `sweep::evaluate` (overrides applied to the TOML table, the
//! scenario checked and built, the row assembled) against the same analysis called
//! directly on the scenario built beforehand.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use tetherlyap_model::analysis::{AnalysisSettings, analyze};
use tetherlyap_model::scenario::Scenario;
use tetherlyap_sweep::{ScenarioCompute, Sweep, evaluate};

const SWEEP: &str = r#"
[base]
preset = "paper-flight"
compute = "analyze"
set = { "tether.model" = "constant-tension", "sim.duration" = 25.0, "phase" = [] }
[[axis]]
key = "tether.tension"
values = [16.0, 18.0]
[[axis]]
key = "wind.steady[0]"
values = [0.0, 2.0]
"#;

fn bench(c: &mut Criterion) {
    let sweep = Sweep::from_toml(SWEEP, "bench.toml", Path::new(".")).unwrap();
    let compute = ScenarioCompute::new(&sweep).unwrap();
    let direct = Scenario::preset_with("paper-flight", &sweep.overrides(3), "bench").unwrap();
    let mut g = c.benchmark_group("sweep_point");
    g.sample_size(20);
    g.bench_function("evaluate_point3", |b| {
        b.iter(|| black_box(evaluate(&sweep, &compute, 3)).quantities[0])
    });
    g.bench_function("analyze_directly", |b| {
        b.iter(|| {
            let an = analyze(&direct, &AnalysisSettings::default(), &mut ()).unwrap();
            black_box(an.flight.spectrum.unwrap().exponents[0])
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
