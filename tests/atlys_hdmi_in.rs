//! The HDMI-input top's pixel domain (`hdl::video::hdmi_pipe`): a light field sent as
//! TMDS by the software DVI encoder (`reference::video_pipe::expected_symbols`,
//! the frame centred in the raster), captured at a bit phase with lane skew
//! (`reference::dvi_rx::capture`), received, refocused and sent; the output
//! decoded by the software decoder equals the reference refocus of the input
//! frame, centred, black around. Lock loss, re-lock and a wrong input mode, in
//! rust-hdl (tiny mode) and one 720p frame as exported Verilog in Verilator.

mod common;

use common::hdmi::*;
use common::test_frame;
use refocus_hdl::boards::BoardConfig;
use refocus_hdl::hdl::video::hdmi_pipe::HdmiPipe;
use refocus_hdl::reference::dvi_rx::capture;
use refocus_hdl::reference::tmds::{decode, Decoded, TmdsEncoder};
use refocus_hdl::reference::Frame;
use rust_hdl::prelude::*;

/// Lane delays in bits: every lane at another phase, up to 2 pixels of skew.
const DELAYS: [usize; 3] = [3, 17, 26];

/// The symbols of `cycles` pixel clocks of `mode_cfg`'s raster carrying `frame`
/// centred (its window), zeros (a dead link) in `cut`.
fn input_symbols(
    mode_cfg: &BoardConfig,
    frame: &Frame,
    cycles: usize,
    cut: Option<(usize, usize)>,
) -> Vec<[u16; 3]> {
    let mode = mode_cfg.video.mode;
    let mut enc = [TmdsEncoder::new(); 3];
    (0..cycles)
        .map(|n| {
            let (x, y) = mode.advance(n as u64);
            let s = mode_cfg.expected_symbols(frame, &mut enc, x, y);
            match cut {
                Some((a, b)) if n >= a && n < b => [0; 3],
                _ => s,
            }
        })
        .collect()
}

/// What the front end delivers: each lane delayed by its bits, in 10-bit words.
fn raw_words(sym: &[[u16; 3]]) -> Vec<[u16; 3]> {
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

/// Runs the pipe in rust-hdl on `raw`; returns the TMDS words and `live` per cycle.
fn run_rusthdl(cfg: &BoardConfig, raw: Vec<[u16; 3]>) -> (Vec<[u16; 3]>, Vec<bool>, bool) {
    let mut uut = HdmiPipe::<24>::new(&cfg.pipe().unwrap()).unwrap();
    uut.connect_all();
    let n = raw.len();
    let mut sim = Simulation::new();
    sim.add_clock(5, |x: &mut Box<HdmiPipe<24>>| x.clock.next = !x.clock.val());
    let rec = std::sync::Arc::new(std::sync::Mutex::new((vec![], vec![], false)));
    let rec2 = rec.clone();
    sim.add_testbench(move |mut sim: Sim<HdmiPipe<24>>| {
        let mut x = sim.init()?;
        x.sw.next = 0.into();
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
            r.1.push(x.live.val());
            r.2 |= x.sync_error.val();
        }
        sim.done(x)
    });
    sim.run(Box::new(uut), 10 * (n as u64 + 10)).unwrap();
    let r = rec.lock().unwrap();
    (r.0.clone(), r.1.clone(), r.2)
}

/// One output pixel clock against the display raster.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Px {
    /// Blanking with the raster's control tokens.
    Ctrl,
    /// Active, the expected pixel (refocused inside the window, black outside).
    Exp,
    /// Active, black where a non-black pixel was expected.
    Black,
    /// Anything else.
    Wrong,
}

