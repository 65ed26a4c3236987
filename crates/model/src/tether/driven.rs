//! The cable alone with its top end driven on a prescribed path: the harness that compares
//! the lumped-mass cable with other cable codes (MoorDyn's coupled end point) and with
//! closed forms, free of the vehicle's dynamics.

use super::LumpedMass;
use tetherlyap_numerics::integrate::{Augmented, Rk4, StateOnly, Stepper};
use tetherlyap_numerics::{Flow, NumericalError, RhsError, Scalar};

/// A prescribed path of the cable's top end: position (m) and velocity (m/s) in E at
/// time `t` (s).
pub trait EndPath {
    /// `(position, velocity)` at `t`.
    fn at(&self, t: f64) -> ([f64; 3], [f64; 3]);
}

impl<F: Fn(f64) -> ([f64; 3], [f64; 3])> EndPath for F {
    fn at(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        self(t)
    }
}

/// One output row of a driven run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DrivenSample {
    /// Time (s).
    pub t: f64,
    /// Tension at the top end (N).
    pub tension: f64,
    /// Its horizontal part (N).
    pub horizontal: f64,
    /// Length of cable lying on the ground (m, from the nodes below `z = 0.01 l_s`).
    pub grounded: f64,
}

/// The node states under a driven top end, as a [`Flow`] of the `6N` node variables.
pub(super) struct Driven<'a, P: EndPath> {
    /// The cable.
    pub cable: &'a LumpedMass,
    /// Its top end's path.
    pub path: &'a P,
    /// Steady wind (m/s, E).
    pub wind: [f64; 3],
}

impl<P: EndPath> Flow for Driven<'_, P> {
    fn dim(&self) -> usize {
        self.cable.states()
    }
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
        let (p, v) = self.path.at(t);
        let lift = |a: [f64; 3]| [T::from(a[0]), T::from(a[1]), T::from(a[2])];
        self.cable.dynamics(lift(p), lift(v), x, self.wind, dx);
        Ok(())
    }
}

/// Runs the cable from its static equilibrium under `path.at(0)` with the top end on
/// `path`, in steady `wind` (m/s), by RK4 at `dt` (s) to `t_end` (s), writing a sample
/// every `output_dt` (s). A run that blows up stops with the error and the time.
pub fn drive_end<P: EndPath>(
    cable: &LumpedMass,
    path: &P,
    wind: [f64; 3],
    t_end: f64,
    dt: f64,
    output_dt: f64,
) -> Result<Vec<DrivenSample>, NumericalError> {
    for (name, v) in [("t_end", t_end), ("dt", dt), ("output_dt", output_dt)] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(NumericalError::Setting {
                name,
                expected: "positive and finite",
                value: v,
            });
        }
    }
    let sys = Driven { cable, path, wind };
    let mut x = cable.initial_nodes(path.at(0.0).0);
    let mut state = StateOnly::new(&sys);
    debug_assert_eq!(state.len(), x.len());
    let mut rk4 = Rk4::new(dt);
    let rows = (t_end / output_dt).round().max(1.0) as usize;
    let mut out = Vec::with_capacity(rows + 1);
    let mut t = 0.0;
    out.push(sample(cable, path, wind, t, &x));
    let mut ignored = 0.0;
    for i in 1..=rows {
        let t_next = i as f64 * t_end / rows as f64;
        rk4.advance(&mut state, &mut t, &mut x, t_next, &mut ignored, 1e9)?;
        out.push(sample(cable, path, wind, t, &x));
    }
    Ok(out)
}

