//! The white image (or a raw) with the fitted lens centres over it, as an RGB
//! frame: fitted centres as red crosses, measured centroids as green dots.

use super::grid::Grid;
use super::Plane;
use crate::reference::Frame;

/// Gray levels scaled so `lo..hi` (1st..99.9th percentile) spans 0..255, `scale`×
/// enlarged (nearest), crop `[x0, y0, x1, y1)` of the plane.
pub fn overlay(
    img: &Plane,
    crop: [usize; 4],
    scale: usize,
    grid: &Grid,
    centroids: &[[f64; 2]],
) -> Frame {
    let lo = super::centroids::percentile(img, 0.01);
    let hi = super::centroids::percentile(img, 0.999).max(lo + 1.0);
    let [x0, y0, x1, y1] = crop;
    let (w, h) = ((x1 - x0) * scale, (y1 - y0) * scale);
    let mut f = Frame::from_fn(w, h, 3, |x, y, _| {
        let v = img.at(x0 + x / scale, y0 + y / scale);
        ((v - lo) / (hi - lo) * 255.0).clamp(0.0, 255.0) as u8
    });
    // Sensor point → output pixel (pixel centres at integers).
    let to_out = |p: [f64; 2]| {
        (
            ((p[0] - x0 as f64 + 0.5) * scale as f64 - 0.5).round() as i64,
            ((p[1] - y0 as f64 + 0.5) * scale as f64 - 0.5).round() as i64,
        )
    };
    let put = |f: &mut Frame, x: i64, y: i64, rgb: [u8; 3]| {
        if x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h {
            for (c, v) in rgb.iter().enumerate() {
                f.set(x as usize, y as usize, c, *v);
            }
        }
    };
    let arm = (scale as i64 * 2).max(2);
    for j in 0..grid.lenses[1] {
        for i in 0..grid.lenses[0] {
            let (cx, cy) = to_out(grid.centre(i as f64, j as f64));
            for d in -arm..=arm {
                put(&mut f, cx + d, cy, [255, 40, 40]);
                put(&mut f, cx, cy + d, [255, 40, 40]);
            }
        }
    }
    let r = (scale as i64 / 2).max(0);
    for &p in centroids {
        let (cx, cy) = to_out(p);
        for dy in -r..=r {
            for dx in -r..=r {
                put(&mut f, cx + dx, cy + dy, [40, 255, 40]);
            }
        }
    }
    f
}
