//! The slices of a nearest-neighbour focal stack, fast and bit-exact to
//! [`crate::reference::refocus`] (`exact` and `lut`; `tests/stack.rs` and the unit tests
//! below compare them).
//!
//! What is shared between the slices, and why it is faster than `K` refocus calls:
//!
//! - Output column `k = L·m + p` (lens `L`, phase `p`) of the horizontal pass sums
//!   view `m−1−i` at lens `L + d_i(p)`, `d_i(p) = ⌊(p + i·a' − d)/m⌋` (SPEC §2 away
//!   from the clamp; `d` is the anchor's offset, 0 for `first`). So each input row is split once, for all slices (and all
//!   threads: [`Views`]), into its `m` view rows per channel, padded with the edge
//!   lens on both sides (that is the clamp); a slice's horizontal pass is then,
//!   per phase, a sum of `m` shifted view rows: contiguous, vectorisable adds.
//!   The `lut` model's input table `L[x]` is applied in that split, once.
//! - From phase `p − 1` to `p` only the views whose `d_i` steps change (on
//!   average one of the `m`), so phase `p` is phase `p − 1` plus, per changed
//!   view, one row in and one out: about 2 adds a sample instead of `m`. The
//!   vertical pass does the same from output row `q − 1` to `q` of a lens row.
//! - Rows stay phase-major and channel-planar (`p`, channel, `L`) through both
//!   passes, the division and the focus measure ([`super::select`]); only a
//!   slice somebody wants to see is interleaved back to sensor order.
//! - The horizontal pass is streamed through a ring of the few lens rows the
//!   vertical pass of one output lens row reads, so it stays in cache; all
//!   buffers are made once per stack, none per slice.

use super::arith::stage16;
use super::views::{reach, span, Kind, Views};
use crate::reference::frame::Frame;
use crate::reference::lut::lut_stage;
use crate::reference::shift::floor_div;

/// Per phase (or output row) `p ≥ 1`, the terms that change from `p − 1`:
/// `(view, old lens offset, new lens offset)`; phase 0's full list apart.
struct Steps {
    first: Vec<(usize, i64)>,
    changes: Vec<Vec<(usize, i64, i64)>>,
}

impl Steps {
    /// `off`: the anchor's offset `d` of SPEC §2 (0 for `first`).
    fn new(m: usize, shift: i64, off: i64) -> Self {
        let d = |p: usize, i: usize| floor_div(p as i64 + i as i64 * shift - off, m as i64);
        Steps {
            first: (0..m).map(|i| (m - 1 - i, d(0, i))).collect(),
            changes: (1..m)
                .map(|p| {
                    (0..m)
                        .filter(|&i| d(p, i) != d(p - 1, i))
                        .map(|i| (m - 1 - i, d(p - 1, i), d(p, i)))
                        .collect()
                })
                .collect(),
        }
    }
}

/// `o = a + Σ (in − out)` over the changed terms, wrapping (the result is a true
/// sum of samples, so it fits even when a partial sum does not).
#[inline(always)]
fn step_row(o: &mut [u16], prev: &[u16], ins: &[&[u16]], outs: &[&[u16]]) {
    if ins.is_empty() {
        o.copy_from_slice(prev);
        return;
    }
    // The first change in the same pass as the copy.
    for (((x, &p), &i), &j) in o.iter_mut().zip(prev).zip(ins[0]).zip(outs[0]) {
        *x = p.wrapping_add(i).wrapping_sub(j);
    }
    for (a, b) in ins[1..].iter().zip(&outs[1..]) {
        for ((x, &i), &j) in o.iter_mut().zip(*a).zip(*b) {
            *x = x.wrapping_add(i).wrapping_sub(j);
        }
    }
}

#[inline(always)]
fn sum_rows(o: &mut [u16], rows: &[&[u16]]) {
    if rows.len() == 1 {
        o.copy_from_slice(rows[0]);
        return;
    }
    for ((x, &a), &b) in o.iter_mut().zip(rows[0]).zip(rows[1]) {
        *x = a.wrapping_add(b);
    }
    for r in &rows[2..] {
        for (x, &v) in o.iter_mut().zip(*r) {
            *x = x.wrapping_add(v);
        }
    }
}

/// Where a slicer's output rows go: it writes row `y` into `slot(y)`, then
/// calls `done(y)` (a trait, not a closure, so that it inlines into the
/// AVX2-compiled caller and the row is written where it is used, not copied).
pub trait RowSink {
    fn slot(&mut self, y: usize) -> &mut [u8];
    fn done(&mut self, y: usize);
}

/// Makes a stack's slices one planar output row at a time (the nearest
/// [`RowSlicer`], the linear [`super::linear::LinSlicer`]).
pub trait SliceRows {
    fn slice_rows(&mut self, shift: i64, sink: &mut impl RowSink);
}

impl SliceRows for RowSlicer<'_> {
    #[inline(always)]
    fn slice_rows(&mut self, shift: i64, sink: &mut impl RowSink) {
        RowSlicer::slice_rows(self, shift, sink)
    }
}

