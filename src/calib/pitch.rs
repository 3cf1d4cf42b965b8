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
    let window: Vec<f64> = (0..len)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * (k as f64 + 0.5) / len as f64).cos())
        .collect();
    let mut profs = Vec::with_capacity(n_strips);
    for s in 0..n_strips {
        let a0 = s * step;
        let mut prof = vec![0.0f64; len];
        for a in a0..a0 + strip {
            if axis == 0 {
                let row = &img.data[a * img.width..(a + 1) * img.width];
                for (p, &v) in prof.iter_mut().zip(row) {
                    *p += v as f64;
                }
            } else {
                for (k, p) in prof.iter_mut().enumerate() {
                    *p += img.at(a, k) as f64;
                }
            }
        }
        detrend(&mut prof);
        for (p, w) in prof.iter_mut().zip(&window) {
            *p *= w;
        }
        profs.push(prof);
    }
    // The 4×-oversampled spectrum, evaluated where it is looked at: every 4th
    // frequency (the Hann window's main lobe is 16 of them wide, so no peak
    // falls between), then around the peaks.
    let mut power = vec![f64::NAN; nf];
    let mut at = |fi: usize| -> f64 {
        if power[fi].is_nan() {
            let f = f0 + fi as f64 * df;
            power[fi] = dft_power_sum(&profs, f);
        }
        power[fi]
    };
    let coarse: Vec<usize> = (0..nf).step_by(4).collect();
    let mut sorted: Vec<f64> = coarse.iter().map(|&fi| at(fi)).collect();
    sorted.sort_by(|a, b| a.total_cmp(b));
    let median = sorted[sorted.len() / 2].max(f64::MIN_POSITIVE);
    let c0 = *coarse.iter().max_by(|&&a, &&b| at(a).total_cmp(&at(b)))?;
    let best = argmax_by(&mut at, c0.saturating_sub(3), (c0 + 4).min(nf))?;
    let pbest = at(best);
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
        if let Some(b) = argmax_by(&mut at, lo, hi) {
            if at(b) >= 0.15 * pbest && b > lo && b + 1 < hi {
                fund = b;
                break;
            }
        }
    }
    if fund > 0 && fund + 1 < nf {
        at(fund - 1);
        at(fund + 1);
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

fn argmax_by(at: &mut impl FnMut(usize) -> f64, lo: usize, hi: usize) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for i in lo..hi {
        let v = at(i);
        // Later wins ties, as `max_by` does.
        if best.is_none_or(|(_, b)| v.total_cmp(&b).is_ge()) {
            best = Some((i, v));
        }
    }
    best.map(|(i, _)| i)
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

/// `Σ_s |Σ_k p_s[k]·e^{−2πi f k}|²` over the strips' profiles: one rotating
/// phasor for all of them (each strip's sum is the one [`dft_power`] forms).
fn dft_power_sum(profs: &[Vec<f64>], f: f64) -> f64 {
    const N: usize = MAX_STRIPS;
    if profs.len() > N {
        return profs.iter().map(|p| dft_power(p, f)).sum();
    }
    let len = profs.first().map_or(0, |p| p.len());
    let w = -2.0 * std::f64::consts::PI * f;
    let (c1, s1) = (w.cos(), w.sin());
    let (mut c, mut s) = (1.0f64, 0.0f64);
    let (mut re, mut im) = ([0.0f64; N], [0.0f64; N]);
    let ns = profs.len();
    for k in 0..len {
        for ((r, i), p) in re.iter_mut().zip(im.iter_mut()).zip(profs) {
            let v = p[k];
            *r += v * c;
            *i += v * s;
        }
        let nc = c * c1 - s * s1;
        s = c * s1 + s * c1;
        c = nc;
        if k % 256 == 255 {
            let a = w * (k + 1) as f64;
            c = a.cos();
            s = a.sin();
        }
    }
    (0..ns).map(|j| re[j] * re[j] + im[j] * im[j]).sum()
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
