//! `refocus-hdl simulate SCENE.toml`: a scene end to end.
//!
//! 1. The scene is rendered with only the effects it lists (the render report
//!    says which ran).
//! 2. Only the stages it lists are built:
//!    - `hdmi_in`: the frame sent as TMDS, once per shift, and received by the
//!      DVI receiver's pixel domain (`dvi_rx_decoder`); each engine's received
//!      frames feed its refocus stage (see [`super::hdmi_in_stage`]);
//!    - `refocus`: one [`RefocusCore`](crate::hdl::core::RefocusCore) generated
//!      for all the scene's shifts (`shift_sel` picks one per frame); the raw
//!      frame is sent once per shift at the core's tightest documented timing,
//!      so frame `i` of the output is the refocus at `shifts[i]`;
//!    - `hdmi`: the [`HdmiStage`](super::hdmi_stage::HdmiStage) (video timing +
//!      three TMDS encoders) for the frame size, fed one frame per shift from a
//!      frame buffer holding what the engine's core produced (the raw frame when
//!      `refocus` is not listed); its lanes are compared with the software twin
//!      symbol by symbol and decoded back into frames with the software decoder.
//! 3. Every listed engine runs every built stage: `reference` is the software
//!    model (the yardstick), `rusthdl` rust-hdl's simulator, `verilator` and
//!    `iverilog` the exported Verilog.
//!
//! The report gives, per shift, bit-exactness of every engine against the
//! reference, the error of the reference's output against each layer's ground
//! truth on its mask (an engine bit-exact with the reference has the same error),
//! the time of every stage, the hardware modules built (the Verilog module names
//! of every stage built) and the effects applied.

use super::hdmi_stage::{self, stage_mode, HDMI_TOP};
use super::metrics::{compare_masked, fmt_psnr, ErrorStats};
use crate::error::{Error, Result};
use crate::gen::core::core_verilog;
use crate::hdl::core::{plan, CoreConfig};
use crate::reference::{self, Frame, Interp, Model};
use crate::scene::{self, Scene, Stage};
use crate::sim::engine::{run_hw, Engine, Job};
use crate::sim::stimulus::{assemble, StreamTiming};
use crate::sim::tools;
use crate::sim::verilog_sim::Simulator;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Where and how to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Scratch directory for the Verilog simulators.
    pub work: PathBuf,
    /// Print a line as each step starts (to stderr).
    pub progress: bool,
    /// Test only: a fault flipped into one engine's refocus output.
    pub inject_fault: Option<Fault>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            // Unique per run: concurrent runs never share scratch files.
            work: std::env::temp_dir().join(crate::output::unique_name("refocus-hdl-simulate")),
            progress: false,
            inject_fault: None,
        }
    }
}

/// Bit 0 of pixel (x, y), every channel, of output frame `frame` of engine
/// `engine`'s refocus stage is flipped: the comparison must report it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fault {
    pub engine: String,
    pub frame: usize,
    pub x: usize,
    pub y: usize,
}

impl Fault {
    /// Refuses a fault that cannot land (engine not run, frame or pixel outside).
    fn check(
        &self,
        hw: &[Engine],
        has_refocus: bool,
        frames: usize,
        w: usize,
        h: usize,
    ) -> Result<()> {
        if !has_refocus || !hw.iter().any(|e| e.name() == self.engine) {
            return Err(Error::usage(format!(
                "--inject-fault: engine {} does not run a refocus stage in this scene",
                self.engine
            )));
        }
        if self.frame >= frames || self.x >= w || self.y >= h {
            return Err(Error::usage(format!(
                "--inject-fault: frame {} pixel ({}, {}) is outside the {frames} frame(s) of {w} x {h}",
                self.frame, self.x, self.y
            )));
        }
        Ok(())
    }
    fn apply(&self, frames: &mut [Frame]) {
        if let Some(f) = frames.get_mut(self.frame) {
            let c = f.channels;
            let i = (self.y * f.width + self.x) * c;
            for v in &mut f.data[i..i + c] {
                *v ^= 1;
            }
        }
    }
}

