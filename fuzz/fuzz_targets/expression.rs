//! The expression language: the first line is the right-hand side of `x`, the second that
//! of `y`, over variables `x, y` and a parameter `k`. A system that compiles is evaluated
//! by the interpreter and by the compiled code (where the machine has a code generator),
//! in `f64` and in dual numbers, at a few points: the values must be the same bits (NaN
//! alike), the derivatives too unless the interpreter's is NaN from a `0 · ∞` the compiled
//! code leaves out. The same equations with a third variable (`z' = -z`) then take RK4
//! steps through the compiled step kernel and through the fixed-size loop calling the
//! compiled lanes: the same bits, or the same error. Errors are fine; a panic, a crash or a
//! stack overflow is a bug.
#![no_main]

use tetherlyap_numerics::error::RhsError;
use tetherlyap_numerics::expr::{Backend, ExprSystem, SystemKind};
use tetherlyap_numerics::integrate::{FixedTangent, Rk4, Stepper, Tangents};
use tetherlyap_numerics::scalar::{Jet, Scalar};
use tetherlyap_numerics::system::Flow;

/// A system without its step kernel: the fixed-size loop over its compiled lanes.
struct NoKernel<'a>(&'a ExprSystem);

impl Flow for NoKernel<'_> {
    fn dim(&self) -> usize {
        Flow::dim(self.0)
    }
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
        self.0.rhs(t, x, dx)
    }
}

/// Twelve RK4 steps of 0.05 with a full frame in `mode`: the outcome and the point.
fn steps<S: Flow>(sys: &S, mode: Tangents) -> (Result<u64, String>, Vec<f64>) {
    let mut y = vec![0.25, -2.0, 0.5, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let (mut t, mut trace) = (0.0, 0.0);
    let mut fixed = FixedTangent::<S, 3>::new(sys, mode);
    let out = Rk4::new(0.05).advance(&mut fixed, &mut t, &mut y, 0.6, &mut trace, 1e12);
    y.push(trace);
    (out.map_err(|e| format!("{e:?}")), y)
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()) || (a == 0.0 && b == 0.0)
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let mut lines = text.splitn(2, '\n');
    let (fx, fy) = (lines.next().unwrap_or(""), lines.next().unwrap_or("0"));
    let Ok(interpreted) = ExprSystem::new(
        SystemKind::Flow,
        vec!["x".into(), "y".into()],
        vec![("k".into(), 1.5)],
        &[("x", fx), ("y", fy)],
    ) else {
        return;
    };
    let interpreted = interpreted.with_backend(Backend::Interpreted);
    let compiled = interpreted.clone().with_backend(Backend::Compiled);
    for (t, x) in [(0.5, [0.25, -2.0]), (0.0, [0.0, -0.0]), (1e300, [1e300, f64::INFINITY])] {
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        interpreted.rhs(t, &x, &mut a).unwrap();
        compiled.rhs(t, &x, &mut b).unwrap();
        for i in 0..2 {
            assert!(same(a[i], b[i]), "f{i} at {x:?}: {} vs {}", a[i], b[i]);
        }
        let xd = [Jet::new(x[0], [1.0, 0.5]), Jet::new(x[1], [0.0, -1.0])];
        let (mut a, mut b) = ([Jet::<2>::from(0.0); 2], [Jet::<2>::from(0.0); 2]);
        interpreted.rhs(t, &xd, &mut a).unwrap();
        compiled.rhs(t, &xd, &mut b).unwrap();
        for i in 0..2 {
            assert!(same(a[i].re, b[i].re), "f{i} at {x:?}: {} vs {}", a[i].re, b[i].re);
            for l in 0..2 {
                let (p, q) = (a[i].du[l], b[i].du[l]);
                assert!(same(p, q) || p.is_nan(), "∂f{i} lane {l} at {x:?}: {p} vs {q}");
            }
        }
    }
    let Ok(three) = ExprSystem::new(
        SystemKind::Flow,
        vec!["x".into(), "y".into(), "z".into()],
        vec![("k".into(), 1.5)],
        &[("x", fx), ("y", fy), ("z", "-z")],
    ) else {
        return;
    };
    let three = three.with_backend(Backend::Compiled);
    for mode in [Tangents::Jacobian, Tangents::Directional] {
        let (a, b) = (steps(&three, mode), steps(&NoKernel(&three), mode));
        assert_eq!(a.0, b.0, "{mode:?}");
        for (u, v) in a.1.iter().zip(&b.1) {
            assert!(same(*u, *v), "{mode:?}: kernel {u} loop {v}");
        }
    }
});
