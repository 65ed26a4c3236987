//! Compiled RK4 kernels (`Flow::rk4_kernel`) against the fixed-size path's own loop over
//! the same compiled equations, which calls them once a stage: the state, the frame and
//! the trace integral to the last bit, in both tangent modes, for 3, 4 and 12 variables,
//! over spans of one step, of odd and even counts and longer than the kernel's chunk, on
//! time-dependent and library-calling equations and on random ones; and the same error, at
//! the same step with the same state, where the state escapes or stops being finite.

use crate::compiled::{Rng, expression, system};
use tetherlyap_numerics::NumericalError;
use tetherlyap_numerics::error::RhsError;
use tetherlyap_numerics::expr::{Backend, ExprSystem, SystemKind};
use tetherlyap_numerics::integrate::{FixedTangent, Rk4, Stages, Stepper, Tangents};
use tetherlyap_numerics::scalar::Scalar;
use tetherlyap_numerics::system::Flow;
use tetherlyap_numerics::system_file::{Dynamics, load_text};

/// The system without its kernel: the fixed path's loop, calling the compiled lanes.
struct NoKernel<'a>(&'a ExprSystem);

impl Flow for NoKernel<'_> {
    fn dim(&self) -> usize {
        Flow::dim(self.0)
    }
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
        self.0.rhs(t, x, dx)
    }
}

/// What a span of RK4 left: the outcome (its error printed), the point, the trace integral.
type Outcome = (Result<u64, String>, Vec<f64>, f64);

