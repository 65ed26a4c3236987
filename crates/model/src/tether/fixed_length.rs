//! A fixed paid-out length: the elastic catenary (Irvine, *Cable Structures*, 1981)
//! through the winch `(0, 0)` and the drone `(d, h)`, of unstretched length `L0`, weight
//! `λ` per unstretched metre and axial stiffness `EA`. Slack, it is the inextensible
//! catenary of that length (to `T/EA`); taut, the line stretches elastically.
//!
//! With `H` the horizontal tension and `V` the vertical component at the drone,
//! ```text
//! d = H L0/EA + (H/λ) [asinh(V/H) − asinh((V − λL0)/H)]
//! h = (V L0 − λ L0²/2)/EA + (H/λ) [√(1 + (V/H)²) − √(1 + ((V − λL0)/H)²)]
//! ```
//! solved by Newton in `(H, V)` from the inextensible solution, a pure function of the
//! drone's position (no warm start from an earlier call). The horizontal distance is
//! regularised as `√(x² + y² + ε²)`, `ε = 1e-6 L0`, so that the load is smooth over the
//! winch and its stiffness there is the limit `H/d`.
//!
//! With ground contact (the winch at ground level) a cable whose free shape would dip
//! below the ground lies on it instead — the mooring line on a seabed, friction neglected.
//! A free solution with `V < λL0` has its vertex inside the span, below the winch, so the
//! ground regimes are:
//! - *grounded, taut*: `L_s = V/λ` hangs from its touchdown point (vertex there, `V = 0`),
//!   the rest lies on the ground carrying `H` to the winch and no weight to the drone:
//!   ```text
//!   d = L0 − V/λ + H L0/EA + (H/λ) asinh(V/H)
//!   h = (H/λ) (√(1 + (V/H)²) − 1) + V²/(2 EA λ)
//!   ```
//!   (at `V = λL0` these equal the free equations, value and first derivatives);
//! - *slack on the ground*: when `d + L_s0 ≤ L0`, with `L_s0` the length that hangs
//!   straight down to the ground (`h = L_s0 + λ L_s0²/(2EA)`), the grounded part has slack
//!   and, without friction, no tension: `H = 0`, `V = λ L_s0`.
//!
//! The reported length is the stretched arc length `∫ (1 + T/EA) ds` from the winch.

use super::{TetherError, TetherLoad};
use tetherlyap_numerics::Scalar;

/// Elastic catenary of fixed unstretched length.
#[derive(Debug, Clone, Copy)]
pub struct FixedLength {
    /// Weight per unstretched metre `λ` (N/m).
    pub lambda: f64,
    /// Unstretched paid-out length `L0` (m).
    pub length: f64,
    /// Axial stiffness `EA` (N).
    pub stiffness: f64,
    /// Whether the cable can lie on the ground (z = 0) instead of dipping below it.
    pub ground: bool,
}

/// Which equations hold at the drone's position.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Regime {
    /// Hanging free between the winch and the drone.
    Free,
    /// Partly on the ground, taut.
    Grounded,
    /// Hanging straight down from the drone; the rest lies slack on the ground.
    Slack,
}

/// Residuals and their Jacobian in `(H, V)` at `(d, h)`.
struct Eval {
    r: [f64; 2],
    j: [[f64; 2]; 2],
}

impl FixedLength {
    /// A cable of weight `lambda` (N/m), length `length` (m) and stiffness `stiffness` (N).
    pub fn new(lambda: f64, length: f64, stiffness: f64) -> Self {
        Self {
            lambda,
            length,
            stiffness,
            ground: false,
        }
    }

    /// The same cable lying on the ground where it would dip below it.
    pub fn with_ground(mut self, ground: bool) -> Self {
        self.ground = ground;
        self
    }

