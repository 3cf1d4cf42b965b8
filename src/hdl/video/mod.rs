//! The video chain of a board: timing, the test source, TMDS and the DVI
//! transmitter (pixel half and serial half), clocking, the pixel domains
//! around a core (`video_pipe`, `hdmi_pipe`), width helpers, stream types, the
//! EDID ROM and its I²C slave.

pub mod clocking;
pub mod dvi_phy;
pub mod dvi_tx;
pub mod edid_rom;
pub mod hdmi_pipe;
pub mod i2c_slave;
pub mod pipe_config;
pub mod pipe_core;
pub mod resize;
pub mod serializer;
pub mod stream;
pub mod test_source;
pub mod tmds;
pub mod video_pipe;
pub mod video_timing;
