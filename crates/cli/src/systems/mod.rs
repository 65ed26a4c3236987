//! The systems `lyap` can run: built-ins by name, or a TOML file of equations.

mod file;

pub use file::load_file;

use anyhow::{Result, bail};
use tetherlyap_numerics::expr::{ExprSystem, SystemKind};
use tetherlyap_numerics::reference_systems::{Henon, Logistic, Lorenz, Rossler};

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
pub const BUILTINS: &[&str] = &["lorenz", "rossler", "henon", "logistic"];

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// Loads a built-in by name, or else a TOML file, applying `--set NAME=VALUE` overrides.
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
                bail!(
                    "`{path}` is neither a built-in system ({}) nor an existing file",
                    BUILTINS.join(", ")
                );
            }
            return load_file(std::path::Path::new(path), sets);
        }
    };
    for (name, value) in sets {
        set_builtin(&mut sys.dynamics, name, *value)?;
    }
    Ok(sys)
}

fn set_builtin(d: &mut Dynamics, name: &str, v: f64) -> Result<()> {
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
        None => bail!("--set {name}: unknown parameter (this system has: {known})"),
    }
}

/// Parses `NAME=VALUE` with a numeric value.
pub fn parse_set(s: &str) -> std::result::Result<(String, f64), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}`: expected NAME=VALUE"))?;
    let value: f64 = v
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: `{v}` is not a number"))?;
    Ok((k.trim().to_string(), value))
}
