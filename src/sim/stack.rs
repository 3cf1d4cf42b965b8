//! The exported focal-stack core (`refocus_stack`) in Verilator or Icarus with
//! its `out_depth` port: a pass-through wrapper puts the depth above the pixel
//! bus, so the stream testbench records pixel and depth of every valid cycle.

use super::rusthdl::StackOut;
use super::stimulus::{InCycle, OutPixel};
use super::tools::CxxEffort;
use super::verilog_sim::{run_stream_effort, Dut, Simulator};
use crate::error::Result;
use crate::gen::stack::stack_verilog;
use crate::hdl::stack::{StackHwConfig, STACK_TOP};
use std::path::Path;

/// The wrapper's module name (test harness only, never generated into `hdl_out/`).
pub const STACK_TAP: &str = "refocus_stack_tap";

/// `refocus_stack` with `out_data = {out_depth, pixel}` (8·C + 8 bits); the
/// input bus is as wide (the stream testbench has one width), only its low
/// 8·C bits reach the core.
pub fn tap_verilog(channels: usize) -> String {
    let dw = 8 * channels;
    let w = dw + 8;
    format!(
        "\n// Test wrapper: {STACK_TOP}'s out_depth above its out_data.\n\
         module {STACK_TAP}(clock, reset, in_valid, in_sof, in_data, shift_sel, out_valid, out_sof, out_data);\n\
         \x20   input wire clock;\n\
         \x20   input wire reset;\n\
         \x20   input wire in_valid;\n\
         \x20   input wire in_sof;\n\
         \x20   input wire [{hi}:0] in_data;\n\
         \x20   input wire [3:0] shift_sel;\n\
         \x20   output wire out_valid;\n\
         \x20   output wire out_sof;\n\
         \x20   output wire [{hi}:0] out_data;\n\
         \x20   {STACK_TOP} stack(.clock(clock), .reset(reset), .in_valid(in_valid), .in_sof(in_sof),\n\
         \x20       .in_data(in_data[{lo}:0]), .shift_sel(shift_sel), .out_valid(out_valid),\n\
         \x20       .out_sof(out_sof), .out_data(out_data[{lo}:0]), .out_depth(out_data[{hi}:{dw}]));\n\
         endmodule\n",
        hi = w - 1,
        lo = dw - 1,
    )
}

/// Exports the stack core for `cfg` ([`stack_verilog`]) and runs it
/// ([`run_exported_stack`]).
pub fn run_stack_verilog(
    sim: Simulator,
    dir: &Path,
    cfg: &StackHwConfig,
    stim: &[InCycle],
    drain: usize,
    effort: CxxEffort,
) -> Result<Vec<StackOut>> {
    let (v, _) = stack_verilog(cfg)?;
    run_exported_stack(sim, dir, &v, cfg.channels, stim, drain, effort)
}

/// Runs an exported `refocus_stack` of `channels` channels: `stim` plus
/// `drain` idle cycles in `sim` (Verilator at `effort`); returns every valid
/// output with its depth.
pub fn run_exported_stack(
    sim: Simulator,
    dir: &Path,
    stack_v: &str,
    channels: usize,
    stim: &[InCycle],
    drain: usize,
    effort: CxxEffort,
) -> Result<Vec<StackOut>> {
    let dw = 8 * channels;
    let verilog = stack_v.to_string() + &tap_verilog(channels);
    let dut = Dut {
        verilog: &verilog,
        top: STACK_TAP,
        dw: dw + 8,
        multi: true,
    };
    let out = run_stream_effort(sim, dir, &dut, stim, drain, effort)?;
    let mask = ((1u64 << dw) - 1) as u32;
    Ok(out
        .into_iter()
        .map(|p| StackOut {
            pixel: OutPixel {
                data: p.data & mask,
                ..p
            },
            depth: (p.data >> dw) as u8,
        })
        .collect())
}
