//! SPEC §8 alignment: aligned pixel `(u, v)` of lens `(i, j)` is the raw sampled
//! at `centre(i, j) + R(θ)·(u − (M−1)/2, v − (M−1)/2)`.
//!
//! Order: dark subtracted, then divided by the white gain (the white, dark
//! subtracted, over its own mean in each micro image's central M × M), then
//! scaled to 8 bits: `out = min(255, round(max(v, 0) · 255 / full))`, halves
//! up, with `full` = 255 for 8-bit raws and for 16-bit raws the 99.9th
//! percentile of the aligned values (or `--full-scale`).

use super::calibration::Calibration;
use super::grid::Grid;
use crate::error::{Error, Result};
use crate::imageio::RawImage;
use crate::reference::refocus::{M_MAX, M_MIN};
use crate::reference::Frame;

/// How a raw is sampled between pixel centres.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Resample {
    /// Bilinear between the four nearest raw pixels.
    Bilinear,
    /// The nearest raw pixel (the paper's crop).
    Nearest,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignOptions {
    /// Pixels per side of an aligned micro image (2..=16, ≤ the pitch).
    pub m: usize,
    /// A centred window of lenses (default: all whole lenses).
    pub lenses: Option<(usize, usize)>,
    pub resample: Resample,
    /// Level that maps to 255 (default: see the module documentation).
    pub full_scale: Option<f64>,
}

/// An aligned frame and how it was made.
#[derive(Clone, Debug)]
pub struct Aligned {
    pub frame: Frame,
    /// `(i0, j0, nx, ny)`: the calibration's lenses used.
    pub window: (usize, usize, usize, usize),
    pub full_scale: f64,
    /// Largest M whose central M × M is bright (≥ half the micro image's peak).
    pub usable_m: usize,
    /// Lines for the user: the 8-bit rule, and a warning if M > usable M.
    pub notes: Vec<String>,
}

fn same_size(what: &str, img: &RawImage, size: [usize; 2]) -> Result<()> {
    if img.width != size[0] || img.height != size[1] {
        return Err(Error::input(format!(
            "{what} is {} × {} but the calibration is for a {} × {} sensor",
            img.width, img.height, size[0], size[1]
        )));
    }
    Ok(())
}

/// Checks `m` against SPEC §1 and the calibration's pitch.
pub fn check_m(m: usize, grid: &Grid) -> Result<()> {
    if !(M_MIN..=M_MAX).contains(&m) {
        return Err(Error::usage(format!(
            "--m {m} is out of range {M_MIN}..={M_MAX}"
        )));
    }
    let pmin = grid.pitch[0].min(grid.pitch[1]);
    if m as f64 > pmin.floor() {
        return Err(Error::usage(format!(
            "--m {m} is larger than the micro-image pitch {pmin:.2} px: blocks would take pixels of neighbouring lenses (at most --m {})",
            pmin.floor()
        )));
    }
    Ok(())
}

/// The centred window `(i0, j0, nx, ny)` of `lenses` in the calibration's grid.
pub fn window(grid: &Grid, lenses: Option<(usize, usize)>) -> Result<(usize, usize, usize, usize)> {
    let [gx, gy] = grid.lenses;
    let (nx, ny) = lenses.unwrap_or((gx, gy));
    if nx == 0 || ny == 0 || nx > gx || ny > gy {
        return Err(Error::usage(format!(
            "--lenses {nx},{ny}: the calibration has {gx} × {gy} whole lenses (each 1..= that)"
        )));
    }
    Ok(((gx - nx) / 2, (gy - ny) / 2, nx, ny))
}

/// Sample positions of every aligned pixel, raster order of the aligned frame.
fn positions(grid: &Grid, win: (usize, usize, usize, usize), m: usize) -> Vec<[f64; 2]> {
    let (i0, j0, nx, ny) = win;
    let h = (m as f64 - 1.0) / 2.0;
    let offs: Vec<[f64; 2]> = (0..m * m)
        .map(|k| grid.turn((k % m) as f64 - h, (k / m) as f64 - h))
        .collect();
    let mut out = Vec::with_capacity(nx * ny * m * m);
    for j in 0..ny {
        for v in 0..m {
            for i in 0..nx {
                let c = grid.centre((i0 + i) as f64, (j0 + j) as f64);
                for u in 0..m {
                    let o = offs[v * m + u];
                    out.push([c[0] + o[0], c[1] + o[1]]);
                }
            }
        }
    }
    out
}

/// Channel `c` of `img` (its only channel for a one-channel image) sampled at
/// `pos`, read in place (a full-size raw is not converted).
fn sample(img: &RawImage, c: usize, pos: &[[f64; 2]], r: Resample) -> Vec<f32> {
    let (w, h, n) = (img.width, img.height, img.channels);
    let c = if n == 1 { 0 } else { c };
    let at = |x: usize, y: usize| img.data[(y * w + x) * n + c] as f32;
    match r {
        Resample::Bilinear => pos
            .iter()
            .map(|q| super::bilinear(w, h, at, q[0], q[1]))
            .collect(),
        Resample::Nearest => pos
            .iter()
            .map(|q| super::nearest(w, h, at, q[0], q[1]))
            .collect(),
    }
}

