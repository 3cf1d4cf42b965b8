//! Focal stack and all-in-focus (SPEC §11), integer and deterministic.
//!
//! For the shift list `a'_0 < … < a'_{K−1}`: every slice `I_j` is the reference
//! refocus at `a'_j` (the stack's model, interpolation and anchor: `centre`
//! keeps the slices registered), `F_j` its focus measure
//! ([`crate::reference::focus`]), and per pixel
//!
//! ```text
//!   depth(x, y) = the smallest j with F_j(x, y) = max_i F_i(x, y)   (ties → lower index)
//!   AIF(x, y)   = I_depth(x, y)(x, y)                                (all channels)
//! ```
//!
//! The slices are visited in index order and a later slice replaces the choice only
//! when its measure is strictly greater: that is the tie rule, and it is what a
//! streaming hardware comparator does too. No slice is kept: each one is refocused
//! into the same buffer, measured, and folded into the running choice, so the
//! memory is a few frames whatever `K`. With `threads > 1` the list is cut into
//! contiguous runs, one per thread, and the runs are merged in index order with
//! the same strict comparison (so the result is identical).
//!
//! Stacks with a window radius up to `stack_select::MAX_FAST_RADIUS` take the
//! fused path: the slices made from one shared view split of the input
//! (nearest: `stack_slices`; linear: `stack_linear`, `stack_linear_lut`), each
//! row measured and folded in as it is made, in the slices' planar row layout
//! (`stack_select`); the rest (larger windows, sums beyond 16 bits) refocuses
//! each slice with the reference and measures it (`stack_choice`). Checked against a
//! brute-force model in `tests/stack.rs` and the plain path in `tests/stack_linear.rs`.

pub mod arith;
pub mod choice;
pub mod linear;
pub mod linear_exact;
pub mod linear_lut;
pub mod plain;
pub mod select;
pub mod slices;
pub mod views;

use crate::error::{Error, Result};
use crate::reference::anchor::Anchor;
pub use crate::reference::depth_colour::depth_colour;
use crate::reference::focus::MAX_RADIUS;
use crate::reference::frame::Frame;
use crate::reference::interp::Interp;
use crate::reference::model::Model;
use choice::{finish, run, Choice};
use linear::{LinSlicer, LinViews};
use select::{PlanarChoice, PlanarMeasure, MAX_FAST_RADIUS};
use slices::{interleave, RowSink, RowSlicer, SliceRows};
use views::Views;

/// Most slices a depth map can index in 8 bits.
pub const MAX_SLICES: usize = 256;

/// What the stack computes.
#[derive(Clone, Debug, PartialEq)]
pub struct StackConfig {
    /// The slices' shifts, in the order of their depth index.
    pub shifts: Vec<i64>,
    pub model: Model,
    pub interp: Interp,
    /// Focus window radius (`(2r+1)²` pixels).
    pub radius: usize,
    /// Which view stays in place (SPEC §2); SPEC §11's stacks are `centre`.
    pub anchor: Anchor,
}

/// The all-in-focus composite and its depth map.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AllInFocus {
    /// One channel: the index of the chosen slice (0 = `shifts[0]`).
    pub depth: Frame,
    /// Every pixel from its chosen slice.
    pub image: Frame,
}

impl StackConfig {
    pub fn check(&self) -> Result<()> {
        if self.shifts.is_empty() || self.shifts.len() > MAX_SLICES {
            return Err(Error::usage(format!(
                "a focal stack needs 1..={MAX_SLICES} shifts (an 8-bit depth index), got {}",
                self.shifts.len()
            )));
        }
        if self.radius > MAX_RADIUS {
            return Err(Error::usage(format!(
                "focus window radius {} is out of range 0..={MAX_RADIUS}",
                self.radius
            )));
        }
        Ok(())
    }
}

/// One slice: the reference refocus under the stack's model, interpolation and anchor.
pub fn slice(frame: &Frame, m: usize, shift: i64, cfg: &StackConfig) -> Result<Frame> {
    plain::slice(frame, m, shift, cfg.model, cfg.interp, cfg.anchor)
}

/// The shared view split of the fused path (nearest or linear).
enum Fast {
    Nearest(Views),
    Linear(LinViews),
}

