//! The exported `refocus_ulx3s` simulated from its pins with our behavioural Verilog
//! models of the ECP5 primitives (`testbench/primitives/`: EHXPLLL, ODDRX1F),
//! from the 25 MHz board clock, in Icarus (tiny video mode) and in
//! Verilator (tiny mode, and one whole 720p60 frame when REFOCUS_FULL_FRAME=1).
//!
//! The testbench only drives the board pins and records every change of
//! `gpdi_dp[3:0]`. Here, independently of the design's clocks, words are found on
//! the clock lane (a falling edge of its `0000011111`, LSB first, starts a word; its
//! period must be the plan's pixel period), each data lane is sampled in the middle
//! of each tenth, words are assembled LSB first, decoded with
//! `reference::tmds::decode` and compared, every pixel and sync, with the software
//! reference refocus of the test source (`BoardConfig::expected_frame`),
//! for two consecutive whole frames; the raw words must also equal the software
//! encoder's (`expected_symbols`). Also: the LPF names only the top's ports and the
//! board LPF's pins, and the clock plan's frequencies.

use refocus_hdl::boards::{ulx3s, BoardConfig};
use refocus_hdl::hdl::video::serializer::CLOCK_LANE_WORD;
use refocus_hdl::reference::tmds::{self as swtmds, Decoded};

use refocus_hdl::sim::tools;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Selection on the DIP switches (tiny config: shifts 0, 2).
const SW: usize = 1;

const PRIMS: &[&str] = &["EHXPLLL", "ODDRX1F"];

fn tiny() -> BoardConfig {
    BoardConfig::tiny()
        .unwrap()
        .on_board(ulx3s::default_board())
        .unwrap()
}

fn top(cfg: &BoardConfig) -> String {
    refocus_hdl::gen::ulx3s::top_verilog_with(cfg, "refocus-hdl generate (tests/ulx3s.rs)").unwrap()
}

/// Simulated time after reset release (ps): lock (~2 µs) plus `frames` frames.
fn run_ps(cfg: &BoardConfig, frames: u64) -> u64 {
    let pixel_ps = 1e6 / cfg.clock.pixel_mhz();
    3_000_000 + (frames as f64 * cfg.video.mode.frame_cycles() as f64 * pixel_ps) as u64
}

fn testbench(out: &Path, run_us: u64) -> String {
    format!(
        r#"`timescale 1ps / 1fs
`default_nettype none
module tb;
  reg clk_25mhz = 1'b0;
  reg [6:0] btn = 7'b0000000;   // btn[0] low: held in reset
  reg [3:0] sw = 4'd{SW};
  wire [7:0] led;
  wire [3:0] gpdi_dp;
  refocus_ulx3s dut(.clk_25mhz(clk_25mhz), .btn(btn), .sw(sw), .led(led), .gpdi_dp(gpdi_dp));
  always #20000 clk_25mhz = ~clk_25mhz;   // 25 MHz board oscillator
  integer f;
  real t_lock = -1.0;
  real t_end = 0.0;
  always @(posedge led[0]) if (t_lock < 0.0) t_lock = $realtime;
  always @(gpdi_dp) $fwrite(f, "%0.1f %b\n", $realtime, gpdi_dp);
  initial begin
    f = $fopen("{out}", "w");
    #400000 btn[0] = 1'b1;
    // whole microseconds: Verilator keeps delays in a 32-bit count of the 1 fs
    // precision, a longer single delay would wrap
    repeat ({run_us}) #1000000 t_end = $realtime;
    $fclose(f);
    if (t_lock < 0.0 || !led[0]) $display("FAIL clocks never locked");
    else if (led[1]) $display("FAIL sync_error");
    else if (led[5:2] != 4'd{SW}) $display("FAIL led[5:2] %0d", led[5:2]);
    else if (led[7:6] != 2'd0) $display("FAIL led[7:6] %0d", led[7:6]);
    else $display("PASS refocus_ulx3s locked at %0.1f ns", t_lock / 1000.0);
    $finish;
  end
endmodule
`default_nettype wire
"#,
        out = out.display()
    )
}

/// Recorded changes: time (ps) and levels of gpdi_dp[0..3] (2 = x/z).
fn parse_events(text: &str) -> Vec<(f64, [u8; 4])> {
    let mut ev: Vec<(f64, [u8; 4])> = vec![];
    for l in text.lines() {
        let mut w = l.split_whitespace();
        let t: f64 = w.next().unwrap().parse().unwrap();
        // printed MSB first: gpdi_dp[3] (clock) .. gpdi_dp[0] (blue)
        let b: Vec<u8> = w
            .next()
            .unwrap()
            .chars()
            .map(|c| match c {
                '0' => 0,
                '1' => 1,
                _ => 2,
            })
            .collect();
        let e = (t, [b[3], b[2], b[1], b[0]]);
        match ev.last_mut() {
            Some(last) if last.0 == t => *last = e,
            _ => ev.push(e),
        }
    }
    ev
}

