//! Output directories that appear whole or not at all, and never over someone else's files.
//!
//! A command writes into a folder only when it does not exist, is empty, or holds the output of
//! an earlier footwork run and nothing else: such a folder has a marker file,
//! [`MARKER_FILE`], listing every file footwork wrote there. Anything else in the way (a file
//! where the folder should be, a folder of other files, a file the marker does not list) is
//! refused with [`OutputError::OutputInTheWay`] before anything is simulated or written.
//!
//! Everything is written into a staging directory beside the target, renamed onto the target
//! at the end; the earlier output, moved aside, then loses exactly the files its marker lists
//! that are inside it (a marker line naming a path outside the folder removes nothing).

use std::collections::BTreeSet;
use std::fs;
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::OutputError;

/// Name of the marker file in every output folder.
pub const MARKER_FILE: &str = ".footwork-output";

/// First line of a marker file; the lines after it are the relative paths footwork wrote.
const MARKER_HEADER: &str =
    "footwork output folder: the files listed below were written by footwork, which may replace them";

/// How many names of foreign files a refusal message shows.
const NAMES_SHOWN: usize = 3;

/// A directory being written. [`StagedDir::commit`] renames it onto the target; dropping it
/// without committing removes it (it holds only what this run wrote).
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    written: Mutex<BTreeSet<String>>,
    committed: bool,
}

/// The refusal for `target`, naming what is in the way and how to choose another folder.
fn in_the_way(target: &Path, what: String) -> OutputError {
    let suggestion = target.join("footwork-out");
    OutputError::OutputInTheWay(format!(
        "output folder `{}`: {what}; footwork writes only into a new folder, an empty one, or \
         one that holds only an earlier footwork output, so nothing was written. Choose another \
         folder with --out (for example --out {}), or move those files away",
        target.display(),
        suggestion.display()
    ))
}

/// Relative paths (with `/`) of every file and directory under `dir`, depth first; symbolic
/// links are listed as files, never followed.
fn tree(dir: &Path) -> Result<Vec<(String, bool)>, OutputError> {
    let mut out = Vec::new();
    let mut pending = vec![(dir.to_path_buf(), String::new())];
    while let Some((path, prefix)) = pending.pop() {
        let mut entries: Vec<_> = fs::read_dir(&path)
            .map_err(|e| OutputError::io(&path, "cannot read output folder", e))?
            .collect::<Result<_, _>>()
            .map_err(|e| OutputError::io(&path, "cannot read output folder", e))?;
        entries.sort_by_key(|e| e.file_name());
        for entry in entries {
            let name = format!("{prefix}{}", entry.file_name().to_string_lossy());
            let is_dir = entry
                .file_type()
                .map_err(|e| OutputError::io(&entry.path(), "cannot read output folder", e))?
                .is_dir();
            if is_dir {
                pending.push((entry.path(), format!("{name}/")));
            }
            out.push((name, is_dir));
        }
    }
    Ok(out)
}

/// The files an earlier footwork run wrote into `dir`, from its marker; `None` without a
/// (readable, well-formed) marker.
fn marker_files(dir: &Path) -> Option<BTreeSet<String>> {
    let text = fs::read_to_string(dir.join(MARKER_FILE)).ok()?;
    let mut lines = text.lines();
    if lines.next()? != MARKER_HEADER {
        return None;
    }
    Some(
        lines
            .filter(|l| !l.is_empty())
            .map(str::to_string)
            .collect(),
    )
}

/// Whether `dir` (relative, `/`-separated) is an ancestor folder of one of `files`.
fn holds_listed_file(dir: &str, files: &BTreeSet<String>) -> bool {
    let prefix = format!("{dir}/");
    files.iter().any(|f| f.starts_with(&prefix))
}

/// The files under `target` (relative, `/`-separated) that footwork wrote, from every marker
/// that covers them: the target's own, those of footwork outputs nested in it (a `run` folder
/// inside a `demo` folder), and those of the folders around it (a `demo` folder around a `run`
/// folder). `None` when no marker covers the target.
fn claimed_files(target: &Path, entries: &[(String, bool)]) -> Option<BTreeSet<String>> {
    let mut claimed = BTreeSet::new();
    let mut covered = false;
    if let Some(own) = marker_files(target) {
        covered = true;
        claimed.extend(own);
    }
    for (name, is_dir) in entries {
        if let (true, Some(nested)) = (*is_dir, marker_files(&target.join(name))) {
            covered = true;
            claimed.insert(format!("{name}/{MARKER_FILE}"));
            claimed.extend(nested.into_iter().map(|f| format!("{name}/{f}")));
        }
    }
    if let Ok(absolute) = std::path::absolute(target) {
        for outer in absolute.ancestors().skip(1) {
            let Some(listed) = marker_files(outer) else {
                continue;
            };
            let Ok(inside) = absolute.strip_prefix(outer) else {
                continue;
            };
            let prefix: Vec<String> = inside
                .components()
                .map(|c| c.as_os_str().to_string_lossy().to_string())
                .collect();
            let prefix = format!("{}/", prefix.join("/"));
            covered = true;
            claimed.extend(
                listed
                    .iter()
                    .filter_map(|f| f.strip_prefix(&prefix).map(str::to_string)),
            );
        }
    }
    covered.then_some(claimed)
}

