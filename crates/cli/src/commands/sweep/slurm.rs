//! `tetherlyap sweep slurm`: a Slurm job-array script whose task K runs
//! `tetherlyap sweep --shard K/N` into the same folder; `--submit` hands it to `sbatch`,
//! `--wait` waits for the array and merges. The script is plain text: users may edit and
//! submit it themselves (`sbatch DIR/slurm/job.sh`, then `tetherlyap sweep merge DIR`).

use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::Command;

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

/// `text` quoted for a POSIX shell.
fn quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

fn absolute(p: &Path) -> Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("cannot resolve {}", p.display()))
}

/// The batch script.
fn script(a: &SlurmArgs, exe: &Path, file: &Path, dir: &Path, n: usize) -> String {
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(
        "# Written by `tetherlyap sweep slurm`: task K of the array runs shard K/N of the\n",
    );
    s.push_str("# sweep into the folder below; `tetherlyap sweep merge DIR` joins them.\n");
    s.push_str("#SBATCH --job-name=tetherlyap-sweep\n");
    s.push_str(&format!("#SBATCH --array=0-{}\n", n - 1));
    s.push_str(&format!("#SBATCH --cpus-per-task={}\n", a.cpus_per_task));
    // Quoted: sbatch reads `#SBATCH` lines as words, and a folder may have spaces.
    s.push_str(&format!(
        "#SBATCH --output=\"{}/slurm/%A_%a.out\"\n",
        dir.display()
    ));
    if let Some(p) = &a.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &a.time {
        s.push_str(&format!("#SBATCH --time={t}\n"));
    }
    s.push_str("set -euo pipefail\n");
    s.push_str(&format!(
        "exec {} sweep {} --out {} --shard \"$SLURM_ARRAY_TASK_ID/{n}\" --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" --quiet\n",
        quote(&exe.display().to_string()),
        quote(&file.display().to_string()),
        quote(&dir.display().to_string()),
    ));
    s
}

/// Runs `sweep slurm`.
pub fn run(a: &SlurmArgs) -> Result<()> {
    let l = super::load(&a.file, a.out.as_deref())?;
    if let Some(t) = &a.time {
        let ok = t
            .split([':', '-'])
            .all(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_digit()));
        if !ok {
            bail!("--time {t}: expected HH:MM:SS (or D-HH:MM:SS, MM, as sbatch reads it)");
        }
    }
    if a.cpus_per_task == 0 {
        bail!("--cpus-per-task must be at least 1");
    }
    if let Some(p) = &a.partition
        && (p.is_empty()
            || p.chars()
                .any(|c| c.is_control() || c.is_whitespace() || c == '#'))
    {
        bail!(
            "--partition {p:?}: expected a partition name (or names separated by commas), without spaces, line breaks or `#`"
        );
    }
    let n = a.array_size.unwrap_or(l.sweep.len().min(100));
    if n == 0 || n > l.sweep.len() {
        bail!(
            "--array-size {n}: expected 1 to {} (the sweep's points)",
            l.sweep.len()
        );
    }
    let dir = absolute(&l.dir)?;
    let file = absolute(&a.file)?;
    for (what, p) in [("--out", &dir), ("the sweep file", &file)] {
        let text = p.display().to_string();
        if text.chars().any(|c| c.is_control() || c == '"') {
            bail!(
                "{what} {text:?}: a path with a line break, a control character or a `\"` cannot be written into the job script; choose another"
            );
        }
    }
    super::store::prepare(&dir, &l.meta, false, None).map_err(super::flagged)?;
    let slurm_dir = dir.join("slurm");
    std::fs::create_dir_all(&slurm_dir)
        .with_context(|| format!("cannot create {}", slurm_dir.display()))?;
    let exe = std::env::current_exe().context("cannot find this program's path")?;
    let job = slurm_dir.join("job.sh");
    std::fs::write(&job, script(a, &exe, &file, &dir, n))
        .with_context(|| format!("cannot write {}", job.display()))?;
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
    let mut cmd = Command::new("sbatch");
    cmd.arg("--parsable");
    if a.wait {
        cmd.arg("--wait");
    }
    cmd.arg(&job);
    let out = cmd
        .output()
        .context("cannot run sbatch: is Slurm installed and on PATH?")?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let id = stdout
        .lines()
        .next()
        .unwrap_or("")
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_string();
    if !id.is_empty() {
        println!("submitted job {id}");
    }
    if !out.status.success() {
        bail!(
            "sbatch failed ({}): {}{}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim(),
            if a.wait {
                format!("; the tasks' logs are in {}", slurm_dir.display())
            } else {
                String::new()
            }
        );
    }
    if a.wait {
        super::merge(&super::MergeArgs {
            dir: dir.clone(),
            json: false,
        })?;
    }
    Ok(())
}
