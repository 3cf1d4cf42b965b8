//! The DVI receiver's pixel domain (`dvi_rx_decoder`, SPEC §10) in rust-hdl and as
//! exported Verilog in Icarus and Verilator.
//!
//! Stimulus: small frames of the tiny video mode, TMDS-encoded by the independent
//! software encoder (`reference::tmds::TmdsEncoder`), captured as the serial front
//! end would deliver them: each lane delayed by its own number of bits (every one of
//! the 10 bit phases on every lane, 0–3 words of skew), cut into 10-bit words.
//! Checked: locking within the bound, then every pixel, `de` and sync bit-exact at
//! the documented latency, lock held over frames, all outputs 0 while unlocked; a
//! corrupted word costs only its pixel and is counted; after a cut (new phases and
//! skews), noise or a stopped input, `locked` drops within a bound and the receiver
//! locks again within `v_blank + 3` lines. The three engines must also agree with
//! each other cycle for cycle.

use refocus_hdl::hdl::dvi_rx::char_sync::{SYNC_RUN, WATCHDOG};
use refocus_hdl::hdl::dvi_rx::decoder::DviRxDecoder;
use refocus_hdl::hdl::dvi_rx::DVI_RX_LATENCY;
use refocus_hdl::reference::tmds::{reachable_disparities, TmdsEncoder, CTRL_TOKENS};
use refocus_hdl::reference::video_timing::VideoMode;
use refocus_hdl::sim::tools::{require, run, scratch, verilator_command, CxxEffort};
use rust_hdl::prelude::*;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::Command;

const MODE: VideoMode = VideoMode::TINY;
const L: usize = DVI_RX_LATENCY;
/// Clocks after a disturbance in which `locked` may still show stale or wrong
/// pixels (the stated bound: the run length plus the pipeline).
const GRACE: usize = SYNC_RUN + L + 4;

