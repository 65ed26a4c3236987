//! `tetherlyap simulate`: a scenario in time; trajectory CSV, figure and summary.

use crate::output_path::check_file;
use crate::plot::{Figure, Panel, Series, write_figure};
use crate::progress::Progress;
use crate::scenario_arg::ScenarioArgs;
use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;
use tetherlyap_model::quadrotor::{CHANNEL_SYMBOLS, Quadrotor};
use tetherlyap_model::simulate::{Event, SimFailure, Trajectory, simulate};

/// Arguments of `simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Write the trajectory as CSV.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Plot position, attitude, rotor speeds and tension (.svg or .png).
    #[arg(long, value_name = "FILE.svg|.png")]
    plot: Option<PathBuf>,
    /// Write a synthetic flight log (CSV `t,x,y,z,phi,theta,psi`): what the sensors
    /// measured, with the scenario's `[sensors]` noise, for `flightlog` and `lyap-series`.
    #[arg(long, value_name = "FILE.csv")]
    flight_log: Option<PathBuf>,
    /// Write the simulated flight as a PX4 ULog, for Flight Review, PlotJuggler or pyulog:
    /// `vehicle_local_position` (NED), `vehicle_attitude`, `actuator_outputs` (rotor speeds,
    /// rpm) and `tether_status` (tension, its horizontal part, cable length).
    #[arg(long, value_name = "FILE.ulg")]
    log: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

