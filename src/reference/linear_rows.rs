//! The row passes of the linear reference ([`super::linear::refocus_taps`]):
//! the tap tables turned into per-frame plans, then whole rows at a time.
//!
//! Speed: the tap tables do not depend on the row, so they are turned once per
//! frame into plans. `exact` and `float` share one integer pass, `T ≤ 255·4m⁴ < 2^27`
//! exact in 32 bits. Linear interpolation is piecewise linear in `k` with a kink
//! at each lens centre, so the merged coefficient vector `c_k` of output `k` has a
//! sparse second difference `Δ²c_k = c_k − 2c_{k−1} + c_{k−2}` (only the views
//! passing a lens centre, on average one of the `m`, three columns each):
//! each pass keeps `D = Δc_k·x` and `S = c_k·x` as running sums ([`SlidePlan`]),
//! about 4 multiply-adds per output instead of `2m`. The vertical pass does the
//! same with whole rows. The final `rdiv(T, 4m⁴)` is `⌊T·(1/4m⁴) + 1/2⌋` in `f64`:
//! a real `T/4m⁴` is either exactly `k + 1/2` or at least `1/4m⁴ ≥ 2^−18` from it,
//! far beyond the `f64` error (≈ 2^−44 at 255), so this equals both `exact` and
//! `float` rounded half up. `lut` cannot slide (its tables are not linear): the
//! horizontal stage gathers up to `2m` table entries per output (channels
//! together), the vertical stage adds whole rows through each tap's `L_w`.
//! Measured ms/frame: `benches/reference.rs`.

use super::frame::Frame;
use super::linear::linear_lut_table;
use super::lut::lut_stage;
use std::collections::HashMap;

/// One axis's taps as flat `(offset, weight)` lists per output, zero weights
/// dropped; `merge` adds the weights of taps on the same source (valid for the
/// linear models `exact`/`float`, not for `lut` where `L_a + L_b ≠ L_{a+b}`).
/// Output `k` owns `taps[ends[k−1]..ends[k]]` (`ends[−1] = 0`).
struct Plan {
    ends: Vec<u32>,
    taps: Vec<(u32, u32)>,
}

impl Plan {
    fn new(t: &[[(usize, u32); 2]], m: usize, scale: usize, merge: bool) -> Self {
        let mut ends = Vec::with_capacity(t.len() / m);
        let mut taps = Vec::with_capacity(t.len() * 2);
        for out in t.chunks_exact(m) {
            let start = taps.len();
            for &(src, w) in out.iter().flatten() {
                if w == 0 {
                    continue;
                }
                let off = (src * scale) as u32;
                match taps[start..].iter_mut().find(|(o, _)| merge && *o == off) {
                    Some((_, acc)) => *acc += w,
                    None => taps.push((off, w)),
                }
            }
            ends.push(taps.len() as u32);
        }
        Plan { ends, taps }
    }

    fn outputs(&self) -> impl Iterator<Item = &[(u32, u32)]> {
        let mut start = 0usize;
        self.ends.iter().map(move |&e| {
            let s = &self.taps[start..e as usize];
            start = e as usize;
            s
        })
    }
}

/// `out[k·c + ch] = Σ w · row[off + ch]` over output `k`'s taps. Inlined into the
/// callers with a literal `c` so the channel loop unrolls for mono and RGB.
#[inline(always)]
fn hrow_weighted<T: Copy + Into<u32>>(row: &[T], plan: &Plan, c: usize, out: &mut [u32]) {
    for (o, taps) in out.chunks_exact_mut(c).zip(plan.outputs()) {
        o.fill(0);
        for &(off, w) in taps {
            let p = &row[off as usize..off as usize + c];
            for ch in 0..c {
                o[ch] += w * p[ch].into();
            }
        }
    }
}

