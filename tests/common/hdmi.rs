//! Helpers shared by the HDMI/board tests (`tests/tmds.rs`, `video_timing.rs`,
//! `serializer.rs`, `xilinx_primitives.rs`, `atlys.rs`): tool discovery, scratch
//! directories, export, and the crate's self-checking testbench runner
//! (`refocus_hdl::sim::verilog_sim::run_selfcheck`) with panics for tests.
#![allow(dead_code)]

use refocus_hdl::sim::verilog_sim::{run_selfcheck, SelfCheck, Simulator};
use rust_hdl::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Export through `gen::verilog::export_verilog` (checks, renames `top` → `name`,
/// `$` → `__`, `default_nettype none`); `header` is one `// ...` line.
pub fn export<U: Block>(uut: &U, name: &str, header: &str) -> String {
    let h = header.trim_start_matches("//").trim().to_string();
    refocus_hdl::gen::verilog::export_verilog(uut, name, &[h]).expect("export_verilog")
}

pub fn require_tools() -> bool {
    std::env::var("REFOCUS_REQUIRE_TOOLS")
        .map(|v| v == "1")
        .unwrap_or(false)
}

/// True when `tool` runs; panics when it is missing and tools are required.
pub fn have(tool: &str) -> bool {
    let ok = Command::new(tool)
        .arg(if tool == "tclsh" { "/dev/null" } else { "-V" })
        .output()
        .is_ok();
    if !ok {
        if require_tools() {
            panic!("{tool} not found and REFOCUS_REQUIRE_TOOLS=1");
        }
        eprintln!("SKIP: {tool} not found");
    }
    ok
}

/// A fresh scratch directory under `target/hdmi-tests/`.
pub fn work_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("hdmi-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    let so = String::from_utf8_lossy(&out.stdout).to_string();
    let se = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{cmd:?} failed\n{so}\n{se}");
    so + &se
}

/// Runs a self-checking testbench in Icarus; asserts the PASS line.
pub fn run_iverilog(dir: &Path, files: &[&Path], top: &str, pass: &str) -> String {
    let tb = SelfCheck {
        files,
        top,
        pass,
        skip_width: &[],
    };
    run_selfcheck(Simulator::Icarus, dir, &tb).unwrap_or_else(|e| panic!("{e}"))
}

/// Builds and runs a self-checking testbench with Verilator `--binary`; asserts PASS
/// and no arithmetic width warnings.
pub fn run_verilator(dir: &Path, files: &[&Path], top: &str, pass: &str) -> String {
    run_verilator_skip(dir, files, top, pass, &[])
}

/// [`run_verilator`], not checking the widths of instances under `skip`.
pub fn run_verilator_skip(
    dir: &Path,
    files: &[&Path],
    top: &str,
    pass: &str,
    skip: &[&str],
) -> String {
    let tb = SelfCheck {
        files,
        top,
        pass,
        skip_width: skip,
    };
    let t0 = std::time::Instant::now();
    let out = run_selfcheck(Simulator::Verilator, dir, &tb).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "verilator build+run of {top}: {:.2}s",
        t0.elapsed().as_secs_f64()
    );
    out
}
