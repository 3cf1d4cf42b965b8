//! The slices of a nearest-neighbour focal stack, fast and bit-exact to
//! [`super::refocus`] (`exact` and `lut`; `tests/stack.rs` and the unit test
//! below compare them).
//!
//! What is shared between the slices, and why it is faster than `K` refocus calls:
//!
//! - Output column `k = L·m + p` (lens `L`, phase `p`) of the horizontal pass sums
//!   view `m−1−i` at lens `L + d_i(p)`, `d_i(p) = ⌊(p + i·a')/m⌋` (SPEC §2 away
//!   from the clamp). So each input row is split once, for all slices, into its
//!   `m` view rows, padded with the edge lens on both sides (that is the clamp);
//!   a slice's horizontal pass is then, per phase, a sum of `m` shifted view rows:
//!   contiguous, vectorisable adds instead of a serial sliding sum. The `lut`
//!   model's input table `L[x]` is applied in that split, once.
//! - The rows stay phase-major (`p`, then `L`, then channel) through the vertical
//!   pass (whole-row adds, layout-free) and the final division / LUT stage, done
//!   in arithmetic (checked against the table for every reachable sum when the
//!   slicer is made), and are interleaved back to sensor order once, as bytes.
//! - All buffers are made once per stack, none per slice.

use super::frame::Frame;
use super::lut::{lut_stage, lut_table, rdiv};
use super::model::Model;
use super::shift::{floor_div, src_table};

/// How a sum becomes an output byte: `⌊x·inv + bias⌋` with `x = mul·s + add`,
/// then clamped to `max` (verified against the exact rule for every reachable `s`).
#[derive(Clone, Copy, Debug)]
struct Div {
    mul: f32,
    add: f32,
    inv: f32,
    max: u32,
}

impl Div {
    /// `⌊(mul·s + add)/den⌋` for `s` in `0..=smax`, clamped to `max`, if f32 gets
    /// every one of them right against `want`.
    fn find(
        mul: u32,
        add: u32,
        den: u32,
        max: u32,
        smax: u32,
        want: impl Fn(u32) -> u32,
    ) -> Option<Div> {
        // Exact quotients have a fractional part that is a multiple of 1/den:
        // adding half of that keeps floor away from every rounding error.
        let inv = 1.0 / den as f32;
        let d = Div {
            mul: mul as f32,
            add: add as f32 + 0.5,
            inv,
            max,
        };
        (0..=smax).all(|s| d.apply(s) == want(s)).then_some(d)
    }

    /// Adding 2^23 makes the f32 round to an integer in its low mantissa bits
    /// (no float → int conversion, so this vectorises); the −½ turns that
    /// rounding into the floor, as the quotient is never within ½/den of a tie.
    #[inline(always)]
    fn apply(self, s: u32) -> u32 {
        let y = (s as f32 * self.mul + self.add) * self.inv - 0.5 + 8_388_608.0;
        (y.to_bits() & 0x007f_ffff).min(self.max)
    }
}

/// What the slicer computes.
#[derive(Clone, Copy, Debug)]
enum Kind {
    /// `rdiv(S, m²)` of the exact double sum.
    Exact(Div),
    /// The `lut` model: `L[stage(h)]` between the passes, `stage(v)` at the end.
    Lut { mid: Div, frac_bits: u32 },
}

/// Computes the nearest-neighbour slices of one frame at any shift in a range.
pub struct NearestSlicer {
    m: usize,
    c: usize,
    ns: usize,
    nt: usize,
    /// Lenses of edge padding on each side of a view row.
    pad: usize,
    kind: Kind,
    /// Row `y`, view `u`: `(ns + 2·pad)·c` samples (exact: the sample; lut: `L[x]`).
    views: Vec<u16>,
    /// The horizontal pass, phase-major, `h` rows of `w·c`.
    hs: Vec<u16>,
    acc: Vec<u16>,
    bytes: Vec<u8>,
}

/// Largest `|⌊(p + i·a)/m⌋|` over phases and views: the padding a shift needs.
fn reach(m: usize, shift: i64) -> usize {
    let mut r = 0;
    for p in 0..m as i64 {
        for i in 0..m as i64 {
            r = r.max(floor_div(p + i * shift, m as i64).unsigned_abs() as usize);
        }
    }
    r
}

