//! Software twin of the built-in plenoptic test source (`hdl::video::test_source`): two
//! textured planes seen through the micro lenses with the SPEC §7 forward model
//! `X = m·s − (m−1−u)·a` (likewise `Y` with `v, t`), integer shifts `a`.
//!
//! Back plane (shift `back_shift`): a checkerboard of period `2^(back_log2+1)`
//! fine-grid pixels over the whole frame. Front plane (shift `front_shift`): a finer
//! checkerboard inside the rectangle `front_rect` of its own fine grid, hiding the
//! back plane there. Coordinates are computed modulo 4096 with a bias of
//! [`BIAS`] (a multiple of every period), exactly as the hardware does.

use crate::reference::refocus::{M_MAX, M_MIN};
use crate::reference::Frame;

/// Added to every fine-grid coordinate so that it stays non-negative in 12 bits.
pub const BIAS: i64 = 512;

#[derive(Clone, Debug, PartialEq)]
pub struct TestSourceConfig {
    pub m: usize,
    pub n_s: usize,
    pub n_t: usize,
    pub back_shift: i64,
    pub front_shift: i64,
    /// Checker square side = 2^log2 fine-grid pixels.
    pub back_log2: u32,
    pub front_log2: u32,
    /// [x0, y0, x1, y1] on the front plane's fine grid (unbiased).
    pub front_rect: [i64; 4],
    /// 0xRRGGBB: back dark, back light, front dark, front light.
    pub colours: [u32; 4],
}

impl Default for TestSourceConfig {
    /// The paper's geometry (m = 6, 190 × 120 lenses, 1140 × 720): back plane in focus
    /// at a' = 2, front plane at a' = 4.
    fn default() -> Self {
        TestSourceConfig {
            m: 6,
            n_s: 190,
            n_t: 120,
            back_shift: 2,
            front_shift: 4,
            back_log2: 3,
            front_log2: 2,
            front_rect: [380, 200, 760, 520],
            colours: [0x1e2878, 0xc8b428, 0xb01818, 0xf0f0f0],
        }
    }
}

impl TestSourceConfig {
    /// The two planes for an `m`, `n_s × n_t` window: the default's shifts, checker
    /// sizes and colours, the front rectangle over the same share of the window
    /// (x from 1/3 to 2/3, y from 5/18 to 13/18: the default's for 1140 × 720).
    pub fn for_window(m: usize, n_s: usize, n_t: usize) -> Self {
        let (w, h) = ((m * n_s) as i64, (m * n_t) as i64);
        TestSourceConfig {
            m,
            n_s,
            n_t,
            front_rect: [w / 3, h * 5 / 18, 2 * w / 3, h * 13 / 18],
            ..TestSourceConfig::default()
        }
    }
    pub fn width(&self) -> usize {
        self.m * self.n_s
    }
    pub fn height(&self) -> usize {
        self.m * self.n_t
    }

    pub fn validate(&self) -> crate::Result<()> {
        let bad = |s: String| Err(crate::Error::usage(s));
        if !(M_MIN..=M_MAX).contains(&self.m) {
            return bad(format!(
                "test source: m = {} outside {M_MIN}..={M_MAX}",
                self.m
            ));
        }
        if self.n_s == 0 || self.n_s > 4095 || self.n_t == 0 || self.n_t > 4095 {
            return bad(format!(
                "test source: {} x {} lenses outside 1..=4095",
                self.n_s, self.n_t
            ));
        }
        let amax = self.back_shift.abs().max(self.front_shift.abs());
        let reach = (self.m as i64 - 1) * amax;
        let extent = (self.m * self.n_s.max(self.n_t)) as i64;
        if reach > BIAS || BIAS + extent + reach >= 4096 {
            return bad("test source: shifts too large for 12-bit fine-grid coordinates".into());
        }
        if self.back_log2.max(self.front_log2) >= 8 {
            return bad("test source: checker period too large".into());
        }
        if self
            .front_rect
            .iter()
            .any(|&c| c + BIAS < 0 || c + BIAS >= 4096)
        {
            return bad("test source: front rectangle outside the fine grid".into());
        }
        Ok(())
    }

    /// Biased fine-grid coordinate of sensor pixel `x` (or row `y`) for shift `a`.
    pub fn fine(&self, x: usize, a: i64) -> i64 {
        let (s, u) = ((x / self.m) as i64, (x % self.m) as i64);
        (BIAS + self.m as i64 * s - (self.m as i64 - 1 - u) * a).rem_euclid(4096)
    }

    /// Colour (0xRRGGBB) of sensor pixel (x, y).
    pub fn pixel(&self, x: usize, y: usize) -> u32 {
        let (xb, yb) = (self.fine(x, self.back_shift), self.fine(y, self.back_shift));
        let (xf, yf) = (
            self.fine(x, self.front_shift),
            self.fine(y, self.front_shift),
        );
        let r = self.front_rect;
        let inside = xf >= r[0] + BIAS && xf < r[2] + BIAS && yf >= r[1] + BIAS && yf < r[3] + BIAS;
        if inside {
            let bit = ((xf ^ yf) >> self.front_log2) & 1;
            self.colours[2 + bit as usize]
        } else {
            let bit = ((xb ^ yb) >> self.back_log2) & 1;
            self.colours[bit as usize]
        }
    }

    /// The whole sensor frame (RGB).
    pub fn frame(&self) -> Frame {
        self.frame_channels(3)
    }

    /// The sensor frame as a core with `channels` sees it: RGB, or mono = the
    /// green byte (as `hdl::video::stream::RgbToBus` takes it).
    pub fn frame_channels(&self, channels: usize) -> Frame {
        Frame::from_fn(self.width(), self.height(), channels, |x, y, c| {
            let rgb = self.pixel(x, y);
            if channels == 3 {
                (rgb >> (16 - 8 * c)) as u8
            } else {
                (rgb >> 8) as u8
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn for_window_is_the_default_for_the_paper_geometry() {
        assert_eq!(
            TestSourceConfig::for_window(6, 190, 120),
            TestSourceConfig::default()
        );
        let c = TestSourceConfig::for_window(6, 320, 180);
        c.validate().unwrap();
        assert_eq!(c.front_rect, [640, 300, 1280, 780]);
        let mono = c.frame_channels(1);
        assert_eq!(mono.get(0, 0, 0), (c.pixel(0, 0) >> 8) as u8);
    }
}
