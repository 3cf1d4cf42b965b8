//! Running the cores: rust-hdl's simulator, exported Verilog in Verilator and
//! Icarus, and Yosys synthesis.

pub mod ecp5;
pub mod engine;
pub mod nextpnr;
pub mod rusthdl;
pub mod stack;
pub mod stimulus;
pub mod tools;
pub mod verilog_sim;
pub mod yosys;
