//! The Atlys top with the focal stack beyond its pixel domain
//! (tests/atlys_stack.rs): Yosys of the whole 720p stack top, the CLI
//! (`generate --board atlys --stack`) and its refusals, and HDMI input → stack
//! → HDMI out in rust-hdl.

mod common;

use common::hdmi::*;
use common::test_frame;
use refocus_hdl::boards::atlys::TOP;
use refocus_hdl::boards::BoardConfig;
use refocus_hdl::gen::atlys;
use refocus_hdl::hdl::video::hdmi_pipe::HdmiPipe;
use refocus_hdl::hdl::video::pipe_core::expected_board_view;
use refocus_hdl::reference::dvi_rx::capture;
use refocus_hdl::reference::tmds::{self as swtmds, Decoded};
use refocus_hdl::reference::Frame;
use rust_hdl::prelude::*;
use std::path::Path;
use std::process::Command;

/// The tiny board (24 × 12 raster, m = 2, 6 × 3 lenses, RGB, lut F = 4) with a
/// stack (as in tests/atlys_stack.rs).
fn tiny_stack(shifts: &[i64], radius: usize) -> BoardConfig {
    let mut cfg = BoardConfig::tiny().unwrap().with_stack(shifts, radius);
    // The stack core is anchor `first` only (as `generate` below asks for it).
    cfg.core.anchor = refocus_hdl::reference::Anchor::First;
    cfg.validate().unwrap();
    cfg
}

const SHIFTS: [i64; 3] = [-1, 1, 2];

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

/// `generate` with `args`; the stack core is anchor `first` only (it refuses
/// `centre`, tests/stack_hw.rs), so every stack here asks for it.
fn generate(args: &[&str], out: &Path) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_refocus-hdl"))
        .arg("generate")
        .args(args)
        .args(["--anchor", "first"])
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

/// `--interp linear`: the mono 720p stack top (a' ∈ {0, 2}) is written, its
/// headers carry `--interp linear`, and its stack core is the linear one.
#[test]
fn cli_generate_board_linear_stack() {
    let out = work_dir("cli_stack_linear");
    let args = [
        "--stack=0,2",
        "--interp",
        "linear",
        "--channels",
        "1",
        "--board",
        "atlys",
    ];
    let (code, err) = generate(&args, &out);
    assert_eq!(code, Some(0), "{err}");
    for f in ["hdl_out/refocus_atlys.v", "hdl_out/refocus_stack.v"] {
        let t = std::fs::read_to_string(out.join(f)).unwrap();
        let head: String = t.lines().take(8).collect::<Vec<_>>().join("\n");
        assert!(
            head.contains("--interp linear --anchor first --stack=0,2"),
            "{f}: {head}"
        );
    }
    // linear slices: HLin's product delay line, no shared nearest ROM line
    let v = std::fs::read_to_string(out.join("hdl_out/refocus_atlys.v")).unwrap();
    assert!(v.contains("Linear horizontal stage"), "no linear slice");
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
            // RGB linear slices at 720p: the banks do not fit (mono does, below).
            &["--stack=0,2", "--interp", "linear"],
            &[
                "refocus_atlys (720p60, --stack)",
                "142.0 RAMB16",
                "116",
                "--channels",
            ],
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

const DELAYS: [usize; 3] = [3, 17, 26];

fn input_raw(cfg: &BoardConfig, frame: &Frame, cycles: usize) -> Vec<[u16; 3]> {
    let mode = cfg.video.mode;
    let mut enc = [swtmds::TmdsEncoder::new(); 3];
    let sym: Vec<[u16; 3]> = (0..cycles)
        .map(|n| {
            let (x, y) = mode.advance(n as u64);
            cfg.expected_symbols(frame, &mut enc, x, y)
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
    let mut uut = HdmiPipe::<24>::new(&cfg.pipe().unwrap()).unwrap();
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
