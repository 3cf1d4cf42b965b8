//! The Atlys top with the focal stack (`generate --board atlys --stack`): the
//! board's pixel domain (test source → stack core with its board views → DVI
//! transmitter) in rust-hdl and as exported Verilog in Icarus and Verilator,
//! the slide switches changing the view between frames (every view, a setting
//! past the last), each display frame's TMDS words against the software
//! encoder of the reference's view (`hdl::stack::run::expected_view`, the depth
//! view as the ramp ⌊255·j/(K−1)⌋ computed here) in its window, black around;
//! Yosys of the whole 720p stack top; the CLI and its refusals.

mod common;

use common::hdmi::*;
use refocus_hdl::boards::atlys::{self as atlys, TOP};
use refocus_hdl::boards::BoardConfig;
use refocus_hdl::hdl::pipe_core::expected_board_view;
use refocus_hdl::hdl::stack::run::{expected_view, reference_stack};
use refocus_hdl::hdl::video_pipe::VideoPipe;
use refocus_hdl::reference::tmds::{self as swtmds, Decoded};
use refocus_hdl::reference::video_pipe::expected_symbols;
use refocus_hdl::reference::Frame;
use refocus_hdl::sim::verilog_sim::Simulator;
use rust_hdl::prelude::*;
use std::path::Path;
use std::process::Command;

/// The tiny board (24 × 12 raster, m = 2, 6 × 3 lenses, RGB, lut F = 4) with a
/// stack whose slices bracket the test source's two planes (a' = 1 and 2).
fn tiny_stack(shifts: &[i64], radius: usize) -> BoardConfig {
    let cfg = BoardConfig::tiny().unwrap().with_stack(shifts, radius);
    cfg.validate().unwrap();
    cfg
}

/// The source frame as the core sees it.
fn source_frame(cfg: &BoardConfig) -> Frame {
    cfg.source.frame_channels(cfg.core.channels)
}

/// The depth view, independently of `expected_board_view`: the reference
/// stack's depth index scaled to ⌊255·j/(K−1)⌋ in every channel.
fn depth_ramp(cfg: &BoardConfig) -> Frame {
    let sc = cfg.stack_config().unwrap();
    let f = source_frame(cfg);
    let d = reference_stack(&sc, &f).unwrap().depth;
    let k = sc.shifts.len();
    Frame::from_fn(f.width, f.height, f.channels, |x, y, _| {
        let j = d.data[y * f.width + x] as usize;
        if k < 2 {
            0
        } else {
            (255 * j / (k - 1)) as u8
        }
    })
}

/// What display frame with switch setting `sw` shows: the view clamped to the
/// ones that exist (K + 2), the depth view as the ramp.
fn want_view(cfg: &BoardConfig, sw: usize) -> Frame {
    let sc = cfg.stack_config().unwrap();
    let view = sw.min(sc.shifts.len() + 1);
    let f = if view == 1 {
        depth_ramp(cfg)
    } else {
        expected_view(&sc, &source_frame(cfg), view).unwrap()
    };
    // the crate's twin agrees with the independent ramp
    assert_eq!(
        expected_board_view(&sc, &source_frame(cfg), sw)
            .unwrap()
            .data,
        f.data
    );
    f
}

