//! The HDMI-input Atlys top as ONE simulation (issue 21): the exported
//! `refocus_atlys` (`--input hdmi`, tiny mode: a bit-level 720p frame would be
//! 13.5 ms of simulated time; the tiny raster keeps the same top, clocks and
//! 74.25 MHz plan) in Verilator with every primitive model. The testbench drives
//! TMDS serial bits on the J3 pins: each lane at its own bit phase, the data
//! lanes up to 2.7 pixel periods behind the clock lane, the source's clock 0.5 %
//! fast, then cut (all lanes stopped: loss of signal), then 0.5 % slow at other
//! phases; each bit edge jittered. Through the receiver front end, decoder, core
//! and transmitter, the J2 pins are recorded; here, independently of the design,
//! the bit clock is recovered from J2's clock lane, every lane sampled mid-bit,
//! words decoded and compared word for word with the software encoder of the
//! reference refocus of the input frame (centred, black around); during the cut
//! the display must run on black, and LD6 (`led_input`) follow the input.

mod common;

use common::test_frame;
use refocus_hdl::boards::atlys::hdmi_in::RefocusAtlysHdmi;
use refocus_hdl::boards::BoardConfig;
use refocus_hdl::hdl::video::hdmi_pipe::HdmiPipe;
use refocus_hdl::reference::tmds::TmdsEncoder;
use refocus_hdl::reference::Frame;
use refocus_hdl::sim::tools::{self, require, scratch};
use rust_hdl::prelude::*;
use std::path::PathBuf;
use std::process::Command;

const PRIMS: &[&str] = &[
    "DCM_CLKGEN",
    "PLL_BASE",
    "BUFG",
    "BUFGMUX",
    "BUFPLL",
    "OSERDES2",
    "OBUFDS",
    "IBUFDS",
    "BUFIO2",
    "IODELAY2",
    "ISERDES2",
    "IOBUF",
];

/// Nominal bit period (ps) at 74.25 MHz.
const TB_NOM: f64 = 1e6 / 742.5;
/// Frames of each segment: the clock mux takes the recovered clock after 2^16
/// local clocks (0.88 ms = 226 tiny frames) of receiver lock.
const FRAMES: u64 = 250;
/// Frames of input time the lanes are stopped.
const CUT_FRAMES: u64 = 12;
/// Frames recorded at the end of each segment and of the cut.
const REC_FRAMES: u64 = 8;
/// Data-lane phases (bits behind the clock lane's word) per segment.
const PHASES: [[f64; 3]; 2] = [[3.2, 17.55, 26.85], [5.7, 11.15, 23.4]];
/// Source clock factors: 0.5 % fast, then 0.5 % slow.
const FREQ: [f64; 2] = [1.005, 0.995];
/// Peak jitter of each data-lane bit edge (ps). The clock lane is not jittered:
/// the PLL_BASE model is open loop (it measures CLKIN's period once and runs
/// free), so ±5 ps on the clock lane left its period off by up to 0.07 % and the
/// recovered clock slid a bit every ~140 words against the data (measured: the
/// decoder lost lock every few frames); a real PLL tracks the clock's phase.
const JIT_DATA: f64 = 60.0;
const JIT_CLOCK: f64 = 0.0;
/// Segment A starts here (ps): the local clocks have locked.
const T0: f64 = 3.0e6;

/// The tiny board with HDMI input. `generate` refuses `--input hdmi --video
/// tiny` (no source sends that raster); the simulation builds the same top by
/// giving the raster a placeholder VIC, which only that refusal reads.
fn tiny_hdmi() -> BoardConfig {
    let mut cfg = BoardConfig::tiny().unwrap().with_hdmi_input();
    assert!(cfg.validate().is_err(), "tiny + hdmi is refused to users");
    cfg.video.vic = Some(0);
    cfg.validate().unwrap();
    cfg
}

/// One input frame's symbols (identical every frame: DC balance resets in
/// blanking), per lane.
fn frame_symbols(cfg: &BoardConfig, f: &Frame) -> Vec<[u16; 3]> {
    let mode = cfg.video.mode;
    let fc = mode.frame_cycles();
    let mut enc = [TmdsEncoder::new(); 3];
    let two: Vec<[u16; 3]> = (0..2 * fc)
        .map(|n| {
            let (x, y) = mode.advance(n);
            cfg.expected_symbols(f, &mut enc, x, y)
        })
        .collect();
    assert_eq!(two[..fc as usize], two[fc as usize..], "frames repeat");
    two[..fc as usize].to_vec()
}

