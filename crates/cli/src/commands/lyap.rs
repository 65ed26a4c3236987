//! `tetherlyap lyap`: the Lyapunov spectrum of a built-in or user-defined system.

use crate::output_path::check_file;
use crate::plot::{Figure, Panel, Series, write_figure};
use crate::progress::Progress;
use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;
use tetherlyap_numerics::expr::SystemKind;
use tetherlyap_numerics::integrate::steps_within;
use tetherlyap_numerics::system_file::{
    self as systems, LoadedSystem, Method, RunPlan, RunRequest, SystemLoadError,
};
use tetherlyap_numerics::{
    Failure, InitialFrame, IntegratorConfig, MaxExponent, Observer, Spectrum, SpectrumConfig,
};

/// Integrators offered on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorKind {
    /// Fixed-step classical Runge–Kutta (step --dt).
    Rk4,
    /// Adaptive Dormand–Prince 5(4) (tolerances --rtol, --atol).
    Dopri5,
    /// Fixed-step implicit, L-stable SDIRK of order 2 (step --dt), for stiff systems.
    Sdirk2,
}

/// Initial frames offered on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FrameKind {
    /// The identity for a full spectrum, a random frame for fewer exponents.
    Auto,
    /// The first K unit vectors.
    Identity,
    /// A random orthonormal frame (seed --frame-seed).
    Random,
}

impl FrameKind {
    /// The engine's choice, with `seed` for a random frame.
    pub fn initial(self, seed: u64) -> InitialFrame {
        match self {
            FrameKind::Identity => InitialFrame::Identity,
            FrameKind::Random => InitialFrame::Random { seed },
            FrameKind::Auto => InitialFrame::Auto { seed },
        }
    }
}

/// Arguments of `lyap`.
#[derive(Debug, Args)]
pub struct LyapArgs {
    /// Built-in system (lorenz, rossler, lorenz96, henon, logistic) or a TOML file of equations.
    pub system: String,
    /// Override a parameter, e.g. --set rho=30 (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_set)]
    pub set: Vec<(String, f64)>,
    /// Initial state, comma-separated (default: the system's).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        value_name = "A,B,..."
    )]
    pub x0: Option<Vec<f64>>,
    /// Transient before accumulation (time units; iterations for a map) [default: the
    /// system's: 100 for a flow (rossler 1000), 1000 iterations for a map; a file's
    /// `[defaults]` table].
    #[arg(long, value_name = "T")]
    pub transient: Option<f64>,
    /// Length of the accumulation window (time units; iterations for a map) [default: 1e4
    /// for a flow (rossler 1e5), 1e6 iterations for a map; a file's `[defaults]` table].
    #[arg(long, value_name = "T")]
    pub time: Option<f64>,
    /// RK4 or SDIRK2 step (time units; flows only) [default: 0.01; a file's `[defaults]` table].
    #[arg(long, value_name = "H")]
    pub dt: Option<f64>,
    /// Re-orthonormalisation interval (time units; iterations for a map) [default: 0.1
    /// for a flow (rossler 1), 1 for a map; a file's `[defaults]` table].
    #[arg(long, value_name = "T")]
    pub tau: Option<f64>,
    /// Number of exponents to compute (default: all).
    #[arg(long, value_name = "K")]
    pub exponents: Option<usize>,
    /// How a flow's tangent vectors are propagated: `auto` (the Jacobian for a full
    /// spectrum, directional derivatives for fewer exponents), `jacobian` (tracks trace J:
    /// the sum rule's residual), or `directional` (matrix-free). Maps use the Jacobian.
    #[arg(long, default_value = "auto", value_name = "MODE")]
    pub tangents: tetherlyap_numerics::Tangents,
    /// Initial tangent frame: `auto` (the identity for a full spectrum, a seeded random
    /// orthonormal frame for fewer exponents, whose first unit vectors may lie in invariant
    /// subspaces), `identity` or `random`.
    #[arg(long, value_enum, default_value = "auto", value_name = "FRAME")]
    pub frame: FrameKind,
    /// Seed of the random frame.
    #[arg(long, default_value_t = tetherlyap_numerics::engine::DEFAULT_FRAME_SEED, value_name = "S")]
    pub frame_seed: u64,
    /// Integrator for flows.
    #[arg(long, value_enum, default_value = "rk4")]
    pub integrator: IntegratorKind,
    /// Relative tolerance of dopri5.
    #[arg(long, default_value = "1e-8", value_name = "R")]
    pub rtol: f64,
    /// Absolute tolerance of dopri5.
    #[arg(long, default_value = "1e-10", value_name = "A")]
    pub atol: f64,
    /// Batches for the batch-means standard errors.
    #[arg(long, default_value_t = 20)]
    pub batches: usize,
    /// Also compute the maximal exponent by the two-trajectory method (independent check).
    #[arg(long)]
    pub check: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write the running estimates (convergence history) as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub history: Option<PathBuf>,
    /// Plot the running estimates (.svg or .png).
    #[arg(long, value_name = "FILE.svg|.png")]
    pub plot: Option<PathBuf>,
    /// Also compute the covariant Lyapunov vectors (Ginelli) along the window and write
    /// one row per QR time: t, the state, then `v<i>_<var>` for each vector.
    #[arg(long, value_name = "FILE.csv")]
    pub clv: Option<PathBuf>,
    /// Forward span of the CLVs: the frame starts this long before the window, inside
    /// the transient (default: half the transient).
    #[arg(long, value_name = "T", requires = "clv")]
    pub clv_forward: Option<f64>,
    /// Backward span of the CLVs after the window (default: the forward span).
    #[arg(long, value_name = "T", requires = "clv")]
    pub clv_backward: Option<f64>,
}