/// Checks that footwork may write into `target`; returns the files of the earlier output
/// found there (empty when the folder is new or empty): only files present in the folder, so
/// a marker line naming anything else (`../x`, `/x`, a file already gone) is never removed.
pub fn check_target(target: &Path) -> Result<BTreeSet<String>, OutputError> {
    let meta = match fs::symlink_metadata(target) {
        Ok(m) => m,
        // Missing, or below a file (creating it then fails with the reason).
        Err(e)
            if matches!(
                e.kind(),
                io::ErrorKind::NotFound | io::ErrorKind::NotADirectory
            ) =>
        {
            return Ok(BTreeSet::new())
        }
        Err(e) => return Err(OutputError::io(target, "cannot read output folder", e)),
    };
    // A link is refused even to a folder: replacing the target would replace the link.
    if meta.is_symlink() {
        return Err(in_the_way(
            target,
            "it is a symbolic link, which footwork would replace".to_string(),
        ));
    }
    if !meta.is_dir() {
        return Err(in_the_way(
            target,
            "it is a file, not a directory".to_string(),
        ));
    }
    let entries = tree(target)?;
    if entries.is_empty() {
        return Ok(BTreeSet::new());
    }
    let Some(listed) = claimed_files(target, &entries) else {
        let files: Vec<&str> = entries
            .iter()
            .filter(|(name, _)| !name.contains('/'))
            .map(|(name, _)| name.as_str())
            .collect();
        let shown: Vec<String> = files
            .iter()
            .take(NAMES_SHOWN)
            .map(|n| format!("`{n}`"))
            .collect();
        let more = files.len().saturating_sub(NAMES_SHOWN);
        let more = if more > 0 {
            format!(" and {more} more")
        } else {
            String::new()
        };
        return Err(in_the_way(
            target,
            format!(
                "it already holds {}{more}, not written by footwork (it has no {MARKER_FILE} \
                 marker)",
                shown.join(", ")
            ),
        ));
    };
    let foreign: Vec<&str> = entries
        .iter()
        .filter(|(name, is_dir)| {
            name != MARKER_FILE
                && if *is_dir {
                    !holds_listed_file(name, &listed)
                } else {
                    !listed.contains(name)
                }
        })
        .map(|(name, _)| name.as_str())
        .collect();
    if let Some(first) = foreign.first() {
        let more = match foreign.len() - 1 {
            0 => String::new(),
            n => format!(" (and {n} more)"),
        };
        return Err(in_the_way(
            target,
            format!(
                "it holds an earlier footwork output but also `{first}`{more}, which footwork \
                 did not write"
            ),
        ));
    }
    Ok(entries
        .into_iter()
        .filter(|(name, is_dir)| !is_dir && listed.contains(name))
        .map(|(name, _)| name)
        .collect())
}

/// Creates a new directory named `stem-N` beside (in) `parent`, the first free N.
fn fresh_dir(parent: &Path, stem: &str) -> Result<PathBuf, OutputError> {
    for n in 0..1000 {
        let path = parent.join(format!("{stem}-{n}"));
        match fs::create_dir(&path) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(OutputError::io(&path, "cannot create output folder", e)),
        }
    }
    Err(OutputError::io(
        parent,
        "cannot create a staging folder",
        io::Error::other("1000 staging folders already exist beside the output folder"),
    ))
}

/// A path beside `parent`'s entries named `stem-N` that does not exist yet.
fn fresh_name(parent: &Path, stem: &str) -> PathBuf {
    (0..)
        .map(|n| parent.join(format!("{stem}-{n}")))
        .find(|p| fs::symlink_metadata(p).is_err())
        .expect("some name is free")
}