/// Classifies `words[n]` as display position `n - s` (mod the frame).
fn classify(cfg: &BoardConfig, out: &Frame, words: &[[u16; 3]], s: usize, n: usize) -> Px {
    let mode = cfg.video.mode;
    let (x, y) = mode.advance((n + mode.frame_cycles() as usize - s) as u64);
    let p = mode.at(x, y);
    let d = words[n].map(decode);
    if !p.de {
        let c0 = ((p.vsync as u8) << 1) | p.hsync as u8;
        return if d
            == [
                Decoded::Control(c0),
                Decoded::Control(0),
                Decoded::Control(0),
            ] {
            Px::Ctrl
        } else {
            Px::Wrong
        };
    }
    let (x0, y0) = cfg.window();
    let (fx, fy) = (x as i64 - x0 as i64, y as i64 - y0 as i64);
    let inside = fx >= 0 && fy >= 0 && (fx as usize) < out.width && (fy as usize) < out.height;
    let want: [u8; 3] = if inside {
        [0, 1, 2].map(|c| out.get(fx as usize, fy as usize, c))
    } else {
        [0; 3]
    };
    let got: Option<[u8; 3]> = match (d[2], d[1], d[0]) {
        (Decoded::Data(r), Decoded::Data(g), Decoded::Data(b)) => Some([r, g, b]),
        _ => None,
    };
    match got {
        Some(g) if g == want => Px::Exp,
        Some([0, 0, 0]) => Px::Black,
        _ => Px::Wrong,
    }
}

/// The display alignment `s` (output cycle `n` shows display position
/// `n - s`): the output's raster structure (tokens where the raster blanks) over
/// the frame from `from`. The first token-to-data edge is the start of some
/// active line; of those candidates at most one fits.
fn alignment(cfg: &BoardConfig, out: &Frame, words: &[[u16; 3]], from: usize) -> Option<usize> {
    let mode = cfg.video.mode;
    let fc = mode.frame_cycles() as usize;
    let is_data = |n: usize| matches!(decode(words[n][0]), Decoded::Data(_));
    let n0 = (from + 1..from + fc).find(|&n| is_data(n) && !is_data(n - 1))?;
    let fits: Vec<usize> = (0..mode.v_active as usize)
        .map(|y| (n0 + fc - y * mode.h_total() as usize) % fc)
        .filter(|&s| {
            (from..from + fc).all(|n| {
                let c = classify(cfg, out, words, s, n);
                let (x, y) = mode.advance(((n + fc - s) % fc) as u64);
                (c == Px::Ctrl) != mode.at(x, y).de
            })
        })
        .collect();
    assert!(fits.len() <= 1, "ambiguous alignment {fits:?}");
    fits.first().copied()
}

/// The tiny top with a random light field (not the test source's picture).
fn tiny() -> (BoardConfig, Frame, Frame) {
    let cfg = BoardConfig::tiny().unwrap();
    let c = &cfg.core;
    let input = test_frame(c.width(), c.height(), 3, 0, 10);
    let out = refocus_hdl::reference::refocus_interp(&input, c.m, c.shifts[0], c.model, c.interp)
        .unwrap();
    (cfg, input, out)
}

/// Frames (from the start of the input) by which the display must show the
/// refocused input after lock or re-lock: lanes lock and deskew, the mode is
/// checked from one vertical sync to the next (up to 2), live from the next
/// frame start, whose display frame shows it.
const LOCK_FRAMES: usize = 4;

#[test]
fn hdmi_pipe_rusthdl_tiny_refocuses_the_received_frame() {
    let (cfg, input, out) = tiny();
    let fc = cfg.video.mode.frame_cycles() as usize;
    let frames = LOCK_FRAMES + 3;
    let raw = raw_words(&input_symbols(&cfg, &input, frames * fc, None));
    let (words, live, err) = run_rusthdl(&cfg, raw);
    assert!(!err, "sync_error");
    let from = LOCK_FRAMES * fc;
    let s = alignment(&cfg, &out, &words, from).expect("the output carries the raster");
    for n in from..words.len() {
        let c = classify(&cfg, &out, &words, s, n);
        assert!(
            c == Px::Ctrl || c == Px::Exp,
            "cycle {n}: {c:?} (display alignment {s})"
        );
    }
    assert!(
        live[from..].iter().all(|&l| l),
        "live held on a clean input"
    );
    // the display runs `lead + tmds delay` cycles behind the decoder: fixed, so
    // the same every frame (checked above) and stated here against the input
    let uut = HdmiPipe::<24>::new(&cfg.pipe().unwrap()).unwrap();
    eprintln!("lead {} cycles, alignment {s}", uut.lead());
}