/// One thread's buffers for slicing from shared [`Views`].
pub struct RowSlicer<'a> {
    v: &'a Views,
    /// Lens rows the ring of horizontal-pass rows holds.
    ring_lens: usize,
    ring: Vec<u16>,
    acc: Vec<u16>,
}

impl<'a> RowSlicer<'a> {
    /// Buffers for slicing at any of `shifts` (each within the views' padding).
    pub fn new(v: &'a Views, shifts: &[i64]) -> Self {
        let span = shifts
            .iter()
            .map(|&a| {
                let (lo, hi) = span(v.m, a, v.anchor);
                (hi - lo + 1) as usize
            })
            .max()
            .unwrap_or(1)
            .min(v.nt);
        let n = v.row_len();
        RowSlicer {
            v,
            ring_lens: span,
            ring: vec![0; span * v.m * n],
            acc: vec![0; n],
        }
    }

    /// Slice `a'`, one output row at a time into `sink` for `y = 0..H`, the
    /// row phase-major and channel-planar (`(p·C + ch)·n_s + L`), equal to
    /// the reference refocus at `a'` under the views' anchor at `(L·m + p, y, ch)`.
    /// Panics if `a'` needs more padding or ring than it was made for.
    #[inline(always)]
    pub fn slice_rows(&mut self, shift: i64, sink: &mut impl RowSink) {
        let v = self.v;
        let (m, c, ns, nt) = (v.m, v.c, v.ns, v.nt);
        let (lo, hi) = span(m, shift, v.anchor);
        assert!(
            reach(m, shift, v.anchor) <= v.pad
                && ((hi - lo + 1) as usize).min(nt) <= self.ring_lens,
            "shift {shift} beyond the slicer's padding"
        );
        let n = v.row_len();
        let vw = ns + 2 * v.pad;
        let pad = v.pad as i64;
        let steps = Steps::new(m, shift, v.anchor.offset(m, shift));
        let ring_lens = self.ring_lens;
        let slot = |y: usize| ((y / m) % ring_lens) * m + y % m;
        let mut done = 0usize; // lens rows in the ring so far
        for t in 0..nt {
            let need = (t as i64 + hi).clamp(0, nt as i64 - 1) as usize;
            while done <= need {
                for y in done * m..(done + 1) * m {
                    let vrow = &v.data[y * m * c * vw..(y + 1) * m * c * vw];
                    let s = slot(y);
                    let hrow = &mut self.ring[s * n..(s + 1) * n];
                    hpass(hrow, vrow, &steps, m, c, ns, vw, pad);
                    match v.kind {
                        Kind::Lut {
                            midq: Some(q),
                            frac_bits,
                            ..
                        } => {
                            for a in hrow.iter_mut() {
                                *a = q.apply(stage16(*a, frac_bits) << frac_bits);
                            }
                        }
                        Kind::Lut { mid, frac_bits, .. } => {
                            for a in hrow.iter_mut() {
                                *a = mid.apply(lut_stage(*a as u32, frac_bits) as u32) as u16;
                            }
                        }
                        Kind::Exact(_) => {}
                    }
                }
                done += 1;
            }
            // Output rows t·m + q: view row m−1−g of lens row t + d_g(q), clamped.
            let src = |g: usize, d: i64| {
                let lens = (t as i64 + d).clamp(0, nt as i64 - 1) as usize;
                slot(lens * m + m - 1 - g) * n
            };
            for q in 0..m {
                if q == 0 {
                    let mut rows: [&[u16]; 16] = [&[]; 16];
                    for (r, &(u, d)) in rows.iter_mut().zip(&steps.first) {
                        let s = src(m - 1 - u, d);
                        *r = &self.ring[s..s + n];
                    }
                    sum_rows(&mut self.acc, &rows[..m]);
                } else {
                    for &(u, old, new) in &steps.changes[q - 1] {
                        let (a, b) = (src(m - 1 - u, new), src(m - 1 - u, old));
                        if a != b {
                            let (i, o) = (&self.ring[a..a + n], &self.ring[b..b + n]);
                            for ((x, &p), &r) in self.acc.iter_mut().zip(i).zip(o) {
                                *x = x.wrapping_add(p).wrapping_sub(r);
                            }
                        }
                    }
                }
                let y = t * m + q;
                let bytes = sink.slot(y);
                match v.kind {
                    Kind::Exact(d) => {
                        for (o, &a) in bytes.iter_mut().zip(&self.acc) {
                            *o = d.apply(a) as u8;
                        }
                    }
                    Kind::Lut { frac_bits, .. } => {
                        for (o, &a) in bytes.iter_mut().zip(&self.acc) {
                            *o = stage16(a, frac_bits) as u8;
                        }
                    }
                }
                sink.done(y);
            }
        }
    }
}

