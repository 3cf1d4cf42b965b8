//! Unique scratch directories, removed on drop.

use super::file::unique_name;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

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

#[cfg(test)]
mod tests {
    use super::*;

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
