//! The HDMI receiver's serial front end (`hdl::dvi_rx_phy`): TMDS lanes with a
//! sub-bit phase offset per lane and a slow drift are phase-aligned by the IODELAY2
//! loop; the gearbox output, read as a bit stream (bit 0 first), equals the sent
//! bit stream at one fixed offset (a fixed rotation / word slip, which
//! `dvi_rx_decoder` removes) over the whole drift, on every lane, and each lane's
//! delay moves by the drift in taps. Independent side: the sent words are
//! pseudo-random, generated here; the lanes are driven by the testbench from them
//! with `real` arithmetic timing.
//!
//! - Icarus: the exported `DviRxPhy` (clocking with PLL ×10 from the TMDS clock,
//!   BUFPLL, IODELAY2, ISERDES2 ...) with our Verilog models in
//!   `testbench/primitives/`.
//! - RustHDL: `LaneCapture` + `Gearbox5to10` with the RustHDL models, clocks from
//!   the harness (RustHDL's PLL model cannot multiply), the delay line's time base
//!   advanced by the harness (one simulation unit = one tap).
//! - The PLLs of the receiver and the Atlys transmitter fit the device's four.

use refocus_hdl::hdl::dvi_rx_phy::capture::LaneCapture;
use refocus_hdl::hdl::dvi_rx_phy::gearbox::Gearbox5to10;
use refocus_hdl::hdl::dvi_rx_phy::phy::DviRxPhy;
use refocus_hdl::hdl::dvi_rx_phy::{pll_count, DEVICE_PLLS};
use refocus_hdl::hdl::xilinx::iodelay2::sim_time;
use refocus_hdl::hdl::xilinx::iodelay2::TAP_PS;
use refocus_hdl::hdl::xilinx::BufPll;
use refocus_hdl::sim::tools;
use rust_hdl::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, Mutex};

const PIXEL_MHZ: f64 = 74.25;

/// Deterministic pseudo-random 10-bit words (LCG; seed printed by the tests).
fn words(seed: u32, n: usize) -> Vec<u16> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            ((s >> 13) & 0x3ff) as u16
        })
        .collect()
}

fn bits_of(words: &[u16]) -> Vec<bool> {
    words
        .iter()
        .flat_map(|w| (0..10).map(move |i| (w >> i) & 1 == 1))
        .collect()
}

/// A lane: sent words, sub-bit phase (in bits) and drift (in bits, applied
/// linearly between the drift window's start and end).
struct Lane {
    words: Vec<u16>,
    phase: f64,
    drift: f64,
}

/// Checks a lane's received words (from `first` on) against what was sent: the
/// longest run at the end of the record with one fixed bit offset must cover at
/// least `[must_from, end)`. Returns (offset in bits, first word of the run); a
/// negative offset means the record lags the sent stream.
fn check_lane(
    who: &str,
    lane: usize,
    sent: &[u16],
    got: &[Option<u16>],
    must_from: usize,
) -> (i64, usize) {
    let sbits = bits_of(sent);
    let n = got.len();
    let tail = 40;
    assert!(n > must_from + tail, "{who}: record too short");
    let gbits = |k: usize| -> Option<Vec<bool>> {
        got[k].map(|w| (0..10).map(|i| (w >> i) & 1 == 1).collect())
    };
    // the offset o with received bit 10k+i == sent bit 10k+i+o for the last words
    let fits = |k: usize, o: i64| -> bool {
        gbits(k).is_some_and(|b| {
            b.iter().enumerate().all(|(i, &x)| {
                let j = (10 * k + i) as i64 + o;
                j >= 0 && sbits.get(j as usize).is_some_and(|&s| s == x)
            })
        })
    };
    let offset = (-200..200)
        .find(|&o| (n - tail..n).all(|k| fits(k, o)))
        .unwrap_or_else(|| panic!("{who}: lane {lane}'s last words match no offset"));
    let mut start = n - tail;
    while start > 0 && fits(start - 1, offset) {
        start -= 1;
    }
    assert!(
        start <= must_from,
        "{who}: lane {lane} aligned (offset {offset} bits) only from word {start}, \
         must hold from word {must_from} (before the drift)"
    );
    (offset, start)
}

// ---------------------------------------------------------------- Icarus, exported phy

fn primitive_models(names: &[&str]) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("testbench/primitives");
    names.iter().map(|n| dir.join(format!("{n}.v"))).collect()
}