/// The data lanes' words, from the pins only (`None` where a bit is X).
fn recover_words(ev: &[(f64, [u8; 4])], pixel_ps: f64) -> Vec<Option<[u16; 3]>> {
    let level_at = |t: f64| -> [u8; 4] {
        let i = ev.partition_point(|e| e.0 <= t);
        ev[i.saturating_sub(1)].1
    };
    let falls: Vec<f64> = ev
        .windows(2)
        .filter(|w| w[0].1[3] == 1 && w[1].1[3] == 0)
        .map(|w| w[1].0)
        .collect();
    assert!(
        falls.len() > 100,
        "clock lane hardly toggles: {}",
        falls.len()
    );
    let mut words = vec![];
    for w in falls.windows(2) {
        let period = w[1] - w[0];
        assert!(
            (period - pixel_ps).abs() < 0.002 * pixel_ps,
            "TMDS clock period {period} ps at {} ps, the plan says {pixel_ps} ps",
            w[0]
        );
        let mut word = [0u16; 4];
        let mut defined = true;
        for j in 0..10 {
            let l = level_at(w[0] + (j as f64 + 0.5) * period / 10.0);
            for (lane, wl) in word.iter_mut().enumerate() {
                if l[lane] == 2 {
                    assert!(lane < 3, "clock lane X at {} ps", w[0]);
                    defined = false;
                    continue;
                }
                *wl |= (l[lane] as u16) << j;
            }
        }
        assert_eq!(word[3], CLOCK_LANE_WORD, "clock lane word at {} ps", w[0]);
        words.push(defined.then_some([word[0], word[1], word[2]]));
    }
    words
}

