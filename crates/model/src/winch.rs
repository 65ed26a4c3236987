//! The winch (docs/model.md §4.5): a motorised drum of radius `r` and inertia `J` that pays
//! the cable out and reels it in under a tension controller, so that the paid-out length
//! `L` is a state instead of a constant.
//!
//! States, after the tether's: `[L, L̇, I]` (m, m/s, N·s), and `y_f` (N) with a derivative
//! term. With the drum's rate `ω = L̇/r` (rad/s, positive paying out):
//! ```text
//! J ω̇ = r P − τ_m − c ω − τ_c tanh(ω/ω_c)          L̈ = r ω̇
//! e = T_set(t) − y        İ = e (held while the torque saturates further)
//! F = [T_set] + k_p e + k_i I − k_d ẏ_f         ẏ_f = (y − y_f)/τ_d
//! τ_m = sat(r F)
//! ```
//! with `y` the measured tension (at the winch or at the drone), `P` the cable's pull on
//! the drum, the generalised force on `L` that makes the energy balance exact (the elastic
//! catenary's `T_w (1 + T_w/(2EA))`, `−∂V/∂L` with `T_w` the tension at the winch; the
//! lumped-mass chain's in [`crate::tether::pay_out`]), `τ_m` the motor's
//! torque (positive reeling in), and the feed-forward `[T_set]` optional. The motor is a
//! DC machine: `|τ_m| ≤ τ_max`, and while it drives the drum (torque and motion the same
//! way) `|τ_m| ≤ τ_max (1 − |ω|/ω_max)`, so it cannot drive faster than `ω_max`; braking
//! against the cable it has its whole torque. Coulomb friction is regularised by `tanh`
//! over `ω_c`. Reeling in to `L_min` (the cable's end at the drum) or paying out to
//! `L_max` (an empty drum) is an error with the time and state, never a clamp.

use tetherlyap_numerics::Scalar;

/// Where the controller's tension is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TensionSensor {
    /// A load cell at the winch (the tension where the cable leaves the drum).
    Winch,
    /// A load cell at the drone's attachment point.
    Drone,
}

/// A motorised drum under a tension controller.
#[derive(Debug, Clone, PartialEq)]
pub struct Winch {
    /// Drum radius `r` (m).
    pub radius: f64,
    /// Inertia of the drum, the wound cable and the motor at the drum `J` (kg·m²).
    pub inertia: f64,
    /// Motor torque limit `τ_max` (N·m).
    pub torque_max: f64,
    /// No-load speed of the motor at the drum `ω_max` (rad/s).
    pub speed_max: f64,
    /// Viscous friction `c` (N·m·s/rad).
    pub viscous: f64,
    /// Coulomb friction `τ_c` (N·m).
    pub coulomb: f64,
    /// Regularisation speed of the Coulomb friction `ω_c` (rad/s).
    pub coulomb_speed: f64,
    /// Shortest paid-out length: the cable's end at the drum (m).
    pub length_min: f64,
    /// Longest paid-out length: the drum is empty (m).
    pub length_max: f64,
    /// Proportional gain `k_p` (N per N).
    pub kp: f64,
    /// Integral gain `k_i` (1/s).
    pub ki: f64,
    /// Derivative gain `k_d` (s); 0: no derivative term and no filter state.
    pub kd: f64,
    /// Time constant of the derivative's filter `τ_d` (s).
    pub derivative_filter: f64,
    /// Whether the setpoint is fed forward (`F = T_set + …`).
    pub feedforward: bool,
    /// The tension setpoint: `(t, T)` (s, N), linear between points and constant beyond.
    pub setpoint: Vec<(f64, f64)>,
    /// Where the tension is measured.
    pub sensor: TensionSensor,
    /// A locked drum (brake on): `L` stays at its initial value.
    pub locked: bool,
}

/// A winch stopped by its travel limits (reported with the time and state).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum WinchError {
    /// Reeled in to the cable's end.
    #[error(
        "the winch reeled the cable in to its end: L = {length} m ≤ winch.length_min = {limit} m"
    )]
    CableEnd {
        /// Paid-out length (m).
        length: f64,
        /// The limit (m).
        limit: f64,
    },
    /// Paid out the whole drum.
    #[error("the winch's drum is empty: L = {length} m ≥ winch.length_max = {limit} m")]
    DrumEmpty {
        /// Paid-out length (m).
        length: f64,
        /// The limit (m).
        limit: f64,
    },
}

/// The winch's reported quantities at one instant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WinchState {
    /// Paid-out unstretched length `L` (m).
    pub length: f64,
    /// Pay-out rate `L̇` (m/s, positive paying out).
    pub rate: f64,
    /// Measured tension `y` (N).
    pub measured: f64,
    /// Setpoint `T_set` (N).
    pub setpoint: f64,
    /// Motor torque `τ_m` (N·m, positive reeling in).
    pub torque: f64,
    /// Friction torque `c ω + τ_c tanh(ω/ω_c)` (N·m, opposing the drum's motion).
    pub friction: f64,
    /// Cable's pull on the drum `P` (N).
    pub pull: f64,
}

/// The winch's terms at one instant, in the scalar type.
#[derive(Debug, Clone, Copy)]
pub struct WinchTerms<T> {
    /// Motor torque (N·m, positive reeling in).
    pub torque: T,
    /// Friction torque (N·m, opposing the drum's motion).
    pub friction: T,
}

impl Winch {
    /// States the winch adds: `L, L̇, I`, and the derivative's filter with `k_d > 0`.
    pub fn states(&self) -> usize {
        if self.kd > 0.0 { 4 } else { 3 }
    }

