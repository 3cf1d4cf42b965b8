//! The software reference for `--interp linear` (SPEC §9), under each model.
//!
//! Every output column `k` takes, for each view `i`, two taps: lens `j` with
//! weight `2m − w` and lens `j + 1` with weight `w` ([`linear_taps`]); rows the
//! same. The weights of one view sum to `2m`, so one stage divides by `2m²` and
//! the two stages by `4m⁴`.
//!
//! The engine ([`refocus_taps`]) takes the tap tables as data, so the same code
//! runs the nearest rule written as taps (`(src, 2m), (src, 0)`): with every `w = 0`
//! the `lut` model must be SPEC §3's `lut` (`L_{2m} = L`), which the tests check.
//!
//! Speed: the tap tables do not depend on the row, so they are built once per
//! frame as flat `(offset, weight)` lists without the zero-weight taps. The
//! horizontal pass is a gather of at most `2m` taps per output (channels
//! together); the vertical pass adds whole rows, weighted (`exact`, `float`), or
//! through the weight's table `L_w` (`lut`). `exact` and `float` share one integer
//! pass: `T ≤ 255·4m⁴ < 2^27` is exact in `u32`, and `T / 4m⁴` rounded half up in
//! `f64` equals `rdiv(T, 4m⁴)` (a real `T/4m⁴` is either exactly `k + 1/2` or at
//! least `1/4m⁴` from it). See `benches/reference.rs` for the measured ms/frame.

use super::frame::Frame;
use super::interp::Interp;
use super::lut::{lut_stage, rdiv};
use super::model::Model;
use super::refocus::{check_geometry, check_model, refocus};
use crate::error::{Error, Result};

/// `L_w[x] = rdiv(x·w·2^F, 2m²)` for `x` in `0..=255` (SPEC §9): the table of one
/// tap whose blend weight is `w` (of `2m`). `L_{2m}` is SPEC §3's `L`, `L_0 = 0`.
pub fn linear_lut_table(m: usize, w: u32, frac_bits: u32) -> [u32; 256] {
    let d = 2 * (m * m) as u64;
    let mut t = [0u32; 256];
    for (x, e) in t.iter_mut().enumerate() {
        *e = rdiv(((x as u64) * w as u64) << frac_bits, d) as u32;
    }
    t
}

/// The two taps of output column (or row) `k`, view `i` (SPEC §9):
/// `[(sensor column of lens clamp(j), 2m − w), (sensor column of lens clamp(j + 1), w)]`
/// with `P = 2(k + i·a') − (m − 1)`, `j = floor(P / 2m)`, `w = P − 2m·j`.
/// `lenses` is `n_s` (or `n_t`). The weights sum to `2m`; `w ≡ m − 1 (mod 2)`.
pub fn linear_taps(k: usize, i: usize, m: usize, shift: i64, lenses: usize) -> [(usize, u32); 2] {
    let two_m = 2 * m as i64;
    let p = 2 * (k as i64 + i as i64 * shift) - (m as i64 - 1);
    let j = p.div_euclid(two_m);
    let w = p - two_m * j;
    let col = |l: i64| (m - 1 - i) + m * l.clamp(0, lenses as i64 - 1) as usize;
    [(col(j), (two_m - w) as u32), (col(j + 1), w as u32)]
}

/// The taps of every output position `0..m·lenses`, flattened `[k][i]`.
pub fn linear_tap_table(m: usize, shift: i64, lenses: usize) -> Vec<[(usize, u32); 2]> {
    (0..m * lenses)
        .flat_map(|k| (0..m).map(move |i| linear_taps(k, i, m, shift, lenses)))
        .collect()
}

/// SPEC §2's nearest rule written as linear taps: `[(src(k, i), 2m), (src(k, i), 0)]`.
/// Run through [`refocus_taps`] it must give exactly `refocus` (for `lut`, because
/// `L_{2m} = L` and `L_0 = 0`).
pub fn nearest_tap_table(m: usize, shift: i64, lenses: usize) -> Vec<[(usize, u32); 2]> {
    super::shift::src_table(m, shift, lenses)
        .into_iter()
        .map(|s| [(s, 2 * m as u32), (s, 0)])
        .collect()
}