const RX_PRIMS: &[&str] = &[
    "IBUFDS", "BUFIO2", "PLL_BASE", "BUFG", "BUFPLL", "IODELAY2", "ISERDES2",
];

fn export_phy() -> String {
    let mut phy = DviRxPhy::new(PIXEL_MHZ).unwrap();
    phy.connect_all();
    let header = ["dvi_rx_phy (tests/rx_phy.rs)".to_string()];
    refocus_hdl::gen::verilog::export_verilog(&phy, "dvi_rx_phy", &header).unwrap()
}

#[test]
fn rx_phy_icarus_aligns_phase_offsets_and_drift() {
    if tools::require("iverilog").unwrap() {
        exported_phy_aligns("icarus");
    }
}

#[test]
fn rx_phy_verilator_aligns_phase_offsets_and_drift() {
    if tools::require("verilator").unwrap() {
        exported_phy_aligns("verilator");
    }
}

/// Runs the exported phy with the Verilog models in `who` (Icarus or Verilator;
/// the IODELAY2 model is kept out of Verilator's inlining, which mis-scaled its
/// delays, docs/src/hdmi_chain.md) and checks alignment, tracking and sampling
/// points.
fn exported_phy_aligns(who: &str) {
    let t0 = std::time::Instant::now();
    let dir = tools::scratch(Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("rx_phy_{who}")))
        .unwrap();
    let n = 1200;
    let seed = 0x5eed_0001;
    eprintln!("rx_phy {who}: seed {seed:#x}");
    let lanes = [
        Lane {
            words: words(seed, n),
            phase: 0.20,
            drift: 0.0,
        },
        Lane {
            words: words(seed + 1, n),
            phase: 0.55,
            drift: 0.25,
        },
        Lane {
            words: words(seed + 2, n),
            phase: 0.85,
            drift: -0.25,
        },
    ];
    for (i, l) in lanes.iter().enumerate() {
        let hex: String = l.words.iter().map(|w| format!("{w:03x}\n")).collect();
        std::fs::write(dir.join(format!("lane{i}.hex")), hex).unwrap();
    }
    let tb_ps = 1e6 / (10.0 * PIXEL_MHZ);
    let (drift_from, drift_to) = (400usize, 900usize); // in words
    let lane_proc = |i: usize, l: &Lane| -> String {
        format!(
            r#"  initial begin : lane{i}_gen
    integer k;
    real t, f;
    d{i} = 1'b0;
    for (k = 0; k < 10 * N; k = k + 1) begin
      f = (k - 10.0 * {drift_from}) / (10.0 * ({drift_to} - {drift_from}));
      if (f < 0.0) f = 0.0;
      if (f > 1.0) f = 1.0;
      t = (k + {phase} + {drift} * f) * TB;
      #(t - $realtime) d{i} = w{i}[k / 10][k % 10];
    end
  end
"#,
            phase = l.phase,
            drift = l.drift
        )
    };
    let tb = format!(
        r#"`timescale 1ps / 1fs
`default_nettype none
module tb;
  localparam integer N = {n};
  localparam real TB = {tb_ps:.6};
  reg [9:0] w0 [0:N-1];
  reg [9:0] w1 [0:N-1];
  reg [9:0] w2 [0:N-1];
  reg ck_p = 1'b0;
  // one variable per lane (Verilator 5.006 loses bit-select writes to one vector
  // from several timed processes)
  reg d0 = 1'b0, d1 = 1'b0, d2 = 1'b0;
  reg reset = 1'b1;
  wire pclk, rst_pclk, locked;
  wire [9:0] raw0, raw1, raw2;
  wire [7:0] tap0, tap1, tap2;
  dvi_rx_phy dut(.clk_p(ck_p), .clk_n(~ck_p), .d0_p(d0), .d0_n(~d0),
    .d1_p(d1), .d1_n(~d1), .d2_p(d2), .d2_n(~d2), .reset(reset),
    .pclk(pclk), .rst_pclk(rst_pclk), .raw0(raw0), .raw1(raw1), .raw2(raw2),
    .locked(locked), .tap0(tap0), .tap1(tap1), .tap2(tap2));
  integer f;
  initial begin
    $readmemh("lane0.hex", w0);
    $readmemh("lane1.hex", w1);
    $readmemh("lane2.hex", w2);
    f = $fopen("rx.txt", "w");
  end
  // TMDS clock lane: low for bits 0-4 of each word, high for bits 5-9
  initial begin : clock_gen
    integer k;
    for (k = 0; k < 10 * N; k = k + 1)
      #((k * TB) - $realtime) ck_p = (k % 10) >= 5;
  end
{lanes}  initial begin
    #100000 reset = 1'b0;
  end
  // records only while the sent stream lasts
  always @(posedge pclk) if ($realtime < (10 * N + 5) * TB)
    $fwrite(f, "%0.1f %b %h %h %h %0d %0d %0d\n", $realtime, locked, raw0, raw1, raw2,
            tap0, tap1, tap2);
  initial begin
    // whole microseconds: Verilator keeps a delay as a 32-bit count of the 1 fs
    // precision, a longer single delay would wrap
    repeat ({run_us}) #1000000 f = f;
    $fclose(f);
    $display("PASS rx_phy run");
    $finish;
  end
endmodule
`default_nettype wire
"#,
        lanes = lanes
            .iter()
            .enumerate()
            .map(|(i, l)| lane_proc(i, l))
            .collect::<String>(),
        run_us = ((10 * n + 5) as f64 * tb_ps / 1e6).ceil() as u64
    );
    let dut = dir.join("dvi_rx_phy.v");
    std::fs::write(&dut, export_phy()).unwrap();
    let tbp = dir.join("tb_rx_phy.v");
    std::fs::write(&tbp, tb).unwrap();
    let log = if who == "verilator" {
        let mut c = tools::verilator_command("tb", tools::CxxEffort::Quick);
        c.args(["--default-language", "1364-2005"])
            .arg(&tbp)
            .arg(&dut)
            .args(primitive_models(RX_PRIMS));
        tools::run(&mut c, &dir).unwrap();
        tools::run(&mut Command::new(dir.join("obj/Vtb")), &dir).unwrap()
    } else {
        let exe = dir.join("sim.vvp");
        let mut c = Command::new("iverilog");
        c.args(["-g2005", "-s", "tb", "-o"])
            .arg(&exe)
            .arg(&tbp)
            .arg(&dut)
            .args(primitive_models(RX_PRIMS));
        tools::run(&mut c, &dir).unwrap();
        tools::run(Command::new("vvp").arg("-n").arg(&exe), &dir).unwrap()
    };
    assert!(
        log.contains("PASS rx_phy run") && !log.contains("ERROR"),
        "{log}"
    );
    // records: time, locked, raw0..2 (hex, x while undefined), tap0..2
    type Rec = (f64, bool, [Option<u16>; 3], [i64; 3]);
    let recs: Vec<Rec> = std::fs::read_to_string(dir.join("rx.txt"))
        .unwrap()
        .lines()
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            let raw = |s: &str| u16::from_str_radix(s, 16).ok();
            let tap = |s: &str| s.parse::<i64>().unwrap_or(-1);
            (
                w[0].parse().unwrap(),
                w[1] == "1",
                [raw(w[2]), raw(w[3]), raw(w[4])],
                [tap(w[5]), tap(w[6]), tap(w[7])],
            )
        })
        .collect();
    let lock = recs
        .iter()
        .position(|r| r.1)
        .expect("the receiver never locked");
    assert!(recs[lock..].iter().all(|r| r.1), "lock dropped");
    // the pixel-clock record index of word k of the sent stream: the clock lane
    // starts at 0, one pclk per word
    let pclk_of_word = |k: usize| -> usize {
        let t = k as f64 * 10.0 * tb_ps;
        recs.partition_point(|r| r.0 < t)
    };
    eprintln!(
        "{who}: locked at {:.1} ns (pixel clock {}), drift words {drift_from}..{drift_to}",
        recs[lock].0 / 1000.0,
        lock
    );
    let must_from = pclk_of_word(drift_from);
    assert!(
        lock + 100 < must_from,
        "locks too late for the drift window"
    );
    let bit_taps = tb_ps / TAP_PS as f64;
    let mut sample_phase = vec![];
    for (i, l) in lanes.iter().enumerate() {
        let got: Vec<Option<u16>> = recs.iter().map(|r| r.2[i]).collect();
        let (offset, start) = check_lane(who, i, &l.words, &got, must_from);
        // the delay followed the drift: later data = less delay
        let tap_at = |k: usize| recs[k.min(recs.len() - 1)].3[i];
        let moved = tap_at(pclk_of_word(drift_to) + 50) - tap_at(must_from);
        let want = -l.drift * tb_ps / TAP_PS as f64;
        eprintln!(
            "{who} lane {i}: phase {:.2} bit, drift {:+.2} bit: aligned from pixel clock {start} \
             (lock {lock}), offset {offset} bits, delay moved {moved:+} taps (drift = {want:+.1})",
            l.phase, l.drift
        );
        assert!(
            (moved as f64 - want).abs() <= 2.5,
            "lane {i}: delay moved {moved} taps, the drift is {want:.1} taps"
        );
        // where in its bit the lane is sampled at the end (taps, modulo one bit):
        // the data's phase plus the delay the loop chose
        let end_tap = recs.last().unwrap().3[i] - 128;
        sample_phase.push(((l.phase + l.drift) * bit_taps + end_tap as f64).rem_euclid(bit_taps));
    }
    // phase-aligned: every lane sampled at the same point of its bit (the loop
    // compensated the different phase offsets), within 2.5 taps (circular)
    eprintln!(
        "{who}: sampling point in the bit per lane (taps of {bit_taps:.1}): {sample_phase:.1?}"
    );
    for p in &sample_phase {
        let d = (p - sample_phase[0]).rem_euclid(bit_taps);
        assert!(
            d.min(bit_taps - d) <= 2.5,
            "lanes sampled at different points of the bit: {sample_phase:?}"
        );
    }
    eprintln!("rx_phy {who} total {:.1}s", t0.elapsed().as_secs_f64());
}

