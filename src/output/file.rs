//! Single files written atomically, and the checks on output paths.

use crate::error::{Error, Result};
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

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

pub(super) fn hook(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

/// Writes `bytes` to a new file and fsyncs it, honouring the ENOSPC test hook.
pub(super) fn write_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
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

pub(super) fn sync_dir(d: &Path) {
    // Makes the renames durable; not every file system supports it.
    if let Ok(f) = std::fs::File::open(d) {
        let _ = f.sync_all();
    }
}

pub(super) fn parent_of(path: &Path) -> &Path {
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

/// Output images must be `.png` files in an existing directory.
pub fn check_png_path(p: &Path) -> Result<()> {
    let ext = p
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if ext.as_deref() != Some("png") {
        return Err(Error::usage(format!(
            "{}: output must be a .png file",
            p.display()
        )));
    }
    if p.is_dir() {
        return Err(Error::usage(format!(
            "{}: is a directory, but a PNG file is to be written there",
            p.display()
        )));
    }
    let parent = p.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(d) = parent {
        if d.exists() && !d.is_dir() {
            return Err(Error::usage(format!(
                "{}: {} is a file, not a directory",
                p.display(),
                d.display()
            )));
        }
        if !d.is_dir() {
            return Err(Error::usage(format!(
                "{}: directory {} does not exist",
                p.display(),
                d.display()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;
    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(unique_name(&format!("refocus-output-{name}")));
        std::fs::create_dir_all(&d).unwrap();
        d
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
}
