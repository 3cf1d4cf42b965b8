//! Sub-pixel micro-image centres in a white image.
//!
//! Coarse: local maxima of the image smoothed at the scale of a micro image
//! (PlenoptiCam uses a Laplacian of Gaussian at that scale; two box blurs are a
//! cheap Gaussian). Fine: the intensity centroid in a pitch-sized box centred on
//! the current estimate, with fractional weights for the pixels the box cuts,
//! iterated. A micro image is point-symmetric about its centre, so the box
//! centred on the true centre has exactly that centroid: it is the fixed point,
//! whatever the neighbours, vignetting or micro-image shape.

use super::Plane;

/// Box blur of radius `r` along both axes (edges replicated), twice.
pub fn smooth(img: &Plane, r: usize) -> Plane {
    let mut p = img.clone();
    for _ in 0..2 {
        p = blur_axis(&p, r, true);
        p = blur_axis(&p, r, false);
    }
    p
}

fn blur_axis(img: &Plane, r: usize, along_x: bool) -> Plane {
    let (w, h) = (img.width, img.height);
    let mut out = vec![0.0f32; w * h];
    let n = (2 * r + 1) as f64;
    let ri = r as i64;
    if along_x {
        for (row, o) in img.data.chunks_exact(w).zip(out.chunks_exact_mut(w)) {
            let get = |k: i64| row[k.clamp(0, w as i64 - 1) as usize] as f64;
            let mut acc: f64 = (-ri..=ri).map(get).sum();
            for (k, o) in o.iter_mut().enumerate() {
                *o = (acc / n) as f32;
                acc += get(k as i64 + ri + 1) - get(k as i64 - ri);
            }
        }
    } else {
        // Whole rows at a time (the same sums, in the same order, per column).
        let row = |k: i64| {
            let y = k.clamp(0, h as i64 - 1) as usize;
            &img.data[y * w..(y + 1) * w]
        };
        let mut acc = vec![0.0f64; w];
        for k in -ri..=ri {
            for (a, &v) in acc.iter_mut().zip(row(k)) {
                *a += v as f64;
            }
        }
        for (k, o) in out.chunks_exact_mut(w).enumerate() {
            let (add, sub) = (row(k as i64 + ri + 1), row(k as i64 - ri));
            for (((o, a), &p), &q) in o.iter_mut().zip(acc.iter_mut()).zip(add).zip(sub) {
                *o = (*a / n) as f32;
                *a += p as f64 - q as f64;
            }
        }
    }
    Plane::new(w, h, out)
}

/// Pixels that are the largest within `±k` on both axes and above `threshold`.
pub fn local_maxima(img: &Plane, k: usize, threshold: f32) -> Vec<(usize, usize)> {
    let (w, h) = (img.width, img.height);
    let at = |x: usize, y: usize| img.data[y * w + x];
    let mut out = vec![];
    for y in 0..h {
        let (ya, yb) = (y.saturating_sub(1), (y + 1).min(h - 1));
        for x in 0..w {
            let v = at(x, y);
            if v <= threshold {
                continue;
            }
            // A maximum within ±k is one within ±1: test that cheaply first.
            let (xa, xb) = (x.saturating_sub(1), (x + 1).min(w - 1));
            if (ya..=yb).any(|yy| (xa..=xb).any(|xx| at(xx, yy) > v)) {
                continue;
            }
            let (xa, xb) = (x.saturating_sub(k), (x + k).min(w - 1));
            let (ya, yb) = (y.saturating_sub(k), (y + k).min(h - 1));
            if (ya..=yb).all(|yy| img.data[yy * w + xa..=yy * w + xb].iter().all(|&u| u <= v)) {
                out.push((x, y));
            }
        }
    }
    // Plateaus give several equal maxima: keep the first of any cluster.
    let mut kept: Vec<(usize, usize)> = vec![];
    for p in out {
        let near = kept
            .iter()
            .rev()
            .take(64)
            .any(|q| p.0.abs_diff(q.0) <= k && p.1.abs_diff(q.1) <= k);
        if !near {
            kept.push(p);
        }
    }
    kept
}

