//! `refocus-hdl tradeoff`: what each arithmetic choice (`lut` with `F` fraction
//! bits, `exact`) and each interpolation (nearest, SPEC §2; linear, SPEC §9)
//! costs in accuracy, time and logic.
//!
//! For every variant (model × interpolation):
//!
//! - **accuracy** against `float` (the real mean `S/m²`) at the configured shift,
//!   on a realistic frame (the rendered scene: the built-in default scene unless
//!   another is given) and on a uniform noise frame of the same size: max and mean
//!   absolute error and PSNR; and PSNR against the scene's ground truth, pooled
//!   over every layer with an integer shift, each refocused at its own shift, on
//!   its truth mask;
//! - **time**: the core's latency in pixel clocks (`CoreTiming` at the 720p line
//!   period of 1650 cycles); the software reference per frame (release build,
//!   median of repeated runs on the scene frame); rust-hdl's simulation, measured
//!   on a reduced core (same `m`, shift, model and interpolation, fewer lenses)
//!   in cycles per second and scaled to the 1,237,500 cycles of one 720p frame;
//!   Verilator on the full configuration, one whole 720p frame
//!   (`StreamTiming::hd720`), build once, the run timed separately (median of
//!   repeated runs of the built binary, which reads the stimulus file and writes
//!   every output pixel). Every time is CPU time ([`cpu_time`](super::cpu_time)),
//!   so a loaded machine inflates it less than wall clock would;
//! - **logic**: Yosys `synth_xilinx -family xc6s` of the exported core (LUT, FF,
//!   RAMB16, RAMB8, DSP48A1, LUT levels between registers);
//! - **focus**: a focus sweep ([`focus_sweep`](super::focus_sweep)) of a rendered
//!   one-layer scene (checker of period `⌈3m/2⌉` in focus at the configured
//!   shift, mono) over `a' ± 6`: the sharpest shift and the in-focus/far contrast
//!   (shifts ≥ 3 away).
//!
//! Linear rows are measured against linear `float` (`T/4m⁴`) and the same scene
//! truth, on the linear core (`CoreConfig::interp`). Every hardware run is also
//! compared with the reference bit for bit.
//!
//! The work is split by job: [`tradeoff_sw`](super::tradeoff_sw) (frames,
//! accuracy, reference time, focus sweep), [`tradeoff_hw`](super::tradeoff_hw)
//! (rust-hdl, Verilator, Yosys), [`tradeoff_method`](super::tradeoff_method)
//! (how each column was measured), [`tradeoff_report`](super::tradeoff_report)
//! and [`plot`](super::plot) (the files).
//!
//! `quick` (for tests) measures fewer variants and puts the hardware on a small
//! core (Verilator then runs that core's stream and is scaled by cycles too).

use super::focus_sweep::FocusSweep;
use super::metrics::ErrorStats;
use super::progress::Progress;
use super::tradeoff_hw::{self, Tools};
use super::tradeoff_method;
use super::tradeoff_sw::{self, Inputs};
use crate::error::{Error, Result};
use crate::hdl::core::{plan, CoreConfig};
use crate::reference::{self, Anchor, Interp, Model};
use crate::scene::{self, Scene};
use crate::sim::tools;
use crate::sim::yosys::Resources;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Cycles of one 720p60 frame (1650 × 750, from the video-mode catalogue).
pub const HD720_FRAME_CYCLES: usize =
    crate::reference::video_timing::VideoMode::CEA_720P60.frame_cycles() as usize;
/// Line period of 720p60, for the latency in pixel clocks.
pub const HD720_LINE: usize =
    crate::reference::video_timing::VideoMode::CEA_720P60.h_total() as usize;
/// The 720p60 pixel clock, for latencies in µs.
pub const PIXEL_CLOCK_HZ: f64 = 74.25e6;
/// Focus sweep: shifts `a' − SWEEP..=a' + SWEEP`, contrast against shifts this far.
pub const SWEEP: i64 = 6;
pub const SWEEP_FAR: i64 = 3;

