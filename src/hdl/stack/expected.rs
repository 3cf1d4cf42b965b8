//! What each view of the stack core shows for a frame, by the software
//! reference: what every run of the core (rust-hdl, Verilator, Icarus) is
//! compared with.

use super::StackHwConfig;
use crate::error::Result;
use crate::reference::stack::{all_in_focus, StackConfig};
use crate::reference::{refocus_interp, Frame};

/// The frame view `view` of the core shows for input `frame` (reference).
pub fn expected_view(cfg: &StackHwConfig, frame: &Frame, view: usize) -> Result<Frame> {
    let k = cfg.shifts.len();
    if (2..2 + k).contains(&view) {
        let a = cfg.shifts[view - 2];
        return refocus_interp(frame, cfg.m, a, cfg.model, cfg.interp, cfg.core().anchor);
    }
    let aif = reference_stack(cfg, frame)?;
    if view == 1 {
        let c = cfg.channels;
        return Ok(Frame::from_fn(frame.width, frame.height, c, |x, y, _| {
            aif.depth.data[y * frame.width + x]
        }));
    }
    Ok(aif.image)
}

/// The reference's all-in-focus image and depth for the core's configuration.
pub fn reference_stack(
    cfg: &StackHwConfig,
    frame: &Frame,
) -> Result<crate::reference::stack::AllInFocus> {
    let sc = StackConfig {
        shifts: cfg.shifts.clone(),
        model: cfg.model,
        interp: cfg.interp,
        radius: cfg.radius,
        anchor: cfg.core().anchor,
    };
    all_in_focus(frame, cfg.m, &sc, 1)
}