/// The shared view split when the fused path applies (`None`: the plain path).
fn fast_views(frame: &Frame, m: usize, cfg: &StackConfig, threads: usize) -> Result<Option<Fast>> {
    if cfg.radius > MAX_FAST_RADIUS {
        return Ok(None);
    }
    crate::reference::refocus::check_geometry(frame.width, frame.height, m)?;
    crate::reference::refocus::check_model(cfg.model)?;
    let (s, model, a) = (&cfg.shifts, cfg.model, cfg.anchor);
    Ok(match cfg.interp {
        Interp::Nearest => Views::new_threads(frame, m, s, model, a, threads).map(Fast::Nearest),
        Interp::Linear => LinViews::new(frame, m, s, model, a, threads).map(Fast::Linear),
    })
}

/// Slices `range` of the stack from the shared views, each row measured and
/// folded in as it is made (`stack_slices` or `stack_linear`, `stack_select`);
/// with `emit`, `on_slice(j, I_j)` sees each slice in sensor order.
fn run_fast(
    v: &Fast,
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    range: std::ops::Range<usize>,
    emit: bool,
    on_slice: impl FnMut(usize, &Frame) -> Result<()>,
) -> Result<PlanarChoice> {
    let shifts = &cfg.shifts[range.clone()];
    match v {
        Fast::Nearest(v) => {
            let s = RowSlicer::new(v, shifts);
            run_fast_with(s, frame, m, cfg, range, emit, on_slice)
        }
        Fast::Linear(v) => {
            let s = LinSlicer::new(v, shifts);
            run_fast_with(s, frame, m, cfg, range, emit, on_slice)
        }
    }
}

fn run_fast_with(
    slicer: impl SliceRows,
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    range: std::ops::Range<usize>,
    emit: bool,
    on_slice: impl FnMut(usize, &Frame) -> Result<()>,
) -> Result<PlanarChoice> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above); the code is the same
        // safe integer Rust, only compiled for 256-bit vectors.
        return unsafe { run_fast_avx2(slicer, frame, m, cfg, range, emit, on_slice) };
    }
    run_fast_body(slicer, frame, m, cfg, range, emit, on_slice)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_fast_avx2(
    slicer: impl SliceRows,
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    range: std::ops::Range<usize>,
    emit: bool,
    on_slice: impl FnMut(usize, &Frame) -> Result<()>,
) -> Result<PlanarChoice> {
    run_fast_body(slicer, frame, m, cfg, range, emit, on_slice)
}

#[inline(always)]
fn run_fast_body(
    mut slicer: impl SliceRows,
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    range: std::ops::Range<usize>,
    emit: bool,
    mut on_slice: impl FnMut(usize, &Frame) -> Result<()>,
) -> Result<PlanarChoice> {
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let (ns, nt) = (w / m, h / m);
    let mut choice = PlanarChoice::new(m, c, ns, nt);
    let mut measure = PlanarMeasure::new(m, c, ns, nt, cfg.radius);
    let mut buf = if emit {
        Frame::new(w, h, c)
    } else {
        Frame::new(0, 0, c)
    };
    for j in range {
        let first = choice.empty;
        let mut sink = Fold {
            measure: &mut measure,
            choice: &mut choice,
            first,
            index: j as u8,
            emit: emit.then_some(&mut buf),
            m,
        };
        slicer.slice_rows(cfg.shifts[j], &mut sink);
        measure.finish(&mut choice, first, j as u8);
        choice.empty = false;
        if emit {
            on_slice(j, &buf)?;
        }
    }
    Ok(choice)
}

/// Each row of a slice measured and folded in as it is made (and, when the
/// slice is wanted, interleaved into a frame).
struct Fold<'a> {
    measure: &'a mut PlanarMeasure,
    choice: &'a mut PlanarChoice,
    first: bool,
    index: u8,
    emit: Option<&'a mut Frame>,
    m: usize,
}

impl RowSink for Fold<'_> {
    #[inline(always)]
    fn slot(&mut self, y: usize) -> &mut [u8] {
        self.measure.slot(y)
    }

    #[inline(always)]
    fn done(&mut self, y: usize) {
        if let Some(f) = self.emit.as_mut() {
            let (c, m) = (f.channels, self.m);
            let n = f.width * c;
            let row = self.measure.slot(y);
            interleave(row, m, f.width / m, c, &mut f.data[y * n..(y + 1) * n]);
        }
        self.measure.push(self.choice, self.first, self.index, y);
    }
}

