//! A system whose right-hand side fails (as a tether solve can) stops every integrator
//! with its own error, the time of the failed step and the last good state, and the
//! spectrum keeps the intervals it finished.

use tetherlyap_numerics::integrate::{StateOnly, Stepper};
use tetherlyap_numerics::{
    Flow, IntegratorConfig, NumericalError, RhsError, Scalar, SpectrumConfig, flow_spectrum,
};

/// The system's own error.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("out of domain at x = {0}")]
struct OutOfDomain(f64);

/// Where the ramp's domain ends (between steps of every integrator here).
const EDGE: f64 = 0.955;

/// `dx/dt = 1`, defined only for `x < EDGE`, with `dim − 1` decaying companions
/// (`dy/dt = −y`): from `x(0) = 0` it fails just before `t = EDGE`. Of dimension 2 it takes
/// the general path, of dimension 3 the fixed-size one.
struct Ramp(usize);

impl Flow for Ramp {
    fn dim(&self) -> usize {
        self.0
    }
    fn rhs<T: Scalar>(&self, _t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
        if x[0].re() >= EDGE {
            return Err(RhsError::new(OutOfDomain(x[0].re())));
        }
        dx[0] = T::from(1.0);
        for i in 1..self.0 {
            dx[i] = -x[i];
        }
        Ok(())
    }
}

fn check(e: &NumericalError) {
    match e {
        NumericalError::System { t, error, state } => {
            // The failure is at the first step whose stages reach the edge, from a good state.
            assert!(*t < EDGE && *t > 0.8, "t = {t}");
            assert!(
                state.0[0] < EDGE && (state.0[0] - t).abs() < 1e-9,
                "{state}"
            );
            let own = error
                .downcast_ref::<OutOfDomain>()
                .expect("the system's own error");
            assert!(own.0 >= EDGE);
            assert!(e.to_string().contains("out of domain"), "{e}");
        }
        other => panic!("expected a system failure, got {other}"),
    }
}

#[test]
fn every_integrator_reports_the_systems_error() {
    let configs = [
        IntegratorConfig::Rk4 { dt: 0.01 },
        IntegratorConfig::Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
            h_max: 0.05,
        },
    ];
    for (integrator, dim) in configs.into_iter().flat_map(|c| [(c, 2), (c, 3)]) {
        let cfg = SpectrumConfig {
            transient: 0.0,
            time: 5.0,
            tau: 0.1,
            ..Default::default()
        };
        let x0 = [0.0, 1.0, 1.0];
        let f = flow_spectrum(&Ramp(dim), 0.0, &x0[..dim], &cfg, &integrator, &mut ())
            .expect_err("the ramp leaves its domain");
        check(&f.error);
        let partial = f.partial.expect("intervals before the failure are kept");
        // Intervals before the edge: the contracting direction's exponent is −1.
        assert!(
            partial.exponents.iter().any(|l| (l + 1.0).abs() < 1e-3),
            "{partial:?}"
        );
        // The partial result ends at its last finished interval, state and time together
        // (x = t on the ramp), not at the failed step inside the next one.
        let (t, x) = (partial.final_time, &partial.final_state);
        assert!((t - 0.9).abs() < 1e-9, "{integrator:?}, dim {dim}: t = {t}");
        assert!(
            (x[0] - t).abs() < 1e-9,
            "{integrator:?}, dim {dim}: {x:?} at {t}"
        );
        assert!((x[1] - (-t).exp()).abs() < 1e-6, "{x:?} at {t}");
    }
}

#[test]
fn the_plain_stepper_reports_it_too() {
    let mut stepper = tetherlyap_numerics::integrate::Rk4::new(0.01);
    let mut sys = StateOnly::new(&Ramp(2));
    let (mut t, mut x, mut trace) = (0.0, vec![0.0, 1.0], 0.0);
    let e = stepper
        .advance(&mut sys, &mut t, &mut x, 2.0, &mut trace, 1e9)
        .expect_err("fails before t = 2");
    check(&e);
}
