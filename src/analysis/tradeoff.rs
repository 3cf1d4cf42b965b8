//! `refocus-hdl tradeoff`: what each arithmetic choice (`lut` with `F` fraction
//! bits, `exact`) costs in accuracy, time and logic.
//!
//! For every variant:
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
//!   RAMB16, RAMB8, DSP48A1, LUT levels between registers).
//!
//! Every hardware run is also compared with the reference bit for bit.
//!
//! `quick` (for tests) measures fewer variants and puts the hardware on a small
//! core (Verilator then runs that core's stream and is scaled by cycles too).

use super::metrics::{fmt_psnr, ErrorStats};
use super::plot;
use crate::error::{Error, Result};
use crate::gen::core::{core_verilog, CORE_TOP};
use crate::hdl::core::{plan, CoreConfig};
use crate::reference::{self, exact_error_bound, lut_error_bound, Frame, Model};
use crate::scene::{self, Scene};
use crate::sim::engine::{run_hw, Engine, Job};
use crate::sim::stimulus::{assemble, first_mismatch, StreamTiming};
use crate::sim::tools;
use crate::sim::yosys::{synth_xc6s, Resources, XC6SLX45};
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Cycles of one 720p60 frame (1650 × 750, from the video-mode catalogue).
pub const HD720_FRAME_CYCLES: usize =
    crate::reference::video_timing::VideoMode::CEA_720P60.frame_cycles() as usize;
/// Line period of 720p60, for the latency in pixel clocks.
pub const HD720_LINE: usize =
    crate::reference::video_timing::VideoMode::CEA_720P60.h_total() as usize;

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
    /// Bit-exactness problems of any hardware run.
    pub mismatches: Vec<String>,
}

