//! First estimate of the micro-image pitch along the sensor axes, from the power
//! spectrum of strip profiles (the role of PlenoptiCam's scale-space pitch
//! estimate; a spectrum is shift invariant, so strips offset by a small rotation
//! still add up).

use super::Plane;

/// A pitch estimate along one axis and how far its spectral peak stands out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PitchEstimate {
    pub pitch: f64,
    /// Peak power over the median power of the searched band.
    pub prominence: f64,
}

/// Strips of this many rows (or columns): short enough that a rotation of a few
/// degrees moves a lens column by well under a pixel across one.
const STRIP: usize = 24;
/// Strips summed at most (spread over the image).
const MAX_STRIPS: usize = 8;
/// The smallest pitch searched.
pub const PITCH_MIN: f64 = 2.5;

/// Estimates the pitch along x (`axis = 0`, column profiles of horizontal strips)
/// or y (`axis = 1`). `None` if the image is too small for three periods.
pub fn estimate(img: &Plane, axis: usize) -> Option<PitchEstimate> {
    let (len, across) = if axis == 0 {
        (img.width, img.height)
    } else {
        (img.height, img.width)
    };
    let pmax = len as f64 / 4.0;
    if pmax <= PITCH_MIN || across == 0 {
        return None;
    }
    let strip = STRIP.min(across);
    let n_strips = (across / strip).clamp(1, MAX_STRIPS);
    let step = across / n_strips;
    // Frequencies (cycles per pixel) from 1/pmax to 1/PITCH_MIN, 4× oversampled.
    let (f0, f1) = (1.0 / pmax, 1.0 / PITCH_MIN);
    let df = 0.25 / len as f64;
    let nf = ((f1 - f0) / df) as usize + 1;
    let mut power = vec![0.0f64; nf];
    let window: Vec<f64> = (0..len)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * (k as f64 + 0.5) / len as f64).cos())
        .collect();
    for s in 0..n_strips {
        let a0 = s * step;
        let mut prof = vec![0.0f64; len];
        for a in a0..a0 + strip {
            for (k, p) in prof.iter_mut().enumerate() {
                *p += if axis == 0 {
                    img.at(k, a)
                } else {
                    img.at(a, k)
                } as f64;
            }
        }
        detrend(&mut prof);
        for (p, w) in prof.iter_mut().zip(&window) {
            *p *= w;
        }
        for (fi, pw) in power.iter_mut().enumerate() {
            *pw += dft_power(&prof, f0 + fi as f64 * df);
        }
    }
    let mut sorted = power.clone();
    sorted.sort_by(|a, b| a.total_cmp(b));
    let median = sorted[nf / 2].max(f64::MIN_POSITIVE);
    let best = argmax(&power, 0, nf)?;
    // The fundamental, not a harmonic: the lowest local peak near best/k that
    // carries a fair share of the peak power.
    let mut fund = best;
    for k in (2..=4).rev() {
        let fk = (f0 + best as f64 * df) / k as f64;
        if fk < f0 {
            continue;
        }
        let c = ((fk - f0) / df).round() as usize;
        let (lo, hi) = (c.saturating_sub(3), (c + 4).min(nf));
        if let Some(b) = argmax(&power, lo, hi) {
            if power[b] >= 0.15 * power[best] && b > lo && b + 1 < hi {
                fund = b;
                break;
            }
        }
    }
    // Parabolic interpolation of the peak.
    let mut f = f0 + fund as f64 * df;
    if fund > 0 && fund + 1 < nf {
        let (a, b, c) = (power[fund - 1], power[fund], power[fund + 1]);
        let den = a - 2.0 * b + c;
        if den < 0.0 {
            f += df * 0.5 * (a - c) / den;
        }
    }
    Some(PitchEstimate {
        pitch: 1.0 / f,
        prominence: power[fund] / median,
    })
}

fn argmax(v: &[f64], lo: usize, hi: usize) -> Option<usize> {
    (lo..hi).max_by(|&a, &b| v[a].total_cmp(&v[b]))
}

/// Removes the least-squares line (a smooth fall-off is not a grid).
fn detrend(p: &mut [f64]) {
    let n = p.len() as f64;
    let xm = (n - 1.0) / 2.0;
    let ym = p.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, &v) in p.iter().enumerate() {
        let dx = k as f64 - xm;
        sxy += dx * (v - ym);
        sxx += dx * dx;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    for (k, v) in p.iter_mut().enumerate() {
        *v -= ym + slope * (k as f64 - xm);
    }
}

/// `|Σ p[k]·e^{−2πi f k}|²` by a rotating phasor.
fn dft_power(p: &[f64], f: f64) -> f64 {
    let w = -2.0 * std::f64::consts::PI * f;
    let (c1, s1) = (w.cos(), w.sin());
    let (mut c, mut s) = (1.0f64, 0.0f64);
    let (mut re, mut im) = (0.0, 0.0);
    for (k, &v) in p.iter().enumerate() {
        re += v * c;
        im += v * s;
        let nc = c * c1 - s * s1;
        s = c * s1 + s * c1;
        c = nc;
        if k % 256 == 255 {
            // Re-anchor the phasor so rounding does not drift.
            let a = w * (k + 1) as f64;
            c = a.cos();
            s = a.sin();
        }
    }
    re * re + im * im
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_period_of_round_spots_not_a_harmonic() {
        let p = 15.37;
        let (w, h) = (300, 200);
        let data = (0..w * h)
            .map(|k| {
                let (x, y) = ((k % w) as f64, (k / w) as f64);
                let (dx, dy) = ((x - 3.3) / p, (y - 5.1) / p);
                let (fx, fy) = (dx - dx.round(), dy - dy.round());
                let r = (fx * fx + fy * fy).sqrt() * p;
                if r < 6.0 {
                    200.0
                } else {
                    10.0
                }
            })
            .collect();
        let img = Plane::new(w, h, data);
        for axis in 0..2 {
            let e = estimate(&img, axis).unwrap();
            assert!((e.pitch - p).abs() < 0.1, "{e:?}");
            assert!(e.prominence > 50.0, "{e:?}");
        }
    }
}
