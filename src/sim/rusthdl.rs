//! Runs a core (the refocusing core, the stack core) in rust-hdl's own
//! simulator, one clock at a time (no threads: `simulate()` settles the
//! combinational logic after each edge).

use super::stimulus::{InCycle, OutPixel};
use crate::error::{Error, Result};
use crate::hdl::core::RefocusCore;
use crate::hdl::stack::top::StackCore;
use crate::hdl::stack::StackHwConfig;
use rust_hdl::prelude::*;

/// Feeds `stim` (then `drain` idle cycles) and returns every valid output pixel.
pub fn run_core<const DW: usize>(
    core: &mut RefocusCore<DW>,
    stim: &[InCycle],
    drain: usize,
) -> Result<Vec<OutPixel>> {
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
            out.push(OutPixel {
                cycle,
                sof: core.out_sof.val(),
                data: core.out_data.val().to_u64() as u32,
            });
        }
    }
    Ok(out)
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
