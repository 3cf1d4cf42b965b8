//! The view split shared by every slice of a nearest focal stack
//! ([`super::slices`]): each input row cut once into its `m` view rows per
//! channel, padded with the edge lens on both sides (SPEC §2's clamp), with the
//! `lut` model's input table `L[x]` applied on the way. The anchor (SPEC §2)
//! only moves the lens offsets every view reads: `⌊(p + i·a' − d)/m⌋`.

use super::arith::{Div, Quot};
use crate::reference::anchor::Anchor;
use crate::reference::frame::Frame;
use crate::reference::lut::lut_table;
use crate::reference::model::Model;
use crate::reference::refocus::{M_MAX, M_MIN};
use crate::reference::shift::floor_div;

/// What the slicer computes.
#[derive(Clone, Copy, Debug)]
pub(super) enum Kind {
    /// `rdiv(S, m²)` of the exact double sum.
    Exact(Quot),
    /// The `lut` model: `L[stage(h)]` between the passes (in integers when
    /// `255·2^F` fits 16 bits, else in `f32`), `stage(v)` at the end.
    Lut {
        mid: Div,
        midq: Option<Quot>,
        frac_bits: u32,
    },
}

/// Every input row split into its view rows (shared by all slices and threads).
pub struct Views {
    pub(super) m: usize,
    pub(super) c: usize,
    pub(super) ns: usize,
    pub(super) nt: usize,
    /// Lenses of edge padding on each side of a view row.
    pub(super) pad: usize,
    pub(super) kind: Kind,
    /// Which view stays in place (SPEC §2): every slice of these views uses it.
    pub(super) anchor: Anchor,
    /// Row `y`, view `u`, channel `ch`: `ns + 2·pad` samples (exact: the
    /// sample; lut: `L[x]`), lens `q − pad` clamped to the sensor.
    pub(super) data: Vec<u16>,
}

/// Largest `|⌊(p + i·a − d)/m⌋|` over phases and views (`d` the anchor's
/// offset, SPEC §2): the padding a shift needs.
pub(super) fn reach(m: usize, shift: i64, anchor: Anchor) -> usize {
    let (lo, hi) = span(m, shift, anchor);
    lo.unsigned_abs().max(hi.unsigned_abs()) as usize
}

/// Smallest and largest `⌊(p + i·a − d)/m⌋` over phases `p` and views `i`.
pub(super) fn span(m: usize, shift: i64, anchor: Anchor) -> (i64, i64) {
    let (mut lo, mut hi) = (0, 0);
    let off = anchor.offset(m, shift);
    for p in 0..m as i64 {
        for i in 0..m as i64 {
            let d = floor_div(p + i * shift - off, m as i64);
            lo = lo.min(d);
            hi = hi.max(d);
        }
    }
    (lo, hi)
}

impl Views {
    /// The split of `frame` for every shift in `shifts`; `None` where the fast
    /// path does not apply (another model, sums beyond `u16`, a shift far beyond
    /// the frame), and the caller uses [`crate::reference::refocus`].
    pub fn new(
        frame: &Frame,
        m: usize,
        shifts: &[i64],
        model: Model,
        anchor: Anchor,
    ) -> Option<Self> {
        Self::new_threads(frame, m, shifts, model, anchor, 1)
    }

    /// [`Self::new`] with the split shared among `threads` threads.
    pub fn new_threads(
        frame: &Frame,
        m: usize,
        shifts: &[i64],
        model: Model,
        anchor: Anchor,
        threads: usize,
    ) -> Option<Self> {
        let (w, h, c) = (frame.width, frame.height, frame.channels);
        if !(M_MIN..=M_MAX).contains(&m)
            || w % m != 0
            || h % m != 0
            || w == 0
            || h == 0
            || c == 0
            || frame.data.len() != w * h * c
        {
            return None;
        }
        let (ns, nt) = (w / m, h / m);
        let pad = shifts.iter().map(|&a| reach(m, a, anchor)).max()?;
        if pad > 4 * ns.max(nt) + 16 {
            return None;
        }
        let d = (m * m) as u32;
        let (kind, map): (Kind, Vec<u16>) = match model {
            Model::Exact => {
                let q = Quot::find(d, 255 * d, |s| s)?;
                (Kind::Exact(q), (0..=255u16).collect())
            }
            Model::Lut { frac_bits } => {
                let lut = lut_table(m, frac_bits);
                // Either pass sums m table entries: they and the stage's
                // rounding half must fit u16.
                let half = (1u64 << frac_bits) >> 1;
                if frac_bits > 15 || m as u64 * lut[255] as u64 + half > u16::MAX as u64 {
                    return None;
                }
                // L[stage(h)] = rdiv(stage(h)·2^F, m) for every reachable h.
                let f = frac_bits;
                let (mul, den) = (2u32 << f, 2 * m as u32);
                let mid = Div::find(mul, m as u32, den, u32::MAX, 255, |v| lut[v as usize])?;
                let midq = Quot::find(m as u32, 255, |v| v << f);
                (
                    Kind::Lut {
                        mid,
                        midq,
                        frac_bits: f,
                    },
                    lut.iter().map(|&v| v as u16).collect(),
                )
            }
            Model::Float => return None,
        };
        let data = split(frame, m, pad, &map, threads);
        Some(Views {
            m,
            c,
            ns,
            nt,
            pad,
            kind,
            anchor,
            data,
        })
    }

    /// Samples in one planar output row: `m` phases × `c` channels × `n_s` lenses.
    pub fn row_len(&self) -> usize {
        self.m * self.c * self.ns
    }
}

/// Each row of `frame` cut into its `m` view rows per channel (`[y][u][ch][q]`,
/// `n_s + 2·pad` samples each, `map[x]` of the sample), the edge lenses
/// replicated into `pad` lenses on both sides (the clamp); rows split among
/// `threads`. Shared with the linear stack ([`super::linear`]).
pub(super) fn split(frame: &Frame, m: usize, pad: usize, map: &[u16], threads: usize) -> Vec<u16> {
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let ns = w / m;
    let vw = ns + 2 * pad;
    let mut data = vec![0u16; h * m * c * vw];
    let split = |rows: &[u8], out: &mut [u16]| {
        for (row, out) in rows
            .chunks_exact(w * c)
            .zip(out.chunks_exact_mut(m * c * vw))
        {
            for (uc, v) in out.chunks_exact_mut(vw).enumerate() {
                let (u, ch) = (uc / c, uc % c);
                let src = row[u * c + ch..].iter().step_by(m * c);
                for (o, &x) in v[pad..pad + ns].iter_mut().zip(src) {
                    *o = map[x as usize];
                }
                // The clamp: edge lenses replicated into the padding.
                let (first, last) = (v[pad], v[pad + ns - 1]);
                v[..pad].fill(first);
                v[pad + ns..].fill(last);
            }
        }
    };
    // Rows are independent: `threads` contiguous runs of them.
    let per = h.div_ceil(threads.clamp(1, h));
    if per == h {
        split(&frame.data, &mut data);
    } else {
        std::thread::scope(|sc| {
            let it = frame
                .data
                .chunks(per * w * c)
                .zip(data.chunks_mut(per * m * c * vw));
            for (rows, out) in it {
                let split = &split;
                sc.spawn(move || split(rows, out));
            }
        });
    }
    data
}
