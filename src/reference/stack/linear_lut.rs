//! The `lut` model of the fast linear focal stack ([`super::linear`]),
//! bit-exact to the reference's `lut_rows` (SPEC §9): each tap's table `L_w` is
//! not linear, so nothing slides; instead every table is applied once.
//!
//! - Horizontal: the view split is made once per used weight `w` with `L_w[x]`
//!   applied (shared by all slices; the same verified maps as below), so phase `p` of a row is a plain sum of its
//!   `2m` taps' shifted rows, then the 8-bit stage.
//! - Vertical: each staged row is mapped through every used `L_w` as it enters
//!   the ring (a verified 16-bit multiply-high or f32 division, not a gather:
//!   [`super::arith`]), so output row `q` is again a plain sum of `2m`
//!   ring rows, then the final stage.
//! - All sums are `u16`: made only when every sum plus the rounding half fits.

use super::arith::{stage16, Div, Quot};
use super::linear::{reach, span, taps};
use super::linear_exact::SLACK;
use super::slices::RowSink;
use super::views::split;
use crate::reference::anchor::Anchor;
use crate::reference::frame::Frame;
use crate::reference::linear::linear_lut_table;

/// `L_w` of a staged 8-bit value, verified against the table for `0..=255`.
#[derive(Clone, Copy, Debug)]
enum Map {
    /// `Quot` of `x·w·2^F` (the product fits `u16`; the `u16` is `w·2^F`).
    Q(Quot, u16),
    D(Div),
}

impl Map {
    fn new(table: &[u32; 256], m: usize, w: u32, frac_bits: u32) -> Option<Map> {
        let d = 2 * (m * m) as u32;
        let mul = w << frac_bits;
        if let Some(q) = Quot::find(d, 255, |x| x * mul) {
            return Some(Map::Q(q, mul as u16));
        }
        Div::find(mul, d / 2, d, u32::MAX, 255, |x| table[x as usize]).map(Map::D)
    }

    #[inline(always)]
    fn apply(self, row: &[u16], out: &mut [u16]) {
        match self {
            Map::Q(q, mul) => {
                for (o, &x) in out.iter_mut().zip(row) {
                    *o = q.apply(x * mul);
                }
            }
            Map::D(d) => {
                for (o, &x) in out.iter_mut().zip(row) {
                    *o = d.apply(x as u32) as u16;
                }
            }
        }
    }
}

/// The view split once per used weight (`L_w[x]` of every sample).
pub struct LutViews {
    pub(super) m: usize,
    c: usize,
    ns: usize,
    nt: usize,
    pad: usize,
    frac_bits: u32,
    pub(super) anchor: Anchor,
    /// Index of weight `w` (`0..=2m`) in `maps` and `data` (`usize::MAX`: unused).
    widx: Vec<usize>,
    maps: Vec<Map>,
    data: Vec<Vec<u16>>,
}

impl LutViews {
    pub(super) fn new(
        frame: &Frame,
        m: usize,
        shifts: &[i64],
        pad: usize,
        frac_bits: u32,
        anchor: Anchor,
        threads: usize,
    ) -> Option<Self> {
        if frac_bits > 15 {
            return None;
        }
        let tables: Vec<[u32; 256]> = (0..=2 * m as u32)
            .map(|w| linear_lut_table(m, w, frac_bits))
            .collect();
        let half = (1u64 << frac_bits) >> 1;
        let mut widx = vec![usize::MAX; 2 * m + 1];
        let mut used = vec![];
        for &a in shifts {
            for p in 0..m {
                let t = taps(m, a, anchor, p);
                // Either pass sums these taps' table entries of values ≤ 255.
                let top: u64 = t
                    .iter()
                    .map(|&(_, _, w)| tables[w as usize][255] as u64)
                    .sum();
                if top + half > u16::MAX as u64 {
                    return None;
                }
                for &(_, _, w) in &t {
                    if widx[w as usize] == usize::MAX {
                        widx[w as usize] = used.len();
                        used.push(w as u32);
                    }
                }
            }
        }
        let maps = used
            .iter()
            .map(|&w| Map::new(&tables[w as usize], m, w, frac_bits))
            .collect::<Option<Vec<_>>>()?;
        // One split of the plain samples, then each table applied to it by its
        // `Map` (contiguous and vectorised, where a split per table gathers).
        let pad = pad + SLACK;
        // One u16 split per used weight: refuse (the plain path) beyond 512 MiB.
        let (w, h, c) = (frame.width, frame.height, frame.channels);
        if used.len() * h * m * c * (w / m + 2 * pad) * 2 > 512 << 20 {
            return None;
        }
        let plain = split(frame, m, pad, &(0..=255).collect::<Vec<u16>>(), threads);
        let data = maps
            .iter()
            .map(|map| {
                let mut d = vec![0; plain.len()];
                map.apply(&plain, &mut d);
                d
            })
            .collect();
        Some(LutViews {
            m,
            c: frame.channels,
            ns: frame.width / m,
            nt: frame.height / m,
            pad,
            frac_bits,
            anchor,
            widx,
            maps,
            data,
        })
    }
}

/// One thread's buffers for slicing from shared [`LutViews`].
pub struct LutSlicer<'a> {
    v: &'a LutViews,
    ring_lens: usize,
    /// Staged horizontal rows mapped by each used `L_w`: `[w][slot][p][ch][L]`.
    ring: Vec<u16>,
    h8: Vec<u16>,
    tmp: Vec<u16>,
    acc: Vec<u16>,
    zero: Vec<u16>,
}

