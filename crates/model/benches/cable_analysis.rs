//! Cost of a stability analysis on a lumped-mass cable against its node count: Case 1 for
//! 20 s (about 4.9 s airborne: the flight and the takeoff phase, one run sharing a frame), with the
//! 12 largest exponents by directional tangents (cost linear in the state size) and with
//! the full spectrum by the Jacobian (cubic); with RK4 and with the implicit SDIRK2 (its
//! Newton matrices reduced to the nodes' velocities and factored block-tridiagonally:
//! linear in the state size too). Then issue 15's aim: Case 1 for 100 s at N = 40, K = 12,
//! SDIRK2 (85 s airborne: the flight window and its three phases, one run along one path),
//! and the full spectrum at N = 10 with its sum rule to 1e-4 (RK4 at 0.25 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use tetherlyap_model::analysis::{AnalysisSettings, analyze};
use tetherlyap_model::scenario::Scenario;
use tetherlyap_model::scenario::{LumpedMassFile, ScenarioFile, TetherFile};
use tetherlyap_numerics::{FixedStep, Tangents};

/// The analysis, reduced to one number so that nothing is optimised away.
fn flight_sum(s: &Scenario, settings: &AnalysisSettings) -> f64 {
    analyze(s, settings, &mut ())
        .unwrap()
        .flight
        .spectrum
        .unwrap()
        .sum
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("analyze_lumped_mass_20s");
    g.sample_size(10);
    for nodes in [5, 10, 20, 40] {
        let mut f = ScenarioFile::paper();
        let cable = *f.tether.cable().unwrap();
        f.tether = TetherFile::LumpedMass(LumpedMassFile::new(cable, 120.0, 1e5, nodes));
        f.sim.duration = 20.0;
        let k12 = AnalysisSettings {
            exponents: Some(12),
            ..Default::default()
        };
        // RK4 at 2 ms is unstable for this cable beyond about 30 nodes (the scenario
        // refuses it): the explicit runs stop at 20.
        if nodes <= 20 {
            let s = f.build("bench").unwrap();
            g.bench_function(format!("k12_directional/N{nodes}"), |b| {
                b.iter(|| flight_sum(&s, &k12))
            });
        }
        {
            let mut f = f.clone();
            f.sim.integrator = FixedStep::Sdirk2;
            let s = f.build("bench").unwrap();
            g.bench_function(format!("k12_sdirk2/N{nodes}"), |b| {
                b.iter(|| flight_sum(&s, &k12))
            });
        }
        if nodes <= 10 {
            let s = f.build("bench").unwrap();
            let full = AnalysisSettings {
                tangents: Tangents::Jacobian,
                ..Default::default()
            };
            g.bench_function(format!("full_jacobian/N{nodes}"), |b| {
                b.iter(|| flight_sum(&s, &full))
            });
        }
    }
    g.finish();
    let mut g = c.benchmark_group("analyze_lumped_mass_100s");
    g.sample_size(10);
    let mut f = ScenarioFile::paper();
    let cable = *f.tether.cable().unwrap();
    f.tether = TetherFile::LumpedMass(LumpedMassFile::new(cable, 120.0, 1e5, 40));
    f.sim.duration = 100.0;
    f.sim.integrator = FixedStep::Sdirk2;
    let s = f.build("bench").unwrap();
    let k12 = AnalysisSettings {
        exponents: Some(12),
        ..Default::default()
    };
    g.bench_function("k12_sdirk2/N40", |b| b.iter(|| flight_sum(&s, &k12)));
    g.finish();
    // The full spectrum at N = 10 with the sum rule to 1e-4: RK4 at 0.25 ms over the first
    // 2 s of flight (residual 2.1e-5; `tests/analysis.rs` asserts it).
    let mut g = c.benchmark_group("analyze_lumped_mass_17s");
    g.sample_size(10);
    let mut f = ScenarioFile::paper();
    f.tether = TetherFile::LumpedMass(LumpedMassFile::new(cable, 120.0, 1e5, 10));
    f.sim.duration = 17.0;
    f.sim.dt = 2.5e-4;
    f.phase.clear();
    let s = f.build("bench").unwrap();
    g.bench_function("full_rk4_dt0.25ms/N10", |b| {
        b.iter(|| flight_sum(&s, &AnalysisSettings::default()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
