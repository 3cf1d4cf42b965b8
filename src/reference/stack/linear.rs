//! The slices of a linear focal stack (SPEC §9), fast and bit-exact to
//! [`crate::reference::refocus_linear`] under `exact` and `float` (`tests/stack_linear.rs`
//! compares them). The same layout as the nearest slices ([`super::slices`]):
//!
//! - Output column `k = L·m + p` (lens `L`, phase `p`), view `i`, has two taps:
//!   view row `u = m−1−i` at lens `L + d` with weight `2m − w` and at `L + d + 1`
//!   with weight `w`, where `P = 2(p + i·a') − (m−1)`, `d = ⌊P/2m⌋`, `w = P − 2m·d`
//!   (SPEC §9 with the lens taken out: `d` and `w` depend on `(p, i)` only;
//!   anchor `centre` subtracts `(m−1)·a'` from `P`). So on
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

use super::linear_exact::{ExactSlicer, ExactViews};
use super::linear_lut::{LutSlicer, LutViews};
use super::slices::{RowSink, SliceRows};
use crate::reference::anchor::Anchor;
use crate::reference::frame::Frame;
use crate::reference::model::Model;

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
        anchor: Anchor,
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
        let pad = shifts.iter().map(|&a| reach(m, a, anchor)).max()?;
        if pad > 4 * (w / m).max(h / m) + 16 {
            return None;
        }
        match model {
            Model::Exact | Model::Float => {
                ExactViews::new(frame, m, pad, anchor, threads).map(LinViews::Exact)
            }
            Model::Lut { frac_bits } => {
                LutViews::new(frame, m, shifts, pad, frac_bits, anchor, threads).map(LinViews::Lut)
            }
        }
    }

    fn m(&self) -> usize {
        match self {
            LinViews::Exact(v) => v.m,
            LinViews::Lut(v) => v.m,
        }
    }

    fn anchor(&self) -> Anchor {
        match self {
            LinViews::Exact(v) => v.anchor,
            LinViews::Lut(v) => v.anchor,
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
        let (m, anchor) = (v.m(), v.anchor());
        let span = shifts
            .iter()
            .map(|&a| span(m, a, anchor))
            .max()
            .unwrap_or(1);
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
pub(super) fn span(m: usize, shift: i64, anchor: Anchor) -> usize {
    let p = Plan::new(m, shift, anchor);
    (p.hi - p.lo + 1) as usize
}

/// Lenses of padding `a'` needs on each side of a view row.
pub(super) fn reach(m: usize, shift: i64, anchor: Anchor) -> usize {
    Plan::new(m, shift, anchor).reach()
}

/// The taps of phase `p` (of a column or a row) at shift `a'`:
/// `(view row u, lens offset d, weight)`, zero weights dropped; `P` less the
/// anchor's half offset `(m − 1)·a'` for `centre` (SPEC §9).
pub(super) fn taps(m: usize, shift: i64, anchor: Anchor, p: usize) -> Vec<(usize, i64, i32)> {
    let two_m = 2 * m as i64;
    let off = anchor.half_offset(m, shift);
    let mut v = Vec::with_capacity(2 * m);
    for i in 0..m {
        let pp = 2 * (p as i64 + i as i64 * shift) - (m as i64 - 1) - off;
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
pub(super) struct Plan {
    pub(super) first: Vec<(usize, i64, i32)>,
    pub(super) steps: Vec<Vec<(usize, i64, i32)>>,
    pub(super) lo: i64,
    pub(super) hi: i64,
}

impl Plan {
    pub(super) fn new(m: usize, shift: i64, anchor: Anchor) -> Self {
        let c: Vec<_> = (0..m).map(|p| taps(m, shift, anchor, p)).collect();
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

    pub(super) fn reach(&self) -> usize {
        self.lo.unsigned_abs().max(self.hi.unsigned_abs()) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slide_rebuilds_every_phase() {
        // S_p = S_{p−1} + D_p, D_p = D_{p−1} + Δ²c_p, on coefficient vectors.
        for (m, anchor) in (2..=8).flat_map(|m| Anchor::ALL.map(|a| (m, a))) {
            for shift in -20..=20 {
                let plan = Plan::new(m, shift, anchor);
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
                    let mut want: Vec<_> = taps(m, shift, anchor, p)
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
