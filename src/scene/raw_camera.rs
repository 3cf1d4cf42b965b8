//! The raw camera (SPEC §7 extended for §8): what a real plenoptic sensor
//! records before alignment — micro images on a non-integer, rotated, offset
//! grid, round or square, vignetted, 8 or 16 bit, with optional noise — and the
//! white image and exact grid that go with it (the calibration tests' ground
//! truth).
//!
//! Intensity at sensor pixel `(x, y)` (pixel centres at integers): with
//! `(i, j)` the nearest lens and `(du, dv)` the offset from its centre along the
//! grid axes,
//!
//! ```text
//!     I = level · content(i, j, du, dv) · ⟨A(du, dv) · (1 − k·(du² + dv²)/(px·py/4))⟩
//! ```
//!
//! in units of full scale `2^bits − 1`, plus Gaussian noise (`sigma` in raw
//! LSBs), rounded half up and clipped. `A` is the aperture: 1 inside the micro
//! image (a disk or square of `fill · pitch`), 0 outside, a raised-cosine edge
//! `EDGE` px wide between; `⟨⟩` is the mean over the pixel's area (4 × 4
//! samples: a sensor integrates, and point samples of a sharp edge alias). A scene with a `[raw]` section renders its aligned
//! frame first and `content` reads it bilinearly at view `(du + (m−1)/2, dv + (m−1)/2)`
//! of lens `(i, j)` (clamped to the block), 0 outside the scene's lenses.

use crate::calib::{Calibration, Grid};
use crate::imageio::RawImage;
use crate::reference::Frame;
use crate::scene::effects::Gaussian;
use serde::Deserialize;

/// Width in pixels of the aperture's soft edge.
pub const EDGE: f64 = 1.5;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Aperture {
    Round,
    Square,
}

/// A validated raw camera.
#[derive(Clone, Debug, PartialEq)]
pub struct RawCamera {
    /// Pitch, rotation and origin (centre of lens (0, 0)); `lenses` is unused here.
    pub grid: Grid,
    /// Sensor `(width, height)`.
    pub size: (usize, usize),
    pub aperture: Aperture,
    /// Micro-image diameter (or side) over the pitch, `0.2..=1`.
    pub fill: f64,
    /// Vignetting `k`, `0..=1`.
    pub vignetting: f64,
    /// 8 or 16.
    pub bits: u32,
    /// White level as a fraction of full scale, `0..=1`.
    pub level: f64,
    /// `(sigma in raw LSBs, seed)`.
    pub noise: Option<(f64, u64)>,
}

/// `[raw]` of a scene file (keys documented in `docs/notes/calib.md`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpec {
    pub pitch: [f64; 2],
    #[serde(default)]
    pub rotation_deg: f64,
    pub origin: [f64; 2],
    pub size: [usize; 2],
    #[serde(default = "round")]
    pub aperture: Aperture,
    #[serde(default = "one")]
    pub fill: f64,
    #[serde(default)]
    pub vignetting: f64,
    #[serde(default = "sixteen")]
    pub bits: u32,
    #[serde(default = "level")]
    pub level: f64,
    #[serde(default)]
    pub noise: Option<RawNoise>,
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNoise {
    pub sigma: f64,
    pub seed: u64,
}

fn round() -> Aperture {
    Aperture::Round
}
fn one() -> f64 {
    1.0
}
fn sixteen() -> u32 {
    16
}
fn level() -> f64 {
    0.9
}

