//! Output paths checked before the work: a known extension and a writable folder, so that
//! a long run never fails at the end for want of somewhere to write.

use anyhow::{Context, Result, bail};
use std::path::Path;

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

/// Creates the folder `dir` (and its parents) if needed and checks that it is writable;
/// `flag` names the option in the message.
pub fn check_dir(dir: &Path, flag: &str) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{flag} {}: cannot create the folder", dir.display()))?;
    writable(dir).with_context(|| format!("{flag} {}", dir.display()))
}

/// Whether a file can be created in `dir` (tried, then removed).
fn writable(dir: &Path) -> Result<()> {
    let probe = dir.join(format!(".tetherlyap-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("the folder {} is not writable", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}
