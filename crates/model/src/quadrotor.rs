//! The tethered quadrotor as a flow (docs/model.md §1–5): Newton–Euler in the body frame,
//! written once, generic over the scalar type.
//!
//! State `[x y z φ θ ψ u v w p q r]` (+ `[Ω1 Ω2 Ω3 Ω4]` in rad/s with motor lag, + the
//! node positions and velocities in E of a lumped-mass tether):
//! ```text
//! d[x,y,z]/dt = R1 [u,v,w]                    d[φ,θ,ψ]/dt = R2 [p,q,r]
//! m dv/dt = −m ω×v + [0,0,U1] + R1ᵀ(F_g + F_tether) + F_aero
//! I dω/dt = −ω×(Iω) + [U2,U3,U4] − D_rot ω
//! ```
//! with `F_aero = −D_lin v_rel − D_quad |v_rel| v_rel` per body axis, `v_rel = v − R1ᵀ W(t)`.
//! A winch's states (paid-out length, its rate, the tension loop's) follow the tether's;
//! with a flight controller its integrator states come last.

use crate::air::Wind;
use crate::controller::{CascadePid, Plant, SensorNoise};
use crate::frames::{body_to_earth, cross, euler_rates, mul, mul_transpose};
use crate::rotors::{RPM_TO_RAD_S, RotorSet};
use crate::schedule::RotorSchedule;
use crate::tether::{PaidOut, Tether, TetherError, TetherLoad};
use crate::vehicle::{Environment, Vehicle};
use crate::winch::{TensionSensor, Winch, WinchState};
use tetherlyap_numerics::{Flow, RhsError, Scalar};

/// Names of the 12 rigid-body states, in order.
pub const STATE_NAMES: [&str; 12] = [
    "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
];

/// The six channels of the paper's per-channel exponents: position and Euler angles, by
/// their state names (`x y z phi theta psi`).
pub const CHANNEL_NAMES: [&str; 6] = [
    STATE_NAMES[0],
    STATE_NAMES[1],
    STATE_NAMES[2],
    STATE_NAMES[3],
    STATE_NAMES[4],
    STATE_NAMES[5],
];

/// The channels' symbols for plots and tables (`x y z φ θ ψ`).
pub const CHANNEL_SYMBOLS: [&str; 6] = ["x", "y", "z", "φ", "θ", "ψ"];

/// The whole model: vehicle, environment, tether, wind and rotor commands.
#[derive(Debug, Clone)]
pub struct Quadrotor {
    /// Vehicle parameters.
    pub vehicle: Vehicle,
    /// Environment.
    pub env: Environment,
    /// Rotor constants derived from the vehicle and the air.
    pub rotors: RotorSet,
    /// Tether model.
    pub tether: Tether,
    /// Wind.
    pub wind: Wind,
    /// Open-loop rotor commands (used when there is no controller).
    pub schedule: RotorSchedule,
    /// The flight controller, if the loop is closed.
    pub controller: Option<CascadePid>,
    /// Noise on the measured position and attitude (seen by the controller and logged).
    pub sensors: Option<SensorNoise>,
    /// The winch paying the cable out (its length a state), if the drum is modelled.
    pub winch: Option<Winch>,
}

/// Quantities reported along a trajectory besides the state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Outputs {
    /// Actual rotor speeds (rpm).
    pub rpm: [f64; 4],
    /// Tether load at the drone.
    pub tether: TetherLoad<f64>,
    /// Wind in E (m/s).
    pub wind: [f64; 3],
    /// The winch, if it is modelled.
    pub winch: Option<WinchState>,
}

impl Quadrotor {
    /// Assembles a model; the rotor constants follow from the vehicle and the air.
    pub fn new(
        vehicle: Vehicle,
        env: Environment,
        tether: Tether,
        wind: Wind,
        schedule: RotorSchedule,
    ) -> Self {
        let rotors = RotorSet::from_coefficients(
            vehicle.rotor_radius,
            env.air_density,
            vehicle.thrust_coefficient,
            vehicle.moment_coefficient,
            vehicle.arm_length,
        );
        Self {
            vehicle,
            env,
            rotors,
            tether,
            wind,
            schedule,
            controller: None,
            sensors: None,
            winch: None,
        }
    }

