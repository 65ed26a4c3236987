//! The maximal exponent by the two-trajectory method (Benettin et al. 1976): a reference
//! and a perturbed trajectory, the separation renormalised every `tau`. It uses no
//! Jacobian, so it is an independent check on λ1 of the QR method.

use super::accumulate::Accumulator;
use super::{Failure, MaxExponent, Observer, SpectrumConfig, Throttle};
use crate::error::check_state;
use crate::integrate::{IntegratorConfig, Pair, StateOnly, Stepper};
use crate::system::Map;

/// A fixed, generic unit direction (no component zero, reproducible).
fn direction(n: usize) -> Vec<f64> {
    let v: Vec<f64> = (0..n)
        .map(|i| 1.0 + 0.5 * ((i as f64 + 1.0) * 1.618_033_988_749_895).fract())
        .collect();
    let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
    v.into_iter().map(|a| a / norm).collect()
}

fn separation(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (y - x) * (y - x))
        .sum::<f64>()
        .sqrt()
}

/// Pulls `b` back to distance `d0` from `a` along `b - a`; returns `ln(d / d0)`.
fn renormalise(a: &[f64], b: &mut [f64], d0: f64) -> f64 {
    let d = separation(a, b);
    for (bi, &ai) in b.iter_mut().zip(a) {
        *bi = ai + (*bi - ai) * d0 / d;
    }
    (d / d0).ln()
}

fn summarise(acc: Accumulator, steps: u64) -> MaxExponent {
    let (v, se, _) = acc.estimates();
    MaxExponent {
        value: v[0],
        stderr: se[0],
        time: acc.elapsed(),
        steps,
        history: acc.into_history(),
    }
}

/// The maximal exponent of a flow by the two-trajectory method.
pub fn flow_max_exponent<S: crate::system::Flow + ?Sized>(
    sys: &S,
    t0: f64,
    x0: &[f64],
    cfg: &SpectrumConfig,
    integrator: &IntegratorConfig,
    obs: &mut dyn Observer,
) -> Result<MaxExponent, Failure> {
    let n = sys.dim();
    cfg.validate(n, x0)?;
    integrator.validate()?;
    integrator.check_work(cfg.transient + cfg.time)?;
    let total = cfg.transient + cfg.time;
    let mut throttle = Throttle::new(total);
    let mut t = t0;
    let mut y = vec![0.0; 2 * n];
    y[..n].copy_from_slice(x0);
    let mut discard = 0.0;
    if cfg.transient > 0.0 {
        integrator.build().advance(
            &mut StateOnly::new(sys),
            &mut t,
            &mut y[..n],
            t0 + cfg.transient,
            &mut discard,
            cfg.escape_radius,
        )?;
    }
    let scale = y[..n].iter().map(|a| a * a).sum::<f64>().sqrt().max(1.0);
    let d0 = cfg.separation * scale;
    let u = direction(n);
    for i in 0..n {
        y[n + i] = y[i] + d0 * u[i];
    }
    let intervals = (cfg.time / cfg.tau).round().max(1.0) as u64;
    let dtau = cfg.time / intervals as f64;
    let start = t;
    let mut acc = Accumulator::new(1, intervals, cfg.batches, cfg.history_points);
    let mut pair = Pair::new(sys);
    let mut stepper = integrator.build();
    let mut steps = 0;
    for i in 1..=intervals {
        steps += stepper.advance(
            &mut pair,
            &mut t,
            &mut y,
            start + i as f64 * dtau,
            &mut discard,
            cfg.escape_radius,
        )?;
        let (a, b) = y.split_at_mut(n);
        let l = renormalise(a, b, d0);
        stepper.invalidate();
        acc.add(dtau, &[l]);
        throttle.tick(cfg.transient + (t - start), obs)?;
    }
    obs.progress(total, total);
    Ok(summarise(acc, steps))
}

/// The maximal exponent (per iteration) of a map by the two-trajectory method.
pub fn map_max_exponent<M: Map + ?Sized>(
    sys: &M,
    n0: u64,
    x0: &[f64],
    cfg: &SpectrumConfig,
    obs: &mut dyn Observer,
) -> Result<MaxExponent, Failure> {
    let n = sys.dim();
    cfg.validate(n, x0)?;
    let transient = cfg.transient.round() as u64;
    let iterations = cfg.time.round() as u64;
    let tau = (cfg.tau.round() as u64).max(1);
    let total = (transient + iterations) as f64;
    let mut throttle = Throttle::new(total);
    let mut a = x0.to_vec();
    let mut tmp = vec![0.0; n];
    let mut it = n0;
    for _ in 0..transient {
        sys.next(it, &a, &mut tmp);
        std::mem::swap(&mut a, &mut tmp);
        it += 1;
        check_state(it as f64, &a, cfg.escape_radius)?;
    }
    let scale = a.iter().map(|v| v * v).sum::<f64>().sqrt().max(1.0);
    let d0 = cfg.separation * scale;
    let u = direction(n);
    let mut b: Vec<f64> = a.iter().zip(&u).map(|(x, ui)| x + d0 * ui).collect();
    let intervals = iterations.div_ceil(tau);
    let mut acc = Accumulator::new(1, intervals, cfg.batches, cfg.history_points);
    let mut done = 0;
    for _ in 0..intervals {
        let len = tau.min(iterations - done);
        for _ in 0..len {
            sys.next(it, &a, &mut tmp);
            std::mem::swap(&mut a, &mut tmp);
            sys.next(it, &b, &mut tmp);
            std::mem::swap(&mut b, &mut tmp);
            it += 1;
            check_state(it as f64, &a, cfg.escape_radius)?;
        }
        done += len;
        let l = renormalise(&a, &mut b, d0);
        acc.add(len as f64, &[l]);
        throttle.tick((transient + done) as f64, obs)?;
    }
    obs.progress(total, total);
    Ok(summarise(acc, done))
}
