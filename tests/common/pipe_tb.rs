//! The board pixel domain (`hdl::video::video_pipe::VideoPipe`: test source → core or
//! stack → DVI transmitter words) exported and run as Verilog: one testbench
//! builder for `tests/atlys.rs` and `tests/atlys_stack.rs`. The testbench clocks
//! the pipe from reset, moves the slide switches at given cycles and records the
//! three TMDS words and the shift LEDs every cycle from `record_from` on; the
//! checks (software encoder and decoder against the reference) stay in the tests.
#![allow(dead_code)]

use super::hdmi::{export, run_iverilog, run_verilator_skip, work_dir};
use refocus_hdl::boards::BoardConfig;
use refocus_hdl::hdl::video::video_pipe::VideoPipe;
use refocus_hdl::sim::verilog_sim::Simulator;
use rust_hdl::prelude::*;

/// What a run recorded; index = cycles after reset (zeros before `record_from`).
pub struct PipeRun {
    pub words: Vec<[u16; 3]>,
    /// The shift LEDs (`shift_index`) per cycle.
    pub leds: Vec<u8>,
    /// Cycles the source raster leads the display.
    pub lead: usize,
    /// Wall time of build and run (s).
    pub seconds: f64,
}

/// A run of `cycles` cycles after reset, switches at `sw0` and then at each
/// `(cycle, setting)` of `moves`, recorded from cycle `record_from`.
pub struct PipeRunSpec<'a> {
    pub cycles: u64,
    pub sw0: usize,
    pub moves: &'a [(u64, usize)],
    pub record_from: u64,
    /// Scratch directory name (under `target/hdmi-tests/`).
    pub name: &'a str,
    /// Instances whose width warnings are their own tests' business.
    pub skip_width: &'a [&'a str],
}

/// `VideoPipe` for `cfg` exported as module `video_pipe` (24-bit bus for RGB, 8
/// for mono) and its lead.
pub fn export_pipe(cfg: &BoardConfig) -> (String, usize) {
    if cfg.core.channels == 3 {
        let mut uut = VideoPipe::<24>::new(&cfg.pipe().unwrap()).unwrap();
        uut.connect_all();
        let lead = uut.lead();
        (export(&uut, "video_pipe", "// board pixel domain"), lead)
    } else {
        let mut uut = VideoPipe::<8>::new(&cfg.pipe().unwrap()).unwrap();
        uut.connect_all();
        let lead = uut.lead();
        (export(&uut, "video_pipe", "// board pixel domain"), lead)
    }
}

/// The testbench text (module `tb`, instance `dut` of `video_pipe`).
pub fn pipe_testbench(spec: &PipeRunSpec, out: &std::path::Path) -> String {
    let mv: String = spec
        .moves
        .iter()
        .map(|(at, s)| format!("      if (i == {at}) sw = 4'd{s};\n"))
        .collect();
    format!(
        r#"`timescale 1ns/1ps
`default_nettype none
module tb;
  reg clock = 1'b0;
  reg reset = 1'b1;
  reg [3:0] sw = 4'd{sw0};
  wire [9:0] tmds0, tmds1, tmds2;
  wire sync_error;
  wire [3:0] shift_index;
  video_pipe dut(.clock(clock), .reset(reset), .sw(sw), .tmds0(tmds0), .tmds1(tmds1),
                 .tmds2(tmds2), .sync_error(sync_error), .shift_index(shift_index));
  integer i, f;
  initial begin
    f = $fopen("{out}", "w");
    #5 clock = 1'b1; #5 clock = 1'b0;
    reset = 1'b0;
    for (i = 0; i < {n}; i = i + 1) begin
{mv}      if (i >= {from}) $fwrite(f, "%h %h %h %h\n", tmds0, tmds1, tmds2, shift_index);
      #5 clock = 1'b1; #5 clock = 1'b0;
    end
    $fclose(f);
    if (sync_error) $display("FAIL sync_error");
    else $display("PASS video_pipe %0d cycles", i);
    $finish;
  end
endmodule
"#,
        sw0 = spec.sw0,
        n = spec.cycles,
        from = spec.record_from,
        out = out.display()
    )
}

/// Exports the pipe for `cfg`, runs `spec` in `sim` (the testbench fails on
/// `sync_error`) and reads the record back. An X word (Icarus, RAM without an
/// initial value) becomes 0xffff, a word no encoder makes.
pub fn run_pipe(sim: Simulator, cfg: &BoardConfig, spec: &PipeRunSpec) -> PipeRun {
    let t0 = std::time::Instant::now();
    let dir = work_dir(spec.name);
    let (v, lead) = export_pipe(cfg);
    let dut = dir.join("video_pipe.v");
    std::fs::write(&dut, v).unwrap();
    let out = dir.join("tmds.hex");
    let tbp = dir.join("tb_pipe.v");
    std::fs::write(&tbp, pipe_testbench(spec, &out)).unwrap();
    match sim {
        Simulator::Verilator => {
            run_verilator_skip(
                &dir,
                &[&tbp, &dut],
                "tb",
                "PASS video_pipe",
                spec.skip_width,
            );
        }
        Simulator::Icarus => {
            run_iverilog(&dir, &[&tbp, &dut], "tb", "PASS video_pipe");
        }
    }
    let text = std::fs::read_to_string(&out).unwrap();
    let from = spec.record_from as usize;
    let (mut words, mut leds) = (vec![[0u16; 3]; from], vec![0u8; from]);
    for l in text.lines() {
        let v: Vec<u16> = l
            .split(' ')
            .map(|w| u16::from_str_radix(w, 16).unwrap_or(0xffff))
            .collect();
        words.push([v[0], v[1], v[2]]);
        leds.push(v[3] as u8);
    }
    PipeRun {
        words,
        leds,
        lead,
        seconds: t0.elapsed().as_secs_f64(),
    }
}