#[test]
fn receiver_and_transmitter_fit_the_device_plls() {
    let rx = pll_count(&export_phy());
    let cfg = refocus_hdl::boards::BoardConfig::paper(&[0, 2]).unwrap();
    let tx = pll_count(&refocus_hdl::gen::atlys::top_verilog(&cfg).unwrap());
    eprintln!("PLL_BASE: receiver {rx}, transmitter top {tx}, device {DEVICE_PLLS}");
    assert_eq!((rx, tx), (1, 1));
    assert!(rx + tx <= DEVICE_PLLS);
    // outside the PLL's VCO range the receiver refuses, naming itself
    let e = DviRxPhy::new(148.5)
        .err()
        .expect("148.5 MHz x 10 is beyond the VCO");
    assert!(e.to_string().contains("HDMI receiver"), "{e}");
}

// ---------------------------------------------------------------- wrappers vs Yosys

/// The receiver's wrappers against Yosys's Spartan-6 declarations: the exported
/// phy elaborates with `cells_xtra.v` as library (`hierarchy -check` rejects an
/// unknown port or parameter), and every primitive instance connects every port
/// the library declares (possibly empty).
#[test]
fn rx_wrappers_match_yosys_cells_xtra() {
    use refocus_hdl::hdl::xilinx::{
        bufio2::Bufio2, ibufds::Ibufds, iodelay2::Iodelay2, iserdes2::Iserdes2x5, wrapper_code,
    };
    if !tools::require("yosys").unwrap() {
        return;
    }
    let lib_dir = ["/usr/share/yosys/xilinx", "/usr/local/share/yosys/xilinx"]
        .iter()
        .map(PathBuf::from)
        .find(|d| d.join("cells_xtra.v").exists())
        .expect("Yosys's xilinx/cells_xtra.v");
    let lib = std::fs::read_to_string(lib_dir.join("cells_xtra.v")).unwrap();
    let ports_of = |prim: &str| -> Vec<String> {
        let start = lib
            .find(&format!("module {prim} ("))
            .unwrap_or_else(|| panic!("{prim} not in cells_xtra.v"));
        let body = &lib[start..start + lib[start..].find("endmodule").unwrap()];
        body.lines()
            .map(str::trim)
            .filter(|l| l.starts_with("input") || l.starts_with("output") || l.starts_with("inout"))
            .map(|l| {
                l.trim_end_matches(';')
                    .split_whitespace()
                    .last()
                    .unwrap()
                    .to_string()
            })
            .collect()
    };
    let code = |v: Verilog| wrapper_code(&v).expect("a Verilog::Wrapper");
    let samples = [
        ("IBUFDS", code(Ibufds::default().hdl())),
        ("BUFIO2", code(Bufio2::default().hdl())),
        ("IODELAY2", code(Iodelay2::new(true).hdl())),
        ("IODELAY2", code(Iodelay2::new(false).hdl())),
        ("ISERDES2", code(Iserdes2x5::default().hdl())),
    ];
    for (prim, code) in &samples {
        let insts: Vec<&str> = code
            .split(';')
            .map(str::trim)
            .filter(|s| s.starts_with(&format!("{prim} ")))
            .collect();
        assert!(!insts.is_empty(), "{prim}: no instance in\n{code}");
        let ports = ports_of(prim);
        assert!(ports.len() > 2, "{prim}: {ports:?}");
        for inst in insts {
            for p in &ports {
                assert!(
                    inst.contains(&format!(".{p}(")),
                    "{prim} instance leaves port {p} unconnected:\n{inst}"
                );
            }
        }
    }
    let dir = tools::scratch(Path::new(env!("CARGO_TARGET_TMPDIR")).join("rx_phy_yosys")).unwrap();
    let f = dir.join("dvi_rx_phy.v");
    std::fs::write(&f, export_phy()).unwrap();
    let log = tools::run(
        Command::new("yosys").arg("-q").arg("-p").arg(format!(
            "read_verilog -lib +/xilinx/cells_xtra.v +/xilinx/cells_sim.v; read_verilog {}; \
             hierarchy -check -top dvi_rx_phy",
            f.display()
        )),
        &dir,
    )
    .unwrap();
    assert!(!log.contains("ERROR"), "{log}");
}

