//! HDMI path (issue 4): TMDS encoder, video timing, serialiser models, Spartan-6
//! primitive wrappers, the Atlys top level and its constraints/build scripts.
//!
//! Every check compares against an independent model (`reference::tmds`,
//! `reference::video_timing`, SPEC §5 numbers) on the RustHDL block AND, where it
//! says so, on the exported Verilog in Icarus and Verilator. With
//! `REFOCUS_REQUIRE_TOOLS=1` a missing tool fails the test instead of skipping it.

use refocus_hdl::reference::tmds::{self as swtmds, Decoded, TmdsEncoder as SwEnc};
use rust_hdl::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Command;

// ---------------------------------------------------------------- helpers

/// Export through `gen::verilog::export_verilog` (checks, renames `top` → `name`,
/// `$` → `__`, `default_nettype none`); `header` is one `// ...` line.
fn export<U: Block>(uut: &U, name: &str, header: &str) -> String {
    let h = header.trim_start_matches("//").trim().to_string();
    refocus_hdl::gen::verilog::export_verilog(uut, name, &[h]).expect("export_verilog")
}

fn require_tools() -> bool {
    std::env::var("REFOCUS_REQUIRE_TOOLS")
        .map(|v| v == "1")
        .unwrap_or(false)
}

/// True when `tool` runs; panics when it is missing and tools are required.
fn have(tool: &str) -> bool {
    let ok = Command::new(tool)
        .arg(if tool == "tclsh" { "/dev/null" } else { "-V" })
        .output()
        .is_ok();
    if !ok {
        if require_tools() {
            panic!("{tool} not found and REFOCUS_REQUIRE_TOOLS=1");
        }
        eprintln!("SKIP: {tool} not found");
    }
    ok
}

fn work_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("hdmi-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    let so = String::from_utf8_lossy(&out.stdout).to_string();
    let se = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{cmd:?} failed\n{so}\n{se}");
    so + &se
}

/// Runs a self-checking testbench in Icarus; asserts the PASS line.
fn run_iverilog(dir: &Path, files: &[&Path], top: &str, pass: &str) -> String {
    let exe = dir.join("iv.out");
    let mut c = Command::new("iverilog");
    c.arg("-g2012").arg("-s").arg(top).arg("-o").arg(&exe);
    for f in files {
        c.arg(f);
    }
    run(&mut c);
    let out = run(Command::new("vvp").arg("-n").arg(&exe));
    assert!(
        !out.contains("FAIL"),
        "iverilog reported a mismatch:\n{out}"
    );
    assert!(out.contains(pass), "iverilog: no '{pass}' line:\n{out}");
    out
}

/// Verilator WIDTH warnings other than the bitwise zero-extensions rust-hdl emits for
/// `bit_cast` (`x & N'hmask`) and `replace_bit` (`(b << i)`, `a ^ b` on 1-bit
/// selects), which Verilog extends correctly from the assignment context. Any width
/// warning on arithmetic, comparison or assignment is returned (SPEC pitfall 1).
/// Testbenches (`tb_*.v`) and instances under `skip` (another engineer's blocks,
/// checked in their own tests) are not checked.
fn arithmetic_width_warnings(log: &str, skip: &[&str]) -> Vec<String> {
    let benign = [
        "Operator AND ",
        "Operator OR ",
        "Operator XOR ",
        "Operator SHIFTL ",
    ];
    let lines: Vec<&str> = log.lines().collect();
    let mut bad = vec![];
    for (i, l) in lines.iter().enumerate() {
        if !l.contains("%Warning-WIDTH")
            || l.contains("/tb_")
            || benign.iter().any(|b| l.contains(b))
        {
            continue;
        }
        let inst = lines
            .get(i + 1)
            .filter(|n| n.contains("In instance"))
            .map(|n| n.trim().to_string())
            .unwrap_or_default();
        if skip.iter().any(|s| inst.contains(s)) {
            continue;
        }
        bad.push(format!("{l} {inst}"));
    }
    bad
}

/// Builds and runs a self-checking testbench with Verilator `--binary`; asserts PASS.
fn run_verilator(dir: &Path, files: &[&Path], top: &str, pass: &str) -> String {
    run_verilator_skip(dir, files, top, pass, &[])
}

fn run_verilator_skip(dir: &Path, files: &[&Path], top: &str, pass: &str, skip: &[&str]) -> String {
    let obj = dir.join("obj_dir");
    let mut c = Command::new("verilator");
    c.args(["--binary", "--timing", "-O2", "-Wall", "-Wno-DECLFILENAME"])
        .args([
            "-Wno-UNUSEDSIGNAL",
            "-Wno-UNUSEDPARAM",
            "-Wno-PINCONNECTEMPTY",
        ])
        .args(["-Wno-VARHIDDEN", "-Wno-fatal"])
        .arg("--top-module")
        .arg(top)
        .arg("-Mdir")
        .arg(&obj)
        .args(["-j", "2"]);
    for f in files {
        c.arg(f);
    }
    let build = run(&mut c);
    let bad = arithmetic_width_warnings(&build, skip);
    assert!(
        bad.is_empty(),
        "verilator width warnings:\n{}",
        bad.join("\n")
    );
    let t0 = std::time::Instant::now();
    let out = run(&mut Command::new(obj.join(format!("V{top}"))));
    eprintln!("verilator run of {top}: {:.2}s", t0.elapsed().as_secs_f64());
    assert!(
        !out.contains("FAIL"),
        "verilator reported a mismatch:\n{out}"
    );
    assert!(out.contains(pass), "verilator: no '{pass}' line:\n{out}");
    out
}

// ---------------------------------------------------------------- TMDS

use refocus_hdl::hdl::tmds::{tmds_header, TmdsEncoder, TMDS_LATENCY};

/// One TMDS input per pixel clock.
#[derive(Clone, Copy, Debug)]
struct TIn {
    de: bool,
    ctrl: u8,
    data: u8,
}