    /// The residuals in any scalar type (used once in dual numbers at the root), written
    /// without cancellation: with `δ = a1 − a0 = λL0/H`, `√(1+a1²) − √(1+a0²) =
    /// δ (a1 + a0)/(q1 + q0)` and, for `a1 a0 > 0`, `asinh a1 − asinh a0 =
    /// asinh(δ (a1 + a0)/(a1 q0 + a0 q1))`.
    fn residual<T: Scalar>(&self, h_t: T, v: T, d: T, h: T, l0: T) -> [T; 2] {
        let (lam, ea) = (self.lambda, self.stiffness);
        let a1 = v / h_t;
        let a0 = (v - l0 * lam) / h_t;
        let (q1, q0) = ((a1 * a1 + 1.0).sqrt(), (a0 * a0 + 1.0).sqrt());
        let delta = l0 * lam / h_t;
        let s = if a1.re() * a0.re() > 0.0 {
            (delta * (a1 + a0) / (a1 * q0 + a0 * q1)).asinh()
        } else {
            a1.asinh() - a0.asinh()
        };
        let r1 = h_t * l0 / ea + h_t / lam * s - d;
        let r2 = (v * l0 - l0 * l0 * (lam * 0.5)) / ea + (a1 + a0) / (q1 + q0) * l0 - h;
        [r1, r2]
    }

    fn eval(&self, hh: f64, v: f64, d: f64, h: f64) -> Eval {
        let (lam, l0, ea) = (self.lambda, self.length, self.stiffness);
        let r = self.residual(hh, v, d, h, l0);
        let a1 = v / hh;
        let a0 = (v - lam * l0) / hh;
        let (q1, q0) = ((1.0 + a1 * a1).sqrt(), (1.0 + a0 * a0).sqrt());
        let delta = lam * l0 / hh;
        let (s, cross) = if a1 * a0 > 0.0 {
            let c = delta * (a1 + a0) / (a1 * q0 + a0 * q1); // a1 q0 − a0 q1
            (c.asinh(), c)
        } else {
            (a1.asinh() - a0.asinh(), a1 * q0 - a0 * q1)
        };
        let p = cross / (q0 * q1); // a1/q1 − a0/q0
        let off = -(l0 / hh) * (a1 + a0) / ((q1 + q0) * q0 * q1); // (1/q1 − 1/q0)/λ
        let j = [[l0 / ea + (s - p) / lam, off], [off, l0 / ea + p / lam]];
        Eval { r, j }
    }

    /// A cold start: the inextensible catenary of length `L0` (or a straight stretched
    /// line when the chord is longer than `L0`).
    fn cold_start(&self, d: f64, h: f64) -> (f64, f64) {
        let (lam, l0, ea) = (self.lambda, self.length, self.stiffness);
        let chord = (d * d + h * h).sqrt();
        if chord >= l0 * 0.999 {
            let t = (ea * (chord / l0 - 1.0)).max(lam * l0);
            return (t * d / chord, t * h / chord + 0.5 * lam * l0);
        }
        // Inextensible: √(L0² − h²) = 2a sinh(d / 2a), falling in a from ∞ (a → 0) to d
        // (a → ∞): bisection in ln a. (Newton from a = d/2 could overshoot to a tiny a,
        // where sinh overflows: the start was then NaN, near the vertical.)
        let target = (l0 * l0 - h * h).sqrt();
        let f = |a: f64| 2.0 * a * (d / (2.0 * a)).sinh() - target;
        // sinh(x) overflows beyond x ≈ 710: the lower end keeps x at 350.
        let (mut lo, mut hi) = (d / 700.0, 1e9 * (d + h + l0));
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if f(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi / lo < 1.0 + 1e-13 {
                break;
            }
        }
        let a = (lo * hi).sqrt();
        let mu = d / (2.0 * a);
        let m = (h / (2.0 * a * mu.sinh())).asinh();
        (lam * a, lam * a * (mu + m).sinh())
    }

    fn solve_free(&self, d: f64, h: f64) -> Option<(f64, f64)> {
        let eval = |hh, v| self.eval(hh, v, d, h);
        let tol = 1e-12 * (d + h + self.length);
        newton(self.cold_start(d, h), eval, tol, f64::INFINITY)
    }

