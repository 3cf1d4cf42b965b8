//! Generated files: Verilog export, testbenches, constraints, ISE build scripts.

pub mod core;
pub mod dvi_rx;
pub mod ecp5_make;
pub mod header;
pub mod ise;
pub mod lpf;
pub mod stack;
pub mod testbench;
pub mod ucf;
pub mod verilog;