// ---------------------------------------------------------------- RustHDL models

/// Simulation units (= taps) per bit in the RustHDL test.
const BIT_UNITS: u64 = 16;

/// One pixel clock's record: per lane (gearbox word, tracking, tap).
type RxRec = Vec<(u16, bool, u8)>;

/// Two lanes (capture + gearbox) with the BUFPLL model for the strobe. The harness
/// is the PLL: from its time base `base` (one toggle = one unit = one tap) it makes
/// the bit clock (BIT_UNITS), the 2x (5 bits) and pixel (10 bits) clocks with
/// aligned rising edges, advances the delay lines' time base, drives each lane's
/// bits at its phase (plus drift) and records the outputs at each pixel clock.
#[derive(LogicBlock)]
struct RxHarness {
    base: Signal<In, Clock>,
    bufpll: BufPll,
    cap: [LaneCapture; 2],
    gb: [Gearbox5to10; 2],
    _t: u64,
    _last: bool,
    _bits: Vec<Vec<bool>>,
    /// (phase, drift) in units
    _phase: Vec<(f64, f64)>,
    _drift: (u64, u64),
    _pclk: bool,
    _rec: Arc<Mutex<Vec<RxRec>>>,
}

impl Logic for RxHarness {
    fn update(&mut self) {
        if self.base.val().clk != self._last {
            self._last = self.base.val().clk;
            self._t += 1;
            sim_time::set(self._t);
        }
        let t = self._t;
        let ioclk = Clock::from(t % BIT_UNITS < BIT_UNITS / 2);
        let gclk = Clock::from(t % (5 * BIT_UNITS) < 5 * BIT_UNITS / 2);
        let pclk = t % (10 * BIT_UNITS) < 5 * BIT_UNITS;
        self.bufpll.pllin.next = ioclk;
        self.bufpll.gclk.next = gclk;
        self.bufpll.locked.next = true;
        let (d0, d1) = self._drift;
        let f = ((t as f64 - d0 as f64) / (d1 - d0) as f64).clamp(0.0, 1.0);
        for i in 0..2 {
            let c = &mut self.cap[i];
            c.gclk.next = gclk;
            c.ioclk.next = self.bufpll.ioclk.val();
            c.strobe.next = self.bufpll.serdesstrobe.val();
            c.reset.next = t < 20 * BIT_UNITS;
            let (ph, dr) = self._phase[i];
            let pos = t as f64 - ph - dr * f;
            let k = (pos / BIT_UNITS as f64).floor();
            let b = k >= 0.0 && self._bits[i].get(k as usize).copied().unwrap_or(false);
            c.in_p.next = b;
            c.in_n.next = !b;
            self.gb[i].gclk.next = gclk;
            self.gb[i].pclk.next = Clock::from(pclk);
            self.gb[i].d5.next = self.cap[i].q.val();
        }
        if pclk && !self._pclk {
            let r: RxRec = (0..2)
                .map(|i| {
                    (
                        self.gb[i].word.val().index() as u16,
                        self.cap[i].tracking.val(),
                        self.cap[i].tap.val().index() as u8,
                    )
                })
                .collect();
            self._rec.lock().unwrap().push(r);
        }
        self._pclk = pclk;
    }
    fn connect(&mut self) {
        self.bufpll.pllin.connect();
        self.bufpll.gclk.connect();
        self.bufpll.locked.connect();
        for i in 0..2 {
            let c = &mut self.cap[i];
            c.gclk.connect();
            c.ioclk.connect();
            c.strobe.connect();
            c.reset.connect();
            c.in_p.connect();
            c.in_n.connect();
            self.gb[i].gclk.connect();
            self.gb[i].pclk.connect();
            self.gb[i].d5.connect();
        }
    }
}

