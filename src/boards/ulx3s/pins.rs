//! Radiona ULX3S pins used by the top level, each checked against the board's
//! public constraints, emard/ulx3s `doc/constraints/ulx3s_v20.lpf` (v2.x/v3.0.x,
//! "File version 0a4321a"): 25 MHz oscillator, buttons, DIP switches, LEDs and
//! the GPDI (HDMI-shaped) output (SPEC §12). The GPDI lanes are `LVCMOS33D`:
//! only the positive leg is a port (`gpdi_dp`), its complement drives the
//! negative pin (B16, C14, A13, B18 for lanes 0..3) by itself.

use crate::boards::Pin;

const fn pin(
    port: &'static str,
    bit: usize,
    loc: &'static str,
    iostandard: &'static str,
    attrs: &'static str,
) -> Pin {
    Pin {
        port,
        bit,
        loc,
        iostandard,
        attrs,
    }
}

/// 25 MHz oscillator.
pub const CLOCK_PORT: &str = "clk_25mhz";
pub const CLOCK_MHZ: f64 = 25.0;

const IN_DOWN: &str = "PULLMODE=DOWN";
const LED: &str = "PULLMODE=NONE DRIVE=4";
const GPDI: &str = "DRIVE=4";

pub const PINS: &[Pin] = &[
    pin("clk_25mhz", 0, "G2", "LVCMOS33", "PULLMODE=NONE"),
    // btn[0] is BTN_PWRn (active low, pulled up); btn[1..6] FIRE1, FIRE2, UP,
    // DOWN, LEFT, RIGHT (active high, pulled down)
    pin("btn", 0, "D6", "LVCMOS33", "PULLMODE=UP"),
    pin("btn", 1, "R1", "LVCMOS33", IN_DOWN),
    pin("btn", 2, "T1", "LVCMOS33", IN_DOWN),
    pin("btn", 3, "R18", "LVCMOS33", IN_DOWN),
    pin("btn", 4, "V1", "LVCMOS33", IN_DOWN),
    pin("btn", 5, "U1", "LVCMOS33", IN_DOWN),
    pin("btn", 6, "H16", "LVCMOS33", IN_DOWN),
    // DIP switches SW1..SW4
    pin("sw", 0, "E8", "LVCMOS33", IN_DOWN),
    pin("sw", 1, "D8", "LVCMOS33", IN_DOWN),
    pin("sw", 2, "D7", "LVCMOS33", IN_DOWN),
    pin("sw", 3, "E7", "LVCMOS33", IN_DOWN),
    pin("led", 0, "B2", "LVCMOS33", LED),
    pin("led", 1, "C2", "LVCMOS33", LED),
    pin("led", 2, "C1", "LVCMOS33", LED),
    pin("led", 3, "D2", "LVCMOS33", LED),
    pin("led", 4, "D1", "LVCMOS33", LED),
    pin("led", 5, "E2", "LVCMOS33", LED),
    pin("led", 6, "E1", "LVCMOS33", LED),
    pin("led", 7, "H3", "LVCMOS33", LED),
    // GPDI: blue, green, red, clock (positive legs)
    pin("gpdi_dp", 0, "A16", "LVCMOS33D", GPDI),
    pin("gpdi_dp", 1, "A14", "LVCMOS33D", GPDI),
    pin("gpdi_dp", 2, "A12", "LVCMOS33D", GPDI),
    pin("gpdi_dp", 3, "A17", "LVCMOS33D", GPDI),
];

/// Inputs asynchronous to every clock (they go through synchronisers).
pub const ASYNC_INPUTS: &[&str] = &["btn", "sw"];

/// LPF lines the pins cannot express: the board LPF's own first lines
/// (unconstrained reset and asynchronous paths) and its configuration.
pub const CONFIG_LINES: &[&str] = &[
    "BLOCK RESETPATHS ;",
    "BLOCK ASYNCPATHS ;",
    "SYSCONFIG CONFIG_IOVOLTAGE=3.3 COMPRESS_CONFIG=ON MCCLK_FREQ=62 MASTER_SPI_PORT=DISABLE SLAVE_SPI_PORT=DISABLE SLAVE_PARALLEL_PORT=DISABLE ;",
];