#[test]
fn hdmi_pipe_rusthdl_tiny_cut_falls_back_to_black_and_relocks() {
    let (cfg, input, out) = tiny();
    let mode = cfg.video.mode;
    let fc = mode.frame_cycles() as usize;
    // cut in the middle of frame 7's window (line 2), for two frames
    let c0 = 7 * fc + 2 * mode.h_total() as usize + 5;
    let c1 = c0 + 2 * fc;
    let frames = 9 + 2 + LOCK_FRAMES;
    let raw = raw_words(&input_symbols(&cfg, &input, frames * fc, Some((c0, c1))));
    let (words, live, err) = run_rusthdl(&cfg, raw);
    assert!(!err, "sync_error");
    let from = LOCK_FRAMES * fc;
    let s = alignment(&cfg, &out, &words, from).expect("raster before the cut");
    // the raster (tokens) never breaks: the sink runs on through the cut
    let bound = mode.h_total() as usize + 4 + DELAYS[2] / 10;
    let (mut wrong, mut black_after) = (0, 0);
    for n in from..words.len() {
        let c = classify(&cfg, &out, &words, s, n);
        let (x, y) = mode.advance(((n + fc - s) % fc) as u64);
        assert_eq!(c == Px::Ctrl, !mode.at(x, y).de, "cycle {n}: raster broken");
        if n < c0 {
            assert!(
                c == Px::Exp || c == Px::Ctrl,
                "cycle {n} before the cut: {c:?}"
            );
        } else if n < c0 + bound {
            // what the dead link decodes to may show until it is detected
            wrong += (c == Px::Wrong) as usize;
        } else if n < c1 {
            assert!(
                c != Px::Wrong,
                "cycle {n}: garbage after the cut was detected"
            );
            black_after += (c == Px::Black) as usize;
        } else if n >= c1 + LOCK_FRAMES * fc {
            assert!(
                c == Px::Exp || c == Px::Ctrl,
                "cycle {n}: not re-locked: {c:?}"
            );
        } else {
            assert!(c != Px::Wrong, "cycle {n}: garbage while re-locking");
        }
    }
    assert!(black_after > 0, "the window went black during the cut");
    assert!(
        !live[c0 + bound..c1].iter().any(|&l| l),
        "live during the cut"
    );
    assert!(
        live[c1 + LOCK_FRAMES * fc..].iter().all(|&l| l),
        "live again"
    );
    eprintln!("{wrong} pixel clocks of the dead link shown before detection (bound {bound})");
}

#[test]
fn hdmi_pipe_rusthdl_tiny_other_mode_is_black_and_not_live() {
    let (cfg, input, out) = tiny();
    // one more front-porch pixel: 25 x 12
    let mut other = cfg.clone();
    other.video.mode.h_front += 1;
    let fc = other.video.mode.frame_cycles() as usize;
    let raw = raw_words(&input_symbols(&other, &input, 10 * fc, None));
    let (words, live, _) = run_rusthdl(&cfg, raw);
    assert!(!live.iter().any(|&l| l), "live on another mode");
    let from = 3 * fc;
    let s = alignment(&cfg, &out, &words, from).expect("the sink's own raster runs");
    for (n, w) in words.iter().enumerate().skip(from) {
        let d = w.map(decode);
        let dfc = cfg.video.mode.frame_cycles() as usize;
        let (x, y) = cfg.video.mode.advance(((n + dfc - s) % dfc) as u64);
        if cfg.video.mode.at(x, y).de {
            assert_eq!(d, [Decoded::Data(0); 3], "cycle {n}: not black");
        }
    }
}

