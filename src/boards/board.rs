//! What a board is, as data: part, pins, oscillator, clocking and serialiser
//! (named, for headers and `clocks`), constraint format and top. Its top level
//! is built in its folder (`boards::atlys`, `boards::ulx3s`); its files are
//! assembled in `gen` (`gen::board_files`), which the layers put above boards.

use crate::device::Device;

/// One bit of a top-level port on a package pin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pin {
    /// Port of the top level.
    pub port: &'static str,
    /// Bit of that port.
    pub bit: usize,
    /// Package pin (UCF `LOC`).
    pub loc: &'static str,
    /// UCF `IOSTANDARD` / LPF `IO_TYPE`.
    pub iostandard: &'static str,
    /// Further LPF `IOBUF` attributes (`PULLMODE=DOWN`); empty on UCF boards.
    pub attrs: &'static str,
}

/// A board: everything about it that is not the design.
#[derive(Clone, Copy, Debug)]
pub struct Board {
    pub name: &'static str,
    /// Human-readable, for headers.
    pub title: &'static str,
    pub device: &'static Device,
    /// The oscillator's port and frequency (MHz).
    pub clock_port: &'static str,
    pub clock_mhz: f64,
    pub pins: &'static [Pin],
    /// Ports driven asynchronously to every clock (buttons, switches): UCF `TIG`.
    pub async_inputs: &'static [&'static str],
    /// UCF (or LPF) lines the pin table cannot express (`CONFIG VCCAUX`, ...).
    pub config_lines: &'static [&'static str],
    /// Whether the board has an HDMI input top (`--input hdmi`).
    pub hdmi_input: bool,
    /// The exported top module (`refocus_atlys`).
    pub top: &'static str,
    /// How the constraints are written, and where (relative to `--out`).
    pub constraints: ConstraintFormat,
    pub constraints_path: &'static str,
    /// The clocking chain and the serialiser, as headers and `clocks` name them.
    pub clocking: &'static str,
    pub serialiser: &'static str,
}

/// The constraint file format of a board's flow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstraintFormat {
    /// Xilinx UCF (ISE).
    Ucf,
    /// Lattice LPF (nextpnr-ecp5, Diamond).
    Lpf,
}

impl Board {
    /// Every pin of `port`, by bit.
    pub fn port_pins(&self, port: &str) -> Vec<&'static Pin> {
        let mut v: Vec<&Pin> = self.pins.iter().filter(|p| p.port == port).collect();
        v.sort_by_key(|p| p.bit);
        v
    }
    /// The UCF net names (`sw<0>` for a bus bit, `reset_n` for a single bit) of
    /// the asynchronous inputs.
    pub fn async_nets(&self) -> Vec<String> {
        let mut nets = vec![];
        for port in self.async_inputs {
            let pins = self.port_pins(port);
            if pins.len() == 1 && pins[0].bit == 0 && !self.is_bus(port) {
                nets.push(port.to_string());
            } else {
                nets.extend(pins.iter().map(|p| format!("{}<{}>", p.port, p.bit)));
            }
        }
        nets
    }
    /// Whether `port` is a bus (more than one bit or declared as one) on this board.
    fn is_bus(&self, port: &str) -> bool {
        self.pins.iter().any(|p| p.port == port && p.bit > 0)
    }
}
