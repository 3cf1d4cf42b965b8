//! The Atlys board: test source against its software twin; the pixel domain
//! (source → core → DVI transmitter) in rust-hdl (tiny mode) and in Verilator
//! (full frames), TMDS decoded back to the reference refocus; the top level's
//! UCF, ISE scripts and Yosys fit; the refusals.

mod common;

use common::hdmi::*;
use refocus_hdl::reference::tmds::{self as swtmds};
use rust_hdl::prelude::*;
#[allow(unused_imports)]
use std::path::{Path, PathBuf};
#[allow(unused_imports)]
use std::process::Command;

use refocus_hdl::hdl::video::test_source::{TestSource, TEST_SOURCE_LATENCY};
use refocus_hdl::reference::test_source::TestSourceConfig;

#[test]
fn test_source_rusthdl_matches_software_twin() {
    let cfg = TestSourceConfig {
        m: 3,
        n_s: 5,
        n_t: 4,
        back_shift: 2,
        front_shift: -3,
        back_log2: 1,
        front_log2: 0,
        front_rect: [2, 1, 11, 9],
        ..TestSourceConfig::default()
    };
    let frame = cfg.frame();
    let (w, h) = (cfg.width(), cfg.height());
    let mut uut = TestSource::new(&cfg).unwrap();
    uut.connect_all();
    let mut sim = Simulation::new();
    sim.add_clock(5, |x: &mut Box<TestSource>| x.clock.next = !x.clock.val());
    let rec = std::sync::Arc::new(std::sync::Mutex::new(vec![]));
    let rec2 = rec.clone();
    sim.add_testbench(move |mut sim: Sim<TestSource>| {
        let mut x = sim.init()?;
        x.reset.next = true;
        wait_clock_cycle!(sim, clock, x);
        x.reset.next = false;
        // two frames: lines of w valid pixels with 3 idle cycles, 5 idle cycles and a
        // frame_reset between frames
        let mut sched = vec![];
        for _ in 0..2 {
            sched.extend([false; 4].map(|_| (false, false)));
            sched.push((false, true));
            for _ in 0..h {
                sched.extend((0..w).map(|_| (true, false)));
                sched.extend((0..3).map(|_| (false, false)));
            }
        }
        sched.extend((0..4).map(|_| (false, false)));
        for (valid, fr) in sched {
            x.valid.next = valid;
            x.frame_reset.next = fr;
            wait_clock_cycle!(sim, clock, x);
            if x.out.valid.val() {
                rec2.lock()
                    .unwrap()
                    .push((x.out.sof.val(), x.out.data.val().index() as u32));
            }
        }
        sim.done(x)
    });
    sim.run(Box::new(uut), 100_000).unwrap();
    let got = rec.lock().unwrap().clone();
    assert_eq!(got.len(), 2 * w * h);
    assert_eq!(TEST_SOURCE_LATENCY, 1);
    for (i, (sof, rgb)) in got.iter().enumerate() {
        let p = i % (w * h);
        let (x, y) = (p % w, p / w);
        assert_eq!(*sof, p == 0, "sof at pixel {i}");
        let want = (0..3).fold(0u32, |a, c| (a << 8) | frame.get(x, y, c) as u32);
        assert_eq!(*rgb, want, "pixel ({x}, {y}) of frame {}", i / (w * h));
    }
    // both planes and all four colours are present
    for c in cfg.colours {
        assert!(got.iter().any(|g| g.1 == c), "colour {c:06x} missing");
    }
}

// ---------------------------------------------------------------- video pipe (top, pixel domain)

use refocus_hdl::boards::atlys::{ATLYS, TOP};
use refocus_hdl::boards::BoardConfig;
use refocus_hdl::gen::atlys;
use refocus_hdl::hdl::core::CoreConfig;
use refocus_hdl::hdl::video::video_pipe::VideoPipe;

use refocus_hdl::reference::tmds::Decoded;
use refocus_hdl::reference::video_timing::{video_format, VideoMode};
use refocus_hdl::reference::{Anchor, Model};
use refocus_hdl::sim::verilog_sim::Simulator;

