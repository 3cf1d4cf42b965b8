//! How each column of the `tradeoff` table was measured (the report's method
//! list), from the options and inputs actually used.

use super::tradeoff::{Options, HD720_FRAME_CYCLES, HD720_LINE, PIXEL_CLOCK_HZ, SWEEP, SWEEP_FAR};
use super::tradeoff_sw::{sweep_period, Inputs};
use crate::reference::{Interp, Model};

pub fn method(opt: &Options, inp: &Inputs) -> Vec<String> {
    let frame = inp.frame();
    let interp = opt.interps.first().copied().unwrap_or(Interp::Nearest);
    let hw_cfg = if opt.quick {
        opt.small_config(Model::Exact, interp)
    } else {
        opt.core_config(Model::Exact, interp)
    };
    let small = opt.small_config(Model::Exact, interp);
    let reps = inp.reps;
    let mut method = vec![
        format!(
            "Accuracy: against `float` of the same interpolation (nearest `S/m²`, linear `T/4m⁴`) at a' = {} on the rendered scene ({} x {} x {}) and on a uniform noise frame of the same size; \
             PSNR vs truth: each layer with an integer shift refocused at its own shift, on its truth mask, pooled (the truth is SPEC §7's, the nearest filtering of the texture, for both interpolations).",
            opt.shift, frame.width, frame.height, frame.channels
        ),
        format!(
            "Latency: `CoreTiming::latency_cycles({HD720_LINE})` (input pixel to the same output pixel) of the {} x {}-lens core; µs at {} MHz.",
            opt.lenses.0, opt.lenses.1, PIXEL_CLOCK_HZ / 1e6
        ),
        "Times are CPU time, not wall clock (the machine is shared): the measuring thread's (`CLOCK_THREAD_CPUTIME_ID`) for in-process work, \
         the waited-for child processes' (`getrusage(RUSAGE_CHILDREN)`, user + system) for Verilator.".into(),
        format!("Reference: `reference::refocus_interp` on the scene frame, release build, one thread, median of {reps} runs."),
        format!(
            "rust-hdl: the core simulated on {} x {} lenses ({} x {} pixels, tight timing; includes building the simulation model), cycles per CPU second, scaled to {HD720_FRAME_CYCLES} cycles per 720p frame.",
            small.lenses.0, small.lenses.1, small.width(), small.height()
        ),
    ];
    if opt.quick {
        method.push(format!(
            "Verilator (quick): the {} x {}-lens core's stream, median of 3 runs of the built binary, scaled by cycles to one 720p frame; Yosys on the same small core.",
            small.lenses.0, small.lenses.1
        ));
    } else {
        method.push(format!(
            "Verilator: the full {} x {}-lens core, one whole 720p frame ({HD720_FRAME_CYCLES} cycles + drain) of the scene frame; \
             run time = median of 3 runs of the built binary (reads the stimulus file, writes every output pixel); build time (CPU, `make -j 2`) in the CSV.",
            opt.lenses.0, opt.lenses.1
        ));
    }
    if opt.yosys_interps.len() < opt.interps.len() {
        let names: Vec<String> = opt.yosys_interps.iter().map(|i| i.to_string()).collect();
        method.push(format!(
            "Yosys ran on the {} rows only (the others' LUT..LUT levels are n/a).",
            names.join(", ")
        ));
    }
    method.push(format!(
        "Logic: Yosys `synth_xilinx -flatten -family xc6s` of the exported `refocus_core` for {} x {} lenses; LUT levels = most LUTs between two registers.",
        hw_cfg.lenses.0, hw_cfg.lenses.1
    ));
    let sw = &inp.sweep_scene.camera;
    method.push(format!(
        "Focus sweep: a {} x {} mono one-layer scene, checker of period {} in focus at a' = {}, refocused at a' = {}..={} (float rows: their 8-bit rounding, = exact); \
         sharpness = gradient energy (mean squared neighbour difference) inside the clamp-free border (`analysis::focus_sweep`); \
         peak = sharpest shift; contrast = sharpness at a' = {} over the largest at shifts ≥ {SWEEP_FAR} away.",
        sw.m * sw.lenses.0,
        sw.m * sw.lenses.1,
        sweep_period(opt.m),
        opt.shift,
        opt.shift - SWEEP,
        opt.shift + SWEEP,
        opt.shift
    ));
    method.push(
        "Every hardware run (rust-hdl, Verilator) was compared with the reference bit for bit."
            .into(),
    );
    method
}
