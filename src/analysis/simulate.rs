//! `refocus-hdl simulate SCENE.toml`: a scene end to end.
//!
//! 1. The scene is rendered with only the effects it lists (the render report
//!    says which ran).
//! 2. Only the stages it lists are built, in this order:
//!    - `hdmi_in`: the frame sent as TMDS, once per shift, and received by the
//!      DVI receiver's pixel domain (`dvi_rx_decoder`); each engine's received
//!      frames feed its refocus stage ([`super::hdmi_in_stage`]);
//!    - `refocus`: one core for all the scene's shifts, output frame `i` is the
//!      refocus at `shifts[i]` ([`super::refocus_stage`]);
//!    - with `all_in_focus = true`, the stack core `refocus_stack` over the
//!      scene's shifts fed the raw frame once per view: all-in-focus, depth,
//!      each slice, and its `out_depth` ([`super::stack_stage`]);
//!    - `hdmi`: video timing + TMDS of what each engine's core produced,
//!      decoded back ([`super::hdmi_out_stage`]).
//! 3. Every listed engine runs every built stage: `reference` is the software
//!    model (the yardstick), `rusthdl` rust-hdl's simulator, `verilator` and
//!    `iverilog` the exported Verilog.
//!
//! What the generator would refuse is refused before any work (exit 2), at
//! the scene key that asks for it. The report ([`super::simulate_report`])
//! gives, per shift (and per stack view), bit-exactness of every engine
//! against the reference, the error of the reference's output against each
//! layer's ground truth on its mask (an engine bit-exact with the reference
//! has the same error), the stack's depth against the scene's, the time of
//! every stage, the hardware modules built and the effects applied.

use super::hdmi_out_stage::{self, HdmiInput};
use super::metrics::{compare_masked, ErrorStats};
use super::stack_stage;
use crate::error::{Error, Result};
use crate::hdl::core::{plan, CoreConfig};
use crate::reference::{self, Frame, Interp, Model};
use crate::scene::{self, Scene, Stage};
use crate::sim::engine::Engine;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use super::inject_fault::Fault;
pub use super::simulate_report::{
    fmt_duration, module_names, EngineRun, Mismatch, Report, TruthError,
};

/// Where and how to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Scratch directory for the Verilog simulators.
    pub work: PathBuf,
    /// Print a line as each step starts (to stderr).
    pub progress: bool,
    /// Test only: a fault flipped into one engine's refocus or stack output.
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

fn engine_of(e: scene::Engine) -> Engine {
    match e {
        scene::Engine::Reference => Engine::Reference,
        scene::Engine::Rusthdl => Engine::RustHdl,
        scene::Engine::Verilator => Engine::Verilator,
        scene::Engine::Iverilog => Engine::Icarus,
    }
}

/// A progress line (stderr) when `progress` is on.
pub(super) fn say(progress: bool, msg: &str) {
    if progress {
        eprintln!("simulate: {msg}");
    }
}

/// Loads and runs a scene file.
pub fn simulate_file(path: &Path, opt: &Options) -> Result<Report> {
    let sc = scene::load_scene(path)?;
    simulate_scene(&sc, opt)
}