/// Checks recorded TMDS words (index = cycles after reset) against the software
/// models for display frame `frame_no`, and decodes the window back to the
/// reference refocus of the test source (black around it, mono as gray); returns
/// the delay found.
fn check_pipe_words(
    cfg: &BoardConfig,
    words: &[[u16; 3]],
    frame_no: u64,
    sel: usize,
    who: &str,
) -> usize {
    let mode = cfg.video.mode;
    let fc = mode.frame_cycles();
    let frame = cfg.expected_frame(sel).unwrap();
    let start = (frame_no * fc) as usize;
    let expected: Vec<[u16; 3]> = {
        let mut enc = [swtmds::TmdsEncoder::new(); 3];
        (0..fc)
            .map(|i| {
                let (x, y) = mode.advance(i);
                cfg.expected_symbols(&frame, &mut enc, x, y)
            })
            .collect()
    };
    // the disparity state carries over from the previous frame only through the
    // last active line; every line ends in blanking, which resets it
    let delay = (0..16)
        .find(|&d| (0..fc as usize).all(|i| words[start + i + d] == expected[i]))
        .unwrap_or_else(|| {
            let d = VideoPipe::<24>::tmds_delay();
            let bad = (0..fc as usize)
                .find(|&i| words[start + i + d] != expected[i])
                .unwrap();
            let (x, y) = mode.advance(bad as u64);
            panic!(
                "{who}: TMDS stream differs at display ({x}, {y}): got {:?} want {:?} (decoded {:?})",
                words[start + bad + d],
                expected[bad],
                words[start + bad + d].map(swtmds::decode)
            )
        });
    assert_eq!(
        delay,
        VideoPipe::<24>::tmds_delay(),
        "{who}: documented delay"
    );
    // decode the active area back into pixels
    let (x0, y0) = cfg.window();
    let mut inside = 0;
    for i in 0..fc as usize {
        let (x, y) = mode.advance(i as u64);
        if x >= mode.h_active || y >= mode.v_active {
            continue;
        }
        let d = words[start + i + delay].map(swtmds::decode);
        let rgb: Vec<u8> = (0..3)
            .map(|l| match d[2 - l] {
                Decoded::Data(v) => v,
                other => panic!(
                    "{who}: ({x}, {y}) lane {}: {other:?} in the active area",
                    2 - l
                ),
            })
            .collect();
        let (fx, fy) = (x as i64 - x0 as i64, y as i64 - y0 as i64);
        let want: Vec<u8> =
            if fx >= 0 && fy >= 0 && (fx as usize) < frame.width && (fy as usize) < frame.height {
                inside += 1;
                (0..3)
                    .map(|c| {
                        frame.get(
                            fx as usize,
                            fy as usize,
                            if frame.channels == 3 { c } else { 0 },
                        )
                    })
                    .collect()
            } else {
                vec![0; 3]
            };
        assert_eq!(rgb, want, "{who}: decoded pixel at display ({x}, {y})");
    }
    assert_eq!(inside, frame.width * frame.height, "{who}: window size");
    delay
}

#[test]
fn video_pipe_rusthdl_tiny_mode_matches_reference() {
    tiny_pipe_rusthdl(&BoardConfig::tiny().unwrap());
}

/// The board top takes `--interp linear` like every other core parameter: the
/// lead follows the linear core's latency and the picture is SPEC §9's.
#[test]
fn video_pipe_rusthdl_tiny_mode_linear_core() {
    let mut cfg = BoardConfig::tiny().unwrap();
    cfg.core.interp = refocus_hdl::reference::Interp::Linear;
    // Odd shifts at even m under centre: the weight parity e = 0 case.
    cfg.core.shifts = vec![1, 3];
    cfg.validate().unwrap();
    let mut near = cfg.clone();
    near.core.interp = refocus_hdl::reference::Interp::Nearest;
    assert_ne!(
        cfg.expected_frame(0).unwrap().data,
        near.expected_frame(0).unwrap().data,
        "at a' = 1 linear must show another picture than nearest"
    );
    tiny_pipe_rusthdl(&cfg);
}

