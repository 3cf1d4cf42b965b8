//! The hardware, as RustHDL modules. One block a file; each block's software twin
//! (where it has one) is in `reference/` under the same name.

pub mod core;
pub mod dvi_rx;
pub mod dvi_rx_phy;
pub mod ecp5;
pub mod stack;
pub mod video;
pub mod xilinx;