fn sample<P: EndPath>(
    cable: &LumpedMass,
    path: &P,
    wind: [f64; 3],
    t: f64,
    x: &[f64],
) -> DrivenSample {
    let (p, v) = path.at(t);
    let load = cable.drone_load(p, v, x, wind);
    let ls = cable.segment();
    let low = (0..cable.nodes)
        .filter(|i| x[3 * i + 2] < 0.01 * ls)
        .count();
    DrivenSample {
        t,
        tension: load.tension,
        horizontal: load.horizontal,
        grounded: low as f64 * ls,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tether::FixedLength;

    fn cable(nodes: usize) -> LumpedMass {
        LumpedMass::reference(nodes)
    }

    #[test]
    fn an_end_held_still_keeps_the_static_tension() {
        let c = cable(10);
        let end = [60.0, 0.0, 80.0];
        let (_, hv) = c.static_nodes(end).unwrap();
        let still = |_t: f64| (end, [0.0; 3]);
        let run = drive_end(&c, &still, [0.0; 3], 5.0, 2e-3, 0.5).unwrap();
        let want = (hv[0] * hv[0] + hv[1] * hv[1]).sqrt();
        for s in &run {
            assert!((s.tension - want).abs() < 1e-6 * want, "{s:?} vs {want}");
            assert!((s.horizontal - hv[0]).abs() < 1e-6 * want);
        }
    }

    #[test]
    fn a_slow_ramp_ends_on_the_elastic_catenary() {
        // Drawn out from 50 m to 80 m in 60 s on a smooth (cosine) profile, then held: the
        // dynamic cable settles about its static equilibrium for the end position (its
        // lightly damped swing averaged over the last 30 s), which is Irvine's elastic
        // catenary within the lumping's 1/N².
        use std::f64::consts::PI;
        let c = cable(24);
        let ramp = |t: f64| {
            let u = (t / 60.0).min(1.0);
            let v = if t < 60.0 {
                15.0 * PI / 60.0 * (PI * u).sin()
            } else {
                0.0
            };
            ([65.0 - 15.0 * (PI * u).cos(), 0.0, 80.0], [v, 0.0, 0.0])
        };
        let run = drive_end(&c, &ramp, [0.0; 3], 100.0, 2e-3, 0.5).unwrap();
        let tail = &run[140..];
        let mean =
            |f: fn(&DrivenSample) -> f64| tail.iter().map(f).sum::<f64>() / tail.len() as f64;
        let (tension, horizontal) = (mean(|s| s.tension), mean(|s| s.horizontal));
        let cat = FixedLength::new(0.14, 120.0, 2e4)
            .load([80.0, 0.0, 80.0])
            .unwrap();
        let (_, hv) = c.static_nodes([80.0, 0.0, 80.0]).unwrap();
        let lumped = (hv[0] * hv[0] + hv[1] * hv[1]).sqrt();
        eprintln!(
            "mean {tension} / {horizontal} vs static {lumped} / {}, catenary {} / {}",
            hv[0], cat.tension, cat.horizontal
        );
        assert!((tension - lumped).abs() < 5e-4 * lumped);
        assert!((horizontal - hv[0]).abs() < 5e-4 * lumped);
        assert!((tension - cat.tension).abs() < 2e-3 * cat.tension);
        // While drawn out the tension rises (the cable straightens).
        assert!(run[60].tension > run[0].tension && tension > run[60].tension);
    }

    #[test]
    fn a_slack_cable_lies_partly_on_the_ground() {
        let c = cable(20);
        let low = |_t: f64| ([40.0, 0.0, 20.0], [0.0; 3]);
        let run = drive_end(&c, &low, [0.0; 3], 2.0, 2e-3, 1.0).unwrap();
        // 120 m of cable for a 45 m reach: most of it on the ground.
        assert!(run.iter().all(|s| s.grounded > 40.0), "{:?}", run[0]);
    }

    #[test]
    fn bad_settings_are_named() {
        let still = |_t: f64| ([60.0, 0.0, 80.0], [0.0; 3]);
        let e = drive_end(&cable(4), &still, [0.0; 3], 1.0, 0.0, 0.1).unwrap_err();
        assert!(e.to_string().contains("dt"), "{e}");
    }
}