/// The window filling the active area (as a 1080p30 input does): the source
/// must restart before pixel (0, 0), not at it.
#[test]
fn video_pipe_rusthdl_tiny_mode_full_screen_window() {
    let mut cfg = BoardConfig::tiny().unwrap();
    cfg.core.lenses = (8, 3);
    cfg.core.shifts = vec![0, 1];
    cfg.source.n_s = 8;
    cfg.validate().unwrap();
    assert_eq!(cfg.window(), (0, 0));
    tiny_pipe_rusthdl(&cfg);
}

fn tiny_pipe_rusthdl(cfg: &BoardConfig) {
    let cfg = cfg.clone();
    let mut uut = VideoPipe::<24>::new(&cfg.pipe().unwrap()).unwrap();
    uut.connect_all();
    let n = 3 * cfg.video.mode.frame_cycles() as usize + 20;
    let mut sim = Simulation::new();
    sim.add_clock(5, |x: &mut Box<VideoPipe<24>>| {
        x.clock.next = !x.clock.val()
    });
    let rec = std::sync::Arc::new(std::sync::Mutex::new((vec![], false)));
    let rec2 = rec.clone();
    sim.add_testbench(move |mut sim: Sim<VideoPipe<24>>| {
        let mut x = sim.init()?;
        x.sw.next = 0.into();
        x.reset.next = true;
        wait_clock_cycle!(sim, clock, x);
        x.reset.next = false;
        for _ in 0..n {
            rec2.lock().unwrap().0.push([
                x.tmds0.val().index() as u16,
                x.tmds1.val().index() as u16,
                x.tmds2.val().index() as u16,
            ]);
            wait_clock_cycle!(sim, clock, x);
        }
        rec2.lock().unwrap().1 = x.sync_error.val();
        sim.done(x)
    });
    sim.run(Box::new(uut), 20 * (n as u64 + 10)).unwrap();
    let (words, err) = rec.lock().unwrap().clone();
    assert!(!err, "core output not aligned with the display window");
    check_pipe_words(&cfg, &words, 1, 0, "rust-hdl");
    check_pipe_words(&cfg, &words, 2, 0, "rust-hdl");
}

/// Exports the pixel domain for `cfg`, runs it in Verilator for
/// `1 + sws.len()` frames, and checks display frame `k` (k ≥ 1; frame 1 is the
/// first whole one) against the reference for switch setting `sws[k − 1]`: the
/// switches move half a frame before source frame `k`'s first pixel.
fn pipe_full_frame_verilator(cfg: &BoardConfig, sws: &[usize], name: &str) {
    if !have("verilator") {
        return;
    }
    let fc = cfg.video.mode.frame_cycles();
    let (_, lead) = common::pipe_tb::export_pipe(cfg);
    // source frame k starts `lead` cycles before display frame k
    let moves: Vec<(u64, usize)> = (1..sws.len())
        .map(|k| ((k as u64 + 1) * fc - lead as u64 - fc / 2, sws[k]))
        .collect();
    let spec = common::pipe_tb::PipeRunSpec {
        cycles: (1 + sws.len() as u64) * fc + 32,
        sw0: sws[0],
        moves: &moves,
        record_from: fc,
        name,
        // the refocusing core's own width warnings are its tests' business
        skip_width: &["tb.dut.core"],
    };
    let r = common::pipe_tb::run_pipe(Simulator::Verilator, cfg, &spec);
    eprintln!(
        "{name}: {} frames in Verilator, {:.1} s",
        sws.len() + 1,
        r.seconds
    );
    for (k, &sw) in sws.iter().enumerate() {
        check_pipe_words(cfg, &r.words, 1 + k as u64, sw, name);
    }
}