/// Everything refused before any work: stage order, hardware the generator
/// refuses (a float model, a core or stack that does not fit, linear in the
/// stack), a fault that cannot land.
fn check_scene(sc: &Scene, hw: &[Engine], cfg: &CoreConfig, opt: &Options) -> Result<()> {
    let stages = &sc.simulate.stages;
    let has_refocus = stages.contains(&Stage::Refocus);
    if stages.contains(&Stage::HdmiIn) && !has_refocus {
        return Err(Error::usage(format!(
            "{}: stage hdmi_in feeds the refocus stage: list stages = [\"hdmi_in\", \"refocus\"(, \"hdmi\")]",
            sc.name
        )));
    }
    if has_refocus && !hw.is_empty() {
        if cfg.model == Model::Float {
            return Err(Error::usage(format!(
                "{}: model = \"float\" has no hardware (engines {}): use exact or lut, or only the reference",
                sc.simulate.at.model.as_deref().unwrap_or(&sc.name),
                hw.iter().map(|e| e.name()).collect::<Vec<_>>().join(", ")
            )));
        }
        // Refuse configurations the generator refuses, before any work.
        plan(cfg)?;
    }
    let aif = sc.simulate.all_in_focus;
    let first = sc.simulate.anchor == crate::reference::Anchor::First;
    if aif && first && hw.is_empty() {
        return Err(Error::usage(format!(
            "{}: all_in_focus = true with anchor = \"first\": a focal stack's slices are registered to the central view (anchor centre); drop anchor = \"first\"",
            sc.simulate.at.anchor.as_deref().unwrap_or(&sc.name)
        )));
    }
    if aif && !first && !hw.is_empty() {
        return Err(Error::usage(format!(
            "{}: all_in_focus = true on hardware engines ({}): the stack core refocus_stack is not registered yet (anchor first only); set anchor = \"first\" or list only the reference",
            sc.simulate.at.all_in_focus.as_deref().unwrap_or(&sc.name),
            hw.iter().map(|e| e.name()).collect::<Vec<_>>().join(", ")
        )));
    }
    if aif && !has_refocus {
        return Err(Error::usage(format!(
            "{}: all_in_focus = true needs the refocus stage: list \"refocus\" in stages",
            sc.simulate.at.all_in_focus.as_deref().unwrap_or(&sc.name)
        )));
    }
    let stack_hw = aif && !hw.is_empty();
    if stack_hw {
        stack_stage::check(sc, hw)?;
    }
    if let Some(f) = &opt.inject_fault {
        let cam = &sc.camera;
        f.check(
            hw,
            has_refocus.then_some(sc.simulate.shifts.len()),
            stack_hw.then_some(sc.simulate.shifts.len() + 2),
            cam.width(),
            cam.height(),
        )?;
    }
    Ok(())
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
    let cfg = CoreConfig {
        m: cam.m,
        lenses: cam.lenses,
        channels: cam.channels,
        shifts: shifts.clone(),
        model,
        interp,
        anchor: sc.simulate.anchor,
    };
    check_scene(sc, &hw, &cfg, opt)?;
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

    say(opt.progress, &format!("rendering {}", sc.name));
    let t0 = Instant::now();
    let rendered = scene::render(sc);
    times.push(("render".to_string(), t0.elapsed()));
    let raw = &rendered.raw;

    // The reference (always: it is the yardstick).
    let t0 = Instant::now();
    let expected: Vec<Frame> = if has_refocus {
        shifts
            .iter()
            .map(|&a| reference::refocus_interp(raw, cam.m, a, model, interp, sc.simulate.anchor))
            .collect::<Result<_>>()?
    } else {
        vec![raw.clone(); shifts.len()]
    };
    if has_refocus {
        times.push(("refocus / reference".to_string(), t0.elapsed()));
    }
    let truth = if has_refocus {
        truth_errors(&rendered, &expected, &cfg)?
    } else {
        vec![]
    };
    let mut depth = vec![];
    if sc.simulate.all_in_focus {
        let t0 = Instant::now();
        depth = super::depth_score::score(sc, raw, model, interp)?.0;
        times.push(("all-in-focus / reference".to_string(), t0.elapsed()));
    }

    let mut runs = vec![];
    let mut modules = vec![];
    let mut stage_list = vec![];
    // Per engine, the frames its hdmi_in stage received (input of its refocus stage).
    let mut received: Vec<(Engine, Vec<Frame>)> = vec![];
    if stages.contains(&Stage::HdmiIn) {
        stage_list.push("hdmi_in");
        let so = super::hdmi_in_stage::run_stage(&engines, raw, &shifts, &work, opt.progress)?;
        runs.extend(so.runs);
        modules.extend(so.modules);
        times.extend(so.times);
        received = so.received;
    }

    // Per engine, the frames its refocus stage produced (input of its HDMI stage).
    let mut produced: Vec<(Engine, Vec<Frame>)> = vec![];
    if has_refocus {
        stage_list.push("refocus");
        if !hw.is_empty() {
            let fault = opt.inject_fault.as_ref();
            let so = super::refocus_stage::run_stage(
                &hw,
                &cfg,
                raw,
                &received,
                &expected,
                &work,
                opt.progress,
                fault,
            )?;
            runs.extend(so.stage.runs);
            modules.extend(so.stage.modules);
            times.extend(so.stage.times);
            produced = so.produced;
        }
    }

    let mut stack_views = vec![];
    let mut stack = String::new();
    if sc.simulate.all_in_focus && !hw.is_empty() {
        stage_list.push("stack");
        let scfg = stack_stage::stack_config(sc);
        stack = format!(
            "{} (slices a' = {:?}, focus radius {})",
            crate::hdl::stack::STACK_TOP,
            scfg.shifts,
            scfg.radius
        );
        let fault = opt.inject_fault.as_ref();
        let so = stack_stage::run_stage(&hw, &scfg, raw, &work, opt.progress, fault)?;
        runs.extend(so.stage.runs);
        modules.extend(so.stage.modules);
        times.extend(so.stage.times);
        stack_views = so.views;
    }

    if stages.contains(&Stage::Hdmi) {
        stage_list.push("hdmi");
        let input = HdmiInput {
            expected: &expected,
            produced: has_refocus.then_some(produced.as_slice()),
            shifts: &shifts,
            channels: cam.channels,
        };
        let so = hdmi_out_stage::run_stage(&engines, &input, &work, opt.progress)?;
        runs.extend(so.runs);
        modules.extend(so.modules);
        times.extend(so.times);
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
        stack_views,
        stack,
    })
}

/// Ground truth: the reference's output at each layer's own shift against
/// the layer's known filtering of its texture, on its mask (and `float`'s).
fn truth_errors(
    rendered: &scene::Rendered,
    expected: &[Frame],
    cfg: &CoreConfig,
) -> Result<Vec<TruthError>> {
    let raw = &rendered.raw;
    let mut truth = vec![];
    for t in &rendered.truth {
        if let Some(i) = cfg.shifts.iter().position(|&a| a == t.shift) {
            let fl = match cfg.interp {
                Interp::Nearest => reference::refocus_float(raw, cfg.m, t.shift, cfg.anchor)?,
                Interp::Linear => reference::refocus_linear_float(raw, cfg.m, t.shift, cfg.anchor)?,
            };
            truth.push(TruthError {
                layer: t.layer,
                shift: t.shift,
                model: compare_masked(&expected[i].data, &t.values, &t.mask, cfg.channels),
                float: compare_masked_f(&fl, &t.values, &t.mask, cfg.channels),
            });
        }
    }
    Ok(truth)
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