impl RawSpec {
    /// Checks ranges; the message names the key.
    pub fn validate(&self) -> Result<RawCamera, String> {
        let [px, py] = self.pitch;
        if !(px.is_finite()
            && py.is_finite()
            && (2.0..=1000.0).contains(&px)
            && (2.0..=1000.0).contains(&py))
        {
            return Err(format!(
                "raw.pitch = {:?}: each must be 2..=1000 pixels",
                self.pitch
            ));
        }
        if !(self.rotation_deg.is_finite() && self.rotation_deg.abs() <= 45.0) {
            return Err(format!(
                "raw.rotation_deg = {}: must be -45..=45",
                self.rotation_deg
            ));
        }
        if self.origin.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "raw.origin = {:?}: must be two numbers",
                self.origin
            ));
        }
        if self.size.iter().any(|&s| s == 0 || s > 16384) {
            return Err(format!(
                "raw.size = {:?}: each must be 1..=16384",
                self.size
            ));
        }
        if !(0.2..=1.0).contains(&self.fill) {
            return Err(format!("raw.fill = {}: must be 0.2..=1", self.fill));
        }
        if !(0.0..=1.0).contains(&self.vignetting) {
            return Err(format!(
                "raw.vignetting = {}: must be 0..=1",
                self.vignetting
            ));
        }
        if self.bits != 8 && self.bits != 16 {
            return Err(format!("raw.bits = {}: must be 8 or 16", self.bits));
        }
        if !(0.0..=1.0).contains(&self.level) || self.level == 0.0 {
            return Err(format!("raw.level = {}: must be in (0, 1]", self.level));
        }
        if let Some(n) = self.noise {
            if !(n.sigma.is_finite() && n.sigma >= 0.0) {
                return Err(format!("raw.noise.sigma = {}: must be >= 0", n.sigma));
            }
        }
        Ok(RawCamera {
            grid: Grid {
                pitch: self.pitch,
                rotation_deg: self.rotation_deg,
                origin: self.origin,
                lenses: [0, 0],
            },
            size: (self.size[0], self.size[1]),
            aperture: self.aperture,
            fill: self.fill,
            vignetting: self.vignetting,
            bits: self.bits,
            level: self.level,
            noise: self.noise.map(|n| (n.sigma, n.seed)),
        })
    }
}

/// Raised-cosine step: 1 when `d ≥ EDGE/2` inside the edge, 0 when `d ≤ −EDGE/2`.
fn edge(d: f64) -> f64 {
    let t = d / EDGE + 0.5;
    if t >= 1.0 {
        1.0
    } else if t <= 0.0 {
        0.0
    } else {
        0.5 - 0.5 * (std::f64::consts::PI * t).cos()
    }
}

impl RawCamera {
    /// Aperture times vignetting at a grid-axis offset from a lens centre.
    pub fn gain(&self, du: f64, dv: f64) -> f64 {
        let [px, py] = self.grid.pitch;
        let (rx, ry) = (self.fill * px / 2.0, self.fill * py / 2.0);
        let a = match self.aperture {
            // An ellipse when the pitches differ: distance measured in x units.
            Aperture::Round => edge(rx - du.hypot(dv * rx / ry)),
            Aperture::Square => edge(rx - du.abs()) * edge(ry - dv.abs()),
        };
        a * (1.0 - self.vignetting * (du * du + dv * dv) / (px * py / 4.0))
    }

    /// [`RawCamera::gain`] averaged over the pixel's area (4 × 4 samples on the
    /// sensor axes): a sensor integrates, and point samples of a sharp micro
    /// image edge would alias.
    pub fn pixel_gain(&self, x: f64, y: f64) -> f64 {
        let mut acc = 0.0;
        for k in 0..16 {
            let (sx, sy) = (
                x + ((k % 4) as f64 - 1.5) / 4.0,
                y + ((k / 4) as f64 - 1.5) / 4.0,
            );
            let ij = self.grid.index_of(sx, sy);
            let (du, dv) = (
                (ij[0] - ij[0].round()) * self.grid.pitch[0],
                (ij[1] - ij[1].round()) * self.grid.pitch[1],
            );
            acc += self.gain(du, dv);
        }
        acc / 16.0
    }

    /// Renders `channels` channels; `content(i, j, du, dv, c)` in `0..=1`,
    /// evaluated at the pixel centre's lens and offset, times [`RawCamera::pixel_gain`].
    pub fn render(
        &self,
        channels: usize,
        content: &dyn Fn(i64, i64, f64, f64, usize) -> f64,
    ) -> RawImage {
        let (w, h) = self.size;
        let full = ((1u32 << self.bits) - 1) as f64;
        let mut noise = self.noise.map(|(s, seed)| (s, Gaussian::new(seed)));
        let mut data = Vec::with_capacity(w * h * channels);
        for y in 0..h {
            for x in 0..w {
                let ij = self.grid.index_of(x as f64, y as f64);
                let (i, j) = (ij[0].round(), ij[1].round());
                let (du, dv) = (
                    (ij[0] - i) * self.grid.pitch[0],
                    (ij[1] - j) * self.grid.pitch[1],
                );
                let g = self.pixel_gain(x as f64, y as f64) * self.level * full;
                for c in 0..channels {
                    let mut v = g * content(i as i64, j as i64, du, dv, c);
                    if let Some((s, n)) = noise.as_mut() {
                        v += *s * n.sample();
                    }
                    data.push((v + 0.5).floor().clamp(0.0, full) as u16);
                }
            }
        }
        RawImage {
            width: w,
            height: h,
            channels,
            bits: self.bits,
            data,
        }
    }

