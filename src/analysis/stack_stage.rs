//! `simulate`'s focal-stack stage (`[simulate] all_in_focus = true`, SPEC §11)
//! over the hardware engines: the stack core `refocus_stack` built for the
//! scene's shifts (depth index = position in `shifts`), model and
//! interpolation and focus radius (`[simulate] focus_radius`, default 3: the
//! same stack the reference's depth score runs). The scene's raw frame is sent once per view
//! at the core's tightest documented timing with `shift_sel` = 0
//! (all-in-focus), 1 (depth index), `2 + j` (slice `j`), so output frame `v`
//! shows view `v`. Every pixel against [`expected_view`], `out_depth` of every
//! output pixel of every frame against the reference's depth
//! ([`reference_stack`]), and the documented latency.

use super::inject_fault::Fault;
use super::simulate::say;
use super::simulate_report::{module_names, EngineRun, Mismatch, StageRuns};
use crate::error::{Error, Result};
use crate::gen::stack::stack_verilog;
use crate::hdl::stack::expected::{expected_view, reference_stack};
use crate::hdl::stack::{plan, view_name, StackHwConfig};
use crate::reference::Frame;
use crate::scene::{Scene, Stage};
use crate::sim::engine::Engine;
use crate::sim::rusthdl::{run_stack_cfg, StackOut};
use crate::sim::stack::run_exported_stack;
use crate::sim::stimulus::{assemble, build, InCycle, StreamTiming};
use crate::sim::tools::CxxEffort;
use crate::sim::verilog_sim::Simulator;
use std::path::Path;
use std::time::Instant;

/// The stack core a scene's `all_in_focus = true` builds.
pub fn stack_config(sc: &Scene) -> StackHwConfig {
    StackHwConfig {
        m: sc.camera.m,
        lenses: sc.camera.lenses,
        channels: sc.camera.channels,
        shifts: sc.simulate.shifts.clone(),
        model: sc.simulate.model(),
        interp: sc.simulate.interp,
        radius: sc.simulate.focus_radius,
    }
}

/// Refuses, before any work, what `generate --stack` refuses for this
/// scene's stack over the hardware engines `hw`, at the key that asks for it.
pub fn check(sc: &Scene, hw: &[Engine]) -> Result<()> {
    let cfg = stack_config(sc);
    let names: Vec<&str> = hw.iter().map(|e| e.name()).collect();
    let names = names.join(", ");
    let at = |k: &Option<String>| k.clone().unwrap_or_else(|| sc.name.clone());
    let here = at(&sc.simulate.at.all_in_focus);
    let say = |m: String| {
        format!(
            "{here}: all_in_focus = true over engines {names}: {m} (in the scene: [simulate] shifts, [camera] channels or lenses, or engines = [\"reference\"])"
        )
    };
    match plan(&cfg) {
        Ok(_) => Ok(()),
        Err(Error::DoesNotFit(m)) => Err(Error::DoesNotFit(say(m))),
        Err(Error::Usage(m)) => Err(Error::Usage(say(m))),
        Err(e) => Err(e),
    }
}

/// What the stack stage found: its runs and what each output frame shows.
pub struct StackOutcome {
    pub stage: StageRuns,
    pub views: Vec<String>,
}

/// The stimulus and what it must produce.
struct StackJob {
    stim: Vec<InCycle>,
    drain: usize,
    latency: usize,
    /// Per view (= output frame).
    expected: Vec<Frame>,
    /// The reference's depth index, one channel (the same for every frame).
    depth: Frame,
}

impl StackJob {
    fn new(cfg: &StackHwConfig, raw: &Frame) -> Result<Self> {
        let t = plan(cfg)?.timing;
        let st = StreamTiming::tight(
            cfg.width(),
            cfg.height(),
            t.min_line_idle,
            t.min_frame_idle_lines,
        );
        let views: Vec<u8> = (0..cfg.shifts.len() as u8 + 2).collect();
        let frames = vec![raw.clone(); views.len()];
        let expected = views
            .iter()
            .map(|&v| expected_view(cfg, raw, v as usize))
            .collect::<Result<Vec<_>>>()?;
        Ok(StackJob {
            stim: build(&frames, &views, &st),
            drain: t.latency_cycles(st.line_period) + 2 * st.line_period,
            latency: t.latency_cycles(st.line_period),
            expected,
            depth: reference_stack(cfg, raw)?.depth,
        })
    }
}

