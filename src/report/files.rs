//! Writing results: every file is built in memory and written atomically (a temporary file with
//! an unpredictable name in the same directory, flushed and synced, renamed over the target, the
//! directory synced), so a failed or interrupted run leaves earlier results whole.
//!
//! An output path that is a symbolic link is written through to the link's target (the link
//! stays); one that is a FIFO, a device or a socket is written to directly, never replaced. An
//! output directory is locked while a run writes it ([`lock_dir`]), so two runs cannot interleave.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use crate::{Error, Result};

/// Write `bytes` to `path` atomically (see [`OutputSet::write`], of which this is the one-file
/// case). On any failure `path` is untouched and no temporary file remains.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut set = OutputSet::new();
    set.add(path.to_path_buf(), bytes.to_vec());
    set.write().map(|_| ())
}

/// Where the bytes of one output go.
enum Target {
    /// A regular file (or none yet): replaced atomically. The path is the one to rename onto:
    /// the output path itself, or the final target of a symbolic link.
    Replace(PathBuf),
    /// A FIFO, a character or block device or a socket: opened and written, never replaced.
    Stream(PathBuf),
}

/// Resolve an output path: follow symbolic links to their final target (which may not exist
/// yet), and tell a stream (FIFO, device) from a file to replace.
fn target(path: &Path) -> Result<Target> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Target::Replace(p)),
            Err(e) => return Err(Error::io("cannot inspect", &p, e)),
            Ok(m) if m.file_type().is_symlink() => {
                let link = fs::read_link(&p).map_err(|e| Error::io("cannot read link", &p, e))?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            Ok(m) if m.is_dir() => {
                return Err(crate::input_err!(
                    "output `{}` is a directory; give the path of a file",
                    path.display()
                ));
            }
            Ok(m) if m.is_file() => return Ok(Target::Replace(p)),
            Ok(_) => return Ok(Target::Stream(p)),
        }
    }
    Err(crate::input_err!(
        "output `{}`: too many levels of symbolic links",
        path.display()
    ))
}

/// The directory of `path` ("." for a bare file name).
fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Write `bytes` to a new temporary file beside `path`: an unpredictable hidden name in the
/// same directory (so the final rename stays on one file system), flushed and synced, with the
/// permissions a newly created file gets (0666 less the umask, not tempfile's 0600). It is
/// removed when dropped unless persisted.
fn stage(path: &Path, bytes: &[u8]) -> Result<NamedTempFile> {
    let dir = parent_dir(path);
    let name = path.file_name().ok_or_else(|| {
        Error::Internal(format!("output path `{}` has no file name", path.display()))
    })?;
    let prefix = format!(".{}.", name.to_string_lossy());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    let mut f = builder
        .tempfile_in(&dir)
        .map_err(|e| Error::io("cannot create a temporary file in", &dir, e))?;
    let tmp = f.path().to_path_buf();
    f.write_all(bytes)
        .map_err(|e| Error::io("cannot write", &tmp, e))?;
    f.flush().map_err(|e| Error::io("cannot write", &tmp, e))?;
    f.as_file()
        .sync_all()
        .map_err(|e| Error::io("cannot sync", &tmp, e))?;
    Ok(f)
}

/// Sync a directory, so that the renames into it survive a crash.
fn sync_dir(dir: &Path) -> Result<()> {
    #[cfg(unix)]
    {
        fs::File::open(dir)
            .and_then(|d| d.sync_all())
            .map_err(|e| Error::io("cannot sync directory", dir, e))?;
    }
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}

/// Write `bytes` into a stream (FIFO, device): open it for writing, no truncation, no rename.
fn write_stream(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut f = fs::OpenOptions::new()
        .write(true)
        .open(path)
        .map_err(|e| Error::io("cannot open", path, e))?;
    f.write_all(bytes)
        .and_then(|_| f.flush())
        .map_err(|e| Error::io("cannot write", path, e))
}

/// An output directory held by this run: `.capsize.lock` inside it, locked exclusively.
/// Dropping it removes the lock file and the directories [`lock_dir`] created, if they are
/// still empty (a run that wrote nothing leaves nothing behind).
#[derive(Debug)]
pub struct DirLock {
    file: fs::File,
    path: PathBuf,
    created: Vec<PathBuf>,
}

/// Name of the lock file inside an output directory.
pub const LOCK_FILE: &str = ".capsize.lock";

/// Create `dir` if needed and lock it for this run. A second run on the same directory while
/// the first holds it fails at once (exit code 2) naming the directory, instead of mixing its
/// files with the first run's. Also the up-front check that `dir` can be written.
pub fn lock_dir(dir: &Path) -> Result<DirLock> {
    if dir.exists() && !dir.is_dir() {
        return Err(crate::input_err!(
            "output directory `{}` exists and is not a directory",
            dir.display()
        ));
    }
    let created: Vec<PathBuf> = dir
        .ancestors()
        .filter(|d| !d.as_os_str().is_empty())
        .take_while(|d| !d.exists())
        .map(Path::to_path_buf)
        .collect();
    let cleanup = |created: &[PathBuf]| {
        for d in created {
            let _ = fs::remove_dir(d);
        }
    };
    fs::create_dir_all(dir).map_err(|e| {
        cleanup(&created);
        Error::io("cannot create output directory", dir, e)
    })?;
    let path = dir.join(LOCK_FILE);
    // Loop: a run that finishes removes the lock file; if it did so between our open and our
    // lock, we hold a lock on a file no longer in the directory, so open again.
    for _ in 0..100 {
        let file = fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| {
                cleanup(&created);
                Error::io("cannot write in output directory", dir, e)
            })?;
        match file.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                cleanup(&created);
                return Err(Error::io(
                    "output directory is in use by another capsize run; lock held on",
                    &path,
                    std::io::Error::from(std::io::ErrorKind::WouldBlock),
                ));
            }
            Err(fs::TryLockError::Error(e)) => {
                cleanup(&created);
                return Err(Error::io("cannot lock", &path, e));
            }
        }
        if same_file(&file, &path) {
            return Ok(DirLock {
                file,
                path,
                created,
            });
        }
    }
    Err(Error::Internal(format!(
        "cannot lock `{}`: it keeps being replaced",
        path.display()
    )))
}