    /// The grounded residuals (see the module docs) in any scalar type, without
    /// cancellation: `√(1 + a²) − 1 = a²/(√(1 + a²) + 1)`.
    fn residual_grounded<T: Scalar>(&self, h_t: T, v: T, d: T, h: T, l0: T) -> [T; 2] {
        let (lam, ea) = (self.lambda, self.stiffness);
        let a = v / h_t;
        let q = (a * a + 1.0).sqrt();
        let r1 = -(v / lam) + l0 + h_t * l0 / ea + h_t / lam * a.asinh() - d;
        let r2 = h_t / lam * (a * a / (q + 1.0)) + v * v / (2.0 * ea * lam) - h;
        [r1, r2]
    }

    fn eval_grounded(&self, hh: f64, v: f64, d: f64, h: f64) -> Eval {
        let (lam, l0, ea) = (self.lambda, self.length, self.stiffness);
        let r = self.residual_grounded(hh, v, d, h, l0);
        let a = v / hh;
        let q = (1.0 + a * a).sqrt();
        let off = -(a * a) / (lam * q * (q + 1.0)); // (1/q − 1)/λ
        let j = [
            [l0 / ea + (a.asinh() - a / q) / lam, off],
            [off, a / (lam * q) + v / (ea * lam)],
        ];
        Eval { r, j }
    }

    /// Length hanging straight down from height `h` (m) to the ground (unstretched, m).
    fn hanging_length(&self, h: f64) -> f64 {
        let k = 2.0 * self.lambda * h / self.stiffness;
        2.0 * h / (1.0 + (1.0 + k).sqrt())
    }

    /// A start for the grounded solve: the inextensible touchdown catenary (bisection in
    /// `ln a` on the horizontal span), or a line stretched along the ground.
    fn grounded_start(&self, d: f64, h: f64) -> (f64, f64) {
        let (lam, l0) = (self.lambda, self.length);
        if d >= l0 || h <= 0.0 {
            let t = (self.stiffness * (d / l0 - 1.0)).max(1e-3 * lam * l0);
            return (t, lam * h.max(0.0));
        }
        // f(a) = L0 − √(h² + 2ah) + a acosh(1 + h/a) − d rises from L0 − h − d < 0 to L0 − d.
        let f = |a: f64| {
            let x = h / a;
            l0 - (h * h + 2.0 * a * h).sqrt() + a * (x * (2.0 + x)).sqrt().asinh() - d
        };
        let (mut lo, mut hi) = (1e-9 * (d + h), 1e9 * (d + h));
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if f(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi / lo < 1.0 + 1e-12 {
                break;
            }
        }
        let a = (lo * hi).sqrt();
        (lam * a, lam * (h * h + 2.0 * a * h).sqrt())
    }

    fn solve_grounded(&self, d: f64, h: f64) -> Option<(f64, f64)> {
        let eval = |hh, v| self.eval_grounded(hh, v, d, h);
        newton(
            self.grounded_start(d, h),
            eval,
            1e-12 * (d + h + self.length),
            self.lambda * self.length,
        )
    }

    /// The regime and `(H, V)` at `(d, h)`: free first (vertex outside the span), then
    /// grounded; a pure function of `(d, h)`.
    fn solve(&self, d: f64, h: f64) -> Option<(Regime, f64, f64)> {
        let vmax = self.lambda * self.length;
        if !self.ground {
            self.solve_free(d, h).map(|(a, b)| (Regime::Free, a, b))
        } else {
            let h = h.max(0.0);
            let hang = self.hanging_length(h);
            if d + hang <= self.length {
                Some((Regime::Slack, 0.0, self.lambda * hang))
            } else if h == 0.0 {
                // On the ground, stretched along it.
                let t = self.stiffness * (d / self.length - 1.0);
                Some((Regime::Grounded, t, 0.0))
            } else {
                let grounded = || {
                    self.solve_grounded(d, h)
                        .filter(|&(_, v)| v <= vmax)
                        .map(|(a, b)| (Regime::Grounded, a, b))
                };
                self.solve_free(d, h)
                    .filter(|&(_, v)| v >= vmax)
                    .map(|(a, b)| (Regime::Free, a, b))
                    .or_else(grounded)
            }
        }
    }