/// Stimulus: every data byte from every reachable running-disparity state (reached
/// by a shortest path of data bytes after a blanking cycle), long runs of one byte
/// and of alternating bytes, and the 4 control tokens in blanking.
fn tmds_stimulus() -> Vec<TIn> {
    // shortest byte path from cnt = 0 to every reachable cnt
    let mut path: std::collections::BTreeMap<i32, Vec<u8>> = Default::default();
    path.insert(0, vec![]);
    let mut frontier = vec![0i32];
    while !frontier.is_empty() {
        let mut next = vec![];
        for c in frontier {
            for d in 0..=255u8 {
                let mut e = SwEnc { cnt: c };
                e.encode(true, 0, d);
                if !path.contains_key(&e.cnt) {
                    let mut p = path[&c].clone();
                    p.push(d);
                    path.insert(e.cnt, p);
                    next.push(e.cnt);
                }
            }
        }
        frontier = next;
    }
    assert_eq!(
        path.keys().copied().collect::<Vec<_>>(),
        swtmds::reachable_disparities()
    );
    let blank = |c: u8| TIn {
        de: false,
        ctrl: c,
        data: 0x5a,
    };
    let dat = |d: u8| TIn {
        de: true,
        ctrl: 0,
        data: d,
    };
    let mut s = vec![];
    for (cnt, p) in &path {
        for d in 0..=255u8 {
            s.push(blank((d & 3) ^ (*cnt as u8 & 3)));
            s.extend(p.iter().map(|&b| dat(b)));
            s.push(dat(d));
        }
    }
    for c in 0..4u8 {
        for _ in 0..5 {
            s.push(blank(c));
        }
    }
    for &b in &[0x00u8, 0xff, 0x10, 0xef, 0x55, 0x0f] {
        s.extend((0..600).map(|_| dat(b)));
        s.push(blank(0));
    }
    for &(a, b) in &[(0x00u8, 0xffu8), (0x55, 0xaa), (0x01, 0xfe), (0x3c, 0x81)] {
        s.extend((0..600).map(|i| dat(if i % 2 == 0 { a } else { b })));
        s.push(blank(3));
    }
    let mut r = 12345u32;
    s.extend((0..2000).map(|_| {
        r = r.wrapping_mul(1103515245).wrapping_add(12345);
        dat((r >> 16) as u8)
    }));
    s.extend((0..4).map(blank));
    s
}

fn tmds_golden(stim: &[TIn]) -> Vec<u16> {
    let mut e = SwEnc::new();
    stim.iter()
        .map(|t| e.encode(t.de, t.ctrl, t.data))
        .collect()
}

/// Checks an encoder output stream (aligned with `stim`) against the golden words,
/// decodes it and bounds the running disparity.
fn check_tmds_stream(stim: &[TIn], got: &[u16], who: &str) {
    let gold = tmds_golden(stim);
    assert_eq!(got.len(), gold.len());
    let bound = swtmds::reachable_disparities()
        .iter()
        .map(|c| c.abs())
        .max()
        .unwrap();
    let mut run = 0i32;
    for (i, ((t, &g), &w)) in stim.iter().zip(&gold).zip(got).enumerate() {
        assert_eq!(w, g, "{who}: word {i} for {t:?}: {w:010b} != {g:010b}");
        if t.de {
            assert_eq!(
                swtmds::decode(w),
                Decoded::Data(t.data),
                "{who}: decode {i}"
            );
            run += swtmds::symbol_disparity(w);
            assert!(run.abs() <= bound, "{who}: disparity {run} at {i}");
        } else {
            assert_eq!(
                swtmds::decode(w),
                Decoded::Control(t.ctrl),
                "{who}: ctrl {i}"
            );
            run = 0;
        }
    }
}

#[test]
fn tmds_rusthdl_matches_reference() {
    let stim = tmds_stimulus();
    let n = stim.len();
    let mut uut = TmdsEncoder::default();
    uut.connect_all();
    let mut sim = Simulation::new();
    sim.add_clock(5, |x: &mut Box<TmdsEncoder>| x.clock.next = !x.clock.val());
    let got = std::sync::Arc::new(std::sync::Mutex::new(Vec::<u16>::new()));
    let got2 = got.clone();
    let stim2 = stim.clone();
    sim.add_testbench(move |mut sim: Sim<TmdsEncoder>| {
        let mut x = sim.init()?;
        for i in 0..n + TMDS_LATENCY {
            let t = stim2.get(i).copied().unwrap_or(TIn {
                de: false,
                ctrl: 0,
                data: 0,
            });
            x.de.next = t.de;
            x.ctrl.next = (t.ctrl as u64).into();
            x.data.next = (t.data as u64).into();
            wait_clock_cycle!(sim, clock, x);
            // after edge i the output holds the word of input i-1 (latency 2)
            if i + 1 >= TMDS_LATENCY {
                got2.lock().unwrap().push(x.tmds.val().index() as u16);
            }
        }
        sim.done(x)
    });
    let t0 = std::time::Instant::now();
    sim.run(Box::new(uut), 100 * (n as u64 + 10)).unwrap();
    let dt = t0.elapsed().as_secs_f64();
    eprintln!(
        "rust-hdl TMDS: {n} cycles in {dt:.2}s = {:.0} cycles/s",
        n as f64 / dt
    );
    let got = got.lock().unwrap();
    check_tmds_stream(&stim, &got[..n], "rust-hdl");
}

