//! The slices of a linear focal stack (SPEC §9), fast and bit-exact to
//! [`super::refocus_linear`] under `exact` and `float` (`tests/stack_linear.rs`
//! compares them). The same layout as the nearest slices ([`super::stack_slices`]):
//!
//! - Output column `k = L·m + p` (lens `L`, phase `p`), view `i`, has two taps:
//!   view row `u = m−1−i` at lens `L + d` with weight `2m − w` and at `L + d + 1`
//!   with weight `w`, where `P = 2(p + i·a') − (m−1)`, `d = ⌊P/2m⌋`, `w = P − 2m·d`
//!   (SPEC §9 with the lens taken out: `d` and `w` depend on `(p, i)` only). So on
//!   the shared, edge-padded view split (the clamp) phase `p` of a row is a
//!   weighted sum of `2m` shifted view rows, contiguous across lenses.
//! - From phase to phase every weight moves by 2 and only the views whose `d`
//!   steps change shape, so the coefficients `c_p` over `(u, d)` have a sparse
//!   second difference: `D_p = D_{p−1} + Δ²c_p·x`, `S_p = S_{p−1} + D_p` on whole
//!   rows (vectorised across lenses, unlike the reference's slide along `k`).
//!   Rows the same: output row `t·m + q` slides over `q` on whole planar rows.
//! - The horizontal sums (`≤ 255·2m²`) are `u16` for `m ≤ 11`, the vertical `u32`;
//!   both wrap, and the true sums fit, so they are exact. The final `rdiv(T, 4m⁴)`
//!   (what the reference computes in `f64`) is an f32 multiply verified against
//!   it when the views are made (exact for `m ≤ 9`; larger `m`: the plain path).
//! - Rows go to the planar focus measure and selection as the nearest ones do.

use super::frame::Frame;
use super::model::Model;
use super::stack_arith::Div;
use super::stack_linear_lut::{LutSlicer, LutViews};
use super::stack_slices::{RowSink, SliceRows};
use super::stack_views::split;

/// Largest `m` of the fast path: the horizontal sums `255·2m²` fit `u16` up to
/// 11, the f32 `rdiv(T, 4m⁴)` is exact up to 9 (larger `m`: the plain path).
pub const MAX_LINEAR_FAST_M: usize = 9;

/// The shared view split of a linear stack, per model.
pub enum LinViews {
    Exact(ExactViews),
    Lut(LutViews),
}

impl LinViews {
    /// The split of `frame` for every shift in `shifts`; `None` where the fast
    /// path does not apply (`m` beyond [`MAX_LINEAR_FAST_M`], a shift far beyond
    /// the frame, a bad frame, `lut` sums beyond 16 bits) and the caller takes
    /// the plain path.
    pub fn new(
        frame: &Frame,
        m: usize,
        shifts: &[i64],
        model: Model,
        threads: usize,
    ) -> Option<Self> {
        let (w, h, c) = (frame.width, frame.height, frame.channels);
        if !(2..=MAX_LINEAR_FAST_M).contains(&m)
            || w % m != 0
            || h % m != 0
            || w == 0
            || h == 0
            || c == 0
            || frame.data.len() != w * h * c
        {
            return None;
        }
        let pad = shifts.iter().map(|&a| reach(m, a)).max()?;
        if pad > 4 * (w / m).max(h / m) + 16 {
            return None;
        }
        match model {
            Model::Exact | Model::Float => {
                ExactViews::new(frame, m, pad, threads).map(LinViews::Exact)
            }
            Model::Lut { frac_bits } => {
                LutViews::new(frame, m, shifts, pad, frac_bits, threads).map(LinViews::Lut)
            }
        }
    }

    fn m(&self) -> usize {
        match self {
            LinViews::Exact(v) => v.m,
            LinViews::Lut(v) => v.m,
        }
    }
}

