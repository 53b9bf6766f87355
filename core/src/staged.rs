//! Output folders written in full or not at all, and output paths checked before the work.
//!
//! A run writes into `OUT.staging`; only when it has finished is the staging folder renamed to
//! `OUT`. A run that fails (or is dropped) removes its staging folder, so a failure leaves
//! nothing, and a finished `OUT` never mixes files of two runs.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::{DataError, Result};

/// `DIR/NAME.SUFFIX` beside `DIR/NAME`.
pub fn sibling_path(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".{suffix}"));
    path.with_file_name(name)
}

/// An output folder being written (see the module docs).
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Starts a run that will write the folder `target`. `target` must be absent or an empty
    /// folder; one that holds files (another run's) is refused unless `overwrite`, and is
    /// then replaced when the run finishes. A staging folder left by a killed run is removed.
    pub fn begin(target: impl AsRef<Path>, overwrite: bool) -> Result<Self> {
        let target = target.as_ref().to_path_buf();
        if target.file_name().is_none() {
            return Err(invalid_out(&target, "has no folder name"));
        }
        if target.exists() {
            if !target.is_dir() {
                return Err(invalid_out(&target, "is a file, not a folder"));
            }
            let entries = entry_names(&target)?;
            if !entries.is_empty() && !overwrite {
                return Err(invalid_out(
                    &target,
                    &format!(
                        "holds another run's files ({} entries, e.g. `{}`): choose an empty \
                         folder, or give --overwrite to replace them",
                        entries.len(),
                        entries[0]
                    ),
                ));
            }
        }
        let staging = sibling_path(&target, "staging");
        if staging.exists() {
            fs::remove_dir_all(&staging).map_err(|e| DataError::io(&staging, e))?;
        }
        fs::create_dir_all(&staging).map_err(|e| DataError::io(&staging, e))?;
        Ok(Self {
            target,
            staging,
            committed: false,
        })
    }

    /// Where the run writes until `commit`.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The folder the run writes (its path once committed).
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Moves the finished run into place, replacing what `begin` accepted there.
    pub fn commit(mut self) -> Result<PathBuf> {
        if self.target.exists() {
            fs::remove_dir_all(&self.target).map_err(|e| DataError::io(&self.target, e))?;
        }
        fs::rename(&self.staging, &self.target).map_err(|e| DataError::io(&self.target, e))?;
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed && self.staging.exists() {
            // Best effort: the error that stopped the run matters more.
            if let Err(e) = fs::remove_dir_all(&self.staging) {
                tracing::warn!(dir = %self.staging.display(), error = %e, "could not remove leftovers");
            }
        }
    }
}

/// Checks, before any work, that a file can be written at `path`: not a folder, and its
/// folder exists and takes new files. Errors name `flag` (e.g. `--json`) and the path.
pub fn check_output_file(flag: &str, path: &Path) -> Result<()> {
    let fail = |why: String| {
        Err(DataError::invalid(
            flag,
            format!("cannot write {}: {why}", path.display()),
        ))
    };
    if path.is_dir() {
        return fail("it is a folder".into());
    }
    let Some(name) = path.file_name() else {
        return fail("it has no file name".into());
    };
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return fail(format!("its folder {} does not exist", parent.display()));
    }
    let probe = parent.join(format!(
        ".{}.probe-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    match fs::File::create(&probe) {
        Ok(_) => {
            let _ = fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => fail(format!("its folder does not take new files ({e})")),
    }
}

fn invalid_out(target: &Path, why: &str) -> DataError {
    DataError::invalid("--out", format!("{} {why}", target.display()))
}

fn entry_names(dir: &Path) -> Result<Vec<String>> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .map_err(|e| DataError::io(dir, e))?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<std::io::Result<_>>()
        .map_err(|e| DataError::io(dir, e))?;
    names.sort();
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_finished_run_replaces_only_when_allowed() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let run = StagedDir::begin(&out, false).unwrap();
        fs::write(run.path().join("report.json"), "1").unwrap();
        assert!(!out.exists(), "nothing appears before the commit");
        run.commit().unwrap();
        assert_eq!(fs::read_to_string(out.join("report.json")).unwrap(), "1");

        let err = StagedDir::begin(&out, false).unwrap_err().to_string();
        assert!(
            err.contains("--out") && err.contains("report.json") && err.contains("--overwrite"),
            "{err}"
        );
        let run = StagedDir::begin(&out, true).unwrap();
        fs::write(run.path().join("other.md"), "2").unwrap();
        run.commit().unwrap();
        assert_eq!(entry_names(&out).unwrap(), vec!["other.md".to_string()]);
    }

    #[test]
    fn a_failed_run_leaves_nothing_and_keeps_the_old_output() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("old.json"), "old").unwrap();
        {
            let run = StagedDir::begin(&out, true).unwrap();
            fs::write(run.path().join("half.json"), "x").unwrap();
        }
        assert_eq!(entry_names(dir.path()).unwrap(), vec!["out".to_string()]);
        assert_eq!(entry_names(&out).unwrap(), vec!["old.json".to_string()]);
    }

    #[test]
    fn output_files_are_checked_before_the_work() {
        let dir = tempfile::tempdir().unwrap();
        assert!(check_output_file("--json", &dir.path().join("r.json")).is_ok());
        let err = check_output_file("--json", &dir.path().join("no/r.json"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("--json") && err.contains("does not exist"),
            "{err}"
        );
        let err = check_output_file("--chart", dir.path())
            .unwrap_err()
            .to_string();
        assert!(err.contains("is a folder"), "{err}");
        assert_eq!(entry_names(dir.path()).unwrap(), Vec::<String>::new());
    }
}