/// Checks display frame `frame_no` of recorded TMDS words (index = cycles
/// after reset) against the software encoder of `frame` in its window: every
/// word of the frame, blanking and syncs included, then the active area
/// decoded back to pixels.
fn check_display_frame(
    cfg: &BoardConfig,
    words: &[[u16; 3]],
    frame_no: u64,
    frame: &Frame,
    who: &str,
) {
    let mode = cfg.video.mode;
    let fc = mode.frame_cycles();
    let start = (frame_no * fc) as usize;
    let d = VideoPipe::<24>::tmds_delay();
    let mut enc = [swtmds::TmdsEncoder::new(); 3];
    let (x0, y0) = cfg.window();
    let mut inside = 0;
    for i in 0..fc as usize {
        let (x, y) = mode.advance(i as u64);
        let want = expected_symbols(cfg, frame, &mut enc, x, y);
        let got = words[start + i + d];
        assert_eq!(
            got,
            want,
            "{who}: display frame {frame_no} TMDS at ({x}, {y}) (decoded {:?})",
            got.map(swtmds::decode)
        );
        if x >= mode.h_active || y >= mode.v_active {
            continue;
        }
        let rgb: Vec<u8> = (0..3)
            .map(|l| match swtmds::decode(got[2 - l]) {
                Decoded::Data(v) => v,
                other => panic!("{who}: ({x}, {y}): {other:?} in the active area"),
            })
            .collect();
        let (fx, fy) = (x as i64 - x0 as i64, y as i64 - y0 as i64);
        let inwin =
            fx >= 0 && fy >= 0 && (fx as usize) < frame.width && (fy as usize) < frame.height;
        let want: Vec<u8> = (0..3)
            .map(|c| {
                if inwin {
                    frame.get(
                        fx as usize,
                        fy as usize,
                        if frame.channels == 3 { c } else { 0 },
                    )
                } else {
                    0
                }
            })
            .collect();
        inside += inwin as usize;
        assert_eq!(
            rgb, want,
            "{who}: frame {frame_no} pixel at display ({x}, {y})"
        );
    }
    assert_eq!(inside, frame.width * frame.height, "{who}: window size");
}

/// Cycles (after reset) at which the switches move to `sws[k]`: half a frame
/// before source frame `k + 1`'s first pixel, which display frame `k + 1` shows.
fn moves(cfg: &BoardConfig, lead: usize, sws: &[usize]) -> Vec<(u64, usize)> {
    let fc = cfg.video.mode.frame_cycles();
    (1..sws.len())
        .map(|k| ((k as u64 + 1) * fc - lead as u64 - fc / 2, sws[k]))
        .collect()
}

/// Recorded TMDS words and LED value per cycle, and the final `sync_error`.
struct Run {
    words: Vec<[u16; 3]>,
    leds: Vec<u8>,
    sync_error: bool,
    /// Cycles the source raster leads the display.
    lead: usize,
}

fn run_rusthdl<const DW: usize>(cfg: &BoardConfig, sws: &[usize]) -> Run {
    let mut uut = VideoPipe::<DW>::new(cfg).unwrap();
    uut.connect_all();
    let lead = uut.lead();
    let mv = moves(cfg, lead, sws);
    let n = (1 + sws.len() as u64) * cfg.video.mode.frame_cycles() + 20;
    let mut sim = Simulation::new();
    sim.add_clock(5, |x: &mut Box<VideoPipe<DW>>| {
        x.clock.next = !x.clock.val()
    });
    let rec = std::sync::Arc::new(std::sync::Mutex::new((vec![], vec![], false)));
    let rec2 = rec.clone();
    let sw0 = sws[0];
    sim.add_testbench(move |mut sim: Sim<VideoPipe<DW>>| {
        let mut x = sim.init()?;
        x.sw.next = (sw0 as u64).into();
        x.reset.next = true;
        wait_clock_cycle!(sim, clock, x);
        x.reset.next = false;
        for i in 0..n {
            if let Some(&(_, s)) = mv.iter().find(|(at, _)| *at == i) {
                x.sw.next = (s as u64).into();
            }
            {
                let mut r = rec2.lock().unwrap();
                r.0.push([
                    x.tmds0.val().index() as u16,
                    x.tmds1.val().index() as u16,
                    x.tmds2.val().index() as u16,
                ]);
                r.1.push(x.shift_index.val().index() as u8);
            }
            wait_clock_cycle!(sim, clock, x);
        }
        rec2.lock().unwrap().2 = x.sync_error.val();
        sim.done(x)
    });
    sim.run(Box::new(uut), 20 * (n + 10)).unwrap();
    let (words, leds, sync_error) = rec.lock().unwrap().clone();
    Run {
        words,
        leds,
        sync_error,
        lead,
    }
}

