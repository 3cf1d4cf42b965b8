//! The hardware measurements of `tradeoff`: the configuration each (model,
//! interpolation) row is generated for, the reduced core in rust-hdl or
//! Verilator (cycles per CPU second), one whole 720p frame in Verilator, and
//! Yosys. Times are CPU time ([`cpu_time`](super::cpu_time)): this thread's for
//! rust-hdl, the waited-for children's for Verilator (its build runs `make -j 2`,
//! so build CPU time can exceed the wall time).

use super::cpu_time::CpuClock;
use super::progress::Progress;
use super::tradeoff::{Options, Row, HD720_FRAME_CYCLES};
use super::tradeoff_sw::{median, noise_frame};
use crate::error::{Error, Result};
use crate::gen::core::{core_verilog, CORE_TOP};
use crate::hdl::core::{plan, CoreConfig};
use crate::reference::{Frame, Interp, Model};
use crate::scene::Scene;
use crate::sim::engine::{run_hw, Engine, Job};
use crate::sim::stimulus::{assemble, first_mismatch, StreamTiming};
use crate::sim::tools;
use crate::sim::yosys::synth_xc6s;
use std::path::Path;

/// The full-size core of one row, or why it has none (`float` is the yardstick;
/// `Options::hw_models` may leave a model out).
pub fn hw_config(opt: &Options, model: Model, interp: Interp) -> Result<CoreConfig> {
    check_hw(opt, model)?;
    let cfg = opt.core_config(model, interp);
    plan(&cfg)?;
    Ok(cfg)
}

/// The reduced core of one row (see [`hw_config`]).
pub fn hw_small_config(opt: &Options, model: Model, interp: Interp) -> Result<CoreConfig> {
    check_hw(opt, model)?;
    let cfg = opt.small_config(model, interp);
    plan(&cfg)?;
    Ok(cfg)
}

