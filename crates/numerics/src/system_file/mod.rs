//! Systems by name or file: the built-ins (Lorenz, Rössler, Hénon, logistic) or a TOML file
//! of equations (docs/formats.md, "User-defined systems"), with parameter overrides, run settings
//! they suggest, and their spectrum. The command line's `lyap`, the sweeps over a system
//! and the Python bindings load systems here.

mod file;
pub mod indexed;
pub mod plan;

pub use file::{load_file, load_text};
pub use plan::{Method, PlanError, RunPlan, RunRequest, plan};

use crate::clv::{Clv, ClvConfig, ClvFailure, flow_clv, map_clv};
use crate::expr::{Backend, ExprSystem, SystemKind};
use crate::reference_systems::{Henon, Logistic, Lorenz, Lorenz96, Rossler};
use crate::{
    Failure, IntegratorConfig, MaxExponent, Observer, Spectrum, SpectrumConfig, flow_max_exponent,
    flow_spectrum, map_max_exponent, map_spectrum,
};

/// Why a system cannot be loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SystemLoadError {
    /// Neither a built-in name nor an existing file.
    #[error("`{spec}` is neither a built-in system ({}) nor an existing file", BUILTINS.join(", "))]
    Unknown {
        /// What was asked for.
        spec: String,
    },
    /// The file cannot be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The system's message.
        message: String,
    },
    /// The file is not a valid system: where (`FILE:LINE:COL` or `FILE`) and what.
    #[error("{at}: {message}")]
    Invalid {
        /// File, line and column, as far as known.
        at: String,
        /// What is wrong, with the key.
        message: String,
    },
    /// A parameter override names no parameter of the system.
    #[error("{system} has no parameter `{name}` (parameters: {known})")]
    UnknownParameter {
        /// The parameter asked for.
        name: String,
        /// The system (name or file).
        system: String,
        /// Its parameters.
        known: String,
    },
}

type Result<T> = std::result::Result<T, SystemLoadError>;

/// Run settings a system suggests when the command line gives none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Defaults {
    /// Transient (time units or iterations).
    pub transient: f64,
    /// Accumulation window (time units or iterations).
    pub time: f64,
    /// RK4 step (time units; unused for maps).
    pub dt: f64,
    /// Re-orthonormalisation interval (time units or iterations).
    pub tau: f64,
}

impl Defaults {
    /// For a flow: transient 100, window 1e4, dt 0.01, tau 0.1.
    pub const FLOW: Defaults = Defaults {
        transient: 100.0,
        time: 1e4,
        dt: 0.01,
        tau: 0.1,
    };
    /// For a map: transient 1000, window 1e6 iterations, tau 1.
    pub const MAP: Defaults = Defaults {
        transient: 1000.0,
        time: 1e6,
        dt: 1.0,
        tau: 1.0,
    };
}

/// The dynamics of a loaded system.
#[derive(Debug, Clone)]
pub enum Dynamics {
    /// Built-in Lorenz flow.
    Lorenz(Lorenz),
    /// Built-in Rössler flow.
    Rossler(Rossler),
    /// Built-in Lorenz-96 flow.
    Lorenz96(Lorenz96),
    /// Built-in Hénon map.
    Henon(Henon),
    /// Built-in logistic map.
    Logistic(Logistic),
    /// Equations from a file (flow or map).
    User(ExprSystem),
}

/// A system ready to run: dynamics, names, initial state and defaults.
#[derive(Debug, Clone)]
pub struct LoadedSystem {
    /// Name shown in output.
    pub name: String,
    /// Flow or map.
    pub kind: SystemKind,
    /// Variable names in state order.
    pub vars: Vec<String>,
    /// Initial state.
    pub x0: Vec<f64>,
    /// Suggested run settings.
    pub defaults: Defaults,
    /// The dynamics.
    pub dynamics: Dynamics,
}