/// The paper's configuration (a' = 4) in display frame 1, then a' = 16 past the
/// vertical blank in frame 2: its core's vertical lead exceeds 720p's 30 blank
/// lines (anchor centre halves the lead of a shift, so 16 stands where eq. 13's
/// 8 stood), so each frame's last rows leave the core while the source sends
/// the next frame's first ones.
#[test]
fn video_pipe_verilog_verilator_full_720p_frames_paper_and_past_blank() {
    let cfg = BoardConfig::paper(&[0, 2, 4, 16]).unwrap();
    let (_, _, t) = refocus_hdl::hdl::core::plan(&cfg.core).unwrap();
    assert!(
        t.dv > 30,
        "a' = 16 must lead by more than the blank: {}",
        t.dv
    );
    pipe_full_frame_verilator(&cfg, &[2, 3], "pipe_720p_paper");
}

/// m = 4, mono, exact, 240 × 150 lenses (960 × 600 centred at (160, 60) in
/// 720p), a negative shift on the switches.
fn m4_mono_config() -> BoardConfig {
    let core = CoreConfig {
        m: 4,
        lenses: (240, 150),
        channels: 1,
        shifts: vec![-4, 1, 3],
        model: Model::Exact,
        interp: Default::default(),
        anchor: Default::default(),
    };
    BoardConfig::new(&ATLYS, video_format("720p60").unwrap(), core).unwrap()
}

#[test]
fn video_pipe_verilog_verilator_full_720p_frame_m4_mono() {
    let cfg = m4_mono_config();
    assert_eq!(cfg.window(), (160, 60));
    pipe_full_frame_verilator(&cfg, &[0], "pipe_720p_m4_mono");
}

/// `generate --interp linear` (SPEC §9): the paper's top with the linear core,
/// one whole 720p frame at a' = 3 (odd: between the nearest core's pictures;
/// the switches' shifts share one parity, as a centre linear core with even m
/// needs).
#[test]
fn video_pipe_verilog_verilator_full_720p_frame_linear() {
    let mut cfg = BoardConfig::paper(&[1, 3, 5, 7]).unwrap();
    cfg.core.interp = refocus_hdl::reference::Interp::Linear;
    cfg.validate().unwrap();
    let mut near = cfg.clone();
    near.core.interp = refocus_hdl::reference::Interp::Nearest;
    assert_ne!(
        cfg.expected_frame(1).unwrap().data,
        near.expected_frame(1).unwrap().data,
        "linear must show another picture than nearest at a' = 3"
    );
    pipe_full_frame_verilator(&cfg, &[1], "pipe_720p_linear");
}

/// 1080p30: m = 6, 320 × 180 lenses (1920 × 1080), RGB, lut F = 4.
fn config_1080p30() -> BoardConfig {
    let core = CoreConfig {
        lenses: (320, 180),
        shifts: vec![0, 2, 4, 6],
        ..CoreConfig::paper()
    };
    BoardConfig::new(&ATLYS, video_format("1080p30").unwrap(), core).unwrap()
}

#[test]
fn video_pipe_verilog_verilator_full_1080p30_frame() {
    let cfg = config_1080p30();
    assert_eq!(cfg.video.mode, VideoMode::CEA_1080P30);
    pipe_full_frame_verilator(&cfg, &[3], "pipe_1080p30");
}

// ---------------------------------------------------------------- refusals

fn refusal(cfg: &refocus_hdl::Result<()>) -> String {
    match cfg {
        Err(e @ refocus_hdl::Error::DoesNotFit(_)) => e.to_string(),
        other => panic!("expected DoesNotFit, got {other:?}"),
    }
}

/// The paper's Atlys top at 720p60 with these switch shifts and anchor.
fn paper_top(shifts: &[i64], anchor: Anchor) -> BoardConfig {
    let core = CoreConfig {
        shifts: shifts.to_vec(),
        anchor,
        ..CoreConfig::paper()
    };
    BoardConfig::new(&ATLYS, video_format("720p60").unwrap(), core).unwrap()
}

