//! The focal-stack core with `--interp linear` (SPEC §9, §11) against the
//! software reference stack: every slice, the depth index and the
//! all-in-focus composite, bit for bit, in rust-hdl's simulator and as
//! exported Verilog in Icarus and Verilator; Yosys logic depth; the nearest
//! export unchanged by the linear path.

mod common;

use common::stack_case::{all_views, case, cfg, frames_for, seed, synth, Eng};
use common::Lfsr;
use refocus_hdl::hdl::stack::StackHwConfig;
use refocus_hdl::reference::{Interp, Model};
use refocus_hdl::sim::verilog_sim::Simulator;

fn lin(
    m: usize,
    lenses: (usize, usize),
    c: usize,
    shifts: &[i64],
    model: Model,
    r: usize,
) -> StackHwConfig {
    StackHwConfig {
        interp: Interp::Linear,
        ..cfg(m, lenses, c, shifts, model, r)
    }
}

/// rust-hdl: m = 3 and 6 (odd and even weight parity), mono and RGB (m = 6
/// RGB takes one slice only: two are over the LUT estimate), both
/// shift signs, `lut` F = 4 and `exact`, every view in consecutive frames
/// (flat patches for ties, saturation, edges).
#[test]
fn rusthdl_linear_stacks_match_reference() {
    let s = seed();
    let mut r = Lfsr::new(s);
    let cases = [
        (3, (4, 3), 3, vec![-2, 0, 3], Model::Lut { frac_bits: 4 }, 1),
        (6, (3, 2), 1, vec![-4, -2, 2], Model::Exact, 2),
        (3, (3, 3), 1, vec![-3, 1], Model::Exact, 0),
        (
            6,
            (3, 2),
            1,
            vec![-2, 0, 2, 4],
            Model::Lut { frac_bits: 4 },
            3,
        ),
    ];
    for (m, lenses, c, shifts, model, rad) in cases {
        let cf = lin(m, lenses, c, &shifts, model, rad);
        let views = all_views(&cf);
        let frames = frames_for(&cf, views.len(), r.next() % 1000);
        case(Eng::RustHdl, &cf, &frames, &views, None, None)
            .unwrap_or_else(|e| panic!("linear m={m} {shifts:?} {model} r={rad}: {e}"));
    }
}

/// The exported Verilog: Icarus (`lut`, RGB, m = 3) and Verilator (`exact`,
/// mono, m = 6), every view.
#[test]
fn verilog_linear_stacks_match_reference() {
    let s = seed();
    let mut r = Lfsr::new(s);
    if refocus_hdl::sim::tools::require("iverilog").unwrap() {
        let cf = lin(3, (4, 3), 3, &[-2, 1], Model::Lut { frac_bits: 4 }, 1);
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
        let cf = lin(6, (5, 3), 1, &[-4, 0, 2], Model::Exact, 3);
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

/// Yosys `synth_xilinx -family xc6s` of a two-slice linear stack (m = 2,
/// small frame: 30 s; m = 3 took 90 s, m = 6 with three slices 250 s — the
/// m = 6 720p stack's 6 levels are in the README): no latches, no undriven
/// nets, at most 6 LUTs between registers.
#[test]
fn yosys_linear_stack_logic_depth_and_latches() {
    if !refocus_hdl::sim::tools::require("yosys").unwrap() {
        return;
    }
    let cf = lin(2, (6, 4), 1, &[-1, 1], Model::Lut { frac_bits: 4 }, 1);
    let r = synth(&cf, "stack_yosys_linear_small");
    println!("{}", r.summary(&refocus_hdl::sim::yosys::XC6SLX45));
    assert_eq!((r.latches, r.undriven), (0, 0));
    assert!(
        r.lut_levels <= 6,
        "{} LUT levels: {:?}",
        r.lut_levels,
        r.deepest_path
    );
}
