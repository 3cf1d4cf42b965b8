//! The focal stack of a scene scored against its ground-truth depth
//! (`[simulate] all_in_focus = true`, SPEC §11).
//!
//! The stack runs over the scene's `shifts` (in that order: the depth index).
//! For every layer whose shift is in the list, its interior (its front-most
//! pixels with a margin of `m + r` to any other layer and to the frame edge,
//! [`truth::interior`]) is scored: how much of it gets the layer's index
//! exactly and within one step.

use crate::error::Result;
use crate::reference::stack::{all_in_focus, StackConfig};
use crate::reference::{Frame, Interp, Model};
use crate::scene::{truth, Scene};

/// One layer's depth score.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthScore {
    pub layer: usize,
    pub shift: i64,
    /// Interior pixels scored.
    pub interior: usize,
    /// Of those, how many got the layer's own index, and how many one within ±1.
    pub exact: usize,
    pub within_one: usize,
}

impl DepthScore {
    pub fn fraction_within_one(&self) -> f64 {
        self.within_one as f64 / self.interior.max(1) as f64
    }
}

/// Runs the stack on the rendered `raw` frame and scores every layer.
pub fn score(
    sc: &Scene,
    raw: &Frame,
    model: Model,
    interp: Interp,
) -> Result<(Vec<DepthScore>, Frame)> {
    let cfg = StackConfig {
        shifts: sc.simulate.shifts.clone(),
        model,
        interp,
        radius: sc.simulate.focus_radius,
        anchor: sc.simulate.anchor,
    };
    let a = all_in_focus(raw, sc.camera.m, &cfg, 1)?;
    let depth = truth::depth_layers(sc);
    let (w, h) = (raw.width, raw.height);
    let mut out = vec![];
    for (li, l) in sc.layers.iter().enumerate() {
        let Some(j) = l
            .integer_shift()
            .and_then(|s| cfg.shifts.iter().position(|&a| a == s))
        else {
            continue;
        };
        let int = truth::interior(&depth, w, h, li as u16, sc.camera.m + cfg.radius);
        let mut s = DepthScore {
            layer: li,
            shift: cfg.shifts[j],
            interior: 0,
            exact: 0,
            within_one: 0,
        };
        for (&inside, &d) in int.iter().zip(&a.depth.data) {
            if inside {
                s.interior += 1;
                s.exact += (d as usize == j) as usize;
                s.within_one += ((d as i64 - j as i64).abs() <= 1) as usize;
            }
        }
        out.push(s);
    }
    Ok((out, a.depth))
}