/// One thread's slicer of a linear stack, per model.
pub enum LinSlicer<'a> {
    Exact(ExactSlicer<'a>),
    Lut(LutSlicer<'a>),
}

impl<'a> LinSlicer<'a> {
    /// Buffers for slicing at any of `shifts` (each within the views' padding).
    pub fn new(v: &'a LinViews, shifts: &[i64]) -> Self {
        let span = shifts.iter().map(|&a| span(v.m(), a)).max().unwrap_or(1);
        match v {
            LinViews::Exact(v) => LinSlicer::Exact(ExactSlicer::new(v, span)),
            LinViews::Lut(v) => LinSlicer::Lut(LutSlicer::new(v, span)),
        }
    }
}

impl SliceRows for LinSlicer<'_> {
    #[inline(always)]
    fn slice_rows(&mut self, shift: i64, sink: &mut impl RowSink) {
        match self {
            LinSlicer::Exact(s) => s.slice_rows(shift, sink),
            LinSlicer::Lut(s) => s.slice_rows(shift, sink),
        }
    }
}

/// Lens rows one output lens row's vertical taps span at `a'` (the ring).
pub(super) fn span(m: usize, shift: i64) -> usize {
    let p = Plan::new(m, shift);
    (p.hi - p.lo + 1) as usize
}

/// Lenses of padding `a'` needs on each side of a view row.
pub(super) fn reach(m: usize, shift: i64) -> usize {
    Plan::new(m, shift).reach()
}

/// Every input row split into its view rows (plain samples), padded for every
/// shift of the stack (shared by all slices and threads).
pub struct ExactViews {
    m: usize,
    c: usize,
    ns: usize,
    nt: usize,
    pad: usize,
    /// `rdiv(T, 4m⁴)` in f32, verified (`stack_arith`).
    div: Div,
    data: Vec<u16>,
}

/// The taps of phase `p` (of a column or a row) at shift `a'`:
/// `(view row u, lens offset d, weight)`, zero weights dropped.
pub(super) fn taps(m: usize, shift: i64, p: usize) -> Vec<(usize, i64, i32)> {
    let two_m = 2 * m as i64;
    let mut v = Vec::with_capacity(2 * m);
    for i in 0..m {
        let pp = 2 * (p as i64 + i as i64 * shift) - (m as i64 - 1);
        let d = pp.div_euclid(two_m);
        let w = pp - two_m * d;
        v.push((m - 1 - i, d, (two_m - w) as i32));
        if w != 0 {
            v.push((m - 1 - i, d + 1, w as i32));
        }
    }
    v
}

/// One shift's coefficients: phase 0 in full, then `Δ²c_p` for `p ≥ 1`
/// (with `c_{−1} = c_0`, so `Δ²c_1 = c_1 − c_0`); `lo..=hi` the lens offsets.
struct Plan {
    first: Vec<(usize, i64, i32)>,
    steps: Vec<Vec<(usize, i64, i32)>>,
    lo: i64,
    hi: i64,
}

impl Plan {
    fn new(m: usize, shift: i64) -> Self {
        let c: Vec<_> = (0..m).map(|p| taps(m, shift, p)).collect();
        let steps = (1..m)
            .map(|p| {
                let before = if p >= 2 { &c[p - 2] } else { &c[0] };
                let mut acc: Vec<(usize, i64, i32)> = vec![];
                for (cs, f) in [(&c[p], 1), (&c[p - 1], -2), (before, 1)] {
                    for &(u, d, w) in cs {
                        match acc.iter_mut().find(|t| t.0 == u && t.1 == d) {
                            Some(t) => t.2 += f * w,
                            None => acc.push((u, d, f * w)),
                        }
                    }
                }
                acc.retain(|t| t.2 != 0);
                acc
            })
            .collect();
        let ds = c.iter().flatten().map(|t| t.1);
        let (lo, hi) = (ds.clone().min().unwrap_or(0), ds.max().unwrap_or(0));
        Plan {
            first: c[0].clone(),
            steps,
            lo,
            hi,
        }
    }

    fn reach(&self) -> usize {
        self.lo.unsigned_abs().max(self.hi.unsigned_abs()) as usize
    }
}

