//! Video timing generator against `reference::video_timing` and the SPEC §5
//! numbers: tiny mode in rust-hdl, a whole 720p frame in Verilator.

mod common;

use common::hdmi::*;
use rust_hdl::prelude::*;
#[allow(unused_imports)]
use std::path::{Path, PathBuf};
#[allow(unused_imports)]
use std::process::Command;

use refocus_hdl::hdl::video::video_timing::VideoTiming;
use refocus_hdl::reference::video_timing::{RasterPixel, VideoMode};

/// Runs a `VideoTiming` in rust-hdl for `cycles` clocks after a reset and returns
/// what it showed in each clock.
fn sim_timing(mode: &VideoMode, start: u64, cycles: usize) -> Vec<RasterPixel> {
    let mut uut = VideoTiming::new(mode, start).unwrap();
    uut.connect_all();
    let mut sim = Simulation::new();
    sim.add_clock(5, |x: &mut Box<VideoTiming>| x.clock.next = !x.clock.val());
    let got = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let got2 = got.clone();
    sim.add_testbench(move |mut sim: Sim<VideoTiming>| {
        let mut x = sim.init()?;
        x.reset.next = true;
        wait_clock_cycle!(sim, clock, x);
        x.reset.next = false;
        for _ in 0..cycles {
            got2.lock().unwrap().push(RasterPixel {
                hsync: x.hsync.val(),
                vsync: x.vsync.val(),
                de: x.de.val(),
                x: x.x.val().index() as u32,
                y: x.y.val().index() as u32,
            });
            wait_clock_cycle!(sim, clock, x);
        }
        sim.done(x)
    });
    sim.run(Box::new(uut), 20 * (cycles as u64 + 10)).unwrap();
    let v = got.lock().unwrap().clone();
    v
}

#[test]
fn timing_rusthdl_tiny_mode_matches_reference() {
    let m = VideoMode::TINY;
    let n = 2 * m.frame_cycles() as usize + 7;
    let frame = m.frame();
    for start in [0u64, 37] {
        let got = sim_timing(&m, start, n);
        for (i, g) in got.iter().enumerate() {
            let want = frame[((i as u64 + start) % m.frame_cycles()) as usize];
            assert_eq!(*g, want, "start {start}, cycle {i}");
        }
    }
    // the same generator with the 720p parameters: first lines only (rust-hdl is slow)
    let m = VideoMode::CEA_720P60;
    let got = sim_timing(&m, 724 * 1650, 3 * 1650);
    let frame = m.frame();
    for (i, g) in got.iter().enumerate() {
        assert_eq!(*g, frame[724 * 1650 + i], "720p cycle {i}");
    }
}

/// Self-checking testbench for one 720p frame (plus one line): its own counters
/// written from SPEC §5 numbers, and totals counted cycle by cycle.
fn timing_tb_720p(dir: &Path) -> PathBuf {
    let tb = r#"`timescale 1ns/1ps
`default_nettype none
module tb;
  reg clock = 1'b0;
  reg reset = 1'b1;
  wire hsync, vsync, de;
  wire [11:0] x, y;
  video_timing dut(.clock(clock), .reset(reset), .hsync(hsync), .vsync(vsync), .de(de), .x(x), .y(y));
  integer h, v, i, errors, n_de, n_hs, n_vs, n_hs_rise, n_vs_rise, vs_rise_at_hs_rise;
  integer first_de_x, first_de_y, last_de_x, last_de_y;
  reg ehs, evs, ede, phs, pvs;
  initial begin
    errors = 0; n_de = 0; n_hs = 0; n_vs = 0; n_hs_rise = 0; n_vs_rise = 0;
    vs_rise_at_hs_rise = 0; first_de_x = -1; first_de_y = -1; last_de_x = -1; last_de_y = -1;
    phs = 1'b0; pvs = 1'b0;
    #5 clock = 1'b1; #5 clock = 1'b0;
    reset = 1'b0;
    h = 0; v = 0;
    for (i = 0; i < 1650 * 750 + 1650; i = i + 1) begin
      // SPEC §5: 1280 active, 110 front, 40 sync, 220 back; 720, 5, 5, 20; active high
      ehs = (h >= 1280 + 110) && (h < 1280 + 110 + 40);
      ede = (h < 1280) && (v < 720);
      evs = ((v == 725) && (h >= 1390)) || ((v > 725) && (v < 730)) || ((v == 730) && (h < 1390));
      if (hsync !== ehs || vsync !== evs || de !== ede || x !== h || y !== v) begin
        errors = errors + 1;
        if (errors < 10) $display("FAIL at h=%0d v=%0d: hs %b/%b vs %b/%b de %b/%b x %0d y %0d",
                                  h, v, hsync, ehs, vsync, evs, de, ede, x, y);
      end
      if (i < 1650 * 750) begin
        if (de) begin
          n_de = n_de + 1;
          if (first_de_x < 0) begin first_de_x = x; first_de_y = y; end
          last_de_x = x; last_de_y = y;
        end
        if (hsync) n_hs = n_hs + 1;
        if (vsync) n_vs = n_vs + 1;
        if (hsync && !phs) n_hs_rise = n_hs_rise + 1;
        if (vsync && !pvs) begin
          n_vs_rise = n_vs_rise + 1;
          if (hsync && !phs) vs_rise_at_hs_rise = vs_rise_at_hs_rise + 1;
        end
      end
      phs = hsync; pvs = vsync;
      #5 clock = 1'b1; #5 clock = 1'b0;
      h = h + 1;
      if (h == 1650) begin h = 0; v = v + 1; if (v == 750) v = 0; end
    end
    $display("COUNTS de=%0d hsync_cycles=%0d vsync_cycles=%0d hsync_pulses=%0d vsync_pulses=%0d vs_on_hs=%0d first=%0d,%0d last=%0d,%0d",
             n_de, n_hs, n_vs, n_hs_rise, n_vs_rise, vs_rise_at_hs_rise, first_de_x, first_de_y, last_de_x, last_de_y);
    if (n_de != 1280 * 720 || n_hs != 40 * 750 || n_vs != 5 * 1650 || n_hs_rise != 750
        || n_vs_rise != 1 || vs_rise_at_hs_rise != 1 || first_de_x != 0 || first_de_y != 0
        || last_de_x != 1279 || last_de_y != 719)
      errors = errors + 1;
    if (errors == 0) $display("PASS video_timing 720p60 %0d cycles", i);
    else $display("FAIL video_timing %0d errors", errors);
    $finish;
  end
endmodule
"#;
    let p = dir.join("tb_timing.v");
    std::fs::write(&p, tb).unwrap();
    p
}

#[test]
fn timing_verilog_verilator_full_720p_frame() {
    if !have("verilator") {
        return;
    }
    let dir = work_dir("timing_verilator");
    let mut uut = VideoTiming::new(&VideoMode::CEA_720P60, 0).unwrap();
    uut.connect_all();
    let dut = dir.join("video_timing.v");
    std::fs::write(
        &dut,
        export(&uut, "video_timing", "// video timing, CEA-861 720p60"),
    )
    .unwrap();
    let tb = timing_tb_720p(&dir);
    let t0 = std::time::Instant::now();
    let out = run_verilator(&dir, &[&tb, &dut], "tb", "PASS video_timing");
    eprintln!(
        "{out}verilator build+run: {:.1}s",
        t0.elapsed().as_secs_f64()
    );
}
