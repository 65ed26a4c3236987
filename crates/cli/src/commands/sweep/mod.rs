//! `tetherlyap sweep`: a grid of points (the model's `sweep`), run on every core or as one
//! shard of N, resumable; `sweep merge` joins shards, `sweep slurm` writes (and submits) a
//! Slurm job array. Each point is the model's `sweep::evaluate`, so that a local run, the
//! shards and the cluster give the same numbers.

mod plot;
mod slurm;

pub(crate) use plot::short as plot_label;
pub(crate) use slurm::{JobArgs, absolute, flagged as flagged_slurm};

/// The sweep folder, from the library (`tetherlyap_sweep::store`).
pub(crate) use tetherlyap_sweep::store;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;
use store::{Meta, StoreError};
use tetherlyap_sweep::merge::{Merged, ranges};
use tetherlyap_sweep::{Compute, Status, Sweep, evaluate};

/// `tetherlyap sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Debug, Subcommand)]
enum SweepCommand {
    /// Write a Slurm job-array script for the sweep (and submit it with --submit).
    Slurm(slurm::SlurmArgs),
    /// Join a sweep folder's shards into results.csv, results.json and the plot.
    Merge(MergeArgs),
    /// Plot another quantity of a sweep folder (e.g. gamma_z, sum, max_tension).
    Plot(PlotArgs),
}

/// `tetherlyap sweep plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The sweep folder.
    dir: PathBuf,
    /// The quantity (a column of results.csv) [default: lambda1; rpm for trim,
    /// max_tension for simulate].
    #[arg(long, value_name = "Q")]
    quantity: Option<String>,
}

/// Running a sweep (all points, or one shard).
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Sweep file (TOML): a `[base]` table and `[[axis]]` tables (docs/cli/sweep.md).
    file: Option<PathBuf>,
    /// Output folder [default: the sweep file's name without .toml].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores); results do not depend on it.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Run only the points with index ≡ K (mod N), into DIR/shards/K.csv.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Discard the folder's rows from an earlier run (also of another sweep file).
    #[arg(long)]
    restart: bool,
    /// Print a JSON summary (counts and timing).
    #[arg(long)]
    json: bool,
}

/// `tetherlyap sweep merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The sweep folder (holding sweep.json and the shards).
    dir: PathBuf,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

/// Runs `sweep` and its subcommands.
pub fn run(a: &SweepArgs, quiet: bool) -> Result<()> {
    match &a.command {
        Some(SweepCommand::Slurm(s)) => slurm::run(s),
        Some(SweepCommand::Merge(m)) => merge(m),
        Some(SweepCommand::Plot(p)) => plot_quantity(p),
        None => run_points(&a.run, quiet),
    }
}

/// A checked sweep, what its points compute, and its folder's metadata.
pub(crate) struct Loaded {
    pub sweep: Sweep,
    pub compute: Box<dyn Compute>,
    pub meta: Meta,
    pub dir: PathBuf,
}

/// Reads the sweep file and sets up its computation; `out` or the default folder.
pub(crate) fn load(file: &Path, out: Option<&Path>) -> Result<Loaded> {
    let sweep = Sweep::read(file)?;
    let compute = tetherlyap_sweep::compute_for(&sweep)?;
    let meta = Meta::new(&sweep, compute.columns(), file);
    let dir = out_dir(file, out, "sweep")?;
    Ok(Loaded {
        sweep,
        compute,
        meta,
        dir,
    })
}

/// The output folder: `out`, or the file's name without `.toml` beside it (`fallback`
/// for a file without a name); a file there is refused.
pub(crate) fn out_dir(file: &Path, out: Option<&Path>, fallback: &str) -> Result<PathBuf> {
    let dir = match out {
        Some(d) => d.to_path_buf(),
        None => {
            let stem = file
                .file_stem()
                .map_or(fallback.into(), |s| s.to_string_lossy().into_owned());
            file.with_file_name(stem)
        }
    };
    if dir.is_file() {
        bail!("--out {}: is a file, not a folder", dir.display());
    }
    Ok(dir)
}

