//! Writing results: every file is built in memory and written atomically (temporary file in the
//! same directory, flush, sync, rename), so a failed or interrupted run leaves earlier results
//! whole.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// Write `bytes` to `path` atomically: a temporary file beside it, flushed and synced, then
/// renamed over the target. On any failure the temporary file is removed and `path` is untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = write_temporary(path, bytes)?;
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        Error::io("cannot rename into", path, e)
    })
}

/// The temporary name of `path`: hidden (leading `.`), in the same directory so that the final
/// rename stays on one file system, and tagged with the process id.
fn temporary_path(path: &Path) -> Result<PathBuf> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().ok_or_else(|| {
        Error::Internal(format!("output path `{}` has no file name", path.display()))
    })?;
    Ok(dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    )))
}

/// Write `bytes` to the temporary file of `path`, flushed and synced; on failure (a full disk)
/// the temporary file is removed.
fn write_temporary(path: &Path, bytes: &[u8]) -> Result<PathBuf> {
    let tmp = temporary_path(path)?;
    let result = (|| {
        let mut f = fs::File::create(&tmp).map_err(|e| Error::io("cannot create", &tmp, e))?;
        f.write_all(bytes)
            .map_err(|e| Error::io("cannot write", &tmp, e))?;
        f.flush().map_err(|e| Error::io("cannot write", &tmp, e))?;
        f.sync_all().map_err(|e| Error::io("cannot sync", &tmp, e))
    })();
    match result {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// A set of files to be written together: everything is computed first, then written in one
/// quick pass, so an interrupt during the computation writes nothing.
#[derive(Debug, Default)]
pub struct OutputSet {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }
    /// Queue a file.
    pub fn add(&mut self, path: PathBuf, bytes: Vec<u8>) {
        self.files.push((path, bytes));
    }
    /// Create the directories and write every file atomically. (Callers check for an interrupt
    /// before they call this: once started, a set is written whole.)
    ///
    /// Two phases, so that a full disk cannot leave a mix of new and earlier files: every file is
    /// first written to its synced temporary; only when all of them exist are they renamed over
    /// the targets. A failure in the first phase removes the temporaries and changes nothing; the
    /// renames of the second phase need no space and fail only if the directory itself changes
    /// under the run. Two files for the same path are refused before anything is written.
    pub fn write(self) -> Result<Vec<PathBuf>> {
        for (i, (p, _)) in self.files.iter().enumerate() {
            if self.files[..i].iter().any(|(q, _)| q == p) {
                return Err(Error::Internal(format!(
                    "two outputs for the same file `{}`",
                    p.display()
                )));
            }
        }
        let mut staged: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(self.files.len());
        let discard = |staged: &[(PathBuf, PathBuf)]| {
            for (tmp, _) in staged {
                let _ = fs::remove_file(tmp);
            }
        };
        for (path, bytes) in self.files {
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty())
                && let Err(e) = fs::create_dir_all(dir)
            {
                discard(&staged);
                return Err(Error::io("cannot create directory", dir, e));
            }
            match write_temporary(&path, &bytes) {
                Ok(tmp) => staged.push((tmp, path)),
                Err(e) => {
                    discard(&staged);
                    return Err(e);
                }
            }
        }
        let mut written = Vec::with_capacity(staged.len());
        for (i, (tmp, path)) in staged.iter().enumerate() {
            if let Err(e) = fs::rename(tmp, path) {
                discard(&staged[i..]);
                return Err(Error::io("cannot rename into", path, e));
            }
            written.push(path.clone());
        }
        Ok(written)
    }
}

/// Remove the files of `dir` named `prefix*suffix` that are not in `keep`: pictures of an
/// earlier run's wave heights would otherwise sit beside results they no longer match. Called
/// only after the new files are all in place.
pub fn remove_stale(
    dir: &Path,
    prefix: &str,
    suffix: &str,
    keep: &[PathBuf],
) -> Result<Vec<PathBuf>> {
    let mut removed = Vec::new();
    let entries = fs::read_dir(dir).map_err(|e| Error::io("cannot list", dir, e))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        if name.starts_with(prefix) && name.ends_with(suffix) && !keep.contains(&path) {
            fs::remove_file(&path).map_err(|e| Error::io("cannot remove stale", &path, e))?;
            removed.push(path);
        }
    }
    removed.sort();
    Ok(removed)
}

