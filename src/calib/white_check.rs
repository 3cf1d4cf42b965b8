//! Is the calibration input a white image? A white (flat-field) image lights
//! every micro image as a near-uniform disc, and neighbouring micro images
//! alike (vignetting across the field is smooth); a light-field raw of a scene
//! carries the scene's detail inside the micro images and from one to the
//! next. Two measures over the whole lenses of the fitted grid:
//!
//! - **within**: the median of each micro image's coefficient of variation
//!   (std / mean) of the samples within `DISC · pitch` of its centre;
//! - **between**: the 90th percentile of `|mean / median of its 8 neighbours' means − 1|`
//!   (lenses with all 8 neighbours), blind to a smooth fall-off across the field.
//!
//! `calibrate` warns when either is above its limit. Measured on the public
//! data (tests/calibrate.rs): the white 0.038 and 0.0066, its light-field raw
//! 0.133 and 0.287; each limit is near the geometric mean of the two.

use super::grid::Grid;
use super::Plane;

/// Radius of the central disc, as a fraction of the smaller pitch (inside the
/// bright area of a vignetted micro image).
pub const DISC: f64 = 0.25;
/// Largest `within` of a white.
pub const MAX_WITHIN: f64 = 0.07;
/// Largest `between` of a white.
pub const MAX_BETWEEN: f64 = 0.05;

/// What the check measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Whiteness {
    /// Median over the lenses of the central disc's std / mean.
    pub within: f64,
    /// 90th percentile of a lens mean's relative distance from its neighbours'.
    pub between: f64,
    /// Lenses measured.
    pub lenses: usize,
}

impl Whiteness {
    pub fn is_white(&self) -> bool {
        self.within <= MAX_WITHIN && self.between <= MAX_BETWEEN
    }
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::INFINITY;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[((v.len() - 1) as f64 * q) as usize]
}

/// Mean and std / mean of the samples within `r` of `(cx, cy)`.
fn disc(img: &Plane, cx: f64, cy: f64, r: f64) -> (f64, f64) {
    let ri = r.ceil() as i64;
    let (mut n, mut s, mut s2) = (0usize, 0f64, 0f64);
    for dy in -ri..=ri {
        for dx in -ri..=ri {
            let (x, y) = (cx.round() as i64 + dx, cy.round() as i64 + dy);
            let (ex, ey) = (x as f64 - cx, y as f64 - cy);
            let inside = x >= 0 && y >= 0 && x < img.width as i64 && y < img.height as i64;
            if ex * ex + ey * ey <= r * r && inside {
                let v = img.at(x as usize, y as usize) as f64;
                n += 1;
                s += v;
                s2 += v * v;
            }
        }
    }
    let mean = s / n.max(1) as f64;
    let sd = (s2 / n.max(1) as f64 - mean * mean).max(0.0).sqrt();
    // A dark lens (mean ≤ 0 after the dark frame) is as unlike a white as it gets.
    (mean, if mean > 0.0 { sd / mean } else { f64::INFINITY })
}

/// Both measures for every whole lens of `grid` in `img` (dark subtracted).
pub fn whiteness(img: &Plane, grid: &Grid) -> Whiteness {
    let r = DISC * grid.pitch[0].min(grid.pitch[1]);
    let [nx, ny] = grid.lenses;
    let (mut means, mut cvs) = (Vec::with_capacity(nx * ny), Vec::with_capacity(nx * ny));
    for j in 0..ny {
        for i in 0..nx {
            let [cx, cy] = grid.centre(i as f64, j as f64);
            let (m, cv) = disc(img, cx, cy, r);
            means.push(m);
            cvs.push(cv);
        }
    }
    let mut rel = vec![];
    for j in 1..ny.saturating_sub(1) {
        for i in 1..nx.saturating_sub(1) {
            let mut nb: Vec<f64> = (0..9)
                .filter(|&k| k != 4)
                .map(|k| means[(j + k / 3 - 1) * nx + i + k % 3 - 1])
                .collect();
            let med = quantile(&mut nb, 0.5);
            rel.push(if med > 0.0 {
                (means[j * nx + i] / med - 1.0).abs()
            } else {
                f64::INFINITY
            });
        }
    }
    Whiteness {
        within: quantile(&mut cvs, 0.5),
        between: quantile(&mut rel, 0.9),
        lenses: nx * ny,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid {
            pitch: [10.0, 10.0],
            rotation_deg: 0.0,
            origin: [5.0, 5.0],
            lenses: [4, 4],
        }
    }

    #[test]
    fn uniform_discs_pass_and_detail_fails() {
        // A smooth fall-off across the field is still a white.
        let ramp = Plane::new(40, 40, (0..1600).map(|i| 100.0 + (i / 40) as f32).collect());
        let w = whiteness(&ramp, &grid());
        assert!(w.is_white() && w.lenses == 16, "{w:?}");
        // Detail inside every lens: every other pixel dark.
        let stripes = Plane::new(40, 40, (0..1600).map(|i| (i % 2) as f32 * 200.0).collect());
        assert!(whiteness(&stripes, &grid()).within > MAX_WITHIN);
        // Uniform lenses of very different brightness: a scene, not a white.
        let blocks = Plane::new(
            40,
            40,
            (0..1600)
                .map(|i| [50.0, 200.0][(i % 40 / 10 + i / 400) % 2])
                .collect(),
        );
        let b = whiteness(&blocks, &grid());
        assert!(b.within <= MAX_WITHIN && b.between > MAX_BETWEEN, "{b:?}");
        // All dark: not a white either.
        assert!(!whiteness(&Plane::new(40, 40, vec![0.0; 1600]), &grid()).is_white());
    }
}
