//! `tetherlyap flightlog`: stability from a logged flight (PX4 ULog or CSV), per phase and
//! channel — the maximal exponent of each channel's series (Rosenstein, automatic
//! settings) and its standard deviation (the paper's Fig. 23) — with plots.

use crate::output_path::Staged;
use crate::table::read_columns_warning;
use anyhow::{Context, Result, bail};
use clap::Args;
use serde_json::{Value, json};
use std::path::PathBuf;
use std::time::Instant;
use tetherlyap_flightlog::{
    CHANNELS, ChannelStability, FlightLog, FlightLogError, MIN_PHASE_SAMPLES, detect_phases,
    phase_stability,
};
use tetherlyap_flightlog::{LogFormat, dataflash, flights, log_start, longest, tlog, ulog};
use tetherlyap_model::scenario::Phase;

mod outputs;

/// Arguments of `flightlog`.
#[derive(Debug, Args)]
pub struct FlightlogArgs {
    /// The log: PX4 ULog, ArduPilot DataFlash, MAVLink telemetry (told by their content)
    /// or CSV with a header line.
    file: PathBuf,
    /// A phase as NAME=T0:T1 in seconds from the log's start (repeatable); default one
    /// phase `all`.
    #[arg(long = "phase", value_name = "NAME=T0:T1")]
    phases: Vec<String>,
    /// Find takeoff, hover and landing in the altitude profile (besides any --phase).
    #[arg(long)]
    detect_phases: bool,
    /// Read a truncated or corrupt ULog up to the damage instead of failing.
    #[arg(long)]
    allow_truncated: bool,
    /// CSV: leave out rows with a NaN or infinite cell (counted and reported) instead of
    /// refusing the file; the rest must then be resampled with --dt.
    #[arg(long)]
    drop_non_finite: bool,
    /// Resampling step (s); default: the median step of the position (ULog) or the CSV's
    /// own step (which must then be even).
    #[arg(long)]
    dt: Option<f64>,
    /// Largest gap between samples (s) that resampling bridges by interpolation; default 50
    /// median steps and at least 1 s. A longer gap ends a flight of a binary log (see
    /// --flight) and is an error in a CSV.
    #[arg(long, value_name = "S")]
    max_gap: Option<f64>,
    /// CSV: time column (s).
    #[arg(long, default_value = "t")]
    time_column: String,
    /// CSV: channel columns, in the order x, y, z, phi, theta, psi.
    #[arg(long, value_delimiter = ',', default_value = "x,y,z,phi,theta,psi")]
    columns: Vec<String>,
    /// Which flight of a log that holds several (spans split by a restart of the
    /// autopilot or a gap longer than --max-gap), numbered from 1 in time order, or `all`
    /// (each analysed in turn); default the longest.
    #[arg(long, value_name = "N|all")]
    flight: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Write plots (responses, divergence curves, standard deviations), the resampled log
    /// and the results here.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

fn parse_phase(s: &str) -> Result<Phase> {
    let (name, range) = s
        .split_once('=')
        .with_context(|| format!("--phase `{s}`: expected NAME=T0:T1"))?;
    let (a, b) = range
        .split_once(':')
        .with_context(|| format!("--phase `{s}`: expected NAME=T0:T1"))?;
    let (a, b): (f64, f64) = (
        a.trim()
            .parse()
            .with_context(|| format!("--phase `{s}`: `{a}` is not a number"))?,
        b.trim()
            .parse()
            .with_context(|| format!("--phase `{s}`: `{b}` is not a number"))?,
    );
    if b.is_nan() || a.is_nan() || b <= a {
        bail!("--phase `{s}`: the end must come after the start");
    }
    Ok(Phase {
        name: name.trim().to_string(),
        start: a,
        end: b,
    })
}

/// A loaded log: the grid, where its times start, and any damage.
struct Loaded {
    log: FlightLog,
    origin: f64,
    damage: Option<ulog::Damage>,
    /// Damaged records skipped.
    skipped: Vec<ulog::Damage>,
    /// Samples dropped for NaN or infinite values.
    non_finite: usize,
    format: &'static str,
    /// The log's flights (start and end from its first sample, s; samples), and the one
    /// analysed (from 1); none for CSV.
    flights: Vec<(f64, f64, usize)>,
    flight: Option<usize>,
}

/// `--flight`: `None` (the longest), `Some(None)` for `all`, `Some(Some(n))`.
fn flight_choice(a: &FlightlogArgs) -> Result<Option<Option<usize>>> {
    match a.flight.as_deref() {
        None => Ok(None),
        Some("all") => Ok(Some(None)),
        Some(v) => match v.parse::<usize>() {
            Ok(0) => bail!("--flight: flights are numbered from 1"),
            Ok(n) => Ok(Some(Some(n))),
            Err(_) => bail!("--flight `{v}`: expected a flight's number (from 1) or `all`"),
        },
    }
}

fn load(a: &FlightlogArgs) -> Result<Vec<Loaded>> {
    let shown = a.file.display().to_string();
    if let Some(dt) = a.dt
        && (dt.is_nan() || dt <= 0.0)
    {
        bail!("--dt must be a positive step in seconds, got {dt}");
    }
    if let Some(g) = a.max_gap
        && (g.is_nan() || g <= 0.0)
    {
        bail!("--max-gap must be a positive time in seconds, got {g}");
    }
    let kind = LogFormat::detect(&a.file);
    if kind != LogFormat::Csv {
        let (f, format) = if kind == LogFormat::Ulog {
            (ulog::read(&a.file)?, "ulog")
        } else if kind == LogFormat::Tlog {
            let t = tlog::read_flight(&a.file)?;
            let v = t.vehicle.map_or(String::new(), |(s, c)| {
                format!(" of system {s}, component {c}")
            });
            eprintln!(
                "note: {shown}: MAVLink telemetry{v}; position from {}, attitude from {}{}",
                t.position_from,
                t.attitude_from,
                if t.bad_crc > 0 {
                    format!("; {} frames failed their CRC and were skipped", t.bad_crc)
                } else {
                    String::new()
                }
            );
            (t.samples, "tlog")
        } else {
            let d = dataflash::read_flight(&a.file)?;
            let core = d
                .core
                .as_ref()
                .map_or(String::new(), |(c, why)| format!(" core {c} ({why})"));
            eprintln!(
                "note: {shown}: DataFlash; position from {}{core}, attitude from {}{}",
                d.ekf,
                d.attitude_from,
                d.tether.as_ref().map_or(String::new(), |t| format!(
                    "; {} TETH records",
                    t.records.len()
                ))
            );
            if let Some(end) = &d.end {
                eprintln!(
                    "note: {shown}: {} (at byte {}), dropped",
                    end.what, end.offset
                );
            }
            (d.samples, "dataflash")
        };
        if let Some(first) = f.skipped.first() {
            // A DataFlash log resynchronises on the next record as pymavlink does, and says
            // so; a ULog record skipped is damage that needs --allow-truncated.
            if !a.allow_truncated && kind == LogFormat::Ulog {
                bail!(
                    "{shown}: {} damaged record(s), the first: {}; --allow-truncated skips them and reads on",
                    f.skipped.len(),
                    first.what
                );
            }
            for d in f.skipped.iter().take(5) {
                eprintln!("warning: {shown}: byte {}: {}", d.offset, d.what);
            }
            if f.skipped.len() > 5 {
                eprintln!("warning: {shown}: and {} more", f.skipped.len() - 5);
            }
        }
        if f.non_finite > 0 {
            eprintln!(
                "warning: {shown}: {} position or attitude sample(s) with NaN or infinite values dropped",
                f.non_finite
            );
        }
        if let Some(d) = &f.damage {
            if !a.allow_truncated {
                bail!(
                    "{shown}: {} ({} of {} bytes read); --allow-truncated uses the data before it",
                    d.what,
                    d.offset,
                    f.bytes
                );
            }
            eprintln!(
                "warning: {shown}: {}; using the data before byte {}",
                d.what, d.offset
            );
        }
        let all = flights(&f, a.max_gap);
        let first = log_start(&f);
        let listed: Vec<(f64, f64, usize)> = all
            .iter()
            .map(|x| (x.start - first, x.end - first, x.samples))
            .collect();
        let list = || {
            listed
                .iter()
                .enumerate()
                .map(|(i, (s, e, n))| {
                    format!("  {}: {s:.3}–{e:.3} s ({:.3} s, {n} samples)", i + 1, e - s)
                })
                .collect::<Vec<_>>()
                .join("\n")
        };
        let chosen = match flight_choice(a)? {
            Some(None) => None,
            Some(Some(n)) if n > all.len() => bail!(
                "--flight {n}: {shown} holds {} flight(s){}{}",
                all.len(),
                if all.is_empty() { "" } else { ":\n" },
                list()
            ),
            Some(Some(n)) => Some(n),
            None => longest(&all),
        };
        let every = a.flight.as_deref() == Some("all");
        if all.len() > 1 || every {
            let which = match chosen {
                Some(n) => format!("analysing flight {n} (--flight N or all chooses)"),
                None => "analysing each".to_string(),
            };
            eprintln!(
                "note: {shown}: {} flight(s) (from the log's first sample); {which}:\n{}",
                all.len(),
                list()
            );
        }
        let picks: Vec<Option<usize>> = if every && !all.is_empty() {
            (1..=all.len()).map(Some).collect()
        } else {
            vec![chosen]
        };
        let mut out = Vec::new();
        for pick in picks {
            let (log, origin) = match pick {
                Some(n) => FlightLog::from_flight(&f, &all[n - 1], a.dt, a.max_gap),
                None => FlightLog::from_ulog(&f, a.dt, a.max_gap),
            }
            .with_context(|| shown.clone())?;
            out.push(Loaded {
                log,
                origin,
                damage: f.damage.clone(),
                skipped: f.skipped.clone(),
                non_finite: f.non_finite,
                format,
                flights: listed.clone(),
                flight: pick,
            });
        }
        return Ok(out);
    }
    if a.columns.len() != 6 {
        bail!(
            "--columns: expected 6 names (x, y, z, phi, theta, psi), got {}",
            a.columns.len()
        );
    }
    let mut names: Vec<&str> = vec![&a.time_column];
    names.extend(a.columns.iter().map(String::as_str));
    let read = read_columns_warning(&a.file, &names, a.drop_non_finite)?;
    let cols = read.cols;
    let channels: [&[f64]; 6] = std::array::from_fn(|c| cols[c + 1].as_slice());
    let log = match FlightLog::from_columns(&cols[0], channels, a.dt, a.max_gap) {
        Err(FlightLogError::Uneven) => bail!(
            "{shown}: column `{}` is not evenly sampled; give --dt to resample",
            a.time_column
        ),
        other => other.with_context(|| shown.clone())?,
    };
    Ok(vec![Loaded {
        log,
        origin: 0.0,
        damage: None,
        skipped: Vec::new(),
        non_finite: read.dropped.len(),
        format: "csv",
        flights: Vec::new(),
        flight: None,
    }])
}

/// Why an estimate should not be believed, for the text output ("" when it can be): the
/// library's rule and words.
fn caution(c: &ChannelStability) -> String {
    let why: Vec<String> = c
        .unreliable_because()
        .iter()
        .map(ToString::to_string)
        .collect();
    if why.is_empty() {
        String::new()
    } else {
        format!("  UNRELIABLE ({})", why.join("; "))
    }
}

fn channel_json(c: &ChannelStability, dt: f64) -> Value {
    match &c.estimate {
        // The settings run and the divergence fit's own records, with the channel's.
        Ok((s, d)) => crate::json_out::merge(&[
            s,
            d,
            &json!({
                "lyapunov": d.per_sample / dt, "std": c.std, "samples": c.samples,
                "noise_like": c.noise_like, "reliable": c.reliable,
                "periodic": c.periodicity.periodic, "line_share": c.periodicity.line_share,
            }),
        ]),
        Err(e) => {
            json!({"lyapunov": Value::Null, "std": c.std, "samples": c.samples, "error": e.to_string(),
                   "reliable": false, "periodic": c.periodicity.periodic, "line_share": c.periodicity.line_share})
        }
    }
}

/// Runs `flightlog`.
pub fn run(a: &FlightlogArgs) -> Result<()> {
    let start = Instant::now();
    // Written whole into a sibling folder, moved into place when done.
    let staged = a
        .out
        .as_deref()
        .map(|d| Staged::check(d, "--out"))
        .transpose()?;
    let loads = load(a)?;
    if loads.len() > 1 {
        if staged.is_some() {
            bail!("--out writes one flight's results: give --flight N with it, not all");
        }
        let mut each = Vec::new();
        for loaded in &loads {
            let summary = analyse(a, loaded, start, None)?;
            if !a.json {
                println!("\n== flight {} ==", loaded.flight.unwrap_or(1));
            }
            each.push(summary);
        }
        if a.json {
            let first = &loads[0];
            println!(
                "{}",
                crate::json_out::versioned(json!({
                    "source": a.file.display().to_string(), "format": first.format,
                    "flights": flights_json(first), "flight": "all", "analyses": each,
                    "wall_s": start.elapsed().as_secs_f64(),
                }))
            );
        }
        return Ok(());
    }
    analyse(a, &loads[0], start, staged.as_ref()).map(|_| ())
}

/// The flights' list in `--json`.
fn flights_json(loaded: &Loaded) -> Vec<Value> {
    loaded
        .flights
        .iter()
        .map(|(s, e, n)| json!({"start": s, "end": e, "duration": e - s, "samples": n}))
        .collect()
}

/// Analyses one loaded flight: prints its text (unless `--json`, where the summary is
/// printed for a single flight, returned for `all`) and writes `--out`.
fn analyse(
    a: &FlightlogArgs,
    loaded: &Loaded,
    start: Instant,
    staged: Option<&Staged>,
) -> Result<Value> {
    let single = a.flight.as_deref() != Some("all") || loaded.flights.len() <= 1;
    let log = &loaded.log;
    let dt = log.dt();
    let (t0, t1) = (log.t[0], log.t[log.t.len() - 1]);
    let mut phases = a
        .phases
        .iter()
        .map(|p| parse_phase(p))
        .collect::<Result<Vec<_>>>()?;
    let mut detection = Value::Null;
    if a.detect_phases {
        match detect_phases(&log.t, &log.channels[2]) {
            Ok(found) => phases.extend(found),
            Err(why) => {
                eprintln!("warning: {}: no phases detected: {why}", a.file.display());
                detection = json!(why.to_string());
            }
        }
    }
    if phases.is_empty() {
        phases.push(Phase {
            name: "all".into(),
            start: t0,
            end: t1,
        });
    }
    // The library's rule (at least MIN_PHASE_SAMPLES samples), named as this flag.
    let results = phase_stability(log, &phases).map_err(|e| {
        anyhow::anyhow!(
            "--phase {}={}:{}: {} samples of the log ({:.3}–{:.3} s) fall in it; at least {MIN_PHASE_SAMPLES} are needed",
            e.name,
            e.start,
            e.end,
            e.samples,
            e.log_start,
            e.log_end
        )
    })?;
    let phase_json: Vec<Value> = phases
        .iter()
        .zip(&results)
        .map(|(p, r)| {
            let channels: serde_json::Map<String, Value> = CHANNELS
                .iter()
                .zip(r)
                .map(|(k, c)| (k.to_string(), channel_json(c, dt)))
                .collect();
            json!({"name": p.name, "start": p.start, "end": p.end, "channels": channels})
        })
        .collect();
    let summary = crate::json_out::versioned(json!({
        "source": a.file.display().to_string(), "format": loaded.format, "start": t0, "end": t1,
        "samples": log.t.len(), "dt": dt, "time_origin": loaded.origin,
        "damage": loaded.damage.as_ref().map(|d| json!({"offset": d.offset, "what": d.what})),
        "skipped": loaded.skipped.iter().map(|d| json!({"offset": d.offset, "what": d.what})).collect::<Vec<_>>(),
        "non_finite_dropped": loaded.non_finite,
        "flights": flights_json(loaded),
        "flight": loaded.flight,
        "phase_detection_failed": detection, "phases": phase_json,
        "wall_s": start.elapsed().as_secs_f64(),
    }));
    if let Some(staged) = staged {
        outputs::write_outputs(staged.begin()?, &a.file, log, &phases, &results, &summary)?;
        staged.publish()?;
    }
    if a.json {
        if single {
            println!("{summary}");
        }
        return Ok(summary);
    }
    println!(
        "log           {} ({}, {} samples, {t0:.3}–{t1:.3} s, dt = {dt:.6} s)",
        a.file.display(),
        loaded.format,
        log.t.len()
    );
    for (p, r) in phases.iter().zip(&results) {
        println!("\n[{}] {:.3}–{:.3} s", p.name, p.start, p.end);
        for (k, (key, c)) in CHANNELS.iter().zip(r).enumerate() {
            // Positions in m, attitude angles in rad.
            let unit = if k < 3 { "m" } else { "rad" };
            let std = format!("std = {:>9.5} {unit:<3}", c.std);
            match &c.estimate {
                Ok((s, d)) => println!(
                    "  {key:>6}  λ = {:>10.5} 1/s   {std}   (m = {}, lag = {}, R² = {:.3}){}",
                    d.per_sample / dt,
                    s.dim,
                    s.lag,
                    d.r2,
                    caution(c)
                ),
                Err(e) => println!("  {key:>6}  λ = {:>10} 1/s   {std}   ({e})", "—"),
            }
        }
    }
    if let Some(dir) = &a.out {
        println!("\nwrote {}", dir.display());
    }
    Ok(summary)
}