/// The pixel domain exported for `cfg` and run in `sim` with the same switch
/// schedule as [`run_rusthdl`]; words recorded from cycle 0.
fn run_verilog(sim: Simulator, cfg: &BoardConfig, sws: &[usize], name: &str) -> Run {
    let dir = work_dir(name);
    let (v, lead) = if cfg.core.channels == 3 {
        let mut uut = VideoPipe::<24>::new(cfg).unwrap();
        uut.connect_all();
        let lead = uut.lead();
        (
            export(&uut, "video_pipe", "// board pixel domain, stack"),
            lead,
        )
    } else {
        let mut uut = VideoPipe::<8>::new(cfg).unwrap();
        uut.connect_all();
        let lead = uut.lead();
        (
            export(&uut, "video_pipe", "// board pixel domain, stack"),
            lead,
        )
    };
    let dut = dir.join("video_pipe.v");
    std::fs::write(&dut, v).unwrap();
    let n = (1 + sws.len() as u64) * cfg.video.mode.frame_cycles() + 20;
    let mv: String = moves(cfg, lead, sws)
        .iter()
        .map(|(at, s)| format!("      if (i == {at}) sw = 4'd{s};\n"))
        .collect();
    let out = dir.join("tmds.hex");
    let tb = format!(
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
{mv}      $fwrite(f, "%h %h %h %h\n", tmds0, tmds1, tmds2, shift_index);
      #5 clock = 1'b1; #5 clock = 1'b0;
    end
    $fclose(f);
    if (sync_error) $display("FAIL sync_error");
    else $display("PASS video_pipe %0d cycles", i);
    $finish;
  end
endmodule
"#,
        sw0 = sws[0],
        out = out.display()
    );
    let tbp = dir.join("tb_pipe.v");
    std::fs::write(&tbp, tb).unwrap();
    match sim {
        // the refocusing slices' own width warnings are their tests' business
        // (tests/stack_hw.rs); the board's view logic is checked
        Simulator::Verilator => {
            run_verilator_skip(
                &dir,
                &[&tbp, &dut],
                "tb",
                "PASS video_pipe",
                &["tb.dut.core.stack___05F0.stack"],
            );
        }
        Simulator::Icarus => {
            run_iverilog(&dir, &[&tbp, &dut], "tb", "PASS video_pipe");
        }
    }
    let text = std::fs::read_to_string(&out).unwrap();
    let (mut words, mut leds) = (vec![], vec![]);
    for l in text.lines() {
        let v: Vec<u16> = l
            .split(' ')
            // X (Icarus, before the first whole frame: RAM has no initial
            // value) becomes a word no encoder makes, failing any checked frame
            .map(|w| u16::from_str_radix(w, 16).unwrap_or(0xffff))
            .collect();
        words.push([v[0], v[1], v[2]]);
        leds.push(v[3] as u8);
    }
    Run {
        words,
        leds,
        sync_error: false,
        lead,
    }
}

/// Every display frame 1..=sws.len() against its view; the LEDs show the
/// clamped setting when the source frame that display frame shows starts.
fn check_run(cfg: &BoardConfig, r: &Run, sws: &[usize], who: &str) {
    assert!(
        !r.sync_error,
        "{who}: core output not aligned with the display window"
    );
    let fc = cfg.video.mode.frame_cycles() as usize;
    let last = cfg.selections() - 1;
    for (k, &sw) in sws.iter().enumerate() {
        let f = want_view(cfg, sw);
        check_display_frame(cfg, &r.words, 1 + k as u64, &f, &format!("{who} sw={sw}"));
        assert_eq!(
            r.leds[(k + 1) * fc - r.lead] as usize,
            sw.min(last),
            "{who}: LEDs as source frame {} starts",
            k + 1
        );
    }
}

/// Settings: depth first, then every view, one past the last (clamped to the
/// last slice) and depth again, a frame each.
fn schedule(cfg: &BoardConfig) -> Vec<usize> {
    let k = cfg.stack_config().unwrap().shifts.len();
    let mut v = vec![1, 0];
    v.extend(2..k + 2);
    v.extend([15, 1]);
    v
}

