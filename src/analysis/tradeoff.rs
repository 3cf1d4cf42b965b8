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
//!   on a reduced core (same `m`, shift and model, fewer lenses) in cycles per
//!   second and scaled to the 1,237,500 cycles of one 720p frame; Verilator on
//!   the full configuration, one whole 720p frame (`StreamTiming::hd720`),
//!   build once, the run timed separately (median of repeated runs of the built
//!   binary, which reads the stimulus file and writes every output pixel);
//! - **logic**: Yosys `synth_xilinx -family xc6s` of the exported core (LUT, FF,
//!   RAMB16, RAMB8, DSP48A1, LUT levels between registers);
//! - **focus**: a focus sweep ([`focus_sweep`](super::focus_sweep)) of a rendered
//!   one-layer scene (checker of period `⌈3m/2⌉` in focus at the configured
//!   shift, mono) over `a' ± 6`: the sharpest shift and the in-focus/far contrast
//!   (shifts ≥ 3 away).
//!
//! Linear rows are measured against linear `float` (`T/4m⁴`) and the same scene
//! truth. Their hardware columns come from the core once it takes `interp`
//! ([`tradeoff_hw::hw_config`](super::tradeoff_hw::hw_config)); until then they are
//! "n/a" with the reason in the report. Every hardware run is also compared with
//! the reference bit for bit.
//!
//! `quick` (for tests) measures fewer variants and puts the hardware on a small
//! core (Verilator then runs that core's stream and is scaled by cycles too).

use super::focus_sweep::{focus_sweep, FocusSweep};
use super::metrics::ErrorStats;
use super::progress::Progress;
use super::tradeoff_hw::{
    hw_config, hw_small_config, run_small, verilator_full_frame, verilator_small,
};
use crate::error::Result;
use crate::gen::core::{core_verilog, CORE_TOP};
use crate::hdl::core::{plan, CoreConfig};
use crate::reference::{
    self, exact_error_bound, linear_lut_error_bound, lut_error_bound, Frame, Interp, Model,
};
use crate::scene::{self, Scene};
use crate::sim::engine::Engine;
use crate::sim::tools;
use crate::sim::yosys::{synth_xc6s, Resources};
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
            quick: false,
            work: std::env::temp_dir().join("refocus-hdl-tradeoff"),
            progress: true,
        }
    }
    /// Fewer variants and a small core for the hardware measurements.
    pub fn quick(mut self) -> Self {
        self.quick = true;
        self.variants = vec![
            Model::Float,
            Model::Lut { frac_bits: 0 },
            Model::Lut { frac_bits: 4 },
            Model::Exact,
        ];
        self
    }
    /// The configuration the hardware is generated for.
    pub fn core_config(&self, model: Model) -> CoreConfig {
        CoreConfig {
            m: self.m,
            lenses: self.lenses,
            channels: self.channels,
            shifts: vec![self.shift],
            model,
            interp: Default::default(),
        }
    }
    /// The reduced core rust-hdl simulates (and, with `quick`, every tool).
    pub fn small_config(&self, model: Model) -> CoreConfig {
        let l = if self.quick { (4, 3) } else { (16, 8) };
        CoreConfig {
            lenses: (self.lenses.0.min(l.0), self.lenses.1.min(l.1)),
            ..self.core_config(model)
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

pub(crate) fn noise_frame(w: usize, h: usize, c: usize) -> Frame {
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    Frame::from_fn(w, h, c, |_, _, _| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 56) as u8
    })
}

pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

/// The focus-sweep checker's period, `⌈3m/2⌉` fine pixels (9 for m = 6: detail
/// near the lens pitch, where tests/focus_sweep.rs shows linear helps).
pub fn sweep_period(m: usize) -> usize {
    (3 * m).div_ceil(2)
}

/// The one-layer scene of the focus sweep: a checker of period [`sweep_period`] in
/// focus at `shift`, mono, wide enough for the clamp-free border of `shift ± SWEEP`.
pub fn sweep_scene(m: usize, shift: i64) -> Result<Scene> {
    let margin = super::focus_sweep::sweep_margin(m, &[shift.abs() + SWEEP]);
    let lenses = (2 * margin + 60).div_ceil(m);
    let toml = format!(
        "[camera]\nm = {m}\nlenses = [{lenses}, {lenses}]\nchannels = 1\n\n[[layer]]\nshift = {shift}\n\
         texture = {{ kind = \"checker\", period = {} }}\n",
        sweep_period(m)
    );
    scene::parse_scene(&toml, "<focus sweep>", std::path::Path::new("."))
}

