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

/// How hard g++ works on a Verilator model. A rust-hdl core is megabytes of
/// C++, so for a short run the compile dominates: measured on a 7-shift m = 7
/// core (2.4 MB of C++, 16 k cycles), Verilator's default (per-file objects at
/// `-Os`) costs 45 CPU-s to build and 0.7 s to run; one translation unit at
/// `-O0` with the run-time library from ccache, 5 CPU-s and 1.4 s. Per-file
/// objects at `-O1` build in 34 CPU-s and run 2x faster than `-Os`, so long
/// runs (whole frames) take that.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CxxEffort {
    /// Build fast, run slowly: tests of a few hundred thousand cycles.
    Quick,
    /// Build slower, run 4x faster: whole frames.
    Long,
}

impl CxxEffort {
    /// Break-even measured at about 0.4 M cycles on the core above.
    pub fn for_cycles(cycles: usize) -> CxxEffort {
        if cycles < 300_000 {
            CxxEffort::Quick
        } else {
            CxxEffort::Long
        }
    }
}

/// The `-MAKEFLAGS` arguments for a `verilator --binary` build at `effort`
/// (ccache for the run-time library when it is installed).
pub fn verilator_make_args(effort: CxxEffort) -> Vec<String> {
    let vars: &[&str] = match effort {
        CxxEffort::Quick => &[
            "VM_PARALLEL_BUILDS=0",
            "OPT_FAST=-O0",
            "OPT_SLOW=-O0",
            "OPT_GLOBAL=-O0",
        ],
        CxxEffort::Long => &["OPT_FAST=-O1", "OPT_SLOW=-O0", "OPT_GLOBAL=-O1"],
    };
    let mut args = Vec::new();
    for v in vars
        .iter()
        .copied()
        .chain(available("ccache").then_some("OBJCACHE=ccache"))
    {
        args.push("-MAKEFLAGS".to_string());
        args.push(v.to_string());
    }
    args
}

/// `verilator --binary --timing` for testbench top `top`, objects in `obj/`,
/// lint waived (the width lint is its own test); the caller adds the files and
/// runs it in its directory with [`run`]. The model is `obj/V<top>`.
pub fn verilator_command(top: &str, effort: CxxEffort) -> Command {
    let mut c = Command::new("verilator");
    c.args([
        "--binary",
        "--timing",
        "-O1",
        "-Wno-fatal",
        "-Wno-lint",
        "-Wno-style",
        "--top-module",
        top,
        "-Mdir",
        "obj",
        "-j",
        "2",
    ])
    .args(verilator_make_args(effort));
    c
}