const SHIFTS: [i64; 3] = [-1, 1, 2];

/// The test is meaningful: the views differ from each other and the depth
/// uses more than one index.
#[test]
fn tiny_stack_views_differ() {
    let cfg = tiny_stack(&SHIFTS, 1);
    let views: Vec<Vec<u8>> = (0..5).map(|v| want_view(&cfg, v).data).collect();
    for a in 0..5 {
        for b in a + 1..5 {
            assert_ne!(views[a], views[b], "views {a} and {b} are the same picture");
        }
    }
    let ramp = depth_ramp(&cfg);
    let mut levels: Vec<u8> = ramp.data.clone();
    levels.sort_unstable();
    levels.dedup();
    assert!(levels.len() >= 2, "one depth only: {levels:?}");
    assert!(
        levels.iter().all(|l| [0, 127, 255].contains(l)),
        "{levels:?}"
    );
}

#[test]
fn rusthdl_tiny_stack_top_every_view() {
    let cfg = tiny_stack(&SHIFTS, 1);
    let sws = schedule(&cfg);
    let t0 = std::time::Instant::now();
    let r = run_rusthdl::<24>(&cfg, &sws);
    eprintln!(
        "rust-hdl stack pipe, {} frames: {:.1} s",
        sws.len() + 1,
        t0.elapsed().as_secs_f64()
    );
    check_run(&cfg, &r, &sws, "rust-hdl");
}

/// An all-255 source (every focus measure 0: depth 0, black in the depth
/// view; the composite and slices white), mono (shown as grey), two slices.
#[test]
fn rusthdl_tiny_stack_top_all_255_mono() {
    let mut cfg = BoardConfig::tiny().unwrap();
    cfg.core.channels = 1;
    cfg.source.colours = [0xffffff; 4];
    let cfg = cfg.with_stack(&[0, 2], 1);
    cfg.validate().unwrap();
    assert!(want_view(&cfg, 0).data.iter().all(|&v| v == 255));
    assert!(want_view(&cfg, 1).data.iter().all(|&v| v == 0));
    let sws = [0, 1, 3];
    let r = run_rusthdl::<8>(&cfg, &sws);
    check_run(&cfg, &r, &sws, "rust-hdl mono all-255");
}

#[test]
fn verilog_tiny_stack_top_every_view() {
    let cfg = tiny_stack(&SHIFTS, 1);
    let sws = schedule(&cfg);
    if refocus_hdl::sim::tools::require("verilator").unwrap() {
        let t0 = std::time::Instant::now();
        let r = run_verilog(Simulator::Verilator, &cfg, &sws, "stack_pipe_verilator");
        eprintln!("verilator stack pipe: {:.1} s", t0.elapsed().as_secs_f64());
        check_run(&cfg, &r, &sws, "verilator");
    }
    if refocus_hdl::sim::tools::require("iverilog").unwrap() {
        let t0 = std::time::Instant::now();
        let r = run_verilog(Simulator::Icarus, &cfg, &sws, "stack_pipe_icarus");
        eprintln!("icarus stack pipe: {:.1} s", t0.elapsed().as_secs_f64());
        check_run(&cfg, &r, &sws, "icarus");
    }
}

