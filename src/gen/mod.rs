//! Generated files: Verilog export, testbenches, constraints, ISE build scripts.

pub mod atlys;
pub mod board_files;
pub mod core;
pub mod dvi_rx;
pub mod ecp5_make;
pub mod header;
pub mod ise;
pub mod lpf;
pub mod stack;
pub mod testbench;
pub mod ucf;
pub mod ulx3s;
pub mod verilog;

/// One generated file: its path relative to the output root (`--out`), and its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Generated {
    pub path: std::path::PathBuf,
    pub text: String,
}
