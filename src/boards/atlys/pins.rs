//! Digilent Atlys pins used by the top level, checked against the public Atlys
//! constraints (Digilent's master UCF, as in litex-boards
//! `platforms/digilent_atlys.py`): oscillator, reset button, slide switches
//! SW0–SW3, LEDs LD0–LD5, HDMI out J2 (SPEC §6).

use crate::boards::Pin;

const fn pin(port: &'static str, bit: usize, loc: &'static str, iostandard: &'static str) -> Pin {
    Pin {
        port,
        bit,
        loc,
        iostandard,
        attrs: "",
    }
}

/// 100 MHz oscillator.
pub const CLOCK_PORT: &str = "clk100";
pub const CLOCK_MHZ: f64 = 100.0;

pub const PINS: &[Pin] = &[
    pin("clk100", 0, "L15", "LVCMOS33"),
    // BTNRST (active low)
    pin("reset_n", 0, "T15", "LVCMOS33"),
    // SW0..SW3
    pin("sw", 0, "A10", "LVCMOS33"),
    pin("sw", 1, "D14", "LVCMOS33"),
    pin("sw", 2, "C14", "LVCMOS33"),
    pin("sw", 3, "P15", "LVCMOS33"),
    // LD0..LD5
    pin("led_locked", 0, "U18", "LVCMOS33"),
    pin("led_sync_error", 0, "M14", "LVCMOS33"),
    pin("led_shift", 0, "N14", "LVCMOS33"),
    pin("led_shift", 1, "L14", "LVCMOS33"),
    pin("led_shift", 2, "M13", "LVCMOS33"),
    pin("led_shift", 3, "D4", "LVCMOS33"),
    // HDMI out J2
    pin("hdmi_clk_p", 0, "B6", "TMDS_33"),
    pin("hdmi_clk_n", 0, "A6", "TMDS_33"),
    pin("hdmi_d0_p", 0, "D8", "TMDS_33"),
    pin("hdmi_d0_n", 0, "C8", "TMDS_33"),
    pin("hdmi_d1_p", 0, "C7", "TMDS_33"),
    pin("hdmi_d1_n", 0, "A7", "TMDS_33"),
    pin("hdmi_d2_p", 0, "B8", "TMDS_33"),
    pin("hdmi_d2_n", 0, "A8", "TMDS_33"),
];

/// Inputs asynchronous to every clock (they go through synchronisers).
pub const ASYNC_INPUTS: &[&str] = &["reset_n", "sw"];

/// UCF lines the pins cannot express: the HDMI banks' VCCAUX.
pub const CONFIG_LINES: &[&str] = &["CONFIG VCCAUX = \"3.3\";"];

/// The HDMI-input top's extra pins (SPEC §10): J3 (bank 1) TMDS_33 inputs, its
/// DDC (SCL in, SDA open drain; the board pulls both up) and LD6 for input lock.
/// LD6's pin is P16 in Digilent's master UCF (verify on the board's revision).
pub const HDMI_IN_PINS: &[Pin] = &[
    pin("led_input", 0, "P16", "LVCMOS33"),
    pin("hdmi_in_clk_p", 0, "H17", "TMDS_33"),
    pin("hdmi_in_clk_n", 0, "H18", "TMDS_33"),
    pin("hdmi_in_d0_p", 0, "K17", "TMDS_33"),
    pin("hdmi_in_d0_n", 0, "K18", "TMDS_33"),
    pin("hdmi_in_d1_p", 0, "L17", "TMDS_33"),
    pin("hdmi_in_d1_n", 0, "L18", "TMDS_33"),
    pin("hdmi_in_d2_p", 0, "J16", "TMDS_33"),
    pin("hdmi_in_d2_n", 0, "J18", "TMDS_33"),
    pin("hdmi_in_scl", 0, "M16", "LVCMOS33"),
    pin("hdmi_in_sda", 0, "M18", "LVCMOS33"),
];

/// Every pin of the HDMI-input top: the board's and [`HDMI_IN_PINS`].
pub fn hdmi_in_pins(board: &crate::boards::Board) -> Vec<Pin> {
    board.pins.iter().chain(HDMI_IN_PINS).copied().collect()
}

/// The HDMI-input top's asynchronous inputs (the DDC is sampled by the I²C
/// slave's synchronisers).
pub const HDMI_IN_ASYNC_INPUTS: &[&str] = &["reset_n", "sw", "hdmi_in_scl", "hdmi_in_sda"];