/// Whether `path` still names the open `file`.
fn same_file(file: &fs::File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (file, path);
        true
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        // Remove the file while still holding the lock, then release it by closing.
        let _ = fs::remove_file(&self.path);
        let _ = self.file.unlock();
        for d in &self.created {
            let _ = fs::remove_dir(d);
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
        // Phase 1: resolve every target and stage every regular file. A staged temporary is
        // removed when dropped, so any early return discards them all.
        let mut staged: Vec<(NamedTempFile, PathBuf, PathBuf)> = Vec::new();
        let mut streams: Vec<(PathBuf, Vec<u8>, PathBuf)> = Vec::new();
        for (path, bytes) in self.files {
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                fs::create_dir_all(dir)
                    .map_err(|e| Error::io("cannot create directory", dir, e))?;
            }
            match target(&path)? {
                Target::Replace(t) => staged.push((stage(&t, &bytes)?, t, path)),
                Target::Stream(t) => streams.push((t, bytes, path)),
            }
        }
        // Phase 2: renames (no space needed), then the directories' syncs, then the streams.
        let mut written = Vec::with_capacity(staged.len() + streams.len());
        let mut dirs: Vec<PathBuf> = Vec::new();
        for (tmp, target, path) in staged {
            tmp.persist(&target)
                .map_err(|e| Error::io("cannot rename into", &target, e.error))?;
            let dir = parent_dir(&target);
            if !dirs.contains(&dir) {
                dirs.push(dir);
            }
            written.push(path);
        }
        for dir in &dirs {
            sync_dir(dir)?;
        }
        for (target, bytes, path) in streams {
            write_stream(&target, &bytes)?;
            written.push(path);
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
    fn a_symlink_is_written_through_and_stays_a_link() {
        let dir = tempfile::tempdir().expect("temp dir");
        let real = dir.path().join("real.csv");
        let link = dir.path().join("link.csv");
        fs::write(&real, b"old").unwrap();
        std::os::unix::fs::symlink("real.csv", &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read(&real).unwrap(), b"new");
        // A dangling link creates its target.
        let dangling = dir.path().join("dangling.csv");
        std::os::unix::fs::symlink("made.csv", &dangling).unwrap();
        write_atomic(&dangling, b"x").unwrap();
        assert_eq!(fs::read(dir.path().join("made.csv")).unwrap(), b"x");
        assert!(
            fs::symlink_metadata(&dangling)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        // Only the two targets and the two links: no temporary left.
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 4);
    }

    #[test]
    fn a_fifo_is_written_into_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().expect("temp dir");
        let fifo = dir.path().join("pipe");
        let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
        // SAFETY: `c` is a valid NUL-terminated path; mkfifo only reads it.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read(&fifo).unwrap())
        };
        write_atomic(&fifo, b"through the pipe").unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    }

    #[test]
    fn temporaries_have_unpredictable_names_and_normal_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("temp dir");
        let p = dir.path().join("a.csv");
        let a = stage(&p, b"1").unwrap();
        let b = stage(&p, b"2").unwrap();
        assert_ne!(a.path(), b.path());
        assert!(
            a.path()
                .file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with(".a.csv.")
        );
        drop((a, b));
        write_atomic(&p, b"x").unwrap();
        // 0666 less the umask: readable by others unless the umask says no, never tempfile's
        // 0600 alone. The test process's umask is usually 022, giving 0644.
        let mode = fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        // SAFETY: umask only swaps the process mask; it is set back at once.
        let umask = unsafe {
            let m = libc::umask(0o022);
            libc::umask(m);
            m
        } as u32;
        assert_eq!(mode, 0o666 & !umask, "{mode:o}");
    }

    #[test]
    fn a_locked_directory_refuses_a_second_run_and_cleans_up() {
        let dir = tempfile::tempdir().expect("temp dir");
        let out = dir.path().join("new").join("out");
        let first = lock_dir(&out).unwrap();
        assert!(out.join(LOCK_FILE).is_file());
        let e = lock_dir(&out).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
        assert!(
            e.to_string().contains("in use by another capsize run"),
            "{e}"
        );
        drop(first);
        // Nothing was written: the lock file and the directories it made are gone.
        assert!(!dir.path().join("new").exists());
        // Once released, the directory can be locked again; with a file written into it the
        // directory stays and only the lock file goes.
        let again = lock_dir(&out).unwrap();
        write_atomic(&out.join("a.csv"), b"1").unwrap();
        drop(again);
        let names: Vec<_> = fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.csv")]);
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