/// What to measure.
#[derive(Clone, Debug)]
pub struct Options {
    pub m: usize,
    pub lenses: (usize, usize),
    pub channels: usize,
    pub shift: i64,
    /// The realistic frame's scene (`None`: the built-in default scene).
    pub scene: Option<PathBuf>,
    pub variants: Vec<Model>,
    /// Interpolations measured (every variant under each).
    pub interps: Vec<Interp>,
    /// The models whose rows get hardware columns (`None`: every one but float).
    pub hw_models: Option<Vec<Model>>,
    /// The interpolations whose cores Yosys synthesises (the slowest tool:
    /// `quick` leaves linear out, whose synthesis tests/core_verilog.rs checks).
    pub yosys_interps: Vec<Interp>,
    /// Which view stays in place (SPEC §2), for every row.
    pub anchor: Anchor,
    pub quick: bool,
    pub work: PathBuf,
    pub progress: bool,
}

impl Options {
    /// The paper's configuration, every variant (`float` as the yardstick row,
    /// `lut` F = 0..=8, `exact`).
    pub fn paper() -> Self {
        let mut variants = vec![Model::Float];
        variants.extend((0..=8).map(|f| Model::Lut { frac_bits: f }));
        variants.push(Model::Exact);
        Options {
            m: 6,
            lenses: (190, 120),
            channels: 3,
            shift: 4,
            scene: None,
            variants,
            interps: vec![Interp::Nearest, Interp::Linear],
            hw_models: None,
            yosys_interps: vec![Interp::Nearest, Interp::Linear],
            anchor: Anchor::Centre,
            quick: false,
            work: std::env::temp_dir().join("refocus-hdl-tradeoff"),
            progress: true,
        }
    }
    /// Fewer variants, hardware for `lut F=4` and `exact` only, Yosys for
    /// nearest only, and a small core for the hardware measurements.
    pub fn quick(mut self) -> Self {
        self.quick = true;
        self.variants = vec![
            Model::Float,
            Model::Lut { frac_bits: 0 },
            Model::Lut { frac_bits: 4 },
            Model::Exact,
        ];
        self.hw_models = Some(vec![Model::Lut { frac_bits: 4 }, Model::Exact]);
        self.yosys_interps = vec![Interp::Nearest];
        self
    }
    /// The configuration the hardware is generated for.
    pub fn core_config(&self, model: Model, interp: Interp) -> CoreConfig {
        CoreConfig {
            m: self.m,
            lenses: self.lenses,
            channels: self.channels,
            shifts: vec![self.shift],
            model,
            interp,
            anchor: self.anchor,
        }
    }
    /// The reduced core rust-hdl simulates (and, with `quick`, every tool).
    pub fn small_config(&self, model: Model, interp: Interp) -> CoreConfig {
        let l = if self.quick { (4, 3) } else { (16, 8) };
        CoreConfig {
            lenses: (self.lenses.0.min(l.0), self.lenses.1.min(l.1)),
            ..self.core_config(model, interp)
        }
    }
}

/// One variant's measurements (`None`: not measured, e.g. a tool missing or
/// `float`, which has no hardware).
#[derive(Clone, Debug)]
pub struct Row {
    pub model: Model,
    pub interp: Interp,
    /// Proven bound on `|model − float|` (`None` for float).
    pub bound: Option<f64>,
    pub scene: ErrorStats,
    pub noise: ErrorStats,
    /// Against the ground truth (pooled over the scene's truths).
    pub truth: Option<ErrorStats>,
    /// Core latency in pixel clocks at the 720p line period.
    pub latency: Option<usize>,
    /// Software reference, seconds per frame (scene frame).
    pub ref_s: f64,
    /// rust-hdl: measured cycles per second on the reduced core.
    pub rusthdl_hz: Option<f64>,
    /// Verilator: seconds per 720p frame (run only) and the build time.
    pub verilator_s: Option<f64>,
    pub verilator_build_s: Option<f64>,
    pub resources: Option<Resources>,
    /// Why the hardware columns are empty, if they are (e.g. no linear core yet).
    pub hw_note: Option<String>,
    /// Focus sweep of the one-layer scene under this model and interpolation.
    pub sweep: FocusSweep,
    /// The shift that scene is in focus at.
    pub sweep_truth: i64,
    /// Bit-exactness problems of any hardware run.
    pub mismatches: Vec<String>,
}