    /// Stretched arc length (m) of the solution `(H, V)` in `regime`: `L0 + ∫ T/EA ds`,
    /// with `∫ √(H² + u²) du = ½ [u √(H² + u²) + H² asinh(u/H)]` along the hanging part.
    fn stretched_length(&self, regime: Regime, hh: f64, v: f64) -> f64 {
        let (lam, l0, ea) = (self.lambda, self.length, self.stiffness);
        let prim = |u: f64| {
            let root = (hh * hh + u * u).sqrt();
            let ash = if hh > 0.0 { (u / hh).asinh() } else { 0.0 };
            0.5 * (u * root + hh * hh * ash)
        };
        match regime {
            Regime::Free => l0 + (prim(v) - prim(v - lam * l0)) / (lam * ea),
            Regime::Grounded => l0 + hh * (l0 - v / lam) / ea + prim(v) / (lam * ea),
            Regime::Slack => l0 + v * v / (2.0 * lam * ea),
        }
    }

    /// The load at drone position `pos` (E, m), or the solve's failure.
    pub fn load<T: Scalar>(&self, pos: [T; 3]) -> Result<TetherLoad<T>, TetherError> {
        self.load_at_length(pos, T::from(self.length))
            .map(|(load, _)| load)
    }

    /// The load at drone position `pos` (E, m) with `l0` (m) paid out instead of
    /// `self.length`, and the tension at the winch (N): a winch's drum turns `L0` into a
    /// state, and the derivatives through `l0` are exact like those through `pos`.
    pub fn load_at_length<T: Scalar>(
        &self,
        pos: [T; 3],
        l0: T,
    ) -> Result<(TetherLoad<T>, T), TetherError> {
        let c = Self {
            length: l0.re(),
            ..*self
        };
        let mut h = pos[2];
        if c.ground && h.re() < 0.0 {
            h = T::from(0.0);
        }
        let eps = l0 * 1e-6;
        let d = (pos[0] * pos[0] + pos[1] * pos[1] + eps * eps).sqrt();
        let (regime, hs, vs) = c.solve(d.re(), h.re()).ok_or(TetherError::NoConvergence {
            model: "fixed-length",
            d: d.re(),
            h: h.re(),
        })?;
        let length = T::from(c.stretched_length(regime, hs, vs));
        let zero = T::from(0.0);
        let (hz, v) = match regime {
            Regime::Slack => {
                // V = λ L_s0(h): exact derivative through h; no horizontal stiffness.
                let k = h * (2.0 * c.lambda / c.stiffness);
                let hang = h * 2.0 / ((k + 1.0).sqrt() + 1.0);
                (zero, hang * c.lambda)
            }
            Regime::Grounded if vs == 0.0 => {
                // Lying stretched along the ground: H = EA (d/L0 − 1), nothing hangs.
                (d * c.stiffness / l0 - c.stiffness, zero)
            }
            _ => {
                // One Newton step in T at the root: exact first derivatives of
                // (H, V)(d, h, L0).
                let (hs_t, vs_t) = (T::from(hs), T::from(vs));
                let (e, r) = if regime == Regime::Free {
                    let r = c.residual(hs_t, vs_t, d, h, l0);
                    (c.eval(hs, vs, d.re(), h.re()), r)
                } else {
                    let r = c.residual_grounded(hs_t, vs_t, d, h, l0);
                    (c.eval_grounded(hs, vs, d.re(), h.re()), r)
                };
                let det = e.j[0][0] * e.j[1][1] - e.j[0][1] * e.j[1][0];
                let hz = hs_t - (r[0] * e.j[1][1] - r[1] * e.j[0][1]) / det;
                let v = vs_t - (r[1] * e.j[0][0] - r[0] * e.j[1][0]) / det;
                (hz, v)
            }
        };
        // At the winch: the whole tension of a free cable; H where it lies on the ground
        // (frictionless); nothing when the grounded part is slack.
        let winch = match regime {
            Regime::Free => {
                let vw = v - l0 * c.lambda;
                (hz * hz + vw * vw).sqrt()
            }
            Regime::Grounded => hz,
            Regime::Slack => zero,
        };
        let load = TetherLoad {
            force: [-(pos[0] / d) * hz, -(pos[1] / d) * hz, -v],
            tension: (hz * hz + v * v).sqrt(),
            horizontal: hz,
            length,
        };
        Ok((load, winch))
    }

