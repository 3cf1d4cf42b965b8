//! The link side of the `hdmi_in` stage ([`super::hdmi_in_stage`]): the raster
//! that carries a scene's frame, the sender's TMDS symbols (the software
//! encoder), the words the serial front end delivers at each lane's bit phase,
//! and the software decoder's view of them, packed as the receiver's outputs.

use super::hdmi_stage::fb_word;
use crate::error::{Error, Result};
use crate::hdl::dvi_rx::char_sync::{SYNC_RUN, WATCHDOG};
use crate::hdl::dvi_rx::DVI_RX_LATENCY;
use crate::reference::dvi_rx::capture;
use crate::reference::tmds::{self, Decoded, TmdsEncoder, CTRL_TOKENS};
use crate::reference::video_timing::VideoMode;
use crate::reference::Frame;

/// Bit delay of each lane (blue, green, red) between the sender and the
/// receiver's 10-bit words: three different bit phases, 0.3 to 2.6 pixels.
pub const RX_DELAYS: [usize; 3] = [3, 17, 26];

/// Cycles of reset before the link runs.
pub(super) const RESET_CYCLES: usize = 3;

/// Raster lines the receiver is given to lock before the first checked frame
/// (it locks in the third line; margin for the deskew's two agreeing line ends).
const LOCK_LINES: usize = 8;

/// Control tokens sent after the last frame so every lane's last symbol is
/// completed by the capture.
const TAIL: usize = 8;

/// The link's raster for a `width × height` frame: 4 + 4 + 4 columns and
/// 1 + 1 + 1 lines of blanking, syncs active high. Refuses a line longer than
/// the receiver's watchdog.
pub fn rx_mode(width: usize, height: usize) -> Result<VideoMode> {
    let m = VideoMode {
        h_active: width as u32,
        h_front: 4,
        h_sync: 4,
        h_back: 4,
        v_active: height as u32,
        v_front: 1,
        v_sync: 1,
        v_back: 1,
        hsync_pos: true,
        vsync_pos: true,
    };
    debug_assert!((m.h_total() - m.h_active) as usize >= SYNC_RUN);
    if m.h_total() as usize >= WATCHDOG {
        return Err(Error::usage(format!(
            "hdmi_in stage: a line of {width} pixels plus blanking ({} clocks) is longer than the receiver's watchdog ({WATCHDOG} clocks without blanking): use fewer lenses",
            m.h_total()
        )));
    }
    Ok(m)
}

/// Whole frames sent before the first checked one, for the receiver to lock.
pub fn warmup_frames(mode: &VideoMode) -> usize {
    LOCK_LINES.div_ceil(mode.v_total() as usize)
}

/// The sender's symbols: `frames[0]` for the warm-up, then every frame, then
/// the tail; lane 0 blue with the syncs, 1 green, 2 red.
pub fn input_symbols(frames: &[Frame], mode: &VideoMode) -> Vec<[u16; 3]> {
    let fc = mode.frame_cycles() as usize;
    let warm = warmup_frames(mode);
    let mut enc = [TmdsEncoder::new(); 3];
    let mut out = Vec::with_capacity((warm + frames.len()) * fc + TAIL);
    for f in std::iter::repeat_n(&frames[0], warm).chain(frames) {
        for p in mode.frame() {
            let w = if p.de {
                fb_word(f, p.x as usize, p.y as usize)
            } else {
                0
            };
            let ctrl = (p.vsync as u8) << 1 | p.hsync as u8;
            out.push([
                enc[0].encode(p.de, ctrl, w as u8),
                enc[1].encode(p.de, 0, (w >> 8) as u8),
                enc[2].encode(p.de, 0, (w >> 16) as u8),
            ]);
        }
    }
    out.extend(std::iter::repeat_n([CTRL_TOKENS[0]; 3], TAIL));
    out
}

/// What the serial front end delivers: each lane delayed by its [`RX_DELAYS`]
/// bits, cut into 10-bit words.
pub fn raw_words(symbols: &[[u16; 3]]) -> Vec<[u16; 3]> {
    let lanes: Vec<Vec<u16>> = (0..3)
        .map(|l| {
            let s: Vec<u16> = symbols.iter().map(|w| w[l]).collect();
            capture(&s, RX_DELAYS[l], false)
        })
        .collect();
    let n = lanes.iter().map(|l| l.len()).min().unwrap_or(0);
    (0..n)
        .map(|i| [lanes[0][i], lanes[1][i], lanes[2][i]])
        .collect()
}

/// Output cycle of sent symbol 0 in a hardware run (reset, the latest lane's
/// capture delay, the receiver's latency).
pub fn hw_offset() -> usize {
    let maxf = RX_DELAYS.iter().map(|d| d.div_ceil(10)).max().unwrap_or(0);
    RESET_CYCLES + maxf + DVI_RX_LATENCY
}

/// One output of the receiver after a clock edge, packed: bit 27 locked, 26 de,
/// 25 hsync, 24 vsync, then R, G, B.
pub fn pack(locked: bool, de: bool, hs: bool, vs: bool, rgb: [u8; 3]) -> u32 {
    (locked as u32) << 27
        | (de as u32) << 26
        | (hs as u32) << 25
        | (vs as u32) << 24
        | (rgb[0] as u32) << 16
        | (rgb[1] as u32) << 8
        | rgb[2] as u32
}

/// The software decoder: every sent symbol decoded (always "locked", offset 0).
pub fn decode_reference(symbols: &[[u16; 3]]) -> Vec<u32> {
    symbols
        .iter()
        .map(|s| {
            let d: Vec<Decoded> = s.iter().map(|&x| tmds::decode(x)).collect();
            match (d[0], d[1], d[2]) {
                (Decoded::Data(b), Decoded::Data(g), Decoded::Data(r)) => {
                    pack(true, true, false, false, [r, g, b])
                }
                (Decoded::Control(t), Decoded::Control(0), Decoded::Control(0)) => {
                    pack(true, false, t & 1 == 1, t & 2 == 2, [0; 3])
                }
                // Lanes that disagree: a word no raster position matches.
                _ => pack(false, false, false, false, [0; 3]),
            }
        })
        .collect()
}
