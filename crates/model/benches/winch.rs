//! Cost of the winch (docs/model.md §4.5): the right-hand side and the RHS + dense Jacobian
//! by AD of `paper-flight-winch` (12 body, 4 winch and 3 controller states) against the
//! same flight on a fixed length, the same two on a 10-node lumped-mass cable (60 more
//! states), and the spectrum of its hover (20 s, all 19 exponents).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_model::analysis::{AnalysisSettings, analyze};
use tetherlyap_model::scenario::{Scenario, ScenarioFile};
use tetherlyap_numerics::Flow;
use tetherlyap_numerics::jacobian::JacobianWorkspace;

fn preset(change: impl FnOnce(&mut ScenarioFile)) -> Scenario {
    let mut f = ScenarioFile::preset("paper-flight-winch").unwrap();
    change(&mut f);
    f.build("bench").unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("winch");
    let hover = |f: &mut ScenarioFile| {
        f.initial.state[2] = 100.0;
        if let tetherlyap_model::scenario::TetherFile::FixedLength(t) = &mut f.tether {
            t.length = 100.06;
        }
    };
    let chain = |f: &mut ScenarioFile| {
        hover(f);
        let tetherlyap_model::scenario::TetherFile::FixedLength(t) = f.tether else {
            unreachable!("the preset's elastic catenary")
        };
        f.tether = tetherlyap_model::scenario::TetherFile::LumpedMass(
            tetherlyap_model::scenario::LumpedMassFile::new(t.cable, t.length, t.stiffness, 10),
        );
        f.sim.integrator = tetherlyap_numerics::FixedStep::Sdirk2;
    };
    for (name, s) in [
        ("winch", preset(hover)),
        (
            "fixed-length",
            preset(|f| {
                hover(f);
                f.winch = None;
            }),
        ),
        ("winch lumped-mass-10", preset(chain)),
        (
            "lumped-mass-10",
            preset(|f| {
                chain(f);
                f.winch = None;
            }),
        ),
    ] {
        let n = s.model.dim();
        let mut x = s.x0.clone();
        x[3] = 0.02;
        x[6] = 0.3;
        let mut dx = vec![0.0; n];
        g.bench_function(format!("rhs/{name}"), |b| {
            b.iter(|| {
                s.model
                    .rhs(black_box(40.0), black_box(&x), &mut dx)
                    .unwrap();
                dx[8]
            })
        });
        let mut ws = JacobianWorkspace::new(n);
        let mut jac = vec![0.0; n * n];
        g.bench_function(format!("rhs_and_jacobian/{name} ({n}x{n})"), |b| {
            b.iter(|| ws.eval(&s.model, black_box(40.0), black_box(&x), &mut dx, &mut jac))
        });
    }
    g.sample_size(10);
    // The preset's flight to 45 s: the spectrum of the hover (25–45 s) and the flight.
    let s = preset(|f| {
        f.sim.duration = 45.0;
        f.phase.retain(|p| p.name == "hover");
    });
    g.bench_function(
        "spectrum/paper-flight-winch hover (45 s, 19 exponents)",
        |b| {
            b.iter(|| {
                analyze(&s, &AnalysisSettings::default(), &mut ())
                    .unwrap()
                    .phases[0]
                    .spectrum
                    .as_ref()
                    .unwrap()
                    .exponents[0]
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
