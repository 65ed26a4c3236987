//! Tether models behind one interface (docs/model.md §4): the load the cable puts on the drone,
//! with its tension, horizontal tension and paid-out length.
//!
//! The winch is at the origin of E; the drone at horizontal distance `d = √(x² + y²)` and
//! height `h = z`. Every model is generic over the scalar type; the catenary solves run
//! Newton in `f64` (warm-started from the previous call) and then one Newton step in the
//! dual numbers at the converged point, which carries exact first derivatives (implicit
//! function theorem) without differentiating through the iterations.

mod catenary;
mod constant_tension;
pub mod driven;
mod fixed_length;
pub mod ground_contact;
mod lumped_mass;
mod paper;
pub mod pay_out;
mod shape;
mod straight_line;

pub use constant_tension::ConstantTension;
pub use fixed_length::FixedLength;
pub use ground_contact::GroundFriction;
pub use lumped_mass::{LumpedMass, MIN_WEIGHT_STRAIN, SDIRK2_STEP_SCALE};
pub use paper::PaperCatenary;
pub use pay_out::PaidOut;
pub use straight_line::{SITL_DAMPING, SITL_SPRING, StraightLine};

use crate::winch::drum_pull;
use tetherlyap_numerics::Scalar;

/// What the tether does to the drone at one instant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TetherLoad<T> {
    /// Force on the drone in E (N).
    pub force: [T; 3],
    /// Tension magnitude at the drone (N).
    pub tension: T,
    /// Horizontal component of the tension (N).
    pub horizontal: T,
    /// Paid-out cable length (m): for an elastic cable the stretched arc length, from the
    /// winch (the part on the ground included).
    pub length: T,
}

impl<T: Scalar> TetherLoad<T> {
    /// No cable load: `length` (m) is the straight distance to the winch on the ground.
    pub fn slack(length: f64) -> Self {
        let z = T::from(0.0);
        Self {
            force: [z; 3],
            tension: z,
            horizontal: z,
            length: T::from(length),
        }
    }
}

/// A failed tether solve (reported by the simulator with the time and state).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TetherError {
    /// Newton did not converge.
    #[error("tether solve did not converge at d = {d} m, h = {h} m ({model})")]
    NoConvergence {
        /// Model name.
        model: &'static str,
        /// Horizontal distance (m).
        d: f64,
        /// Height (m).
        h: f64,
    },
    /// A winch was given a tether model whose length it cannot drive.
    #[error(
        "a winch cannot drive tether.model = \"{model}\" (only \"fixed-length\" and \"lumped-mass\")"
    )]
    NoWinch {
        /// Model name.
        model: &'static str,
    },
    /// The requested tension cannot hold the cable up to the drone.
    #[error(
        "a tension of {tension} N cannot hold {h} m of cable (weight {weight} N) up to the drone"
    )]
    TensionTooLow {
        /// Requested tension (N).
        tension: f64,
        /// Height (m).
        h: f64,
        /// Weight of a vertical cable of that height (N).
        weight: f64,
    },
}

/// The tether models.
#[derive(Debug, Clone)]
pub enum Tether {
    /// No tether.
    None,
    /// The paper's catenary, vertex at the winch (eq. 17–20).
    PaperCatenary(PaperCatenary),
    /// A winch holding a constant tension at the drone.
    ConstantTension(ConstantTension),
    /// A fixed paid-out length: the elastic catenary through both ends.
    FixedLength(FixedLength),
    /// A dynamic chain of point masses (adds states).
    LumpedMass(LumpedMass),
    /// ArduPilot SITL's straight line with its weight along it and a spring–damper.
    StraightLine(StraightLine),
}

impl Tether {
    /// The quasi-static load at drone position `pos` (E, m), or why the solve failed. For
    /// the lumped-mass tether this is its static equilibrium (no derivatives); its dynamics
    /// go through [`Tether::rhs`].
    #[inline]
    pub fn load<T: Scalar>(&self, pos: [T; 3]) -> Result<TetherLoad<T>, TetherError> {
        match self {
            Tether::None => Ok(TetherLoad::slack(0.0)),
            Tether::PaperCatenary(c) => Ok(c.load(pos)),
            Tether::ConstantTension(c) => c.load(pos),
            Tether::FixedLength(c) => c.load(pos),
            Tether::LumpedMass(c) => c.static_load(pos),
            Tether::StraightLine(c) => Ok(c.load(pos, [T::from(0.0); 3])),
        }
    }

    /// The load on the drone at `drone` (E, m) moving at `drone_vel` (E, m/s) with the
    /// tether's own states `states` (see [`Tether::states`]) in the wind `wind` (E, m/s),
    /// exactly as [`Tether::rhs`] sees it, without the state derivatives.
    pub fn load_in_state(
        &self,
        drone: [f64; 3],
        drone_vel: [f64; 3],
        states: &[f64],
        wind: [f64; 3],
    ) -> Result<TetherLoad<f64>, TetherError> {
        match self {
            Tether::LumpedMass(c) => Ok(c.drone_load(drone, drone_vel, states, wind)),
            Tether::StraightLine(c) => Ok(c.load(drone, drone_vel)),
            other => other.load(drone),
        }
    }