    /// Points `(r, z)` (m) of the static shape in the vertical plane through the winch and
    /// the drone at horizontal distance `d` and height `h`, at unstretched arc lengths `s`
    /// (m) from the winch; `None` if the solve fails.
    pub(crate) fn profile(&self, d: f64, h: f64, s: &[f64]) -> Option<Vec<[f64; 2]>> {
        let eps = 1e-6 * self.length;
        let (regime, hh, v) = self.solve((d * d + eps * eps).sqrt(), h)?;
        let (lam, l0, ea) = (self.lambda, self.length, self.stiffness);
        // The hanging part from a point of vertical tension v0 (N), at arc length σ (m).
        let hang = |v0: f64, sigma: f64| -> [f64; 2] {
            if hh <= 0.0 {
                return [0.0, sigma + lam * sigma * sigma / (2.0 * ea)];
            }
            let (a0, a1) = (v0 / hh, (v0 + lam * sigma) / hh);
            let q = |a: f64| (1.0 + a * a).sqrt();
            [
                hh * sigma / ea + hh / lam * (a1.asinh() - a0.asinh()),
                (v0 * sigma + 0.5 * lam * sigma * sigma) / ea + hh / lam * (q(a1) - q(a0)),
            ]
        };
        let on_ground = match regime {
            Regime::Free => 0.0,
            _ => l0 - v / lam,
        };
        let run = on_ground * (1.0 + hh / ea); // horizontal extent of the grounded part
        Some(
            s.iter()
                .map(|&si| match regime {
                    Regime::Free => hang(v - lam * l0, si),
                    _ if si <= on_ground => match regime {
                        // Slack on the ground: laid evenly from the winch to below the drone.
                        Regime::Slack => [si / on_ground.max(1e-300) * d, 0.0],
                        _ => [si * (1.0 + hh / ea), 0.0],
                    },
                    Regime::Slack => {
                        let p = hang(0.0, si - on_ground);
                        [d, p[1]]
                    }
                    _ => {
                        let p = hang(0.0, si - on_ground);
                        [run + p[0], p[1]]
                    }
                })
                .collect(),
        )
    }

    /// The cable's potential energy (J) with the drone at `pos` (E, m): its weight's,
    /// `∫ λ z ds₀`, and its strain's, `∫ T²/(2EA) ds₀`, over the unstretched length by
    /// Gauss–Legendre quadrature of the static shape (the touchdown point a node). The
    /// load is `−∂V/∂pos` and a drum's pull `−∂V/∂L0`; this integral checks both.
    pub fn potential_energy(&self, pos: [f64; 3]) -> Option<f64> {
        let eps = 1e-6 * self.length;
        let d = (pos[0] * pos[0] + pos[1] * pos[1] + eps * eps).sqrt();
        let h = if self.ground { pos[2].max(0.0) } else { pos[2] };
        let (regime, hh, v) = self.solve(d, h)?;
        let (lam, l0, ea) = (self.lambda, self.length, self.stiffness);
        let on_ground = match regime {
            Regime::Free => 0.0,
            _ => l0 - v / lam,
        };
        // Tension at unstretched arc length s from the winch.
        let tension = |s: f64| match regime {
            Regime::Free => hh.hypot(v - lam * l0 + lam * s),
            _ if s <= on_ground => hh,
            _ => hh.hypot(lam * (s - on_ground)),
        };
        const X: [f64; 5] = [
            -0.906_179_845_938_664,
            -0.538_469_310_105_683,
            0.0,
            0.538_469_310_105_683,
            0.906_179_845_938_664,
        ];
        const W: [f64; 5] = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let mut total = 0.0;
        for (a, b) in [(0.0, on_ground), (on_ground, l0)] {
            if b <= a {
                continue;
            }
            let pieces = 400;
            let w = (b - a) / pieces as f64;
            let s: Vec<f64> = (0..pieces)
                .flat_map(|k| X.map(|x| a + w * (k as f64 + 0.5 + 0.5 * x)))
                .collect();
            let shape = self.profile(d, h, &s)?;
            for (i, (si, p)) in s.iter().zip(&shape).enumerate() {
                let t = tension(*si);
                total += 0.5 * w * W[i % 5] * (lam * p[1] + t * t / (2.0 * ea));
            }
        }
        Some(total)
    }