/// `K/N` as (K, N).
pub(crate) fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let parsed = s
        .split_once('/')
        .and_then(|(k, n)| Some((k.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((k, n)) if n >= 1 && k < n => Ok((k, n)),
        _ => bail!("--shard {s}: expected K/N with 0 ≤ K < N, e.g. --shard 0/4"),
    }
}

fn run_points(a: &RunArgs, quiet: bool) -> Result<()> {
    let Some(file) = &a.file else {
        bail!("give a sweep file: tetherlyap sweep SWEEP.toml (or `sweep slurm`, `sweep merge`)");
    };
    let start = Instant::now();
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    let l = load(file, a.out.as_deref())?;
    let (meta, dir) = (&l.meta, &l.dir);
    let target = match shard {
        Some((k, _)) => dir.join("shards").join(format!("{k}.csv")),
        None => dir.join("rows.csv"),
    };
    let rows = store::RowFile::open(dir, meta, &target, a.restart).map_err(flagged)?;
    if let Some((_, n)) = shard {
        let layout = dir.join("shards").join("layout.json");
        std::fs::create_dir_all(dir.join("shards"))?;
        std::fs::write(&layout, json!({ "shards": n }).to_string())?;
    }
    let (done, invalid) = (&rows.done, &rows.invalid);
    for bad in invalid {
        eprintln!("warning: {bad}: not used, the point is computed again");
    }
    for (note, points) in tetherlyap_sweep::step_notes(&l.sweep, l.compute.as_ref(), 100_000) {
        eprintln!("warning: {note} (points {})", ranges(&points));
    }
    let pending: Vec<usize> = (0..l.sweep.len())
        .filter(|i| shard.is_none_or(|(k, n)| tetherlyap_sweep::shard_of(*i, n) == k))
        .filter(|i| !done.contains_key(i))
        .collect();
    let writer = Mutex::new(rows.appender(meta)?);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let threads = pool.current_num_threads();
    let bar = progress(pending.len(), quiet || a.json);
    let failed = AtomicUsize::new(0);
    let compute_start = Instant::now();
    let written: Result<()> = pool.install(|| {
        // One point per task: points cost seconds, and a long leaf would idle the others.
        pending.par_iter().with_max_len(1).try_for_each(|&i| {
            let row = evaluate(&l.sweep, l.compute.as_ref(), i);
            if row.status == Status::Failed {
                failed.fetch_add(1, Ordering::Relaxed);
            }
            writer.lock().expect("no panic holds the lock").push(&row)?;
            bar.inc(1);
            Ok(())
        })
    });
    bar.finish_and_clear();
    written?;
    let resumed = done.len();
    // The lock released before the merge, which reads every row file.
    drop(rows);
    let compute_s = compute_start.elapsed().as_secs_f64();
    let failed_now = failed.into_inner();
    let joined = match shard {
        None => Some(merged(dir, meta)?),
        Some(_) => None,
    };
    let wall_s = start.elapsed().as_secs_f64();
    let rate = if compute_s > 0.0 {
        pending.len() as f64 / compute_s
    } else {
        0.0
    };
    if a.json {
        println!(
            "{}",
            crate::json_out::versioned(json!({
                "out": dir.display().to_string(),
                "hash": meta.hash,
                "points": meta.points,
                "shard": shard.map(|(k, n)| json!({"k": k, "n": n})),
                "computed": pending.len(),
                "resumed": resumed,
                "failed_now": failed_now,
                "failed": joined.as_ref().map(|(m, _)| m.failed.len()),
                "missing": joined.as_ref().map(|(m, _)| m.missing.len()),
                "threads": threads,
                "points_per_s": rate,
                "compute_s": compute_s,
                "wall_s": wall_s,
            }))
        );
        return Ok(());
    }
    let what = match shard {
        Some((k, n)) => format!("shard {k}/{n}: "),
        None => String::new(),
    };
    println!(
        "{what}{} points computed, {} already done, {failed_now} failed now, on {threads} thread(s) in {} s ({} points/s)",
        pending.len(),
        resumed,
        crate::human::num((compute_s * 1000.0).round() / 1000.0),
        crate::human::num((rate * 100.0).round() / 100.0),
    );
    match joined {
        Some(both) => report(dir, meta, &both),
        None => println!(
            "wrote {}; join the shards with `tetherlyap sweep merge {}`",
            target.display(),
            dir.display()
        ),
    }
    Ok(())
}

/// Prints what a merge wrote and which points failed.
fn report(dir: &Path, meta: &Meta, (m, figure): &(Merged, FigureResult)) {
    let figure = match figure {
        Ok(()) => format!(" and {}.svg/.png", plot::quantity(meta)),
        Err(why) => format!(" (no figure: {why})"),
    };
    println!(
        "wrote {}/results.csv, results.json{figure} ({} of {} points)",
        dir.display(),
        m.finished,
        meta.points
    );
    for bad in &m.invalid {
        eprintln!("warning: {bad}: not used (its point counts as missing)");
    }
    if !m.failed.is_empty() {
        eprintln!(
            "{} point(s) failed (the error column says why): {}",
            m.failed.len(),
            ranges(&m.failed.iter().map(|f| f.0).collect::<Vec<_>>())
        );
        for (i, e) in m.failed.iter().take(3) {
            eprintln!("  point {i}: {e}");
        }
    }
}

fn merge(a: &MergeArgs) -> Result<()> {
    let meta = store::read_meta(&a.dir)?;
    let both = merged(&a.dir, &meta)?;
    let m = &both.0;
    let shards: Option<usize> = std::fs::read_to_string(a.dir.join("shards").join("layout.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v["shards"].as_u64())
        .map(|n| n as usize);
    if a.json {
        println!(
            "{}",
            crate::json_out::versioned(json!({
                "out": a.dir.display().to_string(),
                "hash": meta.hash,
                "points": meta.points,
                "finished": m.finished,
                "missing": m.missing,
                "missing_ranges": ranges(&m.missing),
                "failed": m.failed.iter().map(|f| f.0).collect::<Vec<_>>(),
                "invalid_rows": m.invalid,
            }))
        );
    } else {
        report(&a.dir, &meta, &both);
    }
    if !m.missing.is_empty() {
        let rerun = match shards {
            Some(n) => {
                let mut ks: Vec<usize> = m.missing.iter().map(|i| i % n).collect();
                ks.sort();
                ks.dedup();
                let list: Vec<String> = ks.iter().map(|k| format!("--shard {k}/{n}")).collect();
                format!("; rerun {}", list.join(", "))
            }
            None => String::new(),
        };
        bail!(
            "{}: {} of {} points missing: {}{rerun}",
            a.dir.display(),
            m.missing.len(),
            meta.points,
            ranges(&m.missing)
        );
    }
    Ok(())
}

/// The figure written, or why there is none.
type FigureResult = std::result::Result<(), String>;

/// The library's merge of `dir` (results.csv, results.json), then the plot.
fn merged(dir: &Path, meta: &Meta) -> Result<(Merged, FigureResult)> {
    let m = tetherlyap_sweep::merge::merge(dir, meta)?;
    let figure = plot::plot(dir, meta, &m.rows, plot::quantity(meta))?;
    Ok((m, figure))
}

fn plot_quantity(a: &PlotArgs) -> Result<()> {
    let meta = store::read_meta(&a.dir)?;
    let (rows, invalid) = store::read_rows(&meta, &store::row_files(&a.dir))?;
    for bad in &invalid {
        eprintln!("warning: {bad}: not used");
    }
    let q = a.quantity.as_deref().unwrap_or(plot::quantity(&meta));
    match plot::plot(&a.dir, &meta, &rows, q)? {
        Ok(()) => println!(
            "wrote {}/{q}.svg and {q}.png ({} of {} points)",
            a.dir.display(),
            rows.len(),
            meta.points
        ),
        Err(why) => println!("no figure: {why}"),
    }
    Ok(())
}

/// A bar with the count and an ETA, on a terminal unless quiet.
fn progress(n: usize, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new(n as u64);
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    } else {
        bar.set_style(
            ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} points, eta {eta}")
                .expect("static template")
                .progress_chars("=> "),
        );
    }
    bar
}

/// A store error with the library's setting shown as this command's flag.
pub(crate) fn flagged(e: StoreError) -> StoreError {
    match e {
        StoreError::OtherSweep { dir, old, new, .. } => StoreError::OtherSweep {
            dir,
            old,
            new,
            restart: "--restart".into(),
        },
        other => other,
    }
}
