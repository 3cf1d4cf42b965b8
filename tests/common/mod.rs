//! Cases shared by the core tests: the same configurations and stimuli run in
//! rust-hdl's simulator, Icarus and Verilator, each against the reference.
#![allow(dead_code)]

pub mod hdmi;
pub mod linear_model;
pub mod pipe_tb;
pub mod stack_case;

use refocus_hdl::hdl::core::{plan, CoreConfig};
use refocus_hdl::reference::{Frame, Model};
use refocus_hdl::sim::engine::{check, Engine, Job};
use refocus_hdl::sim::stimulus::{append, build, push_aborted_frame, InCycle, StreamTiming};
use std::path::PathBuf;

pub struct Lfsr(u32);
impl Lfsr {
    pub fn new(seed: u32) -> Self {
        Lfsr(seed.wrapping_mul(2654435761) | 1)
    }
    pub fn next(&mut self) -> u32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        self.0
    }
}

/// Frame contents that stress different things; `kind` cycles through them.
pub fn test_frame(w: usize, h: usize, c: usize, kind: usize, seed: u32) -> Frame {
    let mut r = Lfsr::new(seed);
    match kind % 6 {
        0 | 5 => Frame::from_fn(w, h, c, |_, _, _| (r.next() >> 24) as u8),
        // Saturation: every LUT entry at its largest.
        1 => Frame::filled(w, h, c, 255),
        // One bright pixel (per channel at different places) on black.
        2 => {
            let (px, py) = ((seed as usize * 7) % w, (seed as usize * 3) % h);
            Frame::from_fn(w, h, c, |x, y, ch| {
                if x == (px + ch) % w && y == py {
                    255
                } else {
                    0
                }
            })
        }
        // Nyquist checkerboard.
        3 => Frame::from_fn(w, h, c, |x, y, _| if (x + y) % 2 == 0 { 255 } else { 0 }),
        // Edge lenses bright, interior dark: the clamp must replicate them.
        _ => Frame::from_fn(w, h, c, |x, y, _| {
            let m_edge = x < 2 || y < 2 || x + 2 >= w || y + 2 >= h;
            if m_edge {
                200 + (r.next() >> 29) as u8
            } else {
                (r.next() >> 27) as u8
            }
        }),
    }
}

pub fn workdir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("core")
        .join(name)
}

/// Small lens counts that vary with m (odd and even, not square).
pub fn small_lenses(m: usize) -> (usize, usize) {
    (3 + m % 3, 2 + m % 2)
}

/// One frame per shift of `cfg` (then one more), contents cycling through
/// [`test_frame`], at the tightest timing the core allows.
pub fn frames_job(cfg: &CoreConfig, seed: u32) -> Job {
    let (_, _, t) = plan(cfg).unwrap();
    let st = StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        t.min_line_idle,
        t.min_frame_idle_lines,
    );
    let n = cfg.shifts.len();
    let frames: Vec<Frame> = (0..=n)
        .map(|i| {
            test_frame(
                cfg.width(),
                cfg.height(),
                cfg.channels,
                i + seed as usize,
                seed * 17 + i as u32,
            )
        })
        .collect();
    let sels: Vec<u8> = (0..=n).map(|i| (i % n) as u8).collect();
    Job::new(cfg, &frames, &sels, &st).unwrap()
}

/// Irregular idle gaps (at or above the documented minimum) between lines and frames.
pub fn irregular_job(cfg: &CoreConfig, seed: u32) -> Job {
    let (_, _, t) = plan(cfg).unwrap();
    let mut st = StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        t.min_line_idle,
        t.min_frame_idle_lines,
    );
    st.line_period = cfg.width() + t.min_line_idle; // exactly the minimum
                                                    // The frame idle is counted in periods of the frame's last line, which
                                                    // here are up to 8 cycles longer: leave room for that.
    st.frame_lines = cfg.height() + t.min_frame_idle_lines * 2 + 2;
    let mut r = Lfsr::new(seed);
    st.extra_idle = (0..4 * cfg.height())
        .map(|_| (r.next() % 9) as usize)
        .collect();
    let frames: Vec<Frame> = (0..3)
        .map(|i| test_frame(cfg.width(), cfg.height(), cfg.channels, 0, seed + i))
        .collect();
    let sels: Vec<u8> = (0..3).map(|i| (i % cfg.shifts.len()) as u8).collect();
    Job::new(cfg, &frames, &sels, &st).unwrap()
}

