//! `refocus … --shift A0..=A1 --all-in-focus -o DIR` (SPEC §11): every slice,
//! the all-in-focus composite and its depth map, written all or nothing.
//!
//! Everything goes into a temporary directory beside `DIR` and is renamed into
//! place at the end, so an interrupted or failed run leaves `DIR` as it was. An
//! existing `DIR` is replaced only when it holds nothing but a previous focal
//! stack's files (so `-o .` cannot wipe a directory of other things).

use super::stack_list::{is_slice_file, slice_names, stack_toml, STACK_TOML};
use crate::error::{Error, Result};
use crate::imageio;
use crate::reference::depth_legend::depth_colour_legend;
use crate::reference::stack::{all_in_focus_with, StackConfig};
use crate::reference::Frame;
use std::path::{Path, PathBuf};

/// Files a focal-stack directory holds besides its slices and `stack.toml`.
const STACK_FILES: [&str; 5] = [
    "all_in_focus.png",
    "depth.png",
    "depth_colour.png",
    "depth_mm.png",
    "distance.toml",
];

/// With `--optics`: the distance of every slice (SPEC §13), as `distance.toml`
/// and a 16-bit `depth_mm.png` (1 mm a level, 65535 = infinity, 0 = outside
/// the model's range).
pub fn run(
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    dir: &Path,
    optics: Option<&super::distance::Setup>,
) -> Result<()> {
    cfg.check()?;
    check_replaceable(dir)?;
    let tmp = beside(dir, "tmp");
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).map_err(|e| Error::io(&tmp, e))?;
    let result = (|| {
        let k = cfg.shifts.len();
        let names = slice_names(&cfg.shifts);
        let aif = all_in_focus_with(frame, m, cfg, |j, s| {
            eprintln!("slice {}/{k}: a' = {}", j + 1, cfg.shifts[j]);
            imageio::save_png(s, &tmp.join(&names[j]))
        })?;
        imageio::save_png(&aif.image, &tmp.join(STACK_FILES[0]))?;
        imageio::save_png(&aif.depth, &tmp.join(STACK_FILES[1]))?;
        let colour = depth_colour_legend(&aif.depth, &cfg.shifts);
        imageio::save_png(&colour, &tmp.join(STACK_FILES[2]))?;
        let list = stack_toml(m, &cfg.shifts, cfg.model, cfg.interp, cfg.anchor);
        let p = tmp.join(STACK_TOML);
        std::fs::write(&p, list).map_err(|e| Error::io(&p, e))?;
        if let Some(o) = optics {
            write_distances(o, cfg, &aif.depth, &tmp)?;
        }
        replace_dir(&tmp, dir)
    })();
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    result?;
    crate::outln!(
        "depth index -> shift a' ({}, {}, anchor {}; also in {STACK_TOML}):",
        cfg.model,
        cfg.interp,
        cfg.anchor
    )?;
    for (j, a) in cfg.shifts.iter().enumerate() {
        crate::outln!("{j:4} {a:+}")?;
    }
    eprintln!(
        "focal stack of {} shifts + all_in_focus.png, depth.png, depth_colour.png, stack.toml (window {}x{}) -> {}",
        cfg.shifts.len(),
        2 * cfg.radius + 1,
        2 * cfg.radius + 1,
        dir.display()
    );
    Ok(())
}

/// `distance.toml` and `depth_mm.png` of a stack (see [`run`]).
fn write_distances(
    o: &super::distance::Setup,
    cfg: &StackConfig,
    depth: &Frame,
    tmp: &Path,
) -> Result<()> {
    use crate::reference::distance::{depth_mm, slices_toml};
    let rows = o.rows(&cfg.shifts);
    let command: Vec<String> = std::env::args().collect();
    let text = format!(
        "# Refocus distance of every slice (SPEC §13), mm from the micro-lens plane; index = row. Regenerate: {}\n# {}\n{}",
        command.join(" "),
        o.note,
        slices_toml(&rows)
    );
    imageio::write_atomic(&tmp.join(STACK_FILES[4]), text.as_bytes())?;
    let slices: Vec<_> = rows.into_iter().map(|r| r.2).collect();
    let raw = imageio::RawImage {
        width: depth.width,
        height: depth.height,
        channels: 1,
        bits: 16,
        data: depth_mm(&depth.data, &slices),
    };
    imageio::write_atomic(&tmp.join(STACK_FILES[3]), &imageio::encode_raw_png(&raw)?)?;
    eprintln!(
        "depth_mm.png: 16-bit, 1 mm a level, 65535 = infinity, 0 = outside the model's range"
    );
    Ok(())
}

/// `.NAME.what-PID` in `dir`'s parent.
fn beside(dir: &Path, what: &str) -> PathBuf {
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "stack".into());
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty());
    parent
        .unwrap_or(Path::new("."))
        .join(format!(".{name}.{what}-{}", std::process::id()))
}

fn is_stack_file(name: &str) -> bool {
    STACK_FILES.contains(&name) || is_slice_file(name)
}

/// Refuses, before any work, a `DIR` that holds anything but a focal stack.
fn check_replaceable(dir: &Path) -> Result<()> {
    if dir.file_name().is_none() {
        return Err(Error::usage(format!(
            "-o {}: name a directory for the focal stack (not . or /)",
            dir.display()
        )));
    }
    if !dir.exists() {
        return Ok(());
    }
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    for e in entries {
        let e = e.map_err(|e| Error::io(dir, e))?;
        let name = e.file_name().to_string_lossy().into_owned();
        if !is_stack_file(&name) || !e.path().is_file() {
            return Err(Error::usage(format!(
                "-o {}: exists and holds {name}, which is not a focal-stack file: choose a new or empty directory",
                dir.display()
            )));
        }
    }
    Ok(())
}

/// Puts the finished `tmp` at `dir`, the old `dir` (if any) out of the way first.
fn replace_dir(tmp: &Path, dir: &Path) -> Result<()> {
    if !dir.exists() {
        return std::fs::rename(tmp, dir).map_err(|e| Error::io(dir, e));
    }
    let old = beside(dir, "old");
    let _ = std::fs::remove_dir_all(&old);
    std::fs::rename(dir, &old).map_err(|e| Error::io(dir, e))?;
    if let Err(e) = std::fs::rename(tmp, dir) {
        let _ = std::fs::rename(&old, dir);
        return Err(Error::io(dir, e));
    }
    std::fs::remove_dir_all(&old).map_err(|e| Error::io(&old, e))
}