/// Segment `s` timing: start (ps) and bit period.
fn segment(s: usize, fc: u64) -> (f64, f64) {
    let tb_a = TB_NOM / FREQ[0];
    let tb_b = TB_NOM / FREQ[1];
    let t_b = T0 + (FRAMES * fc * 10) as f64 * tb_a + (CUT_FRAMES * fc * 10) as f64 * TB_NOM;
    if s == 0 {
        (T0, tb_a)
    } else {
        (t_b, tb_b)
    }
}

fn lane_process(
    name: &str,
    sig: &str,
    value: &str,
    phase: [f64; 2],
    jit: f64,
    seed: u32,
    fc: u64,
) -> String {
    let (ta, tba) = segment(0, fc);
    let (tb, tbb) = segment(1, fc);
    let bits = FRAMES * fc * 10;
    format!(
        r#"  initial begin : {name}
    integer k, s, seg;
    real t, t0, tb, ph;
    s = {seed};
    {sig} = 1'b0;
    for (seg = 0; seg < 2; seg = seg + 1) begin
      t0 = seg == 0 ? {ta:.3} : {tb:.3};
      tb = seg == 0 ? {tba:.6} : {tbb:.6};
      ph = seg == 0 ? {pa:.3} : {pb:.3};
      for (k = 0; k < {bits}; k = k + 1) begin
        s = s * 1103515245 + 12345;
        t = t0 + (k + ph) * tb + ((((s >> 12) & 1023) / 1023.0) - 0.5) * {j2:.3};
        while ($realtime + 1000000.0 < t) #1000000.0 s = s;
        #(t - $realtime) {sig} = {value};
      end
      {sig} = 1'b0;
    end
  end
"#,
        pa = phase[0],
        pb = phase[1],
        j2 = 2.0 * jit
    )
}

fn testbench(fc: u64) -> String {
    let mut lanes = lane_process(
        "lane_ck",
        "ck",
        "(k % 10) >= 5",
        [0.0, 0.0],
        JIT_CLOCK,
        7,
        fc,
    );
    for (l, (pa, pb)) in PHASES[0].iter().zip(&PHASES[1]).enumerate() {
        lanes.push_str(&lane_process(
            &format!("lane_d{l}"),
            &format!("d{l}"),
            &format!("sym{l}[(k / 10) % {fc}][k % 10]"),
            [*pa, *pb],
            JIT_DATA,
            100 + l as u32,
            fc,
        ));
    }
    let fr = |s: usize| (fc * 10) as f64 * segment(s, fc).1;
    let (ta, _) = segment(0, fc);
    let (tb, _) = segment(1, fc);
    let a_end = ta + FRAMES as f64 * fr(0);
    let windows = [
        (a_end - REC_FRAMES as f64 * fr(0), a_end),
        (tb - REC_FRAMES as f64 * (fc * 10) as f64 * TB_NOM, tb),
        (
            tb + (FRAMES - REC_FRAMES) as f64 * fr(1),
            tb + FRAMES as f64 * fr(1),
        ),
    ];
    let rec: String = windows
        .iter()
        .map(|(a, b)| format!("($realtime >= {a:.1} && $realtime < {b:.1})"))
        .collect::<Vec<_>>()
        .join(" || ");
    format!(
        r#"`timescale 1ps / 1fs
`default_nettype none
module tb;
  reg clk100 = 1'b0, reset_n = 1'b0;
  reg ck = 1'b0, d0 = 1'b0, d1 = 1'b0, d2 = 1'b0;
  reg [9:0] sym0 [0:{last}];
  reg [9:0] sym1 [0:{last}];
  reg [9:0] sym2 [0:{last}];
  wire scl, sda;
  pullup(scl);
  pullup(sda);
  wire led_locked, led_sync_error, led_input;
  wire [3:0] led_shift;
  wire ck_p, ck_n, d0p, d0n, d1p, d1n, d2p, d2n;
  refocus_atlys dut(.clk100(clk100), .reset_n(reset_n), .sw(4'd0), .led_locked(led_locked),
    .led_sync_error(led_sync_error), .led_shift(led_shift), .led_input(led_input),
    .hdmi_clk_p(ck_p), .hdmi_clk_n(ck_n), .hdmi_d0_p(d0p), .hdmi_d0_n(d0n),
    .hdmi_d1_p(d1p), .hdmi_d1_n(d1n), .hdmi_d2_p(d2p), .hdmi_d2_n(d2n),
    .hdmi_in_clk_p(ck), .hdmi_in_clk_n(~ck), .hdmi_in_d0_p(d0), .hdmi_in_d0_n(~d0),
    .hdmi_in_d1_p(d1), .hdmi_in_d1_n(~d1), .hdmi_in_d2_p(d2), .hdmi_in_d2_n(~d2),
    .hdmi_in_scl(scl), .hdmi_in_sda(sda));
  always #5000 clk100 = ~clk100;
  integer f, g, n;
  initial begin
    $readmemh("sym0.hex", sym0);
    $readmemh("sym1.hex", sym1);
    $readmemh("sym2.hex", sym2);
    f = $fopen("j2.txt", "w");
    g = $fopen("led.txt", "w");
    #100000 reset_n = 1'b1;
  end
  always @(ck_p or d0p or d1p or d2p) if ({rec})
    $fwrite(f, "%0.1f %b%b%b%b\n", $realtime, ck_p, d0p, d1p, d2p);
  always @(led_input or led_locked or led_sync_error)
    $fwrite(g, "%0.1f %b %b %b\n", $realtime, led_input, led_locked, led_sync_error);
{lanes}  initial begin
    for (n = 0; n < {run_us}; n = n + 1) #1000000.0 f = f;
    $fclose(f);
    $fclose(g);
    $display("PASS hdmi_chain");
    $finish;
  end
endmodule
`default_nettype wire
"#,
        last = fc - 1,
        run_us = ((tb + FRAMES as f64 * fr(1)) / 1e6).ceil() as u64 + 1
    )
}

