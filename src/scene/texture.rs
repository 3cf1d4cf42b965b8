//! Textures on the fine grid: one sample per output pixel, defined for every
//! integer position (the forward model reaches outside the frame), bilinear in
//! between.

use crate::reference::Frame;

/// Which way stripes run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Vertical stripes: the value changes along `x`.
    Vertical,
    /// Horizontal stripes: the value changes along `y`.
    Horizontal,
    /// Diagonal stripes: the value changes along `x + y`.
    Diagonal,
}

/// A texture, ready to sample. Values are in 8-bit levels, per channel.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// Squares of `period` fine pixels, `colors[0]` where `⌊x/p⌋ + ⌊y/p⌋` is even.
    Checker { period: u32, colors: [[f64; 3]; 2] },
    /// Bands of `period` fine pixels, `colors[0]` first.
    Stripes {
        period: u32,
        direction: Direction,
        colors: [[f64; 3]; 2],
    },
    /// Uniform white noise in `0..=255`, one value per `scale × scale` cell and
    /// channel, a pure function of `(seed, cell, channel)`.
    Noise { seed: u64, scale: u32 },
    /// An image, tiled (wrapping) over the whole plane.
    Image { frame: Frame, path: String },
}

/// SplitMix64 finaliser: a good 64-bit mix for hashing cell coordinates.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl Texture {
    /// An image texture converted to `channels` (gray replicated to RGB; RGB to
    /// gray by Rec. 601 luma, rounded).
    pub fn image(frame: Frame, channels: usize, path: &str) -> Texture {
        let frame = if frame.channels == channels {
            frame
        } else if channels == 3 {
            Frame::from_fn(frame.width, frame.height, 3, |x, y, _| frame.get(x, y, 0))
        } else {
            Frame::from_fn(frame.width, frame.height, 1, |x, y, _| {
                let (r, g, b) = (
                    frame.get(x, y, 0) as u32,
                    frame.get(x, y, 1) as u32,
                    frame.get(x, y, 2) as u32,
                );
                ((299 * r + 587 * g + 114 * b + 500) / 1000) as u8
            })
        };
        Texture::Image {
            frame,
            path: path.to_string(),
        }
    }

    /// The sample at integer fine-grid position `(x, y)`, channel `c`.
    pub fn at(&self, x: i64, y: i64, c: usize) -> f64 {
        match self {
            Texture::Checker { period, colors } => {
                let p = *period as i64;
                let k = (x.div_euclid(p) + y.div_euclid(p)).rem_euclid(2) as usize;
                colors[k][c.min(2)]
            }
            Texture::Stripes {
                period,
                direction,
                colors,
            } => {
                let p = *period as i64;
                let t = match direction {
                    Direction::Vertical => x,
                    Direction::Horizontal => y,
                    Direction::Diagonal => x + y,
                };
                colors[t.div_euclid(p).rem_euclid(2) as usize][c.min(2)]
            }
            Texture::Noise { seed, scale } => {
                let s = *scale as i64;
                let (cx, cy) = (x.div_euclid(s), y.div_euclid(s));
                let h = mix(mix(mix(*seed ^ 0x006e_6f69_7365) ^ cx as u64) ^ cy as u64) ^ c as u64;
                (mix(h) >> 56) as f64
            }
            Texture::Image { frame, .. } => {
                let xi = x.rem_euclid(frame.width as i64) as usize;
                let yi = y.rem_euclid(frame.height as i64) as usize;
                frame.get(xi, yi, c.min(frame.channels - 1)) as f64
            }
        }
    }

    /// Bilinear between the four integer samples around `(x, y)`; exactly
    /// [`Texture::at`] when both are integers.
    pub fn sample(&self, x: f64, y: f64, c: usize) -> f64 {
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i64, y0 as i64);
        if fx == 0.0 && fy == 0.0 {
            return self.at(xi, yi, c);
        }
        let top = if fx == 0.0 {
            self.at(xi, yi, c)
        } else {
            (1.0 - fx) * self.at(xi, yi, c) + fx * self.at(xi + 1, yi, c)
        };
        if fy == 0.0 {
            return top;
        }
        let bottom = if fx == 0.0 {
            self.at(xi, yi + 1, c)
        } else {
            (1.0 - fx) * self.at(xi, yi + 1, c) + fx * self.at(xi + 1, yi + 1, c)
        };
        (1.0 - fy) * top + fy * bottom
    }
}
