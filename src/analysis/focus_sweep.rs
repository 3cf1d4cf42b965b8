//! Focus sweeps: refocus one raw frame at a list of shifts and score each result
//! with a plain sharpness measure, to see where a scene is in focus.
//!
//! # The measure: gradient energy
//!
//! For a frame `O` and a rectangle `R` (the frame without a border of `margin`
//! pixels on every side), the score is the integer
//!
//! ```text
//!     G = Σ_{(x,y) ∈ R, (x+1,y) ∈ R} Σ_ch (O[y][x+1] − O[y][x])²
//!       + Σ_{(x,y) ∈ R, (x,y+1) ∈ R} Σ_ch (O[y+1][x] − O[y][x])²
//! ```
//!
//! and the sharpness is `G / N`, `N` the number of differences added (so frames of
//! different size compare). Nothing is tuned: no threshold, no window, no
//! normalisation by the image's own contrast. `G` and `N` are exact integers
//! ([`Sharpness`]), so a hardware focal stack can reproduce the score bit for bit.
//!
//! The border is [`sweep_margin`]: inside it no view of any swept shift is
//! clamped at the frame edge (SPEC §2/§9), so edge replication cannot fake
//! structure. The in-focus/far **contrast** is the sharpness at the true shift
//! over the largest sharpness of the shifts at least `far` away (SPEC §7 asks for
//! the peak "above every shift ≥ 3 away").

use crate::error::{Error, Result};
use crate::reference::{refocus_interp, Anchor, Frame, Interp, Model};

/// Gradient energy `G` of a region and the number `N` of differences in it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sharpness {
    pub sum: u64,
    pub count: u64,
}

impl Sharpness {
    /// `G / N` (0 for an empty region).
    pub fn value(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum as f64 / self.count as f64
        }
    }
}

/// Gradient energy of `f` inside the border of `margin` pixels (module docs).
pub fn gradient_energy(f: &Frame, margin: usize) -> Sharpness {
    let (w, h, c) = (f.width, f.height, f.channels);
    let mut s = Sharpness::default();
    if 2 * margin >= w || 2 * margin >= h {
        return s;
    }
    let (x1, y1) = (w - margin, h - margin);
    let sq = |a: u8, b: u8| {
        let d = a as i64 - b as i64;
        (d * d) as u64
    };
    for y in margin..y1 {
        let row = &f.data[y * w * c..(y + 1) * w * c];
        for x in margin..x1 {
            for ch in 0..c {
                let v = row[x * c + ch];
                if x + 1 < x1 {
                    s.sum += sq(row[(x + 1) * c + ch], v);
                    s.count += 1;
                }
                if y + 1 < y1 {
                    s.sum += sq(f.data[((y + 1) * w + x) * c + ch], v);
                    s.count += 1;
                }
            }
        }
    }
    s
}

/// Border inside which no output of any of `shifts` reads a clamped lens, for
/// nearest and linear alike: `(m − 1)·max|a'| + m`. (Nearest needs
/// `k ≥ (m−1)|a'|`; linear's lower lens needs `k ≥ (m−1)|a'| + (m−1)/2`; the right
/// edge is symmetric.)
pub fn sweep_margin(m: usize, shifts: &[i64]) -> usize {
    let a = shifts.iter().map(|a| a.unsigned_abs()).max().unwrap_or(0) as usize;
    (m - 1) * a + m
}

/// Sharpness of the refocused frame at each shift.
#[derive(Clone, Debug, PartialEq)]
pub struct FocusSweep {
    pub shifts: Vec<i64>,
    pub sharpness: Vec<f64>,
}

impl FocusSweep {
    /// The shift of the sharpest frame (the first one on a tie).
    pub fn peak(&self) -> i64 {
        let mut best = 0;
        for (i, &v) in self.sharpness.iter().enumerate() {
            if v > self.sharpness[best] {
                best = i;
            }
        }
        self.shifts[best]
    }

    /// Sharpness at `at` over the largest sharpness of the shifts at least `far`
    /// away; `None` if `at` was not swept or no shift is that far.
    pub fn contrast(&self, at: i64, far: i64) -> Option<f64> {
        let i = self.shifts.iter().position(|&a| a == at)?;
        let rest = self
            .shifts
            .iter()
            .zip(&self.sharpness)
            .filter(|(&a, _)| (a - at).abs() >= far)
            .map(|(_, &v)| v)
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))?;
        Some(if rest > 0.0 {
            self.sharpness[i] / rest
        } else {
            f64::INFINITY
        })
    }
}

/// Refocuses `raw` at every shift with `model` and `interp` and scores each frame
/// inside [`sweep_margin`]. Refuses a frame too small to keep any pixel.
pub fn focus_sweep(
    raw: &Frame,
    m: usize,
    shifts: &[i64],
    model: Model,
    interp: Interp,
    anchor: Anchor,
) -> Result<FocusSweep> {
    let margin = sweep_margin(m, shifts);
    if shifts.is_empty() || 2 * margin + 2 > raw.width.min(raw.height) {
        return Err(Error::usage(format!(
            "focus sweep over {} shifts (max |a'| {}) needs a border of {margin} pixels: the {} x {} frame is too small",
            shifts.len(),
            shifts.iter().map(|a| a.abs()).max().unwrap_or(0),
            raw.width,
            raw.height
        )));
    }
    let sharpness = shifts
        .iter()
        .map(|&a| {
            Ok(gradient_energy(&refocus_interp(raw, m, a, model, interp, anchor)?, margin).value())
        })
        .collect::<Result<_>>()?;
    Ok(FocusSweep {
        shifts: shifts.to_vec(),
        sharpness,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_energy_by_hand() {
        // 3 x 2 mono: row 0 = 0 2 5, row 1 = 1 1 1.
        // Horizontal: (2)² + (3)² + 0 + 0 = 13; vertical: 1 + 1 + 16 = 18.
        let f = Frame {
            width: 3,
            height: 2,
            channels: 1,
            data: vec![0, 2, 5, 1, 1, 1],
        };
        assert_eq!(gradient_energy(&f, 0), Sharpness { sum: 31, count: 7 });
        assert_eq!(gradient_energy(&f, 1), Sharpness::default());
    }

    #[test]
    fn peak_and_contrast() {
        let s = FocusSweep {
            shifts: vec![-2, -1, 0, 1, 2, 3],
            sharpness: vec![1.0, 2.0, 8.0, 2.0, 4.0, 4.0],
        };
        assert_eq!(s.peak(), 0);
        assert_eq!(s.contrast(0, 2), Some(2.0));
        assert_eq!(s.contrast(0, 3), Some(2.0));
        assert_eq!(s.contrast(0, 4), None);
        assert_eq!(s.contrast(7, 1), None);
    }
}
