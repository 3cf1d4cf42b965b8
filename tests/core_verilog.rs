//! The exported Verilog of the core in Icarus and Verilator, against the
//! software reference (the rust-hdl simulation alone proves nothing about the
//! Verilog: RUST-HDL-NOTES pitfall 1).

use refocus_hdl::gen::core::{core_verilog, CORE_TOP};
use refocus_hdl::hdl::core::CoreConfig;
use refocus_hdl::reference::{refocus, Frame, Model};
use refocus_hdl::sim::stimulus::{assemble, build, first_mismatch, StreamTiming};
use refocus_hdl::sim::tools::require;
use refocus_hdl::sim::verilog_sim::{run_stream, Dut, Simulator};
use std::path::PathBuf;

fn noise_frame(w: usize, h: usize, c: usize, seed: u32) -> Frame {
    let mut s = seed.wrapping_mul(2654435761).wrapping_add(1);
    Frame::from_fn(w, h, c, |_, _, _| {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        (s >> 24) as u8
    })
}

fn dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("core_verilog")
        .join(name)
}

/// Runs every shift of `cfg` (one frame each, then one more of the first) in `sim`.
fn check(sim: Simulator, cfg: &CoreConfig, name: &str) {
    if !require(sim.tool()).unwrap() {
        return;
    }
    let (v, t) = core_verilog(cfg).unwrap();
    let st = StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        t.min_line_idle,
        t.min_frame_idle_lines,
    );
    let n = cfg.shifts.len();
    let frames: Vec<Frame> = (0..=n)
        .map(|i| {
            noise_frame(
                cfg.width(),
                cfg.height(),
                cfg.channels,
                i as u32 * 31 + cfg.m as u32,
            )
        })
        .collect();
    let sels: Vec<u8> = (0..=n).map(|i| (i % n) as u8).collect();
    let stim = build(&frames, &sels, &st);
    let drain = t.latency_cycles(st.line_period) + 2 * st.line_period;
    let out = run_stream(
        sim,
        &dir(name),
        &v,
        CORE_TOP,
        8 * cfg.channels,
        n > 1,
        &stim,
        drain,
    )
    .unwrap();
    let got = assemble(&out, cfg.width(), cfg.height(), cfg.channels).unwrap();
    let expected: Vec<Frame> = frames
        .iter()
        .zip(&sels)
        .map(|(f, &s)| refocus(f, cfg.m, cfg.shifts[s as usize], cfg.model).unwrap())
        .collect();
    if let Some(msg) = first_mismatch(&expected, &got, sim.tool()) {
        panic!("{name}: {msg}");
    }
}

#[test]
fn icarus_small_multishift() {
    let cfg = CoreConfig {
        m: 3,
        lenses: (4, 3),
        channels: 3,
        shifts: vec![-3, -1, 0, 1, 2, 3, 6],
        model: Model::Lut { frac_bits: 4 },
    };
    check(Simulator::Icarus, &cfg, "icarus_small");
}

#[test]
fn verilator_small_multishift() {
    let cfg = CoreConfig {
        m: 3,
        lenses: (4, 3),
        channels: 3,
        shifts: vec![-3, -1, 0, 1, 2, 3, 6],
        model: Model::Lut { frac_bits: 4 },
    };
    check(Simulator::Verilator, &cfg, "verilator_small");
}