/// Overlap of pixel `[x − ½, x + ½]` with `[lo, hi]`.
#[inline]
fn cover(x: f64, lo: f64, hi: f64) -> f64 {
    ((x + 0.5).min(hi) - (x - 0.5).max(lo)).max(0.0)
}

/// The intensity centroid of `img − background` (negative parts clipped) in a
/// `pitch`-sized box centred at `c`; `None` if the box leaves the image or
/// holds no light.
fn box_centroid(img: &Plane, c: [f64; 2], pitch: [f64; 2], background: f32) -> Option<[f64; 2]> {
    let (hx, hy) = (pitch[0] / 2.0, pitch[1] / 2.0);
    let (x0, x1, y0, y1) = (c[0] - hx, c[0] + hx, c[1] - hy, c[1] + hy);
    if x0 < -0.5 || y0 < -0.5 || x1 > img.width as f64 - 0.5 || y1 > img.height as f64 - 0.5 {
        return None;
    }
    let (xa, xb) = ((x0 + 0.5).floor() as usize, (x1 - 0.5).ceil() as usize);
    let (ya, yb) = ((y0 + 0.5).floor() as usize, (y1 - 0.5).ceil() as usize);
    let (xb, yb) = (xb.min(img.width - 1), yb.min(img.height - 1));
    // The column weights are the same on every row.
    let mut wx = [0.0f64; 64];
    let nx = xb + 1 - xa;
    let wx = if nx <= wx.len() {
        for (k, o) in wx[..nx].iter_mut().enumerate() {
            *o = cover((xa + k) as f64, x0, x1);
        }
        &wx[..nx]
    } else {
        return box_centroid_plain(img, [x0, x1, y0, y1], [xa, xb, ya, yb], background);
    };
    let (mut sw, mut sx, mut sy) = (0.0f64, 0.0f64, 0.0f64);
    for py in ya..=yb {
        let wy = cover(py as f64, y0, y1);
        if wy == 0.0 {
            continue;
        }
        let row = &img.data[py * img.width + xa..=py * img.width + xb];
        let (mut rw, mut rx) = (0.0f64, 0.0f64);
        for (k, (&v, &cw)) in row.iter().zip(wx).enumerate() {
            let wgt = cw * (v - background).max(0.0) as f64;
            rw += wgt;
            rx += wgt * (xa + k) as f64;
        }
        sw += wy * rw;
        sx += wy * rx;
        sy += wy * rw * py as f64;
    }
    (sw > 0.0).then(|| [sx / sw, sy / sw])
}

/// [`box_centroid`] for boxes wider than its column-weight buffer.
fn box_centroid_plain(
    img: &Plane,
    [x0, x1, y0, y1]: [f64; 4],
    [xa, xb, ya, yb]: [usize; 4],
    background: f32,
) -> Option<[f64; 2]> {
    let (mut sw, mut sx, mut sy) = (0.0f64, 0.0f64, 0.0f64);
    for py in ya..=yb {
        let wy = cover(py as f64, y0, y1);
        for px in xa..=xb {
            let v = (img.at(px, py) - background).max(0.0) as f64;
            let wgt = wy * cover(px as f64, x0, x1) * v;
            sw += wgt;
            sx += wgt * px as f64;
            sy += wgt * py as f64;
        }
    }
    (sw > 0.0).then(|| [sx / sw, sy / sw])
}

