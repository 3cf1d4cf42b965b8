//! Everything a command writes, all or nothing.
//!
//! - [`write_atomic`]: one file through a temporary file beside it, fsync,
//!   rename: the path holds the old content or the new, never a part.
//! - [`Tree`]: several files under one root directory (`generate --out`, a
//!   focal stack, `render --truth`, `tradeoff --out`). Guarantees:
//!   1. every path is validated before anything is written (a file where a
//!      directory must go, a directory where a file must go, `..`);
//!   2. every file is written and fsynced into a staging directory on the same
//!      file system (`ROOT/.refocus-staging-*`, or beside ROOT when ROOT does
//!      not exist yet) before any target changes; an error or an interrupt in
//!      this phase (ENOSPC, SIGINT, SIGKILL) leaves every target as it was;
//!   3. then a journal is written and the files are renamed over their targets
//!      (renames only: no data is written, so a full disk cannot strike here);
//!      SIGINT/SIGTERM/SIGHUP are held until the renames are done. A new ROOT
//!      is one rename of the whole staging directory.
//!   4. if the process dies in step 3 anyway (SIGKILL, power), the journal
//!      stays and the next `Tree::commit` to the same ROOT finishes the renames
//!      first (roll forward); staging without a journal is removed (roll back).
//!
//!   Files of the old tree that the new one does not contain are left alone.
//! - [`TempDir`]: a unique scratch directory, removed on drop (also on error).
//! - [`check_not_input`]: refuses an output that is one of the inputs (same
//!   canonical path or same device and inode).
//! - [`out`] / [`outln!`]: stdout that never panics: a closed pipe (EPIPE)
//!   quietly discards the rest of stdout and the command finishes with its own
//!   status; any other write error is an exit-2 one-line error.
//!
//! Test-only hooks (environment, read by the writers here): `REFOCUS_TEST_WRITE_LIMIT=N`
//! makes writes fail with ENOSPC once N bytes were written by this process;
//! `REFOCUS_TEST_WRITE_DELAY_MS=N` sleeps N ms after each staged file.

use crate::error::{Error, Result};
use std::io::Write;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};

static COUNTER: AtomicUsize = AtomicUsize::new(0);
static WRITTEN: AtomicU64 = AtomicU64::new(0);

/// A name no other process or thread uses at the same time: `PREFIX-pid-n`.
pub fn unique_name(prefix: &str) -> String {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    format!("{prefix}-{}-{n}-{t:08x}", std::process::id())
}

fn hook(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

/// Writes `bytes` to a new file and fsyncs it, honouring the ENOSPC test hook.
fn write_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    if let Some(limit) = hook("REFOCUS_TEST_WRITE_LIMIT") {
        let before = WRITTEN.fetch_add(bytes.len() as u64, Ordering::Relaxed);
        if before + bytes.len() as u64 > limit {
            let room = limit.saturating_sub(before) as usize;
            f.write_all(&bytes[..room.min(bytes.len())])?;
            return Err(std::io::Error::from_raw_os_error(28)); // ENOSPC
        }
    }
    f.write_all(bytes)?;
    f.sync_all()
}

fn sync_dir(d: &Path) {
    // Makes the renames durable; not every file system supports it.
    if let Ok(f) = std::fs::File::open(d) {
        let _ = f.sync_all();
    }
}

fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Writes `bytes` to `path` through a temporary file beside it and a rename:
/// `path` gets the whole content or is left as it was.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    check_file_target(path)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = path.with_file_name(unique_name(&format!(".{name}.partial")));
    let result = write_new(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::io(path, e));
    }
    sync_dir(parent_of(path));
    Ok(())
}

/// A file may be written at `p`: it is not a directory and its directory exists.
pub fn check_file_target(p: &Path) -> Result<()> {
    if p.is_dir() {
        return Err(Error::usage(format!(
            "{}: is a directory, but a file is to be written there",
            p.display()
        )));
    }
    let d = parent_of(p);
    if d.exists() && !d.is_dir() {
        return Err(Error::usage(format!(
            "{}: {} is a file, not a directory",
            p.display(),
            d.display()
        )));
    }
    if !d.exists() {
        return Err(Error::usage(format!(
            "{}: directory {} does not exist",
            p.display(),
            d.display()
        )));
    }
    Ok(())
}

