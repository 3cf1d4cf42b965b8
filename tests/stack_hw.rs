//! The focal-stack core (`refocus_stack`) against the software reference stack
//! (`reference::stack`): every slice, the depth index and the all-in-focus
//! composite, bit for bit, in rust-hdl's simulator and as exported Verilog in
//! Icarus and Verilator (the depth port too); a full 720p frame in
//! Verilator; Yosys fit; `generate --stack` refusals.

mod common;

use common::stack_case::{all_views, case, cfg, frames_for, patchy, seed, synth, Eng};
use common::workdir;
use common::{test_frame, Lfsr};
use refocus_hdl::hdl::stack::expected::expected_view;
use refocus_hdl::hdl::stack::{plan, StackHwConfig};
use refocus_hdl::reference::Model;
use refocus_hdl::sim::rusthdl::run_stack_cfg;
use refocus_hdl::sim::stimulus::{assemble, build, first_mismatch, StreamTiming};
use refocus_hdl::sim::tools::CxxEffort;
use refocus_hdl::sim::verilog_sim::Simulator;

#[test]
fn rusthdl_stacks_match_reference() {
    let s = seed();
    let mut r = Lfsr::new(s);
    // (m, lenses, channels, shifts, model, radius): m not a power of two,
    // both shift signs, every model, mono and RGB, radius 0..=3.
    let cases = [
        (3, (4, 3), 3, vec![-2, 0, 3], Model::Lut { frac_bits: 4 }, 1),
        (5, (3, 2), 1, vec![-5, 1, 4], Model::Exact, 2),
        (
            2,
            (5, 4),
            3,
            vec![-3, -1, 2, 4],
            Model::Lut { frac_bits: 0 },
            0,
        ),
        (
            6,
            (3, 2),
            1,
            vec![-4, -2, 0, 2, 4],
            Model::Lut { frac_bits: 4 },
            3,
        ),
    ];
    for (m, lenses, c, shifts, model, rad) in cases {
        let cf = cfg(m, lenses, c, &shifts, model, rad);
        let views = all_views(&cf);
        let frames = frames_for(&cf, views.len(), r.next() % 1000);
        case(Eng::RustHdl, &cf, &frames, &views, None, None)
            .unwrap_or_else(|e| panic!("m={m} {shifts:?} {model} r={rad}: {e}"));
    }
}

#[test]
fn verilog_stacks_match_reference() {
    let s = seed();
    let mut r = Lfsr::new(s);
    if refocus_hdl::sim::tools::require("iverilog").unwrap() {
        let cf = cfg(3, (4, 3), 1, &[-2, 1], Model::Exact, 1);
        let views = all_views(&cf);
        let frames = frames_for(&cf, views.len(), r.next() % 1000);
        case(
            Eng::Verilog(Simulator::Icarus),
            &cf,
            &frames,
            &views,
            None,
            None,
        )
        .unwrap();
    }
    if refocus_hdl::sim::tools::require("verilator").unwrap() {
        let cf = cfg(
            6,
            (5, 3),
            1,
            &[-4, -2, 0, 2, 4],
            Model::Lut { frac_bits: 4 },
            3,
        );
        let views = all_views(&cf);
        let frames = frames_for(&cf, views.len(), r.next() % 1000);
        case(
            Eng::Verilog(Simulator::Verilator),
            &cf,
            &frames,
            &views,
            None,
            None,
        )
        .unwrap();
    }
}

/// A wrong expectation is caught: the hardware's composite for radius 1 is
/// not the reference's for radius 3 on a textured frame (the check can fail).
#[test]
fn a_wrong_reference_is_detected() {
    let cf = cfg(3, (4, 3), 1, &[-2, 0, 3], Model::Exact, 1);
    let frames = vec![test_frame(cf.width(), cf.height(), 1, 0, 7)];
    let p = plan(&cf).unwrap();
    let st = StreamTiming::tight(
        cf.width(),
        cf.height(),
        p.timing.min_line_idle,
        p.timing.min_frame_idle_lines,
    );
    let stim = build(&frames, &[1], &st);
    let out = run_stack_cfg(
        &cf,
        &stim,
        p.timing.latency_cycles(st.line_period) + 2 * st.line_period,
    )
    .unwrap();
    let px: Vec<_> = out.iter().map(|o| o.pixel).collect();
    let got = assemble(&px, cf.width(), cf.height(), 1).unwrap();
    let wrong = expected_view(
        &StackHwConfig {
            radius: 3,
            ..cf.clone()
        },
        &frames[0],
        1,
    )
    .unwrap();
    let right = expected_view(&cf, &frames[0], 1).unwrap();
    assert_eq!(first_mismatch(&[right], &got, "rusthdl"), None);
    assert!(first_mismatch(&[wrong], &got, "rusthdl").is_some());
}

