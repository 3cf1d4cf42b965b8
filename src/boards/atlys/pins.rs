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
