//! The `exact`/`float` model of the fast linear focal stack
//! ([`super::linear`]): the phase-slid sums of [`Plan`] on whole rows,
//! `u16` horizontally, `u32` vertically, then the verified f32 `rdiv(T, 4m⁴)`.

use super::arith::Div;
use super::linear::{span, Plan};
use super::slices::RowSink;
use super::views::split;
use crate::reference::anchor::Anchor;
use crate::reference::frame::Frame;

/// Extra lenses of padding so that the horizontal pass runs whole 16-lane
/// vectors past `n_s` (into scratch rows; the extra lanes are dropped) instead
/// of a scalar tail on every row.
pub(super) const SLACK: usize = 16;

/// Every input row split into its view rows (plain samples), padded for every
/// shift of the stack (shared by all slices and threads).
pub struct ExactViews {
    pub(super) m: usize,
    c: usize,
    ns: usize,
    nt: usize,
    pad: usize,
    pub(super) anchor: Anchor,
    /// `rdiv(T, 4m⁴)` in f32, verified (`stack_arith`).
    div: Div,
    data: Vec<u16>,
}

impl ExactViews {
    pub(super) fn new(
        frame: &Frame,
        m: usize,
        pad: usize,
        anchor: Anchor,
        threads: usize,
    ) -> Option<Self> {
        let d4 = 4 * (m * m * m * m) as u32;
        let div = Div::find_rdiv(d4, 255 * d4)?;
        let map: Vec<u16> = (0..=255).collect();
        Some(ExactViews {
            m,
            c: frame.channels,
            ns: frame.width / m,
            nt: frame.height / m,
            pad: pad + SLACK,
            anchor,
            div,
            data: split(frame, m, pad + SLACK, &map, threads),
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
    pub(super) fn new(v: &'a ExactViews, span: usize) -> Self {
        let span = span.min(v.nt);
        let n = v.m * v.c * v.ns;
        ExactSlicer {
            v,
            ring_lens: span,
            ring: vec![0; span * v.m * n],
            dh: vec![0; 2 * v.c * v.ns.next_multiple_of(SLACK)],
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
        let plan = Plan::new(m, shift, v.anchor);
        assert!(
            plan.reach() + SLACK <= v.pad && span(m, shift, v.anchor).min(nt) <= self.ring_lens,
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
/// before. `sd` holds per channel the running sum `S` and difference `D`, each
/// `n_s` rounded up to whole vectors (read from the views' slack).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn hpass(
    hrow: &mut [u16],
    vrow: &[u16],
    plan: &Plan,
    sd: &mut [u16],
    c: usize,
    ns: usize,
    vw: usize,
    pad: usize,
) {
    let l = ns.next_multiple_of(SLACK);
    let at = |u: usize, ch: usize, d: i64| {
        let s = (u * c + ch) * vw + (pad as i64 + d) as usize;
        &vrow[s..s + l]
    };
    let m = plan.steps.len() + 1;
    for ch in 0..c {
        let (s, d) = sd[2 * ch * l..2 * (ch + 1) * l].split_at_mut(l);
        s.fill(0);
        d.fill(0);
        for &(u, dd, w) in &plan.first {
            mac16(s, at(u, ch, dd), w as u16);
        }
        hrow[ch * ns..(ch + 1) * ns].copy_from_slice(&s[..ns]);
    }
    for p in 1..m {
        for ch in 0..c {
            let (s, d) = sd[2 * ch * l..2 * (ch + 1) * l].split_at_mut(l);
            for &(u, dd, w) in &plan.steps[p - 1] {
                mac16(d, at(u, ch, dd), w as u16);
            }
            for (x, &b) in s.iter_mut().zip(d.iter()) {
                *x = x.wrapping_add(b);
            }
            hrow[(p * c + ch) * ns..][..ns].copy_from_slice(&s[..ns]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::lut::rdiv;
    use crate::reference::stack::linear::MAX_LINEAR_FAST_M;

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
}