impl ExactViews {
    fn new(frame: &Frame, m: usize, pad: usize, threads: usize) -> Option<Self> {
        let d4 = 4 * (m * m * m * m) as u32;
        let div = Div::find_rdiv(d4, 255 * d4)?;
        let map: Vec<u16> = (0..=255).collect();
        Some(ExactViews {
            m,
            c: frame.channels,
            ns: frame.width / m,
            nt: frame.height / m,
            pad,
            div,
            data: split(frame, m, pad, &map, threads),
        })
    }
}

/// One thread's buffers for slicing from shared [`ExactViews`].
pub struct ExactSlicer<'a> {
    v: &'a ExactViews,
    ring_lens: usize,
    /// Horizontal-pass rows of the last `ring_lens` lens rows, `[p][ch][L]`.
    ring: Vec<u16>,
    dh: Vec<u16>,
    s: Vec<u32>,
    d: Vec<u32>,
}

impl<'a> ExactSlicer<'a> {
    /// Buffers for slices whose vertical taps span up to `span` lens rows.
    fn new(v: &'a ExactViews, span: usize) -> Self {
        let span = span.min(v.nt);
        let n = v.m * v.c * v.ns;
        ExactSlicer {
            v,
            ring_lens: span,
            ring: vec![0; span * v.m * n],
            dh: vec![0; v.ns],
            s: vec![0; n],
            d: vec![0; n],
        }
    }
}

impl ExactSlicer<'_> {
    /// Slice `a'` one output row at a time into `sink`, phase-major and
    /// channel-planar (`(p·C + ch)·n_s + L`), equal to `refocus_linear` there.
    /// Panics if `a'` needs more padding or ring than the slicer was made for.
    #[inline(always)]
    pub(super) fn slice_rows(&mut self, shift: i64, sink: &mut impl RowSink) {
        let v = self.v;
        let (m, c, ns, nt) = (v.m, v.c, v.ns, v.nt);
        let plan = Plan::new(m, shift);
        assert!(
            plan.reach() <= v.pad && span(m, shift).min(nt) <= self.ring_lens,
            "shift {shift} beyond the slicer's padding"
        );
        let n = m * c * ns;
        let vw = ns + 2 * v.pad;
        let ring_lens = self.ring_lens;
        let slot = |y: usize| ((y / m) % ring_lens) * m + y % m;
        let mut done = 0usize; // lens rows in the ring so far
        for t in 0..nt {
            let need = (t as i64 + plan.hi).clamp(0, nt as i64 - 1) as usize;
            while done <= need {
                for y in done * m..(done + 1) * m {
                    let vrow = &v.data[y * m * c * vw..(y + 1) * m * c * vw];
                    let s = slot(y);
                    let hrow = &mut self.ring[s * n..(s + 1) * n];
                    hpass(hrow, vrow, &plan, &mut self.dh, c, ns, vw, v.pad);
                }
                done += 1;
            }
            let src = |u: usize, d: i64| {
                let lens = (t as i64 + d).clamp(0, nt as i64 - 1) as usize;
                slot(lens * m + u) * n
            };
            for q in 0..m {
                if q == 0 {
                    self.s.fill(0);
                    self.d.fill(0);
                    for &(u, d, w) in &plan.first {
                        let h = &self.ring[src(u, d)..][..n];
                        mac32(&mut self.s, h, w as u32);
                    }
                } else {
                    for &(u, d, w) in &plan.steps[q - 1] {
                        let h = &self.ring[src(u, d)..][..n];
                        mac32(&mut self.d, h, w as u32);
                    }
                    for (a, &b) in self.s.iter_mut().zip(&self.d) {
                        *a = a.wrapping_add(b);
                    }
                }
                let y = t * m + q;
                let bytes = sink.slot(y);
                for (o, &a) in bytes.iter_mut().zip(&self.s) {
                    *o = v.div.apply(a) as u8;
                }
                sink.done(y);
            }
        }
    }
}

/// `acc += w·h` lane by lane, wrapping (`w` may be a negative coefficient).
#[inline(always)]
fn mac32(acc: &mut [u32], h: &[u16], w: u32) {
    for (a, &x) in acc.iter_mut().zip(h) {
        *a = a.wrapping_add(w.wrapping_mul(x as u32));
    }
}