/// `T/4m⁴` or `S/m²` as reals.
fn float_of(f: &Frame, m: usize, a: i64, interp: Interp) -> Result<Vec<f64>> {
    match interp {
        Interp::Nearest => reference::refocus_float(f, m, a),
        Interp::Linear => reference::refocus_linear_float(f, m, a),
    }
}

fn bound_of(m: usize, model: Model, interp: Interp) -> Option<f64> {
    match (model, interp) {
        (Model::Float, _) => None,
        (Model::Exact, _) => Some(exact_error_bound()),
        (Model::Lut { frac_bits }, Interp::Nearest) => Some(lut_error_bound(m, frac_bits)),
        (Model::Lut { frac_bits }, Interp::Linear) => Some(linear_lut_error_bound(m, frac_bits)),
    }
}

fn stats(got: &[f64], want: &[f64]) -> ErrorStats {
    let mut s = ErrorStats::default();
    for (&g, &w) in got.iter().zip(want) {
        s.add(g, w);
    }
    s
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
        if v != Model::Float {
            plan(&opt.core_config(v))?;
        }
    }
    let pairs: Vec<(Interp, Model)> = opt
        .interps
        .iter()
        .flat_map(|&i| opt.variants.iter().map(move |&v| (i, v)))
        .collect();
    let hw: Vec<(Interp, Model)> = pairs
        .iter()
        .copied()
        .filter(|&(i, v)| hw_config(opt, v, i).is_ok())
        .collect();
    let have_yosys = !hw.is_empty() && tools::require("yosys")?;
    let have_verilator = !hw.is_empty() && tools::require("verilator")?;
    let steps = 2 + pairs.len() + hw.len() * (1 + have_yosys as usize + have_verilator as usize);
    let mut pr = Progress::new(steps, opt.progress);

    let cam = &sc.camera;
    let m = cam.m;
    pr.start(&format!("rendering {} and the focus-sweep scene", sc.name));
    let rendered = scene::render(&sc);
    let frame = rendered.raw.clone();
    let noise = noise_frame(frame.width, frame.height, frame.channels);
    let sweep_sc = sweep_scene(opt.m, opt.shift)?;
    let sweep_raw = scene::render(&sweep_sc).raw;
    let sweep_shifts: Vec<i64> = (opt.shift - SWEEP..=opt.shift + SWEEP).collect();
    let reps = if opt.quick { 3 } else { 9 };

    let mut rows = vec![];
    let mut floats: Vec<(Interp, Vec<f64>, Vec<f64>)> = vec![];
    for &(interp, v) in &pairs {
        pr.start(&format!(
            "{v} {interp}: accuracy, reference time, focus sweep"
        ));
        if !floats.iter().any(|f| f.0 == interp) {
            floats.push((
                interp,
                float_of(&frame, m, opt.shift, interp)?,
                float_of(&noise, m, opt.shift, interp)?,
            ));
        }
        let (_, float_scene, float_noise) = floats.iter().find(|f| f.0 == interp).unwrap();
        let out8 = |f: &Frame, a: i64| -> Result<Vec<f64>> {
            Ok(match v {
                Model::Float => float_of(f, m, a, interp)?,
                _ => reference::refocus_interp(f, m, a, v, interp)?
                    .data
                    .iter()
                    .map(|&x| x as f64)
                    .collect(),
            })
        };
        let scene_err = stats(&out8(&frame, opt.shift)?, float_scene);
        let noise_err = stats(&out8(&noise, opt.shift)?, float_noise);
        let mut truth = None;
        for t in &rendered.truth {
            let got = out8(&frame, t.shift)?;
            let mut s = ErrorStats::default();
            for (p, &ok) in t.mask.iter().enumerate() {
                if ok {
                    for c in 0..cam.channels {
                        let i = p * cam.channels + c;
                        s.add(got[i], t.values[i]);
                    }
                }
            }
            truth.get_or_insert_with(ErrorStats::default).merge(&s);
        }
        let mut times = vec![];
        for _ in 0..reps {
            let t0 = Instant::now();
            std::hint::black_box(out8(&frame, opt.shift)?);
            times.push(t0.elapsed().as_secs_f64());
        }
        // The float yardstick's sweep is scored on its 8-bit rounding (= exact).
        let sweep_model = if v == Model::Float { Model::Exact } else { v };
        let sweep = focus_sweep(&sweep_raw, opt.m, &sweep_shifts, sweep_model, interp)?;
        let (latency, hw_note) = match hw_config(opt, v, interp) {
            Ok(cfg) => (Some(plan(&cfg)?.2.latency_cycles(HD720_LINE)), None),
            Err(_) if v == Model::Float => (None, None),
            Err(e) => (None, Some(e.to_string())),
        };
        rows.push(Row {
            model: v,
            interp,
            bound: bound_of(m, v, interp),
            scene: scene_err,
            noise: noise_err,
            truth,
            latency,
            ref_s: median(times),
            rusthdl_hz: None,
            verilator_s: None,
            verilator_build_s: None,
            resources: None,
            hw_note,
            sweep,
            sweep_truth: opt.shift,
            mismatches: vec![],
        });
    }

    for row in rows.iter_mut() {
        let (v, interp) = (row.model, row.interp);
        let (Ok(full), Ok(small)) = (hw_config(opt, v, interp), hw_small_config(opt, v, interp))
        else {
            continue;
        };
        let tag = match v {
            Model::Lut { frac_bits } => format!("lut{frac_bits}_{interp}"),
            _ => format!("exact_{interp}"),
        };
        // rust-hdl on the reduced core
        pr.start(&format!(
            "{v} {interp}: rust-hdl on {} x {} lenses",
            small.lenses.0, small.lenses.1
        ));
        let (hz, mm) = run_small(
            Engine::RustHdl,
            &small,
            &opt.work.join(format!("{tag}_rusthdl")),
        )?;
        row.rusthdl_hz = Some(hz);
        row.mismatches.extend(mm);

        if have_verilator {
            pr.start(&format!("{v} {interp}: Verilator"));
            if opt.quick {
                let dir = opt.work.join(format!("{tag}_verilator"));
                let (build, run, mm) = verilator_small(&small, &dir)?;
                row.verilator_build_s = Some(build);
                row.verilator_s = Some(run);
                row.mismatches.extend(mm);
            } else {
                let (build, run, mm) = verilator_full_frame(
                    &full,
                    &sc,
                    &frame,
                    &opt.work.join(format!("{tag}_verilator")),
                )?;
                row.verilator_build_s = Some(build);
                row.verilator_s = Some(run);
                row.mismatches.extend(mm);
            }
        }
        if have_yosys {
            let cfg: &CoreConfig = if opt.quick { &small } else { &full };
            pr.start(&format!("{v} {interp}: Yosys synth_xilinx xc6s"));
            let (verilog, _) = core_verilog(cfg)?;
            row.resources = Some(synth_xc6s(
                &verilog,
                CORE_TOP,
                &opt.work.join(format!("{tag}_yosys")),
                &[],
            )?);
        }
    }
    pr.finish();

    let hw_cfg = if opt.quick {
        opt.small_config(Model::Exact)
    } else {
        opt.core_config(Model::Exact)
    };
    let small = opt.small_config(Model::Exact);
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
        format!("Reference: `reference::refocus_interp` on the scene frame, release build, one thread, median of {reps} runs."),
        format!(
            "rust-hdl: the core simulated on {} x {} lenses ({} x {} pixels, tight timing), cycles per second x {HD720_FRAME_CYCLES} cycles per 720p frame.",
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
             run time = median of 3 runs of the built binary (reads the stimulus file, writes every output pixel); build time separate.",
            opt.lenses.0, opt.lenses.1
        ));
    }
    method.push(format!(
        "Logic: Yosys `synth_xilinx -flatten -family xc6s` of the exported `refocus_core` for {} x {} lenses; LUT levels = most LUTs between two registers.",
        hw_cfg.lenses.0, hw_cfg.lenses.1
    ));
    let sw = &sweep_sc.camera;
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
        method,
        wall: t_all.elapsed(),
    })
}
