//! Dryden turbulence, MIL-F-8785C low-altitude forms, generated once on a fine grid of its
//! own and interpolated, so that its level and correlation do not depend on the
//! simulation's time step.
//!
//! Components in the mean wind's axes: `u` along the mean wind's horizontal direction
//! (east when the air is calm), `v` across it (90° to the left), `w` vertical, with
//! `R_u(τ) = σ_u² e^{−Vτ/L_u}` and `R(τ) = σ² (1 − Vτ/(2L)) e^{−Vτ/L}` for `v`, `w`. Each is sampled *exactly* at the grid
//! points: `u` by its AR(1) recursion, `v`, `w` by the exact discretisation of the
//! two-state shaping filter `(1 + √3 (L/V) s)/(1 + (L/V) s)²`, started in its stationary
//! distribution. Low altitude (h < 1000 ft): `L_w = h`, `L_u = L_v = h/(0.177 +
//! 0.000823 h)^1.2`, `σ_w = 0.1 W20`, `σ_u = σ_v = σ_w/(0.177 + 0.000823 h)^0.4`, with
//! `h` and `L` in feet in those formulas.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Parameters of the turbulence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenSpec {
    /// Wind speed at 20 ft (6.1 m), `W20` (m/s): 7.7 light, 15.4 moderate, 23 severe.
    pub w20: f64,
    /// Altitude used for the scales (m), clamped to 3–300 m.
    pub altitude: f64,
    /// Speed that advects the frozen turbulence past the vehicle (m/s).
    pub airspeed: f64,
    /// Seed of the random generator.
    pub seed: u64,
}

/// Intensities (m/s) and scale lengths (m) of the three components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenScales {
    /// `σ_u, σ_v, σ_w` (m/s).
    pub sigma: [f64; 3],
    /// `L_u, L_v, L_w` (m).
    pub length: [f64; 3],
}

impl DrydenSpec {
    /// The MIL-F-8785C low-altitude intensities and scales.
    pub fn scales(&self) -> DrydenScales {
        const FT: f64 = 0.3048;
        let h_ft = (self.altitude.clamp(3.0, 300.0)) / FT;
        let f = 0.177 + 0.000823 * h_ft;
        let sigma_w = 0.1 * self.w20;
        let sigma_uv = sigma_w / f.powf(0.4);
        let l_uv = h_ft / f.powf(1.2) * FT;
        DrydenScales {
            sigma: [sigma_uv, sigma_uv, sigma_w],
            length: [l_uv, l_uv, h_ft * FT],
        }
    }
}

/// A realisation of Dryden turbulence over `[0, duration]`.
#[derive(Debug, Clone)]
pub struct Dryden {
    /// The specification it was drawn from.
    pub spec: DrydenSpec,
    /// Grid step (s).
    pub dt: f64,
    /// Unit vector of `u` in the horizontal plane of E (the mean wind's direction).
    pub along: [f64; 2],
    samples: Vec<[f64; 3]>,
}

impl Dryden {
    /// The grid step (s) and number of grid points a realisation over `[0, duration]`
    /// (s) takes: 50 points per shortest correlation time (interpolation loses < 1 % of
    /// the variance), at most 0.05 s apart. A count, in `f64`: check it before drawing.
    pub fn grid(spec: &DrydenSpec, duration: f64) -> (f64, f64) {
        let sc = spec.scales();
        let v = spec.airspeed.max(0.1);
        let tau_min = sc.length[0].min(sc.length[2]) / v;
        let dt = (tau_min / 50.0).min(0.05);
        (dt, (duration.max(0.0) / dt).ceil() + 2.0)
    }

    /// Bytes a realisation over `[0, duration]` (s) needs while it is drawn.
    pub fn bytes(spec: &DrydenSpec, duration: f64) -> f64 {
        Self::grid(spec, duration).1 * 48.0
    }

    /// Draws a realisation covering `[0, duration]` (s); check [`Dryden::bytes`] first.
    pub fn generate(spec: DrydenSpec, duration: f64) -> Self {
        let sc = spec.scales();
        let v = spec.airspeed.max(0.1);
        let (dt, n) = Self::grid(&spec, duration);
        let n = n as usize;
        // One random stream per component, so that a longer realisation starts with the
        // shorter one (the same turbulence over the time both cover, whatever the length).
        let stream = |k: u64| {
            let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
            rng.set_stream(k);
            move || -> f64 { rng.sample(StandardNormal) }
        };
        let u = ar1(n, sc.sigma[0], v / sc.length[0], dt, &mut stream(0));
        let vy = second_order(n, sc.sigma[1], v / sc.length[1], dt, &mut stream(1));
        let w = second_order(n, sc.sigma[2], v / sc.length[2], dt, &mut stream(2));
        let samples = (0..n).map(|i| [u[i], vy[i], w[i]]).collect();
        Self {
            spec,
            dt,
            along: [1.0, 0.0],
            samples,
        }
    }