    /// Whether the rotor speeds are states (first-order motor lag).
    pub fn has_motor_lag(&self) -> bool {
        self.vehicle.motor_time_constant > 0.0
    }

    /// Index of the first tether state (after the rigid body and the motors).
    pub fn tether_offset(&self) -> usize {
        if self.has_motor_lag() { 16 } else { 12 }
    }

    /// Index of the first winch state (after the tether's).
    pub fn winch_offset(&self) -> usize {
        self.tether_offset() + self.tether.states()
    }

    /// Number of winch states.
    pub fn winch_states(&self) -> usize {
        self.winch.as_ref().map_or(0, Winch::states)
    }

    /// Index of the first controller state (after the tether's and the winch's).
    pub fn controller_offset(&self) -> usize {
        self.winch_offset() + self.winch_states()
    }

    /// Number of controller states.
    pub fn controller_states(&self) -> usize {
        self.controller.as_ref().map_or(0, CascadePid::states)
    }

    /// The full initial state from the rigid body's 12 values `[x y z φ θ ψ u v w p q r]`
    /// (m, rad, m/s, rad/s). The layout: the rigid body; the four rotor speeds (rad/s)
    /// with motor lag, starting at their first command; a lumped-mass cable's node
    /// positions then velocities (m, m/s; at its static equilibrium, slack on the ground
    /// when the drone is on it); the controller's integrals, starting at zero.
    pub fn initial_state(&self, body: &[f64; 12]) -> Vec<f64> {
        let mut x0 = body.to_vec();
        if self.has_motor_lag() {
            x0.extend([0.0; 4]);
        }
        x0.extend(self.tether.initial_states([x0[0], x0[1], x0[2]]));
        if let Some(w) = &self.winch {
            let length = self.tether.unstretched_length().unwrap_or(0.0);
            let (measured, pull) = self
                .paid_out_at(0.0, &x0, length, 0.0)
                .map_or((0.0, 0.0), |p| self.winch_forces(w, &p));
            x0.extend(w.initial_states(length, measured, pull));
        }
        x0.extend(std::iter::repeat_n(0.0, self.controller_states()));
        if self.has_motor_lag() {
            let w = self.command(0.0, &x0);
            x0[12..16].copy_from_slice(&w);
        }
        debug_assert_eq!(self.dim(), x0.len());
        x0
    }

    /// The measured `[x y z φ θ ψ]` (m, rad): the state plus the sensor noise at `t`.
    pub fn measured<T: Scalar>(&self, t: f64, x: &[T]) -> [T; 6] {
        let n = self.sensors.as_ref().map_or([0.0; 6], |s| s.at(t));
        std::array::from_fn(|k| x[k] + n[k])
    }

    /// Commanded rotor speeds at `(t, x)` after the speed limits (rad/s), from the
    /// controller or the open-loop schedule; the controller's state rates go to `dc`.
    fn drive<T: Scalar>(&self, t: f64, x: &[T], dc: &mut [T]) -> [T; 4] {
        let veh = &self.vehicle;
        match &self.controller {
            None => {
                let (lo, hi) = (veh.rpm_min, veh.rpm_max);
                self.schedule
                    .at(t)
                    .map(|r| T::from(r.clamp(lo, hi) * RPM_TO_RAD_S))
            }
            Some(c) => {
                let off = self.controller_offset();
                c.command(
                    t,
                    self.measured(t, x),
                    x,
                    &x[off..off + c.states()],
                    dc,
                    Plant {
                        vehicle: veh,
                        rotors: &self.rotors,
                        gravity: self.env.gravity,
                    },
                )
            }
        }
    }

    /// Commanded rotor speeds at `(t, x)` after the speed limits (rad/s).
    pub fn command(&self, t: f64, x: &[f64]) -> [f64; 4] {
        self.drive(t, x, &mut [0.0; 6])
    }

