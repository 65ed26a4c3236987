//! `lyap --clv FILE.csv`: covariant Lyapunov vectors along the spectrum's window, their
//! table, CSV and JSON record.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;
use tetherlyap_numerics::clv::{Clv, ClvConfig, ClvFailure};
use tetherlyap_numerics::expr::SystemKind;
use tetherlyap_numerics::system_file::LoadedSystem;
use tetherlyap_numerics::{IntegratorConfig, Observer, SpectrumConfig};

/// The CLV run's settings from `lyap`'s.
pub fn config(cfg: &SpectrumConfig, forward: Option<f64>, backward: Option<f64>) -> ClvConfig {
    ClvConfig {
        spectrum: cfg.clone(),
        forward,
        backward,
        vectors: true,
        ..ClvConfig::default()
    }
}

/// Runs the CLVs; a failed run gives its partial result and the error.
pub fn run(
    sys: &LoadedSystem,
    cfg: &ClvConfig,
    integ: &IntegratorConfig,
    x0: &[f64],
    obs: &mut dyn Observer,
) -> Result<(Clv, Option<tetherlyap_numerics::NumericalError>)> {
    match sys.clv(cfg, integ, x0, obs) {
        Ok(c) => Ok((c, None)),
        Err(ClvFailure {
            error,
            partial: Some(p),
        }) => Ok((*p, Some(error))),
        Err(ClvFailure { error, .. }) => {
            Err(error).with_context(|| format!("covariant vectors of {} failed", sys.name))
        }
    }
}

/// Writes one row per QR time: `t`, the state by name, `v<i>_<var>` (unit vectors, sign
/// arbitrary); numbers in their shortest form that reads back to the same double.
pub fn write_csv(path: &Path, sys: &LoadedSystem, c: &Clv) -> Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    let (n, k) = (c.n, c.k);
    let mut head = vec!["t".to_string()];
    head.extend(sys.vars.iter().cloned());
    for i in 1..=k {
        head.extend(sys.vars.iter().map(|v| format!("v{i}_{v}")));
    }
    let io = |e| anyhow::Error::new(e).context(format!("cannot write {}", path.display()));
    writeln!(w, "{}", head.join(",")).map_err(io)?;
    let mut line = String::new();
    for r in 0..c.rows.len() {
        use std::fmt::Write as _;
        line.clear();
        let _ = write!(line, "{}", c.rows.t[r]);
        for v in &c.rows.states[r * n..(r + 1) * n] {
            let _ = write!(line, ",{v}");
        }
        for v in &c.rows.vectors[r * n * k..(r + 1) * n * k] {
            let _ = write!(line, ",{v}");
        }
        writeln!(w, "{line}").map_err(io)?;
    }
    w.flush().map_err(io)
}

/// The record `--json` carries as `clv`.
pub fn json(c: &Clv) -> serde_json::Value {
    serde_json::to_value(c).unwrap_or(serde_json::Value::Null)
}

/// The human-readable section.
pub fn print(sys: &LoadedSystem, c: &Clv, path: &Path) {
    let unit = if sys.kind == SystemKind::Map {
        "per iteration"
    } else {
        "per time unit"
    };
    let show = crate::human::num;
    println!(
        "covariant vectors (Ginelli) over [{}, {}], forward span {}, backward span {}",
        show(c.window[0]),
        show(c.window[1]),
        show(c.forward_span),
        show(c.backward_span)
    );
    println!("   i  covariant exp.  Gram–Schmidt   ({unit})");
    for (i, (cv, gs)) in c.exponents.iter().zip(&c.gram_schmidt).enumerate() {
        println!("{:>4}  {:>14.6}  {:>12.6}", i + 1, cv, gs);
    }
    let deg = |r: f64| r.to_degrees();
    if let Some(s) = &c.angles.subspace {
        let span = |a: usize, b: usize| {
            if a == b {
                format!("v{a}")
            } else {
                format!("span(v{a}..v{b})")
            }
        };
        println!(
            "angle between {} and {}: min {:.3e}° (t = {}), 1st percentile {:.3e}°, mean {:.3}°",
            span(1, c.angles.split),
            span(c.angles.split + 1, c.k),
            deg(s.min),
            show(s.at),
            deg(s.p01),
            deg(s.mean)
        );
    }
    if let Some(s) = &c.angles.smallest_pair {
        println!(
            "smallest angle between two vectors: min {:.3e}° (t = {}), 1st percentile {:.3e}°, mean {:.3}°",
            deg(s.min),
            show(s.at),
            deg(s.p01),
            deg(s.mean)
        );
    }
    let worst = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0f64, f64::max);
    println!(
        "convergence   with spans doubled (forward {}, backward {}) the vectors move by at most {:.1e} rad at the start, {:.1e} rad at the end",
        show(c.convergence.forward_span),
        show(c.convergence.backward_span),
        worst(&mut c.convergence.start.iter().flatten().copied()),
        worst(&mut c.convergence.end.iter().copied())
    );
    println!(
        "vectors       {} rows written to {} ({:.1} MB of storage)",
        c.rows.len(),
        path.display(),
        c.memory_bytes / 1e6
    );
}
