//! The exported `refocus_atlys` (tiny video mode) simulated with our own behavioural
//! Verilog models of the Spartan-6 primitives (`testbench/primitives/`: DCM_CLKGEN,
//! PLL_BASE, BUFG, BUFPLL, OSERDES2, OBUFDS) from the 100 MHz board clock, in Icarus
//! and in Verilator `--timing`.
//!
//! The testbench only drives the board pins and records every change of the four
//! OBUFDS pairs. Here, independently of the design's clocks, the bit clock is
//! recovered from the clock lane (one TMDS clock period = 10 bit times; a falling
//! edge of `0000011111`, LSB first, starts a word), every lane is sampled in the
//! middle of each bit, words are assembled LSB first, decoded with
//! `reference::tmds::decode` and compared, every pixel and sync, with the software
//! reference refocus of the test source, centred with black borders
//! (`BoardConfig::expected_frame`), for two consecutive whole frames; the raw words
//! must also equal the software encoder's (`BoardConfig::expected_symbols`).

use refocus_hdl::boards::BoardConfig;
use refocus_hdl::reference::tmds::{self as swtmds, Decoded};
use refocus_hdl::sim::tools;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Shift index selected with the switches (tiny config: shifts 0, 2).
const SW: usize = 1;

/// The one place the top is built (the board engineer is restructuring this API on
/// branch `board`: adapt here). Tiny video mode, a small RGB test source.
fn tiny_top() -> (BoardConfig, String) {
    let cfg = BoardConfig::tiny().unwrap();
    let v = refocus_hdl::gen::atlys::top_verilog(&cfg).unwrap();
    (cfg, v)
}

/// Our behavioural models of the primitives the transmitter instantiates.
pub fn primitive_models(names: &[&str]) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("testbench/primitives");
    names.iter().map(|n| dir.join(format!("{n}.v"))).collect()
}

const TX_PRIMS: &[&str] = &[
    "DCM_CLKGEN",
    "PLL_BASE",
    "BUFG",
    "BUFPLL",
    "OSERDES2",
    "OBUFDS",
];

/// Simulated time after reset release (ps): lock (~2 µs) plus five tiny frames.
fn run_ps(cfg: &BoardConfig) -> u64 {
    let pixel_ps = 1e6 / cfg.clock.pixel_mhz();
    2_500_000 + (5.0 * cfg.video.mode.frame_cycles() as f64 * pixel_ps) as u64
}

fn testbench(cfg: &BoardConfig, out: &Path) -> String {
    format!(
        r#"`timescale 1ps / 1fs
`default_nettype none
module tb;
  reg clk100 = 1'b0;
  reg reset_n = 1'b0;
  reg [3:0] sw = 4'd{SW};
  wire led_locked, led_sync_error;
  wire [3:0] led_shift;
  wire ck_p, ck_n, d0_p, d0_n, d1_p, d1_n, d2_p, d2_n;
  refocus_atlys dut(.clk100(clk100), .reset_n(reset_n), .sw(sw), .led_locked(led_locked),
    .led_sync_error(led_sync_error), .led_shift(led_shift),
    .hdmi_clk_p(ck_p), .hdmi_clk_n(ck_n), .hdmi_d0_p(d0_p), .hdmi_d0_n(d0_n),
    .hdmi_d1_p(d1_p), .hdmi_d1_n(d1_n), .hdmi_d2_p(d2_p), .hdmi_d2_n(d2_n));
  always #5000 clk100 = ~clk100;   // 100 MHz board oscillator
  integer f;
  real t_lock = -1.0;
  real t_end = 0.0;
  always @(posedge led_locked) if (t_lock < 0.0) t_lock = $realtime;
  always @(ck_p or ck_n or d0_p or d0_n or d1_p or d1_n or d2_p or d2_n)
    $fwrite(f, "%0.1f %b%b%b%b %b%b%b%b\n", $realtime, ck_p, d0_p, d1_p, d2_p,
            ck_n, d0_n, d1_n, d2_n);
  initial begin
    f = $fopen("{out}", "w");
    #200000 reset_n = 1'b1;
    // whole microseconds: Verilator keeps delays in a 32-bit count of the 1 fs
    // precision, a longer single delay would wrap
    repeat ({run_us}) #1000000 t_end = $realtime;
    $fclose(f);
    if (t_lock < 0.0 || !led_locked) $display("FAIL clocks never locked");
    else if (led_sync_error) $display("FAIL sync_error");
    else if (led_shift != 4'd{SW}) $display("FAIL led_shift %0d", led_shift);
    else $display("PASS refocus_atlys locked at %0.1f ns", t_lock / 1000.0);
    $finish;
  end
endmodule
`default_nettype wire
"#,
        out = out.display(),
        run_us = run_ps(cfg).div_ceil(1_000_000)
    )
}