/// The horizontal pass of one input row (`vrow`: its views, `[u][ch][q]`) into
/// `hrow` (`[p][ch][L]`): phase 0 in full, each later phase from the one before.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn hpass(
    hrow: &mut [u16],
    vrow: &[u16],
    steps: &Steps,
    m: usize,
    c: usize,
    ns: usize,
    vw: usize,
    pad: i64,
) {
    let at = |u: usize, ch: usize, d: i64| {
        let s = (u * c + ch) * vw + (pad + d) as usize;
        &vrow[s..s + ns]
    };
    for ch in 0..c {
        let mut rows: [&[u16]; 16] = [&[]; 16];
        for (r, &(u, d)) in rows.iter_mut().zip(&steps.first) {
            *r = at(u, ch, d);
        }
        sum_rows(&mut hrow[ch * ns..(ch + 1) * ns], &rows[..m]);
    }
    for p in 1..m {
        let (before, rest) = hrow.split_at_mut(p * c * ns);
        let prev = &before[(p - 1) * c * ns..];
        let ch_terms = &steps.changes[p - 1];
        let k = ch_terms.len();
        for ch in 0..c {
            let (mut ins, mut outs): ([&[u16]; 16], [&[u16]; 16]) = ([&[]; 16], [&[]; 16]);
            for ((i, o), &(u, old, new)) in ins.iter_mut().zip(outs.iter_mut()).zip(ch_terms) {
                *i = at(u, ch, new);
                *o = at(u, ch, old);
            }
            step_row(
                &mut rest[ch * ns..(ch + 1) * ns],
                &prev[ch * ns..(ch + 1) * ns],
                &ins[..k],
                &outs[..k],
            );
        }
    }
}

/// Phase-major planar `(p, ch, L)` → sensor order `((L·m + p), ch)`.
#[inline(always)]
pub fn interleave(pm: &[u8], m: usize, ns: usize, c: usize, out: &mut [u8]) {
    for p in 0..m {
        for ch in 0..c {
            let src = &pm[(p * c + ch) * ns..(p * c + ch + 1) * ns];
            for (l, &x) in src.iter().enumerate() {
                out[(l * m + p) * c + ch] = x;
            }
        }
    }
}

/// Slice `a'` of the views as a frame in sensor order (what `refocus` returns).
pub fn slice_frame(s: &mut RowSlicer, shift: i64, out: &mut Frame) {
    let (m, c, ns, nt) = (s.v.m, s.v.c, s.v.ns, s.v.nt);
    let n = m * c * ns;
    out.width = m * ns;
    out.height = m * nt;
    out.channels = c;
    out.data.resize(n * m * nt, 0);
    struct ToFrame<'a> {
        row: Vec<u8>,
        out: &'a mut [u8],
        m: usize,
        ns: usize,
        c: usize,
    }
    impl RowSink for ToFrame<'_> {
        fn slot(&mut self, _: usize) -> &mut [u8] {
            &mut self.row
        }
        fn done(&mut self, y: usize) {
            let n = self.row.len();
            interleave(
                &self.row,
                self.m,
                self.ns,
                self.c,
                &mut self.out[y * n..(y + 1) * n],
            );
        }
    }
    let mut sink = ToFrame {
        row: vec![0; n],
        out: &mut out.data,
        m,
        ns,
        c,
    };
    s.slice_rows(shift, &mut sink);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::stack::plain::slice;
    use crate::reference::{Anchor, Interp, Model};

    #[test]
    fn equals_refocus_for_both_models_signs_channels_odd_m_edges_and_255() {
        let mut st = 7u32;
        println!("seed 7");
        let cases = [
            (6, 3, 7, 5, false),
            (5, 1, 6, 4, false),
            (3, 3, 5, 6, false),
            (2, 2, 4, 3, false),
            (7, 3, 3, 2, false),
            (4, 1, 1, 1, false),
            (6, 3, 3, 4, true),
            (5, 3, 2, 3, true),
        ];
        for (m, c, ns, nt, all_255) in cases {
            let f = Frame::from_fn(m * ns, m * nt, c, |_, _, _| {
                st ^= st << 13;
                st ^= st >> 17;
                st ^= st << 5;
                if all_255 || st.is_multiple_of(7) {
                    255
                } else {
                    (st >> 24) as u8
                }
            });
            let shifts: Vec<i64> = (-3 * m as i64..=3 * m as i64).collect();
            let models = [
                Model::Exact,
                Model::Lut { frac_bits: 4 },
                Model::Lut { frac_bits: 0 },
            ];
            for (model, anchor) in models.into_iter().flat_map(|x| Anchor::ALL.map(|a| (x, a))) {
                let v = Views::new(&f, m, &shifts, model, anchor).unwrap();
                let mut s = RowSlicer::new(&v, &shifts);
                let mut out = Frame::filled(1, 1, 1, 0);
                for &a in &shifts {
                    slice_frame(&mut s, a, &mut out);
                    let want = slice(&f, m, a, model, Interp::Nearest, anchor).unwrap();
                    assert_eq!(out, want, "m = {m}, c = {c}, a' = {a}, {model}, {anchor}");
                }
            }
        }
    }
}
