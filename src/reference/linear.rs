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
//! The row passes behind [`refocus_taps`] are in [`super::linear_rows`].

use super::anchor::Anchor;
use super::frame::Frame;
use super::interp::Interp;
use super::linear_rows::{exact_rows, lut_rows};
use super::lut::rdiv;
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
/// with `P = 2(k + i·a') − (m − 1) − anchor.half_offset(m, a')` (`centre`:
/// `− (m − 1)·a'`, exact), `j = floor(P / 2m)`, `w = P − 2m·j`. `lenses` is `n_s`
/// (or `n_t`). The weights sum to `2m`; `w ≡ P (mod 2)`, one parity per shift.
pub fn linear_taps(
    k: usize,
    i: usize,
    m: usize,
    shift: i64,
    lenses: usize,
    anchor: Anchor,
) -> [(usize, u32); 2] {
    let two_m = 2 * m as i64;
    let p = 2 * (k as i64 + i as i64 * shift) - (m as i64 - 1) - anchor.half_offset(m, shift);
    let j = p.div_euclid(two_m);
    let w = p - two_m * j;
    let col = |l: i64| (m - 1 - i) + m * l.clamp(0, lenses as i64 - 1) as usize;
    [(col(j), (two_m - w) as u32), (col(j + 1), w as u32)]
}

/// The taps of every output position `0..m·lenses`, flattened `[k][i]`.
pub fn linear_tap_table(
    m: usize,
    shift: i64,
    lenses: usize,
    anchor: Anchor,
) -> Vec<[(usize, u32); 2]> {
    (0..m * lenses)
        .flat_map(|k| (0..m).map(move |i| linear_taps(k, i, m, shift, lenses, anchor)))
        .collect()
}

/// SPEC §2's nearest rule written as linear taps: `[(src(k, i), 2m), (src(k, i), 0)]`.
/// Run through [`refocus_taps`] it must give exactly `refocus` (for `lut`, because
/// `L_{2m} = L` and `L_0 = 0`).
pub fn nearest_tap_table(
    m: usize,
    shift: i64,
    lenses: usize,
    anchor: Anchor,
) -> Vec<[(usize, u32); 2]> {
    super::shift::src_table(m, shift, lenses, anchor)
        .into_iter()
        .map(|s| [(s, 2 * m as u32), (s, 0)])
        .collect()
}

/// Refocuses `frame` at shift `a'` with SPEC §9's linear blend under `model`;
/// `float` is `T / 4m⁴` rounded half up to 8 bits (the same as `exact`).
pub fn refocus_linear(
    frame: &Frame,
    m: usize,
    shift: i64,
    model: Model,
    anchor: Anchor,
) -> Result<Frame> {
    check_frame(frame, m)?;
    let h = linear_tap_table(m, shift, frame.width / m, anchor);
    let v = linear_tap_table(m, shift, frame.height / m, anchor);
    refocus_taps(frame, m, &h, &v, model)
}

/// `T / 4m⁴` as real numbers, one `f64` per sample (same layout as `Frame::data`).
pub fn refocus_linear_float(
    frame: &Frame,
    m: usize,
    shift: i64,
    anchor: Anchor,
) -> Result<Vec<f64>> {
    check_frame(frame, m)?;
    let h = linear_tap_table(m, shift, frame.width / m, anchor);
    let v = linear_tap_table(m, shift, frame.height / m, anchor);
    check_taps(frame, m, &h, &v)?;
    let d = 4.0 * ((m * m) as f64).powi(2);
    let mut out = Vec::with_capacity(frame.data.len());
    exact_rows(frame, m, &h, &v, |_, row| {
        out.extend(row.iter().map(|&t| t as f64 / d));
    });
    Ok(out)
}

/// Refocuses with the given interpolation: nearest is SPEC §2 ([`refocus`]),
/// linear is SPEC §9 ([`refocus_linear`]), both registered to `anchor`.
pub fn refocus_interp(
    frame: &Frame,
    m: usize,
    shift: i64,
    model: Model,
    interp: Interp,
    anchor: Anchor,
) -> Result<Frame> {
    match interp {
        Interp::Nearest => refocus(frame, m, shift, model, anchor),
        Interp::Linear => refocus_linear(frame, m, shift, model, anchor),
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
        Model::Float | Model::Exact => {
            // rdiv(T, 4m⁴) = ⌊T/4m⁴ + 1/2⌋, exact in f64 (see `linear_rows`).
            let r = 1.0 / (4.0 * ((m * m) as f64).powi(2));
            exact_rows(frame, m, h, v, |y, row| {
                for (o, &t) in data[y * n..(y + 1) * n].iter_mut().zip(row) {
                    // Non-negative: truncation is floor; `as` saturates at 255.
                    *o = (t as f64 * r + 0.5) as u8;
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
        assert_eq!(linear_taps(0, 0, 3, 0, 4, Anchor::First), [(2, 2), (2, 4)]);
        // k = 1: P = 0, j = 0, w = 0: lens 0 alone.
        assert_eq!(linear_taps(1, 0, 3, 0, 4, Anchor::First), [(2, 6), (5, 0)]);
        // m = 2, a' = 1, k = 2, i = 1: P = 2·3 − 1 = 5, j = 1, w = 1 → lenses 1, 2.
        assert_eq!(linear_taps(2, 1, 2, 1, 4, Anchor::First), [(2, 3), (4, 1)]);
        // Right edge, m = 3, a' = 3, k = 11, i = 2: P = 32, j = 5, w = 2; lenses 5
        // and 6 of 4 both clamp to lens 3 (column 9).
        assert_eq!(linear_taps(11, 2, 3, 3, 4, Anchor::First), [(9, 4), (9, 2)]);
        // Centre, m = 3, a' = 1, k = 0, i = 1: P = 2 − 2 − 2 = −2, j = −1, w = 4:
        // lens −1 (clamped to 0) weight 2, lens 0 weight 4, view 1 is column 1.
        assert_eq!(linear_taps(0, 1, 3, 1, 4, Anchor::Centre), [(1, 2), (1, 4)]);
        // Centre, m = 2, a' = 1 (odd: w even here): k = 2, i = 1: P = 6 − 1 − 1 = 4,
        // j = 1, w = 0 → lens 1 alone, the central view's place.
        assert_eq!(linear_taps(2, 1, 2, 1, 4, Anchor::Centre), [(2, 4), (4, 0)]);
    }
}