/// A directory may be made at `p`: neither it nor an ancestor is a file.
pub fn check_dir_target(p: &Path, opt: &str) -> Result<()> {
    for a in p.ancestors().filter(|a| !a.as_os_str().is_empty()) {
        if a.exists() && !a.is_dir() {
            return Err(Error::usage(format!(
                "{opt} {}: {} is a file, but a directory is to be written there",
                p.display(),
                a.display()
            )));
        }
    }
    Ok(())
}

/// Refuses `output` if it is one of `inputs` (same canonical path, or the same
/// device and inode, e.g. through a hard link): writing it would destroy the input.
pub fn check_not_input(output: &Path, inputs: &[&Path]) -> Result<()> {
    use std::os::unix::fs::MetadataExt;
    let Ok(om) = std::fs::metadata(output) else {
        return Ok(()); // a new file is nobody's input
    };
    for i in inputs {
        let same_path = match (output.canonicalize(), i.canonicalize()) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        };
        let same_inode = std::fs::metadata(i)
            .map(|im| im.dev() == om.dev() && im.ino() == om.ino())
            .unwrap_or(false);
        if same_path || same_inode {
            return Err(Error::usage(format!(
                "{}: is the input {}; writing it would destroy the input (choose another output)",
                output.display(),
                i.display()
            )));
        }
    }
    Ok(())
}

/// A unique scratch directory, removed with everything in it on drop.
#[derive(Debug)]
pub struct TempDir {
    path: PathBuf,
    keep: bool,
}

