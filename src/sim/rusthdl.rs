//! Runs a core in rust-hdl's own simulator, one clock at a time (no threads:
//! `simulate()` settles the combinational logic after each edge).

use super::stimulus::{InCycle, OutPixel};
use crate::error::{Error, Result};
use crate::hdl::core::RefocusCore;
use rust_hdl::prelude::*;

/// Feeds `stim` (then `drain` idle cycles) and returns every valid output pixel.
pub fn run_core<const DW: usize>(
    core: &mut RefocusCore<DW>,
    stim: &[InCycle],
    drain: usize,
) -> Result<Vec<OutPixel>> {
    let mut out = Vec::new();
    let idle = InCycle::default();
    for c in stim.iter().chain(std::iter::repeat_n(&idle, drain)) {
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
                sof: core.out_sof.val(),
                data: core.out_data.val().to_u64() as u32,
            });
        }
    }
    Ok(out)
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