/// Writes `traj` as a ULog (true states, not the sensors'), in PX4's frames
/// ([`tetherlyap_flightlog::ulog_write::simulated_flight`]).
pub fn write_ulog(path: &Path, traj: &Trajectory) -> Result<()> {
    use tetherlyap_flightlog::ulog_write::{FlightSample, simulated_flight};
    use tetherlyap_model::frames::{self, body_to_earth};
    let samples: Vec<FlightSample> = (0..traj.t.len())
        .map(|i| {
            let (x, o) = (&traj.states[i], &traj.outputs[i]);
            // Body velocity to the earth frame: the model's own rotation.
            let r = body_to_earth(x[3], x[4], x[5]);
            let velocity = frames::mul(&r, [x[6], x[7], x[8]]);
            FlightSample {
                t: traj.t[i],
                position: [x[0], x[1], x[2]],
                velocity,
                euler: [x[3], x[4], x[5]],
                rpm: o.rpm,
                tether: [o.tether.tension, o.tether.horizontal, o.tether.length],
            }
        })
        .collect();
    std::fs::write(path, simulated_flight(&samples))
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Writes the measured position and attitude along `traj` as a flight log.
pub fn write_flight_log(path: &Path, model: &Quadrotor, traj: &Trajectory) -> Result<()> {
    use std::io::Write;
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    writeln!(w, "t,x,y,z,phi,theta,psi")?;
    for (t, x) in traj.t.iter().zip(&traj.states) {
        let m = model.measured(*t, x);
        writeln!(
            w,
            "{t},{},{},{},{},{},{}",
            m[0], m[1], m[2], m[3], m[4], m[5]
        )?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// The CSV header's columns.
pub use tetherlyap_model::simulate::{TRAJECTORY_COLUMNS, WINCH_COLUMNS};

/// Writes a trajectory as CSV.
pub fn write_csv(path: &Path, traj: &Trajectory) -> Result<()> {
    use std::io::Write;
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    let winch = traj.outputs.first().is_some_and(|o| o.winch.is_some());
    let mut header = TRAJECTORY_COLUMNS.join(",");
    if winch {
        header = format!("{header},{}", WINCH_COLUMNS.join(","));
    }
    writeln!(w, "{header}")?;
    for i in 0..traj.t.len() {
        let x = &traj.states[i];
        let o = &traj.outputs[i];
        // The time as i·dt rounded to the precision it carries (not 19.900000000000002).
        let mut row: Vec<String> = vec![crate::human::num(traj.t[i])];
        row.extend(x[..12].iter().map(|v| v.to_string()));
        row.extend(o.rpm.iter().map(|v| v.to_string()));
        row.extend(
            [o.tether.tension, o.tether.horizontal, o.tether.length]
                .iter()
                .map(|v| v.to_string()),
        );
        row.extend(o.wind.iter().map(|v| v.to_string()));
        row.push(u8::from(traj.on_ground[i]).to_string());
        if let Some(s) = &o.winch {
            row.extend(s.columns().iter().map(|v| v.to_string()));
        }
        writeln!(w, "{}", row.join(","))?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

fn plot(path: &Path, title: &str, traj: &Trajectory) -> Result<()> {
    let col = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (0..traj.t.len()).map(|i| (traj.t[i], f(i))).collect()
    };
    let state = |k: usize, label: &str| Series {
        markers: false,
        hollow: false,
        errors: Vec::new(),
        color: None,
        label: label.to_string(),
        points: col(&|i| traj.states[i][k]),
    };
    let panels = vec![
        Panel {
            y_label: "position (m)".into(),
            series: (0..3).map(|c| state(c, CHANNEL_SYMBOLS[c])).collect(),
            band: None,
        },
        Panel {
            y_label: "attitude (rad)".into(),
            series: (3..6).map(|c| state(c, CHANNEL_SYMBOLS[c])).collect(),
            band: None,
        },
        Panel {
            y_label: "rotor speed (rpm)".into(),
            series: (0..4)
                .map(|k| Series {
                    markers: false,
                    hollow: false,
                    errors: Vec::new(),
                    color: None,
                    label: format!("Ω{}", k + 1),
                    points: col(&|i| traj.outputs[i].rpm[k]),
                })
                .collect(),
            band: None,
        },
        Panel {
            y_label: "tether (N)".into(),
            series: vec![
                Series {
                    markers: false,
                    hollow: false,
                    errors: Vec::new(),
                    color: None,
                    label: "tension".into(),
                    points: col(&|i| traj.outputs[i].tether.tension),
                },
                Series {
                    markers: false,
                    hollow: false,
                    errors: Vec::new(),
                    color: None,
                    label: "horizontal".into(),
                    points: col(&|i| traj.outputs[i].tether.horizontal),
                },
            ],
            band: None,
        },
    ];
    write_figure(
        path,
        &Figure {
            title,
            x_label: "time (s)",
            log_x: false,
            y_from: None,
            categories: Vec::new(),
            panels,
        },
    )
}

/// Runs `simulate`.
pub fn run(a: &SimulateArgs, quiet: bool) -> Result<()> {
    let s = a.scenario.load()?;
    for (path, exts, flag) in [
        (&a.out, &["csv"][..], "--out"),
        (&a.flight_log, &["csv"][..], "--flight-log"),
        (&a.log, &["ulg"][..], "--log"),
        (&a.plot, &["svg", "png"][..], "--plot"),
    ] {
        if let Some(p) = path {
            check_file(p, exts, flag)?;
        }
    }
    let mut progress = Progress::new("simulate", quiet || a.json);
    let start = Instant::now();
    let outcome = simulate(&s.model, &s.x0, &s.sim, &mut progress);
    progress.finish();
    let wall_s = start.elapsed().as_secs_f64();
    let (traj, failure) = match outcome {
        Ok(t) => (t, None),
        Err(f) => {
            let SimFailure { error, partial } = *f;
            (partial, Some(error))
        }
    };
    if let Some(p) = &a.out {
        write_csv(p, &traj)?;
    }
    if let Some(p) = &a.flight_log {
        write_flight_log(p, &s.model, &traj)?;
    }
    if let Some(p) = &a.log {
        write_ulog(p, &traj)?;
    }
    if let Some(p) = &a.plot {
        plot(p, &format!("Simulation: {}", s.source_name), &traj)?;
        // And a picture of the flight, with the cable's shape.
        let (_, top) = super::flight_picture::write_flight_picture(
            p,
            &format!("Flight: {}", s.source_name),
            &s.model,
            &traj,
        )?;
        if top.is_none() && !a.json {
            eprintln!(
                "note: no top view: the flight has no horizontal motion (the side view says so)"
            );
        }
    }
    let summary = traj.summary(&s.model);
    let simulated = summary.simulated_s;
    let max_tension = summary.max_tension;
    if a.json {
        let mut v = serde_json::to_value(&summary)?;
        v["scenario"] = json!(s.source_name);
        v["notes"] = json!(s.notes);
        v["complete"] = json!(failure.is_none());
        v["wall_s"] = json!(wall_s);
        v["sim_s_per_wall_s"] = json!(simulated / wall_s);
        if let Some(e) = &failure {
            v["error"] = json!(e.to_string());
            // The message summarises a long state; here is all of it.
            if let Some((t, state)) = e.time_and_state() {
                v["error_t"] = json!(t);
                v["error_state"] = json!(state);
            }
        }
        println!("{}", crate::json_out::versioned(v));
    } else {
        println!(
            "scenario      {} (tether {})",
            s.source_name,
            s.model.tether.name()
        );
        println!(
            "simulated     {} s at dt = {} s, {} output rows",
            crate::human::num(simulated),
            crate::human::num(s.sim.dt),
            traj.t.len()
        );
        for e in &traj.events {
            match e {
                Event::LiftOff(t) => println!("lift-off      t = {t:.3} s"),
                Event::Touchdown(t) => println!("touchdown     t = {t:.3} s"),
            }
        }
        if traj.never_lifted_off() {
            println!(
                "never lifted  the net upward force at rest peaked at {:.4} N: the thrust never exceeded the weight plus the cable's pull",
                traj.ground_margin.unwrap_or(f64::NAN)
            );
        }
        if let Some(last) = traj.states.last() {
            println!(
                "final         x = {:.4} m, y = {:.4} m, z = {:.4} m; φ = {:.4}, θ = {:.4}, ψ = {:.4} rad",
                last[0], last[1], last[2], last[3], last[4], last[5]
            );
        }
        println!("max tension   {max_tension:.4} N");
        println!(
            "wall time     {wall_s:.3} s ({:.0} simulated s per s)",
            simulated / wall_s
        );
    }
    match failure {
        None => Ok(()),
        Some(e) => Err(anyhow::Error::new(e).context(format!(
            "simulation stopped at {} s; the rows before it were kept",
            crate::human::num(simulated)
        ))),
    }
}