#[test]
fn rx_capture_rusthdl_aligns_phase_offsets_and_drift() {
    let t0 = std::time::Instant::now();
    let n = 560usize;
    let seed = 0x5eed_0002;
    eprintln!("rx_phy rust-hdl: seed {seed:#x}");
    let sent = [words(seed, n), words(seed + 1, n)];
    // lane phases and drifts in bits
    let lanes = [(0.30, 0.25), (0.80, -0.25)];
    let (drift_from, drift_to) = (220usize, 420usize); // words
    let word_units = 10 * BIT_UNITS;
    let rec = Arc::new(Mutex::new(vec![]));
    let mut uut = RxHarness {
        base: Default::default(),
        bufpll: BufPll::new(5),
        cap: Default::default(),
        gb: Default::default(),
        _t: 0,
        _last: false,
        _bits: sent.iter().map(|w| bits_of(w)).collect(),
        _phase: lanes
            .iter()
            .map(|&(p, d)| (p * BIT_UNITS as f64, d * BIT_UNITS as f64))
            .collect(),
        _drift: (drift_from as u64 * word_units, drift_to as u64 * word_units),
        _pclk: false,
        _rec: rec.clone(),
    };
    uut.connect_all();
    let total = n as u64 * word_units;
    let mut sim = Simulation::new();
    sim.add_clock(1, |x: &mut Box<RxHarness>| x.base.next = !x.base.val());
    sim.add_testbench(move |mut sim: Sim<RxHarness>| {
        let x = sim.init()?;
        let x = sim.wait(total, x)?;
        sim.done(x)
    });
    sim.run(Box::new(uut), total + 10).unwrap();
    let recs = rec.lock().unwrap().clone();
    eprintln!(
        "rust-hdl: {} pixel clocks simulated in {:.1}s",
        recs.len(),
        t0.elapsed().as_secs_f64()
    );
    let lock = recs
        .iter()
        .position(|r| r.iter().all(|l| l.1))
        .expect("the delay loops never started tracking");
    // one record per word, the first at the first pixel clock rising edge (t = 0)
    let must_from = drift_from;
    assert!(lock + 60 < must_from, "tracking starts too late ({lock})");
    let mut sample_phase = vec![];
    for (i, &(phase, drift)) in lanes.iter().enumerate() {
        let got: Vec<Option<u16>> = recs.iter().map(|r| Some(r[i].0)).collect();
        let (offset, start) = check_lane("rust-hdl", i, &sent[i], &got, must_from);
        let tap = |k: usize| recs[k.min(recs.len() - 1)][i].2 as i64;
        let moved = tap(drift_to + 30) - tap(must_from);
        let want = -drift * BIT_UNITS as f64;
        eprintln!(
            "rust-hdl lane {i}: phase {phase:.2} bit, drift {drift:+.2} bit: aligned from pixel \
             clock {start} (tracking from {lock}), offset {offset} bits, delay moved {moved:+} \
             taps (drift = {want:+.1})"
        );
        assert!(
            (moved as f64 - want).abs() <= 2.5,
            "lane {i}: delay moved {moved} taps, the drift is {want:.1}"
        );
        let end_tap = recs.last().unwrap()[i].2 as f64 - 128.0;
        sample_phase
            .push(((phase + drift) * BIT_UNITS as f64 + end_tap).rem_euclid(BIT_UNITS as f64));
    }
    eprintln!(
        "rust-hdl: sampling point in the bit per lane (taps of {BIT_UNITS}): {sample_phase:.1?}"
    );
    let d = (sample_phase[1] - sample_phase[0]).rem_euclid(BIT_UNITS as f64);
    assert!(
        d.min(BIT_UNITS as f64 - d) <= 2.5,
        "lanes sampled at different points of the bit: {sample_phase:?}"
    );
}
