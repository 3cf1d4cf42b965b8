//! Runs the stack core in rust-hdl's simulator, and what each view of a frame
//! should show by the software reference — the engines' common ground.

use super::top::StackCore;
use super::StackHwConfig;
use crate::error::{Error, Result};
use crate::reference::stack::{all_in_focus, StackConfig};
use crate::reference::{refocus_interp, Frame};
use crate::sim::stimulus::{InCycle, OutPixel};
use rust_hdl::prelude::*;

/// The frame view `view` of the core shows for input `frame` (reference).
pub fn expected_view(cfg: &StackHwConfig, frame: &Frame, view: usize) -> Result<Frame> {
    let k = cfg.shifts.len();
    if (2..2 + k).contains(&view) {
        return refocus_interp(
            frame,
            cfg.m,
            cfg.shifts[view - 2],
            cfg.model,
            cfg.interp,
            cfg.core().anchor,
        );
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
    };
    all_in_focus(frame, cfg.m, &sc, 1)
}

/// One valid output cycle: the pixel and the depth port.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StackOut {
    pub pixel: OutPixel,
    pub depth: u8,
}

/// Feeds `stim` (then `drain` idle cycles) to a rust-hdl stack core.
pub fn run_stack<const DW: usize>(
    core: &mut StackCore<DW>,
    stim: &[InCycle],
    drain: usize,
) -> Result<Vec<StackOut>> {
    let mut out = Vec::new();
    let idle = InCycle::default();
    for (cycle, c) in stim
        .iter()
        .chain(std::iter::repeat_n(&idle, drain))
        .enumerate()
    {
        core.reset.next = c.reset;
        core.in_valid.next = c.valid;
        core.in_sof.next = c.sof;
        core.shift_sel.next = (c.sel as u64).into();
        core.in_data.next = (c.data as u64).into();
        core.clock.next = Clock::from(false);
        settle(core)?;
        core.clock.next = Clock::from(true);
        settle(core)?;
        if core.out_valid.val() {
            out.push(StackOut {
                pixel: OutPixel {
                    cycle,
                    sof: core.out_sof.val(),
                    data: core.out_data.val().to_u64() as u32,
                },
                depth: core.out_depth.val().to_u64() as u8,
            });
        }
    }
    Ok(out)
}

/// [`run_stack`] for a configuration (builds the core for its channel count).
pub fn run_stack_cfg(cfg: &StackHwConfig, stim: &[InCycle], drain: usize) -> Result<Vec<StackOut>> {
    if cfg.channels == 3 {
        let mut core = StackCore::<24>::new(cfg)?;
        core.connect_all();
        run_stack(&mut core, stim, drain)
    } else {
        let mut core = StackCore::<8>::new(cfg)?;
        core.connect_all();
        run_stack(&mut core, stim, drain)
    }
}

fn settle<B: Block>(b: &mut B) -> Result<()> {
    if simulate(b, 200) {
        Ok(())
    } else {
        Err(Error::Tool(
            "rust-hdl simulation did not settle (combinational loop?)".into(),
        ))
    }
}