fn finish_planar(choice: PlanarChoice, threads: usize) -> AllInFocus {
    let (depth, image) = choice.into_frames(threads);
    AllInFocus { depth, image }
}

/// The all-in-focus image and depth map on one thread; `on_slice(j, I_j)` is
/// called with every slice in index order (to save it, say) before it is folded in.
pub fn all_in_focus_with(
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    on_slice: impl FnMut(usize, &Frame) -> Result<()>,
) -> Result<AllInFocus> {
    cfg.check()?;
    let all = 0..cfg.shifts.len();
    if let Some(v) = fast_views(frame, m, cfg, 1)? {
        return Ok(finish_planar(
            run_fast(&v, frame, m, cfg, all, true, on_slice)?,
            1,
        ));
    }
    let choice = run(frame, m, cfg, all, on_slice)?;
    Ok(finish(frame, choice))
}

/// The all-in-focus image and depth map, the slices shared among `threads`
/// threads (1 = this thread only). The result does not depend on `threads`.
pub fn all_in_focus(
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    threads: usize,
) -> Result<AllInFocus> {
    cfg.check()?;
    let k = cfg.shifts.len();
    let t = threads.clamp(1, k);
    let bounds: Vec<usize> = (0..=t).map(|i| i * k / t).collect();
    let none = |_: usize, _: &Frame| Ok(());
    if let Some(v) = fast_views(frame, m, cfg, t)? {
        if t == 1 {
            return Ok(finish_planar(
                run_fast(&v, frame, m, cfg, 0..k, false, none)?,
                1,
            ));
        }
        let v = &v;
        let parts: Vec<Result<PlanarChoice>> = std::thread::scope(|sc| {
            let hs: Vec<_> = bounds
                .windows(2)
                .map(|b| {
                    let r = b[0]..b[1];
                    sc.spawn(move || run_fast(v, frame, m, cfg, r, false, none))
                })
                .collect();
            hs.into_iter()
                .map(|h| h.join().expect("a stack thread panicked"))
                .collect()
        });
        let mut parts = parts.into_iter();
        let mut acc = parts.next().expect("at least one part")?;
        for p in parts {
            acc.merge(p?);
        }
        return Ok(finish_planar(acc, t));
    }
    if t == 1 {
        return all_in_focus_with(frame, m, cfg, none);
    }
    let parts: Vec<Result<Choice>> = std::thread::scope(|sc| {
        let hs: Vec<_> = bounds
            .windows(2)
            .map(|b| {
                let r = b[0]..b[1];
                sc.spawn(move || run(frame, m, cfg, r, |_, _| Ok(())))
            })
            .collect();
        hs.into_iter()
            .map(|h| h.join().expect("a stack thread panicked"))
            .collect()
    });
    let mut parts = parts.into_iter();
    let mut acc = parts.next().expect("at least one part")?;
    for p in parts {
        acc.merge(p?, frame.channels);
    }
    Ok(finish(frame, acc))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threads_do_not_change_the_result() {
        let mut st = 99u32;
        let f = Frame::from_fn(36, 24, 3, |_, _, _| {
            st ^= st << 13;
            st ^= st >> 17;
            st ^= st << 5;
            (st >> 24) as u8
        });
        let cfg = StackConfig {
            shifts: (-4..=4).collect(),
            model: Model::Lut { frac_bits: 4 },
            interp: Interp::Nearest,
            radius: 2,
            anchor: Anchor::Centre,
        };
        let one = all_in_focus(&f, 6, &cfg, 1).unwrap();
        for t in [2, 3, 9, 20] {
            assert_eq!(all_in_focus(&f, 6, &cfg, t).unwrap(), one, "threads = {t}");
        }
    }

    #[test]
    fn bad_configs_are_refused() {
        let f = Frame::filled(12, 12, 1, 0);
        let mut cfg = StackConfig {
            shifts: vec![],
            model: Model::Exact,
            interp: Interp::Nearest,
            radius: 1,
            anchor: Anchor::Centre,
        };
        assert!(all_in_focus(&f, 6, &cfg, 1).is_err());
        cfg.shifts = vec![0];
        cfg.radius = MAX_RADIUS + 1;
        assert!(all_in_focus(&f, 6, &cfg, 1).is_err());
    }
}