fn check_hw(opt: &Options, model: Model) -> Result<()> {
    if model == Model::Float {
        return Err(Error::usage(
            "model float has no hardware (it is the yardstick)",
        ));
    }
    match &opt.hw_models {
        Some(ms) if !ms.contains(&model) => Err(Error::usage(format!(
            "hardware not measured for {model} in this run (measured: {})",
            if ms.is_empty() {
                "none".to_string()
            } else {
                ms.iter()
                    .map(|m| m.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        ))),
        _ => Ok(()),
    }
}

/// Which tools the hardware columns use.
#[derive(Clone, Copy, Debug)]
pub struct Tools {
    pub yosys: bool,
    pub verilator: bool,
}

/// The cores of one row: the reduced one (rust-hdl; every tool with `quick`),
/// and the one Verilator and Yosys measure (`None`: too big for the device, or
/// no hardware for this row).
fn cores(opt: &Options, v: Model, interp: Interp) -> Option<(CoreConfig, Option<CoreConfig>)> {
    let small = hw_small_config(opt, v, interp).ok()?;
    let big = if opt.quick {
        Some(small.clone())
    } else {
        hw_config(opt, v, interp).ok()
    };
    Some((small, big))
}

/// Progress steps [`measure_row`] takes for one row.
pub fn steps(opt: &Options, v: Model, interp: Interp, tools: Tools) -> usize {
    match cores(opt, v, interp) {
        None => 0,
        Some((_, None)) => 1,
        Some((_, Some(_))) => {
            1 + tools.verilator as usize
                + (tools.yosys && opt.yosys_interps.contains(&interp)) as usize
        }
    }
}

/// Fills `row`'s rust-hdl, Verilator and Yosys columns (whichever tools are
/// there); a row without hardware (`float`) is left as it is. A core too big
/// for the device still runs in rust-hdl on the reduced core; its full-size
/// columns stay empty (the row's note says why).
pub fn measure_row(
    opt: &Options,
    sc: &Scene,
    frame: &Frame,
    tools: Tools,
    row: &mut Row,
    pr: &mut Progress,
) -> Result<()> {
    let (v, interp) = (row.model, row.interp);
    let Some((small, big)) = cores(opt, v, interp) else {
        return Ok(());
    };
    let tag = tag(v, interp);
    pr.start(&format!(
        "{v} {interp}: rust-hdl on {} x {} lenses",
        small.lenses.0, small.lenses.1
    ));
    let (cycles, cpu, mm) = run_small(
        Engine::RustHdl,
        &small,
        &opt.work.join(format!("{tag}_rusthdl")),
    )?;
    row.rusthdl_hz = Some(cycles as f64 / cpu);
    row.mismatches.extend(mm);
    let Some(big) = big else {
        return Ok(());
    };
    if tools.verilator {
        pr.start(&format!("{v} {interp}: Verilator"));
        let dir = opt.work.join(format!("{tag}_verilator"));
        let (build, run, mm) = if opt.quick {
            verilator_small(&small, &dir)?
        } else {
            verilator_full_frame(&big, sc, frame, &dir)?
        };
        row.verilator_build_s = Some(build);
        row.verilator_s = Some(run);
        row.mismatches.extend(mm);
    }
    if tools.yosys && opt.yosys_interps.contains(&interp) {
        pr.start(&format!("{v} {interp}: Yosys synth_xilinx xc6s"));
        let (verilog, _) = core_verilog(&big)?;
        row.resources = Some(synth_xc6s(
            &verilog,
            CORE_TOP,
            &opt.work.join(format!("{tag}_yosys")),
            &[],
        )?);
    }
    Ok(())
}

fn tag(v: Model, interp: Interp) -> String {
    match v {
        Model::Lut { frac_bits } => format!("lut{frac_bits}_{interp}"),
        _ => format!("exact_{interp}"),
    }
}

/// The reduced core in `engine` on a noise frame at tight timing: the cycles
/// simulated, the CPU seconds of the whole run (this thread + children: for
/// Verilator that includes the build), and any mismatch with the reference.
pub fn run_small(
    engine: Engine,
    cfg: &CoreConfig,
    dir: &Path,
) -> Result<(usize, f64, Vec<String>)> {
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
    let c = CpuClock::start();
    let out = run_hw(engine, cfg, &job, dir)?;
    let cpu = c.thread() + c.children();
    let mm = match assemble(&out, cfg.width(), cfg.height(), cfg.channels) {
        Ok(g) => first_mismatch(&job.expected, &g, engine.name()),
        Err(e) => Some(format!("{}: {e}", engine.name())),
    };
    Ok((cycles, cpu, mm.into_iter().collect()))
}

/// CPU seconds of the built Verilator binary in `dir`: median of 3 runs.
fn time_binary(dir: &Path) -> Result<f64> {
    let mut runs = vec![];
    for _ in 0..3 {
        let c = CpuClock::start();
        tools::run(&mut std::process::Command::new("./obj/Vstream_tb"), dir)?;
        runs.push(c.children());
    }
    Ok(median(runs))
}

/// The reduced core's stream in Verilator (quick mode): build CPU seconds, CPU
/// seconds per 720p frame (median of 3 runs of the built binary, scaled by
/// cycles), mismatches.
pub fn verilator_small(small: &CoreConfig, dir: &Path) -> Result<(f64, f64, Vec<String>)> {
    let (cycles, total, mm) = run_small(Engine::Verilator, small, dir)?;
    let run = time_binary(dir)?;
    Ok((
        (total - run).max(0.0),
        HD720_FRAME_CYCLES as f64 * run / cycles as f64,
        mm,
    ))
}

/// One whole 720p frame through the full core in Verilator: build CPU seconds,
/// run CPU seconds (median of 3 runs of the built binary), mismatches.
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
    let c = CpuClock::start();
    let out = run_hw(Engine::Verilator, cfg, &job, dir)?;
    let first = c.thread() + c.children();
    let mm = match assemble(&out, cfg.width(), cfg.height(), cfg.channels) {
        Ok(g) => first_mismatch(&job.expected, &g, "verilator"),
        Err(e) => Some(format!("verilator: {e}")),
    };
    let run = time_binary(dir)?;
    Ok(((first - run).max(0.0), run, mm.into_iter().collect()))
}
