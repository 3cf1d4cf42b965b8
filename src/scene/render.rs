//! The forward model of SPEC §7.
//!
//! Sensor pixel `(x, y)` is view `u = x mod m` of lens `s = x div m` (and `v`, `t`
//! likewise). Through a layer whose plane is in focus at shift `a`, it sees the
//! layer's texture at the fine-grid position
//!
//! ```text
//!     X = m·s − (m − 1 − u)·a,    Y = m·t − (m − 1 − v)·a
//! ```
//!
//! so that refocusing at `a' = a` (SPEC §2: view `i` of output `k` reads
//! `u = m − 1 − i` of lens `⌊(k + i·a)/m⌋`) gathers one texture point per view.
//! Occlusion: layers are listed back to front; a pixel shows the last layer whose
//! region contains its `(X, Y)` on that layer's own grid (a region is in output
//! pixels, the same grid), and 0 where no layer is. Samples are computed in real
//! numbers (bilinear when `a` is fractional), the listed effects are applied, and
//! the result is rounded half up and clipped to `0..=255`.

use super::effects;
use super::truth::{self, Truth};
use super::Scene;
use crate::reference::Frame;

/// What a render did, so callers (and tests) can see that nothing unlisted ran.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderReport {
    /// The effects applied, in order, e.g. `"vignetting(strength=0.3)"`; empty
    /// when the scene has no `[effects]`.
    pub effects_applied: Vec<String>,
    /// `(layer index, shift)` of every ground-truth image written.
    pub truth: Vec<(usize, i64)>,
    /// Layers with a fractional shift: they have no ground truth.
    pub no_truth: Vec<usize>,
}

/// A rendered scene.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// The raw sensor frame (micro images), with the listed effects.
    pub raw: Frame,
    /// Which layer every sensor pixel shows (`None`: no layer there).
    pub owner: Vec<Option<u16>>,
    /// One ground truth per layer with an integer shift.
    pub truth: Vec<Truth>,
    pub report: RenderReport,
}

/// Fine-grid positions seen by the `m·n` sensor columns (or rows) through a
/// layer with shift `a`: `m·s − (m − 1 − u)·a`.
pub fn fine_positions(m: usize, lenses: usize, a: f64) -> Vec<f64> {
    (0..m * lenses)
        .map(|x| (m * (x / m)) as f64 - (m - 1 - x % m) as f64 * a)
        .collect()
}

/// Renders the raw frame, its ground truth and a report.
pub fn render(scene: &Scene) -> Rendered {
    let cam = &scene.camera;
    let (w, h, c, m) = (cam.width(), cam.height(), cam.channels, cam.m);
    let pos: Vec<(Vec<f64>, Vec<f64>)> = scene
        .layers
        .iter()
        .map(|l| {
            (
                fine_positions(m, cam.lenses.0, l.shift),
                fine_positions(m, cam.lenses.1, l.shift),
            )
        })
        .collect();
    let mut values = vec![0.0f64; w * h * c];
    let mut owner = vec![None; w * h];
    for y in 0..h {
        for x in 0..w {
            let hit = scene.layers.iter().enumerate().rev().find(|(i, l)| {
                let (xs, ys) = &pos[*i];
                l.region.is_none_or(|r| r.contains(xs[x], ys[y]))
            });
            if let Some((i, l)) = hit {
                let (xs, ys) = &pos[i];
                owner[y * w + x] = Some(i as u16);
                for ch in 0..c {
                    values[(y * w + x) * c + ch] = l.texture.sample(xs[x], ys[y], ch);
                }
            }
        }
    }
    let effects_applied = effects::apply(&scene.effects, cam, &mut values);
    let raw = Frame {
        width: w,
        height: h,
        channels: c,
        data: values.iter().map(|&v| quantise(v)).collect(),
    };
    let truth = truth::ground_truth(scene, &owner);
    let report = RenderReport {
        effects_applied,
        truth: truth.iter().map(|t| (t.layer, t.shift)).collect(),
        no_truth: (0..scene.layers.len())
            .filter(|&i| scene.layers[i].integer_shift().is_none())
            .collect(),
    };
    Rendered {
        raw,
        owner,
        truth,
        report,
    }
}

/// Half up, clipped to `0..=255`.
pub fn quantise(v: f64) -> u8 {
    (v + 0.5).floor().clamp(0.0, 255.0) as u8
}