impl StagedDir {
    /// Checks the target (see [`check_target`]) and creates a fresh staging directory
    /// `.<name>.footwork-tmp-<pid>-<n>` beside it (creating the parent if needed).
    pub fn create(target: &Path) -> Result<Self, OutputError> {
        let name = target
            .file_name()
            .ok_or_else(|| {
                OutputError::usage(format!(
                    "output directory `{}` has no name",
                    target.display()
                ))
            })?
            .to_string_lossy()
            .to_string();
        check_target(target)?;
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent)
            .map_err(|e| OutputError::io(target, "cannot write output directory", e))?;
        let staging = fresh_dir(
            &parent,
            &format!(".{name}.footwork-tmp-{}", std::process::id()),
        )?;
        Ok(Self {
            target: target.to_path_buf(),
            staging,
            written: Mutex::new(BTreeSet::new()),
            committed: false,
        })
    }

    /// Creates the file `relative` inside the staging directory (and its sub-directories),
    /// for a writer that streams into it. A name this run already wrote is an error: two
    /// outputs under one name would leave only the second.
    pub fn create_file(&self, relative: &str) -> Result<fs::File, OutputError> {
        let first = self
            .written
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(relative.to_string());
        if !first {
            return Err(OutputError::Failed(format!(
                "two outputs of this run are named `{relative}`; nothing was written"
            )));
        }
        let path = self.staging.join(relative);
        if let Some(dir) = path.parent() {
            fs::create_dir_all(dir)
                .map_err(|e| OutputError::io(dir, "cannot create directory", e))?;
        }
        fs::File::create(&path).map_err(|e| OutputError::io(&path, "cannot write file", e))
    }

    /// Writes `bytes` to `relative` inside the staging directory, creating sub-directories.
    pub fn write(&self, relative: &str, bytes: impl AsRef<[u8]>) -> Result<(), OutputError> {
        let mut file = self.create_file(relative)?;
        file.write_all(bytes.as_ref())
            .map_err(|e| OutputError::io(&self.staging.join(relative), "cannot write file", e))
    }

    /// Size of the staged file `relative`, bytes.
    pub fn size(&self, relative: &str) -> Result<u64, OutputError> {
        let path = self.staging.join(relative);
        fs::metadata(&path)
            .map(|m| m.len())
            .map_err(|e| OutputError::io(&path, "cannot read file", e))
    }

    /// The bytes of the staged file `relative`.
    pub fn read(&self, relative: &str) -> Result<Vec<u8>, OutputError> {
        let path = self.staging.join(relative);
        fs::read(&path).map_err(|e| OutputError::io(&path, "cannot read file", e))
    }

    /// A scratch path inside the staging directory for a temporary file that is not an output;
    /// its user removes it before [`StagedDir::commit`] (a failed run removes it with the
    /// staging directory).
    pub fn scratch_path(&self, name: &str) -> PathBuf {
        self.staging.join(format!(".scratch-{name}"))
    }

    /// Writes the marker and replaces the target with the staged directory. The earlier
    /// output, if any, is checked again, moved aside, and loses exactly the files its marker
    /// lists; anything left there (a file someone added meanwhile) stays, and is reported.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        let mut marker = String::from(MARKER_HEADER);
        marker.push('\n');
        let written = std::mem::take(self.written.get_mut().unwrap_or_else(|e| e.into_inner()));
        for f in &written {
            marker.push_str(f);
            marker.push('\n');
        }
        let marker_path = self.staging.join(MARKER_FILE);
        fs::write(&marker_path, marker)
            .map_err(|e| OutputError::io(&marker_path, "cannot write file", e))?;

        let earlier = check_target(&self.target)?;
        let had_old = fs::symlink_metadata(&self.target).is_ok();
        let old = fresh_name(
            self.staging.parent().unwrap_or(Path::new(".")),
            &format!(
                ".{}.footwork-old-{}",
                self.target
                    .file_name()
                    .unwrap_or_default()
                    .to_string_lossy(),
                std::process::id()
            ),
        );
        if had_old {
            fs::rename(&self.target, &old)
                .map_err(|e| OutputError::io(&self.target, "cannot replace output directory", e))?;
        }
        if let Err(e) = fs::rename(&self.staging, &self.target) {
            if had_old {
                let _ = fs::rename(&old, &self.target);
            }
            return Err(OutputError::io(
                &self.target,
                "cannot move output into place",
                e,
            ));
        }
        self.committed = true;
        if had_old {
            remove_earlier_output(&old, &earlier);
        }
        Ok(self.target.clone())
    }
}

/// Removes the files of an earlier output (the marker's list, then the marker, then the
/// folders left empty) from `old`, and `old` itself when nothing else is in it.
fn remove_earlier_output(old: &Path, files: &BTreeSet<String>) {
    for f in files {
        let _ = fs::remove_file(old.join(f));
    }
    let _ = fs::remove_file(old.join(MARKER_FILE));
    // Deepest folders first; a folder that is not empty stays.
    let mut dirs: Vec<String> = tree(old)
        .unwrap_or_default()
        .into_iter()
        .filter(|(_, is_dir)| *is_dir)
        .map(|(name, _)| name)
        .collect();
    dirs.sort_by_key(|d| std::cmp::Reverse(d.matches('/').count()));
    for d in dirs {
        let _ = fs::remove_dir(old.join(d));
    }
    if fs::remove_dir(old).is_err() && old.exists() {
        eprintln!(
            "warning: `{}` holds files added while footwork ran; they were kept there",
            old.display()
        );
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_written_twice_is_an_error_and_nothing_is_committed() {
        let dir =
            std::env::temp_dir().join(format!("footwork-output-twice-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let staged = StagedDir::create(&dir.join("out")).unwrap();
        staged.write("a.txt", "first").unwrap();
        let again = staged.write("a.txt", "second").unwrap_err();
        assert!(again.to_string().contains("`a.txt`"), "{again}");
        assert_eq!(staged.read("a.txt").unwrap(), b"first");
        drop(staged);
        // The staging folder went with the dropped run; the target was never made.
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
        fs::remove_dir_all(&dir).unwrap();
    }
}