struct Plan {
    cfg: SpectrumConfig,
    integ: IntegratorConfig,
    x0: Vec<f64>,
    /// The RK4 step asked for, when it differs from the one used (which is in `integ`).
    dt_requested: Option<f64>,
}

fn plan(a: &LyapArgs, sys: &LoadedSystem) -> Result<Plan> {
    let is_map = sys.kind == SystemKind::Map;
    if is_map && a.dt.is_some() {
        bail!(
            "--dt does not apply to a map (`{}` is a map): --time counts iterations",
            sys.name
        );
    }
    if is_map && a.integrator != IntegratorKind::Rk4 {
        bail!(
            "--integrator does not apply to a map (`{}` is a map)",
            sys.name
        );
    }
    let x0 = match &a.x0 {
        Some(v) if v.len() != sys.vars.len() => bail!(
            "--x0: expected {} values ({}), got {}",
            sys.vars.len(),
            sys.vars.join(", "),
            v.len()
        ),
        Some(v) => v.clone(),
        None => sys.x0.clone(),
    };
    let request = RunRequest {
        transient: a.transient,
        time: a.time,
        tau: a.tau,
        dt: a.dt,
        exponents: a.exponents,
        method: match a.integrator {
            IntegratorKind::Rk4 => Method::Rk4,
            IntegratorKind::Sdirk2 => Method::Sdirk2,
            IntegratorKind::Dopri5 => Method::Dopri5 {
                rtol: a.rtol,
                atol: a.atol,
            },
        },
    };
    let planned = systems::plan(sys.kind, &sys.defaults, &request)
        .map_err(|e| anyhow::anyhow!("--integrator: {e}"))?;
    let (span, asked_dt, dt) = (planned.interval(), planned.asked_dt, planned.dt);
    let dt_requested = planned.step_shortened().then(|| {
        let show = tetherlyap_numerics::limits::show;
        eprintln!(
            "note: --dt {} does not divide the re-orthonormalisation interval {}: the step used is {} ({} steps per interval)",
            show(asked_dt),
            show(span),
            show(dt),
            steps_within(asked_dt, span)
        );
        asked_dt
    });
    let RunPlan { mut cfg, integ, .. } = planned;
    cfg.batches = a.batches;
    cfg.tangents = a.tangents;
    cfg.initial_frame = a.frame.initial(a.frame_seed);
    Ok(Plan {
        cfg,
        integ,
        x0,
        dt_requested,
    })
}

