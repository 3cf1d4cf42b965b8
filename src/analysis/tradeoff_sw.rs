//! The software side of `tradeoff`: the frames every row is measured on, and one
//! row's accuracy (against float and the scene's truth), reference CPU time and
//! focus sweep.

use super::cpu_time::CpuClock;
use super::focus_sweep::{focus_sweep, sweep_margin};
use super::metrics::ErrorStats;
use super::tradeoff::{Options, Row, HD720_LINE, SWEEP};
use super::tradeoff_hw::hw_config;
use crate::error::Result;
use crate::hdl::core::plan;
use crate::reference::{
    self, exact_error_bound, linear_lut_error_bound, lut_error_bound, Anchor, Frame, Interp, Model,
};
use crate::scene::{self, Rendered, Scene};

/// A uniform noise frame (xorshift, fixed seed).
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
    let margin = sweep_margin(m, &[shift.abs() + SWEEP]);
    let lenses = (2 * margin + 60).div_ceil(m);
    let toml = format!(
        "[camera]\nm = {m}\nlenses = [{lenses}, {lenses}]\nchannels = 1\n\n[[layer]]\nshift = {shift}\n\
         texture = {{ kind = \"checker\", period = {} }}\n",
        sweep_period(m)
    );
    scene::parse_scene(&toml, "<focus sweep>", std::path::Path::new("."))
}

/// What every row is measured on.
pub struct Inputs {
    /// The scene's `m` (the realistic frame's; `Options::m` for the core).
    pub m: usize,
    pub rendered: Rendered,
    pub noise: Frame,
    pub sweep_scene: Scene,
    pub sweep_raw: Frame,
    pub sweep_shifts: Vec<i64>,
    /// Reference timing repetitions.
    pub reps: usize,
    /// `float` of the scene and noise frames, per interpolation (computed once).
    floats: Vec<(Interp, Vec<f64>, Vec<f64>)>,
}

impl Inputs {
    pub fn new(opt: &Options, sc: &Scene) -> Result<Self> {
        // The ground truth follows the anchor every row is refocused with.
        let mut sc = sc.clone();
        sc.simulate.anchor = opt.anchor;
        let rendered = scene::render(&sc);
        let f = &rendered.raw;
        let noise = noise_frame(f.width, f.height, f.channels);
        let sweep_scene = sweep_scene(opt.m, opt.shift)?;
        let sweep_raw = scene::render(&sweep_scene).raw;
        Ok(Inputs {
            m: sc.camera.m,
            rendered,
            noise,
            sweep_scene,
            sweep_raw,
            sweep_shifts: (opt.shift - SWEEP..=opt.shift + SWEEP).collect(),
            reps: if opt.quick { 3 } else { 9 },
            floats: vec![],
        })
    }
    pub fn frame(&self) -> &Frame {
        &self.rendered.raw
    }
}

/// `T/4m⁴` or `S/m²` as reals.
fn float_of(f: &Frame, m: usize, a: i64, interp: Interp, anchor: Anchor) -> Result<Vec<f64>> {
    match interp {
        Interp::Nearest => reference::refocus_float(f, m, a, anchor),
        Interp::Linear => reference::refocus_linear_float(f, m, a, anchor),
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

/// One row's software measurements (its hardware columns empty).
pub fn measure_row(opt: &Options, inp: &mut Inputs, v: Model, interp: Interp) -> Result<Row> {
    let m = inp.m;
    let channels = inp.frame().channels;
    if !inp.floats.iter().any(|f| f.0 == interp) {
        let fs = float_of(inp.frame(), m, opt.shift, interp, opt.anchor)?;
        let fn_ = float_of(&inp.noise, m, opt.shift, interp, opt.anchor)?;
        inp.floats.push((interp, fs, fn_));
    }
    let inp = &*inp;
    let (_, float_scene, float_noise) = inp.floats.iter().find(|f| f.0 == interp).unwrap();
    let out8 = |f: &Frame, a: i64| -> Result<Vec<f64>> {
        Ok(match v {
            Model::Float => float_of(f, m, a, interp, opt.anchor)?,
            _ => reference::refocus_interp(f, m, a, v, interp, opt.anchor)?
                .data
                .iter()
                .map(|&x| x as f64)
                .collect(),
        })
    };
    let frame = inp.frame();
    let scene_err = stats(&out8(frame, opt.shift)?, float_scene);
    let noise_err = stats(&out8(&inp.noise, opt.shift)?, float_noise);
    let mut truth = None;
    for t in &inp.rendered.truth {
        let got = out8(frame, t.shift)?;
        let mut s = ErrorStats::default();
        for (p, &ok) in t.mask.iter().enumerate() {
            if ok {
                for c in 0..channels {
                    let i = p * channels + c;
                    s.add(got[i], t.values[i]);
                }
            }
        }
        truth.get_or_insert_with(ErrorStats::default).merge(&s);
    }
    let mut times = vec![];
    for _ in 0..inp.reps {
        let c = CpuClock::start();
        std::hint::black_box(out8(frame, opt.shift)?);
        times.push(c.thread());
    }
    // The float yardstick's sweep is scored on its 8-bit rounding (= exact).
    let sweep_model = if v == Model::Float { Model::Exact } else { v };
    let sweep = focus_sweep(
        &inp.sweep_raw,
        opt.m,
        &inp.sweep_shifts,
        sweep_model,
        interp,
        opt.anchor,
    )?;
    // Latency is the full core's plan (no tool needed); a core too big for the
    // device has none, and the row says why.
    let (latency, hw_note) = match v {
        Model::Float => (None, None),
        _ => (
            plan(&opt.core_config(v, interp))
                .ok()
                .map(|p| p.2.latency_cycles(HD720_LINE)),
            hw_config(opt, v, interp).err().map(|e| e.to_string()),
        ),
    };
    Ok(Row {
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
    })
}