/// Shifts past the vertical blank are taken at either mode: every shift whose
/// banks fit block RAM (720p RGB, `first`: up to +11, whose vertical lead of 55
/// lines is almost twice the 30 blank lines; `centre`: −16 … +17, leads 45, 43).
#[test]
fn atlys_takes_shifts_past_the_vertical_blank() {
    for (anchor, lists) in [
        (
            Anchor::First,
            vec![vec![0, 2, 4, 7], vec![0, 4, 8], vec![11]],
        ),
        (Anchor::Centre, vec![vec![0, 4, 17], vec![-16, 0], vec![17]]),
    ] {
        for shifts in lists {
            let cfg = paper_top(&shifts, anchor);
            cfg.validate().unwrap();
            let (_, _, t) = refocus_hdl::hdl::core::plan(&cfg.core).unwrap();
            assert!(
                t.dv > 30 && t.min_frame_idle_lines == 0,
                "{anchor} {shifts:?}: {t:?}"
            );
        }
    }
    let core = CoreConfig {
        shifts: vec![0, 4, 8],
        ..CoreConfig::paper()
    };
    BoardConfig::new(&ATLYS, video_format("1080p30").unwrap(), core)
        .unwrap()
        .validate()
        .unwrap();
}

/// Past +11 (`first`) or +17 / −16 (`centre`) the 720p RGB top's banks no
/// longer fit: the refusal names the top, block RAM with its numbers, the
/// largest fitting shift of that sign and the parameter.
#[test]
fn atlys_refuses_positive_shift_past_block_ram_with_numbers() {
    for (anchor, shifts, largest) in [
        (Anchor::First, [0, 4, 12], 11),
        (Anchor::Centre, [0, 4, 18], 17),
        (Anchor::Centre, [0, 4, -17], -16),
    ] {
        let msg = refusal(&paper_top(&shifts, anchor).validate());
        for part in [
            "refocus_atlys (720p60)'s multi-shift core".to_string(),
            "RAMB16".into(),
            "the XC6SLX45 has 116".into(),
            format!("largest shift of this sign that fits is {largest}"),
            "--board-shifts".into(),
        ] {
            assert!(msg.contains(&part), "{anchor}: '{part}' missing: {msg}");
        }
    }
}

#[test]
fn bram_refusals_say_core_or_board_top() {
    let msg = refusal(&BoardConfig::paper(&[0, -40]).unwrap().validate());
    for part in [
        "refocus_atlys (720p60)'s multi-shift core",
        "RAMB16",
        "the XC6SLX45 has 116",
        "--board-shifts",
    ] {
        assert!(msg.contains(part), "'{part}' missing: {msg}");
    }
    let core = CoreConfig {
        shifts: vec![-40],
        ..CoreConfig::paper()
    };
    let msg = refusal(&refocus_hdl::hdl::core::plan(&core).map(|_| ()));
    for part in ["the core refocus_core does not fit", "RAMB16", "--shifts"] {
        assert!(msg.contains(part), "'{part}' missing: {msg}");
    }
    assert!(!msg.contains("board"), "{msg}");
}

#[test]
fn window_refusal_names_top_active_area_and_parameters() {
    let core = CoreConfig {
        lenses: (320, 180),
        ..CoreConfig::paper()
    };
    let e = BoardConfig::new(&ATLYS, video_format("720p60").unwrap(), core)
        .unwrap()
        .validate();
    let msg = refusal(&e);
    for part in [
        "refocus_atlys (720p60)",
        "1920 x 1080 input",
        "1280 x 720 active area",
        "--lenses",
        "--video",
    ] {
        assert!(msg.contains(part), "'{part}' missing: {msg}");
    }
    let e = video_format("4k").unwrap_err().to_string();
    assert!(
        e.contains("--video 4k") && e.contains("720p60, 1080p30, tiny"),
        "{e}"
    );
}

// ---------------------------------------------------------------- top level, UCF, ISE, Yosys

use refocus_hdl::gen::ucf;
use refocus_hdl::hdl::video::tmds::{tmds_header, TmdsEncoder};
use refocus_hdl::hdl::video::video_timing::VideoTiming;