/// Check up front that `dir` can be created and written, so a long run does not end in an
/// I/O error. Leaves no file behind, and removes the directories it had to create, so that a run
/// failing later (bad input found during the computation, an interrupt) leaves no empty
/// directory; [`OutputSet::write`] creates them again when there is something to write.
pub fn ensure_writable_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(crate::input_err!(
            "output directory `{}` exists and is not a directory",
            dir.display()
        ));
    }
    // The directories that do not exist yet, deepest first.
    let created: Vec<&Path> = dir
        .ancestors()
        .filter(|d| !d.as_os_str().is_empty())
        .take_while(|d| !d.exists())
        .collect();
    let r = (|| {
        fs::create_dir_all(dir).map_err(|e| Error::io("cannot create output directory", dir, e))?;
        let probe = dir.join(format!(".capsize-probe-{}", std::process::id()));
        let r = fs::File::create(&probe)
            .map_err(|e| Error::io("cannot write in output directory", dir, e));
        let _ = fs::remove_file(&probe);
        r.map(|_| ())
    })();
    for d in created {
        let _ = fs::remove_dir(d);
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().expect("temp dir");
        let p = dir.path().join("a.csv");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "only the target file remains");
    }

    #[test]
    fn two_outputs_for_one_path_write_nothing() {
        let dir = tempfile::tempdir().expect("temp dir");
        let mut set = OutputSet::new();
        set.add(dir.path().join("a.csv"), b"1".to_vec());
        set.add(dir.path().join("a.csv"), b"2".to_vec());
        assert!(set.write().is_err());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn stale_pictures_are_removed_and_others_kept() {
        let dir = tempfile::tempdir().expect("temp dir");
        for n in [
            "basin_H0.00m.png",
            "basin_H2.50m.png",
            "survivability.png",
            "notes.txt",
        ] {
            fs::write(dir.path().join(n), b"x").unwrap();
        }
        let keep = vec![dir.path().join("basin_H0.00m.png")];
        let removed = remove_stale(dir.path(), "basin_H", "m.png", &keep).unwrap();
        assert_eq!(removed, vec![dir.path().join("basin_H2.50m.png")]);
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 3);
    }

    #[test]
    fn failed_write_keeps_the_old_file() {
        let dir = tempfile::tempdir().expect("temp dir");
        let p = dir.path().join("a.csv");
        write_atomic(&p, b"old").unwrap();
        // A target that is a directory cannot be replaced by a rename of a file.
        let d = dir.path().join("sub");
        fs::create_dir(&d).unwrap();
        assert!(write_atomic(&d, b"x").is_err());
        assert_eq!(fs::read(&p).unwrap(), b"old");
        assert!(d.is_dir());
    }

    #[test]
    fn failed_set_changes_nothing_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().expect("temp dir");
        let a = dir.path().join("a.csv");
        write_atomic(&a, b"old").unwrap();
        // The second target cannot be created (its parent is a regular file): the first file
        // must keep its earlier content, and no temporary may remain.
        let mut set = OutputSet::new();
        set.add(a.clone(), b"new".to_vec());
        set.add(dir.path().join("a.csv").join("b.csv"), b"x".to_vec());
        assert!(set.write().is_err());
        assert_eq!(fs::read(&a).unwrap(), b"old");
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "only the earlier file remains");
    }

    #[test]
    fn writable_check_leaves_no_new_directory() {
        let dir = tempfile::tempdir().expect("temp dir");
        let out = dir.path().join("x").join("y");
        ensure_writable_dir(&out).unwrap();
        assert!(!dir.path().join("x").exists());
        // Under a regular file the directory cannot be created: an I/O error (exit code 2).
        let f = dir.path().join("f");
        fs::write(&f, b"").unwrap();
        let e = ensure_writable_dir(&f.join("sub")).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
    }
}
