//! Moved: the Atlys top is `crate::boards::atlys` (board data, pins, top level),
//! its pixel domain `crate::hdl::video_pipe`, the parts `hdl::test_source`,
//! `hdl::dvi_tx`, `hdl::dvi_phy`, and the software twin
//! `crate::reference::video_pipe`. These names stay for existing callers.

pub use crate::boards::atlys::{RefocusAtlys, TOP};
pub use crate::boards::BoardConfig as AtlysConfig;
pub use crate::hdl::video_pipe::VideoPipe;
pub use crate::reference::video_pipe::{expected_frame, expected_symbols};