impl NearestSlicer {
    /// A slicer for `frame` and every shift in `shifts`; `None` where the fast
    /// path does not apply (another model, sums beyond `u16`, a shift far beyond
    /// the frame), and the caller uses [`super::refocus`].
    pub fn new(frame: &Frame, m: usize, shifts: &[i64], model: Model) -> Option<Self> {
        let (w, h, c) = (frame.width, frame.height, frame.channels);
        if !(2..=16).contains(&m)
            || w % m != 0
            || h % m != 0
            || c == 0
            || frame.data.len() != w * h * c
        {
            return None;
        }
        let (ns, nt) = (w / m, h / m);
        let pad = shifts.iter().map(|&a| reach(m, a)).max()?;
        if pad > 4 * ns + 16 {
            return None;
        }
        let d = (m * m) as u32;
        let (kind, map): (Kind, Vec<u16>) = match model {
            Model::Exact => {
                let smax = 255 * d;
                let div = Div::find(2, d, 2 * d, 255, smax, |s| rdiv(s as u64, d as u64) as u32)?;
                (Kind::Exact(div), (0..=255u16).collect())
            }
            Model::Lut { frac_bits } => {
                let lut = lut_table(m, frac_bits);
                let hmax = m as u64 * lut[255] as u64;
                if hmax > u16::MAX as u64 || frac_bits > 16 {
                    return None;
                }
                // L[stage(h)] = rdiv(stage(h)·2^F, m) for every reachable h.
                let f = frac_bits;
                let (mul, den) = (2u32 << f, 2 * m as u32);
                let stage_max = 255;
                let mid = Div::find(mul, m as u32, den, u32::MAX, stage_max, |v| lut[v as usize])?;
                let _ = hmax;
                (
                    Kind::Lut { mid, frac_bits: f },
                    lut.iter().map(|&v| v as u16).collect(),
                )
            }
            Model::Float => return None,
        };
        let vw = (ns + 2 * pad) * c;
        let mut views = vec![0u16; h * m * vw];
        for (row, out) in frame
            .data
            .chunks_exact(w * c)
            .zip(views.chunks_exact_mut(m * vw))
        {
            for (u, v) in out.chunks_exact_mut(vw).enumerate() {
                for q in 0..ns + 2 * pad {
                    let lens = q.saturating_sub(pad).min(ns - 1);
                    let src = &row[(lens * m + u) * c..(lens * m + u + 1) * c];
                    for (o, &x) in v[q * c..(q + 1) * c].iter_mut().zip(src) {
                        *o = map[x as usize];
                    }
                }
            }
        }
        Some(NearestSlicer {
            m,
            c,
            ns,
            nt,
            pad,
            kind,
            views,
            hs: vec![0; w * h * c],
            acc: vec![0; w * c],
            bytes: vec![0; w * c],
        })
    }