/// Words on J2 decoded from pin changes: (start time, [lane0, lane1, lane2]).
fn decode_pins(text: &str) -> Vec<(f64, [u16; 3])> {
    let ev: Vec<(f64, [bool; 4])> = text
        .lines()
        .map(|l| {
            let (t, b) = l.split_once(' ').unwrap();
            let v: Vec<bool> = b.chars().map(|c| c == '1').collect();
            (t.parse().unwrap(), [v[0], v[1], v[2], v[3]])
        })
        .collect();
    let at = |t: f64, lane: usize| -> bool {
        let i = ev.partition_point(|e| e.0 <= t);
        i > 0 && ev[i - 1].1[lane]
    };
    // a word starts where the clock lane falls (bits 0-4 low, 5-9 high)
    let starts: Vec<f64> = ev
        .windows(2)
        .filter(|w| w[0].1[0] && !w[1].1[0])
        .map(|w| w[1].0)
        .collect();
    starts
        .windows(2)
        .filter(|w| w[1] - w[0] < 1.5 * 10.0 * TB_NOM)
        .map(|w| {
            let bit = (w[1] - w[0]) / 10.0;
            let mut words = [0u16; 3];
            for (l, word) in words.iter_mut().enumerate() {
                for i in 0..10 {
                    *word |= (at(w[0] + (i as f64 + 0.5) * bit, l + 1) as u16) << i;
                }
            }
            (w[0], words)
        })
        .collect()
}

/// Whole frames of `want` (one frame, repeating) found in `words`: returns (index
/// of the first word of the first whole frame matching, frames matched in a row
/// to the end of the record).
fn frames_matching(words: &[(f64, [u16; 3])], want: &[[u16; 3]]) -> Option<(usize, usize)> {
    let fc = want.len();
    let i0 = (0..words.len().saturating_sub(fc))
        .find(|&i| (0..fc).all(|k| words[i + k].1 == want[k]))?;
    let mut n = 0;
    while i0 + (n + 1) * fc <= words.len() && (0..fc).all(|k| words[i0 + n * fc + k].1 == want[k]) {
        n += 1;
    }
    Some((i0, n))
}

