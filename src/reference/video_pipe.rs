//! Software twin of a board's pixel domain (`hdl::video_pipe`): the refocused
//! test-source frame the display shows, and the TMDS symbols for each raster
//! position, from the software models only (reference refocus, video timing,
//! DVI 1.0 encoder).

use crate::boards::BoardConfig;
use crate::reference::tmds::TmdsEncoder;
use crate::reference::Frame;

/// The refocused frame the top shows for shift index `sel` (clamped to the list,
/// as the switches are): the reference refocus of the test source's frame, with
/// the core's channels (mono: the green byte).
pub fn expected_frame(cfg: &BoardConfig, sel: usize) -> crate::Result<Frame> {
    let shift = cfg.core.shifts[sel.min(cfg.core.shifts.len() - 1)];
    crate::reference::refocus_interp(
        &cfg.source.frame_channels(cfg.core.channels),
        cfg.core.m,
        shift,
        cfg.core.model,
        cfg.core.interp,
        cfg.core.anchor,
    )
}

/// The three TMDS symbols (blue, green, red) for display raster position
/// (x, y): the frame in its centred window, black around it, mono as gray.
pub fn expected_symbols(
    cfg: &BoardConfig,
    frame: &Frame,
    enc: &mut [TmdsEncoder; 3],
    x: u32,
    y: u32,
) -> [u16; 3] {
    let p = cfg.video.mode.at(x, y);
    let (x0, y0) = cfg.window();
    let (x0, y0) = (x0 as u32, y0 as u32);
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