/// Refocuses `frame` at shift `a'` with SPEC §9's linear blend under `model`;
/// `float` is `T / 4m⁴` rounded half up to 8 bits (the same as `exact`).
pub fn refocus_linear(frame: &Frame, m: usize, shift: i64, model: Model) -> Result<Frame> {
    check_frame(frame, m)?;
    let h = linear_tap_table(m, shift, frame.width / m);
    let v = linear_tap_table(m, shift, frame.height / m);
    refocus_taps(frame, m, &h, &v, model)
}

/// `T / 4m⁴` as real numbers, one `f64` per sample (same layout as `Frame::data`).
pub fn refocus_linear_float(frame: &Frame, m: usize, shift: i64) -> Result<Vec<f64>> {
    check_frame(frame, m)?;
    let h = linear_tap_table(m, shift, frame.width / m);
    let v = linear_tap_table(m, shift, frame.height / m);
    check_taps(frame, m, &h, &v)?;
    let d = 4.0 * ((m * m) as f64).powi(2);
    let mut out = Vec::with_capacity(frame.data.len());
    exact_rows(frame, m, &h, &v, |_, row| {
        out.extend(row.iter().map(|&t| t as f64 / d));
    });
    Ok(out)
}

/// Refocuses with the given interpolation: nearest is SPEC §2 ([`refocus`]),
/// linear is SPEC §9 ([`refocus_linear`]).
pub fn refocus_interp(
    frame: &Frame,
    m: usize,
    shift: i64,
    model: Model,
    interp: Interp,
) -> Result<Frame> {
    match interp {
        Interp::Nearest => refocus(frame, m, shift, model),
        Interp::Linear => refocus_linear(frame, m, shift, model),
    }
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

fn check_taps(
    frame: &Frame,
    m: usize,
    h: &[[(usize, u32); 2]],
    v: &[[(usize, u32); 2]],
) -> Result<()> {
    for (name, t, n) in [("column", h, frame.width), ("row", v, frame.height)] {
        if t.len() != n * m {
            return Err(Error::input(format!(
                "{name} tap table has {} entries, expected {n} x {m}",
                t.len()
            )));
        }
        for pair in t {
            if pair.iter().any(|&(c, _)| c >= n) || pair[0].1 + pair[1].1 != 2 * m as u32 {
                return Err(Error::input(format!(
                    "{name} tap {pair:?}: sources must be below {n} and weights sum to {}",
                    2 * m
                )));
            }
        }
    }
    Ok(())
}

/// Refocuses with explicit tap tables (`h`: `[k][i]` for columns, `v`: `[r][g]`
/// for rows), each view's two weights summing to `2m`. [`refocus_linear`] passes
/// [`linear_tap_table`]; [`nearest_tap_table`] reproduces SPEC §2.
pub fn refocus_taps(
    frame: &Frame,
    m: usize,
    h: &[[(usize, u32); 2]],
    v: &[[(usize, u32); 2]],
    model: Model,
) -> Result<Frame> {
    check_frame(frame, m)?;
    check_model(model)?;
    check_taps(frame, m, h, v)?;
    let n = frame.width * frame.channels;
    let mut data = vec![0u8; n * frame.height];
    match model {
        Model::Float => {
            let d = 4.0 * ((m * m) as f64).powi(2);
            exact_rows(frame, m, h, v, |y, row| {
                for (o, &t) in data[y * n..(y + 1) * n].iter_mut().zip(row) {
                    // Non-negative: truncation is floor; `as` saturates at 255.
                    *o = (t as f64 / d + 0.5) as u8;
                }
            });
        }
        Model::Exact => {
            let d = 4 * (m * m * m * m) as u32;
            exact_rows(frame, m, h, v, |y, row| {
                for (o, &t) in data[y * n..(y + 1) * n].iter_mut().zip(row) {
                    // rdiv(T, d); 2T + d < 2^28 fits u32.
                    *o = ((2 * t + d) / (2 * d)) as u8;
                }
            });
        }
        Model::Lut { frac_bits } => lut_rows(frame, m, h, v, frac_bits, &mut data),
    }
    Ok(Frame {
        width: frame.width,
        height: frame.height,
        channels: frame.channels,
        data,
    })
}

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
fn hrow_weighted(row: &[u8], plan: &Plan, c: usize, out: &mut [u32]) {
    for (o, taps) in out.chunks_exact_mut(c).zip(plan.outputs()) {
        o.fill(0);
        for &(off, w) in taps {
            let p = &row[off as usize..off as usize + c];
            for ch in 0..c {
                o[ch] += w * p[ch] as u32;
            }
        }
    }
}

/// `out[k·c + ch] = Σ L_w[row[off + ch]]` over output `k`'s taps.
#[inline(always)]
fn hrow_lut(row: &[u8], plan: &Plan, tables: &[[u32; 256]], c: usize, out: &mut [u32]) {
    for (o, taps) in out.chunks_exact_mut(c).zip(plan.outputs()) {
        o.fill(0);
        for &(off, w) in taps {
            let (p, l) = (&row[off as usize..off as usize + c], &tables[w as usize]);
            for ch in 0..c {
                o[ch] += l[p[ch] as usize];
            }
        }
    }
}

/// The integer sums `T` (SPEC §9) one output row at a time: `sink(y, row)` for
/// `y = 0..h` in order.
fn exact_rows(
    frame: &Frame,
    m: usize,
    h: &[[(usize, u32); 2]],
    v: &[[(usize, u32); 2]],
    mut sink: impl FnMut(usize, &[u32]),
) {
    let c = frame.channels;
    let n = frame.width * c;
    let hp = Plan::new(h, m, c, true);
    // Horizontal pass: Σ_i Σ_b w·x ≤ 255·2m² per sample.
    let mut hs = vec![0u32; n * frame.height];
    for (row, out) in frame.data.chunks_exact(n).zip(hs.chunks_exact_mut(n)) {
        match c {
            1 => hrow_weighted(row, &hp, 1, out),
            3 => hrow_weighted(row, &hp, 3, out),
            _ => hrow_weighted(row, &hp, c, out),
        }
    }
    // Vertical pass: weighted whole rows.
    let vp = Plan::new(v, m, n, true);
    let mut acc = vec![0u32; n];
    for (y, taps) in vp.outputs().enumerate() {
        acc.fill(0);
        for &(off, w) in taps {
            for (a, &b) in acc.iter_mut().zip(&hs[off as usize..off as usize + n]) {
                *a += w * b;
            }
        }
        sink(y, &acc);
    }
}

fn lut_rows(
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
            1 => hrow_lut(row, &hp, &tables, 1, &mut acc),
            3 => hrow_lut(row, &hp, &tables, 3, &mut acc),
            _ => hrow_lut(row, &hp, &tables, c, &mut acc),
        }
        for (o, &a) in o.iter_mut().zip(&acc) {
            *o = lut_stage(a, frac_bits);
        }
    }
    // Vertical stage on the 8-bit rows, through each tap's table.
    let vp = Plan::new(v, m, n, false);
    for (o, taps) in out.chunks_exact_mut(n).zip(vp.outputs()) {
        acc.fill(0);
        for &(off, w) in taps {
            let l = &tables[w as usize];
            for (a, &b) in acc.iter_mut().zip(&hs[off as usize..off as usize + n]) {
                *a += l[b as usize];
            }
        }
        for (o, &a) in o.iter_mut().zip(&acc) {
            *o = lut_stage(a, frac_bits);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_2m_is_spec3_table_and_0_is_zero() {
        for m in 2..=16 {
            for f in 0..=12 {
                let l = super::super::lut::lut_table(m, f);
                assert_eq!(linear_lut_table(m, 2 * m as u32, f), l, "m={m} F={f}");
                assert!(linear_lut_table(m, 0, f).iter().all(|&v| v == 0));
            }
        }
    }

    #[test]
    fn taps_by_hand() {
        // m = 3, a' = 0, k = 0, i = 0: P = 0 − 2 = −2, j = −1, w = 4: lens −1
        // (clamped to 0) weight 2, lens 0 weight 4; view i = 0 is column 2.
        assert_eq!(linear_taps(0, 0, 3, 0, 4), [(2, 2), (2, 4)]);
        // k = 1: P = 0, j = 0, w = 0: lens 0 alone.
        assert_eq!(linear_taps(1, 0, 3, 0, 4), [(2, 6), (5, 0)]);
        // m = 2, a' = 1, k = 2, i = 1: P = 2·3 − 1 = 5, j = 1, w = 1 → lenses 1, 2.
        assert_eq!(linear_taps(2, 1, 2, 1, 4), [(2, 3), (4, 1)]);
        // Right edge, m = 3, a' = 3, k = 11, i = 2: P = 32, j = 5, w = 2; lenses 5
        // and 6 of 4 both clamp to lens 3 (column 9).
        assert_eq!(linear_taps(11, 2, 3, 3, 4), [(9, 4), (9, 2)]);
    }
}
