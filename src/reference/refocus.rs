//! The software reference: shift-and-integrate (SPEC §2) under each model (SPEC §3).
//!
//! Separable like the hardware: a horizontal pass over every row, then a vertical
//! pass over the horizontal result. For `exact` the intermediate sums stay exact;
//! for `lut` each pass is the 8-bit LUT stage.
//!
//! Speed (the paper's 1140 × 720 RGB frame in about 4–5 ms on one core, see
//! `benches/reference.rs`): the source rule of SPEC §2 does not depend on the
//! row, so it is turned once per frame into a plan (`HPlan`): the horizontal
//! pass of every row is a sliding sum that, from one output to the next, swaps
//! only the views whose source column changes (on average one of the `m`). The
//! vertical pass adds whole rows. Nothing is allocated per pixel or per row; the
//! `1/m²` division of `exact` is a table (`rdiv(S, m²)` for every reachable `S`);
//! the `lut` stages map each sample through `L` once (each is read by `m`
//! outputs), the vertical stage keeping `L[h]` of every horizontal output. No
//! threads. The brute-force tests in `tests/reference.rs` check all of it against
//! the definitions.

use super::frame::Frame;
use super::lut::{lut_stage, lut_table, rdiv};
use super::model::Model;
use super::shift::src_table;
use crate::error::{Error, Result};

/// Smallest and largest micro-image size SPEC §1 allows.
pub const M_MIN: usize = 2;
pub const M_MAX: usize = 16;

/// Checks `m` and that the frame is a whole number of micro images.
pub fn check_geometry(width: usize, height: usize, m: usize) -> Result<()> {
    if !(M_MIN..=M_MAX).contains(&m) {
        return Err(Error::usage(format!(
            "m = {m} is out of range: micro images must be {M_MIN}..={M_MAX} pixels wide"
        )));
    }
    if width == 0 || height == 0 || !width.is_multiple_of(m) || !height.is_multiple_of(m) {
        return Err(Error::input(format!(
            "image is {width} x {height}, which is not a whole number of {m} x {m} micro images"
        )));
    }
    Ok(())
}

/// Checks a model's parameter.
pub fn check_model(model: Model) -> Result<()> {
    if let Model::Lut { frac_bits } = model {
        Model::frac_bits_in_range(frac_bits.into(), &format!("frac-bits = {frac_bits}"))
            .map_err(Error::usage)?;
    }
    Ok(())
}

fn check_frame(frame: &Frame, m: usize) -> Result<()> {
    check_geometry(frame.width, frame.height, m)?;
    if frame.channels == 0 || frame.data.len() != frame.width * frame.height * frame.channels {
        return Err(Error::input(format!(
            "frame data has {} bytes, expected {} x {} x {}",
            frame.data.len(),
            frame.width,
            frame.height,
            frame.channels
        )));
    }
    Ok(())
}

/// `S / m²` as real numbers, one `f64` per sample (same layout as `Frame::data`).
pub fn refocus_float(frame: &Frame, m: usize, shift: i64) -> Result<Vec<f64>> {
    let sums = refocus_sums(frame, m, shift)?;
    let d = (m * m) as f64;
    Ok(sums.into_iter().map(|s| s as f64 / d).collect())
}

/// The exact double sums `S[r][k]` (SPEC §2) for every sample.
pub fn refocus_sums(frame: &Frame, m: usize, shift: i64) -> Result<Vec<u32>> {
    check_frame(frame, m)?;
    let n = frame.width * frame.channels;
    let mut out = vec![0u32; n * frame.height];
    exact_rows(frame, m, shift, |y, row| {
        for (o, &s) in out[y * n..(y + 1) * n].iter_mut().zip(row) {
            *o = s as u32;
        }
    });
    Ok(out)
}

/// Refocuses `frame` at shift `a'` under `model`; `float` is rounded half up to 8 bits.
pub fn refocus(frame: &Frame, m: usize, shift: i64, model: Model) -> Result<Frame> {
    check_frame(frame, m)?;
    check_model(model)?;
    let data = match model {
        Model::Float => {
            // S/m² in f64, rounded half up. (This always equals `exact`: a real
            // S/m² is either exactly k + 1/2, which f64 represents, or at least
            // 1/(2m²) away from it, far beyond f64 rounding.)
            let d = (m * m) as f64;
            let n = frame.width * frame.channels;
            let mut out = vec![0u8; n * frame.height];
            exact_rows(frame, m, shift, |y, row| {
                for (o, &s) in out[y * n..(y + 1) * n].iter_mut().zip(row) {
                    // Non-negative: truncation is floor; `as` saturates at 255.
                    *o = (s as f64 / d + 0.5) as u8;
                }
            });
            out
        }
        Model::Exact => {
            let d = (m * m) as u64;
            // rdiv(S, m²) for every S in 0..=255·m² (≤ 65 281 bytes).
            let div: Vec<u8> = (0..=255 * d).map(|s| rdiv(s, d) as u8).collect();
            let n = frame.width * frame.channels;
            let mut out = vec![0u8; n * frame.height];
            exact_rows(frame, m, shift, |y, row| {
                for (o, &s) in out[y * n..(y + 1) * n].iter_mut().zip(row) {
                    *o = div[s as usize];
                }
            });
            out
        }
        Model::Lut { frac_bits } => refocus_lut(frame, m, shift, frac_bits),
    };
    Ok(Frame {
        width: frame.width,
        height: frame.height,
        channels: frame.channels,
        data,
    })
}