/// The largest M ≤ the pitch whose central M × M of the mean micro image (over
/// up to 400 lenses spread over the window) stays at or above half its peak.
pub fn usable_m(img: &RawImage, grid: &Grid, win: (usize, usize, usize, usize)) -> usize {
    let pmax = (grid.pitch[0].min(grid.pitch[1]).floor() as usize).clamp(2, 16);
    let (i0, j0, nx, ny) = win;
    let step = ((nx * ny) as f64 / 400.0).sqrt().ceil().max(1.0) as usize;
    let lenses: Vec<[f64; 2]> = (0..ny)
        .step_by(step)
        .flat_map(|j| (0..nx).step_by(step).map(move |i| (i, j)))
        .map(|(i, j)| grid.centre((i0 + i) as f64, (j0 + j) as f64))
        .collect();
    let mean_at = |du: f64, dv: f64| {
        let o = grid.turn(du, dv);
        lenses
            .iter()
            .map(|c| {
                (0..img.channels)
                    .map(|ch| {
                        sample(img, ch, &[[c[0] + o[0], c[1] + o[1]]], Resample::Bilinear)[0] as f64
                    })
                    .sum::<f64>()
            })
            .sum::<f64>()
            / lenses.len() as f64
    };
    let peak = mean_at(0.0, 0.0);
    for m in (2..=pmax).rev() {
        let h = (m as f64 - 1.0) / 2.0;
        let ok = (0..m * m).all(|k| mean_at((k % m) as f64 - h, (k / m) as f64 - h) >= 0.5 * peak);
        if ok {
            return m;
        }
    }
    2
}

/// Aligns `raw` with `cal` (SPEC §8).
pub fn align(
    raw: &RawImage,
    cal: &Calibration,
    opts: &AlignOptions,
    white: Option<&RawImage>,
    dark: Option<&RawImage>,
) -> Result<Aligned> {
    let grid = cal.grid();
    same_size("the raw", raw, cal.sensor.size)?;
    for (what, img) in [("the white image", white), ("the dark frame", dark)] {
        if let Some(img) = img {
            same_size(what, img, cal.sensor.size)?;
            if img.channels != 1 && img.channels != raw.channels {
                return Err(Error::input(format!(
                    "{what} has {} channels, the raw {}",
                    img.channels, raw.channels
                )));
            }
        }
    }
    check_m(opts.m, &grid)?;
    if let Some(f) = opts.full_scale {
        if !(f.is_finite() && f > 0.0) {
            return Err(Error::usage(format!(
                "--full-scale {f}: must be a number > 0"
            )));
        }
    }
    let m = opts.m;
    let win = window(&grid, opts.lenses)?;
    let pos = positions(&grid, win, m);
    let (nx, ny) = (win.2, win.3);
    let (w, h, ch) = (nx * m, ny * m, raw.channels);
    let mut values = vec![0.0f32; w * h * ch];
    for c in 0..ch {
        let mut v = sample(raw, c, &pos, opts.resample);
        let d = dark.map(|d| sample(d, c, &pos, opts.resample));
        if let Some(d) = &d {
            v.iter_mut().zip(d).for_each(|(a, b)| *a -= b);
        }
        if let Some(wi) = white {
            let mut g = sample(wi, c, &pos, opts.resample);
            if let Some(d) = &d {
                g.iter_mut().zip(d).for_each(|(a, b)| *a -= b);
            }
            // Gain = white / its mean over the lens's M × M block.
            for lj in 0..ny {
                for li in 0..nx {
                    let idx = |k: usize| (lj * m + k / m) * w + li * m + k % m;
                    let mean = (0..m * m).map(|k| g[idx(k)] as f64).sum::<f64>() / (m * m) as f64;
                    for k in 0..m * m {
                        let gain = g[idx(k)] as f64 / mean;
                        let e = &mut v[idx(k)];
                        *e = if gain > 1e-3 {
                            (*e as f64 / gain) as f32
                        } else {
                            0.0
                        };
                    }
                }
            }
        }
        for (k, x) in v.into_iter().enumerate() {
            values[k * ch + c] = x;
        }
    }
    let full = match opts.full_scale {
        Some(f) => f,
        None if raw.bits <= 8 => 255.0,
        None => {
            let mut s: Vec<f32> = values
                .iter()
                .step_by((values.len() / 200_000).max(1))
                .copied()
                .collect();
            // The k-th smallest, as a full sort would give it, in linear time.
            let q = ((s.len() - 1) as f64 * 0.999).round() as usize;
            (*s.select_nth_unstable_by(q, |a, b| a.total_cmp(b)).1 as f64).max(1.0)
        }
    };
    let k = 255.0 / full;
    let data = values
        .iter()
        .map(|&v| ((v.max(0.0) as f64 * k + 0.5).floor()).min(255.0) as u8)
        .collect();
    let mut notes = vec![format!(
        "{}-bit samples to 8 bits: out = min(255, round(v · 255 / {full:.6})), v = raw{}{}{}",
        raw.bits,
        if dark.is_some() { " − dark" } else { "" },
        if white.is_some() { " / white gain" } else { "" },
        if opts.full_scale.is_some() {
            " (--full-scale)".to_string()
        } else if raw.bits <= 8 {
            " (8-bit raw: identity scale)".to_string()
        } else {
            format!(" ({full:.6} = 99.9th percentile of the aligned values; set with --full-scale)")
        }
    )];
    let usable = usable_m(white.unwrap_or(raw), &grid, win);
    if m > usable {
        notes.push(format!(
            "warning: --m {m} exceeds the micro images' bright area ({} image): the usable M is {usable}",
            if white.is_some() { "white" } else { "raw" }
        ));
    }
    Ok(Aligned {
        frame: Frame {
            width: w,
            height: h,
            channels: ch,
            data,
        },
        window: win,
        full_scale: full,
        usable_m: usable,
        notes,
    })
}
