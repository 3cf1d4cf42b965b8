//! Software twin of a board's pixel domain (`hdl::video::video_pipe`): the refocused
//! test-source frame the display shows, and the TMDS symbols for each raster
//! position, from the software models only (reference refocus, video timing,
//! DVI 1.0 encoder).

use crate::reference::model::Model;
use crate::reference::test_source::TestSourceConfig;
use crate::reference::tmds::TmdsEncoder;
use crate::reference::video_timing::VideoMode;
use crate::reference::{Frame, Interp};

/// The refocused frame the top shows at shift `shift`: the reference refocus
/// of the test source's frame, with `channels` channels (mono: the green byte).
pub fn expected_frame(
    source: &TestSourceConfig,
    channels: usize,
    shift: i64,
    model: Model,
    interp: Interp,
) -> crate::Result<Frame> {
    crate::reference::refocus_interp(
        &source.frame_channels(channels),
        source.m,
        shift,
        model,
        interp,
    )
}

/// The three TMDS symbols (blue, green, red) for display raster position
/// (x, y) of `mode`: the frame in its window at `window`, black around it,
/// mono as gray.
pub fn expected_symbols(
    mode: &VideoMode,
    window: (usize, usize),
    frame: &Frame,
    enc: &mut [TmdsEncoder; 3],
    x: u32,
    y: u32,
) -> [u16; 3] {
    let p = mode.at(x, y);
    let (x0, y0) = (window.0 as u32, window.1 as u32);
    let mut rgb = [0u8; 3];
    let inside = x >= x0 && x < x0 + frame.width as u32 && y >= y0 && y < y0 + frame.height as u32;
    if p.de && inside {
        let (fx, fy) = ((x - x0) as usize, (y - y0) as usize);
        for (c, v) in rgb.iter_mut().enumerate() {
            *v = frame.get(fx, fy, if frame.channels == 3 { c } else { 0 });
        }
    }
    let ctrl0 = ((p.vsync as u8) << 1) | p.hsync as u8;
    [
        enc[0].encode(p.de, ctrl0, rgb[2]),
        enc[1].encode(p.de, 0, rgb[1]),
        enc[2].encode(p.de, 0, rgb[0]),
    ]
}