impl Row {
    /// `lut F=4`, `exact`, ... for nearest; `lut F=4 linear` for linear.
    pub fn name(&self) -> String {
        let m = match self.model {
            Model::Lut { frac_bits } => format!("lut F={frac_bits}"),
            m => m.to_string(),
        };
        match self.interp {
            Interp::Nearest => m,
            i => format!("{m} {i}"),
        }
    }
    /// Latency in µs at the 74.25 MHz pixel clock.
    pub fn latency_us(&self) -> Option<f64> {
        self.latency.map(|l| l as f64 / PIXEL_CLOCK_HZ * 1e6)
    }
    /// Sharpest shift of the focus sweep, and its in-focus/far contrast.
    pub fn sweep_peak(&self) -> i64 {
        self.sweep.peak()
    }
    pub fn sweep_contrast(&self) -> Option<f64> {
        self.sweep.contrast(self.sweep_truth, SWEEP_FAR)
    }
    pub fn rusthdl_s(&self) -> Option<f64> {
        self.rusthdl_hz.map(|hz| HD720_FRAME_CYCLES as f64 / hz)
    }
}

/// All measurements, with how they were made.
#[derive(Clone, Debug)]
pub struct Tradeoff {
    pub rows: Vec<Row>,
    pub config: String,
    pub scene: String,
    /// How each column was measured.
    pub method: Vec<String>,
    pub wall: Duration,
}

/// Runs every measurement.
pub fn measure(opt: &Options) -> Result<Tradeoff> {
    let t_all = Instant::now();
    let sc: Scene = match &opt.scene {
        Some(p) => scene::load_scene(p)?,
        None => scene::default_scene(),
    };
    for &v in &opt.variants {
        reference::check_model(v)?;
    }
    let pairs: Vec<(Interp, Model)> = opt
        .interps
        .iter()
        .flat_map(|&i| opt.variants.iter().map(move |&v| (i, v)))
        .collect();
    // What cannot be generated is refused before any work, with the reason; a
    // core that is valid but too big for the XC6SLX45 is a finding of the study
    // (its row says so and keeps what can be measured without the full core),
    // unless no core fits at all.
    let mut too_big = vec![];
    let mut cores = 0;
    for &(i, v) in &pairs {
        if v != Model::Float {
            cores += 1;
            match plan(&opt.core_config(v, i)) {
                Ok(_) => {}
                Err(e @ Error::DoesNotFit(_)) => too_big.push(e),
                Err(e) => return Err(e),
            }
        }
    }
    if cores > 0 && too_big.len() == cores {
        return Err(too_big.swap_remove(0));
    }
    let hw = pairs
        .iter()
        .filter(|&&(i, v)| tradeoff_hw::hw_small_config(opt, v, i).is_ok())
        .count();
    let tools = Tools {
        yosys: hw > 0 && tools::require("yosys")?,
        verilator: hw > 0 && tools::require("verilator")?,
    };
    let steps = 1
        + pairs.len()
        + pairs
            .iter()
            .map(|&(i, v)| tradeoff_hw::steps(opt, v, i, tools))
            .sum::<usize>();
    let mut pr = Progress::new(steps, opt.progress);

    pr.start(&format!("rendering {} and the focus-sweep scene", sc.name));
    let mut inp = Inputs::new(opt, &sc)?;
    let mut rows = vec![];
    for &(interp, v) in &pairs {
        pr.start(&format!(
            "{v} {interp}: accuracy, reference time, focus sweep"
        ));
        rows.push(tradeoff_sw::measure_row(opt, &mut inp, v, interp)?);
    }
    for row in rows.iter_mut() {
        tradeoff_hw::measure_row(opt, &sc, inp.frame(), tools, row, &mut pr)?;
    }
    pr.finish();
    Ok(Tradeoff {
        rows,
        config: format!(
            "m = {}, {} x {} lenses ({} x {}), {} channel(s), a' = {}",
            opt.m,
            opt.lenses.0,
            opt.lenses.1,
            opt.m * opt.lenses.0,
            opt.m * opt.lenses.1,
            opt.channels,
            opt.shift
        ),
        scene: sc.name.clone(),
        method: tradeoff_method::method(opt, &inp),
        wall: t_all.elapsed(),
    })
}