const REGEN: &str = "cargo test --release --test atlys (tests/atlys.rs, atlys_project)";

/// Port names of a module in exported Verilog.
fn module_ports(verilog: &str, module: &str) -> Vec<String> {
    let start = verilog.find(&format!("module {module}(")).expect("module");
    let rest = &verilog[start + module.len() + 8..];
    let end = rest.find(')').unwrap();
    rest[..end]
        .split(',')
        .map(|s| s.trim().to_string())
        .collect()
}

/// The ports of the top, as fixed by the pin table (other engineers' testbenches
/// instantiate it by these names).
const TOP_PORTS: [&str; 14] = [
    "clk100",
    "reset_n",
    "sw",
    "led_locked",
    "led_sync_error",
    "led_shift",
    "hdmi_clk_p",
    "hdmi_clk_n",
    "hdmi_d0_p",
    "hdmi_d0_n",
    "hdmi_d1_p",
    "hdmi_d1_n",
    "hdmi_d2_p",
    "hdmi_d2_n",
];

fn write_project(cfg: &BoardConfig, name: &str) -> (PathBuf, Vec<PathBuf>) {
    let dir = work_dir(name);
    let mut out = vec![];
    for f in atlys::project_files(cfg, REGEN).unwrap() {
        let p = dir.join(&f.path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, f.text).unwrap();
        out.push(p);
    }
    (dir, out)
}

/// The UCF names only ports of the top; every port bit has its LOC and
/// IOSTANDARD from the board's pin table; the board's CONFIG and TIG lines.
fn check_ucf(ucf_text: &str, v: &str) {
    let ports = module_ports(v, TOP);
    assert_eq!(ports, TOP_PORTS, "top-level ports");
    for n in ucf::ucf_nets(ucf_text) {
        assert!(
            ports.contains(&n),
            "UCF net {n} is not a port of refocus_atlys ({ports:?})"
        );
    }
    for p in ATLYS.pins {
        let net = if ATLYS.port_pins(p.port).len() > 1 {
            format!("{}<{}>", p.port, p.bit)
        } else {
            p.port.to_string()
        };
        assert!(
            ucf_text.contains(&format!("NET \"{net}\" LOC={};", p.loc)),
            "{net} LOC {}",
            p.loc
        );
        assert!(
            ucf_text.contains(&format!("NET \"{net}\" IOSTANDARD={};", p.iostandard)),
            "{net} {}",
            p.iostandard
        );
    }
    for net in ["reset_n", "sw<0>", "sw<1>", "sw<2>", "sw<3>"] {
        assert!(
            ucf_text.contains(&format!("NET \"{net}\" TIG;")),
            "{net} TIG"
        );
    }
    assert!(ucf_text.contains("CONFIG VCCAUX = \"3.3\";"));
    assert!(ucf_text.contains("TIMESPEC TS_clk100 = PERIOD clk100 10 ns HIGH 50%;"));
}