    /// Rotor speeds in the state, or the command (rad/s).
    fn speeds<T: Scalar>(&self, t: f64, x: &[T]) -> [T; 4] {
        if self.has_motor_lag() {
            [x[12], x[13], x[14], x[15]]
        } else {
            self.drive(t, x, &mut [T::from(0.0); 6])
        }
    }

    /// The tether's load on the drone at `(t, x)`, exactly as the dynamics see it, or
    /// why the tether cannot be solved there.
    pub fn tether_load(&self, t: f64, x: &[f64]) -> Result<TetherLoad<f64>, TetherError> {
        if self.winch.is_some() {
            return self.winch_load(t, x).map(|p| p.load);
        }
        let (pos, vel, nodes) = self.cable_ends(x);
        self.tether
            .load_in_state(pos, vel, nodes, self.wind.velocity(t))
    }

    /// The drone's position and velocity (E; m, m/s) and the tether's states in `x` (f64).
    fn cable_ends<'x>(&self, x: &'x [f64]) -> ([f64; 3], [f64; 3], &'x [f64]) {
        let r1 = body_to_earth(x[3], x[4], x[5]);
        let vel = mul(&r1, [x[6], x[7], x[8]]);
        let (off, n) = (self.tether_offset(), self.tether.states());
        ([x[0], x[1], x[2]], vel, &x[off..off + n])
    }

    /// With a winch: what the cable does at `(t, x)` with the paid-out length and its
    /// rate in the state (f64; the tether's state derivatives are computed and dropped).
    fn winch_load(&self, t: f64, x: &[f64]) -> Result<PaidOut<f64>, TetherError> {
        let wo = self.winch_offset();
        self.paid_out_at(t, x, x[wo], x[wo + 1])
    }

    /// What the cable does at `(t, x)` (the state up to the tether's, at least) with
    /// `length` (m) paid out at `rate` (m/s).
    fn paid_out_at(
        &self,
        t: f64,
        x: &[f64],
        length: f64,
        rate: f64,
    ) -> Result<PaidOut<f64>, TetherError> {
        let (pos, vel, nodes) = self.cable_ends(x);
        // Reporting, not the inner loop: a scratch for the node derivatives.
        let mut scratch = vec![0.0; nodes.len()];
        self.tether.paid_out(
            pos,
            vel,
            nodes,
            length,
            rate,
            self.wind.velocity(t),
            &mut scratch,
        )
    }

    /// The winch's measured tension and the cable's pull on the drum (N).
    fn winch_forces<T: Scalar>(&self, w: &Winch, p: &PaidOut<T>) -> (T, T) {
        let measured = match w.sensor {
            TensionSensor::Winch => p.winch_tension,
            TensionSensor::Drone => p.load.tension,
        };
        (measured, p.pull)
    }

    /// The winch's reported quantities at `(t, x)` (`None` without a winch), or why the
    /// tether cannot be solved there.
    pub fn winch_state(&self, t: f64, x: &[f64]) -> Result<Option<WinchState>, TetherError> {
        let Some(w) = &self.winch else {
            return Ok(None);
        };
        let p = self.winch_load(t, x)?;
        let (measured, pull) = self.winch_forces(w, &p);
        let off = self.winch_offset();
        Ok(Some(w.report(t, &x[off..off + w.states()], measured, pull)))
    }

    /// Reported quantities at `(t, x)`, or why the tether cannot be solved there.
    pub fn outputs(&self, t: f64, x: &[f64]) -> Result<Outputs, TetherError> {
        Ok(Outputs {
            rpm: self.speeds(t, x).map(|w| w / RPM_TO_RAD_S),
            tether: self.tether_load(t, x)?,
            wind: self.wind.velocity(t),
            winch: self.winch_state(t, x)?,
        })
    }

    /// Net vertical force in E (N) on the vehicle at rest at `(t, x)`: positive means the
    /// thrust lifts it off the ground (or why the tether cannot be solved there).
    pub fn lift_margin(&self, t: f64, x: &[f64]) -> Result<f64, TetherError> {
        let r1 = body_to_earth(x[3], x[4], x[5]);
        let u = self.rotors.mix(self.speeds(t, x));
        let load = self.tether_load(t, x)?;
        Ok(r1[2][2] * u[0] - self.vehicle.mass * self.env.gravity + load.force[2])
    }
}

