//! Several files under one root, staged then renamed in (module docs of `output`).

use super::file::{check_dir_target, hook, parent_of, sync_dir, write_new};
use super::recovery::{discard_dead, recover, roll_forward, JOURNAL, STAGING};
use super::signals::{interrupted, HeldSignals};
use super::temp::TempDir;
use crate::error::{Error, Result};
use std::path::{Component, Path, PathBuf};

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
        if interrupted() {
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
        if interrupted() {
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

#[cfg(test)]
mod tests {
    use super::super::file::unique_name;
    use super::super::recovery::{JOURNAL, STAGING};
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
}
