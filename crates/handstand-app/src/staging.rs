//! Outputs all or nothing. A command writes into a staging folder beside its output folder
//! and moves what it wrote into place only once the whole run has succeeded: a failed run
//! leaves the output folder exactly as it was. The output folder keeps a list of the files
//! the last run wrote (`MANIFEST`), so that a successful run removes its predecessor's
//! outputs that it did not write again (an `angles.sto` from an earlier `--sto` run), and
//! nothing else the folder holds: a user's own files, even inside a folder an output shares,
//! stay.

use crate::error::{io_error, Error};
use std::path::{Path, PathBuf};

/// The list, in the output folder, of the entries the last run wrote there.
pub const MANIFEST: &str = ".handstand-outputs";

/// A staging folder for an output folder.
pub struct Staged {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

/// Starts a run whose outputs go to `target`.
pub fn stage(target: &Path) -> Result<Staged, Error> {
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().to_string());
    let parent = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(|e| io_error(parent, "create the folder", e))?;
    let staging = parent.join(format!(".{name}.handstand-staging-{}", std::process::id()));
    if staging.exists() {
        std::fs::remove_dir_all(&staging).map_err(|e| io_error(&staging, "remove", e))?;
    }
    std::fs::create_dir_all(&staging)
        .map_err(|e| io_error(&staging, "create the staging folder", e))?;
    Ok(Staged {
        target: target.to_path_buf(),
        staging,
        committed: false,
    })
}

fn remove(path: &Path) -> Result<(), Error> {
    let result = if path.is_dir() {
        std::fs::remove_dir_all(path)
    } else {
        std::fs::remove_file(path)
    };
    match result {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io_error(path, "remove", e)),
        _ => Ok(()),
    }
}

/// Every file below `dir`, as paths relative to it with `/` separators, sorted.
fn files_below(dir: &Path) -> Result<Vec<String>, Error> {
    let mut out = Vec::new();
    let mut pending = vec![PathBuf::new()];
    while let Some(rel) = pending.pop() {
        let here = dir.join(&rel);
        for entry in std::fs::read_dir(&here).map_err(|e| io_error(&here, "read", e))? {
            let entry = entry.map_err(|e| io_error(&here, "read", e))?;
            let path = rel.join(entry.file_name());
            if entry.path().is_dir() {
                pending.push(path);
            } else {
                out.push(path.to_string_lossy().replace('\\', "/"));
            }
        }
    }
    out.sort();
    Ok(out)
}

/// A relative path from the manifest that stays inside the output folder.
fn safe(rel: &str) -> bool {
    !rel.is_empty()
        && rel != MANIFEST
        && !rel.starts_with('/')
        && !rel.split('/').any(|p| p == ".." || p.is_empty())
}

impl Staged {
    /// Where the run writes.
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// Moves the run's outputs into the output folder, removing the files the last run
    /// wrote that this one did not, and nothing else; returns the files written, relative
    /// to the output folder with `/` separators, sorted.
    pub fn commit(mut self) -> Result<Vec<String>, Error> {
        let target = self.target.clone();
        std::fs::create_dir_all(&target)
            .map_err(|e| io_error(&target, "create the output folder", e))?;
        let manifest = target.join(MANIFEST);
        let previous = std::fs::read_to_string(&manifest).unwrap_or_default();
        let written = files_below(&self.staging)?;
        for old in previous.lines().filter(|l| safe(l)) {
            if written.binary_search(&old.to_string()).is_err() {
                let path = target.join(old);
                remove(&path)?;
                // Folders the stale file leaves empty go too.
                let mut dir = path.parent();
                while let Some(d) = dir.filter(|d| *d != target) {
                    if std::fs::remove_dir(d).is_err() {
                        break;
                    }
                    dir = d.parent();
                }
            }
        }
        for rel in &written {
            let (from, to) = (self.staging.join(rel), target.join(rel));
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent)
                    .map_err(|e| io_error(parent, "create the folder", e))?;
            }
            std::fs::rename(&from, &to).map_err(|e| io_error(&to, "move into place", e))?;
        }
        std::fs::write(&manifest, written.join("\n") + "\n")
            .map_err(|e| io_error(&manifest, "write", e))?;
        self.committed = true;
        std::fs::remove_dir_all(&self.staging).map_err(|e| io_error(&self.staging, "remove", e))?;
        Ok(written)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            // A failed run: its partial outputs go, the output folder is untouched.
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commits_replace_the_last_run_and_keep_other_files() {
        let root = std::env::temp_dir().join(format!("handstand-staging-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let out = root.join("out");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("notes.txt"), "mine").unwrap();
        let run = stage(&out).unwrap();
        std::fs::write(run.dir().join("a.csv"), "1").unwrap();
        std::fs::write(run.dir().join("angles.sto"), "1").unwrap();
        assert_eq!(run.commit().unwrap(), ["a.csv", "angles.sto"]);
        assert_eq!(std::fs::read_to_string(out.join("a.csv")).unwrap(), "1");
        let run = stage(&out).unwrap();
        std::fs::write(run.dir().join("a.csv"), "2").unwrap();
        run.commit().unwrap();
        assert_eq!(std::fs::read_to_string(out.join("a.csv")).unwrap(), "2");
        assert!(
            !out.join("angles.sto").exists(),
            "the last run's stale output is gone"
        );
        assert_eq!(
            std::fs::read_to_string(out.join("notes.txt")).unwrap(),
            "mine"
        );
        // A run that fails leaves everything as it was, and no staging folder behind.
        let run = stage(&out).unwrap();
        let staging = run.dir().to_path_buf();
        std::fs::write(staging.join("a.csv"), "3").unwrap();
        drop(run);
        assert!(!staging.exists());
        assert_eq!(std::fs::read_to_string(out.join("a.csv")).unwrap(), "2");
        let _ = std::fs::remove_dir_all(&root);
    }
}
