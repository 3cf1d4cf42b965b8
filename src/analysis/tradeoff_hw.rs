//! The hardware measurements of `tradeoff`: the reduced core in rust-hdl or
//! Verilator (cycles per second), one whole 720p frame in Verilator, and the
//! configuration each (model, interpolation) row is generated for.

use super::tradeoff::{median, noise_frame, Options, HD720_FRAME_CYCLES};
use crate::error::{Error, Result};
use crate::hdl::core::{plan, CoreConfig};
use crate::reference::{Frame, Interp, Model};
use crate::scene::Scene;
use crate::sim::engine::{run_hw, Engine, Job};
use crate::sim::stimulus::{assemble, first_mismatch, StreamTiming};
use crate::sim::tools;
use std::path::Path;
use std::time::Instant;

/// The full-size core of one row, or why there is none: `refocus_core` has no
/// `interp` parameter yet, so a linear row is refused here by name (the linhw
/// branch adds it; then this passes `interp` through).
pub fn hw_config(opt: &Options, model: Model, interp: Interp) -> Result<CoreConfig> {
    check_hw(model, interp)?;
    Ok(opt.core_config(model))
}

/// The reduced core of one row (see [`hw_config`]).
pub fn hw_small_config(opt: &Options, model: Model, interp: Interp) -> Result<CoreConfig> {
    check_hw(model, interp)?;
    Ok(opt.small_config(model))
}

fn check_hw(model: Model, interp: Interp) -> Result<()> {
    if model == Model::Float {
        return Err(Error::usage(
            "model float has no hardware (it is the yardstick)",
        ));
    }
    if interp != Interp::Nearest {
        return Err(Error::usage(format!(
            "the refocusing core (refocus_core) does not support --interp {interp} yet"
        )));
    }
    Ok(())
}

/// The reduced core in `engine` on a noise frame at tight timing: cycles per
/// second of the whole run, and any mismatch with the reference.
pub fn run_small(engine: Engine, cfg: &CoreConfig, dir: &Path) -> Result<(f64, Vec<String>)> {
    let (_, _, t) = plan(cfg)?;
    let st = StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        t.min_line_idle,
        t.min_frame_idle_lines,
    );
    let f = noise_frame(cfg.width(), cfg.height(), cfg.channels);
    let job = Job::new(cfg, &[f], &[0], &st)?;
    let cycles = job.stim.len() + job.drain;
    let t0 = Instant::now();
    let out = run_hw(engine, cfg, &job, dir)?;
    let secs = t0.elapsed().as_secs_f64();
    let mm = match assemble(&out, cfg.width(), cfg.height(), cfg.channels) {
        Ok(g) => first_mismatch(&job.expected, &g, engine.name()),
        Err(e) => Some(format!("{}: {e}", engine.name())),
    };
    Ok((cycles as f64 / secs, mm.into_iter().collect()))
}

/// The reduced core's stream in Verilator (quick mode): build time, seconds per
/// 720p frame (median of 3 runs of the built binary, scaled by cycles), mismatches.
pub fn verilator_small(small: &CoreConfig, dir: &Path) -> Result<(f64, f64, Vec<String>)> {
    let t0 = Instant::now();
    let (hz, mm) = run_small(Engine::Verilator, small, dir)?;
    let total = t0.elapsed().as_secs_f64();
    let cycles = total * hz;
    let mut runs = vec![];
    for _ in 0..3 {
        let t0 = Instant::now();
        tools::run(&mut std::process::Command::new("./obj/Vstream_tb"), dir)?;
        runs.push(t0.elapsed().as_secs_f64());
    }
    let run = median(runs);
    Ok((
        (total - run).max(0.0),
        HD720_FRAME_CYCLES as f64 * run / cycles,
        mm,
    ))
}

/// One whole 720p frame through the full core in Verilator: build time, run
/// time (median of 3 runs of the built binary), mismatches.
pub fn verilator_full_frame(
    cfg: &CoreConfig,
    sc: &Scene,
    scene_frame: &Frame,
    dir: &Path,
) -> Result<(f64, f64, Vec<String>)> {
    let f = if (
        scene_frame.width,
        scene_frame.height,
        scene_frame.channels,
        sc.camera.m,
    ) == (cfg.width(), cfg.height(), cfg.channels, cfg.m)
    {
        scene_frame.clone()
    } else {
        noise_frame(cfg.width(), cfg.height(), cfg.channels)
    };
    let job = Job::new(cfg, &[f], &[0], &StreamTiming::hd720())?;
    let t0 = Instant::now();
    let out = run_hw(Engine::Verilator, cfg, &job, dir)?;
    let first = t0.elapsed().as_secs_f64();
    let mm = match assemble(&out, cfg.width(), cfg.height(), cfg.channels) {
        Ok(g) => first_mismatch(&job.expected, &g, "verilator"),
        Err(e) => Some(format!("verilator: {e}")),
    };
    let mut runs = vec![];
    for _ in 0..3 {
        let t0 = Instant::now();
        tools::run(&mut std::process::Command::new("./obj/Vstream_tb"), dir)?;
        runs.push(t0.elapsed().as_secs_f64());
    }
    let run = median(runs);
    Ok(((first - run).max(0.0), run, mm.into_iter().collect()))
}