#[test]
fn atlys_project_files_are_consistent() {
    let cfg = BoardConfig::paper(&[0, 2, 4, 6]).unwrap();
    let (dir, files) = write_project(&cfg, "atlys_project");
    // deterministic: a second generation gives the same bytes
    let (dir2, _) = write_project(&cfg, "atlys_project2");
    for f in &files {
        let rel = f.strip_prefix(&dir).unwrap();
        let a = std::fs::read(f).unwrap();
        assert_eq!(
            a,
            std::fs::read(dir2.join(rel)).unwrap(),
            "{rel:?} not deterministic"
        );
        let text = String::from_utf8(a).unwrap();
        assert!(
            text.contains(&format!("Regenerate with: {REGEN}")),
            "{rel:?} header"
        );
    }
    let v = std::fs::read_to_string(dir.join("hdl_out/refocus_atlys.v")).unwrap();
    let ucf_text = std::fs::read_to_string(dir.join(atlys::UCF_PATH)).unwrap();
    check_ucf(&ucf_text, &v);
    // the Tcl script runs under tclsh with stubbed ISE commands; every file exists
    if !have("tclsh") {
        return;
    }
    let stub = r#"
set ::xfiles {}
set ::steps {}
proc project {args} { if {[lindex $args 0] eq "set"} { if {[llength $args] < 3} { error "project set needs a value: $args" } } }
proc xfile {cmd f} { if {$cmd ne "add"} { error "xfile $cmd" }; if {![file exists $f]} { error "missing file $f" }; lappend ::xfiles $f }
proc process {cmd step args} {
    if {$cmd eq "run"} { lappend ::steps $step; return }
    if {$cmd eq "get"} { return "up_to_date" }
    error "process $cmd"
}
source build.tcl
puts "TCL-OK files=[join $::xfiles ,] steps=[join $::steps ,]"
"#;
    let ise = dir.join("hdl_out/ise");
    std::fs::write(ise.join("stub.tcl"), stub).unwrap();
    let out = run(Command::new("tclsh").arg("stub.tcl").current_dir(&ise));
    assert!(
        out.contains("TCL-OK files=../refocus_atlys.v,../../constraints/atlys.ucf"),
        "{out}"
    );
    assert!(
        out.contains("steps=Synthesize - XST,Implement Design,Generate Programming File"),
        "{out}"
    );
    let mk = std::fs::read_to_string(ise.join("Makefile")).unwrap();
    assert!(mk.contains("\t$(XTCLSH) build.tcl"));
    assert!(mk.contains("xc6slx45"), "{mk}");
}

#[test]
fn atlys_top_follows_the_core_options_and_mode() {
    // the configurations the issue tried: the top must be what was asked for
    let cfg = m4_mono_config();
    let v = atlys::top_verilog(&cfg).unwrap();
    let head: String = v.lines().take(6).collect::<Vec<_>>().join("\n");
    for part in [
        "m = 4, 240 x 150 lenses, 1 channel(s), exact; shifts [-4, 1, 3]",
        "960 x 600 input at (160, 60) in 720p60 (1650 x 750)",
        "--m 4 --lenses 240,150 --channels 1",
        "--model exact --anchor centre --board atlys --board-shifts=-4,1,3 --video 720p60",
    ] {
        assert!(head.contains(part), "'{part}' missing:\n{head}");
    }
    assert_eq!(module_ports(&v, TOP), TOP_PORTS);
    // a mono core has an 8-bit bus inside the top
    assert!(v.contains("reg  [7:0] core__in_data;"), "mono core bus");
    let cfg = config_1080p30();
    let v = atlys::top_verilog(&cfg).unwrap();
    assert!(v.contains("1920 x 1080 input at (0, 0) in 1080p30 (2200 x 1125)"));
    assert_eq!(module_ports(&v, TOP), TOP_PORTS);
    // the tiny mode too (for simulations with primitive models)
    let v = atlys::top_verilog(&BoardConfig::tiny().unwrap()).unwrap();
    assert!(v.contains("in tiny (24 x 12)"), "{}", &v[..400]);
    // the UCF of any configuration names only the top's ports
    let (dir, _) = write_project(&config_1080p30(), "atlys_project_1080p30");
    let ucf_text = std::fs::read_to_string(dir.join(atlys::UCF_PATH)).unwrap();
    let v = std::fs::read_to_string(dir.join("hdl_out/refocus_atlys.v")).unwrap();
    check_ucf(&ucf_text, &v);
}

/// Runs `synth_xilinx -family xc6s -flatten` and returns (LUTs, FFs, RAMB16, DSP48A1, stat text).
fn yosys_xc6s(dir: &Path, verilog: &Path, top: &str) -> (usize, usize, usize, usize, String) {
    let log = run(Command::new("yosys").arg("-q").arg("-p").arg(format!(
        "read_verilog {}; synth_xilinx -family xc6s -flatten -top {top}; tee -o {}/stat.txt stat",
        verilog.display(),
        dir.display()
    )));
    let stat = std::fs::read_to_string(dir.join("stat.txt")).unwrap_or(log);
    let count = |prefix: &str| -> usize {
        stat.lines()
            .filter_map(|l| {
                let mut w = l.split_whitespace();
                let name = w.next()?;
                let n = w.next()?.parse::<usize>().ok()?;
                (name.starts_with(prefix)).then_some(n)
            })
            .sum()
    };
    let luts = count("LUT");
    let ffs = count("FD");
    let bram = count("RAMB16") + count("RAMB8") / 2;
    let dsp = count("DSP48");
    (luts, ffs, bram, dsp, stat)
}

