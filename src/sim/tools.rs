//! Finding the external tools. A test that needs a missing tool skips with a
//! message, unless `REFOCUS_REQUIRE_TOOLS=1` (set by CI), where it fails.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Whether `tool` runs (`tool --version` or `-V`).
pub fn available(tool: &str) -> bool {
    Command::new(tool)
        .arg(if tool == "iverilog" {
            "-V"
        } else {
            "--version"
        })
        .output()
        .map(|o| o.status.success() || tool == "iverilog")
        .unwrap_or(false)
}

/// `Ok(true)` if the tool is here; `Ok(false)` to skip; an error if CI needs it.
pub fn require(tool: &str) -> Result<bool> {
    if available(tool) {
        return Ok(true);
    }
    if std::env::var("REFOCUS_REQUIRE_TOOLS").as_deref() == Ok("1") {
        return Err(Error::Tool(format!(
            "{tool} is required (REFOCUS_REQUIRE_TOOLS=1) but not installed"
        )));
    }
    eprintln!("skipping: {tool} not installed");
    Ok(false)
}

/// Runs a command in `dir`, returning stdout; a failure carries stderr.
pub fn run(cmd: &mut Command, dir: &Path) -> Result<String> {
    let out = cmd
        .current_dir(dir)
        .output()
        .map_err(|e| Error::Tool(format!("cannot run {cmd:?}: {e}")))?;
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    if !out.status.success() {
        return Err(Error::Tool(format!(
            "{:?} failed ({}):\n{}\n{}",
            cmd.get_program(),
            out.status,
            tail(&stdout, 40),
            tail(&String::from_utf8_lossy(&out.stderr), 40)
        )));
    }
    Ok(stdout + &String::from_utf8_lossy(&out.stderr))
}

fn tail(s: &str, n: usize) -> String {
    let lines: Vec<&str> = s.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

/// A fresh scratch directory (removed first if it exists).
pub fn scratch(dir: impl AsRef<Path>) -> Result<PathBuf> {
    let d = dir.as_ref().to_path_buf();
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).map_err(|e| Error::io(&d, e))?;
    Ok(d)
}
