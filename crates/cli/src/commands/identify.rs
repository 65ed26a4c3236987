//! `tetherlyap identify`: inertia from a bifilar pendulum, rotor coefficients from a bench.

use crate::output_path::check_file;
use crate::plot::{Figure, Panel, Series, write_figure};
use crate::table::read_columns_warning;
use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use serde_json::json;
use std::path::PathBuf;
use tetherlyap_model::identify::{
    Bifilar, InertiaRecord, Measured, RotorBench, Table1Row, fit_damped_sine, fit_rotor, inertia,
    table1_masses,
};
use tetherlyap_model::scenario::commented::commented_toml;
use tetherlyap_model::scenario::{Scenario, ScenarioFile, preset};

/// Arguments of `identify`.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    #[command(subcommand)]
    what: What,
}

#[derive(Debug, Subcommand)]
enum What {
    /// Moment of inertia from a bifilar pendulum (eq. 29).
    Inertia(InertiaArgs),
    /// Thrust and moment coefficients from rotor bench data (eq. 9).
    Rotor(RotorArgs),
}

#[derive(Debug, Args)]
struct InertiaArgs {
    /// Mass of the vehicle (kg).
    #[arg(long, required_unless_present = "paper_table1")]
    mass: Option<f64>,
    /// Distance from the centre of mass to each wire (m).
    #[arg(long, required_unless_present = "paper_table1")]
    r: Option<f64>,
    /// Wire length (m).
    #[arg(long, required_unless_present = "paper_table1")]
    a: Option<f64>,
    /// Angular frequency of the oscillation (rad/s).
    #[arg(long, conflicts_with_all = ["period", "series"])]
    omega: Option<f64>,
    /// Period of the oscillation (s).
    #[arg(long, conflicts_with = "series")]
    period: Option<f64>,
    /// A recorded oscillation (CSV): the period comes from a damped-sinusoid fit.
    #[arg(long, value_name = "FILE.csv")]
    series: Option<PathBuf>,
    /// Column of the angle or rate in --series.
    #[arg(long, default_value = "angle")]
    column: String,
    /// Time column in --series (s).
    #[arg(long, default_value = "t")]
    time_column: String,
    /// Standard uncertainties of mass (kg), r (m), a (m) and ω (rad/s, when given directly).
    #[arg(long, default_value_t = 0.0)]
    mass_sigma: f64,
    #[arg(long, default_value_t = 0.0)]
    r_sigma: f64,
    #[arg(long, default_value_t = 0.0)]
    a_sigma: f64,
    #[arg(long, default_value_t = 0.0)]
    omega_sigma: f64,
    /// Gravity (m/s²).
    #[arg(long, default_value_t = 9.81)]
    gravity: f64,
    /// Check the paper's Table 1: the mass each row implies.
    #[arg(long)]
    paper_table1: bool,
    /// Leave out rows with a NaN or infinite cell (counted and reported) instead of
    /// refusing the file.
    #[arg(long)]
    drop_non_finite: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct RotorArgs {
    /// Bench data (CSV with rpm, thrust in N and, optionally, torque in N·m).
    bench: PathBuf,
    /// Propeller radius (m).
    #[arg(long)]
    radius: f64,
    /// Air density (kg/m³).
    #[arg(long, default_value_t = 1.225)]
    air_density: f64,
    /// Column names.
    #[arg(long, default_value = "rpm")]
    rpm_column: String,
    #[arg(long, default_value = "thrust")]
    thrust_column: String,
    /// Torque column (N·m) [default: `torque` if the file has one; without it, no k_M, C_M].
    #[arg(long)]
    torque_column: Option<String>,
    /// Leave out rows with a NaN or infinite cell (counted and reported) instead of
    /// refusing the file.
    #[arg(long)]
    drop_non_finite: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Residual plot (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Write a scenario with these coefficients and radius (from --from, default the preset).
    #[arg(long, value_name = "OUT.toml")]
    write_scenario: Option<PathBuf>,
    /// Scenario to start from for --write-scenario.
    #[arg(long, value_name = "SCENARIO.toml")]
    from: Option<PathBuf>,
}

/// Runs `identify`.
pub fn run(a: &IdentifyArgs) -> Result<()> {
    match &a.what {
        What::Inertia(i) => run_inertia(i),
        What::Rotor(r) => run_rotor(r),
    }
}

fn run_inertia(a: &InertiaArgs) -> Result<()> {
    if a.paper_table1 {
        let rows = table1_masses(a.gravity);
        if a.json {
            println!("{}", crate::json_out::versioned(json!({ "rows": rows })));
        } else {
            println!("Table 1 of the paper, eq. 29 solved for the mass:");
            for row in &rows {
                let Table1Row {
                    axis: ax,
                    r,
                    omega: w,
                    a: l,
                    inertia: i,
                    implied_mass: m,
                } = row;
                println!(
                    "  {ax}: r = {r} m, ω = {w} rad/s, a = {l} m, I = {i} kg·m²  →  m = {m:.3} kg"
                );
            }
            println!(
                "The rows imply different masses: the table is not self-consistent for one vehicle."
            );
        }
        return Ok(());
    }
    let (mass, r, l) = (
        a.mass.unwrap_or(f64::NAN),
        a.r.unwrap_or(f64::NAN),
        a.a.unwrap_or(f64::NAN),
    );
    for (name, v) in [("--mass", mass), ("--r", r), ("--a", l)] {
        if !(v > 0.0 && v.is_finite()) {
            bail!("{name} must be a positive number, got {v}");
        }
    }
    let mut fit = None;
    let omega = match (a.omega, a.period, &a.series) {
        (Some(w), _, _) if w > 0.0 && w.is_finite() => Measured {
            value: w,
            sigma: a.omega_sigma,
        },
        (Some(w), _, _) => bail!("--omega must be a positive angular frequency (rad/s), got {w}"),
        (None, Some(p), _) if p > 0.0 && p.is_finite() => Measured {
            value: 2.0 * std::f64::consts::PI / p,
            sigma: 0.0,
        },
        (None, Some(p), _) => bail!("--period must be positive, got {p}"),
        (None, None, Some(path)) => {
            let cols =
                read_columns_warning(path, &[&a.time_column, &a.column], a.drop_non_finite)?.cols;
            let f = fit_damped_sine(&cols[0], &cols[1])
                .with_context(|| format!("{}", path.display()))?;
            fit = Some(f);
            Measured {
                value: f.omega,
                sigma: f.omega_sigma,
            }
        }
        (None, None, None) => {
            bail!("give the oscillation as --omega, --period or --series FILE.csv")
        }
    };
    let b = Bifilar {
        mass: Measured {
            value: mass,
            sigma: a.mass_sigma,
        },
        r: Measured {
            value: r,
            sigma: a.r_sigma,
        },
        a: Measured {
            value: l,
            sigma: a.a_sigma,
        },
        omega,
        gravity: a.gravity,
    };
    let i = inertia(&b);
    if a.json {
        let record = InertiaRecord {
            inertia: i.value,
            inertia_sigma: i.sigma,
            omega: omega.value,
            omega_sigma: omega.sigma,
            fit,
        };
        println!(
            "{}",
            crate::json_out::versioned(serde_json::to_value(record)?)
        );
    } else {
        if let Some(f) = fit {
            println!(
                "fit           ω = {:.6} ± {:.2e} rad/s (period {:.5} s), decay {:.4} 1/s, R² = {:.5}",
                f.omega, f.omega_sigma, f.period, f.decay, f.r2
            );
        }
        println!(
            "inertia       I = {:.6} ± {:.2e} kg·m²  (eq. 29: m g r² / (ω² a))",
            i.value, i.sigma
        );
    }
    Ok(())
}

fn run_rotor(a: &RotorArgs) -> Result<()> {
    if let Some(p) = &a.plot {
        check_file(p, &["svg", "png"], "--plot")?;
    }
    if let Some(p) = &a.write_scenario {
        check_file(p, &["toml"], "--write-scenario")?;
    }
    // The torque column named, or `torque` if the file has one, or none (thrust only).
    let torque_column = match &a.torque_column {
        Some(c) => Some(c.clone()),
        None => crate::table::has_column(&a.bench, "torque").then(|| "torque".to_string()),
    };
    let mut names = vec![a.rpm_column.as_str(), a.thrust_column.as_str()];
    names.extend(torque_column.as_deref());
    let cols = read_columns_warning(&a.bench, &names, a.drop_non_finite)?.cols;
    let bench = RotorBench {
        rpm: cols[0].clone(),
        thrust: cols[1].clone(),
        torque: cols.get(2).cloned(),
    };
    let f = fit_rotor(&bench, a.radius, a.air_density)
        .with_context(|| format!("{}", a.bench.display()))?;
    if let Some(p) = &a.plot {
        let pts = |res: &[f64]| bench.rpm.iter().zip(res).map(|(x, y)| (*x, *y)).collect();
        write_figure(
            p,
            &Figure {
                title: if f.k_m.is_some() {
                    "Rotor bench: residuals of the fits thrust ∝ Ω² and torque ∝ Ω²"
                } else {
                    "Rotor bench: residuals of the fit thrust ∝ Ω² (no torque column)"
                },
                x_label: "rotor speed (rpm)",
                log_x: false,
                y_from: None,
                categories: Vec::new(),
                panels: std::iter::once(Panel {
                    y_label: "thrust residual (N)".into(),
                    series: vec![Series {
                        markers: true,
                        hollow: false,
                        errors: Vec::new(),
                        color: None,
                        label: format!("R² = {:.5}", f.k_f.r2),
                        points: pts(&f.residuals.0),
                    }],
                    band: None,
                })
                .chain(f.k_m.zip(f.residuals.1.as_ref()).map(|(k_m, res)| Panel {
                    y_label: "torque residual (N·m)".into(),
                    series: vec![Series {
                        markers: true,
                        hollow: false,
                        errors: Vec::new(),
                        color: None,
                        label: format!("R² = {:.5}", k_m.r2),
                        points: pts(res),
                    }],
                    band: None,
                }))
                .collect(),
            },
        )?;
    }
    if let Some(out) = &a.write_scenario {
        for (name, v) in [("C_T", Some(f.ct.k)), ("C_M", f.cm.map(|c| c.k))]
            .into_iter()
            .filter_map(|(n, v)| v.map(|v| (n, v)))
        {
            if !(v.is_finite() && v > 0.0) {
                bail!(
                    "{}: the bench fit gives {name} = {v}, which no scenario can hold; \
                     nothing written to {}",
                    a.bench.display(),
                    out.display()
                );
            }
        }
        // The base scenario (a file, checked as any scenario is, or the paper preset) as
        // typed values; the fitted values go into their fields.
        let mut file = match &a.from {
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .with_context(|| format!("cannot read {}", p.display()))?;
                let shown = p.display().to_string();
                Scenario::from_toml(&text, &shown)?;
                toml::from_str::<ScenarioFile>(&text).with_context(|| shown.clone())?
            }
            None => ScenarioFile::paper(),
        };
        file.vehicle.rotor_radius = a.radius;
        file.vehicle.thrust_coefficient = f.ct.k;
        if let Some(cm) = f.cm {
            file.vehicle.moment_coefficient = cm.k;
        }
        file.environment.air_density = a.air_density;
        file.build(&out.display().to_string())?;
        let bench = a.bench.display().to_string();
        let fitted = format!("identified: {bench}");
        let mut sources: Vec<(&str, &str)> = vec![
            ("vehicle.rotor_radius", "given to identify (--radius)"),
            ("vehicle.thrust_coefficient", &fitted),
            (
                "environment.air_density",
                "given to identify (--air-density)",
            ),
        ];
        if f.cm.is_some() {
            sources.push(("vehicle.moment_coefficient", &fitted));
        }
        if a.from.is_none() {
            sources.extend(preset::SOURCES.iter().copied());
        }
        let changed = if f.cm.is_some() {
            "rotor_radius, thrust_coefficient, moment_coefficient and air_density"
        } else {
            "rotor_radius, thrust_coefficient and air_density (no torque column: moment_coefficient kept)"
        };
        let header = format!(
            "Written by `tetherlyap identify rotor {bench}`: {changed} from the bench fit;\nthe rest from {}.\n{}",
            a.from
                .as_ref()
                .map_or("the `paper` preset".to_string(), |p| p
                    .display()
                    .to_string()),
            preset::LEGEND
        );
        std::fs::write(out, commented_toml(&file, &header, &sources))
            .with_context(|| format!("cannot write {}", out.display()))?;
        let v = &file.vehicle;
        eprintln!(
            "wrote {}: rotor_radius = {} m, thrust_coefficient = {:e}, moment_coefficient = {:e}{}, air_density = {} kg/m³ (the rest from {})",
            out.display(),
            v.rotor_radius,
            v.thrust_coefficient,
            v.moment_coefficient,
            if f.cm.is_some() {
                ""
            } else {
                " (kept: no torque column)"
            },
            file.environment.air_density,
            a.from
                .as_ref()
                .map_or("the paper preset".to_string(), |p| p.display().to_string())
        );
    }
    if a.json {
        let fit = |x: &tetherlyap_model::identify::Fit| json!({"value": x.k, "se": x.se, "ci95": [x.ci95.0, x.ci95.1]});
        let (k_m, cm) = (f.k_m.as_ref(), f.cm.as_ref());
        println!(
            "{}",
            crate::json_out::versioned(json!({
                "n": f.n, "radius": a.radius, "air_density": a.air_density,
                "k_f": f.k_f.k, "k_m": k_m.map(|x| x.k), "ct": f.ct.k, "cm": cm.map(|x| x.k),
                "k_f_fit": fit(&f.k_f), "k_m_fit": k_m.map(fit), "ct_fit": fit(&f.ct), "cm_fit": cm.map(fit),
                "ci95_k_f": [f.k_f.ci95.0, f.k_f.ci95.1], "ci95_k_m": k_m.map(|x| [x.ci95.0, x.ci95.1]),
                "ci95_ct": [f.ct.ci95.0, f.ct.ci95.1], "ci95_cm": cm.map(|x| [x.ci95.0, x.ci95.1]),
                "r2_thrust": f.k_f.r2, "r2_torque": k_m.map(|x| x.r2),
                "torque_column": torque_column,
            }))
        );
    } else {
        println!("samples       {}", f.n);
        println!(
            "k_F           {:.6e} N·s²   95 % CI [{:.6e}, {:.6e}], R² = {:.5}",
            f.k_f.k, f.k_f.ci95.0, f.k_f.ci95.1, f.k_f.r2
        );
        match &f.k_m {
            Some(k) => println!(
                "k_M           {:.6e} N·m·s² 95 % CI [{:.6e}, {:.6e}], R² = {:.5}",
                k.k, k.ci95.0, k.ci95.1, k.r2
            ),
            None => println!("k_M           — (no torque column)"),
        }
        println!(
            "C_T           {:.6e}        95 % CI [{:.6e}, {:.6e}]  (R = {} m, ρ_a = {} kg/m³)",
            f.ct.k, f.ct.ci95.0, f.ct.ci95.1, a.radius, a.air_density
        );
        match &f.cm {
            Some(c) => println!(
                "C_M           {:.6e}        95 % CI [{:.6e}, {:.6e}]",
                c.k, c.ci95.0, c.ci95.1
            ),
            None => println!("C_M           — (no torque column)"),
        }
    }
    Ok(())
}