/// `out[k·c + ch] = Σ L_w[row[off + ch]]` over output `k`'s taps (`C` channels
/// summed in registers; `C = 0` means "`c` channels, generic loop").
fn hrow_lut<const C: usize>(
    row: &[u8],
    plan: &Plan,
    tables: &[[u32; 256]],
    c: usize,
    out: &mut [u32],
) {
    for (o, taps) in out.chunks_exact_mut(c).zip(plan.outputs()) {
        if C == 0 {
            o.fill(0);
            for &(off, w) in taps {
                let (p, l) = (&row[off as usize..off as usize + c], &tables[w as usize]);
                for ch in 0..c {
                    o[ch] += l[p[ch] as usize];
                }
            }
        } else {
            let mut a = [0u32; C];
            for &(off, w) in taps {
                let (p, l) = (&row[off as usize..off as usize + C], &tables[w as usize]);
                for ch in 0..C {
                    a[ch] += l[p[ch] as usize];
                }
            }
            o.copy_from_slice(&a);
        }
    }
}

/// One axis's merged coefficients `c_k` (taps on the same source added, zero
/// weights dropped) as second differences: `first` is `c_0`; output `k ≥ 1` owns
/// `terms[ends[k−1]..ends[k]]` = `Δ²c_k` (with `c_{−1} = c_0`, so `Δ²c_1 = c_1 − c_0`).
/// Then `D_k = D_{k−1} + Δ²c_k·x` (`D_0 = 0`) and `S_k = S_{k−1} + D_k` give
/// `S_k = c_k·x`. Offsets are source index × `scale`. Partial sums may be negative
/// or wrap: the arithmetic is mod 2^32 and every `S_k` fits, so it is exact.
struct SlidePlan {
    first: Vec<(u32, i32)>,
    ends: Vec<u32>,
    terms: Vec<(u32, i32)>,
}

impl SlidePlan {
    fn new(t: &[[(usize, u32); 2]], m: usize, sources: usize, scale: usize) -> Self {
        let merged = |out: &[[(usize, u32); 2]]| -> Vec<(usize, i32)> {
            let mut v: Vec<(usize, i32)> = vec![];
            for &(src, w) in out.iter().flatten().filter(|t| t.1 != 0) {
                match v.iter_mut().find(|(s, _)| *s == src) {
                    Some((_, acc)) => *acc += w as i32,
                    None => v.push((src, w as i32)),
                }
            }
            v
        };
        let c: Vec<Vec<(usize, i32)>> = t.chunks_exact(m).map(merged).collect();
        let off = |s: usize| (s * scale) as u32;
        let first = c[0].iter().map(|&(s, w)| (off(s), w)).collect();
        let mut acc = vec![0i32; sources];
        let mut touched = vec![];
        let (mut ends, mut terms) = (vec![], vec![]);
        for k in 1..c.len() {
            let before = if k >= 2 { &c[k - 2] } else { &c[0] };
            for (cs, f) in [(&c[k], 1), (&c[k - 1], -2), (before, 1)] {
                for &(s, w) in cs {
                    if !touched.contains(&s) {
                        touched.push(s);
                    }
                    acc[s] += f * w;
                }
            }
            for s in touched.drain(..) {
                if acc[s] != 0 {
                    terms.push((off(s), acc[s]));
                    acc[s] = 0;
                }
            }
            ends.push(terms.len() as u32);
        }
        SlidePlan { first, ends, terms }
    }

    fn steps(&self) -> impl Iterator<Item = &[(u32, i32)]> {
        let mut start = 0usize;
        self.ends.iter().map(move |&e| {
            let s = &self.terms[start..e as usize];
            start = e as usize;
            s
        })
    }
}

