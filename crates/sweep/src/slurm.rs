//! Slurm job arrays: a batch script whose task K runs shard K/N of a command into one
//! folder (its logs in `DIR/slurm/`), and its submission with `sbatch`. The script is plain
//! text: users may edit and submit it themselves. `sweep slurm` and `envelope slurm` write
//! theirs here.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Why a job array cannot be written or submitted.
#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    /// A setting out of range; `setting` is its name (`array_size`, `cpus_per_task`,
    /// `partition`, `time`, `out`, `command`), which a CLI shows as its flag.
    #[error("{setting} {value}: expected {expected}")]
    BadSetting {
        /// The setting's name.
        setting: &'static str,
        /// The value given, for people.
        value: String,
        /// What is expected.
        expected: String,
    },
    /// A file operation failed.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// What was being done.
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// `sbatch` could not be started.
    #[error("cannot run sbatch: is Slurm installed and on PATH? ({0})")]
    NoSbatch(std::io::Error),
    /// `sbatch` ended with an error.
    #[error("sbatch failed ({status}): {stderr}")]
    Sbatch {
        /// Its exit status.
        status: String,
        /// What it wrote to stderr.
        stderr: String,
        /// The job id, when it printed one (`--wait` prints it before the tasks end).
        job: Option<String>,
    },
}

/// `Result` with a [`SlurmError`].
pub type Result<T> = std::result::Result<T, SlurmError>;

/// A job array's settings (`#SBATCH` lines).
#[derive(Debug, Clone, PartialEq)]
pub struct JobArray {
    /// `--job-name`.
    pub job_name: String,
    /// Array tasks (shards), 1 to the number of points.
    pub tasks: usize,
    /// Cores per task; each task runs its points on that many threads.
    pub cpus_per_task: usize,
    /// Partition (`--partition`); `None`: the cluster's default.
    pub partition: Option<String>,
    /// Time limit of one task as sbatch reads it (`HH:MM:SS`, `D-HH:MM:SS`, `MM`); `None`:
    /// the partition's.
    pub time: Option<String>,
}

fn bad(
    setting: &'static str,
    value: impl std::fmt::Display,
    expected: impl Into<String>,
) -> SlurmError {
    SlurmError::BadSetting {
        setting,
        value: value.to_string(),
        expected: expected.into(),
    }
}

/// `text` quoted for a POSIX shell.
pub fn quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

impl JobArray {
    /// The settings checked against a run of `points` points.
    pub fn check(&self, points: usize) -> Result<()> {
        if let Some(t) = &self.time {
            let ok = t
                .split([':', '-'])
                .all(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_digit()));
            if !ok {
                return Err(bad(
                    "time",
                    t,
                    "HH:MM:SS (or D-HH:MM:SS, MM, as sbatch reads it)",
                ));
            }
        }
        if self.cpus_per_task == 0 {
            return Err(bad("cpus_per_task", 0, "at least 1"));
        }
        if let Some(p) = &self.partition
            && (p.is_empty()
                || p.chars()
                    .any(|c| c.is_control() || c.is_whitespace() || c == '#'))
        {
            return Err(bad(
                "partition",
                format!("{p:?}"),
                "a partition name (or names separated by commas), without spaces, line breaks or `#`",
            ));
        }
        if self.tasks == 0 || self.tasks > points {
            return Err(bad(
                "array_size",
                self.tasks,
                format!("1 to {points} (the points)"),
            ));
        }
        if self.job_name.is_empty() || self.job_name.chars().any(|c| !c.is_ascii_graphic()) {
            return Err(bad(
                "job_name",
                format!("{:?}", self.job_name),
                "printable ASCII without spaces",
            ));
        }
        Ok(())
    }

    /// The batch script: task K runs `command` followed by `--shard "K/N" --threads C
    /// --quiet`, into `dir` (absolute), with the tasks' logs in `dir/slurm/`.
    pub fn script(&self, command: &[String], dir: &Path) -> Result<String> {
        let text = dir.display().to_string();
        if text.chars().any(|c| c.is_control() || c == '"') {
            return Err(bad(
                "out",
                format!("{text:?}"),
                "a path without line breaks, control characters or `\"` (it is written into the job script)",
            ));
        }
        if let Some(arg) = command.iter().find(|a| a.chars().any(char::is_control)) {
            return Err(bad(
                "command",
                format!("{arg:?}"),
                "arguments without line breaks or control characters (they are written into the job script)",
            ));
        }
        let n = self.tasks;
        let mut s = String::from("#!/bin/bash\n");
        s.push_str(&format!(
            "# Written by tetherlyap: task K of the array runs shard K/{n} into the folder\n"
        ));
        s.push_str("# below; `tetherlyap sweep merge DIR` (or `envelope`, again) joins them.\n");
        s.push_str(&format!("#SBATCH --job-name={}\n", self.job_name));
        s.push_str(&format!("#SBATCH --array=0-{}\n", n - 1));
        s.push_str(&format!("#SBATCH --cpus-per-task={}\n", self.cpus_per_task));
        // Quoted: sbatch reads `#SBATCH` lines as words, and a folder may have spaces.
        s.push_str(&format!("#SBATCH --output=\"{text}/slurm/%A_%a.out\"\n"));
        if let Some(p) = &self.partition {
            s.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        if let Some(t) = &self.time {
            s.push_str(&format!("#SBATCH --time={t}\n"));
        }
        s.push_str("set -euo pipefail\n");
        let words: Vec<String> = command.iter().map(|a| quote(a)).collect();
        s.push_str(&format!(
            "exec {} --shard \"$SLURM_ARRAY_TASK_ID/{n}\" --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" --quiet\n",
            words.join(" ")
        ));
        Ok(s)
    }

    /// Writes the script to `dir/slurm/job.sh` and returns that path.
    pub fn write(&self, command: &[String], dir: &Path) -> Result<PathBuf> {
        let text = self.script(command, dir)?;
        let slurm_dir = dir.join("slurm");
        std::fs::create_dir_all(&slurm_dir).map_err(|source| SlurmError::Io {
            action: "create",
            path: slurm_dir.clone(),
            source,
        })?;
        let job = slurm_dir.join("job.sh");
        std::fs::write(&job, text).map_err(|source| SlurmError::Io {
            action: "write",
            path: job.clone(),
            source,
        })?;
        Ok(job)
    }
}