impl TempDir {
    /// `$TMPDIR/PREFIX-pid-n-…`, created empty.
    pub fn new(prefix: &str) -> Result<TempDir> {
        TempDir::new_in(&std::env::temp_dir(), prefix)
    }
    /// `DIR/PREFIX-pid-n-…`, created empty (`DIR` is created if needed).
    pub fn new_in(dir: &Path, prefix: &str) -> Result<TempDir> {
        let path = dir.join(unique_name(prefix));
        std::fs::create_dir_all(&path).map_err(|e| Error::io(&path, e))?;
        Ok(TempDir { path, keep: false })
    }
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// Keeps the directory (for inspection) instead of removing it on drop.
    pub fn keep(mut self) -> PathBuf {
        self.keep = true;
        self.path.clone()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if !self.keep {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}

const STAGING: &str = ".refocus-staging";
const JOURNAL: &str = ".journal";

/// Several files under one root, written all or nothing (see the module docs):
/// collected in memory, then [`Tree::commit`]. For output too big to hold at
/// once (a focal stack), [`Staged`] writes each file as it comes.
pub struct Tree {
    root: PathBuf,
    files: Vec<(PathBuf, Vec<u8>)>,
    /// The option that names the root, for messages (`--out`).
    opt: String,
}

impl Tree {
    pub fn new(root: &Path, opt: &str) -> Tree {
        Tree {
            root: root.to_path_buf(),
            files: vec![],
            opt: opt.to_string(),
        }
    }
    /// Adds a file at `rel` (relative to the root).
    pub fn add(&mut self, rel: impl Into<PathBuf>, bytes: impl Into<Vec<u8>>) {
        self.files.push((rel.into(), bytes.into()));
    }
    pub fn root(&self) -> &Path {
        &self.root
    }
    /// The target paths, in the order added.
    pub fn paths(&self) -> Vec<PathBuf> {
        self.files.iter().map(|(r, _)| self.root.join(r)).collect()
    }
    /// Checks every path without writing anything.
    pub fn validate(&self) -> Result<()> {
        let rels: Vec<PathBuf> = self.files.iter().map(|(r, _)| r.clone()).collect();
        validate(&self.root, &self.opt, &rels)
    }
    /// Writes the tree; returns the target paths.
    pub fn commit(self) -> Result<Vec<PathBuf>> {
        let rels: Vec<PathBuf> = self.files.iter().map(|(r, _)| r.clone()).collect();
        let mut st = Staged::begin(&self.root, &self.opt, &rels)?;
        for (rel, bytes) in &self.files {
            st.put(rel, bytes)?;
        }
        st.commit()
    }
}

/// Checks a root and the relative paths of every file to go under it.
pub fn validate(root: &Path, opt: &str, rels: &[PathBuf]) -> Result<()> {
    check_dir_target(root, opt)?;
    for (i, rel) in rels.iter().enumerate() {
        let ok = !rel.as_os_str().is_empty()
            && rel.components().all(|c| matches!(c, Component::Normal(_)));
        if !ok || rels[..i].contains(rel) {
            return Err(Error::usage(format!(
                "{}: not a fresh relative path inside {}",
                rel.display(),
                root.display()
            )));
        }
        let target = root.join(rel);
        if target.is_dir() {
            return Err(Error::usage(format!(
                "{}: is a directory, but a file is to be written there",
                target.display()
            )));
        }
        check_dir_target(parent_of(&target), opt)?;
    }
    Ok(())
}

/// A tree being written: every path validated by [`Staged::begin`], files
/// staged one by one by [`Staged::put`], moved into place by
/// [`Staged::commit`]. Dropped without a commit, it removes what it staged
/// and leaves every target as it was.
pub struct Staged {
    root: PathBuf,
    rels: Vec<PathBuf>,
    put: Vec<bool>,
    staging: Option<TempDir>,
    /// Directories made for a new root (removed if nothing is committed).
    made: Vec<PathBuf>,
    new_root: bool,
    delay: Option<u64>,
    /// SIGINT/SIGTERM/SIGHUP are noted, not fatal, while a tree is staged:
    /// [`Staged::put`] stops at the next file, the staging is removed, then
    /// the signal is re-raised (so an interrupt leaves nothing behind), and
    /// one arriving during the renames waits until they are done.
    _held: HeldSignals,
}

impl Staged {
    pub fn begin(root: &Path, opt: &str, rels: &[PathBuf]) -> Result<Staged> {
        validate(root, opt, rels)?;
        let mut st = Staged {
            root: root.to_path_buf(),
            rels: rels.to_vec(),
            put: vec![false; rels.len()],
            staging: None,
            made: vec![],
            new_root: !root.is_dir(),
            delay: hook("REFOCUS_TEST_WRITE_DELAY_MS"),
            _held: HeldSignals::hold(),
        };
        if st.new_root {
            let parent = parent_of(root).to_path_buf();
            st.made = create_dirs(&parent)?;
            let name = root
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "out".into());
            let prefix = format!(".{name}{STAGING}");
            discard_dead(&parent, &prefix);
            st.staging = Some(TempDir::new_in(&parent, &prefix)?);
        } else {
            recover(root)?;
            st.staging = Some(TempDir::new_in(root, STAGING)?);
        }
        Ok(st)
    }

    fn dir(&self) -> &Path {
        self.staging
            .as_ref()
            .map(TempDir::path)
            .unwrap_or(Path::new("."))
    }

    /// Stages the file `rel` (one of the paths given to `begin`).
    pub fn put(&mut self, rel: impl AsRef<Path>, bytes: &[u8]) -> Result<()> {
        let rel = rel.as_ref();
        if PENDING.load(Ordering::SeqCst) != 0 {
            return Err(Error::Tool("interrupted".into()));
        }
        let i = self
            .rels
            .iter()
            .position(|r| r == rel)
            .filter(|&i| !self.put[i])
            .ok_or_else(|| {
                Error::usage(format!(
                    "{}: not a planned file of this tree",
                    rel.display()
                ))
            })?;
        let p = self.dir().join(rel);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))?;
        }
        write_new(&p, bytes).map_err(|e| Error::io(self.root.join(rel), e))?;
        self.put[i] = true;
        if let Some(ms) = self.delay {
            std::thread::sleep(std::time::Duration::from_millis(ms));
        }
        Ok(())
    }

    /// Moves every staged file into place; returns the target paths.
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        if PENDING.load(Ordering::SeqCst) != 0 {
            // Interrupted while staging: drop (clean up), then the signal acts.
            return Err(Error::Tool("interrupted".into()));
        }
        if let Some(i) = self.put.iter().position(|p| !p) {
            return Err(Error::usage(format!(
                "{}: planned but never written",
                self.rels[i].display()
            )));
        }
        let paths: Vec<PathBuf> = self.rels.iter().map(|r| self.root.join(r)).collect();
        let staging = self.staging.take().expect("staged");
        if self.new_root {
            std::fs::rename(staging.path(), &self.root).map_err(|e| Error::io(&self.root, e))?;
            staging.keep();
            self.made.clear();
            sync_dir(parent_of(&self.root));
            return Ok(paths);
        }
        let mut journal = String::new();
        for rel in &self.rels {
            journal.push_str(&rel.to_string_lossy());
            journal.push('\n');
        }
        let j = staging.path().join(JOURNAL);
        write_new(&j, journal.as_bytes()).map_err(|e| Error::io(&j, e))?;
        sync_dir(staging.path());
        let r = roll_forward(&self.root, staging.path());
        if r.is_err() {
            // Keep the journal: the next commit to this root finishes the job.
            staging.keep();
        }
        r.map(|_| paths)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        self.staging.take();
        remove_made(&self.made);
    }
}

