//! The focus measure of the focal stack (SPEC §11): integer, so that a hardware
//! stack can match it bit for bit.
//!
//! For a slice (a refocused frame) of `W × H` pixels:
//!
//! ```text
//!   Y(x, y)   = (77·R + 150·G + 29·B) >> 8          (RGB; for mono, Y = the sample)
//!   g(x, y)   = |Y(x+1, y) − Y(x, y)| + |Y(x, y+1) − Y(x, y)|
//!               (a difference past the last column or row is 0: edges replicated)
//!   F(x, y)   = Σ g(x', y')  over |x' − x| ≤ r, |y' − y| ≤ r, inside the frame
//! ```
//!
//! `g ≤ 510`, so `F ≤ 510·(2r+1)²` (`r ≤ 15` fits 20 bits). The window is clipped
//! to the frame rather than replicated: every slice sees the same window at the
//! same pixel, so the comparison between slices is unchanged, and a streaming
//! box sum only has to drop the rows and columns that do not exist.
//!
//! Why this measure: summed absolute gradients of luminance are cheap (two
//! subtractions, no multiplier beyond the luma weights) and were measured on a
//! rendered three-layer scene to pick a depth within one step of the
//! truth on 76–100 % of each layer with linear interpolation; the box makes the
//! per-pixel decision stable across the texture's flat patches.

use super::frame::Frame;

/// Window radius used when none is given: a 7 × 7 window.
pub const DEFAULT_RADIUS: usize = 3;
/// Largest radius (keeps `F` within 20 bits, `510·31² < 2^20`).
pub const MAX_RADIUS: usize = 15;

/// Luminance of one pixel (SPEC §11's integer BT.601-style weights).
#[inline]
pub fn luma_px(p: &[u8]) -> u8 {
    match p.len() {
        3 => ((77 * p[0] as u32 + 150 * p[1] as u32 + 29 * p[2] as u32) >> 8) as u8,
        _ => p[0],
    }
}

/// `Y` of every pixel, row-major.
pub fn luma(frame: &Frame) -> Vec<u8> {
    let mut y = vec![0u8; frame.width * frame.height];
    luma_row(&frame.data, frame.channels, &mut y);
    y
}

/// Reusable buffers for the measure: sized once per frame width, none per slice.
///
/// The measure streams by rows, as a hardware pipeline would and so that
/// everything stays in cache: `Y` of two rows, a ring of the last `2r + 1`
/// horizontal window sums of `g`, and their running column sum.
#[derive(Clone, Debug, Default)]
pub struct Focus {
    radius: usize,
    ycur: Vec<u8>,
    ynext: Vec<u8>,
    g: Vec<u16>,
    ring: Vec<u32>,
    col: Vec<u32>,
}

impl Focus {
    pub fn new(radius: usize) -> Self {
        Focus {
            radius,
            ..Default::default()
        }
    }

    pub fn radius(&self) -> usize {
        self.radius
    }

    /// `F(x, y)` of `frame`, one row at a time: `sink(y, F(·, y))` for `y = 0..H`.
    #[inline(always)]
    pub fn measure_rows(&mut self, frame: &Frame, mut sink: impl FnMut(usize, &[u32])) {
        let (w, h, r, c) = (frame.width, frame.height, self.radius, frame.channels);
        let span = 2 * r + 1;
        self.ycur.resize(w, 0);
        self.ynext.resize(w, 0);
        self.g.resize(w, 0);
        self.ring.resize(span * w, 0);
        self.col.clear();
        self.col.resize(w, 0);
        let row = |j: usize| &frame.data[j * w * c..(j + 1) * w * c];
        luma_row(row(0), c, &mut self.ynext);
        for j in 0..h + r {
            let slot = j % span;
            if j >= span {
                // Row j − (2r+1) leaves the window of output row j − r.
                let old = &self.ring[slot * w..(slot + 1) * w];
                for (a, &b) in self.col.iter_mut().zip(old) {
                    *a -= b;
                }
            }
            if j < h {
                std::mem::swap(&mut self.ycur, &mut self.ynext);
                if j + 1 < h {
                    luma_row(row(j + 1), c, &mut self.ynext);
                } else {
                    self.ynext.copy_from_slice(&self.ycur);
                }
                gradient_row(&self.ycur, &self.ynext, &mut self.g);
                let hs = &mut self.ring[slot * w..(slot + 1) * w];
                box_row(&self.g, r, hs);
                for (a, &b) in self.col.iter_mut().zip(hs.iter()) {
                    *a += b;
                }
            }
            if j >= r {
                sink(j - r, &self.col);
            }
        }
    }

    /// `F(x, y)` of `frame` into `out` (row-major, `W·H` values).
    pub fn measure(&mut self, frame: &Frame, out: &mut Vec<u32>) {
        let w = frame.width;
        out.resize(w * frame.height, 0);
        self.measure_rows(frame, |y, f| out[y * w..(y + 1) * w].copy_from_slice(f));
    }
}