/// Submits `job` with `sbatch --parsable` (and `--wait`: returns when every task has
/// ended); the job id.
pub fn submit(job: &Path, wait: bool) -> Result<String> {
    let mut cmd = Command::new("sbatch");
    cmd.arg("--parsable");
    if wait {
        cmd.arg("--wait");
    }
    let out = cmd.arg(job).output().map_err(SlurmError::NoSbatch)?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    // `--parsable` prints `id` or `id;cluster`.
    let id = stdout
        .lines()
        .next()
        .unwrap_or("")
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_string();
    if !out.status.success() {
        return Err(SlurmError::Sbatch {
            status: out.status.to_string(),
            stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
            job: (!id.is_empty()).then_some(id),
        });
    }
    Ok(id)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn array(tasks: usize) -> JobArray {
        JobArray {
            job_name: "tetherlyap-sweep".into(),
            tasks,
            cpus_per_task: 2,
            partition: Some("debug".into()),
            time: Some("01:30:00".into()),
        }
    }

    /// The script read back by a shell: `bash -n` parses it, and the command's words come
    /// back as given, a quote and a space included.
    #[test]
    fn the_script_quotes_every_word_and_a_shell_reads_it_back() {
        let cmd: Vec<String> = [
            "/opt/tl bin/tetherlyap",
            "sweep",
            "it's a.toml",
            "--out",
            "/d x",
        ]
        .map(String::from)
        .to_vec();
        let s = array(4).script(&cmd, Path::new("/d x")).unwrap();
        assert!(s.contains("#SBATCH --array=0-3\n"), "{s}");
        assert!(
            s.contains("#SBATCH --output=\"/d x/slurm/%A_%a.out\"\n"),
            "{s}"
        );
        assert!(s.contains("--shard \"$SLURM_ARRAY_TASK_ID/4\""), "{s}");
        let exec = s.lines().last().unwrap();
        // The words as a shell splits them (printf instead of exec).
        let line = exec.replacen("exec ", "printf '%s\\n' ", 1);
        let out = std::process::Command::new("bash")
            .arg("-c")
            .arg(format!("SLURM_ARRAY_TASK_ID=3; {line}"))
            .output()
            .unwrap();
        let words: Vec<String> = String::from_utf8(out.stdout)
            .unwrap()
            .lines()
            .map(String::from)
            .collect();
        assert_eq!(&words[..5], &cmd[..]);
        assert_eq!(words[5..], ["--shard", "3/4", "--threads", "1", "--quiet"]);
    }

    #[test]
    fn settings_out_of_range_name_the_setting() {
        let setting = |a: JobArray, points: usize| match a.check(points) {
            Err(SlurmError::BadSetting { setting, .. }) => setting,
            other => panic!("{other:?}"),
        };
        assert_eq!(setting(array(0), 5), "array_size");
        assert_eq!(setting(array(6), 5), "array_size");
        assert!(array(5).check(5).is_ok());
        let mut a = array(2);
        a.time = Some("1h".into());
        assert_eq!(setting(a, 5), "time");
        let mut a = array(2);
        a.partition = Some("debug\n#SBATCH --x".into());
        assert_eq!(setting(a, 5), "partition");
        let mut a = array(2);
        a.cpus_per_task = 0;
        assert_eq!(setting(a, 5), "cpus_per_task");
        let e = array(2)
            .script(&["a".into()], Path::new("/d\"x"))
            .unwrap_err();
        assert!(
            matches!(e, SlurmError::BadSetting { setting: "out", .. }),
            "{e}"
        );
        let e = array(2)
            .script(&["a\nb".into()], Path::new("/d"))
            .unwrap_err();
        assert!(
            matches!(
                e,
                SlurmError::BadSetting {
                    setting: "command",
                    ..
                }
            ),
            "{e}"
        );
    }
}
