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
//! rendered three-layer scene (issue 12) to pick a depth within one step of the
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
    luma_into(frame, &mut y);
    y
}

fn luma_into(frame: &Frame, y: &mut [u8]) {
    match frame.channels {
        3 => {
            for (o, p) in y.iter_mut().zip(frame.data.chunks_exact(3)) {
                *o = ((77 * p[0] as u32 + 150 * p[1] as u32 + 29 * p[2] as u32) >> 8) as u8;
            }
        }
        c => {
            for (o, p) in y.iter_mut().zip(frame.data.chunks_exact(c)) {
                *o = p[0];
            }
        }
    }
}

/// Reusable buffers for [`Focus::measure`]: one allocation per frame size, none
/// per slice.
#[derive(Clone, Debug, Default)]
pub struct Focus {
    radius: usize,
    y: Vec<u8>,
    g: Vec<u16>,
    /// Horizontal window sums of `g` (row-major).
    hs: Vec<u32>,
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

    /// `F(x, y)` of `frame` into `out` (row-major, `W·H` values).
    pub fn measure(&mut self, frame: &Frame, out: &mut Vec<u32>) {
        let (w, h, r) = (frame.width, frame.height, self.radius);
        let n = w * h;
        self.y.resize(n, 0);
        self.g.resize(n, 0);
        self.hs.resize(n, 0);
        out.resize(n, 0);
        luma_into(frame, &mut self.y);
        let (y, g) = (&self.y, &mut self.g);
        // Gradient: forward differences, 0 past the last column / row.
        for row in 0..h {
            let cur = &y[row * w..(row + 1) * w];
            let next = if row + 1 < h {
                &y[(row + 1) * w..(row + 2) * w]
            } else {
                cur
            };
            let go = &mut g[row * w..(row + 1) * w];
            for x in 0..w - 1 {
                go[x] = cur[x].abs_diff(cur[x + 1]) as u16 + cur[x].abs_diff(next[x]) as u16;
            }
            go[w - 1] = cur[w - 1].abs_diff(next[w - 1]) as u16;
        }
        // Horizontal box (clipped): a running sum entering x + r, leaving x − r − 1.
        for (gr, hr) in g.chunks_exact(w).zip(self.hs.chunks_exact_mut(w)) {
            let mut s: u32 = gr[..(r + 1).min(w)].iter().map(|&v| v as u32).sum();
            for x in 0..w {
                hr[x] = s;
                if x + r + 1 < w {
                    s += gr[x + r + 1] as u32;
                }
                if x >= r {
                    s -= gr[x - r] as u32;
                }
            }
        }
        // Vertical box (clipped) over whole rows.
        let hs = &self.hs;
        let acc = &mut out[..];
        // Row 0's window: rows 0..=r.
        acc[..w].copy_from_slice(&hs[..w]);
        for k in 1..=r.min(h - 1) {
            for (a, &b) in acc[..w].iter_mut().zip(&hs[k * w..(k + 1) * w]) {
                *a += b;
            }
        }
        for row in 1..h {
            let (done, rest) = acc.split_at_mut(row * w);
            let prev = &done[(row - 1) * w..];
            let cur = &mut rest[..w];
            cur.copy_from_slice(prev);
            if row + r < h {
                let add = &hs[(row + r) * w..(row + r + 1) * w];
                for (a, &b) in cur.iter_mut().zip(add) {
                    *a += b;
                }
            }
            if row > r {
                let sub = &hs[(row - r - 1) * w..(row - r) * w];
                for (a, &b) in cur.iter_mut().zip(sub) {
                    *a -= b;
                }
            }
        }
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
