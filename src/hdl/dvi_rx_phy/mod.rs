//! The HDMI (DVI) receiver's serial front end on Spartan-6, after Xilinx XAPP495
//! (`dvi_decoder`, `serdes_1_to_5_diff_data`) and LiteX's Spartan-6 `hdmi_in`
//! (`clocking`, `datacapture`): the TMDS clock through IBUFDS, BUFIO2 and a PLL ×10
//! to the bit clock (BUFPLL) and the 2× and 1× pixel clocks; per lane IBUFDS,
//! IODELAY2 master/slave phase detector with its calibrate/reset sequence and a
//! phase-tracking loop, a 1:5 ISERDES2 cascade and a 5 → 10 gearbox. Its output,
//! 10 bits per lane and pixel clock at an arbitrary bit phase, is the input of
//! `dvi_rx_decoder` (SPEC §10), which finds the word boundaries.

pub mod capture;
pub mod clocking;
pub mod gearbox;
pub mod phy;

/// PLLs of the XC6SLX45 (SPEC §6); every design's PLL_BASE count is checked against it.
pub const DEVICE_PLLS: usize = 4;

/// PLL_BASE instances in exported Verilog.
pub fn pll_count(verilog: &str) -> usize {
    verilog.matches("PLL_BASE #(").count()
}