fn h_total() -> usize {
    MODE.h_total() as usize
}
fn v_blank() -> usize {
    (MODE.v_front + MODE.v_sync + MODE.v_back) as usize
}
/// Re-lock bound: vertical blanking plus three lines (one to find the phase, two
/// line ends that agree on the skew), plus the pipeline.
fn relock_bound() -> usize {
    (v_blank() + 3) * h_total() + L + 2
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

/// One clock of stimulus.
#[derive(Clone, Copy, Default)]
struct In {
    reset: bool,
    raw: [u16; 3],
}

impl In {
    fn hex(&self) -> String {
        let v = (self.reset as u32) << 30
            | (self.raw[2] as u32) << 20
            | (self.raw[1] as u32) << 10
            | self.raw[0] as u32;
        format!("{v:08x}")
    }
}

/// Outputs packed: locked<<27 | de<<26 | hsync<<25 | vsync<<24 | r<<16 | g<<8 | b.
fn pack(locked: bool, de: bool, hs: bool, vs: bool, r: u8, g: u8, b: u8) -> u32 {
    (locked as u32) << 27
        | (de as u32) << 26
        | (hs as u32) << 25
        | (vs as u32) << 24
        | (r as u32) << 16
        | (g as u32) << 8
        | b as u32
}

#[derive(Clone, Copy, PartialEq)]
enum Exp {
    /// No source pixel maps here (reset, a cut, noise): must be unlocked.
    Unknown,
    /// A corrupted word's pixel: anything while locked.
    DontCare,
    /// The source pixel (outputs without the lock bit).
    Pixel(u32),
}

/// What happens in one stretch of input.
#[derive(Clone)]
enum Piece {
    /// Video from raster position `start`, lane `i` delayed by `delays[i]` bits;
    /// `corrupt`: (lane, pixel index, xor mask) applied to the encoded symbols.
    Video {
        delays: [usize; 3],
        start: u64,
        cycles: usize,
        corrupt: Vec<(usize, usize, u16)>,
    },
    Noise(usize),
    Zeros(usize),
}

#[derive(Default)]
struct Stim {
    cycles: Vec<In>,
    exp: Vec<Exp>,
    grace: Vec<bool>,
    /// (from, to, locked required)
    lock_req: Vec<(usize, usize, bool)>,
    /// (cycle, expected error count) at the last cycle of a segment
    err_req: Vec<(usize, u32)>,
    invalid: BTreeSet<u16>,
    valid: BTreeSet<u16>,
}

impl Stim {
    fn new() -> Self {
        let mut valid: BTreeSet<u16> = CTRL_TOKENS.iter().copied().collect();
        for &c in &reachable_disparities() {
            for d in 0..=255u8 {
                valid.insert(TmdsEncoder { cnt: c }.encode(true, 0, d));
            }
        }
        let invalid = (0..1024u16).filter(|s| !valid.contains(s)).collect();
        Stim {
            valid,
            invalid,
            ..Default::default()
        }
    }

    fn push(&mut self, i: In, grace: bool) {
        self.cycles.push(i);
        let c = self.cycles.len() - 1;
        self.expect(c, None);
        self.grace[c] |= grace;
    }

    /// Sets the expectation of output cycle `c` (which may lie beyond the
    /// stimulus so far: outputs lag the inputs).
    fn expect(&mut self, c: usize, e: Option<Exp>) {
        while self.exp.len() <= c {
            self.exp.push(Exp::Unknown);
            self.grace.push(false);
        }
        if let Some(e) = e {
            self.exp[c] = e;
        }
    }

    /// A reset, then the pieces; `errors` is the count the segment must end with.
    /// With `check_errors`, the error counter must end at the number of corrupted
    /// words that are not encoder outputs.
    fn segment(&mut self, rng: &mut Rng, pieces: &[Piece], check_errors: bool) {
        let mut bad_words = 0u32;
        for _ in 0..3 {
            self.push(
                In {
                    reset: true,
                    raw: [0; 3],
                },
                false,
            );
        }
        for (pi, p) in pieces.iter().enumerate() {
            let c0 = self.cycles.len();
            // After a cut, stale outputs may keep `locked` for GRACE clocks.
            let grace = pi > 0;
            match p {
                Piece::Video {
                    delays,
                    start,
                    cycles,
                    corrupt,
                } => {
                    let n = *cycles;
                    let mut enc = [TmdsEncoder::new(); 3];
                    let mut syms = [vec![], vec![], vec![]];
                    let mut px = vec![];
                    for k in 0..n as u64 {
                        let (x, y) = MODE.advance(start + k);
                        let r = MODE.at(x, y);
                        let rgb = if r.de {
                            let v = rng.next();
                            match v % 7 {
                                0 => [0u8, 0, 0],
                                1 => [255, 255, 255],
                                _ => [(v >> 8) as u8, (v >> 16) as u8, (v >> 24) as u8],
                            }
                        } else {
                            [0, 0, 0]
                        };
                        let ctrl = (r.vsync as u8) << 1 | r.hsync as u8;
                        syms[0].push(enc[0].encode(r.de, ctrl, rgb[2]));
                        syms[1].push(enc[1].encode(r.de, 0, rgb[1]));
                        syms[2].push(enc[2].encode(r.de, 0, rgb[0]));
                        px.push(pack(false, r.de, r.hsync, r.vsync, rgb[0], rgb[1], rgb[2]));
                    }
                    for &(lane, k, mask) in corrupt {
                        // mask 0: the first one- or two-bit flip giving a non-token symbol
                        // no encoder emits
                        let m = if mask != 0 {
                            mask
                        } else {
                            (1..1024u16)
                                .filter(|m| m.count_ones() <= 2)
                                .find(|m| {
                                    let w = syms[lane][k] ^ m;
                                    self.invalid.contains(&w) && !CTRL_TOKENS.contains(&w)
                                })
                                .expect("an invalidating flip")
                        };
                        syms[lane][k] ^= m;
                        if !self.valid.contains(&syms[lane][k]) {
                            bad_words += 1;
                        }
                    }
                    let words: Vec<Vec<u16>> = (0..3)
                        .map(|i| {
                            refocus_hdl::reference::dvi_rx::capture(&syms[i], delays[i], false)
                        })
                        .collect();
                    let maxf = delays.iter().map(|d| d.div_ceil(10)).max().unwrap();
                    let lanes = words[0].iter().zip(&words[1]).zip(&words[2]);
                    for (w, ((&a, &b), &c)) in lanes.enumerate().take(n) {
                        let g = grace && w < GRACE;
                        self.push(
                            In {
                                reset: false,
                                raw: [a, b, c],
                            },
                            g,
                        );
                    }
                    for w in maxf..n {
                        let k = w - maxf;
                        let e = if corrupt.iter().any(|c| c.1 == k) {
                            Exp::DontCare
                        } else {
                            Exp::Pixel(px[k])
                        };
                        self.expect(c0 + w + L, Some(e));
                    }
                    self.lock_req.push((c0 + relock_bound(), c0 + n, true));
                }
                Piece::Noise(n) => {
                    for w in 0..*n {
                        let v = rng.next();
                        self.push(
                            In {
                                reset: false,
                                raw: [
                                    v as u16 & 0x3ff,
                                    (v >> 10) as u16 & 0x3ff,
                                    (v >> 20) as u16 & 0x3ff,
                                ],
                            },
                            w < GRACE,
                        );
                    }
                    self.lock_req.push((c0 + L + GRACE, c0 + n, false));
                }
                Piece::Zeros(n) => {
                    for w in 0..*n {
                        self.push(In::default(), w < WATCHDOG + GRACE);
                    }
                    self.lock_req.push((c0 + WATCHDOG + GRACE, c0 + n, false));
                }
            }
        }
        // Outputs of this segment's last words land in the next reset: no care.
        if check_errors {
            self.err_req.push((self.cycles.len() - 1, bad_words));
        }
    }
}

/// Lane delays for scenario `k`: lane i at bit phase (k + 3i) mod 10, skews from a
/// table covering 0..=3 words in every lane order.
fn delays(k: usize) -> [usize; 3] {
    const SKEW: [[usize; 3]; 10] = [
        [0, 0, 0],
        [0, 1, 2],
        [3, 0, 1],
        [1, 3, 0],
        [2, 2, 3],
        [0, 3, 3],
        [3, 3, 0],
        [1, 0, 3],
        [2, 1, 0],
        [0, 2, 1],
    ];
    let mut d = [0; 3];
    for (i, di) in d.iter_mut().enumerate() {
        *di = SKEW[k][i] * 10 + (k + 3 * i) % 10;
    }
    d
}

/// Index of the first pixel at or after `k` of a piece starting at `start` that is
/// at raster position (x, y) satisfying `f`.
fn find(start: u64, from: usize, f: impl Fn(u32, u32) -> bool) -> usize {
    (from..)
        .find(|&k| {
            let (x, y) = MODE.advance(start + k as u64);
            f(x, y)
        })
        .unwrap()
}

/// `phases`: which of the ten phase/skew scenarios to include (all in rust-hdl and
/// Verilator; Icarus, ~50× slower, takes a sample).
/// `stuck`: include the all-zero input that only the watchdog catches (4,200
/// clocks, left out in Icarus).
fn stimulus(phases: &[usize], stuck: bool) -> Stim {
    let seed = 0x5eed_d1f1u64;
    eprintln!("dvi_rx stimulus seed {seed:#x}");
    let mut rng = Rng(seed);
    let mut s = Stim::new();
    let frame = MODE.frame_cycles() as usize;
    // Every bit phase on every lane, skews 0..=3: lock, decode, hold 3 frames.
    for k in 0..10 {
        let start = rng.next() % frame as u64;
        if !phases.contains(&k) {
            continue;
        }
        s.segment(
            &mut rng,
            &[Piece::Video {
                delays: delays(k),
                start,
                cycles: 3 * frame,
                corrupt: vec![],
            }],
            true,
        );
    }
    // Corrupted words after lock: one data word (made invalid), one blanking token
    // mid-hsync, in different frames. Lock must hold; both counted if invalid.
    let start = 0u64;
    let kd = find(start, frame + 2 * h_total(), |x, y| y == 3 && x == 5);
    let kb = find(start, 2 * frame, |x, _| x == MODE.hsync_start() + 1);
    let blank_mask = 1u16 << (rng.next() % 10);
    let corrupt = vec![(2, kd, 0), (1, kb, blank_mask)];
    s.segment(
        &mut rng,
        &[Piece::Video {
            delays: delays(3),
            start,
            cycles: 3 * frame,
            corrupt,
        }],
        true,
    );
    // Cut into new phases/skews mid-frame, noise, a stopped input, and back.
    s.segment(
        &mut rng,
        &[
            Piece::Video {
                delays: delays(1),
                start: 40,
                cycles: 2 * frame + 100,
                corrupt: vec![],
            },
            Piece::Video {
                delays: delays(6),
                start: 131,
                cycles: 3 * frame,
                corrupt: vec![],
            },
            Piece::Noise(300),
            Piece::Video {
                delays: delays(8),
                start: 200,
                cycles: 3 * frame,
                corrupt: vec![],
            },
        ]
        .into_iter()
        .chain(
            [
                Piece::Zeros(WATCHDOG + 100),
                Piece::Video {
                    delays: delays(4),
                    start: 7,
                    cycles: 2 * frame,
                    corrupt: vec![],
                },
            ]
            .into_iter()
            .filter(|_| stuck),
        )
        .collect::<Vec<_>>(),
        false,
    );
    s.exp.truncate(s.cycles.len());
    s.grace.truncate(s.cycles.len());
    s
}

/// Checks one engine's trace (outputs, error counts) against the stimulus.
fn check(s: &Stim, out: &[(u32, u32)], who: &str) {
    assert_eq!(out.len(), s.cycles.len(), "{who}: trace length");
    for (c, &(o, _)) in out.iter().enumerate() {
        let locked = o >> 27 & 1 == 1;
        if !locked {
            assert_eq!(
                o, 0,
                "{who}: cycle {c}: outputs not 0 while unlocked: {o:07x}"
            );
            continue;
        }
        match s.exp[c] {
            Exp::Pixel(p) => {
                if !s.grace[c] && o & !(1 << 27) != p {
                    let lo = c.saturating_sub(40);
                    for (cc, oo) in out.iter().enumerate().take(c + 3).skip(lo) {
                        eprintln!(
                            "{cc}: {:07x} exp {:?}",
                            oo.0,
                            match s.exp[cc] {
                                Exp::Pixel(p) => format!("{p:07x}"),
                                _ => "-".into(),
                            }
                        );
                    }
                    assert_eq!(
                        o & !(1 << 27),
                        p,
                        "{who}: cycle {c}: got {:07x} want {p:07x}",
                        o & !(1 << 27)
                    );
                }
            }
            Exp::DontCare => {}
            Exp::Unknown => assert!(s.grace[c], "{who}: cycle {c}: locked with no source pixel"),
        }
    }
    for &(a, b, want) in &s.lock_req {
        for (c, &(o, _)) in out.iter().enumerate().take(b.min(out.len())).skip(a) {
            assert_eq!(
                o >> 27 & 1 == 1,
                want,
                "{who}: cycle {c}: locked should be {want} in [{a}, {b})"
            );
        }
    }
    for &(c, e) in &s.err_req {
        if out[c].1 != e {
            let ch: Vec<usize> = (1..=c)
                .filter(|&i| out[i].1 != out[i - 1].1)
                .take(10)
                .collect();
            eprintln!("error count changes at {ch:?}");
        }
        assert_eq!(out[c].1, e, "{who}: error count at cycle {c}");
    }
}

fn run_rusthdl(s: &Stim) -> Vec<(u32, u32)> {
    let mut uut = DviRxDecoder::default();
    uut.connect_all();
    let mut out = Vec::with_capacity(s.cycles.len());
    let t0 = std::time::Instant::now();
    for c in &s.cycles {
        uut.reset.next = c.reset;
        uut.raw0.next = (c.raw[0] as u64).into();
        uut.raw1.next = (c.raw[1] as u64).into();
        uut.raw2.next = (c.raw[2] as u64).into();
        uut.clock.next = Clock::from(false);
        assert!(simulate(&mut uut, 200));
        uut.clock.next = Clock::from(true);
        assert!(simulate(&mut uut, 200));
        out.push((
            pack(
                uut.locked.val(),
                uut.de.val(),
                uut.hsync.val(),
                uut.vsync.val(),
                uut.red.val().index() as u8,
                uut.green.val().index() as u8,
                uut.blue.val().index() as u8,
            ),
            uut.core.errors.val().index() as u32,
        ));
    }
    let dt = t0.elapsed().as_secs_f64();
    eprintln!(
        "rust-hdl dvi_rx_decoder: {} cycles in {dt:.1}s ({:.0}/s)",
        s.cycles.len(),
        s.cycles.len() as f64 / dt
    );
    out
}

fn testbench(n: usize) -> String {
    format!(
        r#"`timescale 1ns/1ps
module tb;
  reg clock = 1'b0;
  reg reset = 1'b1;
  reg [9:0] raw0 = 10'd0, raw1 = 10'd0, raw2 = 10'd0;
  wire locked, de, hsync, vsync;
  wire [7:0] red, green, blue;
  reg [31:0] stim [0:{last}];
  integer i, f;
  dvi_rx_decoder dut(.clock(clock), .reset(reset), .raw0(raw0), .raw1(raw1), .raw2(raw2),
    .locked(locked), .de(de), .hsync(hsync), .vsync(vsync), .red(red), .green(green), .blue(blue));
  initial begin
    $readmemh("stim.hex", stim);
    f = $fopen("out.txt", "w");
    for (i = 0; i < {n}; i = i + 1) begin
      reset = stim[i][30]; raw2 = stim[i][29:20]; raw1 = stim[i][19:10]; raw0 = stim[i][9:0];
      #5 clock = 1'b1;
      #1 $fwrite(f, "%h %h\n", {{4'd0, locked, de, hsync, vsync, red, green, blue}}, dut.core__errors);
      #4 clock = 1'b0;
    end
    $fclose(f);
    $display("DONE");
    $finish;
  end
endmodule
"#,
        last = n - 1
    )
}

fn run_verilog(s: &Stim, sim: &str) -> Option<Vec<(u32, u32)>> {
    let tool = if sim == "icarus" {
        "iverilog"
    } else {
        "verilator"
    };
    if !require(tool).unwrap() {
        return None;
    }
    let dir = scratch(
        PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join("dvi_rx")
            .join(sim),
    )
    .unwrap();
    let v = refocus_hdl::gen::dvi_rx::decoder_verilog().unwrap();
    std::fs::write(dir.join("dut.v"), v).unwrap();
    std::fs::write(dir.join("tb.v"), testbench(s.cycles.len())).unwrap();
    let hex: String = s.cycles.iter().map(|c| c.hex() + "\n").collect();
    std::fs::write(dir.join("stim.hex"), hex).unwrap();
    let t0 = std::time::Instant::now();
    let log = if sim == "icarus" {
        run(
            Command::new("iverilog").args(["-g2005", "-s", "tb", "-o", "sim.vvp", "tb.v", "dut.v"]),
            &dir,
        )
        .unwrap();
        run(Command::new("vvp").args(["-n", "sim.vvp"]), &dir).unwrap()
    } else {
        run(
            verilator_command("tb", CxxEffort::Long).args(["tb.v", "dut.v"]),
            &dir,
        )
        .unwrap();
        run(&mut Command::new("./obj/Vtb"), &dir).unwrap()
    };
    assert!(log.contains("DONE"), "{sim}: {log}");
    eprintln!("{sim}: build+run {:.1}s", t0.elapsed().as_secs_f64());
    let text = std::fs::read_to_string(dir.join("out.txt")).unwrap();
    Some(
        text.lines()
            .map(|l| {
                let mut it = l.split_whitespace();
                let o = u32::from_str_radix(it.next().unwrap(), 16)
                    .unwrap_or_else(|_| panic!("{sim}: x/z on an output: {l}"));
                let e = u32::from_str_radix(it.next().unwrap(), 16)
                    .unwrap_or_else(|_| panic!("{sim}: x/z on errors: {l}"));
                (o, e)
            })
            .collect(),
    )
}

fn cross_check(s: &Stim, sim: &str) {
    if let Some(v) = run_verilog(s, sim) {
        check(s, &v, sim);
        let hw = run_rusthdl(s);
        let first = hw.iter().zip(&v).position(|(a, b)| a != b);
        assert!(
            first.is_none(),
            "{sim} differs from rust-hdl at cycle {first:?}"
        );
    }
}

#[test]
fn decoder_rusthdl_locks_and_decodes_bit_exact() {
    let s = stimulus(&(0..10).collect::<Vec<_>>(), true);
    assert!(
        s.err_req.iter().any(|&(_, e)| e >= 1),
        "a counted corruption"
    );
    check(&s, &run_rusthdl(&s), "rust-hdl");
}

#[test]
fn decoder_verilog_verilator_matches() {
    cross_check(&stimulus(&(0..10).collect::<Vec<_>>(), true), "verilator");
}

#[test]
fn decoder_verilog_icarus_matches() {
    // A printed-seed sample of the phase scenarios, plus all disturbances.
    cross_check(&stimulus(&[0, 4, 7], false), "icarus");
}

#[test]
fn checked_in_decoder_has_spec_ports_and_is_width_lint_clean() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("hdl_out/dvi_rx_decoder.v");
    let v = std::fs::read_to_string(&p).unwrap();
    assert!(
        v.starts_with(&format!("// latency: {L}\n")),
        "latency header"
    );
    assert!(v.contains(
        "module dvi_rx_decoder(clock,reset,raw0,raw1,raw2,locked,de,hsync,vsync,red,green,blue);"
    ));
    for decl in [
        "input wire  clock;",
        "input wire  reset;",
        "input wire  [9:0] raw0;",
        "input wire  [9:0] raw1;",
        "input wire  [9:0] raw2;",
        "output reg  locked;",
        "output reg  [7:0] red;",
        "output reg  [7:0] blue;",
    ] {
        assert!(v.contains(decl), "missing `{decl}`");
    }
    if !require("verilator").unwrap() {
        return;
    }
    let dir = scratch(
        PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join("dvi_rx")
            .join("lint"),
    )
    .unwrap();
    // Same waivers as the core's lint (tests/generated.rs); WIDTH is never waived.
    let o = Command::new("verilator")
        .args([
            "--lint-only",
            "-Wall",
            "-Wno-DECLFILENAME",
            "-Wno-UNUSEDSIGNAL",
            "-Wno-UNUSEDPARAM",
            "-Wno-UNSIGNED",
            "--top-module",
            "dvi_rx_decoder",
        ])
        .arg(&p)
        .current_dir(&dir)
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&o.stderr);
    let warnings: Vec<&str> = log.lines().filter(|l| l.starts_with("%Warning")).collect();
    assert!(
        warnings.is_empty(),
        "lint warnings:\n{}",
        warnings.join("\n")
    );
    assert!(o.status.success(), "{log}");
}
