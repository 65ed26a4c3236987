//! `tetherlyap sweep slurm`: a Slurm job-array script (the library's
//! `tetherlyap_sweep::slurm`) whose task K runs `tetherlyap sweep --shard K/N` into the
//! same folder; `--submit` hands it to `sbatch`, `--wait` waits for the array and merges.
//! Users may edit and submit the script themselves (`sbatch DIR/slurm/job.sh`, then
//! `tetherlyap sweep merge DIR`).

use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::{Path, PathBuf};
use tetherlyap_sweep::slurm::{self, JobArray, SlurmError};

/// `tetherlyap sweep slurm`.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// Sweep file (TOML).
    file: PathBuf,
    /// Output folder, shared by the tasks [default: the sweep file's name without .toml].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Array tasks (shards) [default: the number of points, at most 100].
    #[arg(long, value_name = "N")]
    array_size: Option<usize>,
    /// Partition (`#SBATCH --partition`) [default: the cluster's].
    #[arg(long, value_name = "P")]
    partition: Option<String>,
    /// Time limit of one task, HH:MM:SS [default: the partition's].
    #[arg(long, value_name = "HH:MM:SS")]
    time: Option<String>,
    /// Cores per task; each task runs its points on that many threads.
    #[arg(long, value_name = "C", default_value_t = 1)]
    cpus_per_task: usize,
    /// Submit the script with `sbatch` and print the job id.
    #[arg(long)]
    submit: bool,
    /// With --submit: wait for every task to end (`sbatch --wait`), then merge.
    #[arg(long, requires = "submit")]
    wait: bool,
}

fn absolute(p: &Path) -> Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("cannot resolve {}", p.display()))
}

/// A library Slurm error with its setting shown as this command's flag.
pub(crate) fn flagged(e: SlurmError) -> anyhow::Error {
    match e {
        SlurmError::BadSetting {
            setting,
            value,
            expected,
        } => {
            let flag = match setting {
                "out" => "--out".to_string(),
                "command" => "the input file's path".to_string(),
                s => format!("--{}", s.replace('_', "-")),
            };
            anyhow::anyhow!("{flag} {value}: expected {expected}")
        }
        other => other.into(),
    }
}

/// Runs `sweep slurm`.
pub fn run(a: &SlurmArgs) -> Result<()> {
    let l = super::load(&a.file, a.out.as_deref())?;
    let array = JobArray {
        job_name: "tetherlyap-sweep".into(),
        tasks: a.array_size.unwrap_or(l.sweep.len().min(100)),
        cpus_per_task: a.cpus_per_task,
        partition: a.partition.clone(),
        time: a.time.clone(),
    };
    array.check(l.sweep.len()).map_err(flagged)?;
    let dir = absolute(&l.dir)?;
    let file = absolute(&a.file)?;
    let exe = std::env::current_exe().context("cannot find this program's path")?;
    let command: Vec<String> = vec![
        exe.display().to_string(),
        "sweep".into(),
        file.display().to_string(),
        "--out".into(),
        dir.display().to_string(),
    ];
    // Checked before the folder is prepared: a path the script cannot hold changes nothing.
    array.script(&command, &dir).map_err(flagged)?;
    super::store::prepare(&dir, &l.meta, false, None).map_err(super::flagged)?;
    let job = array.write(&command, &dir).map_err(flagged)?;
    let n = array.tasks;
    println!(
        "wrote {} ({n} array tasks for {} points)",
        job.display(),
        l.sweep.len()
    );
    if !a.submit {
        println!(
            "submit it with `sbatch {}`, then `tetherlyap sweep merge {}`",
            job.display(),
            dir.display()
        );
        return Ok(());
    }
    match slurm::submit(&job, a.wait) {
        Ok(id) => {
            if !id.is_empty() {
                println!("submitted job {id}");
            }
        }
        Err(SlurmError::Sbatch {
            status,
            stderr,
            job: id,
        }) => {
            if let Some(id) = id {
                println!("submitted job {id}");
            }
            let logs = if a.wait {
                format!("; the tasks' logs are in {}", dir.join("slurm").display())
            } else {
                String::new()
            };
            bail!("sbatch failed ({status}): {stderr}{logs}");
        }
        Err(e) => return Err(e.into()),
    }
    if a.wait {
        super::merge(&super::MergeArgs {
            dir: dir.clone(),
            json: false,
        })?;
    }
    Ok(())
}
