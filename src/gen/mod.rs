//! Generated files: Verilog export, testbenches, constraints, ISE build scripts.

pub mod atlys;
pub mod core;
pub mod dvi_rx;
pub mod header;
pub mod ise;
pub mod stack;
pub mod testbench;
pub mod ucf;
pub mod verilog;

/// One generated file: its path relative to the output root (`--out`), and its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Generated {
    pub path: std::path::PathBuf,
    pub text: String,
}