fn spectrum(sys: &LoadedSystem, p: &Plan, obs: &mut dyn Observer) -> Result<Spectrum, Failure> {
    sys.spectrum(&p.cfg, &p.integ, &p.x0, obs)
}

fn two_trajectory(sys: &LoadedSystem, p: &Plan) -> Result<MaxExponent, Failure> {
    sys.max_exponent(&p.cfg, &p.integ, &p.x0, &mut ())
}

/// Loads `spec` with `--set` parameters; an unknown parameter is named as the flag.
pub(crate) fn load_system(spec: &str, sets: &[(String, f64)]) -> anyhow::Result<LoadedSystem> {
    systems::load(spec, sets).map_err(|e| match &e {
        SystemLoadError::UnknownParameter { name, .. } => anyhow::anyhow!("--set {name}: {e}"),
        _ => e.into(),
    })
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

fn method_text(sys: &LoadedSystem, p: &Plan) -> String {
    let integ = match (sys.kind, p.integ) {
        (SystemKind::Map, _) => "iterated".to_string(),
        (_, IntegratorConfig::Rk4 { dt }) => format!("RK4 dt = {}", crate::human::num(dt)),
        (_, IntegratorConfig::Sdirk2 { dt }) => {
            format!("SDIRK2 dt = {}", crate::human::num(dt))
        }
        (_, IntegratorConfig::Dopri5 { rtol, atol, .. }) => {
            format!("Dopri5 rtol = {rtol:e}, atol = {atol:e}")
        }
    };
    let n = sys.vars.len();
    let k = p.cfg.exponents.unwrap_or(n);
    let tangents = match sys.kind {
        SystemKind::Map => "jacobian",
        _ => p.cfg.tangents.resolve(k, n).as_str(),
    };
    format!(
        "QR (Benettin), {integ}, tau = {}, transient {}, window {}, {k} of {n} exponents, {tangents} tangents, {} initial frame",
        p.cfg.tau,
        p.cfg.transient,
        p.cfg.time,
        p.cfg.initial_frame.resolve(n, k).label()
    )
}

/// Runs `lyap`.
pub fn run(a: &LyapArgs, quiet: bool) -> Result<()> {
    let loading = Instant::now();
    let sys = load_system(&a.system, &a.set)?;
    // Reading and compiling a TOML system (its equations into the interpreter's program and
    // to native code); ~0 for a built-in.
    let compile_s = loading.elapsed().as_secs_f64();
    let p = plan(a, &sys)?;
    if let Some(path) = &a.history {
        check_file(path, &["csv"], "--history")?;
    }
    if let Some(path) = &a.plot {
        check_file(path, &["svg", "png"], "--plot")?;
    }
    if let Some(path) = &a.clv {
        check_file(path, &["csv"], "--clv")?;
    }
    let mut progress = Progress::new(&format!("lyap {}", sys.name), quiet || a.json);
    let start = Instant::now();
    let outcome = spectrum(&sys, &p, &mut progress);
    progress.finish();
    let (spec, failure) = match outcome {
        Ok(s) => (s, None),
        Err(Failure {
            error,
            partial: Some(s),
        }) => (*s, Some(error)),
        Err(Failure { error, .. }) => {
            return Err(error).with_context(|| format!("lyap {} failed", sys.name));
        }
    };
    let check = if a.check && failure.is_none() {
        Some(two_trajectory(&sys, &p).map_err(|f| anyhow::anyhow!("two-trajectory check: {f}"))?)
    } else {
        None
    };
    let wall_s = start.elapsed().as_secs_f64();
    let clv_start = Instant::now();
    let clv = match (&a.clv, &failure) {
        (Some(path), None) => {
            let cfg = super::lyap_clv::config(&p.cfg, a.clv_forward, a.clv_backward);
            let mut progress = Progress::new(&format!("clv {}", sys.name), quiet || a.json);
            let outcome = super::lyap_clv::run(&sys, &cfg, &p.integ, &p.x0, &mut progress);
            progress.finish();
            let (c, err) = outcome?;
            super::lyap_clv::write_csv(path, &sys, &c)?;
            Some((c, err, path.clone(), clv_start.elapsed().as_secs_f64()))
        }
        _ => None,
    };
    if let Some(path) = &a.history {
        write_history(path, &spec)?;
    }
    if let Some(path) = &a.plot {
        plot_history(path, &sys, &spec)?;
    }
    if a.json {
        // The spectrum's own record, with what was run and how long it took.
        let mut v = serde_json::to_value(&spec)?;
        v["system"] = json!(sys.name);
        v["kind"] = json!(if sys.kind == SystemKind::Flow {
            "flow"
        } else {
            "map"
        });
        v["vars"] = json!(sys.vars);
        v["method"] = json!(method_text(&sys, &p));
        v["transient"] = json!(p.cfg.transient);
        v["tau"] = json!(p.cfg.tau);
        v["complete"] = json!(failure.is_none());
        v["wall_s"] = json!(wall_s);
        v["compile_s"] = json!(compile_s);
        let (equations, note) = sys.equations();
        v["equations"] = json!(equations);
        if let Some(n) = note {
            v["equations_note"] = json!(n);
        }
        if let (SystemKind::Flow, IntegratorConfig::Rk4 { dt } | IntegratorConfig::Sdirk2 { dt }) =
            (sys.kind, p.integ)
        {
            v["dt"] = json!(dt);
        }
        if let Some(asked) = p.dt_requested {
            v["dt_requested"] = json!(asked);
        }
        if let Some(m) = &check {
            v["two_trajectory"] = serde_json::to_value(m)?;
        }
        if let Some((c, err, _, secs)) = &clv {
            let mut r = super::lyap_clv::json(c);
            r["wall_s"] = json!(secs);
            if let Some(e) = err {
                r["error"] = json!(e.to_string());
                if let Some((t, _)) = e.time_and_state() {
                    r["error_t"] = json!(t);
                }
            }
            v["clv"] = r;
        }
        if let Some(e) = &failure {
            v["error"] = json!(e.to_string());
            if let Some((t, state)) = e.time_and_state() {
                v["error_t"] = json!(t);
                v["error_state"] = json!(state);
            }
        }
        println!("{}", crate::json_out::versioned(v));
    } else {
        print_table(&sys, &p, &spec, check.as_ref(), wall_s);
        if let Some((c, _, path, _)) = &clv {
            super::lyap_clv::print(&sys, c, path);
        }
    }
    if let Some((c, Some(e), _, _)) = clv {
        return Err(anyhow::Error::new(e).context(format!(
            "the covariant vectors of {} stopped; the vectors over [{}, {}] (backward span {}) are written",
            sys.name, c.window[0], c.window[1], c.backward_span
        )));
    }
    match failure {
        None => Ok(()),
        Some(e) => Err(anyhow::Error::new(e).context(format!(
            "lyap {} stopped after {:.6} of the window; the estimates above cover what finished",
            sys.name, spec.time
        ))),
    }
}

fn print_table(
    sys: &LoadedSystem,
    p: &Plan,
    s: &Spectrum,
    check: Option<&MaxExponent>,
    wall_s: f64,
) {
    let unit = if sys.kind == SystemKind::Map {
        "per iteration"
    } else {
        "per time unit"
    };
    println!(
        "system        {} ({}, {} variables)",
        sys.name,
        if sys.kind == SystemKind::Flow {
            "flow"
        } else {
            "map"
        },
        sys.vars.len()
    );
    let (equations, note) = sys.equations();
    if equations != "builtin" {
        println!(
            "equations     {equations}{}",
            note.map(|n| format!(" ({n})")).unwrap_or_default()
        );
    }
    println!("method        {}", method_text(sys, p));
    println!("   i        exponent        stderr   ({unit})");
    for (i, (l, e)) in s.exponents.iter().zip(&s.stderr).enumerate() {
        println!("{:>4}  {:>14.6}  {:>12.2e}", i + 1, l, e);
    }
    println!("sum           {:.6}", s.sum);
    let label = if sys.kind == SystemKind::Map {
        "mean ln|det J|"
    } else {
        "mean trace J "
    };
    match (s.mean_trace, s.residual) {
        (Some(m), Some(r)) => println!("{label} {m:.6}   (sum - mean = {r:.2e})"),
        (Some(m), None) => println!("{label} {m:.6}   (partial spectrum: no residual)"),
        (None, _) => {
            println!("{label} not tracked (directional tangents form no Jacobian: no residual)")
        }
    }
    match s.kaplan_yorke {
        Some(d) => println!("Kaplan–Yorke  {d:.4}"),
        None => println!("Kaplan–Yorke  undetermined by a partial spectrum"),
    }
    if let Some(m) = check {
        println!(
            "two-traject.  {:.6} ± {:.1e}   (λ1 from QR: {:.6}, difference {:.1e})",
            m.value,
            m.stderr,
            s.exponents[0],
            m.value - s.exponents[0]
        );
    }
    let cut = if s.pieces > 1 {
        format!(" (intervals cut into up to {} pieces)", s.pieces)
    } else {
        String::new()
    };
    println!(
        "steps         {} (+{} transient), {} re-orthonormalisations{cut}, {:.3} s",
        s.steps, s.transient_steps, s.intervals, wall_s
    );
}

fn write_history(path: &Path, s: &Spectrum) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    let k = s.unsorted.len();
    let mut header = vec!["t".to_string()];
    header.extend((1..=k).map(|i| format!("lambda{i}")));
    w.write_record(&header)?;
    for (t, row) in s.history.t.iter().zip(&s.history.values) {
        let mut rec = vec![crate::human::num(*t)];
        rec.extend(row.iter().map(|v| v.to_string()));
        w.write_record(&rec)?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

fn plot_history(path: &Path, sys: &LoadedSystem, s: &Spectrum) -> Result<()> {
    // One panel per exponent (up to 8), each with its final value ± 2 standard errors, so
    // that a user sees whether the run was long enough.
    let k = s.unsorted.len();
    let stderr_of = |v: f64| {
        let i = s.exponents.iter().position(|e| *e == v).unwrap_or(0);
        s.stderr[i]
    };
    let series_of = |j: usize| Series {
        markers: false,
        hollow: false,
        errors: Vec::new(),
        color: None,
        label: format!("λ{} → {:.5}", j + 1, s.unsorted[j]),
        points: s
            .history
            .t
            .iter()
            .zip(&s.history.values)
            .map(|(t, row)| (*t, row[j]))
            .collect(),
    };
    // Per unit of the system's time (1/s when it is in seconds), or per iteration.
    let unit = if sys.kind == SystemKind::Map {
        "per iteration"
    } else {
        "1/time unit"
    };
    let panels = if k <= 8 {
        (0..k)
            .map(|j| {
                let se = stderr_of(s.unsorted[j]);
                Panel {
                    y_label: format!("λ{} ({unit})", j + 1),
                    series: vec![series_of(j)],
                    band: Some((s.unsorted[j], if se.is_finite() { 2.0 * se } else { 0.0 })),
                }
            })
            .collect()
    } else {
        vec![Panel {
            y_label: format!("running estimate ({unit})"),
            series: (0..k).map(series_of).collect(),
            band: None,
        }]
    };
    let x_label = if sys.kind == SystemKind::Map {
        "iterations after the transient"
    } else {
        "time after the transient (the system's time unit)"
    };
    write_figure(
        path,
        &Figure {
            title: &format!(
                "Convergence of the Lyapunov exponents: {} (band: final ± 2 s.e.)",
                sys.name
            ),
            x_label,
            log_x: true,
            y_from: None,
            categories: Vec::new(),
            panels,
        },
    )
}