/// The horizontal pass of one row as a sliding sum. Output `k + 1` differs from
/// output `k` only in the views whose source column changes (`(k + 1 + i·a')` a
/// multiple of `m`, and not held by the edge clamp): on average one view per
/// output instead of `m`. `first` are the `m` source offsets of output 0; then
/// for each `k ≥ 1` the `(old, new)` offset pairs `pairs[ends[k−2]..ends[k−1]]`.
/// Offsets are source columns × channels. The sums are updated with wrapping
/// arithmetic, which is exact because every true sum fits the accumulator.
struct HPlan {
    first: Vec<u32>,
    ends: Vec<u32>,
    pairs: Vec<[u32; 2]>,
}

impl HPlan {
    fn new(m: usize, shift: i64, lenses: usize, c: usize) -> Self {
        let t = src_table(m, shift, lenses);
        let w = m * lenses;
        let first = t[..m].iter().map(|&s| (s * c) as u32).collect();
        let mut ends = Vec::with_capacity(w);
        let mut pairs = Vec::with_capacity(w + m);
        for k in 1..w {
            for i in 0..m {
                let (old, new) = (t[(k - 1) * m + i], t[k * m + i]);
                if old != new {
                    pairs.push([(old * c) as u32, (new * c) as u32]);
                }
            }
            ends.push(pairs.len() as u32);
        }
        HPlan { first, ends, pairs }
    }
}

/// Accumulator of the passes: `u16` where the sums fit, else `u32`.
trait Acc: Copy + Default + Into<u32> + TryFrom<u32> + std::ops::AddAssign {
    fn wadd(self, o: Self) -> Self;
    fn wsub(self, o: Self) -> Self;
}
impl Acc for u16 {
    fn wadd(self, o: Self) -> Self {
        self.wrapping_add(o)
    }
    fn wsub(self, o: Self) -> Self {
        self.wrapping_sub(o)
    }
}
impl Acc for u32 {
    fn wadd(self, o: Self) -> Self {
        self.wrapping_add(o)
    }
    fn wsub(self, o: Self) -> Self {
        self.wrapping_sub(o)
    }
}

#[inline(always)]
fn hrow_fixed<T: Copy, A: Acc + From<T>, const C: usize>(row: &[T], plan: &HPlan, out: &mut [A]) {
    let mut acc = [A::default(); C];
    for &s in &plan.first {
        let p = &row[s as usize..s as usize + C];
        for ch in 0..C {
            acc[ch] = acc[ch].wadd(A::from(p[ch]));
        }
    }
    let mut chunks = out.chunks_exact_mut(C);
    if let Some(o) = chunks.next() {
        o.copy_from_slice(&acc);
    }
    let mut start = 0usize;
    for (o, &end) in chunks.zip(&plan.ends) {
        for &[old, new] in &plan.pairs[start..end as usize] {
            let (po, pn) = (
                &row[old as usize..old as usize + C],
                &row[new as usize..new as usize + C],
            );
            for ch in 0..C {
                acc[ch] = acc[ch].wadd(A::from(pn[ch])).wsub(A::from(po[ch]));
            }
        }
        start = end as usize;
        o.copy_from_slice(&acc);
    }
}

fn hrow_dyn<T: Copy, A: Acc + From<T>>(row: &[T], plan: &HPlan, c: usize, out: &mut [A]) {
    for ch in 0..c {
        let mut acc = A::default();
        for &s in &plan.first {
            acc = acc.wadd(A::from(row[s as usize + ch]));
        }
        out[ch] = acc;
        let mut start = 0usize;
        for (k, &end) in plan.ends.iter().enumerate() {
            for &[old, new] in &plan.pairs[start..end as usize] {
                acc = acc
                    .wadd(A::from(row[new as usize + ch]))
                    .wsub(A::from(row[old as usize + ch]));
            }
            start = end as usize;
            out[(k + 1) * c + ch] = acc;
        }
    }
}

/// One row of the horizontal pass: `out[k·C + ch] = Σ_i row[src(k, i)·C + ch]`.
fn hrow<T: Copy, A: Acc + From<T>>(row: &[T], plan: &HPlan, c: usize, out: &mut [A]) {
    match c {
        1 => hrow_fixed::<T, A, 1>(row, plan, out),
        3 => hrow_fixed::<T, A, 3>(row, plan, out),
        _ => hrow_dyn(row, plan, c, out),
    }
}

