//! TMDS encoder (SPEC §5) against an independent DVI 1.0 encoder and decoder
//! (`reference::tmds`), in rust-hdl, Icarus and Verilator.

mod common;

use common::hdmi::*;
use refocus_hdl::reference::tmds::{self as swtmds, Decoded, TmdsEncoder as SwEnc};
use rust_hdl::prelude::*;
#[allow(unused_imports)]
use std::path::{Path, PathBuf};
#[allow(unused_imports)]
use std::process::Command;

use refocus_hdl::hdl::video::tmds::{tmds_header, TmdsEncoder, TMDS_LATENCY};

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