/// The largest RGB stack the README reports at 720p (lut F = 4, a' ∈ {0, 2},
/// r = 3) in the whole Atlys top: fits the XC6SLX45, no latches or undriven
/// nets, the LUT-level bound of the board tops, the board's primitives kept.
#[test]
fn yosys_xc6s_720p_stack_top_fits() {
    if !refocus_hdl::sim::tools::require("yosys").unwrap() {
        return;
    }
    let cfg = BoardConfig::paper(&[0, 2]).unwrap().with_stack(&[0, 2], 3);
    cfg.validate().unwrap();
    let v = atlys::top_verilog(&cfg).unwrap();
    let t0 = std::time::Instant::now();
    let r =
        refocus_hdl::sim::yosys::synth_xc6s(&v, TOP, &work_dir("yosys_stack_top"), &[]).unwrap();
    let cap = refocus_hdl::device::XC6SLX45.capacity;
    eprintln!(
        "refocus_atlys --stack=0,2 720p60: {} ({:.0} s)",
        r.summary(&cap),
        t0.elapsed().as_secs_f64()
    );
    assert!(r.does_not_fit(&cap).is_none(), "{}", r.summary(&cap));
    assert_eq!((r.latches, r.undriven), (0, 0));
    assert!(
        r.lut_levels <= 6,
        "{} LUT levels: {:?}",
        r.lut_levels,
        r.deepest_path
    );
    for prim in [
        "OSERDES2",
        "BUFPLL",
        "PLL_BASE",
        "DCM_CLKGEN",
        "OBUFDS",
        "BUFG",
    ] {
        assert!(
            r.cells.keys().any(|c| c == prim),
            "{prim} missing: {:?}",
            r.cells
        );
    }
    // the block RAM is the stack plan's (the board adds none)
    let plan = refocus_hdl::hdl::stack::plan(&cfg.stack_config().unwrap()).unwrap();
    assert!(
        r.ramb16_equiv() <= plan.bram.total + refocus_hdl::boards::BOARD_OWN_RAMB16 + 0.01,
        "{} RAMB16 mapped, {} planned",
        r.ramb16_equiv(),
        plan.bram.total
    );
}

// ---------------------------------------------------------------- CLI

fn generate(args: &[&str], out: &Path) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_refocus-hdl"))
        .arg("generate")
        .args(args)
        .args(["--no-synth", "--out"])
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

const TINY: [&str; 8] = [
    "--m",
    "2",
    "--lenses",
    "6,3",
    "--video",
    "tiny",
    "--focus-radius",
    "1",
];

/// `generate --board atlys --stack` writes the stack top, its UCF and ISE
/// scripts (and the stack core) with `--stack` in every header; the top is
/// the one the library builds for that configuration.
#[test]
fn cli_generate_board_stack_writes_the_project() {
    let out = work_dir("cli_stack_project");
    let mut args = TINY.to_vec();
    args.extend(["--stack=-1,1,2", "--board", "atlys"]);
    let (code, err) = generate(&args, &out);
    assert_eq!(code, Some(0), "{err}");
    let regen = "--stack=-1,1,2 --focus-radius 1 --board atlys --video tiny --input pattern";
    for f in [
        "hdl_out/refocus_atlys.v",
        "constraints/atlys.ucf",
        "hdl_out/ise/build.tcl",
        "hdl_out/ise/Makefile",
        "hdl_out/refocus_stack.v",
        "hdl_out/refocus_core.v",
    ] {
        let t = std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        let head: String = t.lines().take(8).collect::<Vec<_>>().join("\n");
        assert!(head.contains(regen), "{f} header lacks the stack:\n{head}");
        assert!(!head.contains("--board-shifts"), "{f}: {head}");
    }
    let v = std::fs::read_to_string(out.join("hdl_out/refocus_atlys.v")).unwrap();
    let cfg = tiny_stack(&SHIFTS, 1);
    let lib = atlys::top_verilog_with(
        &BoardConfig {
            source: refocus_hdl::reference::test_source::TestSourceConfig::for_window(2, 6, 3),
            ..cfg
        },
        "x",
    )
    .unwrap();
    let body = |s: &str| s.split_once("`timescale").unwrap().1.to_string();
    assert_eq!(
        body(&v),
        body(&lib),
        "the CLI's top is not the library's stack top"
    );
    assert!(v.contains("focal-stack core") && v.contains("0 = all-in-focus, 1 = depth"));
    // the stack is in the top: its focus stage and no lone refocusing core
    assert!(
        v.contains("module refocus_atlys__fctl("),
        "no stack focus stage"
    );
}