/// Exact sums `S` (≤ 255·16² = 65 280, so `u16` holds them), one output row at a
/// time: `sink(y, row)` is called for `y = 0..h` in order.
fn exact_rows(frame: &Frame, m: usize, shift: i64, mut sink: impl FnMut(usize, &[u16])) {
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let n = w * c;
    let plan = HPlan::new(m, shift, w / m, c);
    let vsrc = src_table(m, shift, h / m);
    // Horizontal pass: exact sums of m samples (≤ 16·255, fits u16).
    let mut hs = vec![0u16; n * h];
    for (row, out) in frame.data.chunks_exact(n).zip(hs.chunks_exact_mut(n)) {
        hrow(row, &plan, c, out);
    }
    // Vertical pass: whole rows at a time.
    let mut acc = vec![0u16; n];
    for (y, srcs) in vsrc.chunks_exact(m).enumerate() {
        acc.copy_from_slice(&hs[srcs[0] * n..(srcs[0] + 1) * n]);
        for &s in &srcs[1..] {
            for (a, &b) in acc.iter_mut().zip(&hs[s * n..(s + 1) * n]) {
                *a += b;
            }
        }
        sink(y, &acc);
    }
}

fn lut_fits_u16(m: usize, frac_bits: u32) -> bool {
    m as u64 * lut_table(m, frac_bits)[255] as u64 <= u16::MAX as u64
}

fn lut_as<A: Acc>(m: usize, frac_bits: u32) -> [A; 256] {
    lut_table(m, frac_bits).map(|v| A::try_from(v).unwrap_or_default())
}

/// The horizontal LUT stage alone (what the hardware's first FIR outputs).
pub fn hstage_lut(frame: &Frame, m: usize, shift: i64, frac_bits: u32) -> Frame {
    let data = if lut_fits_u16(m, frac_bits) {
        hstage_lut_in::<u16>(frame, m, shift, frac_bits)
    } else {
        hstage_lut_in::<u32>(frame, m, shift, frac_bits)
    };
    Frame {
        width: frame.width,
        height: frame.height,
        channels: frame.channels,
        data,
    }
}

fn hstage_lut_in<A: Acc + From<A>>(frame: &Frame, m: usize, shift: i64, frac_bits: u32) -> Vec<u8> {
    let n = frame.width * frame.channels;
    let mut hs = vec![0u8; n * frame.height];
    hstage_rows::<A>(frame, m, shift, frac_bits, |y, acc| {
        for (o, &a) in hs[y * n..(y + 1) * n].iter_mut().zip(acc) {
            *o = lut_stage(a.into(), frac_bits);
        }
    });
    hs
}

/// The horizontal LUT sums `Σ_i L[x_i]` of every row, handed to `sink(y, row)`.
fn hstage_rows<A: Acc + From<A>>(
    frame: &Frame,
    m: usize,
    shift: i64,
    frac_bits: u32,
    mut sink: impl FnMut(usize, &[A]),
) {
    let (w, c) = (frame.width, frame.channels);
    let n = w * c;
    let lut = lut_as::<A>(m, frac_bits);
    let plan = HPlan::new(m, shift, w / m, c);
    let mut mapped = vec![A::default(); n];
    let mut acc = vec![A::default(); n];
    for (y, row) in frame.data.chunks_exact(n).enumerate() {
        for (d, &x) in mapped.iter_mut().zip(row) {
            *d = lut[x as usize];
        }
        hrow(&mapped, &plan, c, &mut acc);
        sink(y, &acc);
    }
}

fn refocus_lut(frame: &Frame, m: usize, shift: i64, frac_bits: u32) -> Vec<u8> {
    if lut_fits_u16(m, frac_bits) {
        refocus_lut_in::<u16>(frame, m, shift, frac_bits)
    } else {
        refocus_lut_in::<u32>(frame, m, shift, frac_bits)
    }
}

fn refocus_lut_in<A: Acc + From<A>>(
    frame: &Frame,
    m: usize,
    shift: i64,
    frac_bits: u32,
) -> Vec<u8> {
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let n = w * c;
    let lut = lut_as::<A>(m, frac_bits);
    let vsrc = src_table(m, shift, h / m);
    // Each horizontal output is read by m vertical outputs: keep it as L[stage(·)],
    // the vertical stage's table entry, computed once.
    let mut mapped = vec![A::default(); n * h];
    hstage_rows::<A>(frame, m, shift, frac_bits, |y, acc| {
        for (o, &a) in mapped[y * n..(y + 1) * n].iter_mut().zip(acc) {
            *o = lut[lut_stage(a.into(), frac_bits) as usize];
        }
    });
    let mut out = vec![0u8; n * h];
    let mut acc = vec![A::default(); n];
    for (o, srcs) in out.chunks_exact_mut(n).zip(vsrc.chunks_exact(m)) {
        acc.copy_from_slice(&mapped[srcs[0] * n..(srcs[0] + 1) * n]);
        for &s in &srcs[1..] {
            for (a, &b) in acc.iter_mut().zip(&mapped[s * n..(s + 1) * n]) {
                *a += b;
            }
        }
        for (o, &a) in o.iter_mut().zip(&acc) {
            *o = lut_stage(a.into(), frac_bits);
        }
    }
    out
}
