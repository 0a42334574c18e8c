//! Writing results: every file is built in memory, and a run's files (of every folder it writes)
//! are written as one transaction ([`OutputSet::write`]: staged in a `.capsize-staging-*`
//! directory beside the targets, flushed and synced, a journal as the commit point, then renamed
//! over the targets), so a failed or interrupted run leaves earlier results whole, and a run
//! killed during the renames is completed by the next run on the folder ([`recover`]).
//!
//! An output path that is a symbolic link is written through to the link's target (the link
//! stays); one that is a FIFO, a device or a socket is written to directly, never replaced. An
//! output directory is locked while a run writes it ([`lock_dir`]), so two runs cannot interleave.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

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
    /// What an earlier, killed run left in the directory and this lock completed or removed.
    pub recovered: Recovered,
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
            let mut lock = DirLock {
                file,
                path,
                created,
                recovered: Recovered::default(),
            };
            lock.recovered = recover(dir)?;
            return Ok(lock);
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

/// Prefix of the staging directories [`OutputSet::write`] creates beside its targets: a
/// directory whose name starts with it is capsize's own, and [`recover`] completes or removes it.
pub const STAGING_PREFIX: &str = ".capsize-staging-";

/// Name of the journal inside a staging directory: once it exists, the set is committed and
/// every rename it lists must happen (a run killed half-way through the renames is completed by
/// the next run on that directory, [`recover`]).
const JOURNAL: &str = "COMMIT";

/// The staged files of one target directory: the staging directory (removed when dropped,
/// which discards an uncommitted set) and, per staged file, (staged name, target file name).
struct Staging {
    dir: PathBuf,
    tmp: tempfile::TempDir,
    files: Vec<(String, std::ffi::OsString)>,
    /// Files of this directory to remove once the renames are done (an earlier run's outputs
    /// that this one no longer writes, from the manifest).
    remove: Vec<std::ffi::OsString>,
}

impl Staging {
    fn new(dir: &Path) -> Result<Self> {
        let tmp = tempfile::Builder::new()
            .prefix(STAGING_PREFIX)
            .tempdir_in(dir)
            .map_err(|e| Error::io("cannot create a staging directory in", dir, e))?;
        Ok(Staging {
            dir: dir.to_path_buf(),
            tmp,
            files: Vec::new(),
            remove: Vec::new(),
        })
    }

    /// Write `bytes` into the staging directory, flushed and synced, with the permissions a
    /// newly created file gets (0666 less the umask).
    fn stage(&mut self, name: &std::ffi::OsStr, bytes: &[u8]) -> Result<()> {
        let staged = self.files.len().to_string();
        let path = self.tmp.path().join(&staged);
        let mut opts = fs::OpenOptions::new();
        opts.write(true).create_new(true);
        #[cfg(unix)]
        {
            use std::os::unix::fs::OpenOptionsExt;
            opts.mode(0o666);
        }
        let mut f = opts
            .open(&path)
            .map_err(|e| Error::io("cannot create a temporary file in", self.tmp.path(), e))?;
        f.write_all(bytes)
            .and_then(|_| f.flush())
            .map_err(|e| Error::io("cannot write", &path, e))?;
        f.sync_all()
            .map_err(|e| Error::io("cannot sync", &path, e))?;
        self.files.push((staged, name.to_os_string()));
        Ok(())
    }

    /// The renames and removals of this directory.
    fn journal(&self) -> Journal {
        Journal {
            format: JOURNAL_FORMAT.into(),
            rename: self
                .files
                .iter()
                .map(|(s, t)| (s.clone(), t.to_string_lossy().into_owned()))
                .collect(),
            remove: self
                .remove
                .iter()
                .map(|n| n.to_string_lossy().into_owned())
                .collect(),
        }
    }

    /// Write the journal (the commit point of this directory) and sync it.
    fn commit(&self) -> Result<()> {
        let text = serde_json::to_vec(&self.journal())
            .map_err(|e| Error::Internal(format!("cannot serialise the journal: {e}")))?;
        let path = self.tmp.path().join(JOURNAL);
        let mut f = fs::File::create(&path).map_err(|e| Error::io("cannot write", &path, e))?;
        f.write_all(&text)
            .and_then(|_| f.sync_all())
            .map_err(|e| Error::io("cannot write", &path, e))?;
        sync_dir(self.tmp.path())
    }
}

/// Format tag of a staging journal.
const JOURNAL_FORMAT: &str = "capsize-journal-1";