/// One row of the horizontal pass, `C` channels interleaved:
/// `out[k·C + ch] = c_k·row[· + ch]` by the running sums of [`SlidePlan`].
fn hrow_slide<T: Copy + Into<i32>, const C: usize>(row: &[T], plan: &SlidePlan, out: &mut [u32]) {
    let (mut s, mut d) = ([0i32; C], [0i32; C]);
    for &(o, w) in &plan.first {
        for ch in 0..C {
            s[ch] = s[ch].wrapping_add(w.wrapping_mul(row[o as usize + ch].into()));
        }
    }
    let mut chunks = out.chunks_exact_mut(C);
    if let Some(first) = chunks.next() {
        for ch in 0..C {
            first[ch] = s[ch] as u32;
        }
    }
    for (o, terms) in chunks.zip(plan.steps()) {
        for &(off, w) in terms {
            let p = &row[off as usize..off as usize + C];
            for ch in 0..C {
                d[ch] = d[ch].wrapping_add(w.wrapping_mul(p[ch].into()));
            }
        }
        for ch in 0..C {
            s[ch] = s[ch].wrapping_add(d[ch]);
            o[ch] = s[ch] as u32;
        }
    }
}

/// The horizontal pass of every row of `src` (`n` samples a row), handed to
/// `sink(y, row)`: the sliding sums for mono and RGB, the tap gather otherwise.
fn hpass<T: Copy + Into<i32> + Into<u32>>(
    src: &[T],
    n: usize,
    c: usize,
    m: usize,
    h: &[[(usize, u32); 2]],
    mut sink: impl FnMut(usize, &[u32]),
) {
    let mut out = vec![0u32; n];
    let rows = src.chunks_exact(n).enumerate();
    match c {
        1 | 3 => {
            let plan = SlidePlan::new(h, m, n / c, c);
            for (y, row) in rows {
                if c == 1 {
                    hrow_slide::<T, 1>(row, &plan, &mut out);
                } else {
                    hrow_slide::<T, 3>(row, &plan, &mut out);
                }
                sink(y, &out);
            }
        }
        _ => {
            let plan = Plan::new(h, m, c, true);
            for (y, row) in rows {
                hrow_weighted(row, &plan, c, &mut out);
                sink(y, &out);
            }
        }
    }
}

/// Wrapping accumulators of the vertical pass (`u16` where the sums fit).
trait Wrap: Copy + Default {
    fn from_coef(w: i32) -> Self;
    fn mac(self, w: Self, x: Self) -> Self;
    fn add(self, o: Self) -> Self;
}
impl Wrap for u16 {
    fn from_coef(w: i32) -> Self {
        w as u16
    }
    fn mac(self, w: Self, x: Self) -> Self {
        self.wrapping_add(w.wrapping_mul(x))
    }
    fn add(self, o: Self) -> Self {
        self.wrapping_add(o)
    }
}
impl Wrap for u32 {
    fn from_coef(w: i32) -> Self {
        w as u32
    }
    fn mac(self, w: Self, x: Self) -> Self {
        self.wrapping_add(w.wrapping_mul(x))
    }
    fn add(self, o: Self) -> Self {
        self.wrapping_add(o)
    }
}

/// The vertical pass over whole rows of `src` (`n` samples a row) by the running
/// sums of [`SlidePlan`], each output row handed to `sink(y, row)`. Exact as long
/// as every true sum fits `A`.
fn vpass<T: Copy + Into<A>, A: Wrap>(
    src: &[T],
    n: usize,
    m: usize,
    v: &[[(usize, u32); 2]],
    mut sink: impl FnMut(usize, &[A]),
) {
    let plan = SlidePlan::new(v, m, src.len() / n, n);
    let (mut s, mut d) = (vec![A::default(); n], vec![A::default(); n]);
    let row = |o: u32| &src[o as usize..o as usize + n];
    for &(o, w) in &plan.first {
        let w = A::from_coef(w);
        for (a, &b) in s.iter_mut().zip(row(o)) {
            *a = a.mac(w, b.into());
        }
    }
    sink(0, &s);
    for (y, terms) in plan.steps().enumerate() {
        for &(o, w) in terms {
            let w = A::from_coef(w);
            for (a, &b) in d.iter_mut().zip(row(o)) {
                *a = a.mac(w, b.into());
            }
        }
        for (a, &b) in s.iter_mut().zip(&d) {
            *a = a.add(b);
        }
        sink(y + 1, &s);
    }
}

