//! Ground truth: what refocusing at a layer's own integer shift must give.
//!
//! # Derivation
//!
//! At shift `a' = a`, output column `k` reads, for view `i`, sensor column
//! `u = m − 1 − i` of lens `s = ⌊(k + i·a)/m⌋` (SPEC §2, no clamping). Through the
//! layer (forward model, [`render`](mod@super::render)) that pixel sees the texture at
//!
//! ```text
//!     X_i = m·s − i·a = (k + i·a) − ((k + i·a) mod m) − i·a = k − ((k + i·a) mod m).
//! ```
//!
//! Let `d = gcd(|a|, m)` (`d = m` for `a = 0`). As `i` runs over `0..m`, `i·a mod m`
//! runs over the multiples of `d` below `m`, each `d` times, so `(k + i·a) mod m`
//! runs over the residues `r ≡ k (mod d)` in `0..m`, each `d` times, and
//!
//! ```text
//!     {X_i} = { d·⌊k/d⌋ − j·d : j = 0 .. m/d − 1 },  each with weight d/m.
//! ```
//!
//! - `a` coprime to `m` (`d = 1`): a box of width `m`, `X ∈ k−m+1 ..= k`.
//! - `a` a multiple of `m` (`d = m`): sample and hold, `X = m·⌊k/m⌋` for the
//!   whole lens.
//! - otherwise: hold over `d` pixels, then a box of `m/d` taps spaced `d`.
//!
//! Rows are the same with `r`, `g`, `t`; the two are independent, so the truth is
//! the mean of the texture over the `(m/d)²` grid points `(X_j, Y_j')`.
//!
//! # Anchor
//!
//! The above is `first` (eq. 13). With `centre` (SPEC §2) output `k` reads what
//! `first` reads at `k − e`, `e = ⌊(m − 1)·a/2⌋` (before the clamp), so the truth
//! is the same filtering of the texture evaluated at `k − e` (and `r − e`): the
//! layer shows `e` pixels further right and down than under `first` — which puts
//! it where the central view sees it. The scene's `[simulate] anchor` chooses.
//!
//! # Where it holds
//!
//! The truth is computed from the texture alone (the layer without occluders,
//! without effects). `mask` marks the outputs where the refocused scene must equal
//! it: no view is clamped at the frame edge and every one of the `m²` sensor
//! pixels gathered shows this layer. There, `float` refocusing equals the truth up
//! to floating-point rounding, and `exact` is within 1/2 of it.

use super::render::quantise;
use super::Scene;
use crate::reference::shift::{floor_div, src_index};
use crate::reference::Frame;

/// The ground truth of one layer at its shift.
#[derive(Clone, Debug)]
pub struct Truth {
    pub layer: usize,
    pub shift: i64,
    /// Real values, same layout as `Frame::data`.
    pub values: Vec<f64>,
    /// `values` rounded half up to 8 bits.
    pub frame: Frame,
    /// Per output pixel (`y·W + x`): does the refocused scene equal `values` here?
    pub mask: Vec<bool>,
}

