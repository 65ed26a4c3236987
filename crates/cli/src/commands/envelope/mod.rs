//! `tetherlyap envelope`: the boundary where a quantity crosses a level over a few axes,
//! found adaptively (the library's `tetherlyap_sweep::envelope`), on every core, as one
//! shard of N, or as Slurm job arrays (`envelope slurm`), resumable: every point is a row
//! of the folder's row files, and a search that starts again reads the points it has.

mod output;
mod slurm;

use crate::commands::sweep::store::{self, Meta, RowFile};
use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;
use tetherlyap_sweep::envelope::{Envelope, Search, search};
use tetherlyap_sweep::{Compute, Row, evaluate, shard_of};

/// `tetherlyap envelope`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct EnvelopeArgs {
    #[command(subcommand)]
    command: Option<EnvelopeCommand>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Debug, Subcommand)]
enum EnvelopeCommand {
    /// Run the search as Slurm job arrays, one per round (with --submit --wait).
    Slurm(slurm::SlurmArgs),
}

/// Running an envelope (all of it, or one shard of each round).
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Envelope file (TOML): a sweep's `[base]`, `[[axis]]` with `range` (or `values`),
    /// and `[envelope]` (docs/cli/envelope.md).
    file: Option<PathBuf>,
    /// Output folder [default: the file's name without .toml].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores); results do not depend on it.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Compute only the points with index ≡ K (mod N) of the first unfinished round,
    /// into DIR/shards/K.csv, then stop (a Slurm task's share).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Discard the folder's points from an earlier run (also of another grid).
    #[arg(long)]
    restart: bool,
    /// Print a JSON summary (counts and timing) instead of the text.
    #[arg(long)]
    json: bool,
}

/// Runs `envelope` and its subcommand.
pub fn run(a: &EnvelopeArgs, quiet: bool) -> Result<()> {
    match &a.command {
        Some(EnvelopeCommand::Slurm(s)) => slurm::run(s, quiet),
        None => run_points(&a.run, quiet),
    }
}

/// A grid of an envelope: the base (level 0) or a recheck level, with its computation and
/// its folder (`DIR`, or `DIR/recheck-K`).
pub(crate) struct Level {
    pub compute: Box<dyn Compute>,
    pub meta: Meta,
    pub dir: PathBuf,
}

/// A checked envelope, its levels, its folder's metadata.
pub(crate) struct Loaded {
    pub env: Envelope,
    /// The base grid's metadata.
    pub meta: Meta,
    /// The output folder.
    pub dir: PathBuf,
    pub file: PathBuf,
    /// Level 0 (the base) and the recheck levels.
    pub levels: Vec<Level>,
}

/// Reads the envelope file and sets up its computation; `out` or the default folder.
pub(crate) fn load(file: &Path, out: Option<&Path>) -> Result<Loaded> {
    let env = Envelope::read(file)?;
    let dir = crate::commands::sweep::out_dir(file, out, "envelope")?;
    let mut levels = Vec::new();
    for k in 0..=env.rechecks.len() {
        let grid = env.grid(k);
        let compute = tetherlyap_sweep::compute_for(grid)?;
        let columns = compute.columns();
        env.columns_of(&columns)?;
        if let Some(base) = levels.first().map(|l: &Level| &l.meta.columns)
            && *base != columns
        {
            bail!(
                "{}: envelope.recheck[{}] changes the computation's columns",
                file.display(),
                k - 1
            );
        }
        let meta = Meta::new(grid, columns, file);
        let at = if k == 0 {
            dir.clone()
        } else {
            dir.join(format!("recheck-{k}"))
        };
        levels.push(Level {
            compute,
            meta,
            dir: at,
        });
    }
    Ok(Loaded {
        env,
        meta: levels[0].meta.clone(),
        dir,
        file: file.to_path_buf(),
        levels,
    })
}

/// Why a shard stops before the search ends.
#[derive(Debug)]
struct OthersPending {
    round: usize,
    level: usize,
    missing: usize,
}

impl std::fmt::Display for OthersPending {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let recheck = if self.level > 0 {
            format!(" (recheck {})", self.level)
        } else {
            String::new()
        };
        write!(
            f,
            "round {}{recheck} waits for {} point(s) of other shards",
            self.round, self.missing
        )
    }
}

impl std::error::Error for OthersPending {}

/// What a run did.
pub(crate) struct Ran {
    /// The search, when it ended (a shard stops at a round other shards still owe).
    pub search: Option<Search>,
    /// Points computed by this run.
    pub computed: usize,
    /// Points read from the folder.
    pub resumed: usize,
    /// Seconds spent computing.
    pub compute_s: f64,
    /// Threads used.
    pub threads: usize,
    /// Where a shard stopped.
    pub stopped: Option<String>,
}

/// Which of the missing points a run computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Share {
    /// All of them, into `rows.csv`.
    All,
    /// Those of shard K of N, into `shards/K.csv`.
    Shard(usize, usize),
    /// None: the search replayed over the folder's points, to see how far it is.
    Nothing,
}