/// Directories of `d` that do not exist yet, created (outermost first).
fn create_dirs(d: &Path) -> Result<Vec<PathBuf>> {
    let mut missing: Vec<PathBuf> = d
        .ancestors()
        .filter(|a| !a.as_os_str().is_empty() && !a.exists())
        .map(Path::to_path_buf)
        .collect();
    missing.reverse();
    std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))?;
    Ok(missing)
}

fn remove_made(made: &[PathBuf]) {
    if let Some(first) = made.first() {
        let _ = std::fs::remove_dir_all(first);
    }
}

/// Renames every journaled file still in `staging` over its target under
/// `root`, then removes `staging`.
fn roll_forward(root: &Path, staging: &Path) -> Result<()> {
    let j = staging.join(JOURNAL);
    let list = std::fs::read_to_string(&j).map_err(|e| Error::io(&j, e))?;
    for rel in list.lines().filter(|l| !l.is_empty()) {
        let from = staging.join(rel);
        if !from.exists() {
            continue; // already moved
        }
        let to = root.join(rel);
        let d = parent_of(&to);
        std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))?;
        std::fs::rename(&from, &to).map_err(|e| Error::io(&to, e))?;
        sync_dir(d);
    }
    std::fs::remove_dir_all(staging).map_err(|e| Error::io(staging, e))?;
    sync_dir(root);
    Ok(())
}

/// Whether the process that made staging directory `name` (`PREFIX-pid-…`)
/// is gone (so what it left may be cleaned up).
fn is_dead(name: &str, prefix: &str) -> bool {
    let pid: Option<u32> = name
        .strip_prefix(prefix)
        .and_then(|r| r.trim_start_matches('-').split('-').next())
        .and_then(|p| p.parse().ok());
    pid.is_some_and(|p| p != std::process::id() && !Path::new(&format!("/proc/{p}")).exists())
}