/// The paper's 720p top, exported: a 1140 x 720 random light field sent from
/// 20 lines before a vertical sync, two frames and 90 lines (lock, the mode
/// checked over one frame, the first live frame); the last whole display frame decoded
/// equals the reference refocus at a' = 4 (switches at 2), black around.
#[test]
fn hdmi_pipe_verilog_verilator_full_720p_frame() {
    if !have("verilator") {
        return;
    }
    let cfg = BoardConfig::paper(&[0, 2, 4, 6]).unwrap();
    let sw = 2;
    let c = &cfg.core;
    let input = test_frame(c.width(), c.height(), 3, 0, 720);
    let out = refocus_hdl::reference::refocus_interp(&input, c.m, c.shifts[sw], c.model, c.interp)
        .unwrap();
    let mode = cfg.video.mode;
    let fc = mode.frame_cycles() as usize;
    let line = mode.h_total() as usize;
    // start 20 lines before the vertical blank: lock, a vertical sync (25 lines
    // on), the next one a frame later (the mode checked), the frame start 25
    // lines later (live), the sink re-aligned `lead` later (30 lines here), then
    // the first live display frame, kept whole
    let start = (mode.v_active as usize - 20) * line;
    let mut sym = input_symbols(&cfg, &input, start + 2 * fc + 90 * line, None);
    sym.drain(..start);
    let raw = raw_words(&sym);
    let words = run_verilator_pipe(&cfg, &raw, sw, fc + 64, "hdmi_pipe_720p");
    let s = alignment(&cfg, &out, &words, 0).expect("the output carries the raster");
    let mut inside = 0;
    for n in 0..fc {
        let k = classify(&cfg, &out, &words, s, n);
        assert!(k == Px::Ctrl || k == Px::Exp, "cycle {n}: {k:?}");
        let (x, y) = mode.advance(((n + fc - s) % fc) as u64);
        let (x0, y0) = cfg.window();
        inside += (x as usize >= x0
            && (x as usize) < x0 + out.width
            && (y as usize) >= y0
            && (y as usize) < y0 + out.height) as usize;
    }
    assert_eq!(inside, out.width * out.height, "one whole window checked");
}

/// Positive syncs (as 720p and 1080p have) on the tiny raster.
#[test]
fn hdmi_pipe_rusthdl_tiny_positive_syncs() {
    let (mut cfg, input, out) = tiny();
    cfg.video.mode.hsync_pos = true;
    cfg.video.mode.vsync_pos = true;
    let fc = cfg.video.mode.frame_cycles() as usize;
    let raw = raw_words(&input_symbols(&cfg, &input, (LOCK_FRAMES + 2) * fc, None));
    let (words, live, err) = run_rusthdl(&cfg, raw);
    assert!(!err, "sync_error");
    let from = LOCK_FRAMES * fc;
    let s = alignment(&cfg, &out, &words, from).expect("the output carries the raster");
    for n in from..words.len() {
        let c = classify(&cfg, &out, &words, s, n);
        assert!(c == Px::Ctrl || c == Px::Exp, "cycle {n}: {c:?}");
    }
    assert!(live[from..].iter().all(|&l| l), "live");
}

