//! The Atlys top with the focal stack (`generate --board atlys --stack`): the
//! board's pixel domain (test source → stack core with its board views → DVI
//! transmitter) in rust-hdl and as exported Verilog in Icarus and Verilator,
//! the slide switches changing the view between frames (every view, a setting
//! past the last), each display frame's TMDS words against the software
//! encoder of the reference's view (`hdl::stack::expected::expected_view`, the depth
//! view as the ramp ⌊255·j/(K−1)⌋ computed here) in its window, black around.
//! Yosys of the whole 720p stack top, the CLI and HDMI input → stack:
//! tests/atlys_stack_top.rs.

mod common;

use refocus_hdl::boards::BoardConfig;
use refocus_hdl::hdl::stack::expected::{expected_view, reference_stack};
use refocus_hdl::hdl::video::pipe_core::expected_board_view;
use refocus_hdl::hdl::video::video_pipe::VideoPipe;
use refocus_hdl::reference::tmds::{self as swtmds, Decoded};
use refocus_hdl::reference::{Frame, Interp};
use refocus_hdl::sim::verilog_sim::Simulator;
use rust_hdl::prelude::*;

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
        let want = cfg.expected_symbols(frame, &mut enc, x, y);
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
    let mut uut = VideoPipe::<DW>::new(&cfg.pipe().unwrap()).unwrap();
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
/// schedule as [`run_rusthdl`] (`tests/common/pipe_tb.rs`); words recorded from
/// cycle 0.
fn run_verilog(sim: Simulator, cfg: &BoardConfig, sws: &[usize], name: &str) -> Run {
    let (_, lead) = common::pipe_tb::export_pipe(cfg);
    let mv = moves(cfg, lead, sws);
    let spec = common::pipe_tb::PipeRunSpec {
        cycles: (1 + sws.len() as u64) * cfg.video.mode.frame_cycles() + 20,
        sw0: sws[0],
        moves: &mv,
        record_from: 0,
        name,
        // the refocusing slices' own width warnings are their tests' business
        // (tests/stack_hw.rs); the board's view logic is checked
        skip_width: &["tb.dut.core.stack___05F0.stack"],
    };
    let r = common::pipe_tb::run_pipe(sim, cfg, &spec);
    eprintln!("{name}: {} frames, {:.1} s", sws.len() + 1, r.seconds);
    Run {
        words: r.words,
        leds: r.leds,
        sync_error: false,
        lead: r.lead,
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

/// Nearest, then linear slices (the board's lead follows the core's latency).
#[test]
fn rusthdl_tiny_stack_top_every_view() {
    for interp in [Interp::Nearest, Interp::Linear] {
        let mut cfg = BoardConfig::tiny().unwrap();
        cfg.core.interp = interp;
        let cfg = cfg.with_stack(&SHIFTS, 1);
        cfg.validate().unwrap();
        let sws = schedule(&cfg);
        let t0 = std::time::Instant::now();
        let r = run_rusthdl::<24>(&cfg, &sws);
        eprintln!(
            "rust-hdl {interp} stack pipe, {} frames: {:.1} s",
            sws.len() + 1,
            t0.elapsed().as_secs_f64()
        );
        check_run(&cfg, &r, &sws, &format!("rust-hdl {interp}"));
    }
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

/// The Atlys stack top's pixel domain at 720p (`generate --stack=0,2`: K = 2
/// RGB slices, lut F = 4, r = 3, the largest RGB stack that fits): one whole
/// frame of the all-in-focus view in Verilator (the other views: tiny, above).
#[test]
fn verilator_720p_stack_top_whole_frames() {
    if !refocus_hdl::sim::tools::require("verilator").unwrap() {
        return;
    }
    let cfg = BoardConfig::paper(&[0, 2]).unwrap().with_stack(&[0, 2], 3);
    cfg.validate().unwrap();
    assert_eq!(cfg.stack_config().unwrap().shifts.len(), 2);
    let sws = [0];
    let r = run_verilog(Simulator::Verilator, &cfg, &sws, "stack_pipe_720p");
    check_run(&cfg, &r, &sws, "verilator 720p stack");
}