fn tmds_tb(dir: &Path, stim: &[TIn]) -> PathBuf {
    let gold = tmds_golden(stim);
    let stim_hex: String = stim
        .iter()
        .map(|t| {
            format!(
                "{:03x}\n",
                ((t.de as u32) << 10) | ((t.ctrl as u32) << 8) | t.data as u32
            )
        })
        .collect();
    let gold_hex: String = gold.iter().map(|g| format!("{g:03x}\n")).collect();
    std::fs::write(dir.join("stim.hex"), stim_hex).unwrap();
    std::fs::write(dir.join("gold.hex"), gold_hex).unwrap();
    let n = stim.len();
    let tb = format!(
        r#"`timescale 1ns/1ps
`default_nettype none
module tb;
  localparam N = {n};
  reg clock = 1'b0;
  reg de = 1'b0;
  reg [1:0] ctrl = 2'b00;
  reg [7:0] data = 8'h00;
  wire [9:0] tmds;
  reg [10:0] stim [0:N-1];
  reg [9:0] gold [0:N-1];
  integer i;
  integer errors;
  tmds_encoder dut(.clock(clock), .de(de), .ctrl(ctrl), .data(data), .tmds(tmds));
  initial begin
    $readmemh("{stim}", stim);
    $readmemh("{gold}", gold);
    errors = 0;
    for (i = 0; i < N + {lat}; i = i + 1) begin
      if (i < N) begin
        de = stim[i][10]; ctrl = stim[i][9:8]; data = stim[i][7:0];
      end else begin
        de = 1'b0; ctrl = 2'b00; data = 8'h00;
      end
      #5 clock = 1'b1;
      #1;
      if (i >= {lat} - 1 && i - ({lat} - 1) < N) begin
        if (tmds !== gold[i - ({lat} - 1)]) begin
          errors = errors + 1;
          if (errors < 10) $display("FAIL word %0d: got %b want %b", i - ({lat} - 1), tmds, gold[i - ({lat} - 1)]);
        end
      end
      #4 clock = 1'b0;
    end
    if (errors == 0) $display("PASS tmds_encoder %0d words", N);
    else $display("FAIL tmds_encoder %0d mismatches", errors);
    $finish;
  end
endmodule
"#,
        n = n,
        lat = TMDS_LATENCY,
        stim = dir.join("stim.hex").display(),
        gold = dir.join("gold.hex").display()
    );
    let p = dir.join("tb_tmds.v");
    std::fs::write(&p, tb).unwrap();
    p
}

fn tmds_verilog(dir: &Path) -> PathBuf {
    let mut uut = TmdsEncoder::default();
    uut.connect_all();
    let v = export(&uut, "tmds_encoder", &tmds_header());
    assert!(v.starts_with(&format!("// latency: {TMDS_LATENCY}\n")));
    assert!(v.contains("module tmds_encoder("));
    let p = dir.join("tmds_encoder.v");
    std::fs::write(&p, v).unwrap();
    p
}

#[test]
fn tmds_verilog_icarus_matches_reference() {
    if !have("iverilog") {
        return;
    }
    let dir = work_dir("tmds_icarus");
    let stim = tmds_stimulus();
    let dut = tmds_verilog(&dir);
    let tb = tmds_tb(&dir, &stim);
    run_iverilog(&dir, &[&tb, &dut], "tb", "PASS tmds_encoder");
}

#[test]
fn tmds_verilog_verilator_matches_reference() {
    if !have("verilator") {
        return;
    }
    let dir = work_dir("tmds_verilator");
    let stim = tmds_stimulus();
    let dut = tmds_verilog(&dir);
    let tb = tmds_tb(&dir, &stim);
    run_verilator(&dir, &[&tb, &dut], "tb", "PASS tmds_encoder");
}

// ---------------------------------------------------------------- video timing

use refocus_hdl::hdl::video_timing::VideoTiming;
use refocus_hdl::reference::video_timing::{RasterPixel, VideoMode};

/// Runs a `VideoTiming` in rust-hdl for `cycles` clocks after a reset and returns
/// what it showed in each clock.
fn sim_timing(mode: &VideoMode, start: u64, cycles: usize) -> Vec<RasterPixel> {
    let mut uut = VideoTiming::new(mode, start).unwrap();
    uut.connect_all();
    let mut sim = Simulation::new();
    sim.add_clock(5, |x: &mut Box<VideoTiming>| x.clock.next = !x.clock.val());
    let got = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let got2 = got.clone();
    sim.add_testbench(move |mut sim: Sim<VideoTiming>| {
        let mut x = sim.init()?;
        x.reset.next = true;
        wait_clock_cycle!(sim, clock, x);
        x.reset.next = false;
        for _ in 0..cycles {
            got2.lock().unwrap().push(RasterPixel {
                hsync: x.hsync.val(),
                vsync: x.vsync.val(),
                de: x.de.val(),
                x: x.x.val().index() as u32,
                y: x.y.val().index() as u32,
            });
            wait_clock_cycle!(sim, clock, x);
        }
        sim.done(x)
    });
    sim.run(Box::new(uut), 20 * (cycles as u64 + 10)).unwrap();
    let v = got.lock().unwrap().clone();
    v
}

#[test]
fn timing_rusthdl_tiny_mode_matches_reference() {
    let m = VideoMode::TINY;
    let n = 2 * m.frame_cycles() as usize + 7;
    let frame = m.frame();
    for start in [0u64, 37] {
        let got = sim_timing(&m, start, n);
        for (i, g) in got.iter().enumerate() {
            let want = frame[((i as u64 + start) % m.frame_cycles()) as usize];
            assert_eq!(*g, want, "start {start}, cycle {i}");
        }
    }
    // the same generator with the 720p parameters: first lines only (rust-hdl is slow)
    let m = VideoMode::CEA_720P60;
    let got = sim_timing(&m, 724 * 1650, 3 * 1650);
    let frame = m.frame();
    for (i, g) in got.iter().enumerate() {
        assert_eq!(*g, frame[724 * 1650 + i], "720p cycle {i}");
    }
}

/// Self-checking testbench for one 720p frame (plus one line): its own counters
/// written from SPEC §5 numbers, and totals counted cycle by cycle.
fn timing_tb_720p(dir: &Path) -> PathBuf {
    let tb = r#"`timescale 1ns/1ps
`default_nettype none
module tb;
  reg clock = 1'b0;
  reg reset = 1'b1;
  wire hsync, vsync, de;
  wire [11:0] x, y;
  video_timing dut(.clock(clock), .reset(reset), .hsync(hsync), .vsync(vsync), .de(de), .x(x), .y(y));
  integer h, v, i, errors, n_de, n_hs, n_vs, n_hs_rise, n_vs_rise, vs_rise_at_hs_rise;
  integer first_de_x, first_de_y, last_de_x, last_de_y;
  reg ehs, evs, ede, phs, pvs;
  initial begin
    errors = 0; n_de = 0; n_hs = 0; n_vs = 0; n_hs_rise = 0; n_vs_rise = 0;
    vs_rise_at_hs_rise = 0; first_de_x = -1; first_de_y = -1; last_de_x = -1; last_de_y = -1;
    phs = 1'b0; pvs = 1'b0;
    #5 clock = 1'b1; #5 clock = 1'b0;
    reset = 1'b0;
    h = 0; v = 0;
    for (i = 0; i < 1650 * 750 + 1650; i = i + 1) begin
      // SPEC §5: 1280 active, 110 front, 40 sync, 220 back; 720, 5, 5, 20; active high
      ehs = (h >= 1280 + 110) && (h < 1280 + 110 + 40);
      ede = (h < 1280) && (v < 720);
      evs = ((v == 725) && (h >= 1390)) || ((v > 725) && (v < 730)) || ((v == 730) && (h < 1390));
      if (hsync !== ehs || vsync !== evs || de !== ede || x !== h || y !== v) begin
        errors = errors + 1;
        if (errors < 10) $display("FAIL at h=%0d v=%0d: hs %b/%b vs %b/%b de %b/%b x %0d y %0d",
                                  h, v, hsync, ehs, vsync, evs, de, ede, x, y);
      end
      if (i < 1650 * 750) begin
        if (de) begin
          n_de = n_de + 1;
          if (first_de_x < 0) begin first_de_x = x; first_de_y = y; end
          last_de_x = x; last_de_y = y;
        end
        if (hsync) n_hs = n_hs + 1;
        if (vsync) n_vs = n_vs + 1;
        if (hsync && !phs) n_hs_rise = n_hs_rise + 1;
        if (vsync && !pvs) begin
          n_vs_rise = n_vs_rise + 1;
          if (hsync && !phs) vs_rise_at_hs_rise = vs_rise_at_hs_rise + 1;
        end
      end
      phs = hsync; pvs = vsync;
      #5 clock = 1'b1; #5 clock = 1'b0;
      h = h + 1;
      if (h == 1650) begin h = 0; v = v + 1; if (v == 750) v = 0; end
    end
    $display("COUNTS de=%0d hsync_cycles=%0d vsync_cycles=%0d hsync_pulses=%0d vsync_pulses=%0d vs_on_hs=%0d first=%0d,%0d last=%0d,%0d",
             n_de, n_hs, n_vs, n_hs_rise, n_vs_rise, vs_rise_at_hs_rise, first_de_x, first_de_y, last_de_x, last_de_y);
    if (n_de != 1280 * 720 || n_hs != 40 * 750 || n_vs != 5 * 1650 || n_hs_rise != 750
        || n_vs_rise != 1 || vs_rise_at_hs_rise != 1 || first_de_x != 0 || first_de_y != 0
        || last_de_x != 1279 || last_de_y != 719)
      errors = errors + 1;
    if (errors == 0) $display("PASS video_timing 720p60 %0d cycles", i);
    else $display("FAIL video_timing %0d errors", errors);
    $finish;
  end
endmodule
"#;
    let p = dir.join("tb_timing.v");
    std::fs::write(&p, tb).unwrap();
    p
}

#[test]
fn timing_verilog_verilator_full_720p_frame() {
    if !have("verilator") {
        return;
    }
    let dir = work_dir("timing_verilator");
    let mut uut = VideoTiming::new(&VideoMode::CEA_720P60, 0).unwrap();
    uut.connect_all();
    let dut = dir.join("video_timing.v");
    std::fs::write(
        &dut,
        export(&uut, "video_timing", "// video timing, CEA-861 720p60"),
    )
    .unwrap();
    let tb = timing_tb_720p(&dir);
    let t0 = std::time::Instant::now();
    let out = run_verilator(&dir, &[&tb, &dut], "tb", "PASS video_timing");
    eprintln!(
        "{out}verilator build+run: {:.1}s",
        t0.elapsed().as_secs_f64()
    );
}

// ---------------------------------------------------------------- serialiser model

use refocus_hdl::hdl::serializer::{TmdsLane, CLOCK_LANE_WORD};
use refocus_hdl::hdl::xilinx::BufPll;

/// A data lane fed by a TMDS encoder on a pixel counter, a clock lane, and the
/// BUFPLL model making the strobe; clocks come from the testbench at ×1, ×2, ×10.
#[derive(LogicBlock)]
struct LaneHarness {
    pclk: Signal<In, Clock>,
    pclk2x: Signal<In, Clock>,
    ioclk: Signal<In, Clock>,
    count: DFF<Bits<8>>,
    enc: TmdsEncoder,
    bufpll: BufPll,
    lane: TmdsLane,
    clk_lane: TmdsLane,
}

impl Logic for LaneHarness {
    fn update(&mut self) {
        self.count.clock.next = self.pclk.val();
        self.count.d.next = self.count.q.val() + 1;
        self.enc.clock.next = self.pclk.val();
        let c = self.count.q.val();
        self.enc.de.next = !(c.get_bit(7) & c.get_bit(6));
        self.enc.ctrl.next = c.get_bits::<2>(0);
        self.enc.data.next = c;
        self.bufpll.pllin.next = self.ioclk.val();
        self.bufpll.gclk.next = self.pclk2x.val();
        self.bufpll.locked.next = true;
        for lane in [&mut self.lane, &mut self.clk_lane] {
            lane.pclk.next = self.pclk.val();
            lane.pclk2x.next = self.pclk2x.val();
            lane.ioclk.next = self.bufpll.ioclk.val();
            lane.strobe.next = self.bufpll.serdesstrobe.val();
            lane.rst.next = false;
        }
        self.lane.word.next = self.enc.tmds.val();
        self.clk_lane.word.next = (CLOCK_LANE_WORD as u64).into();
    }
    fn connect(&mut self) {
        self.count.clock.connect();
        self.count.d.connect();
        self.enc.clock.connect();
        self.enc.de.connect();
        self.enc.ctrl.connect();
        self.enc.data.connect();
        self.bufpll.pllin.connect();
        self.bufpll.gclk.connect();
        self.bufpll.locked.connect();
        for lane in [&mut self.lane, &mut self.clk_lane] {
            lane.pclk.connect();
            lane.pclk2x.connect();
            lane.ioclk.connect();
            lane.strobe.connect();
            lane.rst.connect();
            lane.word.connect();
        }
    }
}

#[test]
fn serializer_model_reassembles_encoder_words() {
    let mut uut = LaneHarness {
        pclk: Default::default(),
        pclk2x: Default::default(),
        ioclk: Default::default(),
        count: Default::default(),
        enc: TmdsEncoder::default(),
        bufpll: BufPll::new(5),
        lane: TmdsLane::default(),
        clk_lane: TmdsLane::default(),
    };
    uut.connect_all();
    let mut sim = Simulation::new();
    sim.add_clock(1, |x: &mut Box<LaneHarness>| x.ioclk.next = !x.ioclk.val());
    sim.add_clock(5, |x: &mut Box<LaneHarness>| {
        x.pclk2x.next = !x.pclk2x.val()
    });
    sim.add_clock(10, |x: &mut Box<LaneHarness>| x.pclk.next = !x.pclk.val());
    let rec = std::sync::Arc::new(std::sync::Mutex::new((vec![], vec![], vec![])));
    let rec2 = rec.clone();
    let pixels = 700usize;
    sim.add_testbench(move |mut sim: Sim<LaneHarness>| {
        let mut x = sim.init()?;
        let mut prev_pclk = false;
        for _ in 0..pixels * 10 {
            wait_clock_true!(sim, ioclk, x);
            wait_clock_false!(sim, ioclk, x);
            let mut r = rec2.lock().unwrap();
            r.0.push(x.lane.out_p.val());
            r.1.push(x.clk_lane.out_p.val());
            assert_eq!(x.lane.out_n.val(), !x.lane.out_p.val());
            let p = x.pclk.val().clk;
            if p && !prev_pclk {
                r.2.push(x.lane.word.val().index() as u16);
            }
            prev_pclk = p;
        }
        sim.done(x)
    });
    sim.run(Box::new(uut), 20 * pixels as u64 + 100).unwrap();
    let (bits, cbits, words) = rec.lock().unwrap().clone();
    let assemble = |b: &[bool], k: usize, j: usize| -> u16 {
        (0..10).fold(0u16, |w, i| w | ((b[k + 10 * j + i] as u16) << i))
    };
    // find the bit offset and the lag (in words) of the serial stream behind the
    // recorded words at which the stream re-assembles (LSB first)
    let n = 600;
    let mut found = None;
    'search: for k in 0..10 {
        for lag in 0..8 {
            if (0..n).all(|j| assemble(&bits, k, j + lag) == words[j]) {
                found = Some((k, lag));
                break 'search;
            }
        }
    }
    if found.is_none() {
        let show = |b: &[bool]| {
            b[..80]
                .iter()
                .map(|&x| if x { '1' } else { '0' })
                .collect::<String>()
        };
        eprintln!(
            "data  {}\nclock {}\nwords {:?}",
            show(&bits),
            show(&cbits),
            &words[..8]
                .iter()
                .map(|w| format!("{w:010b}"))
                .collect::<Vec<_>>()
        );
    }
    let (k, lag) = found.expect("serial stream does not re-assemble into the encoder words");
    eprintln!("serialiser: bit offset {k}, word lag {lag} pixel clocks");
    let decoded: Vec<Decoded> = (0..n)
        .map(|j| swtmds::decode(assemble(&bits, k, j + lag)))
        .collect();
    assert!(decoded.iter().any(|d| matches!(d, Decoded::Control(_))));
    assert!(
        decoded
            .iter()
            .filter(|d| matches!(d, Decoded::Data(_)))
            .count()
            > n / 2
    );
    // clock lane: 0000011111 per word, at the same word boundaries
    for j in 0..n {
        assert_eq!(
            assemble(&cbits, k, j + lag),
            CLOCK_LANE_WORD,
            "clock lane word {j}"
        );
    }
}

// ---------------------------------------------------------------- primitive wrappers

use refocus_hdl::hdl::xilinx::{self, Bufg, DcmClkgen, Obufds, Oserdes2x5, PllBase};
use refocus_hdl::reference::clock_plan;
use std::collections::{BTreeMap, BTreeSet};

/// Yosys's Xilinx library directory (`yosys-config --datdir`/xilinx, or the usual
/// Debian path).
fn yosys_xilinx_dir() -> Option<PathBuf> {
    if let Ok(o) = Command::new("yosys-config").arg("--datdir").output() {
        let d = PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()).join("xilinx");
        if d.join("cells_xtra.v").exists() {
            return Some(d);
        }
    }
    ["/usr/share/yosys/xilinx", "/usr/local/share/yosys/xilinx"]
        .iter()
        .map(PathBuf::from)
        .find(|d| d.join("cells_xtra.v").exists())
}

/// Ports and parameters of every module in a Verilog library file.
fn parse_library(text: &str) -> BTreeMap<String, (BTreeSet<String>, BTreeSet<String>)> {
    // drop attributes and ranges
    let mut t = String::new();
    let mut depth_attr = false;
    let mut depth_range = 0;
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if !depth_attr && b[i] == b'(' && b.get(i + 1) == Some(&b'*') {
            depth_attr = true;
            i += 2;
            continue;
        }
        if depth_attr && b[i] == b'*' && b.get(i + 1) == Some(&b')') {
            depth_attr = false;
            i += 2;
            continue;
        }
        if !depth_attr {
            if b[i] == b'[' {
                depth_range += 1;
            } else if b[i] == b']' {
                depth_range -= 1;
            } else if depth_range == 0 {
                t.push(b[i] as char);
            }
        }
        i += 1;
    }
    let mut lib = BTreeMap::new();
    for chunk in t.split("endmodule") {
        let Some(pos) = chunk.find("module ") else {
            continue;
        };
        let body = &chunk[pos + 7..];
        let toks: Vec<&str> = body
            .split(|c: char| {
                !(c.is_alphanumeric() || c == '_' || c == '=' || c == ';' || c == ',' || c == ')')
            })
            .flat_map(|w| {
                // split punctuation into own tokens
                let mut v = vec![];
                let mut start = 0;
                for (j, ch) in w.char_indices() {
                    if "=;,)".contains(ch) {
                        if j > start {
                            v.push(&w[start..j]);
                        }
                        v.push(&w[j..j + 1]);
                        start = j + 1;
                    }
                }
                if start < w.len() {
                    v.push(&w[start..]);
                }
                v
            })
            .filter(|w| !w.is_empty())
            .collect();
        let name = toks[0].to_string();
        let (mut ports, mut params) = (BTreeSet::new(), BTreeSet::new());
        let skip = [
            "wire", "reg", "signed", "integer", "real", "time", "realtime",
        ];
        let mut k = 1;
        while k < toks.len() {
            match toks[k] {
                "input" | "output" | "inout" => {
                    k += 1;
                    while k < toks.len() && ![";", ")"].contains(&toks[k]) {
                        let w = toks[k];
                        if ["input", "output", "inout"].contains(&w) {
                            break;
                        }
                        if w != "," && !skip.contains(&w) {
                            ports.insert(w.to_string());
                        }
                        k += 1;
                    }
                }
                "parameter" => {
                    k += 1;
                    while k < toks.len() && skip.contains(&toks[k]) {
                        k += 1;
                    }
                    if k < toks.len() {
                        params.insert(toks[k].to_string());
                    }
                    k += 1;
                }
                _ => k += 1,
            }
        }
        lib.insert(name, (ports, params));
    }
    lib
}

/// Primitive instantiations in wrapper code: (primitive, parameters, ports).
fn parse_instances(
    code: &str,
    known: &BTreeSet<String>,
) -> Vec<(String, Vec<String>, Vec<String>)> {
    let dotted = |s: &str| -> Vec<String> {
        let mut v = vec![];
        let b: Vec<char> = s.chars().collect();
        for i in 0..b.len() {
            if b[i] == '.' && i + 1 < b.len() && (b[i + 1].is_alphabetic() || b[i + 1] == '_') {
                let name: String = b[i + 1..]
                    .iter()
                    .take_while(|c| c.is_alphanumeric() || **c == '_')
                    .collect();
                let rest: String = b[i + 1 + name.len()..].iter().collect();
                if rest.trim_start().starts_with('(') {
                    v.push(name);
                }
            }
        }
        v
    };
    let mut out = vec![];
    for stmt in code.split(';') {
        let s = stmt
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        let s = s.trim();
        let prim: String = s
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if !known.contains(&prim) {
            continue;
        }
        let rest = s[prim.len()..].trim_start();
        let (params, ports) = if let Some(r) = rest.strip_prefix('#') {
            // matching parenthesis of the parameter list
            let mut depth = 0;
            let mut end = 0;
            for (j, ch) in r.char_indices() {
                if ch == '(' {
                    depth += 1;
                } else if ch == ')' {
                    depth -= 1;
                    if depth == 0 {
                        end = j;
                        break;
                    }
                }
            }
            (dotted(&r[..end]), dotted(&r[end..]))
        } else {
            (vec![], dotted(rest))
        };
        out.push((prim, params, ports));
    }
    out
}

fn wrapper_samples() -> Vec<(&'static str, String)> {
    let plan = clock_plan::plan(100.0, 74.25, &clock_plan::SPARTAN6_M3).unwrap();
    let (m, d) = plan.dcm.unwrap();
    let code = |v: Verilog| xilinx::wrapper_code(&v).expect("a Verilog::Wrapper");
    vec![
        ("BUFG", code(Bufg::default().hdl())),
        ("OBUFDS", code(Obufds::default().hdl())),
        ("BUFPLL", code(BufPll::new(5).hdl())),
        ("OSERDES2", code(Oserdes2x5::default().hdl())),
        ("PLL_BASE", code(PllBase::new(&plan).hdl())),
        ("DCM_CLKGEN", code(DcmClkgen::new(m, d, 100.0).hdl())),
    ]
}

#[test]
fn primitive_wrappers_use_yosys_port_and_parameter_names() {
    let Some(dir) = yosys_xilinx_dir() else {
        if require_tools() {
            panic!("Yosys Xilinx library (cells_xtra.v) not found and REFOCUS_REQUIRE_TOOLS=1");
        }
        eprintln!("SKIP: cells_xtra.v not found");
        return;
    };
    let mut lib = parse_library(&std::fs::read_to_string(dir.join("cells_xtra.v")).unwrap());
    lib.extend(parse_library(
        &std::fs::read_to_string(dir.join("cells_sim.v")).unwrap(),
    ));
    assert!(lib["OSERDES2"].0.contains("SHIFTIN3") && lib["PLL_BASE"].1.contains("CLKFBOUT_MULT"));
    let known: BTreeSet<String> = lib.keys().cloned().collect();
    for (prim, code) in wrapper_samples() {
        let inst = parse_instances(&code, &known);
        assert!(
            !inst.is_empty() && inst.iter().all(|i| i.0 == prim),
            "{prim}: {code}"
        );
        for (p, params, ports) in inst {
            let (lports, lparams) = &lib[&p];
            for x in &ports {
                assert!(lports.contains(x), "{p} has no port {x} (has {lports:?})");
            }
            for x in &params {
                assert!(
                    lparams.contains(x),
                    "{p} has no parameter {x} (has {lparams:?})"
                );
            }
            // every output and input of the primitive is connected (possibly empty)
            let missing: Vec<_> = lports.iter().filter(|x| !ports.contains(x)).collect();
            assert!(missing.is_empty(), "{p}: unconnected ports {missing:?}");
        }
    }
}

#[test]
fn primitive_wrappers_elaborate_in_yosys_against_cells_xtra() {
    if !have("yosys") {
        return;
    }
    let work = work_dir("prims_yosys");
    for (prim, code) in wrapper_samples() {
        // a module with the wrapper's nets as ports, the way rust-hdl emits it
        let nets = [
            "i",
            "o",
            "ob",
            "pllin",
            "gclk",
            "locked",
            "ioclk",
            "serdesstrobe",
            "lock",
            "divclk",
            "ioce",
            "rst",
            "oq",
            "clkin",
            "clkout0",
            "clkout1",
            "clkout2",
            "clkfx",
        ];
        let used: Vec<&str> = nets
            .iter()
            .copied()
            .filter(|n| code.contains(&format!("({n})")) || code.contains(&format!("({n}[")))
            .collect();
        let decl: String = used
            .iter()
            .map(|n| format!("  inout wire {n};\n"))
            .collect();
        let d = if code.contains("(d[") {
            "  input wire [4:0] d;\n"
        } else {
            ""
        };
        let ports: Vec<&str> = used
            .iter()
            .copied()
            .chain(if d.is_empty() { None } else { Some("d") })
            .collect();
        let v = format!(
            "module wrap_{prim}({});\n{decl}{d}{code}\nendmodule\n",
            ports.join(", ")
        );
        let f = work.join(format!("wrap_{prim}.v"));
        std::fs::write(&f, v).unwrap();
        let log = run(Command::new("yosys").arg("-q").arg("-p").arg(format!(
            "read_verilog -lib +/xilinx/cells_xtra.v +/xilinx/cells_sim.v; read_verilog {}; hierarchy -check -top wrap_{prim}",
            f.display()
        )));
        assert!(!log.contains("ERROR"), "{prim}: {log}");
    }
}

// ---------------------------------------------------------------- test source

use refocus_hdl::hdl::test_source::{TestSource, TEST_SOURCE_LATENCY};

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
            if x.out_valid.val() {
                rec2.lock()
                    .unwrap()
                    .push((x.out_sof.val(), x.out_data.val().index() as u32));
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

use refocus_hdl::hdl::atlys::{expected_frame, expected_symbols, AtlysConfig, VideoPipe};
use refocus_hdl::reference::test_source::TestSourceConfig;

fn tiny_config() -> AtlysConfig {
    let mut cfg = AtlysConfig::paper(&[0, 2]).unwrap();
    cfg.mode = VideoMode::TINY;
    cfg.source = TestSourceConfig {
        m: 2,
        n_s: 6,
        n_t: 3,
        back_shift: 1,
        front_shift: 2,
        back_log2: 1,
        front_log2: 0,
        front_rect: [3, 1, 8, 4],
        ..TestSourceConfig::default()
    };
    cfg
}

/// Checks recorded TMDS words (index = cycles after reset) against the software
/// models for display frame `frame_no`; returns the delay found.
fn check_pipe_words(
    cfg: &AtlysConfig,
    words: &[[u16; 3]],
    frame_no: u64,
    sel: usize,
    who: &str,
) -> usize {
    let fc = cfg.mode.frame_cycles();
    let frame = expected_frame(cfg, sel).unwrap();
    let start = (frame_no * fc) as usize;
    let expected: Vec<[u16; 3]> = {
        let mut enc = [swtmds::TmdsEncoder::new(); 3];
        (0..fc)
            .map(|i| {
                let (x, y) = cfg.mode.advance(i);
                expected_symbols(cfg, &frame, &mut enc, x, y)
            })
            .collect()
    };
    // the disparity state carries over from the previous frame only through the
    // last active line; every line ends in blanking, which resets it
    let delay = (0..16)
        .find(|&d| (0..fc as usize).all(|i| words[start + i + d] == expected[i]))
        .unwrap_or_else(|| {
            let d = VideoPipe::tmds_delay();
            let bad = (0..fc as usize)
                .find(|&i| words[start + i + d] != expected[i])
                .unwrap();
            let (x, y) = cfg.mode.advance(bad as u64);
            panic!(
                "{who}: TMDS stream differs at display ({x}, {y}): got {:?} want {:?} (decoded {:?})",
                words[start + bad + d],
                expected[bad],
                words[start + bad + d].map(swtmds::decode)
            )
        });
    assert_eq!(delay, VideoPipe::tmds_delay(), "{who}: documented delay");
    delay
}

#[test]
fn video_pipe_rusthdl_tiny_mode_matches_reference() {
    let cfg = tiny_config();
    let mut uut = VideoPipe::new(&cfg).unwrap();
    uut.connect_all();
    let n = 3 * cfg.mode.frame_cycles() as usize + 20;
    let mut sim = Simulation::new();
    sim.add_clock(5, |x: &mut Box<VideoPipe>| x.clock.next = !x.clock.val());
    let rec = std::sync::Arc::new(std::sync::Mutex::new((vec![], false)));
    let rec2 = rec.clone();
    sim.add_testbench(move |mut sim: Sim<VideoPipe>| {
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

#[test]
fn atlys_refuses_shift_7_on_720p_with_numbers() {
    // a' = 6 is the largest that fits: its vertical lead needs 30 idle lines.
    AtlysConfig::paper(&[0, 2, 4, 6])
        .unwrap()
        .validate()
        .unwrap();
    // a' = 7 (m = 6) needs 35 idle lines; 720p has 30
    let e = AtlysConfig::paper(&[0, 2, 4, 7])
        .unwrap()
        .validate()
        .unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, refocus_hdl::Error::DoesNotFit(_)), "{msg}");
    assert!(msg.contains("35 idle lines") && msg.contains("30"), "{msg}");
}

#[test]
fn video_pipe_verilog_verilator_full_720p_frame() {
    if !have("verilator") {
        return;
    }
    let cfg = AtlysConfig::paper(&[0, 2, 4, 6]).unwrap();
    let dir = work_dir("pipe_verilator");
    let mut uut = VideoPipe::new(&cfg).unwrap();
    uut.connect_all();
    let dut = dir.join("video_pipe.v");
    std::fs::write(
        &dut,
        export(&uut, "video_pipe", "// refocus_atlys pixel domain"),
    )
    .unwrap();
    let fc = cfg.mode.frame_cycles();
    let n = 2 * fc + 32;
    let out = dir.join("tmds.hex");
    let tb = format!(
        r#"`timescale 1ns/1ps
`default_nettype none
module tb;
  reg clock = 1'b0;
  reg reset = 1'b1;
  reg [3:0] sw = 4'd2;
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
      if (i >= {fc}) $fwrite(f, "%h %h %h\n", tmds0, tmds1, tmds2);
      #5 clock = 1'b1; #5 clock = 1'b0;
    end
    $fclose(f);
    if (sync_error) $display("FAIL sync_error");
    else $display("PASS video_pipe %0d cycles", i);
    $finish;
  end
endmodule
"#,
        out = out.display()
    );
    let tbp = dir.join("tb_pipe.v");
    std::fs::write(&tbp, tb).unwrap();
    let t0 = std::time::Instant::now();
    // the refocusing core's own width warnings are its tests' business
    run_verilator_skip(
        &dir,
        &[&tbp, &dut],
        "tb",
        "PASS video_pipe",
        &["tb.dut.core"],
    );
    eprintln!(
        "verilator video_pipe build+run {:.1}s",
        t0.elapsed().as_secs_f64()
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let mut words = vec![[0u16; 3]; fc as usize];
    words.extend(text.lines().map(|l| {
        let v: Vec<u16> = l
            .split(' ')
            .map(|w| u16::from_str_radix(w, 16).unwrap())
            .collect();
        [v[0], v[1], v[2]]
    }));
    check_pipe_words(&cfg, &words, 1, 2, "verilator");
}

// ---------------------------------------------------------------- top level, UCF, ISE, Yosys

use refocus_hdl::gen::{ise, ucf};
use refocus_hdl::hdl::atlys::RefocusAtlys;

const REGEN: &str = "cargo test --release --test hdmi (tests/hdmi.rs, atlys_project)";

fn atlys_top() -> (RefocusAtlys, AtlysConfig, String) {
    let cfg = AtlysConfig::paper(&[0, 2, 4, 6]).unwrap();
    let mut top = RefocusAtlys::new(&cfg).unwrap();
    top.connect_all();
    let v = export(&top, "refocus_atlys", &format!("// {REGEN}"));
    (top, cfg, v)
}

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

#[test]
fn atlys_project_files_are_consistent() {
    let (top, cfg, v) = atlys_top();
    let dir = work_dir("atlys_project");
    let files = ise::write_atlys_project(&dir, &top, &cfg, "refocus_atlys", &v, REGEN).unwrap();
    // deterministic: a second generation gives the same bytes
    let dir2 = work_dir("atlys_project2");
    let (top2, cfg2, v2) = atlys_top();
    ise::write_atlys_project(&dir2, &top2, &cfg2, "refocus_atlys", &v2, REGEN).unwrap();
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
            text.contains("Regenerate with") || text.contains(REGEN),
            "{rel:?} header"
        );
    }
    // UCF names only top-level ports, every port has a LOC and an IOSTANDARD
    let ucf_text = std::fs::read_to_string(dir.join(ise::UCF_PATH)).unwrap();
    eprintln!("{ucf_text}");
    let ports = module_ports(&v, "refocus_atlys");
    for n in ucf::ucf_nets(&ucf_text) {
        assert!(
            ports.contains(&n),
            "UCF net {n} is not a port of refocus_atlys ({ports:?})"
        );
    }
    for p in &ports {
        assert!(
            ucf_text.contains(&format!("NET \"{p}\" LOC="))
                || ucf_text.contains(&format!("NET \"{p}<0>\" LOC=")),
            "port {p} has no LOC"
        );
    }
    for (name, bit, loc, std) in refocus_hdl::hdl::atlys::ATLYS_PINS {
        let net = if ["sw", "led_shift"].contains(name) {
            format!("{name}<{bit}>")
        } else {
            name.to_string()
        };
        assert!(
            ucf_text.contains(&format!("NET \"{net}\" LOC={loc};")),
            "{net} LOC {loc}"
        );
        assert!(
            ucf_text.contains(&format!("NET \"{net}\" IOSTANDARD={std};")),
            "{net} {std}"
        );
    }
    assert!(ucf_text.contains("CONFIG VCCAUX = \"3.3\";"));
    assert!(ucf_text.contains("TIMESPEC TS_clk100 = PERIOD clk100 10 ns HIGH 50%;"));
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
    std::fs::write(dir.join("stub.tcl"), stub).unwrap();
    let out = run(Command::new("tclsh").arg("stub.tcl").current_dir(&dir));
    assert!(
        out.contains("TCL-OK files=refocus_atlys.v,constraints/atlys.ucf"),
        "{out}"
    );
    assert!(
        out.contains("steps=Synthesize - XST,Implement Design,Generate Programming File"),
        "{out}"
    );
    let mk = std::fs::read_to_string(dir.join("Makefile")).unwrap();
    assert!(mk.contains("\t$(XTCLSH) build.tcl"));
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
    let (_, _, v) = atlys_top();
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

/// The lane's 10:5 gearbox as exported Verilog (Icarus), pixel and 2× clocks with
/// aligned rising edges as from the PLL; OSERDES2/OBUFDS replaced by empty stubs
/// (their behaviour is the model's, tested above). Every word must come out as its
/// low half then its high half, at a fixed lag.
#[test]
fn serializer_gearbox_verilog_icarus() {
    if !have("iverilog") {
        return;
    }
    let dir = work_dir("gearbox_icarus");
    let mut lane = TmdsLane::default();
    lane.connect_all();
    let dut = dir.join("tmds_lane.v");
    std::fs::write(&dut, export(&lane, "tmds_lane", "// TMDS lane")).unwrap();
    let out = dir.join("halves.txt");
    let tb = format!(
        r#"`timescale 1ns/1ps
module OSERDES2(OQ, SHIFTOUT1, SHIFTOUT2, SHIFTOUT3, SHIFTOUT4, TQ, CLK0, CLK1, CLKDIV,
  D1, D2, D3, D4, IOCE, OCE, RST, SHIFTIN1, SHIFTIN2, SHIFTIN3, SHIFTIN4, T1, T2, T3, T4, TCE, TRAIN);
  parameter BYPASS_GCLK_FF = "FALSE"; parameter DATA_RATE_OQ = "DDR"; parameter DATA_RATE_OT = "DDR";
  parameter integer DATA_WIDTH = 2; parameter OUTPUT_MODE = "SINGLE_ENDED"; parameter SERDES_MODE = "NONE";
  parameter integer TRAIN_PATTERN = 0;
  output OQ, SHIFTOUT1, SHIFTOUT2, SHIFTOUT3, SHIFTOUT4, TQ;
  input CLK0, CLK1, CLKDIV, D1, D2, D3, D4, IOCE, OCE, RST, SHIFTIN1, SHIFTIN2, SHIFTIN3, SHIFTIN4, T1, T2, T3, T4, TCE, TRAIN;
  assign OQ = 1'b0; assign SHIFTOUT1 = 1'b0; assign SHIFTOUT2 = 1'b0; assign SHIFTOUT3 = 1'b0;
  assign SHIFTOUT4 = 1'b0; assign TQ = 1'b0;
endmodule
module OBUFDS(O, OB, I);
  parameter CAPACITANCE = "DONT_CARE"; parameter IOSTANDARD = "DEFAULT"; parameter SLEW = "SLOW";
  output O, OB; input I;
  assign O = I; assign OB = ~I;
endmodule
module tb;
  reg pclk = 1'b0, pclk2x = 1'b0, ioclk = 1'b0, strobe = 1'b0, rst = 1'b1;
  reg [9:0] word = 10'd0;
  wire out_p, out_n;
  wire [4:0] half;
  tmds_lane dut(.pclk(pclk), .pclk2x(pclk2x), .ioclk(ioclk), .strobe(strobe), .rst(rst),
                .word(word), .out_p(out_p), .out_n(out_n), .half(half));
  integer i, f;
  initial begin
    f = $fopen("{out}", "w");
    for (i = 0; i < 4000; i = i + 1) begin
      // one 2x period = 10 ns; pclk rises with every other pclk2x rising edge
      #5 pclk2x = 1'b1; if (i % 2 == 0) pclk = 1'b1;
      #1 $fwrite(f, "%0d %0d\n", i, half);
      if (i % 2 == 0) word = (word * 7 + 13) % 1024;
      if (i == 8) rst = 1'b0;
      #4 pclk2x = 1'b0; if (i % 2 == 1) pclk = 1'b0;
    end
    $fclose(f);
    $display("PASS gearbox dump");
    $finish;
  end
endmodule
"#,
        out = out.display()
    );
    let tbp = dir.join("tb_gearbox.v");
    std::fs::write(&tbp, tb).unwrap();
    run_iverilog(&dir, &[&tbp, &dut], "tb", "PASS gearbox dump");
    let halves: Vec<u16> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .map(|l| l.split(' ').nth(1).unwrap().parse().unwrap())
        .collect();
    // the word sequence the testbench applied (changed after every pclk rising edge)
    let mut words = vec![];
    let mut w = 0u32;
    for _ in 0..2000 {
        w = (w * 7 + 13) % 1024;
        words.push(w as u16);
    }
    let found = (0..2).find_map(|phase| {
        (0..8)
            .find(|&lag| {
                (20..1900).all(|j| {
                    let k = 2 * (j + lag) + phase;
                    (halves[k] | (halves[k + 1] << 5)) == words[j]
                })
            })
            .map(|lag| (phase, lag))
    });
    let (phase, lag) = found.expect("gearbox halves do not re-assemble into the words");
    eprintln!("gearbox (Icarus): phase {phase}, lag {lag} pixel clocks");
}
