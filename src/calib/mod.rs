//! Real plenoptic raws (SPEC §8): find the lenslet grid in a white image, then
//! resample a raw into the aligned `m × m` frame every other command takes.
//!
//! - [`grid`]: the grid model (pitch, rotation, origin, whole-lens counts).
//! - [`pitch`]: the first pitch estimate, from strip power spectra.
//! - [`centroids`]: sub-pixel micro-image centroids.
//! - [`grid_fit`]: indices for the centroids and the least-squares rectangular grid.
//! - [`calibrate`](mod@calibrate): white image → [`Calibration`], refusing what is not a rectangular grid.
//! - [`calibration`]: the calibration file (TOML, SPEC §8).
//! - [`align`]: raw + calibration → aligned 8-bit frame.
//! - [`plot`]: the white image with the fitted centres over it.

pub mod align;
pub mod calibrate;
pub mod calibration;
pub mod centroids;
pub mod grid;
pub mod grid_fit;
pub mod pitch;
pub mod plot;
pub mod white_check;

pub use align::{align, AlignOptions, Aligned, Resample};
pub use calibrate::{calibrate, Found};
pub use calibration::Calibration;
pub use grid::Grid;

/// A one-channel `f32` image, raster order.
#[derive(Clone, Debug, PartialEq)]
pub struct Plane {
    pub width: usize,
    pub height: usize,
    pub data: Vec<f32>,
}

impl Plane {
    pub fn new(width: usize, height: usize, data: Vec<f32>) -> Self {
        assert_eq!(data.len(), width * height);
        Plane {
            width,
            height,
            data,
        }
    }
    #[inline]
    pub fn at(&self, x: usize, y: usize) -> f32 {
        self.data[y * self.width + x]
    }
    /// The channel mean of a raw.
    pub fn gray(raw: &crate::imageio::RawImage) -> Self {
        Plane::new(raw.width, raw.height, raw.gray_f32())
    }
    /// Channel `c` of a raw.
    pub fn channel(raw: &crate::imageio::RawImage, c: usize) -> Self {
        let n = raw.channels;
        Plane::new(
            raw.width,
            raw.height,
            raw.data
                .iter()
                .skip(c)
                .step_by(n)
                .map(|&v| v as f32)
                .collect(),
        )
    }
    /// Bilinear sample at `(x, y)` (pixel centres at integers), edge pixels
    /// replicated outside.
    #[inline]
    pub fn bilinear(&self, x: f64, y: f64) -> f32 {
        bilinear(self.width, self.height, |x, y| self.at(x, y), x, y)
    }
    /// The nearest pixel to `(x, y)` (halves round up), clamped to the image.
    #[inline]
    pub fn nearest(&self, x: f64, y: f64) -> f32 {
        nearest(self.width, self.height, |x, y| self.at(x, y), x, y)
    }
}

/// Bilinear sample of a `w × h` image read through `at`, at `(x, y)` (pixel
/// centres at integers), edge pixels replicated outside.
#[inline]
pub fn bilinear(w: usize, h: usize, at: impl Fn(usize, usize) -> f32, x: f64, y: f64) -> f32 {
    let (x, y) = (x.clamp(0.0, (w - 1) as f64), y.clamp(0.0, (h - 1) as f64));
    let (x0, y0) = (x.floor() as usize, y.floor() as usize);
    let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
    let (fx, fy) = ((x - x0 as f64) as f32, (y - y0 as f64) as f32);
    let top = at(x0, y0) * (1.0 - fx) + at(x1, y0) * fx;
    let bot = at(x0, y1) * (1.0 - fx) + at(x1, y1) * fx;
    top * (1.0 - fy) + bot * fy
}

/// The nearest pixel to `(x, y)` (halves round up), clamped to the image.
#[inline]
pub fn nearest(w: usize, h: usize, at: impl Fn(usize, usize) -> f32, x: f64, y: f64) -> f32 {
    let xi = (x + 0.5).floor().clamp(0.0, (w - 1) as f64) as usize;
    let yi = (y + 0.5).floor().clamp(0.0, (h - 1) as f64) as usize;
    at(xi, yi)
}
