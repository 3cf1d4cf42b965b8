//! Generated files: Verilog export, testbenches, constraints, ISE build scripts.
pub mod ise;
pub mod ucf;