/// The journal of a staging directory: the renames (staged name -> target file name in the
/// parent directory) and removals of a committed set.
#[derive(serde::Serialize, serde::Deserialize)]
struct Journal {
    format: String,
    rename: Vec<(String, String)>,
    remove: Vec<String>,
}

/// A plain file name: no separator, not `.` or `..` (a journal or manifest read back from disk
/// must not name anything outside its directory).
fn plain_name(name: &str) -> bool {
    !name.is_empty() && name != "." && name != ".." && !name.contains('/') && !name.contains('\0')
}

/// Carry out a committed journal in `dir`: the renames not yet done, then the removals.
fn roll_forward(dir: &Path, staging: &Path, journal: &Journal) -> Result<()> {
    for (staged, target) in &journal.rename {
        if !plain_name(staged) || !plain_name(target) {
            continue;
        }
        let from = staging.join(staged);
        if from.exists() {
            let to = dir.join(target);
            fs::rename(&from, &to).map_err(|e| Error::io("cannot rename into", &to, e))?;
        }
    }
    for name in &journal.remove {
        if plain_name(name) {
            let p = dir.join(name);
            if fs::symlink_metadata(&p).is_ok_and(|m| m.is_file()) {
                fs::remove_file(&p).map_err(|e| Error::io("cannot remove stale", &p, e))?;
            }
        }
    }
    sync_dir(dir)
}

/// What [`recover`] found in a directory.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct Recovered {
    /// Committed sets whose renames were completed (a run killed during its renames).
    pub completed: usize,
    /// Uncommitted staging directories removed (a run killed before its commit point).
    pub discarded: usize,
}

/// Complete or remove the staging directories an earlier run left in `dir`: one with a journal
/// was committed and its renames are finished (so the folder holds that run's whole result);
/// one without was not, and is removed (the folder keeps what it held before). Call it with the
/// directory's lock held ([`lock_dir`] does).
pub fn recover(dir: &Path) -> Result<Recovered> {
    let mut found = Recovered::default();
    let Ok(entries) = fs::read_dir(dir) else {
        return Ok(found);
    };
    let mut stagings: Vec<PathBuf> = entries
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(STAGING_PREFIX))
        .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
        .map(|e| e.path())
        .collect();
    stagings.sort();
    for staging in stagings {
        let journal = fs::read(staging.join(JOURNAL))
            .ok()
            .and_then(|b| serde_json::from_slice::<Journal>(&b).ok())
            .filter(|j| j.format == JOURNAL_FORMAT);
        if let Some(j) = journal {
            roll_forward(dir, &staging, &j)?;
            found.completed += 1;
        } else {
            found.discarded += 1;
        }
        fs::remove_dir_all(&staging)
            .map_err(|e| Error::io("cannot remove the staging directory", &staging, e))?;
    }
    if found != Recovered::default() {
        sync_dir(dir)?;
    }
    Ok(found)
}

/// A set of files to be written together, as one transaction: everything is computed first,
/// then staged and renamed into place in one quick pass, so an interrupt or an error before
/// the commit writes nothing. One set may span several directories (the folders of every
/// loading condition of `assess`).
#[derive(Debug, Default)]
pub struct OutputSet {
    files: Vec<(PathBuf, Vec<u8>)>,
    /// Files to remove after the renames (earlier outputs this run does not write again).
    remove: Vec<PathBuf>,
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
    /// Number of files queued.
    pub fn len(&self) -> usize {
        self.files.len()
    }
    /// Whether no file is queued.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }
    /// Move every file (and removal) of `other` into this set.
    pub fn append(&mut self, mut other: OutputSet) {
        self.files.append(&mut other.files);
        self.remove.append(&mut other.remove);
    }

    /// Record the files this set writes into `dir` in its manifest ([`MANIFEST`]), and queue for
    /// removal the files an earlier run listed there that this one does not write again and
    /// that `ours` accepts as a name this command writes: so a later run removes only its own
    /// earlier files (pictures of heights no longer computed, `stochastic.csv` of an irregular
    /// sea), never a file it did not write. Returns the names queued for removal.
    pub fn manifest(&mut self, dir: &Path, ours: fn(&str) -> bool) -> Result<Vec<String>> {
        let mut names: Vec<String> = self
            .files
            .iter()
            .filter(|(p, _)| parent_dir(p) == dir)
            .filter_map(|(p, _)| p.file_name().map(|n| n.to_string_lossy().into_owned()))
            .collect();
        names.sort();
        let earlier = read_manifest(dir);
        let mut stale: Vec<String> = earlier
            .into_iter()
            .filter(|n| plain_name(n) && ours(n) && !names.contains(n))
            .filter(|n| fs::symlink_metadata(dir.join(n)).is_ok_and(|m| m.is_file()))
            .collect();
        stale.sort();
        stale.dedup();
        self.remove.extend(stale.iter().map(|n| dir.join(n)));
        let manifest = Manifest {
            format: MANIFEST_FORMAT.into(),
            note: "the files the last capsize run wrote into this folder; the next run removes only those of them it does not write again".into(),
            files: names,
        };
        let mut text = serde_json::to_string_pretty(&manifest)
            .map_err(|e| Error::Internal(format!("cannot serialise the manifest: {e}")))?;
        text.push('\n');
        self.add(dir.join(MANIFEST), text.into_bytes());
        Ok(stale)
    }