impl Flow for Quadrotor {
    fn dim(&self) -> usize {
        self.controller_offset() + self.controller_states()
    }

    #[inline]
    fn rhs<T: Scalar>(&self, t: f64, s: &[T], ds: &mut [T]) -> Result<(), RhsError> {
        let veh = &self.vehicle;
        let (phi, theta, psi) = (s[3], s[4], s[5]);
        let v = [s[6], s[7], s[8]];
        let w = [s[9], s[10], s[11]];
        let r1 = body_to_earth(phi, theta, psi);
        let dpos = mul(&r1, v);
        let deul = euler_rates(phi, theta, w);
        let mut dc = [T::from(0.0); 6];
        let cmd = self.drive(t, s, &mut dc);
        let omega = if self.has_motor_lag() {
            [s[12], s[13], s[14], s[15]]
        } else {
            cmd
        };
        let u = self.rotors.mix(omega);

        // Forces in E, brought into B; a dynamic tether integrates its own states too.
        let wind = self.wind.velocity(t);
        let pos = [s[0], s[1], s[2]];
        let (off, n) = (self.tether_offset(), self.tether.states());
        let load = match &self.winch {
            None => self
                .tether
                .rhs(pos, dpos, &s[off..off + n], wind, &mut ds[off..off + n])
                .map_err(RhsError::new)?,
            Some(w) => {
                let wo = self.winch_offset();
                let p = self
                    .tether
                    .paid_out(
                        pos,
                        dpos,
                        &s[off..off + n],
                        s[wo],
                        s[wo + 1],
                        wind,
                        &mut ds[off..off + n],
                    )
                    .map_err(RhsError::new)?;
                let (measured, pull) = self.winch_forces(w, &p);
                let k = w.states();
                w.rhs(t, &s[wo..wo + k], measured, pull, &mut ds[wo..wo + k])
                    .map_err(RhsError::new)?;
                p.load
            }
        };
        let m = veh.mass;
        let fe = [
            load.force[0],
            load.force[1],
            load.force[2] - m * self.env.gravity,
        ];
        let fb = mul_transpose(&r1, fe);
        let wb = mul_transpose(&r1, wind.map(T::from));
        let mut acc = [T::from(0.0); 3];
        let cv = cross(w, v);
        for k in 0..3 {
            let rel = v[k] - wb[k];
            let drag = rel * veh.drag_linear[k] + rel.abs() * rel * veh.drag_quadratic[k];
            acc[k] = (fb[k] - drag) / m - cv[k];
        }
        acc[2] += u[0] / m;

        // Euler's equations with rotational drag.
        let i = veh.inertia;
        let iw = [w[0] * i[0], w[1] * i[1], w[2] * i[2]];
        let gyro = cross(w, iw);
        let mut dw = [T::from(0.0); 3];
        for k in 0..3 {
            dw[k] = (u[k + 1] - gyro[k] - w[k] * veh.drag_rotational[k]) / i[k];
        }

        ds[..3].copy_from_slice(&dpos);
        ds[3..6].copy_from_slice(&deul);
        ds[6..9].copy_from_slice(&acc);
        ds[9..12].copy_from_slice(&dw);
        if self.has_motor_lag() {
            let tau = veh.motor_time_constant;
            for k in 0..4 {
                ds[12 + k] = (-omega[k] + cmd[k]) / tau;
            }
        }
        let (off, n) = (self.controller_offset(), self.controller_states());
        ds[off..off + n].copy_from_slice(&dc[..n]);
        Ok(())
    }

    /// Banded with a lumped-mass cable ([`crate::sparsity`]), dense otherwise.
    fn sparsity(&self) -> Option<tetherlyap_numerics::sparse::Sparsity> {
        crate::sparsity::of(self)
    }
}