#[inline(always)]
fn luma_row(px: &[u8], c: usize, y: &mut [u8]) {
    if c == 3 {
        for (o, p) in y.iter_mut().zip(px.chunks_exact(3)) {
            *o = ((77 * p[0] as u32 + 150 * p[1] as u32 + 29 * p[2] as u32) >> 8) as u8;
        }
    } else {
        for (o, p) in y.iter_mut().zip(px.chunks_exact(c)) {
            *o = p[0];
        }
    }
}

/// `g` of one row from its `Y` and the next row's (the row itself at the bottom).
#[inline(always)]
fn gradient_row(cur: &[u8], next: &[u8], g: &mut [u16]) {
    let w = cur.len();
    let it = g[..w - 1]
        .iter_mut()
        .zip(cur.windows(2))
        .zip(&next[..w - 1]);
    for ((o, p), &n) in it {
        *o = p[0].abs_diff(p[1]) as u16 + p[0].abs_diff(n) as u16;
    }
    g[w - 1] = cur[w - 1].abs_diff(next[w - 1]) as u16;
}

/// Horizontal window sums (clipped): a running sum entering `x + r + 1`,
/// leaving `x − r` after output `x`. Head, middle and tail are separate loops
/// so that the middle one has no edge tests.
#[inline(always)]
fn box_row(g: &[u16], r: usize, out: &mut [u32]) {
    let w = g.len();
    if 2 * r + 1 >= w {
        // Narrow frame: the plain definition.
        for (x, o) in out.iter_mut().enumerate() {
            let (lo, hi) = (x.saturating_sub(r), (x + r).min(w - 1));
            *o = g[lo..=hi].iter().map(|&v| v as u32).sum();
        }
        return;
    }
    let mut s: u32 = g[..=r].iter().map(|&v| v as u32).sum();
    // x in 0..r: nothing leaves yet.
    for x in 0..r {
        out[x] = s;
        s += g[x + r + 1] as u32;
    }
    // x in r..w−r−1: one enters, one leaves.
    let mid = w - r - 1;
    let it = out[r..mid]
        .iter_mut()
        .zip(&g[2 * r + 1..])
        .zip(&g[..mid - r]);
    for ((o, &enter), &leave) in it {
        *o = s;
        s = s + enter as u32 - leave as u32;
    }
    // x in w−r−1..w: nothing enters.
    for x in mid..w {
        out[x] = s;
        s -= g[x - r] as u32;
    }
}

/// `F` of every pixel of `frame` with window radius `r`.
pub fn focus_measure(frame: &Frame, radius: usize) -> Vec<u32> {
    let mut out = vec![];
    Focus::new(radius).measure(frame, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The definition, literally.
    fn brute(frame: &Frame, r: usize) -> Vec<u32> {
        let (w, h) = (frame.width, frame.height);
        let y = |x: usize, yy: usize| {
            let c = frame.channels;
            let i = (yy * w + x) * c;
            luma_px(&frame.data[i..i + c]) as i32
        };
        let g = |x: usize, yy: usize| {
            let x1 = (x + 1).min(w - 1);
            let y1 = (yy + 1).min(h - 1);
            ((y(x1, yy) - y(x, yy)).abs() + (y(x, y1) - y(x, yy)).abs()) as u32
        };
        let mut out = vec![];
        for yy in 0..h {
            for x in 0..w {
                let mut s = 0;
                for dy in -(r as i64)..=r as i64 {
                    for dx in -(r as i64)..=r as i64 {
                        let (xx, yq) = (x as i64 + dx, yy as i64 + dy);
                        if xx >= 0 && yq >= 0 && (xx as usize) < w && (yq as usize) < h {
                            s += g(xx as usize, yq as usize);
                        }
                    }
                }
                out.push(s);
            }
        }
        out
    }

    #[test]
    fn matches_definition() {
        let mut st = 12345u32;
        for (w, h, c, r) in [
            (7, 5, 3, 1),
            (12, 6, 1, 2),
            (3, 9, 3, 4),
            (1, 1, 3, 0),
            (10, 10, 3, 3),
        ] {
            let f = Frame::from_fn(w, h, c, |_, _, _| {
                st ^= st << 13;
                st ^= st >> 17;
                st ^= st << 5;
                (st >> 24) as u8
            });
            assert_eq!(focus_measure(&f, r), brute(&f, r), "{w}x{h}x{c} r={r}");
        }
    }

    #[test]
    fn luma_weights() {
        assert_eq!(luma_px(&[255, 255, 255]), 255);
        assert_eq!(luma_px(&[255, 0, 0]), 76);
        assert_eq!(luma_px(&[0, 255, 0]), 149);
        assert_eq!(luma_px(&[0, 0, 255]), 28);
        assert_eq!(luma_px(&[9]), 9);
    }

    #[test]
    fn constant_frame_scores_zero() {
        let f = Frame::filled(12, 6, 3, 200);
        assert!(focus_measure(&f, 3).iter().all(|&v| v == 0));
    }
}
