//! The stack-core test harness shared by `stack_hw` (nearest) and
//! `stack_hw_linear`: a run through rust-hdl or exported Verilog, checked
//! against the reference stack (every view, the depth port, the latency).
#![allow(dead_code)]

use super::workdir;
use super::{test_frame, Lfsr};
use refocus_hdl::gen::stack::stack_verilog;
use refocus_hdl::hdl::stack::expected::{expected_view, reference_stack};
use refocus_hdl::hdl::stack::STACK_TOP;
use refocus_hdl::hdl::stack::{plan, StackHwConfig};
use refocus_hdl::reference::{Frame, Interp, Model};
use refocus_hdl::sim::rusthdl::run_stack_cfg;
use refocus_hdl::sim::stack::run_stack_verilog;
use refocus_hdl::sim::stimulus::{assemble, build, first_mismatch, StreamTiming};
use refocus_hdl::sim::tools::CxxEffort;
use refocus_hdl::sim::verilog_sim::Simulator;

pub fn cfg(
    m: usize,
    lenses: (usize, usize),
    c: usize,
    shifts: &[i64],
    model: Model,
    r: usize,
) -> StackHwConfig {
    StackHwConfig {
        m,
        lenses,
        channels: c,
        shifts: shifts.to_vec(),
        model,
        interp: Interp::Nearest,
        radius: r,
    }
}

/// Frames with flat patches (ties between slices) and texture.
pub fn patchy(w: usize, h: usize, c: usize, seed: u32) -> Frame {
    let mut r = Lfsr::new(seed);
    let cut = (w / 2, h / 3);
    Frame::from_fn(w, h, c, |x, y, _| {
        if x < cut.0 && y < cut.1 {
            77
        } else {
            (r.next() >> 24) as u8
        }
    })
}

#[derive(Clone, Copy, PartialEq)]
pub enum Eng {
    RustHdl,
    Verilog(Simulator),
}

/// One frame per entry of `views` (the view each shows), through `eng`, then
/// the checks: every output frame against the reference's view, the depth
/// port on every frame, and the documented latency. `effort`: Verilator's
/// C++ effort (default: by the run's length).
pub fn case(
    eng: Eng,
    cfg: &StackHwConfig,
    frames: &[Frame],
    views: &[u8],
    st: Option<StreamTiming>,
    effort: Option<CxxEffort>,
) -> Result<(), String> {
    let p = plan(cfg).map_err(|e| e.to_string())?;
    let t = &p.timing;
    let st = st.unwrap_or_else(|| {
        StreamTiming::tight(
            cfg.width(),
            cfg.height(),
            t.min_line_idle,
            t.min_frame_idle_lines,
        )
    });
    let stim = build(frames, views, &st);
    let drain = t.latency_cycles(st.line_period) + 2 * st.line_period;
    let out = match eng {
        Eng::RustHdl => run_stack_cfg(cfg, &stim, drain).map_err(|e| e.to_string())?,
        Eng::Verilog(sim) => {
            let dir = workdir(&format!(
                "stack_{}_{:?}_{}_{}_{}",
                sim.tool(),
                cfg.interp,
                cfg.m,
                cfg.shifts.len(),
                cfg.width()
            ));
            let effort = effort.unwrap_or(CxxEffort::for_cycles(stim.len() + drain));
            run_stack_verilog(sim, &dir, cfg, &stim, drain, effort).map_err(|e| e.to_string())?
        }
    };
    let px: Vec<_> = out.iter().map(|o| o.pixel).collect();
    let got = assemble(&px, cfg.width(), cfg.height(), cfg.channels)?;
    let expected: Vec<Frame> = frames
        .iter()
        .zip(views)
        .map(|(f, &v)| expected_view(cfg, f, v as usize).unwrap())
        .collect();
    if let Some(e) = first_mismatch(&expected, &got, "engine") {
        return Err(e);
    }
    // The depth port, every frame whatever its view.
    let n = cfg.width() * cfg.height();
    for (fi, f) in frames.iter().enumerate() {
        let want = reference_stack(cfg, f).unwrap().depth;
        for (i, o) in out[fi * n..(fi + 1) * n].iter().enumerate() {
            if o.depth != want.data[i] {
                return Err(format!(
                    "frame {fi} depth at pixel {i}: expected {}, got {}",
                    want.data[i], o.depth
                ));
            }
        }
    }
    // Documented latency.
    let lat = t.latency_cycles(st.line_period);
    let ins: Vec<usize> = stim
        .iter()
        .enumerate()
        .filter(|(_, c)| c.valid && c.sof)
        .map(|(i, _)| i)
        .collect();
    let outs: Vec<usize> = px.iter().filter(|p| p.sof).map(|p| p.cycle).collect();
    for (i, o) in ins.iter().zip(&outs) {
        if *o != i + lat {
            return Err(format!(
                "out_sof {} cycles after in_sof, documented {lat}",
                o - i
            ));
        }
    }
    Ok(())
}

pub fn seed() -> u32 {
    let s = std::env::var("STACK_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap()
                .subsec_nanos()
        });
    println!("seed {s} (rerun with STACK_SEED={s})");
    s
}

/// Frames for `views`: random, flat patches (ties), all-255, constant (every
/// measure 0: depth 0 everywhere), edge lenses, checkerboard.
pub fn frames_for(cfg: &StackHwConfig, n: usize, seed: u32) -> Vec<Frame> {
    let (w, h, c) = (cfg.width(), cfg.height(), cfg.channels);
    (0..n)
        .map(|i| match (i + seed as usize) % 6 {
            0 => patchy(w, h, c, seed + i as u32),
            1 => Frame::filled(w, h, c, 255),
            2 => Frame::filled(w, h, c, 90),
            k => test_frame(w, h, c, k + 1, seed + i as u32),
        })
        .collect()
}

/// Every view in turn (composite, depth, each slice), one frame each.
pub fn all_views(cfg: &StackHwConfig) -> Vec<u8> {
    (0..cfg.shifts.len() as u8 + 2).collect()
}

pub fn synth(cf: &StackHwConfig, name: &str) -> refocus_hdl::sim::yosys::Resources {
    let (v, _) = stack_verilog(cf).unwrap();
    refocus_hdl::sim::yosys::synth_xc6s(&v, STACK_TOP, &workdir(name), &[]).unwrap()
}