    /// The white image: content 1 everywhere (noise as configured).
    pub fn white(&self) -> RawImage {
        self.render(1, &|_, _, _, _, _| 1.0)
    }

    /// The raw of an aligned frame (`m × m` micro images; its lens `(0, 0)` at
    /// the grid origin).
    pub fn raw_of(&self, aligned: &Frame, m: usize) -> RawImage {
        let (ns, nt) = ((aligned.width / m) as i64, (aligned.height / m) as i64);
        let hm = (m as f64 - 1.0) / 2.0;
        let f = |i: i64, j: i64, du: f64, dv: f64, c: usize| {
            if i < 0 || j < 0 || i >= ns || j >= nt {
                return 0.0;
            }
            let (u, v) = (
                (du + hm).clamp(0.0, hm * 2.0),
                (dv + hm).clamp(0.0, hm * 2.0),
            );
            let (u0, v0) = (u.floor() as usize, v.floor() as usize);
            let (u1, v1) = ((u0 + 1).min(m - 1), (v0 + 1).min(m - 1));
            let (fu, fv) = (u - u0 as f64, v - v0 as f64);
            let px = |uu: usize, vv: usize| {
                aligned.get(i as usize * m + uu, j as usize * m + vv, c) as f64 / 255.0
            };
            let top = px(u0, v0) * (1.0 - fu) + px(u1, v0) * fu;
            let bot = px(u0, v1) * (1.0 - fu) + px(u1, v1) * fu;
            top * (1.0 - fv) + bot * fv
        };
        self.render(aligned.channels, &f)
    }

    /// The exact grid as a calibration file: lens (0, 0) the first whole micro
    /// image, the whole-lens counts (residual 0). `None` if no lens is whole.
    pub fn calibration(&self) -> Option<Calibration> {
        let (w, h) = self.size;
        // Start from the lens nearest the sensor centre.
        let ij = self.grid.index_of(w as f64 / 2.0, h as f64 / 2.0);
        let (ci, cj) = (ij[0].round() as i64, ij[1].round() as i64);
        let g = self.grid.reindexed(ci, cj, [0, 0]);
        let (i0, j0, nx, ny) = g.whole_window(w, h)?;
        let exact = g.reindexed(i0, j0, [nx, ny]);
        let mut c = Calibration::new(&exact, 0.0, self.size, self.bits);
        // Full precision: this is the ground truth.
        c.grid.pitch = exact.pitch;
        c.grid.rotation_deg = exact.rotation_deg;
        c.grid.origin = exact.origin;
        Some(c)
    }
}

/// The files `render --raw RAW.png` writes: the raw, `<stem>_white.png` and
/// `<stem>_grid.toml` (the exact calibration), encoded, nothing written yet.
pub fn output_files(
    scene: &crate::scene::Scene,
    aligned: &Frame,
    raw_png: &std::path::Path,
) -> crate::Result<Vec<(std::path::PathBuf, Vec<u8>)>> {
    use crate::error::Error;
    let rc = scene.raw.as_ref().ok_or_else(|| {
        Error::usage(format!(
            "--raw: the scene {} has no [raw] section",
            scene.name
        ))
    })?;
    crate::output::check_png_path(raw_png)?;
    let cal = rc.calibration().ok_or_else(|| {
        Error::input(format!(
            "{}: [raw] has no whole micro image inside its {} × {} sensor",
            scene.name, rc.size.0, rc.size.1
        ))
    })?;
    let stem = raw_png
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let beside = |suffix: &str| raw_png.with_file_name(format!("{stem}{suffix}"));
    let raw = rc.raw_of(aligned, scene.camera.m);
    let cmd = format!(
        "refocus-hdl render {} --raw {} (exact grid)",
        scene.name,
        raw_png.display()
    );
    Ok(vec![
        (raw_png.to_path_buf(), crate::imageio::encode_raw_png(&raw)?),
        (
            beside("_white.png"),
            crate::imageio::encode_raw_png(&rc.white())?,
        ),
        (beside("_grid.toml"), cal.to_toml(&cmd).into_bytes()),
    ])
}