impl<'a> LutSlicer<'a> {
    /// Buffers for slices whose vertical taps span up to `span` lens rows.
    pub(super) fn new(v: &'a LutViews, span: usize) -> Self {
        let span = span.min(v.nt);
        let n = v.m * v.c * v.ns;
        LutSlicer {
            v,
            ring_lens: span,
            ring: vec![0; v.maps.len() * span * v.m * n],
            h8: vec![0; n],
            tmp: vec![0; v.ns.next_multiple_of(SLACK)],
            acc: vec![0; n],
            zero: vec![0; n.max(v.ns.next_multiple_of(SLACK))],
        }
    }

    /// Slice `a'` one output row at a time into `sink`, phase-major and
    /// channel-planar, equal to `refocus_linear(.., lut)` there.
    /// Panics if `a'` needs more padding, ring or weights than were made.
    #[inline(always)]
    pub(super) fn slice_rows(&mut self, shift: i64, sink: &mut impl RowSink) {
        let v = self.v;
        let (m, c, ns, nt, f) = (v.m, v.c, v.ns, v.nt, v.frac_bits);
        assert!(
            reach(m, shift, v.anchor) + SLACK <= v.pad
                && span(m, shift, v.anchor).min(nt) <= self.ring_lens,
            "shift {shift} beyond the slicer's padding"
        );
        // Per phase (= per output row of a lens row): (view row, lens offset, weight index).
        let ph: Vec<Vec<(usize, i64, usize)>> = (0..m)
            .map(|p| {
                let t = taps(m, shift, v.anchor, p).into_iter();
                t.map(|(u, d, w)| (u, d, v.widx[w as usize])).collect()
            })
            .collect();
        assert!(
            ph.iter().flatten().all(|t| t.2 < v.maps.len()),
            "shift {shift}: weights not made"
        );
        let hi = ph.iter().flatten().map(|t| t.1).max().unwrap_or(0);
        let n = m * c * ns;
        let vw = ns + 2 * v.pad;
        let l = ns.next_multiple_of(SLACK);
        let ring_lens = self.ring_lens;
        let rows = ring_lens * m;
        let slot = |y: usize| ((y / m) % ring_lens) * m + y % m;
        let mut done = 0usize; // lens rows in the ring so far
        for t in 0..nt {
            let need = (t as i64 + hi).clamp(0, nt as i64 - 1) as usize;
            while done <= need {
                for y in done * m..(done + 1) * m {
                    let base = y * m * c * vw + v.pad;
                    let zero = &self.zero;
                    for (p, taps) in ph.iter().enumerate() {
                        for ch in 0..c {
                            // Whole vectors into `tmp` (read from the views'
                            // slack), then the row's `n_s` lanes kept.
                            let o = &mut self.tmp[..l];
                            let at = |&(u, d, wi): &(usize, i64, usize)| {
                                let s = (base as i64 + ((u * c + ch) * vw) as i64 + d) as usize;
                                &v.data[wi][s..s + l]
                            };
                            sum_into(o, taps.iter().map(at), &zero[..l]);
                            let h8 = &mut self.h8[(p * c + ch) * ns..][..ns];
                            for (x, &a) in h8.iter_mut().zip(o.iter()) {
                                *x = stage16(a, f);
                            }
                        }
                    }
                    let s = slot(y);
                    for (wi, map) in v.maps.iter().enumerate() {
                        map.apply(&self.h8, &mut self.ring[(wi * rows + s) * n..][..n]);
                    }
                }
                done += 1;
            }
            for (q, taps) in ph.iter().enumerate() {
                let ring = &self.ring;
                let at = |&(u, d, wi): &(usize, i64, usize)| {
                    let lens = (t as i64 + d).clamp(0, nt as i64 - 1) as usize;
                    &ring[(wi * rows + slot(lens * m + u)) * n..][..n]
                };
                sum_into(&mut self.acc, taps.iter().map(at), &self.zero);
                let y = t * m + q;
                let bytes = sink.slot(y);
                for (o, &a) in bytes.iter_mut().zip(&self.acc) {
                    *o = stage16(a, f) as u8;
                }
                sink.done(y);
            }
        }
    }
}

/// `o = Σ rows` (the sums fit `u16`), four rows a pass (`zero` fills the
/// last group) so that `o` is loaded and stored a quarter as often.
#[inline(always)]
fn sum_into<'r>(o: &mut [u16], rows: impl Iterator<Item = &'r [u16]>, zero: &'r [u16]) {
    let mut g: [&[u16]; 32] = [zero; 32];
    let mut k = 0;
    for r in rows {
        g[k] = r;
        k += 1;
    }
    for (i, q) in g[..k.max(1).next_multiple_of(4)]
        .chunks_exact(4)
        .enumerate()
    {
        let it = o.iter_mut().zip(q[0]).zip(q[1]).zip(q[2]).zip(q[3]);
        if i == 0 {
            for ((((x, &a), &b), &c), &d) in it {
                *x = a.wrapping_add(b).wrapping_add(c).wrapping_add(d);
            }
        } else {
            for ((((x, &a), &b), &c), &d) in it {
                *x = x.wrapping_add(a.wrapping_add(b).wrapping_add(c).wrapping_add(d));
            }
        }
    }
}