/// Removes staging a killed writer of a new root left beside it.
fn discard_dead(parent: &Path, prefix: &str) {
    let Ok(rd) = std::fs::read_dir(parent) else {
        return;
    };
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with(prefix) && e.path().is_dir() && is_dead(&name, prefix) {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// Finishes (journal present) or discards (absent) what an earlier, killed
/// commit left under `root`.
fn recover(root: &Path) -> Result<()> {
    let Ok(rd) = std::fs::read_dir(root) else {
        return Ok(());
    };
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if !name.starts_with(STAGING) || !e.path().is_dir() {
            continue;
        }
        let pid: Option<u32> = name
            .strip_prefix(STAGING)
            .and_then(|r| r.trim_start_matches('-').split('-').next())
            .and_then(|p| p.parse().ok());
        // Another live process's staging is not ours to touch.
        let alive = pid
            .is_some_and(|p| p != std::process::id() && Path::new(&format!("/proc/{p}")).exists());
        if alive {
            continue;
        }
        if e.path().join(JOURNAL).is_file() {
            roll_forward(root, &e.path())?;
        } else {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
    Ok(())
}

/// Notes SIGINT, SIGTERM and SIGHUP instead of dying while alive; re-raises
/// the first one that arrived when dropped (with the old disposition).
struct HeldSignals {
    old: Vec<(libc::c_int, libc::sighandler_t)>,
}

static PENDING: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(0);

extern "C" fn note_signal(sig: libc::c_int) {
    PENDING.store(sig, Ordering::SeqCst);
}

impl HeldSignals {
    fn hold() -> HeldSignals {
        let mut old = vec![];
        for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
            // SAFETY: installs an async-signal-safe handler (one atomic store).
            let prev = unsafe {
                libc::signal(
                    sig,
                    note_signal as extern "C" fn(libc::c_int) as libc::sighandler_t,
                )
            };
            old.push((sig, prev));
        }
        HeldSignals { old }
    }
}

impl Drop for HeldSignals {
    fn drop(&mut self) {
        for &(sig, prev) in &self.old {
            // SAFETY: restores the handler that was installed before.
            unsafe { libc::signal(sig, prev) };
        }
        let sig = PENDING.swap(0, Ordering::SeqCst);
        if sig != 0 {
            // SAFETY: delivers the held signal with the original disposition.
            unsafe { libc::raise(sig) };
        }
    }
}

static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes `s` to stdout and flushes. A closed pipe (EPIPE) is not an error:
/// the rest of stdout is discarded and the command goes on to its own exit
/// status; any other failure (`> /dev/full`) is an I/O error (exit 2).
pub fn out(s: &str) -> Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut o = std::io::stdout().lock();
    match o.write_all(s.as_bytes()).and_then(|_| o.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => Err(Error::io("stdout", e)),
    }
}

/// `println!` through [`out`]: `outln!("x = {x}")?`.
#[macro_export]
macro_rules! outln {
    () => { $crate::output::out("\n") };
    ($($t:tt)*) => { $crate::output::out(&format!("{}\n", format_args!($($t)*))) };
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(unique_name(&format!("refocus-output-{name}")));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn tree_replaces_files_and_keeps_others() {
        let d = tmp("tree");
        std::fs::create_dir_all(d.join("a")).unwrap();
        std::fs::write(d.join("a/x.v"), "old").unwrap();
        std::fs::write(d.join("mine.txt"), "user").unwrap();
        let mut t = Tree::new(&d, "--out");
        t.add("a/x.v", "new x");
        t.add("b/c/y.v", "new y");
        t.commit().unwrap();
        assert_eq!(std::fs::read_to_string(d.join("a/x.v")).unwrap(), "new x");
        assert_eq!(std::fs::read_to_string(d.join("b/c/y.v")).unwrap(), "new y");
        assert_eq!(std::fs::read_to_string(d.join("mine.txt")).unwrap(), "user");
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert_eq!(names.len(), 3, "{names:?}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn tree_into_a_new_root_is_one_rename() {
        let d = tmp("newroot");
        let root = d.join("p/q");
        let mut t = Tree::new(&root, "-o");
        t.add("s.png", vec![1u8, 2]);
        t.commit().unwrap();
        assert_eq!(std::fs::read(root.join("s.png")).unwrap(), vec![1, 2]);
        assert_eq!(std::fs::read_dir(d.join("p")).unwrap().count(), 1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn bad_paths_are_refused_before_writing() {
        let d = tmp("bad");
        std::fs::write(d.join("f"), "file").unwrap();
        std::fs::create_dir_all(d.join("dir.v")).unwrap();
        for rel in ["f/x.v", "dir.v", "../x", "ok.v"] {
            let mut t = Tree::new(&d, "--out");
            t.add("first.v", "1");
            t.add(rel, "2");
            if rel == "ok.v" {
                t.add("ok.v", "dup");
            }
            assert!(t.commit().is_err(), "{rel}");
            assert!(!d.join("first.v").exists(), "{rel}");
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_journal_left_by_a_killed_commit_is_rolled_forward() {
        let d = tmp("journal");
        std::fs::write(d.join("x.v"), "old").unwrap();
        // What a commit killed between its renames leaves: journal, one file moved.
        let st = d.join(format!("{STAGING}-999999999-0-0"));
        std::fs::create_dir_all(&st).unwrap();
        std::fs::write(st.join(JOURNAL), "x.v\ny.v\n").unwrap();
        std::fs::write(st.join("x.v"), "new").unwrap();
        std::fs::write(d.join("y.v"), "new y").unwrap();
        // Unjournaled staging of a killed writer is discarded.
        let st2 = d.join(format!("{STAGING}-999999998-0-0"));
        std::fs::create_dir_all(&st2).unwrap();
        std::fs::write(st2.join("x.v"), "half").unwrap();
        let mut t = Tree::new(&d, "--out");
        t.add("z.v", "z");
        t.commit().unwrap();
        assert_eq!(std::fs::read_to_string(d.join("x.v")).unwrap(), "new");
        assert!(!st.exists() && !st2.exists());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn same_file_is_refused() {
        let d = tmp("same");
        let a = d.join("a.png");
        std::fs::write(&a, "x").unwrap();
        std::fs::hard_link(&a, d.join("b.png")).unwrap();
        assert!(check_not_input(&a, &[&a]).is_err());
        assert!(check_not_input(&d.join("b.png"), &[&a]).is_err());
        assert!(check_not_input(&d.join("./a.png"), &[&a]).is_err());
        assert!(check_not_input(&d.join("c.png"), &[&a]).is_ok());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn temp_dirs_are_unique_and_removed_on_drop() {
        let a = TempDir::new("refocus-output-t").unwrap();
        let b = TempDir::new("refocus-output-t").unwrap();
        assert_ne!(a.path(), b.path());
        let p = a.path().to_path_buf();
        std::fs::write(p.join("f"), "x").unwrap();
        drop(a);
        assert!(!p.exists());
    }
}