    /// Names of its states, in order.
    pub fn state_names(&self) -> &'static [&'static str] {
        &[
            "winch_length",
            "winch_rate",
            "winch_integral",
            "winch_filter",
        ][..self.states()]
    }

    /// The setpoint (N) at `t` (s).
    pub fn setpoint_at(&self, t: f64) -> f64 {
        let p = &self.setpoint;
        match p.iter().position(|&(ti, _)| ti > t) {
            None => p.last().map_or(0.0, |q| q.1),
            Some(0) => p[0].1,
            Some(k) => {
                let ((t0, y0), (t1, y1)) = (p[k - 1], p[k]);
                y0 + (y1 - y0) * (t - t0) / (t1 - t0)
            }
        }
    }

    /// The initial states at `t = 0` with `length` (m) paid out at rest, the tension
    /// `measured` (N) and the cable's pull on the drum `pull` (N): the loop starts in
    /// balance (bumpless), its integral (with `k_i > 0`) holding the motor's force at the
    /// pull; the filter at the measurement (no derivative kick).
    pub fn initial_states(&self, length: f64, measured: f64, pull: f64) -> Vec<f64> {
        let target = self.setpoint_at(0.0);
        let ff = if self.feedforward { target } else { 0.0 };
        let integral = if self.ki > 0.0 {
            (pull - ff - self.kp * (target - measured)) / self.ki
        } else {
            0.0
        };
        let mut x = vec![length, 0.0, integral];
        if self.kd > 0.0 {
            x.push(measured);
        }
        x
    }

    /// Whether `length` (m) lies within the travel, else the limit it crossed.
    pub fn check_length(&self, length: f64) -> Result<(), WinchError> {
        if length <= self.length_min {
            Err(WinchError::CableEnd {
                length,
                limit: self.length_min,
            })
        } else if length >= self.length_max {
            Err(WinchError::DrumEmpty {
                length,
                limit: self.length_max,
            })
        } else {
            Ok(())
        }
    }

    /// The motor's torque and the friction at `t` (s) for the winch states `s`, the
    /// measured tension `measured` (N); the integral's and filter's rates go to `ds[2..]`.
    /// A locked drum's motor and friction do nothing, and its loop's states stand still.
    fn terms<T: Scalar>(&self, t: f64, s: &[T], measured: T, ds: &mut [T]) -> WinchTerms<T> {
        if self.locked {
            let zero = T::from(0.0);
            ds[2..self.states()].fill(zero);
            return WinchTerms {
                torque: zero,
                friction: zero,
            };
        }
        let r = self.radius;
        let omega = s[1] / r;
        let target = self.setpoint_at(t);
        let e = -measured + target;
        let mut force = e * self.kp + s[2] * self.ki;
        if self.feedforward {
            force += T::from(target);
        }
        if self.kd > 0.0 {
            let rate = (measured - s[3]) / self.derivative_filter;
            force -= rate * self.kd;
            ds[3] = rate;
        }
        let wanted = force * r;
        // The DC motor's envelope: its whole torque braking, less while driving.
        let driving = wanted.re() * -omega.re() > 0.0;
        let limit = if driving {
            (-(omega.abs() / self.speed_max) + 1.0).max(T::from(0.0)) * self.torque_max
        } else {
            T::from(self.torque_max)
        };
        let torque = if wanted.re() > limit.re() {
            limit
        } else if wanted.re() < -limit.re() {
            -limit
        } else {
            wanted
        };
        // Conditional integration: hold the integral while it would push further into
        // saturation.
        let saturated = torque.re() != wanted.re();
        let winding = saturated && (e.re() * wanted.re() > 0.0);
        ds[2] = if winding { T::from(0.0) } else { e };
        let friction = omega * self.viscous + (omega / self.coulomb_speed).tanh() * self.coulomb;
        WinchTerms { torque, friction }
    }

    /// The winch's state rates `ds` at `t` (s) from its states `s`, the measured tension
    /// `measured` (N) and the cable's pull on the drum `pull` (N); an error at a travel
    /// limit.
    pub fn rhs<T: Scalar>(
        &self,
        t: f64,
        s: &[T],
        measured: T,
        pull: T,
        ds: &mut [T],
    ) -> Result<WinchTerms<T>, WinchError> {
        self.check_length(s[0].re())?;
        let w = self.terms(t, s, measured, ds);
        if self.locked {
            ds[0] = T::from(0.0);
            ds[1] = T::from(0.0);
        } else {
            let r = self.radius;
            ds[0] = s[1];
            ds[1] = (pull * r - w.torque - w.friction) * (r / self.inertia);
        }
        Ok(w)
    }

    /// The reported quantities at `t` (s) for the winch states `s` (f64), the measured
    /// tension and the pull (N).
    pub fn report(&self, t: f64, s: &[f64], measured: f64, pull: f64) -> WinchState {
        // The rates are not reported: a scratch array of the largest state count.
        let w = self.terms(t, s, measured, &mut [0.0; 4]);
        WinchState {
            length: s[0],
            rate: s[1],
            measured,
            setpoint: self.setpoint_at(t),
            torque: w.torque,
            friction: w.friction,
            pull,
        }
    }
}

/// The cable's pull on the drum (N) from the tension at the winch `tw` (N) and the
/// cable's axial stiffness `ea` (N): `T_w (1 + T_w/(2EA))`.
pub fn drum_pull<T: Scalar>(tw: T, ea: f64) -> T {
    tw * (tw / (2.0 * ea) + 1.0)
}