/// The first pixel where an engine differs from the reference.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mismatch {
    /// `hdmi_in`, `refocus` or `hdmi`.
    pub stage: &'static str,
    pub engine: &'static str,
    /// Output frame (= index into the scene's shifts).
    pub frame: usize,
    pub shift: i64,
    pub x: usize,
    pub y: usize,
    /// Packed pixels (R in the top byte).
    pub expected: u32,
    pub got: u32,
    /// Anything more (a latency or symbol error, a short stream).
    pub detail: String,
}

impl std::fmt::Display for Mismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} stage, engine {}: frame {} (a' = {}) pixel (x={}, y={}): expected {:06x}, got {:06x}",
            self.stage,
            self.engine,
            self.frame,
            self.shift,
            self.x,
            self.y,
            self.expected,
            self.got
        )?;
        if !self.detail.is_empty() {
            write!(f, " ({})", self.detail)?;
        }
        Ok(())
    }
}

/// One engine through one stage.
#[derive(Clone, Debug)]
pub struct EngineRun {
    pub stage: Stage,
    pub engine: &'static str,
    /// Why it did not run (a tool that is not installed), if it did not.
    pub skipped: Option<String>,
    /// Wall time of the stage in this engine (build + run).
    pub time: Duration,
    /// Clock cycles simulated (0 for the reference).
    pub cycles: usize,
    /// Per output frame (shift): identical to the reference?
    pub exact: Vec<bool>,
    pub mismatch: Option<Mismatch>,
}

/// Error of the reference's output against one layer's ground truth.
#[derive(Clone, Debug)]
pub struct TruthError {
    pub layer: usize,
    pub shift: i64,
    /// The scene's model (what every engine computes).
    pub model: ErrorStats,
    /// `float`, for comparison.
    pub float: ErrorStats,
}

/// Everything `simulate` found.
#[derive(Clone, Debug)]
pub struct Report {
    pub scene: String,
    pub camera: String,
    pub model: Model,
    pub shifts: Vec<i64>,
    pub effects_applied: Vec<String>,
    /// Stages built, in order.
    pub stages: Vec<&'static str>,
    /// Verilog module names of every hardware stage built.
    pub modules_built: Vec<String>,
    pub engines: Vec<&'static str>,
    pub runs: Vec<EngineRun>,
    pub truth: Vec<TruthError>,
    /// Layers without ground truth (fractional shift).
    pub no_truth: Vec<usize>,
    /// `(what, time)`: render, reference refocus, each engine's stages.
    pub times: Vec<(String, Duration)>,
    /// With `all_in_focus = true`: the reference focal stack's depth per layer.
    pub depth: Vec<super::depth_score::DepthScore>,
}

impl Report {
    /// The first mismatch of any engine in any stage.
    pub fn first_mismatch(&self) -> Option<&Mismatch> {
        self.runs.iter().find_map(|r| r.mismatch.as_ref())
    }
    pub fn passed(&self) -> bool {
        self.first_mismatch().is_none()
    }
    /// Whether any HDMI module was built.
    pub fn built_hdmi(&self) -> bool {
        self.modules_built
            .iter()
            .any(|m| m.starts_with(HDMI_TOP) || m.contains("tmds") || m.contains("timing"))
    }

