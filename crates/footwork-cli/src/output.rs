//! Output directories that appear whole or not at all: everything is written into a
//! temporary directory beside the target, which is renamed onto the target at the end.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use crate::CliError;

/// A directory being written. [`StagedDir::commit`] renames it onto the target; dropping it
/// without committing removes it.
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Creates the staging directory `.<name>.tmp-<pid>` beside `target` (creating the parent
    /// if needed). Fails with a clear message if the place is not writable.
    pub fn create(target: &Path) -> Result<Self, CliError> {
        let name = target
            .file_name()
            .ok_or_else(|| {
                CliError::usage(format!(
                    "output directory `{}` has no name",
                    target.display()
                ))
            })?
            .to_string_lossy()
            .to_string();
        if target.exists() && !target.is_dir() {
            return Err(CliError::io(
                target,
                "cannot write output directory",
                io::Error::other("it exists and is not a directory"),
            ));
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent)
            .map_err(|e| CliError::io(target, "cannot write output directory", e))?;
        let staging = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging)
                .map_err(|e| CliError::io(&staging, "cannot clear stale staging directory", e))?;
        }
        fs::create_dir(&staging)
            .map_err(|e| CliError::io(target, "cannot write output directory", e))?;
        Ok(Self {
            target: target.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// Writes `bytes` to `relative` inside the staging directory, creating sub-directories.
    pub fn write(&self, relative: &str, bytes: impl AsRef<[u8]>) -> Result<(), CliError> {
        let path = self.staging.join(relative);
        if let Some(dir) = path.parent() {
            fs::create_dir_all(dir).map_err(|e| CliError::io(dir, "cannot create directory", e))?;
        }
        fs::write(&path, bytes).map_err(|e| CliError::io(&path, "cannot write file", e))
    }

    /// Replaces the target with the staged directory (the old target, if any, is moved aside
    /// first and removed after).
    pub fn commit(mut self) -> Result<PathBuf, CliError> {
        let old = self.staging.with_file_name(format!(
            ".{}.old-{}",
            self.target
                .file_name()
                .unwrap_or_default()
                .to_string_lossy(),
            std::process::id()
        ));
        let had_old = self.target.exists();
        if had_old {
            fs::rename(&self.target, &old)
                .map_err(|e| CliError::io(&self.target, "cannot replace output directory", e))?;
        }
        if let Err(e) = fs::rename(&self.staging, &self.target) {
            if had_old {
                let _ = fs::rename(&old, &self.target);
            }
            return Err(CliError::io(
                &self.target,
                "cannot move output into place",
                e,
            ));
        }
        self.committed = true;
        if had_old {
            let _ = fs::remove_dir_all(&old);
        }
        Ok(self.target.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}
