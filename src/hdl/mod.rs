//! The hardware, as RustHDL modules. One block a file; each block's software twin
//! (where it has one) is in `reference/` under the same name.

pub mod adder_tree;
pub mod atlys;
pub mod channel;
pub mod clocking;
pub mod core;
pub mod divider;
pub mod dvi_phy;
pub mod dvi_rx;
pub mod dvi_rx_phy;
pub mod dvi_tx;
pub mod ecp5;
pub mod edid_rom;
pub mod hdmi_pipe;
pub mod hfir;
pub mod hlin;
pub mod i2c_slave;
pub mod input_raster;
pub mod lut_rom;
pub mod pipe_core;
pub mod plan;
pub mod resize;
pub mod row_ram;
pub mod serializer;
pub mod stack;
pub mod stream;
pub mod test_source;
pub mod tmds;
pub mod vctl;
pub mod vfir;
pub mod video_pipe;
pub mod video_timing;
pub mod vlin;
pub mod vlin_chan;
pub mod xilinx;
