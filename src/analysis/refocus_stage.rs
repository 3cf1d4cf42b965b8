//! `simulate`'s `refocus` stage over the hardware engines: one
//! [`RefocusCore`](crate::hdl::core::RefocusCore) for all the scene's shifts
//! (`shift_sel` picks one per frame); the raw frame (or what the engine's
//! `hdmi_in` stage received) is sent once per shift at the core's tightest
//! documented timing, so output frame `i` is the refocus at `shifts[i]`, and
//! is compared with the reference: latency, frame count and size, every pixel.

use super::inject_fault::Fault;
use super::simulate::say;
use super::simulate_report::{module_names, EngineRun, Mismatch, StageRuns};
use crate::error::Result;
use crate::gen::core::core_verilog;
use crate::hdl::core::{plan, CoreConfig};
use crate::reference::Frame;
use crate::scene::Stage;
use crate::sim::engine::{run_hw, Engine, Job};
use crate::sim::stimulus::{assemble, OutPixel, StreamTiming};
use std::path::Path;
use std::time::Instant;

/// The stage's runs, and per engine the frames its core produced (the input
/// of its HDMI stage).
pub struct RefocusOut {
    pub stage: StageRuns,
    pub produced: Vec<(Engine, Vec<Frame>)>,
}

/// Runs the refocus stage in every hardware engine of `hw`. `received`: per
/// engine, the frames its `hdmi_in` stage received (its input instead of `raw`).
#[allow(clippy::too_many_arguments)]
pub fn run_stage(
    hw: &[Engine],
    cfg: &CoreConfig,
    raw: &Frame,
    received: &[(Engine, Vec<Frame>)],
    expected: &[Frame],
    work: &Path,
    progress: bool,
    fault: Option<&Fault>,
) -> Result<RefocusOut> {
    let shifts = &cfg.shifts;
    let mut st_runs = StageRuns::default();
    let mut produced = vec![];
    let (v, _) = core_verilog(cfg)?;
    st_runs.modules.extend(module_names(&v));
    let (_, _, t) = plan(cfg)?;
    let st = StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        t.min_line_idle,
        t.min_frame_idle_lines,
    );
    let frames = vec![raw.clone(); shifts.len()];
    let sels: Vec<u8> = (0..shifts.len() as u8).collect();
    let job = Job::new(cfg, &frames, &sels, &st)?;
    let cycles = job.stim.len() + job.drain;
    for &e in hw {
        let mut run = EngineRun::start(Stage::Refocus, e, cycles)?;
        if run.skipped.is_some() {
            st_runs.runs.push(run);
            continue;
        }
        say(
            progress,
            &format!("refocus stage in {} ({cycles} cycles)", e.name()),
        );
        let own;
        let job = match received.iter().find(|(re, _)| *re == e) {
            Some((_, f)) => {
                own = Job::new(cfg, f, &sels, &st)?;
                &own
            }
            None => &job,
        };
        let t0 = Instant::now();
        let out = run_hw(e, cfg, job, &work.join(format!("{}_core", e.name())))?;
        run.time = t0.elapsed();
        st_runs.times.push((
            format!("refocus / {} ({cycles} cycles)", e.name()),
            run.time,
        ));
        let fault = Fault::on(fault, Stage::Refocus, e);
        let got = check_core(e, cfg, job, &out, expected, shifts, &mut run, fault);
        produced.push((e, got));
        st_runs.runs.push(run);
    }
    Ok(RefocusOut {
        stage: st_runs,
        produced,
    })
}

/// Compares a core's outputs with the reference: latency at every `in_sof`,
/// frame count and size, then every pixel. Returns the frames it produced
/// (the reference's where it produced none, so the HDMI stage can still run).
#[allow(clippy::too_many_arguments)]
fn check_core(
    e: Engine,
    cfg: &CoreConfig,
    job: &Job,
    out: &[OutPixel],
    expected: &[Frame],
    shifts: &[i64],
    run: &mut EngineRun,
    fault: Option<&Fault>,
) -> Vec<Frame> {
    let fail = |frame: usize, detail: String| Mismatch {
        stage: "refocus",
        engine: e.name(),
        frame,
        shift: shifts.get(frame).copied().unwrap_or(0),
        view: None,
        x: 0,
        y: 0,
        expected: 0,
        got: 0,
        detail,
    };
    run.exact = vec![false; expected.len()];
    if let Some(lat) = job.latency {
        let ins = job
            .stim
            .iter()
            .enumerate()
            .filter(|(_, i)| i.valid && i.sof)
            .map(|(c, _)| c);
        let outs = out.iter().filter(|p| p.sof).map(|p| p.cycle);
        for (fi, (i, o)) in ins.zip(outs).enumerate() {
            if o != i + lat {
                run.mismatch = Some(fail(
                    fi,
                    format!(
                        "came out {} cycles after its in_sof, documented latency is {lat}",
                        o as i64 - i as i64
                    ),
                ));
                return expected.to_vec();
            }
        }
    }
    let got = match assemble(out, cfg.width(), cfg.height(), cfg.channels) {
        Ok(mut g) => {
            if let Some(f) = fault {
                f.apply(&mut g);
            }
            g
        }
        Err(msg) => {
            run.mismatch = Some(fail(0, msg));
            return expected.to_vec();
        }
    };
    if got.len() != expected.len() {
        run.mismatch = Some(fail(
            got.len().min(expected.len()),
            format!("{} frames out, expected {}", got.len(), expected.len()),
        ));
        return expected.to_vec();
    }
    for (fi, (w, g)) in expected.iter().zip(&got).enumerate() {
        run.exact[fi] = true;
        if let Some((x, y)) = first_diff(w, g) {
            run.exact[fi] = false;
            if run.mismatch.is_none() {
                run.mismatch = Some(Mismatch {
                    x,
                    y,
                    expected: w.packed(x, y),
                    got: g.packed(x, y),
                    ..fail(fi, String::new())
                });
            }
        }
    }
    got
}

/// The first pixel (row by row) where two frames of one size differ.
pub fn first_diff(want: &Frame, got: &Frame) -> Option<(usize, usize)> {
    (0..want.height)
        .flat_map(|y| (0..want.width).map(move |x| (x, y)))
        .find(|&(x, y)| want.packed(x, y) != got.packed(x, y))
}
