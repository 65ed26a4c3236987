//! `tetherlyap envelope slurm`: the search as Slurm job arrays. Task K of an array runs
//! `tetherlyap envelope FILE --out DIR --shard K/N`: its share of the first unfinished
//! round (the rounds are a pure function of the points, so every task agrees which that
//! is). One submission finishes at least one round; `--submit --wait` submits again until
//! the search is complete, then writes the results. The script is the library's
//! (`tetherlyap_sweep::slurm`), the same for every round.

use super::{Share, load, output, search_folder};
use crate::commands::sweep::{JobArgs, absolute, flagged_slurm};
use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;
use tetherlyap_sweep::slurm::{self, SlurmError};

/// Most submissions of one `--submit --wait` (a search takes a handful of rounds).
const MAX_SUBMISSIONS: usize = 64;

/// `tetherlyap envelope slurm`.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// Envelope file (TOML).
    file: PathBuf,
    /// Output folder, shared by the tasks [default: the file's name without .toml].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Array tasks (shards) per round.
    #[arg(long, value_name = "N", default_value_t = 100)]
    array_size: usize,
    #[command(flatten)]
    job: JobArgs,
}

/// Runs `envelope slurm`.
pub fn run(a: &SlurmArgs, quiet: bool) -> Result<()> {
    let start = Instant::now();
    let file = absolute(&a.file)?;
    let out = a.out.as_deref().map(absolute).transpose()?;
    let l = load(&file, out.as_deref())?;
    let array = a.job.array("tetherlyap-envelope", a.array_size);
    // A round has at most the dense grid's points.
    array.check(l.env.sweep.len()).map_err(flagged_slurm)?;
    let exe = std::env::current_exe().context("cannot find this program's path")?;
    let command: Vec<String> = vec![
        exe.display().to_string(),
        "envelope".into(),
        file.display().to_string(),
        "--out".into(),
        l.dir.display().to_string(),
    ];
    array.script(&command, &l.dir).map_err(flagged_slurm)?;
    for lv in &l.levels {
        crate::commands::sweep::store::prepare(&lv.dir, &lv.meta, false, None)
            .map_err(crate::commands::sweep::flagged)?;
    }
    let job = array.write(&command, &l.dir).map_err(flagged_slurm)?;
    println!(
        "wrote {} ({} array tasks per round)",
        job.display(),
        array.tasks
    );
    if !a.job.submit {
        println!(
            "each `sbatch {}` finishes at least one round of the search; submit it until `tetherlyap envelope {} --out {}` finds nothing to compute (it then writes the results), or run `envelope slurm --submit --wait`",
            job.display(),
            file.display(),
            l.dir.display()
        );
        return Ok(());
    }
    let mut last_done = usize::MAX;
    for _ in 0..MAX_SUBMISSIONS {
        let ran = search_folder(&l, Share::Nothing, None, false, true)?;
        if let Some(s) = &ran.search {
            let w = output::write(&l, s, &ran, start.elapsed().as_secs_f64())?;
            output::print(&l, s, &ran, &w);
            return Ok(());
        }
        if ran.resumed == last_done {
            bail!(
                "the last job array computed nothing ({}): see the tasks' logs in {}",
                ran.stopped.unwrap_or_default(),
                l.dir.join("slurm").display()
            );
        }
        last_done = ran.resumed;
        let id = match slurm::submit(&job, a.job.wait) {
            Ok(id) => id,
            Err(SlurmError::Sbatch {
                status,
                stderr,
                job: id,
            }) => {
                bail!(
                    "sbatch failed ({status}): {stderr}{}; the tasks' logs are in {}",
                    id.map(|i| format!(" (job {i})")).unwrap_or_default(),
                    l.dir.join("slurm").display()
                );
            }
            Err(e) => return Err(e.into()),
        };
        if !quiet {
            println!("submitted job {id} ({})", ran.stopped.unwrap_or_default());
        }
        if !a.job.wait {
            println!("submit again when it ends, for the next round (or use --wait)");
            return Ok(());
        }
    }
    bail!("the search did not end after {MAX_SUBMISSIONS} job arrays")
}
