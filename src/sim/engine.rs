//! One entry point for every engine that can compute a refocused stream: the
//! software reference, rust-hdl's simulator, and exported Verilog in Verilator
//! or Icarus — so tests, `simulate` and `tradeoff` compare them the same way.

use super::rusthdl::run_core;
use super::stimulus::{assemble, build, first_mismatch, InCycle, OutPixel, StreamTiming};
use super::verilog_sim::{run_stream, Dut, Simulator};
use crate::error::{Error, Result};
use crate::gen::core::{core_verilog, CORE_TOP};
use crate::hdl::core::{CoreConfig, RefocusCore};
use crate::reference::linear::refocus_interp;
use crate::reference::Frame;
use rust_hdl::prelude::*;
use std::path::Path;
use std::str::FromStr;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Engine {
    Reference,
    RustHdl,
    Verilator,
    Icarus,
}

impl Engine {
    pub fn name(&self) -> &'static str {
        match self {
            Engine::Reference => "reference",
            Engine::RustHdl => "rusthdl",
            Engine::Verilator => "verilator",
            Engine::Icarus => "iverilog",
        }
    }
    /// The external tool the engine needs, if any.
    pub fn tool(&self) -> Option<&'static str> {
        match self {
            Engine::Verilator => Some("verilator"),
            Engine::Icarus => Some("iverilog"),
            _ => None,
        }
    }
}

impl FromStr for Engine {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "reference" => Ok(Engine::Reference),
            "rusthdl" => Ok(Engine::RustHdl),
            "verilator" => Ok(Engine::Verilator),
            "iverilog" | "icarus" => Ok(Engine::Icarus),
            _ => Err(format!(
                "unknown engine '{s}' (reference, rusthdl, verilator, iverilog)"
            )),
        }
    }
}

/// A stimulus with what it should produce.
pub struct Job {
    pub stim: Vec<InCycle>,
    pub drain: usize,
    /// Outputs before this cycle are ignored (a reset came after them).
    pub valid_from: usize,
    /// Frames the stream should produce (reference), in order.
    pub expected: Vec<Frame>,
    /// Cycles from each input `in_sof` to its `out_sof`, when the input is
    /// regular (the core's documented latency); `None` to not check.
    pub latency: Option<usize>,
}

impl Job {
    /// `frames[i]` refocused at `cfg.shifts[sels[i]]`, laid out with `timing`.
    pub fn new(
        cfg: &CoreConfig,
        frames: &[Frame],
        sels: &[u8],
        timing: &StreamTiming,
    ) -> Result<Self> {
        let (_, _, t) = crate::hdl::core::plan(cfg)?;
        let expected = frames
            .iter()
            .zip(sels)
            .map(|(f, &s)| {
                let a = cfg.shifts[s as usize];
                refocus_interp(f, cfg.m, a, cfg.model, cfg.interp, cfg.anchor)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Job {
            stim: build(frames, sels, timing),
            drain: t.latency_cycles(timing.line_period) + 2 * timing.line_period,
            valid_from: 0,
            expected,
            latency: timing
                .extra_idle
                .is_empty()
                .then(|| t.latency_cycles(timing.line_period)),
        })
    }
}

/// Runs the job's stimulus through a hardware engine and returns its outputs.
pub fn run_hw(
    engine: Engine,
    cfg: &CoreConfig,
    job: &Job,
    workdir: &Path,
) -> Result<Vec<OutPixel>> {
    match engine {
        Engine::RustHdl => {
            if cfg.channels == 3 {
                let mut core = RefocusCore::<24>::new(cfg)?;
                core.connect_all();
                run_core(&mut core, &job.stim, job.drain)
            } else {
                let mut core = RefocusCore::<8>::new(cfg)?;
                core.connect_all();
                run_core(&mut core, &job.stim, job.drain)
            }
        }
        Engine::Verilator | Engine::Icarus => {
            let sim = if engine == Engine::Verilator {
                Simulator::Verilator
            } else {
                Simulator::Icarus
            };
            let (v, _) = core_verilog(cfg)?;
            let dut = Dut {
                verilog: &v,
                top: CORE_TOP,
                dw: 8 * cfg.channels,
                multi: cfg.shifts.len() > 1,
            };
            run_stream(sim, workdir, &dut, &job.stim, job.drain)
        }
        Engine::Reference => Err(Error::usage("the reference is not a hardware engine")),
    }
}

/// Runs the job through `engine` and compares every pixel with the reference;
/// `Ok(None)` when bit-exact, `Ok(Some(first mismatch))` otherwise.
pub fn check(
    engine: Engine,
    cfg: &CoreConfig,
    job: &Job,
    workdir: &Path,
) -> Result<Option<String>> {
    if engine == Engine::Reference {
        return Ok(None);
    }
    let mut out = run_hw(engine, cfg, job, workdir)?;
    out.retain(|p| p.cycle >= job.valid_from);
    if let Some(lat) = job.latency {
        let ins = job
            .stim
            .iter()
            .enumerate()
            .filter(|(c, i)| *c >= job.valid_from && i.valid && i.sof)
            .map(|(c, _)| c);
        let outs = out.iter().filter(|p| p.sof).map(|p| p.cycle);
        for (fi, (i, o)) in ins.zip(outs).enumerate() {
            if o != i + lat {
                return Ok(Some(format!(
                    "{}: frame {fi} came out {} cycles after its in_sof, documented latency is {lat}",
                    engine.name(),
                    o as i64 - i as i64
                )));
            }
        }
    }
    let got = match assemble(&out, cfg.width(), cfg.height(), cfg.channels) {
        Ok(g) => g,
        Err(e) => return Ok(Some(format!("{}: {e}", engine.name()))),
    };
    Ok(first_mismatch(&job.expected, &got, engine.name()))
}