/// Replays the search over the folder's points, computing those missing that `share`
/// names, appending each to the row file as it finishes.
pub(crate) fn search_folder(
    l: &Loaded,
    share: Share,
    threads: Option<usize>,
    restart: bool,
    quiet: bool,
) -> Result<Ran> {
    // Per level: its row file (under its lock) and appender, and every row its folder
    // holds (other shards' too).
    struct Open {
        writer: Option<Mutex<store::Appender>>,
        done: BTreeMap<usize, Row>,
        _rows: Option<RowFile>,
    }
    let mut open = Vec::new();
    for lv in &l.levels {
        let target = match share {
            Share::Shard(k, _) => lv.dir.join("shards").join(format!("{k}.csv")),
            _ => lv.dir.join("rows.csv"),
        };
        let rows = match share {
            Share::Nothing => None,
            _ => Some(
                RowFile::open(&lv.dir, &lv.meta, &target, restart)
                    .map_err(crate::commands::sweep::flagged)?,
            ),
        };
        if share == Share::Nothing && !lv.dir.join("sweep.json").exists() {
            open.push(Open {
                writer: None,
                done: BTreeMap::new(),
                _rows: None,
            });
            continue;
        }
        let (all, invalid) = store::read_rows(&lv.meta, &store::row_files(&lv.dir))?;
        if share != Share::Nothing {
            for bad in &invalid {
                eprintln!("warning: {bad}: not used, the point is computed again");
            }
        }
        let done = all
            .iter()
            .map(|(i, r)| (*i, store::row_of(&lv.meta, r)))
            .collect();
        let writer = match &rows {
            Some(r) => Some(Mutex::new(r.appender(&lv.meta)?)),
            None => None,
        };
        open.push(Open {
            writer,
            done,
            _rows: rows,
        });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let nthreads = pool.current_num_threads();
    let (mut computed, mut resumed, mut compute_s) = (0, 0, 0.0);
    let columns = l.levels[0].compute.columns();
    let result = search::<anyhow::Error>(&l.env, &columns, |b| {
        let (lv, o) = (&l.levels[b.level], &open[b.level]);
        let grid = l.env.grid(b.level);
        let missing: Vec<usize> = b
            .points
            .iter()
            .copied()
            .filter(|i| !o.done.contains_key(i))
            .collect();
        let mine: Vec<usize> = match share {
            Share::All => missing.clone(),
            Share::Shard(k, n) => missing
                .iter()
                .copied()
                .filter(|i| shard_of(*i, n) == k)
                .collect(),
            Share::Nothing => Vec::new(),
        };
        resumed += b.points.len() - missing.len();
        let bar = progress(mine.len(), b.round, b.level, quiet);
        let start = Instant::now();
        let fresh: Vec<Row> = pool.install(|| {
            mine.par_iter()
                .with_max_len(1)
                .map(|&i| {
                    let row = evaluate(grid, lv.compute.as_ref(), i);
                    let w = o
                        .writer
                        .as_ref()
                        .expect("a run that computes has a row file");
                    let pushed = w.lock().expect("no panic holds the lock").push(&row);
                    bar.inc(1);
                    pushed.map(|()| row)
                })
                .collect::<std::result::Result<Vec<Row>, _>>()
        })?;
        bar.finish_and_clear();
        compute_s += start.elapsed().as_secs_f64();
        computed += fresh.len();
        if missing.len() > mine.len() {
            return Err(OthersPending {
                round: b.round,
                level: b.level,
                missing: missing.len() - mine.len(),
            }
            .into());
        }
        let mut by_index: BTreeMap<usize, Row> = fresh.into_iter().map(|r| (r.index, r)).collect();
        Ok(b.points
            .iter()
            .map(|i| by_index.remove(i).unwrap_or_else(|| o.done[i].clone()))
            .collect())
    });
    let (search, stopped) = match result {
        Ok(s) => (Some(s), None),
        Err(e) => match e.downcast_ref::<OthersPending>() {
            Some(p) => (None, Some(p.to_string())),
            None => return Err(e),
        },
    };
    Ok(Ran {
        search,
        computed,
        resumed,
        compute_s,
        threads: nthreads,
        stopped,
    })
}

fn run_points(a: &RunArgs, quiet: bool) -> Result<()> {
    let Some(file) = &a.file else {
        bail!("give an envelope file: tetherlyap envelope ENVELOPE.toml (or `envelope slurm`)");
    };
    let start = Instant::now();
    let shard = a
        .shard
        .as_deref()
        .map(crate::commands::sweep::parse_shard)
        .transpose()?;
    if a.threads == Some(0) {
        bail!("--threads 0: expected at least 1");
    }
    let l = load(file, a.out.as_deref())?;
    let share = match shard {
        Some((k, n)) => Share::Shard(k, n),
        None => Share::All,
    };
    let ran = search_folder(&l, share, a.threads, a.restart, quiet || a.json)?;
    let Some(s) = &ran.search else {
        let (k, n) = shard.expect("only a shard stops early");
        let why = ran.stopped.unwrap_or_default();
        println!(
            "shard {k}/{n}: {} points computed, {} read; {why}: run the other shards, then again",
            ran.computed, ran.resumed
        );
        return Ok(());
    };
    if shard.is_some() && !a.json {
        println!(
            "shard {}: the search is complete ({} points computed here); `tetherlyap envelope {} --out {}` writes the results",
            a.shard.as_deref().unwrap_or(""),
            ran.computed,
            file.display(),
            l.dir.display()
        );
        return Ok(());
    }
    let written = output::write(&l, s, &ran, start.elapsed().as_secs_f64())?;
    if a.json {
        println!("{}", serde_json::to_string(&written.summary)?);
    } else {
        output::print(&l, s, &ran, &written);
    }
    Ok(())
}

/// A bar for one round's points, on a terminal unless quiet.
fn progress(n: usize, round: usize, level: usize, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new(n as u64);
    if quiet || n == 0 || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    } else {
        bar.set_style(
            ProgressStyle::with_template(&format!(
                "envelope round {round}{} [{{bar:40}}] {{pos}}/{{len}} points, eta {{eta}}",
                if level > 0 {
                    format!(", recheck {level}")
                } else {
                    String::new()
                }
            ))
            .expect("static template")
            .progress_chars("=> "),
        );
    }
    bar
}