    /// The load on the drone and the derivatives `dstates` of the tether's own states
    /// (none for a quasi-static model) from the drone's position `drone` (E, m), velocity
    /// `drone_vel` (E, m/s), the tether's states and the wind (E, m/s).
    #[inline]
    pub fn rhs<T: Scalar>(
        &self,
        drone: [T; 3],
        drone_vel: [T; 3],
        states: &[T],
        wind: [f64; 3],
        dstates: &mut [T],
    ) -> Result<TetherLoad<T>, TetherError> {
        match self {
            Tether::LumpedMass(c) => Ok(c.dynamics(drone, drone_vel, states, wind, dstates)),
            Tether::StraightLine(c) => Ok(c.load(drone, drone_vel)),
            other => other.load(drone),
        }
    }

    /// What the cable does with `length` (m, unstretched) paid out by a winch at the rate
    /// `rate` (m/s): the load on the drone at `drone` (E, m) moving at `drone_vel` (E,
    /// m/s), the tension at the winch and the cable's pull on the drum, with the
    /// derivatives of the tether's own states into `dstates` as [`Tether::rhs`]; exact
    /// derivatives through the length. The elastic catenary (`fixed-length`) and the
    /// lumped-mass cable have a length a winch can drive.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn paid_out<T: Scalar>(
        &self,
        drone: [T; 3],
        drone_vel: [T; 3],
        states: &[T],
        length: T,
        rate: T,
        wind: [f64; 3],
        dstates: &mut [T],
    ) -> Result<PaidOut<T>, TetherError> {
        match self {
            Tether::FixedLength(c) => {
                let (load, tw) = c.load_at_length(drone, length)?;
                Ok(PaidOut {
                    load,
                    winch_tension: tw,
                    pull: drum_pull(tw, c.stiffness),
                })
            }
            Tether::LumpedMass(c) => {
                Ok(c.paid_out(drone, drone_vel, states, length, rate, wind, dstates))
            }
            other => Err(TetherError::NoWinch {
                model: other.name(),
            }),
        }
    }

    /// The cable's axial stiffness `EA` (N), if it is elastic.
    pub fn axial_stiffness(&self) -> Option<f64> {
        match self {
            Tether::FixedLength(c) => Some(c.stiffness),
            Tether::LumpedMass(c) => Some(c.stiffness),
            _ => None,
        }
    }

    /// The tether's initial states for the drone at `drone` (E, m): a lumped-mass cable's
    /// node positions then velocities (m, m/s) at its static equilibrium (slack on the
    /// ground when the drone is on it); empty for a quasi-static model.
    pub fn initial_states(&self, drone: [f64; 3]) -> Vec<f64> {
        match self {
            Tether::LumpedMass(c) => c.initial_nodes(drone),
            _ => Vec::new(),
        }
    }

    /// The quasi-static model that stands for this one in a static computation (trim):
    /// the lumped-mass tether by the elastic catenary its equilibrium converges to.
    pub fn static_equivalent(&self) -> Tether {
        match self {
            Tether::LumpedMass(c) => Tether::FixedLength(
                FixedLength::new(c.lambda, c.length, c.stiffness).with_ground(c.ground),
            ),
            other => other.clone(),
        }
    }

    /// The largest drone height (m) the cable can be held up to: a winch's tension `T`
    /// holds `(1 − 10⁻⁹) T/λ` of cable; unbounded for the other models.
    pub fn max_height(&self) -> f64 {
        match self {
            Tether::ConstantTension(c) => (1.0 - 1e-9) * c.tension / c.lambda,
            _ => f64::INFINITY,
        }
    }

    /// The unstretched paid-out length `L0` (m) of a cable of fixed length.
    pub fn unstretched_length(&self) -> Option<f64> {
        match self {
            Tether::FixedLength(c) => Some(c.length),
            Tether::LumpedMass(c) => Some(c.length),
            Tether::StraightLine(c) => Some(c.length),
            _ => None,
        }
    }

    /// States the tether adds to the model.
    pub fn states(&self) -> usize {
        match self {
            Tether::LumpedMass(c) => c.states(),
            _ => 0,
        }
    }

    /// Short name (as in scenario files).
    pub fn name(&self) -> &'static str {
        match self {
            Tether::None => "none",
            Tether::PaperCatenary(_) => "paper-catenary",
            Tether::ConstantTension(_) => "constant-tension",
            Tether::FixedLength(_) => "fixed-length",
            Tether::LumpedMass(_) => "lumped-mass",
            Tether::StraightLine(_) => "straight-line",
        }
    }
}

/// `(d, h, e_x, e_y)` helpers: the horizontal distance in the scalar type.
#[inline]
pub(crate) fn horizontal<T: Scalar>(pos: [T; 3]) -> T {
    (pos[0] * pos[0] + pos[1] * pos[1]).sqrt()
}