/// A full 1140 × 720 frame at real 720p timing (1650 × 750 cycles) through a
/// stack core in Verilator: the cheapest stack that is still the paper's
/// frame (m = 6, 190 × 120 lenses, mono, lut F = 4, a' ∈ {−2, 2}: both
/// signs, r = 3), showing the all-in-focus view; every pixel and the depth
/// port of every pixel against the reference stack, and the latency. The run
/// dominates, not the C++ build (measured without ccache: `Quick` 9.7 CPU-s
/// to build + 17.6 to run, `Long` 12.8 + 6.8), so it is built at `Long`.
#[test]
fn verilator_full_720p_frame() {
    if !refocus_hdl::sim::tools::require("verilator").unwrap() {
        return;
    }
    let s = seed();
    let cf = cfg(6, (190, 120), 1, &[-2, 2], Model::Lut { frac_bits: 4 }, 3);
    let f = patchy(cf.width(), cf.height(), 1, s % 1000);
    let t0 = std::time::Instant::now();
    case(
        Eng::Verilog(Simulator::Verilator),
        &cf,
        &[f],
        &[0],
        Some(StreamTiming::hd720()),
        Some(CxxEffort::Long),
    )
    .unwrap();
    println!(
        "full 720p stack frame in Verilator: {:.1} s",
        t0.elapsed().as_secs_f64()
    );
}

/// `generate --stack` refuses what does not fit (exit 2, the numbers and the
/// parameter to change) and options it cannot follow, before writing anything.
#[test]
fn generate_stack_refusals() {
    let bin = env!("CARGO_BIN_EXE_refocus-hdl");
    let out = workdir("stack_refusals");
    let cases: [(&[&str], &[&str]); 5] = [
        (
            &["--stack=-4..=4:2", "--anchor", "first"],
            &["RAMB16", "116", "--stack"],
        ),
        (
            &["--stack=-4..=4:2", "--channels", "1", "--anchor", "first"],
            &["RAMB16", "116"],
        ),
        (&["--focus-radius", "2"], &["--stack"]),
        (
            &["--stack=0,2", "--focus-radius", "16", "--anchor", "first"],
            &["refocus_stack", "--focus-radius"],
        ),
        // The hardware stack is not registered yet: the default anchor is refused.
        (&["--stack=0,2"], &["refocus_stack", "--anchor first"]),
    ];
    for (args, needles) in cases {
        let o = std::process::Command::new(bin)
            .arg("generate")
            .args(args)
            .args(["--board", "none", "--no-synth", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: '{n}' not in: {err}");
        }
        assert!(!out.join("hdl_out").exists(), "{args:?} wrote files");
    }
}

/// Yosys `synth_xilinx -family xc6s` of a five-slice stack (a' = −4..=4 step
/// 2, m = 6) on a small frame: no latches, no undriven nets, at most 6 LUTs
/// between registers (the datapath and counters do not depend on the frame
/// size; only the block RAM does).
#[test] // 140 s of Yosys on an idle machine
fn yosys_stack_logic_depth_and_latches() {
    if !refocus_hdl::sim::tools::require("yosys").unwrap() {
        return;
    }
    let cf = cfg(
        6,
        (24, 16),
        1,
        &[-4, -2, 0, 2, 4],
        Model::Lut { frac_bits: 4 },
        3,
    );
    let r = synth(&cf, "stack_yosys_small");
    println!("{}", r.summary(&refocus_hdl::sim::yosys::XC6SLX45));
    assert_eq!((r.latches, r.undriven), (0, 0));
    assert!(
        r.lut_levels <= 6,
        "{} LUT levels: {:?}",
        r.lut_levels,
        r.deepest_path
    );
}
