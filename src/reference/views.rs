//! Sub-aperture views and epipolar images of an aligned frame (SPEC §1: pixel
//! column `x` is view `u = x mod m` of lens `s = x div m`, rows likewise).
//!
//! - view `(u, v)`: `n_s × n_t`, pixel `(s, t)` = frame `(s·m + u, t·m + v)`;
//! - mosaic: the `m × m` views side by side, view `(u, v)` at `(u·n_s, v·n_t)`;
//! - horizontal EPI through frame row `y` (lens row `t = y div m`, view row
//!   `v = y mod m`): `n_s × m`, pixel `(s, u)` = frame `(s·m + u, y)`;
//! - vertical EPI through frame column `x`: `m × n_t`, pixel `(v, t)` = frame
//!   `(x, t·m + v)`.
//!
//! A plane in focus at shift `a'` (SPEC §7: sensor `(u, s)` sees the texture
//! at `m·s − (m−1−u)·a'`) draws lines of slope `Δs/Δu = −a'/m` lenses per
//! view in a horizontal EPI (`Δt/Δv` in a vertical one).

use super::frame::Frame;
use crate::error::{Error, Result};

/// Which line of the frame an epipolar image goes through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EpiLine {
    /// Frame row `y`: a horizontal EPI (`n_s` wide, `m` tall).
    Row(usize),
    /// Frame column `x`: a vertical EPI (`m` wide, `n_t` tall).
    Col(usize),
}

impl EpiLine {
    /// `row=Y` or `col=X`.
    pub fn parse(s: &str) -> Result<EpiLine> {
        let bad = || {
            Error::usage(format!(
                "--epi '{s}': expected row=Y or col=X (a frame row or column)"
            ))
        };
        let (k, v) = s.split_once('=').ok_or_else(bad)?;
        let n: usize = v.trim().parse().map_err(|_| bad())?;
        match k.trim() {
            "row" => Ok(EpiLine::Row(n)),
            "col" => Ok(EpiLine::Col(n)),
            _ => Err(bad()),
        }
    }
    /// `epi_row_0042` / `epi_col_0042`.
    pub fn name(&self) -> String {
        match self {
            EpiLine::Row(y) => format!("epi_row_{y:04}"),
            EpiLine::Col(x) => format!("epi_col_{x:04}"),
        }
    }
    /// Refuses a line outside a `width × height` frame.
    pub fn check(&self, width: usize, height: usize) -> Result<()> {
        let (what, n, lim) = match *self {
            EpiLine::Row(y) => ("row", y, height),
            EpiLine::Col(x) => ("col", x, width),
        };
        if n >= lim {
            return Err(Error::usage(format!(
                "--epi {what}={n}: outside the frame (0..{lim})"
            )));
        }
        Ok(())
    }
}

fn px(f: &Frame, x: usize, y: usize) -> &[u8] {
    let i = (y * f.width + x) * f.channels;
    &f.data[i..i + f.channels]
}

/// View `(u, v)`: every `m`-th pixel from `(u, v)`.
pub fn view(f: &Frame, m: usize, u: usize, v: usize) -> Frame {
    let (ns, nt) = (f.width / m, f.height / m);
    let mut out = Vec::with_capacity(ns * nt * f.channels);
    for t in 0..nt {
        for s in 0..ns {
            out.extend_from_slice(px(f, s * m + u, t * m + v));
        }
    }
    Frame {
        width: ns,
        height: nt,
        channels: f.channels,
        data: out,
    }
}

/// All `m × m` views in one image: view `(u, v)` at `(u·n_s, v·n_t)`.
pub fn mosaic(f: &Frame, m: usize) -> Frame {
    let (ns, nt) = (f.width / m, f.height / m);
    Frame::from_fn(f.width, f.height, f.channels, |x, y, c| {
        let (u, s, v, t) = (x / ns, x % ns, y / nt, y % nt);
        px(f, s * m + u, t * m + v)[c]
    })
}

/// The epipolar image through `line` (see the module docs).
pub fn epi(f: &Frame, m: usize, line: EpiLine) -> Frame {
    let (ns, nt) = (f.width / m, f.height / m);
    match line {
        EpiLine::Row(y) => Frame::from_fn(ns, m, f.channels, |s, u, c| px(f, s * m + u, y)[c]),
        EpiLine::Col(x) => Frame::from_fn(m, nt, f.channels, |v, t, c| px(f, x, t * m + v)[c]),
    }
}

/// `view_vVV_uUU` (SPEC §1's `u`, `v`).
pub fn view_name(u: usize, v: usize) -> String {
    format!("view_v{v:02}_u{u:02}")
}
