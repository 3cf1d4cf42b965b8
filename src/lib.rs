//! refocus-hdl: FPGA hardware for real-time refocusing of plenoptic video
//! (Hahne & Aggoun, SPIE 2014), described in RustHDL, simulated against a
//! software reference and exported as Verilog for Xilinx ISE.
//!
//! - [`reference`]: the bit-exact software model (SPEC §2–3).
//! - [`scene`]: TOML scenes rendered into raw micro-image frames (SPEC §7).
//! - [`hdl`]: the RustHDL cores (FIRs, LUT ROMs, HDMI, Spartan-6 top level).
//! - [`gen`]: Verilog export, testbenches, constraints and ISE scripts.
//! - [`sim`]: running exported Verilog in Verilator / Icarus, and Yosys synthesis.

pub mod analysis;
pub mod boards;
pub mod cli;
pub mod device;
pub mod error;
pub mod gen;
pub mod hdl;
pub mod imageio;
pub mod reference;
pub mod scene;
pub mod sim;

pub use error::{Error, Result};
