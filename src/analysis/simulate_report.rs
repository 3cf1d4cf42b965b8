//! What `simulate` found ([`Report`]) and the text it prints: per stage and
//! engine the bit-exactness against the reference ([`EngineRun`], the first
//! differing pixel as a [`Mismatch`]), the error against each layer's ground
//! truth, the focal stack's depth score, the time of every stage.

use super::hdmi_stage::HDMI_TOP;
use super::metrics::{fmt_psnr, ErrorStats};
use crate::reference::Model;
use crate::scene::Stage;
use crate::sim::engine::Engine;
use crate::sim::tools;
use std::fmt::Write as _;
use std::time::Duration;

/// The first pixel where an engine differs from the reference.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mismatch {
    /// `hdmi_in`, `refocus`, `stack` or `hdmi`.
    pub stage: &'static str,
    pub engine: &'static str,
    /// Output frame (= index into the scene's shifts; the stack: the view).
    pub frame: usize,
    pub shift: i64,
    /// The stack stage: what the frame shows (all-in-focus, depth, a slice);
    /// `None`: the refocus at `shift`.
    pub view: Option<String>,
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
        let what = match &self.view {
            Some(v) => v.clone(),
            None => format!("a' = {}", self.shift),
        };
        write!(
            f,
            "{} stage, engine {}: frame {} ({what}) pixel (x={}, y={}): expected {:06x}, got {:06x}",
            self.stage, self.engine, self.frame, self.x, self.y, self.expected, self.got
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
    /// Per output frame (shift; the stack: view): identical to the reference?
    pub exact: Vec<bool>,
    pub mismatch: Option<Mismatch>,
}

impl EngineRun {
    /// A run of `stage` in `engine` over `cycles` clock cycles (0 for the
    /// reference), marked skipped when the engine's simulator is not installed
    /// (an error instead under `REFOCUS_REQUIRE_TOOLS=1`).
    pub fn start(stage: Stage, engine: Engine, cycles: usize) -> crate::error::Result<Self> {
        let mut run = EngineRun {
            stage,
            engine: engine.name(),
            skipped: None,
            time: Duration::ZERO,
            cycles: if engine == Engine::Reference {
                0
            } else {
                cycles
            },
            exact: vec![],
            mismatch: None,
        };
        if let Some(tool) = engine.tool() {
            if !tools::require(tool)? {
                run.skipped = Some(format!("{tool} not installed"));
            }
        }
        Ok(run)
    }
}

/// Runs, built modules and times of one stage over the engines.
#[derive(Clone, Debug, Default)]
pub struct StageRuns {
    pub runs: Vec<EngineRun>,
    /// Verilog module names of the stage's hardware (empty if none was built).
    pub modules: Vec<String>,
    pub times: Vec<(String, Duration)>,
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
    /// With `all_in_focus = true` and hardware engines: what each frame of the
    /// stack stage shows (view `v` = frame `v`), and the stack's description.
    pub stack_views: Vec<String>,
    pub stack: String,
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
        let ran = |r: &&EngineRun| r.skipped.is_none();
        for (i, &a) in self.shifts.iter().enumerate() {
            let _ = write!(s, "shift a' = {a}:");
            for r in self
                .runs
                .iter()
                .filter(ran)
                .filter(|r| r.stage != Stage::Stack)
            {
                let _ = write!(
                    s,
                    " {}/{} {};",
                    stage_name(r.stage),
                    r.engine,
                    verdict(r, i)
                );
            }
            let _ = writeln!(s);
            self.truth_lines(&mut s, a);
        }
        for l in &self.no_truth {
            let _ = writeln!(s, "note: layer {l} has a fractional shift: no ground truth");
        }
        if !self.stack_views.is_empty() {
            let _ = writeln!(
                s,
                "stack {}, one frame per view (pixels and out_depth):",
                self.stack
            );
            for (v, name) in self.stack_views.iter().enumerate() {
                let _ = write!(s, "  view {v}, {name}:");
                for r in self
                    .runs
                    .iter()
                    .filter(ran)
                    .filter(|r| r.stage == Stage::Stack)
                {
                    let _ = write!(s, " stack/{} {};", r.engine, verdict(r, v));
                }
                let _ = writeln!(s);
            }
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

    /// The ground-truth lines of shift `a`.
    fn truth_lines(&self, s: &mut String, a: i64) {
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
}

fn verdict(r: &EngineRun, frame: usize) -> &'static str {
    if r.exact.get(frame).copied().unwrap_or(false) {
        "bit-exact"
    } else {
        "MISMATCH"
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

pub fn stage_name(s: Stage) -> &'static str {
    match s {
        Stage::HdmiIn => "hdmi_in",
        Stage::Refocus => "refocus",
        Stage::Hdmi => "hdmi",
        Stage::Stack => "stack",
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