    /// The text `simulate` prints.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "scene: {} ({}, {})", self.scene, self.camera, self.model);
        let _ = writeln!(
            s,
            "effects applied: {}",
            if self.effects_applied.is_empty() {
                "none".to_string()
            } else {
                self.effects_applied.join(", ")
            }
        );
        let _ = writeln!(s, "stages built: {}", self.stages.join(", "));
        let _ = writeln!(
            s,
            "hardware modules built ({}): {}",
            self.modules_built.len(),
            if self.modules_built.is_empty() {
                "none".to_string()
            } else {
                self.modules_built.join(", ")
            }
        );
        let _ = writeln!(s, "engines: {}", self.engines.join(", "));
        for r in &self.runs {
            if let Some(why) = &r.skipped {
                let _ = writeln!(
                    s,
                    "  {} / {}: SKIPPED ({why})",
                    stage_name(r.stage),
                    r.engine
                );
            }
        }
        for (i, &a) in self.shifts.iter().enumerate() {
            let _ = write!(s, "shift a' = {a}:");
            for r in self.runs.iter().filter(|r| r.skipped.is_none()) {
                let ok = r.exact.get(i).copied().unwrap_or(false);
                let _ = write!(
                    s,
                    " {}/{} {};",
                    stage_name(r.stage),
                    r.engine,
                    if ok { "bit-exact" } else { "MISMATCH" }
                );
            }
            let _ = writeln!(s);
            for t in self.truth.iter().filter(|t| t.shift == a) {
                if t.model.n == 0 {
                    let _ = writeln!(
                        s,
                        "    vs ground truth of layer {}: its mask is empty (every output sees another layer or a clamped view)",
                        t.layer
                    );
                    continue;
                }
                let _ = writeln!(
                    s,
                    "    vs ground truth of layer {} ({} samples on its mask): {} max {:.3}, mean {:.3}, PSNR {} dB; float max {:.3}, PSNR {} dB",
                    t.layer,
                    t.model.n,
                    self.model,
                    t.model.max_abs,
                    t.model.mean_abs(),
                    fmt_psnr(t.model.psnr()),
                    t.float.max_abs,
                    fmt_psnr(t.float.psnr())
                );
            }
            if !self.truth.iter().any(|t| t.shift == a) {
                let _ = writeln!(s, "    no layer is in focus at this shift: no ground truth");
            }
        }
        for l in &self.no_truth {
            let _ = writeln!(s, "note: layer {l} has a fractional shift: no ground truth");
        }
        for d in &self.depth {
            let _ = writeln!(
                s,
                "all-in-focus depth, layer {} (a' = {}): {:.1} % within one step, {:.1} % exact, of {} interior pixels",
                d.layer,
                d.shift,
                100.0 * d.fraction_within_one(),
                100.0 * d.exact as f64 / d.interior.max(1) as f64,
                d.interior
            );
        }
        let _ = writeln!(s, "time per stage:");
        for (what, t) in &self.times {
            let _ = writeln!(s, "  {what}: {}", fmt_duration(*t));
        }
        match self.first_mismatch() {
            None => {
                let _ = writeln!(
                    s,
                    "result: PASS (every engine that ran is bit-exact with the reference)"
                );
            }
            Some(m) => {
                let _ = writeln!(s, "result: FAIL, first mismatch: {m}");
            }
        }
        s
    }
}