/// Runs the exported pipe for `cfg` in Verilator on `raw` with the switches at
/// `sw`; returns the TMDS words of the last `keep` cycles.
fn run_verilator_pipe(
    cfg: &BoardConfig,
    raw: &[[u16; 3]],
    sw: usize,
    keep: usize,
    name: &str,
) -> Vec<[u16; 3]> {
    let dir = work_dir(name);
    let mut uut = HdmiPipe::<24>::new(&cfg.pipe().unwrap()).unwrap();
    uut.connect_all();
    let dut = dir.join("hdmi_pipe.v");
    std::fs::write(
        &dut,
        export(&uut, "hdmi_pipe", "// HDMI-input pixel domain"),
    )
    .unwrap();
    let inp = dir.join("raw.hex");
    let mut text = String::with_capacity(raw.len() * 12);
    for w in raw {
        text.push_str(&format!("{:03x} {:03x} {:03x}\n", w[0], w[1], w[2]));
    }
    std::fs::write(&inp, text).unwrap();
    let outp = dir.join("tmds.hex");
    let tb = format!(
        r#"`timescale 1ns/1ps
`default_nettype none
module tb;
  reg clock = 1'b0;
  reg reset = 1'b1;
  reg [9:0] r0 = 10'd0, r1 = 10'd0, r2 = 10'd0, t0, t1, t2;
  wire [9:0] tmds0, tmds1, tmds2;
  wire live, sync_error;
  wire [3:0] shift_index;
  hdmi_pipe dut(.clock(clock), .reset(reset), .rx_ok(1'b1), .raw0(r0), .raw1(r1), .raw2(r2),
                .sw(4'd{sw}), .tmds0(tmds0), .tmds1(tmds1), .tmds2(tmds2), .live(live),
                .sync_error(sync_error), .shift_index(shift_index));
  integer i, f, g, k, lives;
  initial begin
    f = $fopen("{inp}", "r");
    g = $fopen("{outp}", "w");
    lives = 0;
    #5 clock = 1'b1; #5 clock = 1'b0;
    reset = 1'b0;
    for (i = 0; i < {n}; i = i + 1) begin
      // through temporaries: Verilator does not see $fscanf's writes as events
      k = $fscanf(f, "%h %h %h\n", t0, t1, t2);
      r0 = t0; r1 = t1; r2 = t2;
      #5 clock = 1'b1; #5 clock = 1'b0;
      if (live) lives = lives + 1;
      if (i >= {keep}) $fwrite(g, "%h %h %h\n", tmds0, tmds1, tmds2);
    end
    $fclose(g);
    if (sync_error) $display("FAIL sync_error");
    else if (lives == 0) $display("FAIL never live");
    else $display("PASS hdmi_pipe %0d cycles, live %0d", i, lives);
    $finish;
  end
endmodule
"#,
        inp = inp.display(),
        outp = outp.display(),
        n = raw.len(),
        keep = raw.len() - keep,
    );
    let tbp = dir.join("tb_hdmi_pipe.v");
    std::fs::write(&tbp, tb).unwrap();
    run_verilator_skip(
        &dir,
        &[&tbp, &dut],
        "tb",
        "PASS hdmi_pipe",
        &["tb.dut.core"],
    );
    let words: Vec<[u16; 3]> = std::fs::read_to_string(&outp)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<u16> = l
                .split(' ')
                .map(|w| u16::from_str_radix(w, 16).unwrap())
                .collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    words
}

/// The tiny pipe as exported Verilog in Verilator: the same picture as rust-hdl.
#[test]
fn hdmi_pipe_verilog_verilator_tiny_matches() {
    if !have("verilator") {
        return;
    }
    let (cfg, input, out) = tiny();
    let fc = cfg.video.mode.frame_cycles() as usize;
    let raw = raw_words(&input_symbols(&cfg, &input, (LOCK_FRAMES + 2) * fc, None));
    let words = run_verilator_pipe(&cfg, &raw, 0, 2 * fc, "hdmi_pipe_tiny");
    let s = alignment(&cfg, &out, &words, 0).expect("the output carries the raster");
    for n in 0..words.len() {
        let c = classify(&cfg, &out, &words, s, n);
        assert!(c == Px::Ctrl || c == Px::Exp, "cycle {n}: {c:?}");
    }
}

/// The HDMI-input top for `cfg` (the pattern top's options with `--input hdmi`).
fn hdmi_top(cfg: BoardConfig) -> BoardConfig {
    cfg.with_hdmi_input()
}

/// Yosys `synth_xilinx -family xc6s` of the whole 720p input top (receiver
/// front end and decoder, core, transmitter, EDID): fits the XC6SLX45, at most
/// its 4 PLLs, every primitive kept, no latches; the UCF names only its ports.
#[test]
fn yosys_xc6s_hdmi_input_top_fits() {
    if !refocus_hdl::sim::tools::require("yosys").unwrap() {
        return;
    }
    let cfg = hdmi_top(BoardConfig::paper(&[0, 2, 4, 6]).unwrap());
    let dir = work_dir("yosys_hdmi_in");
    let files =
        refocus_hdl::gen::atlys::project_files(&cfg, "refocus-hdl generate --input hdmi").unwrap();
    let v = &files[0].text;
    let ucf = &files[1].text;
    let f = dir.join("refocus_atlys.v");
    std::fs::write(&f, v).unwrap();
    let log = run(std::process::Command::new("yosys").arg("-p").arg(format!(
        "read_verilog {}; synth_xilinx -family xc6s -flatten -top refocus_atlys; tee -o {}/stat.txt stat",
        f.display(),
        dir.display()
    )));
    let stat = std::fs::read_to_string(dir.join("stat.txt")).unwrap();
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
    let exact = |name: &str| -> usize {
        stat.lines()
            .filter_map(|l| {
                let mut w = l.split_whitespace();
                (w.next()? == name).then(|| w.next()?.parse::<usize>().ok())?
            })
            .sum()
    };
    let (luts, ffs, bram, dsp) = (
        count("LUT"),
        count("FD"),
        count("RAMB16") + count("RAMB8") / 2,
        count("DSP48"),
    );
    eprintln!(
        "refocus_atlys --input hdmi: {luts} LUT, {ffs} FF, {bram} RAMB16, {dsp} DSP48A1, {} PLL_BASE, \
         {} BUFG, {} BUFGMUX, {} BUFPLL, {} ISERDES2, {} IODELAY2 (XC6SLX45: 27288, 54576, 116, 58, 4 PLLs)",
        exact("PLL_BASE"),
        exact("BUFG"),
        exact("BUFGMUX"),
        exact("BUFPLL"),
        exact("ISERDES2"),
        exact("IODELAY2")
    );
    assert!(
        luts > 0 && luts <= 27_288 && ffs <= 54_576 && bram <= 116 && dsp <= 58,
        "{stat}"
    );
    assert!(
        exact("PLL_BASE") <= 4 && exact("PLL_BASE") == 3,
        "PLLs:\n{stat}"
    );
    for prim in [
        "BUFGMUX",
        "IOBUF",
        "ISERDES2",
        "IODELAY2",
        "BUFIO2",
        "OSERDES2",
        "DCM_CLKGEN",
    ] {
        assert!(stat.contains(prim), "{prim} missing:\n{stat}");
    }
    assert!(!log.contains("Latch inferred"), "latches:\n{log}");
    // every UCF net is a port of the top
    let ports: Vec<String> = v
        .lines()
        .find(|l| l.starts_with("module refocus_atlys("))
        .unwrap()
        .trim_start_matches("module refocus_atlys(")
        .trim_end_matches(");")
        .split(',')
        .map(|s| s.to_string())
        .collect();
    for net in refocus_hdl::gen::ucf::ucf_nets(ucf) {
        let port = net.split('<').next().unwrap();
        assert!(
            ports.iter().any(|p| p == port),
            "UCF net {net} is no port of the top"
        );
    }
    for port in ["hdmi_in_clk_p", "hdmi_in_sda", "hdmi_in_scl", "led_input"] {
        assert!(
            ucf.contains(&format!("NET \"{port}\" LOC=")),
            "{port} has no pin"
        );
    }
}

/// `generate --input hdmi` writes the input top (its header's regenerate line
/// carries --input); bad combinations are refused with exit code 2, naming the
/// design.
#[test]
fn cli_generate_input_hdmi_writes_and_refuses() {
    let exe = env!("CARGO_BIN_EXE_refocus-hdl");
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("gen_hdmi_in");
    let _ = std::fs::remove_dir_all(&out);
    let o = std::process::Command::new(exe)
        .args(["generate", "--input", "hdmi", "--no-synth", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = std::fs::read_to_string(out.join("hdl_out/refocus_atlys.v")).unwrap();
    assert!(
        v.contains("hdmi_in_d2_p") && v.contains("BUFGMUX"),
        "not the input top"
    );
    for f in [
        "hdl_out/refocus_atlys.v",
        "constraints/atlys.ucf",
        "hdl_out/ise/build.tcl",
        "hdl_out/refocus_core.v",
    ] {
        let t = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(
            t.contains("--video 720p60 --input hdmi"),
            "{f}: regenerate line without --input"
        );
    }
    for (args, what) in [
        (&["--input", "hdmi", "--video", "tiny"][..], "--input hdmi"),
        (&["--input", "hdmi", "--board", "none"][..], "--input hdmi"),
        (&["--input", "camera"][..], "--input"),
    ] {
        let o = std::process::Command::new(exe)
            .arg("generate")
            .args(args)
            .args(["--no-synth", "--out"])
            .arg(out.join("refused"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(what), "{args:?}: {err}");
        assert!(!out.join("refused").exists(), "{args:?} wrote files");
    }
}