/// Refusals, exit 2, nothing written: options that make no sense with a stack,
/// a stack that does not fit the board (with the numbers), what the stack core
/// cannot do.
#[test]
fn cli_generate_board_stack_refusals() {
    let out = work_dir("cli_stack_refusals");
    let cases: [(&[&str], &[&str]); 5] = [
        (
            &["--stack=0,2", "--board-shifts", "0,2"],
            &["refocus_atlys (720p60, --stack)", "--board-shifts", "views"],
        ),
        (
            &["--stack=-4..=4:2"],
            &[
                "refocus_atlys (720p60, --stack)",
                "331.0 RAMB16",
                "116",
                "--stack",
            ],
        ),
        (
            &["--stack=0,2", "--interp", "linear"],
            &["refocus_atlys (720p60, --stack)", "linear"],
        ),
        (
            &["--stack=0,2", "--input", "hdmi", "--video", "tiny"],
            &["--input hdmi", "--video"],
        ),
        (
            &[
                "--m",
                "2",
                "--lenses",
                "6,3",
                "--video",
                "tiny",
                "--stack=0,1",
                "--focus-radius",
                "5",
            ],
            &[
                "refocus_atlys (tiny, --stack)",
                "needs 7 idle lines",
                "gives 6",
                "--focus-radius",
            ],
        ),
    ];
    for (args, needles) in cases {
        let mut a = args.to_vec();
        a.extend(["--board", "atlys"]);
        let (code, err) = generate(&a, &out);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: '{n}' not in: {err}");
        }
        assert!(!out.join("hdl_out").exists(), "{args:?} wrote files");
    }
}

// ---------------------------------------------------------------- HDMI input

// The HDMI-input pixel domain carries the same core slot: a random light field
// sent as TMDS by the software encoder, captured at a bit phase per lane with
// skew, through the stack, the depth view decoded against the reference.
// (Stimulus and classification as in tests/atlys_hdmi_in.rs.)

use common::test_frame;
use refocus_hdl::hdl::hdmi_pipe::HdmiPipe;
use refocus_hdl::reference::dvi_rx::capture;

const DELAYS: [usize; 3] = [3, 17, 26];

fn input_raw(cfg: &BoardConfig, frame: &Frame, cycles: usize) -> Vec<[u16; 3]> {
    let mode = cfg.video.mode;
    let mut enc = [swtmds::TmdsEncoder::new(); 3];
    let sym: Vec<[u16; 3]> = (0..cycles)
        .map(|n| {
            let (x, y) = mode.advance(n as u64);
            expected_symbols(cfg, frame, &mut enc, x, y)
        })
        .collect();
    let lanes: Vec<Vec<u16>> = (0..3)
        .map(|l| {
            let s: Vec<u16> = sym.iter().map(|w| w[l]).collect();
            capture(&s, DELAYS[l], false)
        })
        .collect();
    let n = lanes.iter().map(|l| l.len()).min().unwrap();
    (0..n)
        .map(|i| [lanes[0][i], lanes[1][i], lanes[2][i]])
        .collect()
}

fn run_hdmi_rusthdl(cfg: &BoardConfig, raw: Vec<[u16; 3]>, sw: usize) -> (Vec<[u16; 3]>, bool) {
    let mut uut = HdmiPipe::<24>::new(cfg).unwrap();
    uut.connect_all();
    let n = raw.len();
    let mut sim = Simulation::new();
    sim.add_clock(5, |x: &mut Box<HdmiPipe<24>>| x.clock.next = !x.clock.val());
    let rec = std::sync::Arc::new(std::sync::Mutex::new((vec![], false)));
    let rec2 = rec.clone();
    sim.add_testbench(move |mut sim: Sim<HdmiPipe<24>>| {
        let mut x = sim.init()?;
        x.sw.next = (sw as u64).into();
        x.rx_ok.next = true;
        x.reset.next = true;
        wait_clock_cycle!(sim, clock, x);
        x.reset.next = false;
        for w in raw.iter() {
            x.raw0.next = (w[0] as u64).into();
            x.raw1.next = (w[1] as u64).into();
            x.raw2.next = (w[2] as u64).into();
            wait_clock_cycle!(sim, clock, x);
            let mut r = rec2.lock().unwrap();
            r.0.push([
                x.tmds0.val().index() as u16,
                x.tmds1.val().index() as u16,
                x.tmds2.val().index() as u16,
            ]);
            r.1 |= x.sync_error.val();
        }
        sim.done(x)
    });
    sim.run(Box::new(uut), 10 * (n as u64 + 10)).unwrap();
    let r = rec.lock().unwrap();
    (r.0.clone(), r.1)
}

