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
    #[command(flatten)]
    job: JobArgs,
}

/// The job array's settings and its submission, shared by `sweep slurm` and
/// `envelope slurm`.
#[derive(Debug, Args)]
pub(crate) struct JobArgs {
    /// Partition (`#SBATCH --partition`) [default: the cluster's].
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit of one task, HH:MM:SS [default: the partition's].
    #[arg(long, value_name = "HH:MM:SS")]
    pub time: Option<String>,
    /// Cores per task; each task runs its points on that many threads.
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Submit the script with `sbatch` and print the job id.
    #[arg(long)]
    pub submit: bool,
    /// With --submit: wait for the array to end, then merge (an envelope: submit again
    /// until the search is complete, then write the results).
    #[arg(long, requires = "submit")]
    pub wait: bool,
}

impl JobArgs {
    /// The library's job array of `tasks` tasks named `job_name`.
    pub(crate) fn array(&self, job_name: &str, tasks: usize) -> JobArray {
        JobArray {
            job_name: job_name.into(),
            tasks,
            cpus_per_task: self.cpus_per_task,
            partition: self.partition.clone(),
            time: self.time.clone(),
        }
    }
}

/// A path made absolute (the job script runs elsewhere).
pub(crate) fn absolute(p: &Path) -> Result<PathBuf> {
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
    let array = a.job.array(
        "tetherlyap-sweep",
        a.array_size.unwrap_or(l.sweep.len().min(100)),
    );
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
    if !a.job.submit {
        println!(
            "submit it with `sbatch {}`, then `tetherlyap sweep merge {}`",
            job.display(),
            dir.display()
        );
        return Ok(());
    }
    match slurm::submit(&job, a.job.wait) {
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
            let logs = if a.job.wait {
                format!("; the tasks' logs are in {}", dir.join("slurm").display())
            } else {
                String::new()
            };
            bail!("sbatch failed ({status}): {stderr}{logs}");
        }
        Err(e) => return Err(e.into()),
    }
    if a.job.wait {
        super::merge(&super::MergeArgs {
            dir: dir.clone(),
            json: false,
        })?;
    }
    Ok(())
}