/// Two consecutive whole display frames against the reference; returns where the
/// first starts.
fn check_frames(cfg: &BoardConfig, words: &[Option<[u16; 3]>], who: &str) -> usize {
    let mode = cfg.video.mode;
    let fc = mode.frame_cycles() as usize;
    let frame = cfg.expected_frame(SW).unwrap();
    assert_ne!(
        frame.data,
        cfg.expected_frame(0).unwrap().data,
        "shift must matter"
    );
    assert!(
        frame.data.iter().any(|&v| v != 0),
        "a black frame proves little"
    );
    let (x0, y0) = cfg.window();
    let (x0, y0) = (x0 as u32, y0 as u32);
    let mut enc = [swtmds::TmdsEncoder::new(); 3];
    let expected: Vec<([Decoded; 3], [u16; 3])> = (0..fc as u64)
        .map(|i| {
            let (x, y) = mode.advance(i);
            let p = mode.at(x, y);
            let mut rgb = [0u8; 3];
            let inside =
                x >= x0 && x < x0 + frame.width as u32 && y >= y0 && y < y0 + frame.height as u32;
            if p.de && inside {
                for (c, v) in rgb.iter_mut().enumerate() {
                    *v = frame.get((x - x0) as usize, (y - y0) as usize, c);
                }
            }
            let d = if p.de {
                [
                    Decoded::Data(rgb[2]),
                    Decoded::Data(rgb[1]),
                    Decoded::Data(rgb[0]),
                ]
            } else {
                [
                    Decoded::Control(((p.vsync as u8) << 1) | p.hsync as u8),
                    Decoded::Control(0),
                    Decoded::Control(0),
                ]
            };
            (d, cfg.expected_symbols(&frame, &mut enc, x, y))
        })
        .collect();
    let ok =
        |w: &Option<[u16; 3]>, e: &[Decoded; 3]| w.is_some_and(|w| w.map(swtmds::decode) == *e);
    let start = (0..words.len().saturating_sub(2 * fc))
        .find(|&o| (0..fc).all(|i| ok(&words[o + i], &expected[i].0)))
        .unwrap_or_else(|| panic!("{who}: no display frame decodes to the reference"));
    assert!(
        start < 3 * fc,
        "{who}: first good frame only at word {start}"
    );
    for k in 0..2 * fc {
        let (w, e) = (&words[start + k], &expected[k % fc]);
        let (x, y) = mode.advance(k as u64);
        assert!(
            ok(w, &e.0),
            "{who}: display ({x}, {y}) of frame {}: decoded {:?}, want {:?}",
            k / fc,
            w.map(|w| w.map(swtmds::decode)),
            e.0
        );
        assert_eq!(
            w.unwrap(),
            e.1,
            "{who}: TMDS words at ({x}, {y}), frame {}",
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

fn prepare(dir: &Path, cfg: &BoardConfig, frames: u64) -> (Vec<PathBuf>, PathBuf) {
    let dut = dir.join("refocus_ulx3s.v");
    std::fs::write(&dut, top(cfg)).unwrap();
    let out = dir.join("lanes.txt");
    let tb = dir.join("tb_ulx3s.v");
    std::fs::write(
        &tb,
        testbench(&out, run_ps(cfg, frames).div_ceil(1_000_000)),
    )
    .unwrap();
    let prims = Path::new(env!("CARGO_MANIFEST_DIR")).join("testbench/primitives");
    let mut files = vec![tb, dut];
    files.extend(PRIMS.iter().map(|n| prims.join(format!("{n}.v"))));
    (files, out)
}

fn check_run(cfg: &BoardConfig, log: &str, out: &Path, who: &str) {
    assert!(
        !log.contains("FAIL") && !log.contains("ERROR"),
        "{who}:\n{log}"
    );
    assert!(log.contains("PASS refocus_ulx3s"), "{who}:\n{log}");
    let ev = parse_events(&std::fs::read_to_string(out).unwrap());
    let words = recover_words(&ev, 1e6 / cfg.clock.pixel_mhz());
    check_frames(cfg, &words, who);
}

fn verilator(cfg: &BoardConfig, name: &str, frames: u64) {
    let t0 = std::time::Instant::now();
    let dir = work_dir(name);
    let (files, out) = prepare(&dir, cfg, frames);
    let mut c = tools::verilator_command("tb", tools::CxxEffort::Long);
    c.args(["--default-language", "1364-2005"]).args(&files);
    tools::run(&mut c, &dir).unwrap();
    let log = tools::run(&mut Command::new(dir.join("obj/Vtb")), &dir).unwrap();
    eprintln!("{}", log.trim());
    check_run(cfg, &log, &out, name);
    eprintln!("{name} total {:.1}s", t0.elapsed().as_secs_f64());
}

#[test]
fn ulx3s_top_icarus_decodes_to_reference() {
    if !tools::require("iverilog").unwrap() {
        return;
    }
    let t0 = std::time::Instant::now();
    let cfg = tiny();
    let dir = work_dir("ulx3s_icarus");
    let (files, out) = prepare(&dir, &cfg, 5);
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
fn ulx3s_top_verilator_decodes_to_reference() {
    if !tools::require("verilator").unwrap() {
        return;
    }
    verilator(&tiny(), "ulx3s_verilator", 5);
}

/// One whole 720p60 frame (plus the core filling up) of a small core in Verilator:
/// opt-in (REFOCUS_FULL_FRAME=1), it costs minutes.
#[test]
fn ulx3s_top_720p_verilator_decodes_to_reference() {
    if std::env::var("REFOCUS_FULL_FRAME").as_deref() != Ok("1") {
        eprintln!("SKIP: set REFOCUS_FULL_FRAME=1 for the 720p frame");
        return;
    }
    if !tools::require("verilator").unwrap() {
        return;
    }
    let cfg = BoardConfig::paper(&[0, 2])
        .unwrap()
        .on_board(ulx3s::default_board())
        .unwrap();
    verilator(&cfg, "ulx3s_verilator_720p", 4);
}

#[test]
fn lpf_constrains_the_tops_ports_and_the_plans_clocks() {
    let cfg = BoardConfig::paper(&[0, 2, 4, 6])
        .unwrap()
        .on_board(ulx3s::default_board())
        .unwrap();
    let files =
        refocus_hdl::gen::ulx3s::project_files(&cfg, "refocus-hdl generate --board ulx3s").unwrap();
    let lpf = &files
        .iter()
        .find(|f| f.path.ends_with("ulx3s.lpf"))
        .unwrap()
        .text;
    let v = &files
        .iter()
        .find(|f| f.path.ends_with("refocus_ulx3s.v"))
        .unwrap()
        .text;
    let header = v
        .lines()
        .find(|l| l.starts_with("module refocus_ulx3s("))
        .unwrap();
    for l in lpf.lines().filter(|l| l.starts_with("LOCATE COMP")) {
        let port = l.split('"').nth(1).unwrap().split('[').next().unwrap();
        assert!(header.contains(port), "{l}: no port {port} in {header}");
    }
    // SPEC §12 pins, as the board's ulx3s_v20.lpf has them
    for (p, site) in [
        ("clk_25mhz", "G2"),
        ("gpdi_dp[0]", "A16"),
        ("gpdi_dp[1]", "A14"),
        ("gpdi_dp[2]", "A12"),
        ("gpdi_dp[3]", "A17"),
        ("btn[0]", "D6"),
        ("sw[3]", "E7"),
        ("led[7]", "H3"),
    ] {
        assert!(
            lpf.contains(&format!("LOCATE COMP \"{p}\" SITE \"{site}\" ;")),
            "{p} at {site}"
        );
    }
    assert!(lpf.contains("IOBUF PORT \"gpdi_dp[3]\" IO_TYPE=LVCMOS33D"));
    assert!(lpf.contains("FREQUENCY PORT \"clk_25mhz\" 25.000000 MHz ;"));
    assert!(
        lpf.contains("CLKOS pixel 74.000000 MHz, CLKOS2 gearbox 185.000000 MHz")
            && lpf.contains("CLKOP ODDRX1F 370.000000 MHz"),
        "{lpf}"
    );
    let mk = &files
        .iter()
        .find(|f| f.path.ends_with("Makefile"))
        .unwrap()
        .text;
    assert!(mk.contains("--85k --package CABGA381 --speed 6"), "{mk}");
    assert!(mk.contains("LPF = ../../constraints/ulx3s.lpf"));
}