    /// Unstretched length on the ground (m) for the drone at `pos` (0 when hanging free).
    pub fn grounded_length(&self, pos: [f64; 3]) -> f64 {
        let eps = 1e-6 * self.length;
        let d = (pos[0] * pos[0] + pos[1] * pos[1] + eps * eps).sqrt();
        match self.solve(d, pos[2]) {
            Some((Regime::Grounded, _, v)) | Some((Regime::Slack, _, v)) => {
                self.length - v / self.lambda
            }
            _ => 0.0,
        }
    }
}

/// Damped Newton in `(H, V)` on residuals `eval` from `start`: `H` kept positive,
/// `V ≤ v_max` (and `≥ 0` when bounded), each step halved until the residual falls; `None`
/// if it cannot reach `tol` (N·m-scale residual norm) in 80 steps.
fn newton(
    start: (f64, f64),
    eval: impl Fn(f64, f64) -> Eval,
    tol: f64,
    v_max: f64,
) -> Option<(f64, f64)> {
    let (mut hh, mut v) = start;
    let bound = |v: f64| {
        if v_max.is_finite() {
            v.clamp(0.0, v_max)
        } else {
            v
        }
    };
    for _ in 0..80 {
        let e = eval(hh, v);
        let norm = e.r[0].abs() + e.r[1].abs();
        if !norm.is_finite() {
            return None;
        }
        if norm < tol {
            return Some((hh, v));
        }
        let det = e.j[0][0] * e.j[1][1] - e.j[0][1] * e.j[1][0];
        let dh = (e.j[1][1] * e.r[0] - e.j[0][1] * e.r[1]) / det;
        let dv = (-e.j[1][0] * e.r[0] + e.j[0][0] * e.r[1]) / det;
        let mut step = 1.0;
        loop {
            let (nh, nv) = (hh - step * dh, bound(v - step * dv));
            if nh > 0.0 {
                let ne = eval(nh, nv);
                let nn = ne.r[0].abs() + ne.r[1].abs();
                if nn.is_finite() && (nn < norm || step < 1e-6) {
                    hh = nh;
                    v = nv;
                    break;
                }
            }
            step *= 0.5;
            if step < 1e-9 {
                return None;
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inextensible_limit_matches_the_catenary_of_given_length() {
        let lam = 0.15;
        for &(a, r0, d) in &[
            (40.0, -10.0, 30.0),
            (20.0, 5.0, 25.0),
            (200.0, -150.0, 10.0),
        ] {
            let z = |r: f64| a * (((r - r0) / a).cosh() - (r0 / a).cosh());
            let h = z(d);
            let length = a * (((d - r0) / a).sinh() - (-r0 / a).sinh());
            let c = FixedLength::new(lam, length, 1e12);
            let l = c.load([d, 0.0, h]).unwrap();
            assert!(
                (l.horizontal - lam * a).abs() < 1e-5 * lam * a,
                "{a}: {l:?}"
            );
            let v = lam * a * ((d - r0) / a).sinh();
            assert!((-l.force[2] - v).abs() < 1e-5 * v.max(1.0), "{a}: {l:?}");
        }
    }

    #[test]
    fn symmetric_span_between_equal_heights() {
        // Ends at the same height: L0 = 2a sinh(d/2a), H = λa, each end carries λL0/2.
        let (lam, a, d) = (0.2, 30.0, 40.0);
        let l0 = 2.0 * a * (d / (2.0 * a)).sinh();
        let l = FixedLength::new(lam, l0, 1e12).load([0.0, d, 0.0]).unwrap();
        assert!((l.horizontal - lam * a).abs() < 1e-6 * lam * a, "{l:?}");
        assert!(
            (-l.force[2] - lam * l0 / 2.0).abs() < 1e-6 * lam * l0,
            "{l:?}"
        );
    }

    #[test]
    fn taut_weightless_line_is_a_spring() {
        // λ → 0 (1e-7 N/m: the sag correction is below 1e-9): a spring of stiffness EA/L0.
        let c = FixedLength::new(1e-7, 100.0, 2e4);
        let (d, h) = (60.0, 80.3); // chord 100.24 m: stretched by 0.24 m
        let l = c.load([d, 0.0, h]).unwrap();
        let chord = (d * d + h * h).sqrt();
        let t = 2e4 * (chord - 100.0) / 100.0;
        assert!((l.tension - t).abs() < 1e-6 * t, "{l:?} vs {t}");
        assert!((l.horizontal - t * d / chord).abs() < 1e-6 * t);
    }

    #[test]
    fn smooth_over_the_winch() {
        let c = FixedLength::new(0.14, 120.0, 2e5);
        let above = c.load([0.0, 0.0, 100.0]).unwrap();
        let near = c.load([1e-3, 0.0, 100.0]).unwrap();
        assert!(above.force[0].abs() < 1e-12);
        assert!((near.force[2] - above.force[2]).abs() < 1e-6);
        assert!(near.force[0] < 0.0);
    }

    /// `−∂V/∂pos` is the load and `−∂V/∂L0 = T_w (1 + T_w/(2EA))` the drum's pull, by
    /// central differences of the quadrature of the shape (free, grounded and taut along
    /// the ground; slack on the ground pulls nothing).
    #[test]
    fn potential_energy_gradient_is_the_load_and_the_drum_pull() {
        for &(pos, l0, ground) in &[
            ([30.0, 10.0, 60.0], 80.0, false),
            ([70.0, 0.0, 30.0], 110.0, true),
            ([40.0, 0.0, 20.0], 70.0, true),
            ([5.0, 0.0, 20.0], 60.0, true),
        ] {
            let c = FixedLength::new(0.3, l0, 2e4).with_ground(ground);
            let (load, tw) = c.load_at_length(pos, l0).unwrap();
            let energy =
                |p: [f64; 3], l: f64| FixedLength { length: l, ..c }.potential_energy(p).unwrap();
            let dx = 1e-4;
            for k in 0..3 {
                let (mut a, mut b) = (pos, pos);
                a[k] += dx;
                b[k] -= dx;
                let grad = (energy(a, l0) - energy(b, l0)) / (2.0 * dx);
                assert!(
                    (grad + load.force[k]).abs() < 1e-5 * load.tension.max(1.0),
                    "{pos:?} {k}: dV = {grad}, force {:?}",
                    load.force
                );
            }
            let dl = (energy(pos, l0 + dx) - energy(pos, l0 - dx)) / (2.0 * dx);
            let pull = tw * (1.0 + tw / (2.0 * 2e4));
            assert!(
                (dl + pull).abs() < 1e-5 * load.tension.max(1.0),
                "{pos:?}: dV/dL0 = {dl}, pull {pull}"
            );
        }
    }

    /// Near the vertical, with the vertex just below the winch: the cold start's Newton in
    /// the catenary parameter overshot to a tiny `a` and gave NaN, so no regime solved
    /// (3 of 32 points of `examples/sweeps/winch_gains.toml` stopped there). Every length
    /// in a band around that point now solves, and the load is continuous across it.
    #[test]
    fn near_the_vertical_every_length_solves() {
        let lam = 2000.0 * 7.068583470577035e-6 * 9.81;
        let pos = [3.11115, 1.18482e-2, 72.52238];
        let mut last: Option<f64> = None;
        for i in 0..2000 {
            let l = 72.59 + i as f64 * 1e-4;
            let c = FixedLength::new(lam, l, 2e5).with_ground(true);
            let load = c.load(pos).unwrap_or_else(|e| panic!("L = {l}: {e}"));
            // Taut, the tension falls by EA/L ≈ 2,750 N/m: 0.28 N a step of 0.1 mm.
            if let Some(prev) = last {
                assert!(
                    (load.tension - prev).abs() < 0.4,
                    "L = {l}: {} after {prev}",
                    load.tension
                );
            }
            last = Some(load.tension);
        }
    }
}