pub fn fmt_duration(t: Duration) -> String {
    let s = t.as_secs_f64();
    if s < 1e-3 {
        format!("{:.1} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

fn stage_name(s: Stage) -> &'static str {
    match s {
        Stage::HdmiIn => "hdmi_in",
        Stage::Refocus => "refocus",
        Stage::Hdmi => "hdmi",
    }
}

fn engine_of(e: scene::Engine) -> Engine {
    match e {
        scene::Engine::Reference => Engine::Reference,
        scene::Engine::Rusthdl => Engine::RustHdl,
        scene::Engine::Verilator => Engine::Verilator,
        scene::Engine::Iverilog => Engine::Icarus,
    }
}

/// Verilog module names in an exported design, in order.
pub fn module_names(verilog: &str) -> Vec<String> {
    verilog
        .lines()
        .filter_map(|l| l.strip_prefix("module "))
        .map(|r| r.split(['(', ' ', ';']).next().unwrap_or("").to_string())
        .collect()
}

fn say(opt: &Options, msg: &str) {
    if opt.progress {
        eprintln!("simulate: {msg}");
    }
}

/// Loads and runs a scene file.
pub fn simulate_file(path: &Path, opt: &Options) -> Result<Report> {
    let sc = scene::load_scene(path)?;
    simulate_scene(&sc, opt)
}

/// Runs a parsed scene (see the module documentation).
pub fn simulate_scene(sc: &Scene, opt: &Options) -> Result<Report> {
    let cam = &sc.camera;
    let model = sc.simulate.model();
    let interp = sc.simulate.interp;
    reference::check_model(model)?;
    let shifts = sc.simulate.shifts.clone();
    let engines: Vec<Engine> = sc.simulate.engines.iter().map(|&e| engine_of(e)).collect();
    let hw: Vec<Engine> = engines
        .iter()
        .copied()
        .filter(|&e| e != Engine::Reference)
        .collect();
    let stages = &sc.simulate.stages;
    let has_refocus = stages.contains(&Stage::Refocus);
    let has_hdmi = stages.contains(&Stage::Hdmi);
    let has_hdmi_in = stages.contains(&Stage::HdmiIn);
    if has_hdmi_in && !has_refocus {
        return Err(Error::usage(format!(
            "{}: stage hdmi_in feeds the refocus stage: list stages = [\"hdmi_in\", \"refocus\"(, \"hdmi\")]",
            sc.name
        )));
    }
    let cfg = CoreConfig {
        m: cam.m,
        lenses: cam.lenses,
        channels: cam.channels,
        shifts: shifts.clone(),
        model,
        interp,
    };
    if has_refocus && !hw.is_empty() {
        if model == Model::Float {
            return Err(Error::usage(format!(
                "{}: model = \"float\" has no hardware (engines {}): use exact or lut, or only the reference",
                sc.name,
                hw.iter().map(|e| e.name()).collect::<Vec<_>>().join(", ")
            )));
        }
        // Refuse configurations the generator refuses, before any work.
        plan(&cfg)?;
    }
    if let Some(f) = &opt.inject_fault {
        f.check(&hw, has_refocus, shifts.len(), cam.width(), cam.height())?;
    }
    if sc.simulate.all_in_focus && (!hw.is_empty() || !has_refocus) {
        return Err(Error::usage(format!(
            "{}: all_in_focus = true runs in the reference only (simulate does not drive the stack core refocus_stack yet) \
             and needs the refocus stage: use engines = [\"reference\"], stages = [\"refocus\"]",
            sc.name
        )));
    }
    let stem = Path::new(&sc.name)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scene")
        .replace(
            |c: char| !c.is_ascii_alphanumeric() && c != '-' && c != '_',
            "_",
        );
    let work = opt.work.join(stem);
    let mut times = vec![];

    say(opt, &format!("rendering {}", sc.name));
    let t0 = Instant::now();
    let rendered = scene::render(sc);
    times.push(("render".to_string(), t0.elapsed()));
    let raw = &rendered.raw;

    // The reference (always: it is the yardstick).
    let t0 = Instant::now();
    let expected: Vec<Frame> = if has_refocus {
        shifts
            .iter()
            .map(|&a| reference::refocus_interp(raw, cam.m, a, model, interp))
            .collect::<Result<_>>()?
    } else {
        vec![raw.clone(); shifts.len()]
    };
    if has_refocus {
        times.push(("refocus / reference".to_string(), t0.elapsed()));
    }

    // Ground truth: the reference's output at each layer's own shift.
    let mut truth = vec![];
    if has_refocus {
        for t in &rendered.truth {
            if let Some(i) = shifts.iter().position(|&a| a == t.shift) {
                let fl = match interp {
                    Interp::Nearest => reference::refocus_float(raw, cam.m, t.shift)?,
                    Interp::Linear => reference::refocus_linear_float(raw, cam.m, t.shift)?,
                };
                let float = compare_masked_f(&fl, &t.values, &t.mask, cam.channels);
                truth.push(TruthError {
                    layer: t.layer,
                    shift: t.shift,
                    model: compare_masked(&expected[i].data, &t.values, &t.mask, cam.channels),
                    float,
                });
            }
        }
    }

    let mut depth = vec![];
    if sc.simulate.all_in_focus {
        let t0 = Instant::now();
        depth = super::depth_score::score(sc, raw, model, interp)?.0;
        times.push(("all-in-focus / reference".to_string(), t0.elapsed()));
    }

    let mut runs = vec![];
    let mut modules = vec![];
    let mut stage_list = vec![];
    // Per engine, the frames its refocus stage produced (input of its HDMI stage).
    let mut produced: Vec<(Engine, Vec<Frame>)> = vec![];
    // Per engine, the frames its hdmi_in stage received (input of its refocus stage).
    let mut received: Vec<(Engine, Vec<Frame>)> = vec![];
    if has_hdmi_in {
        stage_list.push("hdmi_in");
        let so = super::hdmi_in_stage::run_stage(&engines, raw, &shifts, &work, opt.progress)?;
        runs.extend(so.runs);
        modules.extend(so.modules);
        times.extend(so.times);
        received = so.received;
    }

    if has_refocus {
        stage_list.push("refocus");
        if !hw.is_empty() {
            let (v, _) = core_verilog(&cfg)?;
            modules.extend(module_names(&v));
            let (_, _, t) = plan(&cfg)?;
            let st = StreamTiming::tight(
                cfg.width(),
                cfg.height(),
                t.min_line_idle,
                t.min_frame_idle_lines,
            );
            let frames = vec![raw.clone(); shifts.len()];
            let sels: Vec<u8> = (0..shifts.len() as u8).collect();
            let job = Job::new(&cfg, &frames, &sels, &st)?;
            let cycles = job.stim.len() + job.drain;
            for &e in &hw {
                let mut run = EngineRun {
                    stage: Stage::Refocus,
                    engine: e.name(),
                    skipped: None,
                    time: Duration::ZERO,
                    cycles,
                    exact: vec![],
                    mismatch: None,
                };
                if let Some(tool) = e.tool() {
                    if !tools::require(tool)? {
                        run.skipped = Some(format!("{tool} not installed"));
                        runs.push(run);
                        continue;
                    }
                }
                say(
                    opt,
                    &format!("refocus stage in {} ({cycles} cycles)", e.name()),
                );
                let own;
                let job = match received.iter().find(|(re, _)| *re == e) {
                    Some((_, f)) => {
                        own = Job::new(&cfg, f, &sels, &st)?;
                        &own
                    }
                    None => &job,
                };
                let t0 = Instant::now();
                let out = run_hw(e, &cfg, job, &work.join(format!("{}_core", e.name())))?;
                run.time = t0.elapsed();
                times.push((
                    format!("refocus / {} ({cycles} cycles)", e.name()),
                    run.time,
                ));
                let fault = opt.inject_fault.as_ref().filter(|f| f.engine == e.name());
                let got = check_core(e, &cfg, job, &out, &expected, &shifts, &mut run, fault);
                produced.push((e, got));
                runs.push(run);
            }
        }
    }

    if has_hdmi {
        stage_list.push("hdmi");
        let mode = stage_mode(cam.width(), cam.height())?;
        let n = shifts.len();
        let cycles = hdmi_stage::run_cycles(&mode, n);
        let want = hdmi_stage::expected_symbols(&expected, &mode, cycles);
        for &e in &engines {
            let mut run = EngineRun {
                stage: Stage::Hdmi,
                engine: e.name(),
                skipped: None,
                time: Duration::ZERO,
                cycles: if e == Engine::Reference { 0 } else { cycles },
                exact: vec![],
                mismatch: None,
            };
            if let Some(tool) = e.tool() {
                if !tools::require(tool)? {
                    run.skipped = Some(format!("{tool} not installed"));
                    runs.push(run);
                    continue;
                }
            }
            // What this engine's frame buffer holds: its own core's output.
            let input: Vec<Frame> = if has_refocus && e != Engine::Reference {
                match produced.iter().find(|(pe, _)| *pe == e) {
                    Some((_, f)) => f.clone(),
                    None => continue, // its refocus stage was skipped
                }
            } else {
                expected.clone()
            };
            say(
                opt,
                &format!("hdmi stage in {} ({cycles} cycles)", e.name()),
            );
            let t0 = Instant::now();
            let got: Vec<[u16; 3]> = match e {
                Engine::Reference => want.iter().map(|w| w.unwrap_or([0; 3])).collect(),
                Engine::RustHdl => hdmi_stage::run_rusthdl(&input, &mode, cycles)?,
                Engine::Verilator | Engine::Icarus => {
                    let sim = if e == Engine::Verilator {
                        Simulator::Verilator
                    } else {
                        Simulator::Icarus
                    };
                    hdmi_stage::run_verilog(
                        sim,
                        &work.join(format!("{}_hdmi", e.name())),
                        &input,
                        &mode,
                        cycles,
                    )?
                }
            };
            run.time = t0.elapsed();
            if e != Engine::Reference && !modules.iter().any(|m: &String| m == HDMI_TOP) {
                modules.extend(module_names(&hdmi_stage::stage_verilog(&mode)?));
            }
            times.push((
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
                &expected,
                &shifts,
                cam.channels,
                &mut run,
            );
            runs.push(run);
        }
    }

    Ok(Report {
        scene: sc.name.clone(),
        camera: format!(
            "m = {}, {} x {} lenses, {} x {} x {}",
            cam.m,
            cam.lenses.0,
            cam.lenses.1,
            cam.width(),
            cam.height(),
            cam.channels
        ),
        model,
        shifts,
        effects_applied: rendered.report.effects_applied.clone(),
        stages: stage_list,
        modules_built: modules,
        engines: engines.iter().map(|e| e.name()).collect(),
        runs,
        truth,
        no_truth: rendered.report.no_truth.clone(),
        times,
        depth,
    })
}

fn compare_masked_f(got: &[f64], want: &[f64], mask: &[bool], channels: usize) -> ErrorStats {
    let mut s = ErrorStats::default();
    for (p, &ok) in mask.iter().enumerate() {
        if ok {
            for c in 0..channels {
                let i = p * channels + c;
                s.add(got[i], want[i]);
            }
        }
    }
    s
}

/// Compares a core's outputs with the reference: latency at every `in_sof`,
/// frame count and size, then every pixel. Returns the frames it produced
/// (the reference's where it produced none, so the HDMI stage can still run).
#[allow(clippy::too_many_arguments)]
fn check_core(
    e: Engine,
    cfg: &CoreConfig,
    job: &Job,
    out: &[crate::sim::stimulus::OutPixel],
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
        'px: for y in 0..w.height {
            for x in 0..w.width {
                if w.packed(x, y) != g.packed(x, y) {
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
                    break 'px;
                }
            }
        }
    }
    got
}

/// Compares an HDMI run with the software twin symbol by symbol, then decodes
/// every frame and compares it with the reference's refocused frame.
fn check_hdmi(
    got: &[[u16; 3]],
    want: &[Option<[u16; 3]>],
    mode: &crate::reference::video_timing::VideoMode,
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
        x: 0,
        y: 0,
        expected: 0,
        got: 0,
        detail: String::new(),
    };
    run.exact = vec![false; expected.len()];
    let symbol_error = hdmi_stage::first_symbol_mismatch(got, want, mode);
    for (fi, w) in expected.iter().enumerate() {
        let here = Mismatch {
            frame: fi,
            shift: shifts[fi],
            ..base.clone()
        };
        match hdmi_stage::decode_frame(got, mode, fi, channels) {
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
                'px: for y in 0..w.height {
                    for x in 0..w.width {
                        if w.packed(x, y) != d.packed(x, y) {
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
                            break 'px;
                        }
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