    /// Slice `a'` into `out` (resized to the frame), equal to `refocus(frame, m, a', model)`.
    /// Panics if `a'` needs more padding than the shifts the slicer was made for.
    pub fn slice(&mut self, shift: i64, out: &mut Frame) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above); the code is the
            // same safe Rust, only compiled for 256-bit vectors.
            return unsafe { self.slice_avx2(shift, out) };
        }
        self.slice_body(shift, out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn slice_avx2(&mut self, shift: i64, out: &mut Frame) {
        self.slice_body(shift, out)
    }

    #[inline(always)]
    fn slice_body(&mut self, shift: i64, out: &mut Frame) {
        let (m, c, ns, nt) = (self.m, self.c, self.ns, self.nt);
        let (w, h) = (m * ns, m * nt);
        let n = w * c;
        let lw = ns * c;
        let vw = (ns + 2 * self.pad) * c;
        assert!(
            reach(m, shift) <= self.pad,
            "shift {shift} beyond the slicer's padding"
        );
        // Per phase: the view and start (in samples) of each of the m terms.
        let terms: Vec<Vec<(usize, usize)>> = (0..m as i64)
            .map(|p| {
                (0..m as i64)
                    .map(|i| {
                        let dl = floor_div(p + i * shift, m as i64) + self.pad as i64;
                        ((m - 1) - i as usize, dl as usize * c)
                    })
                    .collect()
            })
            .collect();
        let mid = match self.kind {
            Kind::Lut { mid, frac_bits } => Some((mid, frac_bits)),
            Kind::Exact(_) => None,
        };
        for (vrow, hrow) in self
            .views
            .chunks_exact(m * vw)
            .zip(self.hs.chunks_exact_mut(n))
        {
            for (t, o) in terms.iter().zip(hrow.chunks_exact_mut(lw)) {
                let (u, s) = t[0];
                o.copy_from_slice(&vrow[u * vw + s..u * vw + s + lw]);
                for &(u, s) in &t[1..] {
                    for (a, &b) in o.iter_mut().zip(&vrow[u * vw + s..u * vw + s + lw]) {
                        *a += b;
                    }
                }
            }
            if let Some((d, f)) = mid {
                for a in hrow.iter_mut() {
                    *a = d.apply(lut_stage(*a as u32, f) as u32) as u16;
                }
            }
        }
        out.width = w;
        out.height = h;
        out.channels = c;
        out.data.resize(n * h, 0);
        let vsrc = src_table(m, shift, nt);
        for (orow, srcs) in out.data.chunks_exact_mut(n).zip(vsrc.chunks_exact(m)) {
            self.acc
                .copy_from_slice(&self.hs[srcs[0] * n..(srcs[0] + 1) * n]);
            for &s in &srcs[1..] {
                for (a, &b) in self.acc.iter_mut().zip(&self.hs[s * n..(s + 1) * n]) {
                    *a += b;
                }
            }
            match self.kind {
                Kind::Exact(d) => {
                    for (o, &a) in self.bytes.iter_mut().zip(&self.acc) {
                        *o = d.apply(a as u32) as u8;
                    }
                }
                Kind::Lut { frac_bits, .. } => {
                    for (o, &a) in self.bytes.iter_mut().zip(&self.acc) {
                        *o = lut_stage(a as u32, frac_bits);
                    }
                }
            }
            interleave(&self.bytes, m, ns, c, orow);
        }
    }
}

/// Phase-major `(p, L, ch)` → sensor order `((L·m + p), ch)`.
#[inline(always)]
fn interleave(pm: &[u8], m: usize, ns: usize, c: usize, out: &mut [u8]) {
    match c {
        3 => interleave_c::<3>(pm, m, ns, out),
        1 => interleave_c::<1>(pm, m, ns, out),
        _ => {
            let lw = ns * c;
            for (p, src) in pm.chunks_exact(lw).enumerate() {
                for (l, px) in src.chunks_exact(c).enumerate() {
                    let o = (l * m + p) * c;
                    out[o..o + c].copy_from_slice(px);
                }
            }
        }
    }
}

/// One lens at a time: its `m` pixels gathered from the `m` phase rows.
#[inline(always)]
fn interleave_c<const C: usize>(pm: &[u8], m: usize, ns: usize, out: &mut [u8]) {
    let lw = ns * C;
    let rows: Vec<&[u8]> = pm.chunks_exact(lw).collect();
    for (l, lens) in out.chunks_exact_mut(m * C).enumerate() {
        for (px, row) in lens.chunks_exact_mut(C).zip(&rows) {
            px.copy_from_slice(&row[l * C..l * C + C]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equals_refocus_for_both_models_signs_channels_and_odd_m() {
        let mut st = 7u32;
        for (m, c, ns, nt) in [(6, 3, 7, 5), (5, 1, 6, 4), (3, 3, 5, 6), (2, 2, 4, 3)] {
            let f = Frame::from_fn(m * ns, m * nt, c, |_, _, _| {
                st ^= st << 13;
                st ^= st >> 17;
                st ^= st << 5;
                if st.is_multiple_of(7) {
                    255
                } else {
                    (st >> 24) as u8
                }
            });
            let shifts: Vec<i64> = (-3 * m as i64..=3 * m as i64).collect();
            for model in [
                Model::Exact,
                Model::Lut { frac_bits: 4 },
                Model::Lut { frac_bits: 0 },
            ] {
                let mut s = NearestSlicer::new(&f, m, &shifts, model).unwrap();
                let mut out = Frame::filled(1, 1, 1, 0);
                for &a in &shifts {
                    s.slice(a, &mut out);
                    let want = super::super::refocus(&f, m, a, model).unwrap();
                    assert_eq!(out, want, "m = {m}, c = {c}, a' = {a}, {model}");
                }
            }
        }
    }
}