fn span<S: Flow, const N: usize>(
    sys: &S,
    mode: Tangents,
    y0: &[f64],
    dt: f64,
    t_end: f64,
    escape: f64,
) -> Outcome {
    let mut fixed = FixedTangent::<S, N>::new(sys, mode);
    let (mut t, mut y, mut trace) = (0.25, y0.to_vec(), 0.0);
    let out = Rk4::new(dt).advance(&mut fixed, &mut t, &mut y, t_end, &mut trace, escape);
    (out.map_err(|e: NumericalError| format!("{e:?}")), y, trace)
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// A state and a frame for `n` variables from `r`.
fn start(n: usize, r: &mut Rng, x: &[f64]) -> Vec<f64> {
    let mut y = x.to_vec();
    y.extend((0..n * n).map(|_| r.uniform(-1.0, 1.0)));
    y
}

/// The kernel and the loop over spans of 1, 7, 10, 64, 65 and 150 steps in both modes:
/// the same bits, the same errors. Returns how many spans ended in an error.
fn agree<const N: usize>(sys: &ExprSystem, y0: &[f64], escape: f64, what: &str) -> usize {
    assert!(
        sys.rk4_kernel(Stages::StepPoints).is_some()
            && sys.rk4_kernel(Stages::Directional).is_some(),
        "{what}: no kernel"
    );
    let mut errors = 0;
    for steps in [1u32, 7, 10, 64, 65, 150] {
        let dt = 0.01;
        let t_end = 0.25 + f64::from(steps) * dt;
        for mode in [Tangents::Jacobian, Tangents::Directional] {
            let a = span::<_, N>(sys, mode, y0, dt, t_end, escape);
            let b = span::<_, N>(&NoKernel(sys), mode, y0, dt, t_end, escape);
            let at = format!("{what}, {steps} steps, {mode:?}");
            assert_eq!(a.0, b.0, "{at}: outcome");
            errors += usize::from(a.0.is_err());
            for (i, (u, v)) in a.1.iter().zip(&b.1).enumerate() {
                assert!(same(*u, *v), "{at}: component {i}: kernel {u} loop {v}");
            }
            assert!(same(a.2, b.2), "{at}: trace {} vs {}", a.2, b.2);
        }
    }
    errors
}

fn flow(vars: &[&str], params: &[(&str, f64)], rhs: &[&str]) -> ExprSystem {
    let eqs: Vec<(&str, &str)> = vars.iter().copied().zip(rhs.iter().copied()).collect();
    ExprSystem::new(
        SystemKind::Flow,
        vars.iter().map(|v| v.to_string()).collect(),
        params.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        &eqs,
    )
    .unwrap()
}

#[test]
fn the_kernel_is_the_loop_to_the_bit_on_lorenz_and_time_dependent_equations() {
    let mut r = Rng(7);
    let lorenz = flow(
        &["x", "y", "z"],
        &[("sigma", 10.0), ("rho", 28.0), ("beta", 8.0 / 3.0)],
        &["sigma * (y - x)", "x * (rho - z) - y", "x * y - beta * z"],
    );
    let y0 = start(3, &mut r, &[1.5, -2.0, 20.0]);
    assert_eq!(agree::<3>(&lorenz, &y0, 1e9, "Lorenz"), 0);
    // The time, library calls, a division, a power, min and abs.
    let forced = flow(
        &["x", "y", "z"],
        &[("g", 0.3)],
        &[
            "y",
            "-0.25 * y + x - x^3 + g * cos(t) + 0.1 * sin(z)",
            "exp(-abs(x)) - z / (1 + y^2) + min(x, t) * 0.01 + sqrt(1 + z^2) * 0.1",
        ],
    );
    let y0 = start(3, &mut r, &[0.3, -0.1, 0.5]);
    assert_eq!(agree::<3>(&forced, &y0, 1e9, "forced"), 0);
}

#[test]
fn the_kernel_is_the_loop_to_the_bit_for_four_and_twelve_variables() {
    let mut r = Rng(11);
    // Rössler's hyperchaotic flow: an even number of lanes.
    let hyper = flow(
        &["x", "y", "z", "w"],
        &[("a", 0.25), ("b", 3.0), ("c", 0.5), ("d", 0.05)],
        &["-y - z", "x + a * y + w", "b + x * z", "-c * z + d * w"],
    );
    let y0 = start(4, &mut r, &[-10.0, -6.0, 0.0, 10.0]);
    assert_eq!(agree::<4>(&hyper, &y0, 1e9, "hyperchaotic Rössler"), 0);
    // Lorenz-96 with 12 components, from an indexed equation.
    let text = "name = \"l96\"\nkind = \"flow\"\nvars = [\"x[12]\"]\n\
                x0 = { x = \"F + 0.01 * (1 - min(i, 1))\" }\n[params]\nF = 8.0\n\
                [rhs]\n\"x[i]\" = \"(x[i+1] - x[i-2]) * x[i-1] - x[i] + F\"\n";
    let loaded = load_text(text, "l96.toml", &[]).unwrap();
    let Dynamics::User(l96) = loaded.dynamics else {
        panic!("not a user system")
    };
    let y0 = start(12, &mut r, &loaded.x0);
    assert_eq!(agree::<12>(&l96, &y0, 1e9, "Lorenz-96, N = 12"), 0);
}

#[test]
fn an_escape_or_a_blow_up_stops_the_kernel_where_it_stops_the_loop() {
    let mut r = Rng(5);
    let lorenz = flow(
        &["x", "y", "z"],
        &[],
        &["10 * (y - x)", "x * (28 - z) - y", "x * y - 8 / 3 * z"],
    );
    // |z| passes 25 within the first steps of most spans.
    let y0 = start(3, &mut r, &[1.0, 1.0, 24.9]);
    assert!(agree::<3>(&lorenz, &y0, 25.0, "Lorenz, radius 25") > 0);
    // x' = x² from 1 blows up at t = 1.25 (from t0 = 0.25): infinite, then NaN.
    let blow = flow(&["x", "y", "z"], &[], &["x^2", "-y", "x * z * 1e-3"]);
    let y0 = start(3, &mut r, &[1.0, 0.5, 0.1]);
    let mut errors = 0;
    for dt in [0.01, 0.003] {
        let t_end = 3.0;
        for mode in [Tangents::Jacobian, Tangents::Directional] {
            let a = span::<_, 3>(&blow, mode, &y0, dt, t_end, f64::INFINITY);
            let b = span::<_, 3>(&NoKernel(&blow), mode, &y0, dt, t_end, f64::INFINITY);
            assert_eq!(a.0, b.0, "blow-up, dt {dt}, {mode:?}");
            errors += usize::from(a.0.is_err());
            for (u, v) in a.1.iter().zip(&b.1) {
                assert!(same(*u, *v), "blow-up: {u} vs {v}");
            }
        }
    }
    assert_eq!(errors, 4, "every blow-up is an error");
}

#[test]
fn random_equations_run_the_same_in_the_kernel_and_the_loop() {
    let mut r = Rng(2027);
    let mut runs = 0;
    for case in 0..60 {
        let rhs: [String; 3] = std::array::from_fn(|_| expression(&mut r, 4));
        let Some(sys) = system(&rhs, 0.7, Backend::Compiled) else {
            continue;
        };
        if sys.rk4_kernel(Stages::StepPoints).is_none() {
            continue;
        }
        let x: Vec<f64> = (0..3).map(|_| r.uniform(-1.0, 1.0)).collect();
        let y0 = start(3, &mut r, &x);
        for mode in [Tangents::Jacobian, Tangents::Directional] {
            let a = span::<_, 3>(&sys, mode, &y0, 0.01, 0.25 + 0.37, 1e6);
            let b = span::<_, 3>(&NoKernel(&sys), mode, &y0, 0.01, 0.25 + 0.37, 1e6);
            let at = format!("case {case} {rhs:?} {mode:?}");
            assert_eq!(a.0, b.0, "{at}");
            for (u, v) in a.1.iter().zip(&b.1) {
                assert!(same(*u, *v), "{at}: {u} vs {v}");
            }
            assert!(same(a.2, b.2), "{at}: trace {} vs {}", a.2, b.2);
        }
        runs += 1;
    }
    assert!(runs >= 40, "only {runs} random systems compiled");
}

#[test]
fn an_interpreted_system_has_no_kernel() {
    let sys = flow(&["x", "y", "z"], &[], &["y", "z", "-x"]).with_backend(Backend::Interpreted);
    assert!(sys.rk4_kernel(Stages::StepPoints).is_none());
    assert!(sys.rk4_kernel(Stages::Directional).is_none());
}
