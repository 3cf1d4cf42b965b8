//! The stack core's resource budget: its block RAM by part, the LUT6 and
//! DSP48A1 estimates (from Yosys runs, README "The focal stack in hardware")
//! that [`super::plan`] refuses with before any work.

use super::StackHwConfig;
use crate::reference::{Interp, Model};

/// The block RAM of one stack core, in RAMB16 equivalents, by part.
#[derive(Clone, Debug, PartialEq)]
pub struct StackBram {
    /// Per slice: vertical row banks.
    pub banks: Vec<f64>,
    /// Per slice: focus rows (luma row, gradient ring, column sums) and pixel delay.
    pub focus: f64,
    /// Per slice, linear only: the product ROMs of its `HLin`s (Yosys maps
    /// them to block RAM; 0 for nearest, whose ROMs are in `HShared`'s LUTs).
    pub hrom: f64,
    pub total: f64,
}

/// RAMB8 halves of one `HLin`'s product ROMs (256 words of `np` products),
/// as Yosys maps them (256 × 36 a half); measured 2 at m = 6.
pub fn hlin_rom_halves(m: usize, model: Model) -> usize {
    let e = crate::hdl::core::plan::weight_parity(m);
    let np = m + 1 - e;
    let max = (0..np)
        .flat_map(|r| crate::hdl::core::hlin::weight_table(m, 2 * r + e, model))
        .max()
        .unwrap_or(0);
    let bits = (u32::BITS - max.leading_zeros()) as usize;
    (np * bits).div_ceil(36)
}

/// RAMB8 halves (9 Kb) a `depth × bits` memory takes, the best of the
/// RAMB8BWER shapes (8K×1 … 512×18) or, wider, RAMB16 512×36 as two halves.
pub fn ram_halves(depth: usize, bits: usize) -> usize {
    let shapes = [(8192, 1), (4096, 2), (2048, 4), (1024, 9), (512, 18)];
    let best8 = shapes
        .iter()
        .map(|&(d, w)| depth.div_ceil(d) * bits.div_ceil(w))
        .min()
        .unwrap_or(usize::MAX);
    let best16 = 2 * depth.div_ceil(512) * bits.div_ceil(36);
    best8.min(best16)
}

/// Bits of a column sum of `g` over `2r + 1` rows (`510·(2r+1)`).
pub fn col_bits(radius: usize) -> usize {
    let max = 510 * (2 * radius + 1);
    (usize::BITS - max.leading_zeros()) as usize
}

/// LUT6 the stack is estimated to take, from Yosys runs of the stack core
/// (README, "The focal stack in hardware"): a fixed part plus a part per slice and a
/// part per slice and channel, by model and interpolation; refusals use it
/// before any work.
pub fn lut_estimate(cfg: &StackHwConfig) -> usize {
    let per_chan = match (cfg.interp, cfg.model) {
        (Interp::Nearest, Model::Exact) => STACK_LUT_CHAN_EXACT,
        (Interp::Nearest, _) => STACK_LUT_CHAN_LUT,
        // Linear: 2m sub-taps a stage, so scaled by m (measured at m = 6).
        (Interp::Linear, Model::Exact) => STACK_LUT_CHAN_LIN_EXACT * cfg.m / 6,
        (Interp::Linear, _) => STACK_LUT_CHAN_LIN_LUT * cfg.m / 6,
    };
    STACK_LUT_BASE + cfg.shifts.len() * (STACK_LUT_SLICE + cfg.channels * per_chan)
}
/// Fixed part of [`lut_estimate`] (controls, shared ROMs and delay lines).
pub const STACK_LUT_BASE: usize = 1_500;
/// Per slice: focus measure and selection stage.
pub const STACK_LUT_SLICE: usize = 450;
/// Per slice and channel: hold taps, trees, vertical banks' datapath.
pub const STACK_LUT_CHAN_LUT: usize = 800;
pub const STACK_LUT_CHAN_EXACT: usize = 700;
/// Linear, per slice and channel at m = 6: `HLin` (product ROMs, the delay line of
/// product vectors, 2m sub-taps) and `VLinChan` (its `{ρ, x}` ROMs stay in
/// LUTs). lut: Yosys of the 720p mono stack a' ∈ {−2, 0, 2} (19,100 LUT) less
/// the fixed and per-slice parts; exact: two mono slices at 144 × 96 (6,569
/// LUT) scaled by lut's 720p / 144 × 96 ratio (13,934 LUT there).
pub const STACK_LUT_CHAN_LIN_LUT: usize = 5_400;
pub const STACK_LUT_CHAN_LIN_EXACT: usize = 3_100;

/// DSP48A1 the stack takes: linear `exact` slices multiply in every vertical
/// sub-tap (`2m` 16 × 16) and divide by `4m⁴` with one 24 × 25 multiply (4),
/// per slice and channel (the single linear core: 48 at m = 6, RGB); the
/// nearest stacks' few are not counted (3 in every measured one).
pub fn dsp_estimate(cfg: &StackHwConfig) -> usize {
    match (cfg.interp, cfg.model) {
        (Interp::Linear, Model::Exact) => cfg.shifts.len() * cfg.channels * (2 * cfg.m + 4),
        _ => 0,
    }
}