/// Runs the stack stage in every hardware engine of `hw` on `raw`.
pub fn run_stage(
    hw: &[Engine],
    cfg: &StackHwConfig,
    raw: &Frame,
    work: &Path,
    progress: bool,
    fault: Option<&Fault>,
) -> Result<StackOutcome> {
    let mut out = StageRuns::default();
    let t0 = Instant::now();
    let job = StackJob::new(cfg, raw)?;
    out.times.push((
        format!(
            "stack / reference ({} views: {} slices, focus, depth, composite)",
            job.expected.len(),
            cfg.shifts.len()
        ),
        t0.elapsed(),
    ));
    let (v, _) = stack_verilog(cfg)?;
    out.modules = module_names(&v);
    let cycles = job.stim.len() + job.drain;
    for &e in hw {
        let mut run = EngineRun::start(Stage::Stack, e, cycles)?;
        if run.skipped.is_some() {
            out.runs.push(run);
            continue;
        }
        say(
            progress,
            &format!("stack stage in {} ({cycles} cycles)", e.name()),
        );
        let t0 = Instant::now();
        let got = match e {
            Engine::RustHdl => run_stack_cfg(cfg, &job.stim, job.drain)?,
            Engine::Verilator | Engine::Icarus => {
                let sim = if e == Engine::Verilator {
                    Simulator::Verilator
                } else {
                    Simulator::Icarus
                };
                run_exported_stack(
                    sim,
                    &work.join(format!("{}_stack", e.name())),
                    &v,
                    cfg.channels,
                    &job.stim,
                    job.drain,
                    CxxEffort::for_cycles(cycles),
                )?
            }
            Engine::Reference => continue,
        };
        run.time = t0.elapsed();
        out.times
            .push((format!("stack / {} ({cycles} cycles)", e.name()), run.time));
        check_stack(cfg, &job, &got, &mut run, Fault::on(fault, Stage::Stack, e));
        out.runs.push(run);
    }
    let views = (0..job.expected.len())
        .map(|v| view_name(v, &cfg.shifts))
        .collect();
    Ok(StackOutcome { stage: out, views })
}

/// Latency at every `in_sof`, frame count and size, every pixel of every
/// view, then `out_depth` of every output pixel.
fn check_stack(
    cfg: &StackHwConfig,
    job: &StackJob,
    out: &[StackOut],
    run: &mut EngineRun,
    fault: Option<&Fault>,
) {
    let k = cfg.shifts.len();
    let fail = |frame: usize, detail: String| Mismatch {
        stage: "stack",
        engine: run.engine,
        frame,
        shift: if (2..2 + k).contains(&frame) {
            cfg.shifts[frame - 2]
        } else {
            0
        },
        view: Some(view_name(frame, &cfg.shifts)),
        x: 0,
        y: 0,
        expected: 0,
        got: 0,
        detail,
    };
    let n_views = job.expected.len();
    let mut exact = vec![false; n_views];
    let mut first: Option<Mismatch> = None;
    let ins = job
        .stim
        .iter()
        .enumerate()
        .filter(|(_, i)| i.valid && i.sof)
        .map(|(c, _)| c);
    let outs = out.iter().filter(|p| p.pixel.sof).map(|p| p.pixel.cycle);
    for (fi, (i, o)) in ins.zip(outs).enumerate() {
        if o != i + job.latency {
            run.exact = exact;
            run.mismatch = Some(fail(
                fi,
                format!(
                    "came out {} cycles after its in_sof, documented latency is {}",
                    o as i64 - i as i64,
                    job.latency
                ),
            ));
            return;
        }
    }
    let px: Vec<_> = out.iter().map(|o| o.pixel).collect();
    let (w, h) = (cfg.width(), cfg.height());
    let got = match assemble(&px, w, h, cfg.channels) {
        Ok(mut g) => {
            if let Some(f) = fault {
                f.apply(&mut g);
            }
            g
        }
        Err(msg) => {
            run.exact = exact;
            run.mismatch = Some(fail(0, msg));
            return;
        }
    };
    if got.len() != n_views {
        run.exact = exact;
        run.mismatch = Some(fail(
            got.len().min(n_views),
            format!("{} frames out, expected {n_views}", got.len()),
        ));
        return;
    }
    let n = w * h;
    for (fi, (want, g)) in job.expected.iter().zip(&got).enumerate() {
        let pixel = super::refocus_stage::first_diff(want, g).map(|(x, y)| Mismatch {
            x,
            y,
            expected: want.packed(x, y),
            got: g.packed(x, y),
            ..fail(fi, String::new())
        });
        let depth = || {
            let d = &out[fi * n..(fi + 1) * n];
            (0..n)
                .find(|&i| d[i].depth != job.depth.data[i])
                .map(|i| Mismatch {
                    x: i % w,
                    y: i / w,
                    expected: job.depth.data[i] as u32,
                    got: d[i].depth as u32,
                    ..fail(fi, "out_depth".into())
                })
        };
        match pixel.or_else(depth) {
            None => exact[fi] = true,
            Some(m) => {
                first.get_or_insert(m);
            }
        }
    }
    run.exact = exact;
    run.mismatch = first;
}
