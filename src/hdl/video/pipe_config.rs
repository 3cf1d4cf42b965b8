//! What a board's pixel domain ([`super::video_pipe::VideoPipe`],
//! [`super::hdmi_pipe::HdmiPipe`]) is built from: the board top's
//! configuration lowered to what the hardware needs. `boards::BoardConfig::pipe`
//! builds it after its own checks, so `hdl` never sees a board.

use crate::hdl::core::CoreConfig;
use crate::hdl::stack::StackHwConfig;
use crate::reference::test_source::TestSourceConfig;
use crate::reference::video_timing::VideoFormat;

#[derive(Clone, Debug)]
pub struct PipeConfig {
    /// The design refusals name (`the Digilent Atlys top refocus_atlys (720p60)`).
    pub design: String,
    pub video: VideoFormat,
    /// The core, its `shifts` the switch-selectable ones.
    pub core: CoreConfig,
    /// The built-in source's picture (its geometry is the core's).
    pub source: TestSourceConfig,
    /// The focal-stack core in place of the refocusing core.
    pub stack: Option<StackHwConfig>,
    /// Top-left corner of the input window in the active area.
    pub window: (usize, usize),
}