/// Whether output word `n` is what display position `n - s` shows: control
/// tokens in blanking, `out` in its window, black around.
fn word_ok(cfg: &BoardConfig, out: &Frame, words: &[[u16; 3]], s: usize, n: usize) -> bool {
    let mode = cfg.video.mode;
    let (x, y) = mode.advance((n + mode.frame_cycles() as usize - s) as u64);
    let p = mode.at(x, y);
    let d = words[n].map(swtmds::decode);
    if !p.de {
        let c0 = ((p.vsync as u8) << 1) | p.hsync as u8;
        return d
            == [
                Decoded::Control(c0),
                Decoded::Control(0),
                Decoded::Control(0),
            ];
    }
    let (x0, y0) = cfg.window();
    let (fx, fy) = (x as i64 - x0 as i64, y as i64 - y0 as i64);
    let inside = fx >= 0 && fy >= 0 && (fx as usize) < out.width && (fy as usize) < out.height;
    let want = if inside {
        [0, 1, 2].map(|c| out.get(fx as usize, fy as usize, c))
    } else {
        [0; 3]
    };
    d == [
        Decoded::Data(want[2]),
        Decoded::Data(want[1]),
        Decoded::Data(want[0]),
    ]
}

/// HDMI in → stack (depth view, then all-in-focus) → HDMI out in rust-hdl
/// (tiny raster): after lock every output word is the reference's, at one
/// display alignment for all frames.
#[test]
fn rusthdl_tiny_hdmi_input_stack_top() {
    let cfg = tiny_stack(&SHIFTS, 1);
    let sc = cfg.stack_config().unwrap();
    let (w, h) = (cfg.core.width(), cfg.core.height());
    let input = test_frame(w, h, 3, 0, 10);
    let fc = cfg.video.mode.frame_cycles() as usize;
    // lanes lock and deskew, the mode is checked, live from the next frame start
    let from = 4 * fc;
    for sw in [1usize, 0] {
        let out = expected_board_view(&sc, &input, sw).unwrap();
        let raw = input_raw(&cfg, &input, 7 * fc);
        let (words, err) = run_hdmi_rusthdl(&cfg, raw, sw);
        assert!(!err, "sw={sw}: sync_error");
        let fits: Vec<usize> = (0..fc)
            .filter(|&s| (from..words.len()).all(|n| word_ok(&cfg, &out, &words, s, n)))
            .collect();
        assert_eq!(
            fits.len(),
            1,
            "sw={sw}: no single display alignment shows the reference's view: {fits:?}"
        );
    }
}

/// The 720p HDMI-input top with the stack exports (the receiver, the stack,
/// the EDID; the stack's views on the switches in its header).
#[test]
fn hdmi_input_stack_top_exports() {
    let cfg = BoardConfig::paper(&[0, 2])
        .unwrap()
        .with_stack(&[0, 2], 3)
        .with_hdmi_input();
    cfg.validate().unwrap();
    let v = atlys::top_verilog(&cfg).unwrap();
    for part in [
        "HDMI input on J3",
        "focal-stack core",
        "--stack=0,2 --focus-radius 3 --board atlys --video 720p60 --input hdmi",
        "module refocus_atlys__fctl(",
        "module refocus_atlys__edid(",
    ] {
        assert!(v.contains(part), "'{part}' missing");
    }
}