/// Names of the built-in systems.
pub const BUILTINS: &[&str] = &["lorenz", "rossler", "lorenz96", "henon", "logistic"];

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// Loads a built-in by name, or else a TOML file, with parameters `sets` (name, value).
pub fn load(spec: &str, sets: &[(String, f64)]) -> Result<LoadedSystem> {
    let mut sys = match spec {
        "lorenz" => LoadedSystem {
            name: "lorenz".into(),
            kind: SystemKind::Flow,
            vars: names(&["x", "y", "z"]),
            x0: vec![1.0, 1.0, 1.0],
            defaults: Defaults::FLOW,
            dynamics: Dynamics::Lorenz(Lorenz::default()),
        },
        "rossler" => LoadedSystem {
            name: "rossler".into(),
            kind: SystemKind::Flow,
            vars: names(&["x", "y", "z"]),
            x0: vec![1.0, 1.0, 0.0],
            defaults: Defaults {
                transient: 1000.0,
                time: 1e5,
                dt: 0.01,
                tau: 1.0,
            },
            dynamics: Dynamics::Rossler(Rossler::default()),
        },
        "lorenz96" => {
            let l96 = Lorenz96::default();
            LoadedSystem {
                name: "lorenz96".into(),
                kind: SystemKind::Flow,
                vars: (0..l96.n).map(|i| format!("x{i}")).collect(),
                x0: lorenz96_x0(l96),
                defaults: Defaults {
                    transient: 100.0,
                    time: 1000.0,
                    dt: 0.01,
                    tau: 0.1,
                },
                dynamics: Dynamics::Lorenz96(l96),
            }
        }
        "henon" => LoadedSystem {
            name: "henon".into(),
            kind: SystemKind::Map,
            vars: names(&["x", "y"]),
            x0: vec![0.1, 0.1],
            defaults: Defaults::MAP,
            dynamics: Dynamics::Henon(Henon::default()),
        },
        "logistic" => LoadedSystem {
            name: "logistic".into(),
            kind: SystemKind::Map,
            vars: names(&["x"]),
            x0: vec![0.3],
            defaults: Defaults::MAP,
            dynamics: Dynamics::Logistic(Logistic::default()),
        },
        path => {
            if !std::path::Path::new(path).exists() {
                return Err(SystemLoadError::Unknown { spec: path.into() });
            }
            return load_file(std::path::Path::new(path), sets);
        }
    };
    for (name, value) in sets {
        set_builtin(&mut sys.dynamics, spec, name, *value)?;
    }
    if let Dynamics::Lorenz96(l96) = sys.dynamics {
        // N sets the dimension: the names and the initial state follow it.
        sys.vars = (0..l96.n).map(|i| format!("x{i}")).collect();
        sys.x0 = lorenz96_x0(l96);
    }
    Ok(sys)
}

/// Lorenz-96's initial state: `F` everywhere, `x_0` nudged by 0.01.
fn lorenz96_x0(l96: Lorenz96) -> Vec<f64> {
    let mut x = vec![l96.forcing; l96.n];
    x[0] += 0.01;
    x
}

fn set_builtin(d: &mut Dynamics, system: &str, name: &str, v: f64) -> Result<()> {
    let (slot, known): (Option<&mut f64>, &str) = match d {
        Dynamics::Lorenz(s) => (
            match name {
                "sigma" => Some(&mut s.sigma),
                "rho" => Some(&mut s.rho),
                "beta" => Some(&mut s.beta),
                _ => None,
            },
            "sigma, rho, beta",
        ),
        Dynamics::Rossler(s) => (
            match name {
                "a" => Some(&mut s.a),
                "b" => Some(&mut s.b),
                "c" => Some(&mut s.c),
                _ => None,
            },
            "a, b, c",
        ),
        Dynamics::Lorenz96(s) => (
            match name {
                "F" => Some(&mut s.forcing),
                "N" => {
                    if !(v.fract() == 0.0 && (4.0..=100_000.0).contains(&v)) {
                        return Err(SystemLoadError::Invalid {
                            at: format!("{system} parameter N"),
                            message: format!("N must be a whole number from 4 to 100000, got {v}"),
                        });
                    }
                    s.n = v as usize;
                    return Ok(());
                }
                _ => None,
            },
            "F, N",
        ),
        Dynamics::Henon(s) => (
            match name {
                "a" => Some(&mut s.a),
                "b" => Some(&mut s.b),
                _ => None,
            },
            "a, b",
        ),
        Dynamics::Logistic(s) => (
            match name {
                "r" => Some(&mut s.r),
                _ => None,
            },
            "r",
        ),
        Dynamics::User(_) => unreachable!("user systems take parameters at load time"),
    };
    match slot {
        Some(p) => {
            *p = v;
            Ok(())
        }
        None => Err(SystemLoadError::UnknownParameter {
            name: name.into(),
            system: system.into(),
            known: known.into(),
        }),
    }
}