/// One recorded change: time (ps), P levels and N levels of (clock, d0, d1, d2);
/// 2 = x/z.
type Event = (f64, [u8; 4], [u8; 4]);

/// What the display shows at one raster position: (de, hsync, vsync, rgb).
type Shown = (bool, bool, bool, [u8; 3]);

fn parse_events(text: &str) -> Vec<Event> {
    let lv = |c: char| match c {
        '0' => 0u8,
        '1' => 1,
        _ => 2,
    };
    let mut ev: Vec<Event> = vec![];
    for l in text.lines() {
        let mut w = l.split_whitespace();
        let t: f64 = w.next().unwrap().parse().unwrap();
        let p: Vec<u8> = w.next().unwrap().chars().map(lv).collect();
        let n: Vec<u8> = w.next().unwrap().chars().map(lv).collect();
        let e = (t, [p[0], p[1], p[2], p[3]], [n[0], n[1], n[2], n[3]]);
        // several deltas of one time step: the last one holds
        match ev.last_mut() {
            Some(last) if last.0 == t => *last = e,
            _ => ev.push(e),
        }
    }
    ev
}

/// The lanes' words, recovered from the pins only: the clock lane's falling edges
/// start words, bits are sampled in the middle of each tenth of a clock period.
/// `None` where a data bit is X (the core's block RAM has no initial value in
/// Verilog, so the first frames after reset may carry X).
fn recover_words(ev: &[Event], pixel_ps: f64) -> Vec<Option<[u16; 3]>> {
    let level_at = |t: f64| -> &Event {
        let i = ev.partition_point(|e| e.0 <= t);
        &ev[i.saturating_sub(1)]
    };
    let falls: Vec<f64> = ev
        .windows(2)
        .filter(|w| w[0].1[0] == 1 && w[1].1[0] == 0)
        .map(|w| w[1].0)
        .collect();
    assert!(
        falls.len() > 100,
        "clock lane hardly toggles: {} edges",
        falls.len()
    );
    let mut words = vec![];
    for w in falls.windows(2) {
        let period = w[1] - w[0];
        assert!(
            (period - pixel_ps).abs() < 0.002 * pixel_ps,
            "TMDS clock period {period} ps at {} ps, the clock plan says {pixel_ps} ps",
            w[0]
        );
        let mut word = [0u16; 4];
        let mut defined = true;
        for j in 0..10 {
            let e = level_at(w[0] + (j as f64 + 0.5) * period / 10.0);
            for (lane, wl) in word.iter_mut().enumerate() {
                let (p, n) = (e.1[lane], e.2[lane]);
                if lane > 0 && p == 2 && n == 2 {
                    defined = false;
                    continue;
                }
                assert!(
                    p < 2 && n == 1 - p,
                    "lane {lane} at {} ps: P {p} N {n}",
                    e.0
                );
                *wl |= (p as u16) << j;
            }
        }
        assert_eq!(
            word[0],
            refocus_hdl::hdl::video::serializer::CLOCK_LANE_WORD,
            "clock lane word at {} ps",
            w[0]
        );
        words.push(defined.then_some([word[1], word[2], word[3]]));
    }
    words
}

