//! What a killed commit left behind: finished from its journal, or discarded.

use super::file::{parent_of, sync_dir};
use crate::error::{Error, Result};
use std::path::Path;

pub(super) const STAGING: &str = ".refocus-staging";
pub(super) const JOURNAL: &str = ".journal";

/// Renames every journaled file still in `staging` over its target under
/// `root`, then removes `staging`.
pub(super) fn roll_forward(root: &Path, staging: &Path) -> Result<()> {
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
pub(super) fn discard_dead(parent: &Path, prefix: &str) {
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
pub(super) fn recover(root: &Path) -> Result<()> {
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
