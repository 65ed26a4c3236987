//! Wind as an explicit function of time (so the dynamics stay a deterministic flow).

use super::Dryden;

/// A discrete 1-cosine gust: `A/2 (1 − cos(2π (t − t0)/T))` for `t0 ≤ t ≤ t0 + T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gust {
    /// Start time `t0` (s).
    pub start: f64,
    /// Duration `T` (s).
    pub duration: f64,
    /// Peak velocity per E axis `A` (m/s).
    pub amplitude: [f64; 3],
}

impl Gust {
    /// Gust velocity at time `t` (m/s, E).
    pub fn velocity(&self, t: f64) -> [f64; 3] {
        let s = t - self.start;
        if s < 0.0 || s > self.duration || self.duration <= 0.0 {
            return [0.0; 3];
        }
        let f = 0.5 * (1.0 - (2.0 * std::f64::consts::PI * s / self.duration).cos());
        self.amplitude.map(|a| a * f)
    }
}

/// The wind field seen by the vehicle (uniform in space).
#[derive(Debug, Clone, Default)]
pub struct Wind {
    /// Steady wind `V_s` in E (m/s).
    pub steady: [f64; 3],
    /// Gain per E axis `k` (eq. 31; default 1).
    pub k: [f64; 3],
    /// Optional discrete gust.
    pub gust: Option<Gust>,
    /// Optional Dryden turbulence.
    pub turbulence: Option<Dryden>,
}

impl Wind {
    /// Calm air.
    pub fn calm() -> Self {
        Self {
            k: [1.0; 3],
            ..Default::default()
        }
    }

    /// `W(t) = diag(k) (V_s + gust(t) + turbulence(t))` in E (m/s).
    pub fn velocity(&self, t: f64) -> [f64; 3] {
        let mut v = self.steady;
        if let Some(g) = &self.gust {
            let gv = g.velocity(t);
            (0..3).for_each(|i| v[i] += gv[i]);
        }
        if let Some(d) = &self.turbulence {
            let dv = d.velocity(t);
            (0..3).for_each(|i| v[i] += dv[i]);
        }
        [v[0] * self.k[0], v[1] * self.k[1], v[2] * self.k[2]]
    }

    /// Whether the air is calm (no wind at any time).
    pub fn is_calm(&self) -> bool {
        self.steady == [0.0; 3] && self.gust.is_none() && self.turbulence.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_minus_cosine_gust() {
        let g = Gust {
            start: 10.0,
            duration: 4.0,
            amplitude: [6.0, 0.0, -2.0],
        };
        assert_eq!(g.velocity(9.9), [0.0; 3]);
        assert_eq!(g.velocity(12.0), [6.0, 0.0, -2.0]);
        assert!((g.velocity(11.0)[0] - 3.0).abs() < 1e-12);
        assert_eq!(g.velocity(14.1), [0.0; 3]);
        let w = Wind {
            steady: [1.0, 2.0, 0.0],
            k: [0.5, 1.0, 1.0],
            gust: Some(g),
            turbulence: None,
        };
        assert_eq!(w.velocity(12.0), [3.5, 2.0, -2.0]);
    }
}
