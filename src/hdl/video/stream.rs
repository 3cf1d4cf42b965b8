//! Typed pixel streams between the parts of a board's pixel domain: a **source**
//! (the test pattern; next an HDMI receiver) → the core(s) → a **sink** (the DVI
//! transmitter). Each part states its latency ([`Latency`]), and the board derives
//! the source-to-display lead from them instead of timing it by hand.
//!
//! - [`PixelOut`] / [`PixelIn`]: the SPEC §4 stream (`valid`, `sof`, `data`), one
//!   pixel a clock, raster order, R in the top byte;
//! - [`RasterOut`] / [`RasterIn`]: a display raster (`de`, `hsync`, `vsync`, and
//!   the counters `x`, `y`);
//! - [`RgbToBus`] / [`BusToRgb`]: width adapters between the 24-bit RGB of the
//!   sources and sinks and a core's `8·C`-bit bus (mono = the green byte; shown as
//!   gray, R = G = B).

use crate::hdl::video::video_timing::TIMING_BITS;
use rust_hdl::prelude::*;

/// A pixel stream, driving side.
#[derive(LogicInterface, Default)]
#[join = "PixelIn"]
pub struct PixelOut<const DW: usize> {
    pub valid: Signal<Out, Bit>,
    pub sof: Signal<Out, Bit>,
    pub data: Signal<Out, Bits<DW>>,
}

/// A pixel stream, receiving side.
#[derive(LogicInterface, Default)]
#[join = "PixelOut"]
pub struct PixelIn<const DW: usize> {
    pub valid: Signal<In, Bit>,
    pub sof: Signal<In, Bit>,
    pub data: Signal<In, Bits<DW>>,
}

/// A display raster, driving side (pin levels, polarity applied).
#[derive(LogicInterface, Default)]
#[join = "RasterIn"]
pub struct RasterOut {
    pub de: Signal<Out, Bit>,
    pub hsync: Signal<Out, Bit>,
    pub vsync: Signal<Out, Bit>,
    pub x: Signal<Out, Bits<TIMING_BITS>>,
    pub y: Signal<Out, Bits<TIMING_BITS>>,
}

/// A display raster, receiving side.
#[derive(LogicInterface, Default)]
#[join = "RasterOut"]
pub struct RasterIn {
    pub de: Signal<In, Bit>,
    pub hsync: Signal<In, Bit>,
    pub vsync: Signal<In, Bit>,
    pub x: Signal<In, Bits<TIMING_BITS>>,
    pub y: Signal<In, Bits<TIMING_BITS>>,
}

/// A stage of a stream pipeline with a fixed latency.
pub trait Latency {
    /// Cycles from the one in which a pixel is on the stage's input to the one in
    /// which it is on the stage's output (1 for a single register), for inputs
    /// with `line_period` cycles a line. Stages in a chain add up.
    fn latency_cycles(&self, line_period: usize) -> usize;
}

impl<const DW: usize> Latency for crate::hdl::core::RefocusCore<DW> {
    /// `RefocusCore::latency_cycles` counts from the edge sampling `in_*` to the
    /// edge after which `out_*` shows the pixel: one more cycle on input presence.
    fn latency_cycles(&self, line_period: usize) -> usize {
        crate::hdl::core::RefocusCore::<DW>::latency_cycles(self, line_period) + 1
    }
}

impl<const DW: usize> Latency for crate::hdl::stack::top::StackCore<DW> {
    /// As the refocusing core's: `StackTiming::latency_cycles` counts edge to
    /// edge, one more cycle on input presence.
    fn latency_cycles(&self, line_period: usize) -> usize {
        self.plan().timing.latency_cycles(line_period) + 1
    }
}

/// 24-bit RGB to a `DW`-bit bus: RGB unchanged (`DW` = 24), mono the green byte
/// (`DW` = 8). Combinational.
#[derive(LogicBlock, Default)]
pub struct RgbToBus<const DW: usize> {
    pub din: Signal<In, Bits<24>>,
    pub dout: Signal<Out, Bits<DW>>,
}

impl<const DW: usize> Logic for RgbToBus<DW> {
    fn update(&mut self) {
        let v = self.din.val().to_u64();
        self.dout.next = if DW == 24 { v } else { (v >> 8) & 0xff }.to_bits();
    }
    fn connect(&mut self) {
        assert!(DW == 8 || DW == 24, "pixel bus must be 8 or 24 bits");
        self.dout.connect();
    }
    fn hdl(&self) -> Verilog {
        let rhs = if DW == 24 { "din" } else { "din[15:8]" };
        Verilog::Custom(format!("always @(*) dout = {rhs};"))
    }
}

/// A `DW`-bit bus to 24-bit RGB: RGB unchanged, mono as gray (R = G = B).
/// Combinational.
#[derive(LogicBlock, Default)]
pub struct BusToRgb<const DW: usize> {
    pub din: Signal<In, Bits<DW>>,
    pub dout: Signal<Out, Bits<24>>,
}

impl<const DW: usize> Logic for BusToRgb<DW> {
    fn update(&mut self) {
        let v = self.din.val().to_u64();
        self.dout.next = if DW == 24 {
            v
        } else {
            (v << 16) | (v << 8) | v
        }
        .to_bits();
    }
    fn connect(&mut self) {
        assert!(DW == 8 || DW == 24, "pixel bus must be 8 or 24 bits");
        self.dout.connect();
    }
    fn hdl(&self) -> Verilog {
        let rhs = if DW == 24 { "din" } else { "{din, din, din}" };
        Verilog::Custom(format!("always @(*) dout = {rhs};"))
    }
}

/// The bus word of a 0xRRGGBB colour for `channels` (the software twin of
/// [`RgbToBus`]).
pub fn rgb_to_bus(rgb: u32, channels: usize) -> u32 {
    if channels == 3 {
        rgb
    } else {
        (rgb >> 8) & 0xff
    }
}
