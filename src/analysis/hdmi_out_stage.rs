//! `simulate`'s `hdmi` stage over every engine: the
//! [`HdmiStage`](super::hdmi_stage::HdmiStage) (video timing + three TMDS
//! encoders) for the frame size, fed one frame per shift from a frame buffer
//! holding what the engine's core produced (the reference's frames for the
//! reference, the raw frame when `refocus` is not listed); its lanes are
//! compared with the software twin symbol by symbol and decoded back into
//! frames with the software decoder.

use super::hdmi_stage::{self, stage_mode, HDMI_TOP};
use super::hdmi_stage_check;
use super::simulate::say;
use super::simulate_report::{module_names, EngineRun, Mismatch, StageRuns};
use crate::error::Result;
use crate::reference::video_timing::VideoMode;
use crate::reference::Frame;
use crate::scene::Stage;
use crate::sim::engine::Engine;
use crate::sim::verilog_sim::Simulator;
use std::path::Path;
use std::time::Instant;

/// What the stage is fed.
pub struct HdmiInput<'a> {
    /// The reference's frames (one per shift).
    pub expected: &'a [Frame],
    /// Per hardware engine, its refocus stage's frames (`None`: the refocus
    /// stage is not listed, every engine sends `expected`).
    pub produced: Option<&'a [(Engine, Vec<Frame>)]>,
    pub shifts: &'a [i64],
    pub channels: usize,
}

/// Runs the HDMI stage in every engine of `engines`.
pub fn run_stage(
    engines: &[Engine],
    input: &HdmiInput,
    work: &Path,
    progress: bool,
) -> Result<StageRuns> {
    let expected = input.expected;
    let (w, h) = (expected[0].width, expected[0].height);
    let mode = stage_mode(w, h)?;
    let n = input.shifts.len();
    let cycles = hdmi_stage::run_cycles(&mode, n);
    let want = hdmi_stage_check::expected_symbols(expected, &mode, cycles);
    let mut out = StageRuns::default();
    for &e in engines {
        let mut run = EngineRun::start(Stage::Hdmi, e, cycles)?;
        if run.skipped.is_some() {
            out.runs.push(run);
            continue;
        }
        // What this engine's frame buffer holds: its own core's output.
        let frames: Vec<Frame> = match input.produced {
            Some(p) if e != Engine::Reference => match p.iter().find(|(pe, _)| *pe == e) {
                Some((_, f)) => f.clone(),
                None => continue, // its refocus stage was skipped
            },
            _ => expected.to_vec(),
        };
        say(
            progress,
            &format!("hdmi stage in {} ({cycles} cycles)", e.name()),
        );
        let t0 = Instant::now();
        let got: Vec<[u16; 3]> = match e {
            Engine::Reference => want.iter().map(|w| w.unwrap_or([0; 3])).collect(),
            Engine::RustHdl => hdmi_stage::run_rusthdl(&frames, &mode, cycles)?,
            Engine::Verilator | Engine::Icarus => {
                let sim = if e == Engine::Verilator {
                    Simulator::Verilator
                } else {
                    Simulator::Icarus
                };
                hdmi_stage::run_verilog(
                    sim,
                    &work.join(format!("{}_hdmi", e.name())),
                    &frames,
                    &mode,
                    cycles,
                )?
            }
        };
        run.time = t0.elapsed();
        if e != Engine::Reference && !out.modules.iter().any(|m| m == HDMI_TOP) {
            out.modules
                .extend(module_names(&hdmi_stage::stage_verilog(&mode)?));
        }
        out.times.push((
            if e == Engine::Reference {
                "hdmi / reference (software timing + TMDS encoder)".to_string()
            } else {
                format!("hdmi / {} ({cycles} cycles)", e.name())
            },
            run.time,
        ));
        check_hdmi(
            &got,
            &want,
            &mode,
            expected,
            input.shifts,
            input.channels,
            &mut run,
        );
        out.runs.push(run);
    }
    Ok(out)
}

/// Compares an HDMI run with the software twin symbol by symbol, then decodes
/// every frame and compares it with the reference's refocused frame.
fn check_hdmi(
    got: &[[u16; 3]],
    want: &[Option<[u16; 3]>],
    mode: &VideoMode,
    expected: &[Frame],
    shifts: &[i64],
    channels: usize,
    run: &mut EngineRun,
) {
    let base = Mismatch {
        stage: "hdmi",
        engine: run.engine,
        frame: 0,
        shift: shifts.first().copied().unwrap_or(0),
        view: None,
        x: 0,
        y: 0,
        expected: 0,
        got: 0,
        detail: String::new(),
    };
    run.exact = vec![false; expected.len()];
    let symbol_error = hdmi_stage_check::first_symbol_mismatch(got, want, mode);
    for (fi, w) in expected.iter().enumerate() {
        let here = Mismatch {
            frame: fi,
            shift: shifts[fi],
            ..base.clone()
        };
        match hdmi_stage_check::decode_frame(got, mode, fi, channels) {
            Err(msg) => {
                if run.mismatch.is_none() {
                    run.mismatch = Some(Mismatch {
                        detail: msg,
                        ..here
                    });
                }
            }
            Ok(d) => {
                run.exact[fi] = true;
                if let Some((x, y)) = super::refocus_stage::first_diff(w, &d) {
                    run.exact[fi] = false;
                    if run.mismatch.is_none() {
                        run.mismatch = Some(Mismatch {
                            x,
                            y,
                            expected: w.packed(x, y),
                            got: d.packed(x, y),
                            detail: "decoded from the TMDS lanes".into(),
                            ..here.clone()
                        });
                    }
                }
            }
        }
    }
    if run.mismatch.is_none() {
        if let Some(msg) = symbol_error {
            run.exact.iter_mut().for_each(|x| *x = false);
            run.mismatch = Some(Mismatch {
                detail: format!("TMDS symbols differ from the software encoder: {msg}"),
                ..base
            });
        }
    }
}