/// The integer sums `T` (SPEC §9) one output row at a time: `sink(y, row)` for
/// `y = 0..h` in order. `T` is a plain double sum, so the order of the passes is
/// free: for `m ≤ 11` the vertical pass goes first, on the 8-bit samples, in `u16`
/// (`Σ_g Σ_b w·x ≤ 255·2m² ≤ 61 710`); larger `m` sum horizontally first in `u32`.
pub(super) fn exact_rows(
    frame: &Frame,
    m: usize,
    h: &[[(usize, u32); 2]],
    v: &[[(usize, u32); 2]],
    sink: impl FnMut(usize, &[u32]),
) {
    let (c, rows) = (frame.channels, frame.height);
    let n = frame.width * c;
    if 255 * 2 * m * m <= u16::MAX as usize {
        let mut vs = vec![0u16; n * rows];
        vpass::<u8, u16>(&frame.data, n, m, v, |y, r| {
            vs[y * n..(y + 1) * n].copy_from_slice(r)
        });
        hpass(&vs, n, c, m, h, sink);
    } else {
        let mut hs = vec![0u32; n * rows];
        hpass(&frame.data, n, c, m, h, |y, r| {
            hs[y * n..(y + 1) * n].copy_from_slice(r)
        });
        vpass::<u32, u32>(&hs, n, m, v, sink);
    }
}

pub(super) fn lut_rows(
    frame: &Frame,
    m: usize,
    h: &[[(usize, u32); 2]],
    v: &[[(usize, u32); 2]],
    frac_bits: u32,
    out: &mut [u8],
) {
    let c = frame.channels;
    let n = frame.width * c;
    let tables: Vec<[u32; 256]> = (0..=2 * m as u32)
        .map(|w| linear_lut_table(m, w, frac_bits))
        .collect();
    // Horizontal stage to 8 bits.
    let hp = Plan::new(h, m, c, false);
    let mut hs = vec![0u8; n * frame.height];
    let mut acc = vec![0u32; n];
    for (row, o) in frame.data.chunks_exact(n).zip(hs.chunks_exact_mut(n)) {
        match c {
            1 => hrow_lut::<1>(row, &hp, &tables, 1, &mut acc),
            3 => hrow_lut::<3>(row, &hp, &tables, 3, &mut acc),
            _ => hrow_lut::<0>(row, &hp, &tables, c, &mut acc),
        }
        for (o, &a) in o.iter_mut().zip(&acc) {
            *o = lut_stage(a, frac_bits);
        }
    }
    // Vertical stage on the 8-bit rows through each tap's table. A source row is
    // read with the same weight by about two output rows (as lens j for one, as
    // lens j + 1 for another), so each (row, weight) is mapped once into a buffer
    // kept until its last use; the outputs then add whole mapped rows.
    let vp = Plan::new(v, m, n, false);
    let mut last: HashMap<(u32, u32), usize> = HashMap::new();
    for (r, taps) in vp.outputs().enumerate() {
        for &t in taps {
            last.insert(t, r);
        }
    }
    let mut cache: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
    let mut pool: Vec<Vec<u32>> = vec![];
    for (r, (o, taps)) in out.chunks_exact_mut(n).zip(vp.outputs()).enumerate() {
        acc.fill(0);
        for &(off, w) in taps {
            let mapped = cache.entry((off, w)).or_insert_with(|| {
                let mut b = pool.pop().unwrap_or_else(|| vec![0; n]);
                let l = &tables[w as usize];
                for (d, &x) in b.iter_mut().zip(&hs[off as usize..off as usize + n]) {
                    *d = l[x as usize];
                }
                b
            });
            for (a, &b) in acc.iter_mut().zip(mapped.iter()) {
                *a += b;
            }
        }
        for t in taps {
            if last[t] == r {
                pool.extend(cache.remove(t));
            }
        }
        for (o, &a) in o.iter_mut().zip(&acc) {
            *o = lut_stage(a, frac_bits);
        }
    }
}