fn assert_fits(who: &str, r: (usize, usize, usize, usize, String)) {
    eprintln!(
        "{who}: {} LUT, {} FF, {} RAMB16, {} DSP48A1 (XC6SLX45: 27288, 54576, 116, 58)",
        r.0, r.1, r.2, r.3
    );
    assert!(r.0 > 0, "{who}: no LUTs?\n{}", r.4);
    assert!(
        r.0 <= 27_288 && r.1 <= 54_576 && r.2 <= 116 && r.3 <= 58,
        "{who} does not fit:\n{}",
        r.4
    );
}

#[test]
fn yosys_xc6s_resources_fit() {
    if !have("yosys") {
        return;
    }
    let dir = work_dir("yosys_xc6s");
    let mut enc = TmdsEncoder::default();
    enc.connect_all();
    let f = dir.join("tmds_encoder.v");
    std::fs::write(&f, export(&enc, "tmds_encoder", &tmds_header())).unwrap();
    assert_fits("tmds_encoder", yosys_xc6s(&dir, &f, "tmds_encoder"));
    let mut vt = VideoTiming::new(&VideoMode::CEA_720P60, 0).unwrap();
    vt.connect_all();
    let f = dir.join("video_timing.v");
    std::fs::write(&f, export(&vt, "video_timing", "// video timing")).unwrap();
    assert_fits("video_timing", yosys_xc6s(&dir, &f, "video_timing"));
    let v = atlys::top_verilog(&BoardConfig::paper(&[0, 2, 4, 6]).unwrap()).unwrap();
    let f = dir.join("refocus_atlys.v");
    std::fs::write(&f, v).unwrap();
    let r = yosys_xc6s(&dir, &f, "refocus_atlys");
    for prim in [
        "OSERDES2",
        "BUFPLL",
        "PLL_BASE",
        "DCM_CLKGEN",
        "OBUFDS",
        "BUFG",
    ] {
        assert!(
            r.4.contains(prim),
            "{prim} missing from the synthesised top:\n{}",
            r.4
        );
    }
    assert_fits("refocus_atlys", r);
}

/// The 1080p30 top (m = 6, 1920 × 1080, RGB, a' in {0, 2, 4, 6}) fits the
/// XC6SLX45 in Yosys, no latches or undriven nets, every primitive kept; its
/// block RAM is what the core's estimate said.
#[test]
fn yosys_xc6s_1080p30_top_fits() {
    if !refocus_hdl::sim::tools::require("yosys").unwrap() {
        return;
    }
    let cfg = config_1080p30();
    let v = atlys::top_verilog(&cfg).unwrap();
    let dir = work_dir("yosys_1080p30");
    let r = refocus_hdl::sim::yosys::synth_xc6s(&v, TOP, &dir, &[]).unwrap();
    let cap = refocus_hdl::device::XC6SLX45.capacity;
    eprintln!("refocus_atlys 1080p30: {}", r.summary(&cap));
    assert!(r.does_not_fit(&cap).is_none(), "{}", r.summary(&cap));
    assert_eq!((r.latches, r.undriven), (0, 0));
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
    let (_, vp, _) = refocus_hdl::hdl::core::plan(&cfg.core).unwrap();
    let est = refocus_hdl::hdl::core::bram_estimate(&vp, &cfg.core);
    assert!(
        r.ramb16_equiv() <= est + 0.01,
        "{} RAMB16 mapped, {est} estimated",
        r.ramb16_equiv()
    );
}
