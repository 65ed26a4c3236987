//! Output paths checked before the work: a known extension and a writable folder, so that
//! a long run never fails at the end for want of somewhere to write.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};

/// Checks that `path` can be written as a file of one of the extensions `exts` (lower
/// case, without the dot); `flag` names the option in the message.
pub fn check_file(path: &Path, exts: &[&str], flag: &str) -> Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !ext.as_deref().is_some_and(|e| exts.contains(&e)) {
        bail!(
            "{flag} {}: the file must end in {}",
            path.display(),
            exts.iter()
                .map(|e| format!(".{e}"))
                .collect::<Vec<_>>()
                .join(" or ")
        );
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        bail!(
            "{flag} {}: the folder {} does not exist",
            path.display(),
            parent.display()
        );
    }
    writable(parent).with_context(|| format!("{flag} {}", path.display()))
}

/// An output folder written whole or not at all: the files go into a sibling
/// `NAME.partial-PID` folder, which [`Staged::publish`] moves into place (replacing an
/// earlier run's folder), so that an interrupted run never leaves old and new files mixed
/// and an unfinished folder is recognisable by its name.
#[derive(Debug)]
pub struct Staged {
    target: PathBuf,
    staging: PathBuf,
}

impl Staged {
    /// Checks that `target` can be made (its parent writable, not an existing file) before
    /// any work; `flag` names the option in messages. Nothing is created yet.
    pub fn check(target: &Path, flag: &str) -> Result<Staged> {
        if target.exists() && !target.is_dir() {
            bail!("{flag} {}: exists and is not a folder", target.display());
        }
        let parent = parent_of(target);
        std::fs::create_dir_all(&parent).with_context(|| {
            format!(
                "{flag} {}: cannot create the folder {}",
                target.display(),
                parent.display()
            )
        })?;
        writable(&parent).with_context(|| format!("{flag} {}", target.display()))?;
        Ok(Staged {
            target: target.to_path_buf(),
            staging: sibling(target, "partial"),
        })
    }

    /// Creates the (empty) staging folder and returns it: write everything there.
    pub fn begin(&self) -> Result<&Path> {
        if self.staging.exists() {
            std::fs::remove_dir_all(&self.staging)
                .with_context(|| format!("cannot clear {}", self.staging.display()))?;
        }
        std::fs::create_dir_all(&self.staging)
            .with_context(|| format!("cannot create {}", self.staging.display()))?;
        Ok(&self.staging)
    }

    /// Moves the finished staging folder to the target, replacing an earlier run's.
    pub fn publish(&self) -> Result<()> {
        let old = sibling(&self.target, "old");
        if self.target.exists() {
            std::fs::rename(&self.target, &old).with_context(|| {
                format!("cannot move the earlier {} aside", self.target.display())
            })?;
        }
        std::fs::rename(&self.staging, &self.target).with_context(|| {
            format!(
                "cannot move {} to {}",
                self.staging.display(),
                self.target.display()
            )
        })?;
        if old.exists() {
            let _ = std::fs::remove_dir_all(&old);
        }
        Ok(())
    }

    /// The folder the results end up in.
    pub fn target(&self) -> &Path {
        &self.target
    }
}

/// The folder holding `path` (`.` for a bare name).
fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// `path` with its last component suffixed `.TAG-PID` (a sibling folder).
fn sibling(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!("{name}.{tag}-{}", std::process::id()))
}

/// Whether a file can be created in `dir` (tried, then removed).
fn writable(dir: &Path) -> Result<()> {
    let probe = dir.join(format!(".tetherlyap-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("the folder {} is not writable", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}
