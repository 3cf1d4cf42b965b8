//! The software reference: shift-and-integrate (SPEC §2) under each model (SPEC §3).
//!
//! Separable like the hardware: a horizontal pass over every row, then a vertical
//! pass over the horizontal result. For `exact` the intermediate sums stay exact;
//! for `lut` each pass is the 8-bit LUT stage.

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
        if frac_bits > Model::MAX_FRAC_BITS {
            return Err(Error::usage(format!(
                "frac-bits = {frac_bits} is out of range 0..={}",
                Model::MAX_FRAC_BITS
            )));
        }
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
    check_geometry(frame.width, frame.height, m)?;
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let hsrc = src_table(m, shift, w / m);
    let vsrc = src_table(m, shift, h / m);
    // Horizontal pass: exact sums of m samples (≤ 16·255, fits u16).
    let mut hs = vec![0u16; w * h * c];
    for y in 0..h {
        let row = &frame.data[y * w * c..(y + 1) * w * c];
        let out = &mut hs[y * w * c..(y + 1) * w * c];
        for k in 0..w {
            for &s in &hsrc[k * m..(k + 1) * m] {
                for ch in 0..c {
                    out[k * c + ch] += row[s * c + ch] as u16;
                }
            }
        }
    }
    // Vertical pass: whole rows at a time.
    let mut out = vec![0u32; w * h * c];
    for y in 0..h {
        let o = &mut out[y * w * c..(y + 1) * w * c];
        for &s in &vsrc[y * m..(y + 1) * m] {
            let r = &hs[s * w * c..(s + 1) * w * c];
            for (a, &b) in o.iter_mut().zip(r) {
                *a += b as u32;
            }
        }
    }
    Ok(out)
}

/// Refocuses `frame` at shift `a'` under `model`; `float` is rounded half up to 8 bits.
pub fn refocus(frame: &Frame, m: usize, shift: i64, model: Model) -> Result<Frame> {
    check_geometry(frame.width, frame.height, m)?;
    check_model(model)?;
    let data = match model {
        Model::Float => refocus_float(frame, m, shift)?
            .into_iter()
            .map(|v| (v + 0.5).floor().min(255.0) as u8)
            .collect(),
        Model::Exact => {
            let d = (m * m) as u64;
            refocus_sums(frame, m, shift)?
                .into_iter()
                .map(|s| rdiv(s as u64, d) as u8)
                .collect()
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

/// The horizontal LUT stage alone (what the hardware's first FIR outputs).
pub fn hstage_lut(frame: &Frame, m: usize, shift: i64, frac_bits: u32) -> Frame {
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let lut = lut_table(m, frac_bits);
    let hsrc = src_table(m, shift, w / m);
    let mut hs = vec![0u8; w * h * c];
    for y in 0..h {
        let row = &frame.data[y * w * c..(y + 1) * w * c];
        for k in 0..w {
            for ch in 0..c {
                let sum: u32 = hsrc[k * m..(k + 1) * m]
                    .iter()
                    .map(|&s| lut[row[s * c + ch] as usize])
                    .sum();
                hs[(y * w + k) * c + ch] = lut_stage(sum, frac_bits);
            }
        }
    }
    Frame {
        width: w,
        height: h,
        channels: c,
        data: hs,
    }
}

fn refocus_lut(frame: &Frame, m: usize, shift: i64, frac_bits: u32) -> Vec<u8> {
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let lut = lut_table(m, frac_bits);
    let hs = hstage_lut(frame, m, shift, frac_bits);
    let vsrc = src_table(m, shift, h / m);
    let mut out = vec![0u8; w * h * c];
    let mut acc = vec![0u32; w * c];
    for y in 0..h {
        acc.iter_mut().for_each(|a| *a = 0);
        for &s in &vsrc[y * m..(y + 1) * m] {
            let r = &hs.data[s * w * c..(s + 1) * w * c];
            for (a, &b) in acc.iter_mut().zip(r) {
                *a += lut[b as usize];
            }
        }
        for (o, &a) in out[y * w * c..(y + 1) * w * c].iter_mut().zip(&acc) {
            *o = lut_stage(a, frac_bits);
        }
    }
    out
}