impl LoadedSystem {
    /// The same system with its equations run by `backend` (a built-in is unchanged).
    pub fn with_backend(mut self, backend: Backend) -> Self {
        if let Dynamics::User(s) = self.dynamics {
            self.dynamics = Dynamics::User(s.with_backend(backend));
        }
        self
    }

    /// What runs a system's equations (`None` for a built-in, written in Rust).
    pub fn backend(&self) -> Option<Backend> {
        match &self.dynamics {
            Dynamics::User(s) => Some(s.backend()),
            _ => None,
        }
    }

    /// How the equations run, as output names it: `builtin` (Rust), `compiled` or
    /// `interpreted`, and why a system meant to be compiled is interpreted.
    pub fn equations(&self) -> (&'static str, Option<&str>) {
        match &self.dynamics {
            Dynamics::User(s) => (s.backend().as_str(), s.note()),
            _ => ("builtin", None),
        }
    }

    /// The Lyapunov spectrum from `x0` with settings `c` (`integ` for a flow; a map is
    /// iterated).
    pub fn spectrum(
        &self,
        c: &SpectrumConfig,
        integ: &IntegratorConfig,
        x0: &[f64],
        obs: &mut dyn Observer,
    ) -> std::result::Result<Spectrum, Failure> {
        match &self.dynamics {
            Dynamics::Lorenz(s) => flow_spectrum(s, 0.0, x0, c, integ, obs),
            Dynamics::Rossler(s) => flow_spectrum(s, 0.0, x0, c, integ, obs),
            Dynamics::Lorenz96(s) => flow_spectrum(s, 0.0, x0, c, integ, obs),
            Dynamics::Henon(s) => map_spectrum(s, 0, x0, c, obs),
            Dynamics::Logistic(s) => map_spectrum(s, 0, x0, c, obs),
            Dynamics::User(s) if self.kind == SystemKind::Flow => {
                flow_spectrum(s, 0.0, x0, c, integ, obs)
            }
            Dynamics::User(s) => map_spectrum(s, 0, x0, c, obs),
        }
    }

    /// The maximal exponent by the two-trajectory method (an independent check).
    pub fn max_exponent(
        &self,
        c: &SpectrumConfig,
        integ: &IntegratorConfig,
        x0: &[f64],
        obs: &mut dyn Observer,
    ) -> std::result::Result<MaxExponent, Failure> {
        match &self.dynamics {
            Dynamics::Lorenz(s) => flow_max_exponent(s, 0.0, x0, c, integ, obs),
            Dynamics::Rossler(s) => flow_max_exponent(s, 0.0, x0, c, integ, obs),
            Dynamics::Lorenz96(s) => flow_max_exponent(s, 0.0, x0, c, integ, obs),
            Dynamics::Henon(s) => map_max_exponent(s, 0, x0, c, obs),
            Dynamics::Logistic(s) => map_max_exponent(s, 0, x0, c, obs),
            Dynamics::User(s) if self.kind == SystemKind::Flow => {
                flow_max_exponent(s, 0.0, x0, c, integ, obs)
            }
            Dynamics::User(s) => map_max_exponent(s, 0, x0, c, obs),
        }
    }

    /// Covariant Lyapunov vectors from `x0` with settings `c` (`integ` for a flow).
    pub fn clv(
        &self,
        c: &ClvConfig,
        integ: &IntegratorConfig,
        x0: &[f64],
        obs: &mut dyn Observer,
    ) -> std::result::Result<Clv, ClvFailure> {
        match &self.dynamics {
            Dynamics::Lorenz(s) => flow_clv(s, 0.0, x0, c, integ, obs),
            Dynamics::Rossler(s) => flow_clv(s, 0.0, x0, c, integ, obs),
            Dynamics::Lorenz96(s) => flow_clv(s, 0.0, x0, c, integ, obs),
            Dynamics::Henon(s) => map_clv(s, 0, x0, c, obs),
            Dynamics::Logistic(s) => map_clv(s, 0, x0, c, obs),
            Dynamics::User(s) if self.kind == SystemKind::Flow => {
                flow_clv(s, 0.0, x0, c, integ, obs)
            }
            Dynamics::User(s) => map_clv(s, 0, x0, c, obs),
        }
    }
}
