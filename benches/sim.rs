//! Simulation speed of the paper's core (m = 6, 190 × 120 lenses, RGB, shift 4,
//! lut F = 4): rust-hdl's simulator and the exported Verilog in Verilator, at
//! real 720p input timing. `cargo bench --bench sim`.

use refocus_hdl::gen::core::{core_verilog, CORE_TOP};
use refocus_hdl::gen::testbench::{core_testbench, write_tb_data};
use refocus_hdl::hdl::core::{CoreConfig, RefocusCore};
use refocus_hdl::sim::rusthdl::run_core;
use refocus_hdl::sim::stimulus::{build, StreamTiming};
use refocus_hdl::sim::tools::{available, run, scratch};
use rust_hdl::prelude::*;
use std::process::Command;
use std::time::Instant;

fn main() {
    let cfg = CoreConfig::paper();
    let frames = refocus_hdl::gen::testbench::tb_frames(&cfg);
    let stim = build(&frames[..1], &[0], &StreamTiming::hd720());
    let n: usize = std::env::var("BENCH_CYCLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000);
    let mut core = RefocusCore::<24>::new(&cfg).unwrap();
    core.connect_all();
    let t0 = Instant::now();
    run_core(&mut core, &stim[..n], 0).unwrap();
    let dt = t0.elapsed().as_secs_f64();
    let per_frame = 1650.0 * 750.0 / (n as f64 / dt);
    println!(
        "rust-hdl: {n} cycles in {dt:.2} s = {:.0} cycles/s ({per_frame:.0} s per 720p frame of 1,237,500 cycles)",
        n as f64 / dt
    );
    if !available("verilator") {
        println!("verilator not installed");
        return;
    }
    let dir = scratch(std::env::temp_dir().join("refocus-bench-sim")).unwrap();
    let (v, t) = core_verilog(&cfg).unwrap();
    std::fs::write(dir.join("core.v"), v).unwrap();
    std::fs::write(dir.join("tb.v"), core_testbench(&cfg, &t, "bench").unwrap()).unwrap();
    write_tb_data(&cfg, &dir).unwrap();
    let t0 = Instant::now();
    run(
        Command::new("verilator")
            .args([
                "--binary",
                "--timing",
                "-O2",
                "-Wno-fatal",
                "-Wno-lint",
                "-Wno-style",
                "-j",
                "2",
            ])
            .args([
                "--top-module",
                &format!("{CORE_TOP}_tb"),
                "-Mdir",
                "obj",
                "tb.v",
                "core.v",
            ]),
        &dir,
    )
    .unwrap();
    let build = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    let log = run(
        Command::new(format!("./obj/V{CORE_TOP}_tb"))
            .args(["+input=input.hex", "+golden=golden.hex"]),
        &dir,
    )
    .unwrap();
    let dt = t0.elapsed().as_secs_f64();
    let cycles = 2.0 * 1650.0 * 750.0;
    println!(
        "verilator: build {build:.1} s; 2 frames (2 x 1,237,500 cycles + drain) in {dt:.2} s = {:.2} M cycles/s; {}",
        cycles / dt / 1e6,
        log.lines().find(|l| l.starts_with("PASS") || l.starts_with("FAIL")).unwrap_or("?")
    );
}