#[test]
fn hdmi_input_top_whole_chain_verilator_tiny() {
    if !require("verilator").unwrap() {
        return;
    }
    let t0 = std::time::Instant::now();
    let cfg = tiny_hdmi();
    let c = &cfg.core;
    let input = test_frame(c.width(), c.height(), 3, 0, 21);
    let out = refocus_hdl::reference::refocus_interp(
        &input,
        c.m,
        c.shifts[0],
        c.model,
        c.interp,
        c.anchor,
    )
    .unwrap();
    let mode = cfg.video.mode;
    let fc = mode.frame_cycles();
    let dir = scratch(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hdmi_chain")).unwrap();
    let sym = frame_symbols(&cfg, &input);
    for l in 0..3 {
        let hex: String = sym.iter().map(|w| format!("{:03x}\n", w[l])).collect();
        std::fs::write(dir.join(format!("sym{l}.hex")), hex).unwrap();
    }
    let mut top = RefocusAtlysHdmi::<24>::new(&cfg).unwrap();
    top.connect_all();
    let v = refocus_hdl::gen::verilog::export_verilog(
        &top,
        "refocus_atlys",
        &["refocus_atlys --input hdmi --video tiny (tests/hdmi_chain.rs)".into()],
    )
    .unwrap();
    std::fs::write(dir.join("refocus_atlys.v"), v).unwrap();
    std::fs::write(dir.join("tb.v"), testbench(fc)).unwrap();
    let prims = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("testbench/primitives");
    let mut cmd = tools::verilator_command("tb", tools::CxxEffort::Long);
    cmd.args(["--default-language", "1364-2005", "tb.v", "refocus_atlys.v"])
        .args(PRIMS.iter().map(|p| prims.join(format!("{p}.v"))));
    tools::run(&mut cmd, &dir).unwrap();
    let t1 = std::time::Instant::now();
    let log = tools::run(&mut Command::new(dir.join("obj/Vtb")), &dir).unwrap();
    eprintln!(
        "hdmi_chain: verilator build {:.1}s, run {:.1}s",
        (t1 - t0).as_secs_f64(),
        t1.elapsed().as_secs_f64()
    );
    assert!(log.contains("PASS hdmi_chain"), "{log}");
    let words = decode_pins(&std::fs::read_to_string(dir.join("j2.txt")).unwrap());
    // the three recorded windows, split where the record jumps
    let mut parts: Vec<Vec<(f64, [u16; 3])>> = vec![vec![]];
    for w in words {
        if let Some(&(t, _)) = parts.last().unwrap().last() {
            if w.0 - t > 100.0 * TB_NOM {
                parts.push(vec![]);
            }
        }
        parts.last_mut().unwrap().push(w);
    }
    assert_eq!(parts.len(), 3, "three recorded windows");
    let want = frame_symbols(&cfg, &out);
    let black = frame_symbols(&cfg, &Frame::from_fn(out.width, out.height, 3, |_, _, _| 0));
    let uut = HdmiPipe::<24>::new(&cfg.pipe().unwrap()).unwrap();
    let mut lat = vec![];
    for (s, part) in [(0usize, &parts[0]), (1, &parts[2])] {
        let (i0, n) = frames_matching(part, &want)
            .unwrap_or_else(|| panic!("segment {s}: no output frame equals the reference"));
        let frames_in = (part.len() - i0) / fc as usize;
        assert!(
            n >= frames_in.max(1) && n >= REC_FRAMES as usize - 2,
            "segment {s}: {n} of {frames_in} frames"
        );
        // latency: input frame start (pins) to output frame start (pins), in pixels
        let (ts, tb) = segment(s, fc);
        let px = 10.0 * tb;
        let l = (((part[i0].0 - ts) / px).round() as u64) % fc;
        eprintln!("segment {s}: {n} whole output frames = reference; latency {l} pixel clocks (lead {}, TMDS delay {})", uut.lead(), HdmiPipe::<24>::tmds_delay());
        lat.push(l);
    }
    let (_, nb) = frames_matching(&parts[1], &black).expect("black during the cut");
    assert!(nb >= 2, "{nb} whole black frames during the cut");
    assert!(lat[0].abs_diff(lat[1]) <= 1, "latency {lat:?}");
    // LD6: on at the end of each segment, off during the cut
    let leds: Vec<(f64, bool)> = std::fs::read_to_string(dir.join("led.txt"))
        .unwrap()
        .lines()
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w[0].parse().unwrap(), w[1] == "1")
        })
        .collect();
    let led_at = |t: f64| {
        let i = leds.partition_point(|e| e.0 <= t);
        i > 0 && leds[i - 1].1
    };
    let (tb0, _) = segment(1, fc);
    assert!(led_at(parts[0].last().unwrap().0), "LD6 on with input");
    assert!(!led_at(tb0 - 1000.0), "LD6 off during the cut");
    assert!(led_at(parts[2].last().unwrap().0), "LD6 on after relock");
    eprintln!("hdmi_chain total {:.1}s", t0.elapsed().as_secs_f64());
}