    /// Create the directories and write every file as one transaction. (Callers check for an
    /// interrupt before they call this: once started, a set is written whole.)
    ///
    /// Three phases, like git's lockfile-then-rename. 1: every regular file is written into a
    /// staging directory beside its target ([`STAGING_PREFIX`]), synced; a failure here (a full
    /// disk) removes the staging directories and changes nothing. 2: a journal listing the
    /// renames is written and synced into every staging directory: the commit point. 3: the
    /// renames (no space needed), the removals, the directory syncs. A run killed in phase 3
    /// leaves committed journals that the next run on the directory completes ([`recover`]).
    /// Streams (FIFOs, devices) are written after the renames. Two files for the same path are
    /// refused before anything is written.
    pub fn write(self) -> Result<Vec<PathBuf>> {
        for (i, (p, _)) in self.files.iter().enumerate() {
            if self.files[..i].iter().any(|(q, _)| q == p) {
                return Err(Error::Internal(format!(
                    "two outputs for the same file `{}`",
                    p.display()
                )));
            }
        }
        // Phase 1: resolve every target and stage every regular file.
        let mut stagings: Vec<Staging> = Vec::new();
        let mut streams: Vec<(PathBuf, Vec<u8>, PathBuf)> = Vec::new();
        let mut written = Vec::with_capacity(self.files.len());
        for (path, bytes) in self.files {
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                fs::create_dir_all(dir)
                    .map_err(|e| Error::io("cannot create directory", dir, e))?;
            }
            match target(&path)? {
                Target::Replace(t) => {
                    let dir = parent_dir(&t);
                    let name = t.file_name().ok_or_else(|| {
                        Error::Internal(format!("output path `{}` has no file name", t.display()))
                    })?;
                    let i = match stagings.iter().position(|s| s.dir == dir) {
                        Some(i) => i,
                        None => {
                            stagings.push(Staging::new(&dir)?);
                            stagings.len() - 1
                        }
                    };
                    stagings[i].stage(name, &bytes)?;
                    written.push(path);
                }
                Target::Stream(t) => streams.push((t, bytes, path)),
            }
        }
        for p in self.remove {
            let dir = parent_dir(&p);
            let Some(name) = p.file_name() else { continue };
            let i = match stagings.iter().position(|s| s.dir == dir) {
                Some(i) => i,
                None => {
                    stagings.push(Staging::new(&dir)?);
                    stagings.len() - 1
                }
            };
            stagings[i].remove.push(name.to_os_string());
        }
        // Phase 2: the commit point, in every directory before any rename.
        for s in &stagings {
            s.commit()?;
        }
        // Phase 3: renames and removals, then the staging directories go.
        for s in stagings {
            let journal = s.journal();
            let staging = s.tmp.keep();
            roll_forward(&s.dir, &staging, &journal)?;
            fs::remove_dir_all(&staging)
                .map_err(|e| Error::io("cannot remove the staging directory", &staging, e))?;
            sync_dir(&s.dir)?;
        }
        for (target, bytes, path) in streams {
            write_stream(&target, &bytes)?;
            written.push(path);
        }
        Ok(written)
    }
}

/// Name of the manifest `assess` keeps in each output folder: the files its last run wrote.
pub const MANIFEST: &str = ".capsize-manifest.json";
const MANIFEST_FORMAT: &str = "capsize-manifest-1";

#[derive(serde::Serialize, serde::Deserialize)]
struct Manifest {
    format: String,
    note: String,
    files: Vec<String>,
}