/// Compares the recovered words with the reference for two consecutive whole
/// display frames; returns the word index where the first checked frame starts.
fn check_frames(cfg: &BoardConfig, words: &[Option<[u16; 3]>], who: &str) -> usize {
    let fc = cfg.video.mode.frame_cycles() as usize;
    let frame = cfg.expected_frame(SW).unwrap();
    assert_ne!(
        frame.data,
        cfg.expected_frame(0).unwrap().data,
        "shift must matter"
    );
    assert!(
        frame.data.iter().any(|&v| v != 0),
        "a black test frame proves little"
    );
    let (b, top) = cfg.window();
    let (b, top) = (b as u32, top as u32);
    // per raster position: (de, hsync, vsync, rgb) and the software encoder's words
    let mut enc = [swtmds::TmdsEncoder::new(); 3];
    let expected: Vec<(Shown, [u16; 3])> = (0..fc as u64)
        .map(|i| {
            let (x, y) = cfg.video.mode.advance(i);
            let p = cfg.video.mode.at(x, y);
            let mut rgb = [0u8; 3];
            if p.de
                && x >= b
                && x < b + frame.width as u32
                && y >= top
                && y < top + frame.height as u32
            {
                for (c, v) in rgb.iter_mut().enumerate() {
                    *v = frame.get((x - b) as usize, (y - top) as usize, c);
                }
            }
            (
                (p.de, p.hsync, p.vsync, rgb),
                cfg.expected_symbols(&frame, &mut enc, x, y),
            )
        })
        .collect();
    let decoded_ok = |w: &Option<[u16; 3]>, e: &Shown| -> bool {
        let Some(w) = w else {
            return false;
        };
        let d = w.map(swtmds::decode);
        let (de, hs, vs, rgb) = *e;
        if de {
            d == [
                Decoded::Data(rgb[2]),
                Decoded::Data(rgb[1]),
                Decoded::Data(rgb[0]),
            ]
        } else {
            d == [
                Decoded::Control(((vs as u8) << 1) | hs as u8),
                Decoded::Control(0),
                Decoded::Control(0),
            ]
        }
    };
    // the first display frame that decodes completely (frames before it are the
    // core filling up after reset)
    let start = (0..words.len().saturating_sub(2 * fc))
        .find(|&o| (0..fc).all(|i| decoded_ok(&words[o + i], &expected[i].0)))
        .unwrap_or_else(|| panic!("{who}: no display frame decodes to the reference"));
    assert!(
        start < 3 * fc,
        "{who}: first good frame only at word {start}"
    );
    for k in 0..2 * fc {
        let (w, e) = (&words[start + k], &expected[k % fc]);
        let (x, y) = cfg.video.mode.advance(k as u64);
        assert!(
            decoded_ok(w, &e.0),
            "{who}: display ({x}, {y}) of frame {}: decoded {:?}, want {:?}",
            k / fc,
            w.map(|w| w.map(swtmds::decode)),
            e.0
        );
        assert_eq!(
            w.unwrap(),
            e.1,
            "{who}: TMDS words at display ({x}, {y}), frame {}",
            k / fc
        );
    }
    eprintln!(
        "{who}: {} words recovered, frames from word {start} decode to the reference",
        words.len()
    );
    start
}

fn work_dir(name: &str) -> PathBuf {
    tools::scratch(Path::new(env!("CARGO_TARGET_TMPDIR")).join(name)).unwrap()
}

fn prepare(dir: &Path) -> (BoardConfig, Vec<PathBuf>, PathBuf) {
    let (cfg, v) = tiny_top();
    let dut = dir.join("refocus_atlys.v");
    std::fs::write(&dut, v).unwrap();
    let out = dir.join("lanes.txt");
    let tb = dir.join("tb_atlys.v");
    std::fs::write(&tb, testbench(&cfg, &out)).unwrap();
    let mut files = vec![tb, dut];
    files.extend(primitive_models(TX_PRIMS));
    (cfg, files, out)
}

fn check_run(cfg: &BoardConfig, log: &str, out: &Path, who: &str) {
    assert!(
        !log.contains("FAIL") && !log.contains("ERROR"),
        "{who}:\n{log}"
    );
    assert!(log.contains("PASS refocus_atlys"), "{who}:\n{log}");
    let ev = parse_events(&std::fs::read_to_string(out).unwrap());
    let words = recover_words(&ev, 1e6 / cfg.clock.pixel_mhz());
    check_frames(cfg, &words, who);
}

#[test]
fn atlys_top_with_primitive_models_icarus_decodes_to_reference() {
    if !tools::require("iverilog").unwrap() {
        return;
    }
    let t0 = std::time::Instant::now();
    let dir = work_dir("atlys_prims_icarus");
    let (cfg, files, out) = prepare(&dir);
    let exe = dir.join("sim.vvp");
    let mut c = Command::new("iverilog");
    c.args(["-g2005", "-s", "tb", "-o"]).arg(&exe).args(&files);
    tools::run(&mut c, &dir).unwrap();
    let log = tools::run(Command::new("vvp").arg("-n").arg(&exe), &dir).unwrap();
    eprintln!("{}", log.trim());
    check_run(&cfg, &log, &out, "icarus");
    eprintln!("icarus total {:.1}s", t0.elapsed().as_secs_f64());
}

#[test]
fn atlys_top_with_primitive_models_verilator_decodes_to_reference() {
    if !tools::require("verilator").unwrap() {
        return;
    }
    let t0 = std::time::Instant::now();
    let dir = work_dir("atlys_prims_verilator");
    let (cfg, files, out) = prepare(&dir);
    let mut c = tools::verilator_command("tb", tools::CxxEffort::Long);
    c.args(["--default-language", "1364-2005"]).args(&files);
    tools::run(&mut c, &dir).unwrap();
    let log = tools::run(&mut Command::new(dir.join("obj/Vtb")), &dir).unwrap();
    eprintln!("{}", log.trim());
    check_run(&cfg, &log, &out, "verilator");
    eprintln!("verilator total {:.1}s", t0.elapsed().as_secs_f64());
}