/// A frame cut by a reset in its middle, then two clean frames.
pub fn reset_job(cfg: &CoreConfig, seed: u32) -> Job {
    let (_, _, t) = plan(cfg).unwrap();
    let st = StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        t.min_line_idle,
        t.min_frame_idle_lines,
    );
    let w = cfg.width();
    let h = cfg.height();
    let junk = test_frame(w, h, cfg.channels, 0, seed + 100);
    let frames: Vec<Frame> = (0..2)
        .map(|i| test_frame(w, h, cfg.channels, 0, seed + i))
        .collect();
    let sels = vec![0u8, (1 % cfg.shifts.len()) as u8];
    let mut job = Job::new(cfg, &frames, &sels, &st).unwrap();
    let mut stim: Vec<InCycle> = build(&[], &[], &st);
    let from = push_aborted_frame(&mut stim, &junk, 0, w * h / 2 + w / 3, &st);
    append(&mut stim, &frames, &sels, &st);
    job.stim = stim;
    job.valid_from = from;
    job.latency = Some(t.latency_cycles(st.line_period));
    job
}

pub fn run(engine: Engine, cfg: &CoreConfig, job: &Job, name: &str) {
    if let Some(tool) = engine.tool() {
        if !refocus_hdl::sim::tools::require(tool).unwrap() {
            return;
        }
    }
    match check(
        engine,
        cfg,
        job,
        &workdir(&format!("{}_{name}", engine.name())),
    ) {
        Ok(None) => {}
        Ok(Some(msg)) => panic!("{name} {cfg:?}: {msg}"),
        Err(e) => panic!("{name} {cfg:?}: {e}"),
    }
}

/// Shifts −2m..=2m split into cores of at most 16 (shift_sel is 4 bits).
pub fn shift_groups(m: usize) -> Vec<Vec<i64>> {
    let all: Vec<i64> = (-2 * m as i64..=2 * m as i64).collect();
    let n = all.len().div_ceil(16);
    let per = all.len().div_ceil(n);
    all.chunks(per).map(|c| c.to_vec()).collect()
}

pub const MODELS: [Model; 4] = [
    Model::Exact,
    Model::Lut { frac_bits: 0 },
    Model::Lut { frac_bits: 4 },
    Model::Lut { frac_bits: 8 },
];

/// The special configurations every engine runs (besides the sweeps).
pub fn special_configs() -> Vec<(&'static str, CoreConfig)> {
    let c = |m, lenses, channels, shifts: Vec<i64>, model| CoreConfig {
        m,
        lenses,
        channels,
        shifts,
        model,
        interp: Default::default(),
    };
    vec![
        (
            "paper_small",
            c(6, (5, 4), 3, vec![4], Model::Lut { frac_bits: 4 }),
        ),
        ("paper_small_exact", c(6, (5, 4), 3, vec![4], Model::Exact)),
        (
            "negative",
            c(5, (4, 3), 1, vec![-7], Model::Lut { frac_bits: 4 }),
        ),
        (
            "m16",
            c(
                16,
                (2, 2),
                3,
                vec![0, 5, 16, -3],
                Model::Lut { frac_bits: 12 },
            ),
        ),
        ("m16_exact", c(16, (2, 2), 1, vec![1, -16], Model::Exact)),
        ("m14_exact", c(14, (2, 2), 1, vec![3], Model::Exact)),
        (
            "m7_large_shift",
            c(7, (3, 3), 3, vec![21, -21], Model::Lut { frac_bits: 4 }),
        ),
        (
            "one_lens_row",
            c(4, (5, 1), 1, vec![3, 8], Model::Lut { frac_bits: 2 }),
        ),
    ]
}

/// A frame cut short (no reset), then three clean frames: the core drops the
/// cut frame and the one after it, and the last two come out right.
pub fn truncated_job(cfg: &CoreConfig, seed: u32) -> Job {
    let (_, _, t) = plan(cfg).unwrap();
    let st = StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        t.min_line_idle,
        t.min_frame_idle_lines,
    );
    let (w, h) = (cfg.width(), cfg.height());
    let cut = test_frame(w, h, cfg.channels, 0, seed + 50);
    let frames: Vec<Frame> = (0..3)
        .map(|i| test_frame(w, h, cfg.channels, i, seed + i as u32))
        .collect();
    let sels = vec![0u8; 3];
    let mut stim: Vec<InCycle> = build(&[], &[], &st);
    // The cut frame: its first lines only, then the usual frame gap.
    let lines = (h / 2).max(1);
    let short = Frame::from_fn(w, lines, cfg.channels, |x, y, c| cut.get(x, y, c));
    let mut short_t = st.clone();
    short_t.frame_lines = lines + t.min_frame_idle_lines + 1;
    append(&mut stim, &[short], &[0], &short_t);
    let start = stim.len();
    append(&mut stim, &frames, &sels, &st);
    let mut job = Job::new(cfg, &frames[1..], &sels[1..], &st).unwrap();
    job.valid_from = start + st.line_period * st.frame_lines;
    job.stim = stim;
    job.latency = Some(t.latency_cycles(st.line_period));
    job
}