impl Truth {
    /// The mask as an image (255 where valid).
    pub fn mask_frame(&self) -> Frame {
        Frame {
            width: self.frame.width,
            height: self.frame.height,
            channels: 1,
            data: self.mask.iter().map(|&b| if b { 255 } else { 0 }).collect(),
        }
    }
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// The texture positions (each of equal weight) gathered by output `k` at the
/// layer's own shift `a`: `d·⌊k/d⌋ − j·d`, `j < m/d`, `d = gcd(|a|, m)`.
pub fn taps(k: usize, m: usize, a: i64) -> Vec<i64> {
    taps_at(k as i64, m, a)
}

/// [`taps`] at any (possibly negative) `first` position `k`.
fn taps_at(k: i64, m: usize, a: i64) -> Vec<i64> {
    let d = gcd(a.unsigned_abs(), m as u64) as i64;
    let base = d * floor_div(k, d);
    (0..m as i64 / d).map(|j| base - j * d).collect()
}

/// Whether no view of `first` position `k` is clamped: `0 ≤ ⌊(k + i·a)/m⌋ < n`
/// for all `i`.
fn unclamped(k: i64, m: usize, a: i64, n: usize) -> bool {
    let lo = floor_div(k, m as i64).min(floor_div(k + (m as i64 - 1) * a, m as i64));
    let hi = floor_div(k, m as i64).max(floor_div(k + (m as i64 - 1) * a, m as i64));
    lo >= 0 && hi < n as i64
}

/// The ground truth of every layer with an integer shift; `owner` is the
/// renderer's map of which layer each sensor pixel shows.
pub fn ground_truth(scene: &Scene, owner: &[Option<u16>]) -> Vec<Truth> {
    let cam = &scene.camera;
    let (w, h, c, m) = (cam.width(), cam.height(), cam.channels, cam.m);
    let (ns, nt) = cam.lenses;
    let anchor = scene.simulate.anchor;
    let mut out = vec![];
    for (li, layer) in scene.layers.iter().enumerate() {
        let Some(a) = layer.integer_shift() else {
            continue;
        };
        // `first` position of output `k` (see "Anchor" above).
        let e = anchor.offset(m, a);
        let at = |k: usize| k as i64 - e;
        let xt: Vec<Vec<i64>> = (0..w).map(|k| taps_at(at(k), m, a)).collect();
        let yt: Vec<Vec<i64>> = (0..h).map(|r| taps_at(at(r), m, a)).collect();
        let mut values = vec![0.0; w * h * c];
        for r in 0..h {
            for k in 0..w {
                let n = (xt[k].len() * yt[r].len()) as f64;
                for ch in 0..c {
                    let mut s = 0.0;
                    for &y in &yt[r] {
                        for &x in &xt[k] {
                            s += layer.texture.at(x, y, ch);
                        }
                    }
                    values[(r * w + k) * c + ch] = s / n;
                }
            }
        }
        let xs: Vec<Vec<usize>> = (0..w)
            .map(|k| (0..m).map(|i| src_index(k, i, m, a, ns, anchor)).collect())
            .collect();
        let ys: Vec<Vec<usize>> = (0..h)
            .map(|r| (0..m).map(|g| src_index(r, g, m, a, nt, anchor)).collect())
            .collect();
        let xok: Vec<bool> = (0..w).map(|k| unclamped(at(k), m, a, ns)).collect();
        let yok: Vec<bool> = (0..h).map(|r| unclamped(at(r), m, a, nt)).collect();
        let me = Some(li as u16);
        let mut mask = vec![false; w * h];
        for r in 0..h {
            for k in 0..w {
                mask[r * w + k] = xok[k]
                    && yok[r]
                    && ys[r]
                        .iter()
                        .all(|&y| xs[k].iter().all(|&x| owner[y * w + x] == me));
            }
        }
        let frame = Frame {
            width: w,
            height: h,
            channels: c,
            data: values.iter().map(|&v| quantise(v)).collect(),
        };
        out.push(Truth {
            layer: li,
            shift: a,
            values,
            frame,
            mask,
        });
    }
    out
}

/// The ground-truth depth (SPEC §11): for every output pixel (`y·W + x`), the
/// front-most layer whose region contains it (`None`: no layer there).
///
/// Refocused at a layer's own shift, output `(x, y)` gathers that layer's
/// texture at `x − m + 1 ..= x` (and rows alike, see the derivation above), so
/// this is the layer the pixel shows when in focus; within about `m` pixels of
/// an occluding edge a pixel mixes layers and no single depth is right.
pub fn depth_layers(scene: &Scene) -> Vec<Option<u16>> {
    let cam = &scene.camera;
    let (w, h) = (cam.width(), cam.height());
    let mut out = vec![None; w * h];
    for y in 0..h {
        for x in 0..w {
            out[y * w + x] = scene
                .layers
                .iter()
                .rposition(|l| l.region.is_none_or(|r| r.contains(x as f64, y as f64)))
                .map(|i| i as u16);
        }
    }
    out
}

/// The interior of `layer` in a [`depth_layers`] map: pixels whose whole
/// `(2·margin + 1)²` neighbourhood lies inside the frame and shows `layer`.
pub fn interior(depth: &[Option<u16>], w: usize, h: usize, layer: u16, margin: usize) -> Vec<bool> {
    let mut out = vec![false; w * h];
    if 2 * margin >= w || 2 * margin >= h {
        return out;
    }
    for y in margin..h - margin {
        for x in margin..w - margin {
            out[y * w + x] = (y - margin..=y + margin).all(|yy| {
                depth[yy * w + x - margin..=yy * w + x + margin]
                    .iter()
                    .all(|&d| d == Some(layer))
            });
        }
    }
    out
}

/// The depth map as an image: grey = layer index, 255 where no layer is.
pub fn depth_layers_frame(scene: &Scene) -> Frame {
    let cam = &scene.camera;
    Frame {
        width: cam.width(),
        height: cam.height(),
        channels: 1,
        data: depth_layers(scene)
            .iter()
            .map(|d| d.map_or(255, |i| i.min(254) as u8))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form equals the definition `k − ((k + i·a) mod m)`.
    #[test]
    fn taps_match_the_definition() {
        for m in 2..=16usize {
            for a in -3 * m as i64..=3 * m as i64 {
                for k in 0..3 * m {
                    let mut def: Vec<i64> = (0..m as i64)
                        .map(|i| k as i64 - (k as i64 + i * a).rem_euclid(m as i64))
                        .collect();
                    def.sort();
                    let mut t: Vec<i64> = taps(k, m, a)
                        .into_iter()
                        .flat_map(|x| std::iter::repeat_n(x, m / taps(k, m, a).len()))
                        .collect();
                    t.sort();
                    assert_eq!(t, def, "m={m} a={a} k={k}");
                }
            }
        }
    }

    #[test]
    fn coprime_is_a_box_and_multiple_is_a_hold() {
        assert_eq!(taps(10, 6, 1), vec![10, 9, 8, 7, 6, 5]);
        assert_eq!(taps(10, 6, 12), vec![6]);
        assert_eq!(taps(10, 6, 0), vec![6]);
        assert_eq!(taps(10, 6, 4), vec![10, 8, 6]);
    }
}