/// The file names the manifest in `dir` lists (none without a readable manifest).
fn read_manifest(dir: &Path) -> Vec<String> {
    fs::read(dir.join(MANIFEST))
        .ok()
        .and_then(|b| serde_json::from_slice::<Manifest>(&b).ok())
        .filter(|m| m.format == MANIFEST_FORMAT)
        .map(|m| m.files)
        .unwrap_or_default()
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
    fn staged_files_get_normal_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("temp dir");
        let p = dir.path().join("a.csv");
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

    /// A run killed after its commit point (journal written) but before all its renames: the
    /// next lock completes the renames and removals, so the folder holds that run's whole result.
    #[test]
    fn a_committed_staging_folder_is_rolled_forward() {
        let dir = tempfile::tempdir().expect("temp dir");
        let d = dir.path();
        fs::write(d.join("a.csv"), b"old a").unwrap();
        fs::write(d.join("b.csv"), b"new b").unwrap(); // already renamed before the kill
        fs::write(d.join("stale.png"), b"old").unwrap();
        let staging = d.join(format!("{STAGING_PREFIX}x1"));
        fs::create_dir(&staging).unwrap();
        fs::write(staging.join("0"), b"new a").unwrap();
        let journal = Journal {
            format: JOURNAL_FORMAT.into(),
            rename: vec![("0".into(), "a.csv".into()), ("1".into(), "b.csv".into())],
            remove: vec!["stale.png".into(), "../escape".into()],
        };
        fs::write(staging.join(JOURNAL), serde_json::to_vec(&journal).unwrap()).unwrap();
        let lock = lock_dir(d).unwrap();
        assert_eq!(
            lock.recovered,
            Recovered {
                completed: 1,
                discarded: 0
            }
        );
        assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"new a");
        assert_eq!(fs::read(d.join("b.csv")).unwrap(), b"new b");
        assert!(!d.join("stale.png").exists());
        assert!(!staging.exists());
    }

    /// A run killed before its commit point: its staging folder is removed, nothing else moves.
    #[test]
    fn an_uncommitted_staging_folder_is_discarded() {
        let dir = tempfile::tempdir().expect("temp dir");
        let d = dir.path();
        fs::write(d.join("a.csv"), b"old a").unwrap();
        let staging = d.join(format!("{STAGING_PREFIX}x2"));
        fs::create_dir(&staging).unwrap();
        fs::write(staging.join("0"), b"new a").unwrap();
        let lock = lock_dir(d).unwrap();
        assert_eq!(
            lock.recovered,
            Recovered {
                completed: 0,
                discarded: 1
            }
        );
        assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"old a");
        assert!(!staging.exists());
    }

    /// The manifest removes an earlier run's files that this run does not write, only when the
    /// manifest lists them and they have a name the command writes; a user's file of the same
    /// pattern that no manifest lists, and names that leave the folder, are never touched.
    #[test]
    fn the_manifest_removes_only_our_own_earlier_files() {
        let dir = tempfile::tempdir().expect("temp dir");
        let d = dir.path();
        let ours = |n: &str| n.ends_with(".png");
        let mut first = OutputSet::new();
        first.add(d.join("a.png"), b"1".to_vec());
        first.add(d.join("b.png"), b"1".to_vec());
        assert!(first.manifest(d, ours).unwrap().is_empty());
        first.write().unwrap();
        fs::write(d.join("mine.png"), b"user").unwrap();
        let mut second = OutputSet::new();
        second.add(d.join("a.png"), b"2".to_vec());
        assert_eq!(second.manifest(d, ours).unwrap(), vec!["b.png".to_string()]);
        second.write().unwrap();
        assert!(!d.join("b.png").exists());
        assert_eq!(fs::read(d.join("mine.png")).unwrap(), b"user");
        // A tampered manifest naming files outside the folder or of another kind removes nothing.
        let m = Manifest {
            format: MANIFEST_FORMAT.into(),
            note: String::new(),
            files: vec![
                "../victim.png".into(),
                "notes.txt".into(),
                "mine.png".into(),
            ],
        };
        fs::write(d.join(MANIFEST), serde_json::to_vec(&m).unwrap()).unwrap();
        fs::write(d.join("notes.txt"), b"n").unwrap();
        let mut third = OutputSet::new();
        third.add(d.join("a.png"), b"3".to_vec());
        // `mine.png` is now listed (a manifest is trusted for the names it may list), the rest is not.
        assert_eq!(
            third.manifest(d, ours).unwrap(),
            vec!["mine.png".to_string()]
        );
        third.write().unwrap();
        assert!(d.join("notes.txt").exists());
        let left: Vec<_> = fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left.len(), 3, "{left:?}: a.png, notes.txt and the manifest");
    }
}