/// The fixed point of the box centroid near `(x, y)`: a few plain iterations,
/// then Newton steps on `centroid(c) − c` with a finite-difference Jacobian
/// (plain iteration crawls when micro images touch and are nearly flat).
pub fn refine(img: &Plane, x: f64, y: f64, pitch: [f64; 2], background: f32) -> Option<[f64; 2]> {
    let mut c = [x, y];
    for _ in 0..3 {
        c = box_centroid(img, c, pitch, background)?;
    }
    let h = 0.25;
    for _ in 0..8 {
        let f0 = box_centroid(img, c, pitch, background)?;
        let fx = box_centroid(img, [c[0] + h, c[1]], pitch, background)?;
        let fy = box_centroid(img, [c[0], c[1] + h], pitch, background)?;
        let g = [f0[0] - c[0], f0[1] - c[1]];
        // J = dC/dc − I.
        let (a, b) = ((fx[0] - f0[0]) / h - 1.0, (fy[0] - f0[0]) / h);
        let (cc, d) = ((fx[1] - f0[1]) / h, (fy[1] - f0[1]) / h - 1.0);
        let det = a * d - b * cc;
        let step = if det.abs() > 1e-6 {
            [-(d * g[0] - b * g[1]) / det, -(-cc * g[0] + a * g[1]) / det]
        } else {
            g
        };
        let lim = 0.25 * pitch[0].min(pitch[1]);
        let n = step[0].hypot(step[1]);
        let k = if n > lim { lim / n } else { 1.0 };
        c = [c[0] + k * step[0], c[1] + k * step[1]];
        if n < 1e-4 {
            break;
        }
    }
    box_centroid(img, c, pitch, background).map(|_| c)
}

/// A robust low level of the image: its 2nd percentile (of a sample).
pub fn percentile(img: &Plane, q: f64) -> f32 {
    let step = (img.data.len() / 100_000).max(1);
    let mut v: Vec<f32> = img.data.iter().step_by(step).copied().collect();
    // The k-th smallest, as a full sort would give it, in linear time.
    let k = ((v.len() - 1) as f64 * q).round() as usize;
    *v.select_nth_unstable_by(k, |a, b| a.total_cmp(b)).1
}

/// All micro-image centroids of a white image with the given pitch estimate.
pub fn find(img: &Plane, pitch: [f64; 2]) -> Vec<[f64; 2]> {
    let pmin = pitch[0].min(pitch[1]);
    let bg = percentile(img, 0.02);
    let hi = percentile(img, 0.99);
    let s = smooth(img, ((pmin / 6.0).round() as usize).max(1));
    let k = ((0.4 * pmin).floor() as usize).max(1);
    let seeds = local_maxima(&s, k, bg + 0.15 * (hi - bg));
    let mut pts: Vec<[f64; 2]> = seeds
        .into_iter()
        .filter_map(|(x, y)| refine(img, x as f64, y as f64, pitch, bg))
        .collect();
    // Several seeds on one flat-topped micro image converge to one centroid.
    pts.sort_by(|a, b| a[1].total_cmp(&b[1]).then(a[0].total_cmp(&b[0])));
    let r = 0.3 * pmin;
    let mut kept: Vec<[f64; 2]> = Vec::with_capacity(pts.len());
    for p in pts {
        let dup = kept
            .iter()
            .rev()
            .take_while(|q| p[1] - q[1] <= r)
            .any(|q| (p[0] - q[0]).hypot(p[1] - q[1]) <= r);
        if !dup {
            kept.push(p);
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refine_finds_the_centre_of_an_offset_disk_from_a_wrong_start() {
        let (cx, cy) = (20.3, 18.72);
        let data = (0..40 * 40)
            .map(|k| {
                let (x, y) = ((k % 40) as f64, (k / 40) as f64);
                // Anti-aliased disk by 8×8 supersampling.
                let mut a = 0.0;
                for s in 0..64 {
                    let (sx, sy) = (
                        x - 0.4375 + (s % 8) as f64 / 8.0,
                        y - 0.4375 + (s / 8) as f64 / 8.0,
                    );
                    if (sx - cx).powi(2) + (sy - cy).powi(2) < 36.0 {
                        a += 1.0 / 64.0;
                    }
                }
                (10.0 + 200.0 * a) as f32
            })
            .collect();
        let img = Plane::new(40, 40, data);
        let c = refine(&img, 22.0, 17.0, [15.0, 15.0], 10.0).unwrap();
        assert!(
            (c[0] - cx).abs() < 0.02 && (c[1] - cy).abs() < 0.02,
            "{c:?}"
        );
    }
}