#[inline(always)]
fn mac16(acc: &mut [u16], h: &[u16], w: u16) {
    for (a, &x) in acc.iter_mut().zip(h) {
        *a = a.wrapping_add(w.wrapping_mul(x));
    }
}

/// The horizontal pass of one input row (`vrow`: its views, `[u][ch][q]`) into
/// `hrow` (`[p][ch][L]`): phase 0 in full, each later phase slid from the one
/// before (`dh`: the running difference of one channel).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn hpass(
    hrow: &mut [u16],
    vrow: &[u16],
    plan: &Plan,
    dh: &mut [u16],
    c: usize,
    ns: usize,
    vw: usize,
    pad: usize,
) {
    let at = |u: usize, ch: usize, d: i64| {
        let s = (u * c + ch) * vw + (pad as i64 + d) as usize;
        &vrow[s..s + ns]
    };
    let m = plan.steps.len() + 1;
    for ch in 0..c {
        let o = &mut hrow[ch * ns..(ch + 1) * ns];
        o.fill(0);
        for &(u, d, w) in &plan.first {
            mac16(o, at(u, ch, d), w as u16);
        }
        dh.fill(0);
        for p in 1..m {
            for &(u, d, w) in &plan.steps[p - 1] {
                mac16(dh, at(u, ch, d), w as u16);
            }
            let (before, rest) = hrow.split_at_mut(p * c * ns);
            let prev = &before[(p - 1) * c * ns + ch * ns..][..ns];
            let o = &mut rest[ch * ns..(ch + 1) * ns];
            for ((x, &a), &b) in o.iter_mut().zip(prev).zip(dh.iter()) {
                *x = a.wrapping_add(b);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::lut::rdiv;

    #[test]
    fn the_f32_division_is_found_for_every_fast_m_and_is_exact() {
        for m in 2..=11u32 {
            let d = 4 * m.pow(4);
            let found = Div::find_rdiv(d, 255 * d);
            println!(
                "m = {m}: {}",
                if found.is_some() { "found" } else { "none" }
            );
            let Some(div) = found else {
                // Beyond f32's precision: those stacks take the plain path.
                assert!(m > MAX_LINEAR_FAST_M as u32, "m = {m}");
                continue;
            };
            assert!(
                m <= MAX_LINEAR_FAST_M as u32,
                "m = {m} is exact: raise the bound"
            );
            // The step-only check against every sum.
            for s in 0..=255 * d {
                assert_eq!(div.apply(s) as u64, rdiv(s as u64, d as u64), "m={m} s={s}");
            }
        }
    }

    #[test]
    fn the_slide_rebuilds_every_phase() {
        // S_p = S_{p−1} + D_p, D_p = D_{p−1} + Δ²c_p, on coefficient vectors.
        for m in 2..=8 {
            for shift in -20..=20 {
                let plan = Plan::new(m, shift);
                let key = |u: usize, d: i64| (u, d);
                let mut s: Vec<((usize, i64), i32)> = vec![];
                let mut d: Vec<((usize, i64), i32)> = vec![];
                let add = |v: &mut Vec<((usize, i64), i32)>, k, w| match v
                    .iter_mut()
                    .find(|t| t.0 == k)
                {
                    Some(t) => t.1 += w,
                    None => v.push((k, w)),
                };
                for &(u, dd, w) in &plan.first {
                    add(&mut s, key(u, dd), w);
                }
                for p in 0..m {
                    if p > 0 {
                        for &(u, dd, w) in &plan.steps[p - 1] {
                            add(&mut d, key(u, dd), w);
                        }
                        for &(k, w) in &d.clone() {
                            add(&mut s, k, w);
                        }
                    }
                    let mut got: Vec<_> = s.iter().filter(|t| t.1 != 0).cloned().collect();
                    let mut want: Vec<_> = taps(m, shift, p)
                        .iter()
                        .map(|&(u, dd, w)| (key(u, dd), w))
                        .collect();
                    got.sort();
                    want.sort();
                    assert_eq!(got, want, "m={m} a'={shift} p={p}");
                }
            }
        }
    }
}
