//! Cost of the model: one RHS evaluation, one RHS + 12×12 Jacobian by AD per tether model,
//! the closed loop (cascade PID, 15 states), and the default scenario (140 s of the paper's
//! Case 1) and the PID-flown paper-flight (120 s) simulated end to end.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_model::scenario::{
    ConstantTensionFile, FixedLengthFile, LumpedMassFile, Scenario, ScenarioFile, TetherFile,
};
use tetherlyap_model::simulate::simulate;
use tetherlyap_numerics::Flow;
use tetherlyap_numerics::jacobian::JacobianWorkspace;

/// The paper preset with its tether (and anything else) changed by `change`.
fn scenario(change: impl FnOnce(&mut ScenarioFile)) -> Scenario {
    let mut f = ScenarioFile::paper();
    change(&mut f);
    f.build("bench").unwrap()
}

/// The paper's cable material with another model's keys.
fn cable() -> tetherlyap_model::scenario::CableFile {
    *ScenarioFile::paper().tether.cable().unwrap()
}

fn bench(c: &mut Criterion) {
    // A generic flight state: off the vertical, tilted, moving.
    let x = [
        3.0, -2.0, 80.0, 0.05, -0.03, 0.4, 0.5, -0.2, 0.1, 0.02, -0.01, 0.05,
    ];
    let cab = cable();
    let variants = [
        ("none", TetherFile::None),
        ("paper-catenary", TetherFile::PaperCatenary(cab)),
        (
            "constant-tension",
            TetherFile::ConstantTension(ConstantTensionFile {
                cable: cab,
                tension: 60.0,
            }),
        ),
        (
            "fixed-length",
            TetherFile::FixedLength(FixedLengthFile {
                cable: cab,
                length: 110.0,
                stiffness: 2e5,
            }),
        ),
    ];
    let lumped = |length: f64, nodes: usize| {
        TetherFile::LumpedMass(LumpedMassFile::new(cab, length, 2e5, nodes))
    };
    let mut g = c.benchmark_group("model");
    for (name, tether) in &variants {
        let s = scenario(|f| f.tether = tether.clone());
        let mut dx = [0.0; 12];
        g.bench_function(format!("rhs/{name}"), |b| {
            b.iter(|| {
                s.model
                    .rhs(black_box(10.0), black_box(&x), &mut dx)
                    .unwrap();
                dx[8]
            })
        });
        let mut ws = JacobianWorkspace::new(12);
        let mut jac = [0.0; 144];
        g.bench_function(format!("rhs_and_jacobian/{name}"), |b| {
            b.iter(|| ws.eval(&s.model, black_box(10.0), black_box(&x), &mut dx, &mut jac))
        });
    }
    // The lumped-mass tether adds 6N states: its Jacobian is (12 + 6N)².
    let s = scenario(|f| {
        f.tether = lumped(100.0, 10);
        f.initial.state = vec![
            20.0, -10.0, 95.0, 0.05, -0.03, 0.4, 0.5, -0.2, 0.1, 0.02, -0.01, 0.05,
        ];
    });
    let n = s.x0.len();
    let mut dx = vec![0.0; n];
    g.bench_function("rhs/lumped-mass-10", |b| {
        b.iter(|| {
            s.model
                .rhs(black_box(10.0), black_box(&s.x0), &mut dx)
                .unwrap();
            dx[8]
        })
    });
    let mut ws = JacobianWorkspace::new(n);
    let mut jac = vec![0.0; n * n];
    // The load on the drone alone, as outputs and the lift-off test ask for it.
    g.bench_function("tether_load/lumped-mass-10", |b| {
        b.iter(|| {
            s.model
                .tether_load(black_box(10.0), black_box(&s.x0))
                .unwrap()
                .tension
        })
    });
    g.bench_function("rhs_and_jacobian/lumped-mass-10 (72x72)", |b| {
        b.iter(|| {
            ws.eval(
                &s.model,
                black_box(10.0),
                black_box(&s.x0),
                &mut dx,
                &mut jac,
            )
        })
    });
    // A 40-node cable (252 states): the right-hand side, and its Jacobian in the coloured
    // dual passes SDIRK2 forms it by (what a tangent step of issue 15's aim spends most on).
    let s = scenario(|f| {
        f.tether = lumped(120.0, 40);
        // The integrator SDIRK2 (RK4 at 2 ms is unstable for this cable, and refused).
        f.sim.integrator = tetherlyap_numerics::FixedStep::Sdirk2;
        f.initial.state = vec![
            20.0, -10.0, 95.0, 0.05, -0.03, 0.4, 0.5, -0.2, 0.1, 0.02, -0.01, 0.05,
        ];
    });
    let n = s.x0.len();
    let mut dx = vec![0.0; n];
    g.bench_function("rhs/lumped-mass-40", |b| {
        b.iter(|| {
            s.model
                .rhs(black_box(10.0), black_box(&s.x0), &mut dx)
                .unwrap();
            dx[8]
        })
    });
    let pattern = s
        .model
        .sparsity()
        .expect("the cable declares its pattern")
        .pattern;
    let mut coloured = tetherlyap_numerics::sparse::ColouredJacobian::new(&pattern);
    let mut values = vec![0.0; pattern.nnz()];
    g.bench_function("coloured_jacobian/lumped-mass-40", |b| {
        b.iter(|| {
            coloured
                .eval(
                    |x, f| s.model.rhs(10.0, x, f),
                    black_box(&s.x0),
                    &mut dx,
                    &mut values,
                )
                .unwrap()
        })
    });
    // The closed loop: paper-flight (cable, Dryden, sensor noise, cascade PID): 15 states.
    let s = Scenario::preset("paper-flight").unwrap();
    let mut xc = x.to_vec();
    xc.extend([0.5, -0.2, 3.0]);
    let mut dx = vec![0.0; 15];
    g.bench_function("rhs/closed-loop-pid", |b| {
        b.iter(|| {
            s.model
                .rhs(black_box(30.0), black_box(&xc), &mut dx)
                .unwrap();
            dx[8]
        })
    });
    let mut ws = JacobianWorkspace::new(15);
    let mut jac = vec![0.0; 225];
    g.bench_function("rhs_and_jacobian/closed-loop-pid (15x15)", |b| {
        b.iter(|| ws.eval(&s.model, black_box(30.0), black_box(&xc), &mut dx, &mut jac))
    });
    g.finish();
    // Issue 4's reference workload: the 12-exponent spectrum along 100 s of hover flight
    // at 1 ms RK4 steps, single thread.
    let mut g = c.benchmark_group("spectrum");
    g.sample_size(10);
    let s = scenario(|_| {});
    let x0 = [0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let cfg = tetherlyap_numerics::SpectrumConfig {
        transient: 0.0,
        time: 100.0,
        tau: 0.1,
        align_during_transient: false,
        ..Default::default()
    };
    let integ = tetherlyap_numerics::IntegratorConfig::Rk4 { dt: 1e-3 };
    g.bench_function("paper_12_exponents_100s_dt1ms", |b| {
        b.iter(|| {
            tetherlyap_numerics::flow_spectrum(&s.model, 60.0, &x0, &cfg, &integ, &mut ())
                .unwrap()
                .sum
        })
    });
    g.finish();
    let mut g = c.benchmark_group("simulate");
    g.sample_size(20);
    let s = scenario(|_| {});
    g.bench_function("paper_case1_140s_dt2ms", |b| {
        b.iter(|| simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap().t.len())
    });
    let s = Scenario::preset("paper-flight").unwrap();
    g.bench_function("paper_flight_pid_120s_dt2ms", |b| {
        b.iter(|| simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap().t.len())
    });
    // From the ground with a 10-node cable: the lift-off test runs every step until
    // lift-off (at 15 s), and the load is reported at every output row.
    let s = scenario(|f| {
        f.tether = lumped(100.0, 10);
        f.sim.duration = 20.0;
        f.sim.output_dt = 0.002;
    });
    g.bench_function("lumped_mass10_from_ground_20s_dt2ms", |b| {
        b.iter(|| simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap().t.len())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