    /// The same realisation with `u` along the horizontal direction of `wind` (m/s, E);
    /// east when `wind` has no horizontal part.
    pub fn aligned_with(mut self, wind: [f64; 3]) -> Self {
        let h = wind[0].hypot(wind[1]);
        self.along = if h > 0.0 {
            [wind[0] / h, wind[1] / h]
        } else {
            [1.0, 0.0]
        };
        self
    }

    /// Turbulence velocity at time `t` (m/s, E); held constant outside the grid.
    pub fn velocity(&self, t: f64) -> [f64; 3] {
        let x = (t / self.dt).max(0.0);
        let i = (x.floor() as usize).min(self.samples.len() - 2);
        let f = (x - i as f64).min(1.0);
        let (a, b) = (self.samples[i], self.samples[i + 1]);
        let [u, v, w] = [0, 1, 2].map(|k| a[k] + f * (b[k] - a[k]));
        let [ex, ey] = self.along;
        [u * ex - v * ey, u * ey + v * ex, w]
    }
}

/// Exact AR(1) samples of a process with `R(τ) = σ² e^{−aτ}`.
fn ar1(n: usize, sigma: f64, a: f64, dt: f64, normal: &mut impl FnMut() -> f64) -> Vec<f64> {
    let rho = (-a * dt).exp();
    let q = sigma * (1.0 - rho * rho).sqrt();
    let mut x = sigma * normal();
    (0..n)
        .map(|_| {
            let out = x;
            x = rho * x + q * normal();
            out
        })
        .collect()
}

/// Exact samples of `R(τ) = σ² (1 − aτ/2) e^{−aτ}`: the filter `a(a + √3 s)/(s + a)²` in
/// controllable form, `A = [[0, 1], [−a², −2a]]`, `B = (0, 1)`, `C = (a², √3 a)`, whose
/// stationary output variance is `a`.
fn second_order(
    n: usize,
    sigma: f64,
    a: f64,
    dt: f64,
    normal: &mut impl FnMut() -> f64,
) -> Vec<f64> {
    // e^{At} = e^{−at} (I + t (A + aI)), since (A + aI)² = 0.
    let expm = |t: f64| {
        let e = (-a * t).exp();
        [
            [e * (1.0 + a * t), e * t],
            [-e * a * a * t, e * (1.0 - a * t)],
        ]
    };
    let phi = expm(dt);
    // Q = ∫_0^dt e^{As} B Bᵀ e^{Aᵀs} ds by composite Simpson (smooth integrand).
    let m = 200;
    let mut q = [0.0; 3]; // q11, q12, q22
    for i in 0..=m {
        let s = dt * i as f64 / m as f64;
        let w = if i == 0 || i == m {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let e = expm(s);
        let (b0, b1) = (e[0][1], e[1][1]); // e^{As} B
        q[0] += w * b0 * b0;
        q[1] += w * b0 * b1;
        q[2] += w * b1 * b1;
    }
    q.iter_mut().for_each(|v| *v *= dt / (3.0 * m as f64));
    let l11 = q[0].sqrt();
    let l21 = q[1] / l11;
    let l22 = (q[2] - l21 * l21).max(0.0).sqrt();
    // Stationary covariance: P = diag(1/(4a³), 1/(4a)).
    let mut x = [
        normal() / (4.0 * a.powi(3)).sqrt(),
        normal() / (4.0 * a).sqrt(),
    ];
    let scale = sigma / a.sqrt();
    let c = [a * a, 3f64.sqrt() * a];
    (0..n)
        .map(|_| {
            let out = scale * (c[0] * x[0] + c[1] * x[1]);
            let (z1, z2) = (normal(), normal());
            x = [
                phi[0][0] * x[0] + phi[0][1] * x[1] + l11 * z1,
                phi[1][0] * x[0] + phi[1][1] * x[1] + l21 * z1 + l22 * z2,
            ];
            out
        })
        .collect()
}