impl Row {
    pub fn name(&self) -> String {
        match self.model {
            Model::Lut { frac_bits } => format!("lut F={frac_bits}"),
            m => m.to_string(),
        }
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

fn noise_frame(w: usize, h: usize, c: usize) -> Frame {
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    Frame::from_fn(w, h, c, |_, _, _| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 56) as u8
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

/// Progress: a bar on a terminal, otherwise one line per step.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    on: bool,
    step: usize,
    total: usize,
    t0: Instant,
}

impl Progress {
    fn new(total: usize, on: bool) -> Self {
        let bar = (on && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:30}] {pos}/{len} {msg}",
                )
                .unwrap()
                .progress_chars("=> "),
            );
            b
        });
        Progress {
            bar,
            on,
            step: 0,
            total,
            t0: Instant::now(),
        }
    }
    fn start(&mut self, what: &str) {
        self.step += 1;
        match &self.bar {
            Some(b) => {
                b.set_message(what.to_string());
                b.set_position((self.step - 1) as u64);
            }
            None if self.on => eprintln!(
                "tradeoff [{:>3}/{}] {:>6.1}s {what}",
                self.step,
                self.total,
                self.t0.elapsed().as_secs_f64()
            ),
            None => {}
        }
    }
    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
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
    let hw: Vec<Model> = opt
        .variants
        .iter()
        .copied()
        .filter(|&v| v != Model::Float)
        .collect();
    let have_yosys = !hw.is_empty() && tools::require("yosys")?;
    let have_verilator = !hw.is_empty() && tools::require("verilator")?;
    let steps =
        1 + opt.variants.len() + hw.len() * (1 + have_yosys as usize + have_verilator as usize);
    let mut pr = Progress::new(steps, opt.progress);

    let cam = &sc.camera;
    let m = cam.m;
    pr.start(&format!("rendering {}", sc.name));
    let rendered = scene::render(&sc);
    let frame = rendered.raw.clone();
    let noise = noise_frame(frame.width, frame.height, frame.channels);
    let float_scene = reference::refocus_float(&frame, m, opt.shift)?;
    let float_noise = reference::refocus_float(&noise, m, opt.shift)?;
    let reps = if opt.quick { 3 } else { 9 };

    let mut rows = vec![];
    for &v in &opt.variants {
        pr.start(&format!("{v}: accuracy and reference time"));
        let out8 = |f: &Frame, a: i64| -> Result<Vec<f64>> {
            Ok(match v {
                Model::Float => reference::refocus_float(f, m, a)?,
                _ => reference::refocus(f, m, a, v)?
                    .data
                    .iter()
                    .map(|&x| x as f64)
                    .collect(),
            })
        };
        let stats = |got: &[f64], want: &[f64]| {
            let mut s = ErrorStats::default();
            for (&g, &w) in got.iter().zip(want) {
                s.add(g, w);
            }
            s
        };
        let scene_err = stats(&out8(&frame, opt.shift)?, &float_scene);
        let noise_err = stats(&out8(&noise, opt.shift)?, &float_noise);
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
            match v {
                Model::Float => {
                    std::hint::black_box(reference::refocus_float(&frame, m, opt.shift)?);
                }
                _ => {
                    std::hint::black_box(reference::refocus(&frame, m, opt.shift, v)?);
                }
            }
            times.push(t0.elapsed().as_secs_f64());
        }
        let latency = match v {
            Model::Float => None,
            _ => Some(plan(&opt.core_config(v))?.2.latency_cycles(HD720_LINE)),
        };
        rows.push(Row {
            model: v,
            bound: match v {
                Model::Float => None,
                Model::Exact => Some(exact_error_bound()),
                Model::Lut { frac_bits } => Some(lut_error_bound(m, frac_bits)),
            },
            scene: scene_err,
            noise: noise_err,
            truth,
            latency,
            ref_s: median(times),
            rusthdl_hz: None,
            verilator_s: None,
            verilator_build_s: None,
            resources: None,
            mismatches: vec![],
        });
    }

    for row in rows.iter_mut().filter(|r| r.model != Model::Float) {
        let v = row.model;
        let tag = match v {
            Model::Lut { frac_bits } => format!("lut{frac_bits}"),
            _ => "exact".into(),
        };
        // rust-hdl on the reduced core
        let small = opt.small_config(v);
        pr.start(&format!(
            "{v}: rust-hdl on {} x {} lenses",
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
            pr.start(&format!("{v}: Verilator"));
            if opt.quick {
                let dir = opt.work.join(format!("{tag}_verilator"));
                let t0 = Instant::now();
                let (hz, mm) = run_small(Engine::Verilator, &small, &dir)?;
                let total = t0.elapsed().as_secs_f64();
                let cycles = total * hz;
                let mut runs = vec![];
                for _ in 0..3 {
                    let t0 = Instant::now();
                    tools::run(&mut std::process::Command::new("./obj/Vstream_tb"), &dir)?;
                    runs.push(t0.elapsed().as_secs_f64());
                }
                let run = median(runs);
                row.verilator_build_s = Some((total - run).max(0.0));
                row.verilator_s = Some(HD720_FRAME_CYCLES as f64 * run / cycles);
                row.mismatches.extend(mm);
            } else {
                let (build, run, mm) = verilator_full_frame(
                    &opt.core_config(v),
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
            let cfg = if opt.quick {
                small.clone()
            } else {
                opt.core_config(v)
            };
            pr.start(&format!("{v}: Yosys synth_xilinx xc6s"));
            let (verilog, _) = core_verilog(&cfg)?;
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
            "Accuracy: against `float` at a' = {} on the rendered scene ({} x {} x {}) and on a uniform noise frame of the same size; \
             PSNR vs truth: each layer with an integer shift refocused at its own shift, on its truth mask, pooled.",
            opt.shift, frame.width, frame.height, frame.channels
        ),
        format!(
            "Latency: `CoreTiming::latency_cycles({HD720_LINE})` (input pixel to the same output pixel) of the {} x {}-lens core.",
            opt.lenses.0, opt.lenses.1
        ),
        format!("Reference: `reference::refocus` on the scene frame, release build, median of {reps} runs."),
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

/// The reduced core in `engine` on a noise frame at tight timing: cycles per
/// second of the whole run, and any mismatch with the reference.
fn run_small(engine: Engine, cfg: &CoreConfig, dir: &Path) -> Result<(f64, Vec<String>)> {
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

/// One whole 720p frame through the full core in Verilator: build time, run
/// time (median of 3 runs of the built binary), mismatches.
fn verilator_full_frame(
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

/// The resource a core uses the largest share of, and that share (0..1).
pub fn scarcest(x: &Resources) -> (&'static str, f64) {
    let c = XC6SLX45;
    [
        ("LUT", x.lut as f64 / c.lut as f64),
        ("FF", x.ff as f64 / c.ff as f64),
        ("block RAM", x.ramb16_equiv() / c.ramb16 as f64),
        ("DSP48A1", x.dsp as f64 / c.dsp as f64),
    ]
    .into_iter()
    .fold(("LUT", -1.0), |a, b| if b.1 > a.1 { b } else { a })
}

fn opt_f(v: Option<f64>, digits: usize) -> String {
    v.map_or("n/a".into(), |x| format!("{x:.digits$}"))
}

impl Tradeoff {
    fn cells(&self, r: &Row) -> Vec<String> {
        let res = r.resources.as_ref();
        let ru = |f: fn(&Resources) -> usize| res.map_or("n/a".into(), |x| f(x).to_string());
        let hw = r.model != Model::Float;
        let dash = |s: String| if hw { s } else { "-".into() };
        vec![
            r.name(),
            r.bound.map_or("-".into(), |b| format!("{b:.3}")),
            format!("{:.3}", r.scene.max_abs),
            format!("{:.4}", r.scene.mean_abs()),
            fmt_psnr(r.scene.psnr()),
            format!("{:.3}", r.noise.max_abs),
            format!("{:.4}", r.noise.mean_abs()),
            fmt_psnr(r.noise.psnr()),
            r.truth.map_or("n/a".into(), |t| fmt_psnr(t.psnr())),
            r.latency.map_or("-".into(), |l| l.to_string()),
            format!("{:.2}", r.ref_s * 1e3),
            dash(opt_f(r.rusthdl_s(), 0)),
            dash(opt_f(r.verilator_s, 3)),
            dash(ru(|x| x.lut)),
            dash(ru(|x| x.ff)),
            dash(ru(|x| x.ramb16)),
            dash(ru(|x| x.ramb8)),
            dash(ru(|x| x.dsp)),
            dash(ru(|x| x.lut_levels)),
        ]
    }

    const HEADER: [&'static str; 19] = [
        "model",
        "bound",
        "scene max",
        "scene mean",
        "scene PSNR dB",
        "noise max",
        "noise mean",
        "noise PSNR dB",
        "truth PSNR dB",
        "latency clk",
        "ref ms/frame",
        "rust-hdl s/frame",
        "Verilator s/frame",
        "LUT",
        "FF",
        "RAMB16",
        "RAMB8",
        "DSP48A1",
        "LUT levels",
    ];

    /// The CSV file (one row per variant, the columns of the Markdown table
    /// plus the Verilator build time).
    pub fn csv(&self) -> String {
        let mut s = Self::HEADER.join(",");
        s.push_str(",Verilator build s,mismatches\n");
        for r in &self.rows {
            let mut c = self.cells(r);
            c.push(opt_f(r.verilator_build_s, 1));
            c.push(r.mismatches.len().to_string());
            s.push_str(&c.join(","));
            s.push('\n');
        }
        s
    }

    /// The variant this measurement recommends: among those within 1 LSB of
    /// float on both frames, the one using the smallest share of the XC6SLX45's
    /// scarcest resource for it (LUT, FF, block RAM in RAMB16 equivalents, DSP),
    /// then the fewest LUTs; `None` when nothing was synthesised.
    pub fn recommended(&self) -> Option<&Row> {
        self.rows
            .iter()
            .filter(|r| r.model != Model::Float && r.resources.is_some())
            .filter(|r| r.scene.max_abs <= 1.0 && r.noise.max_abs <= 1.0)
            .min_by(|a, b| {
                let key = |r: &Row| {
                    let x = r.resources.as_ref().unwrap();
                    (scarcest(x).1, x.lut)
                };
                key(a).partial_cmp(&key(b)).unwrap()
            })
    }

    /// The Markdown report.
    pub fn markdown(&self, command: &str) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# Accuracy versus cost of the arithmetic models\n");
        let _ = writeln!(
            s,
            "Configuration: {}; realistic frame: {}.\n",
            self.config, self.scene
        );
        let _ = writeln!(
            s,
            "Generated by `{command}` in {:.0} s.\n",
            self.wall.as_secs_f64()
        );
        let _ = writeln!(s, "| {} |", Self::HEADER.join(" | "));
        let _ = writeln!(s, "|{}", "---|".repeat(Self::HEADER.len()));
        for r in &self.rows {
            let _ = writeln!(s, "| {} |", self.cells(r).join(" | "));
        }
        let _ = writeln!(s, "\nErrors are in 8-bit levels; `bound` is the proven worst case against float \
            (`reference::bound`); `float` is the yardstick (its own truth PSNR is the best any model can reach).\n");
        let _ = writeln!(s, "How each column was measured:\n");
        for m in &self.method {
            let _ = writeln!(s, "- {m}");
        }
        let _ = writeln!(
            s,
            "- Capacity of the XC6SLX45: {} LUT, {} FF, {} RAMB16, {} DSP48A1.",
            XC6SLX45.lut, XC6SLX45.ff, XC6SLX45.ramb16, XC6SLX45.dsp
        );
        let bad: Vec<String> = self
            .rows
            .iter()
            .flat_map(|r| r.mismatches.clone())
            .collect();
        if bad.is_empty() {
            let _ = writeln!(s, "\nAll hardware runs were bit-exact with the reference.");
        } else {
            let _ = writeln!(s, "\n**Mismatches:** {}", bad.join("; "));
        }
        if let Some(r) = self.recommended() {
            let x = r.resources.as_ref().unwrap();
            let (what, share) = scarcest(x);
            let _ = writeln!(
                s,
                "\nCheapest variant within 1 LSB of float on both frames (smallest share of the scarcest \
                 XC6SLX45 resource, then fewest LUTs): **{}** (max error {:.3} / {:.3}, {} LUT, {} FF, \
                 {} RAMB16 + {} RAMB8, {} DSP48A1; scarcest: {what} {:.1}%).",
                r.name(),
                r.scene.max_abs,
                r.noise.max_abs,
                x.lut,
                x.ff,
                x.ramb16,
                x.ramb8,
                x.dsp,
                100.0 * share
            );
        }
        s
    }

    /// Writes `tradeoff.md`, `tradeoff.csv` and `tradeoff.png` into `dir`.
    pub fn write(&self, dir: &Path, command: &str) -> Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let md = dir.join("tradeoff.md");
        let csv = dir.join("tradeoff.csv");
        let png = dir.join("tradeoff.png");
        let mut text = self.markdown(command);
        if plot::plot(self, &png)? {
            text.push_str("\n![accuracy versus cost](tradeoff.png)\n");
        } else {
            text.push_str("\n(The figure has no text: no usable font was found.)\n\n![accuracy versus cost](tradeoff.png)\n");
        }
        std::fs::write(&md, text).map_err(|e| Error::io(&md, e))?;
        std::fs::write(&csv, self.csv()).map_err(|e| Error::io(&csv, e))?;
        Ok(vec![md, csv, png])
    }
}
