//! The software side of the `hdmi` stage ([`super::hdmi_stage`]): the symbols
//! the stage must send after every clock edge (three software TMDS encoders on
//! the same raster and frame buffer), the first symbol an engine got wrong, and
//! a run decoded back to frames with the software decoder.

use super::hdmi_stage::{fb_at, frame_at, HDMI_DELAY, RESET_CYCLES};
use crate::reference::tmds::{self, Decoded};
use crate::reference::video_timing::VideoMode;
use crate::reference::Frame;

/// The software twin: the symbols the stage must put out after every clock
/// edge, from cycle `RESET_CYCLES + HDMI_DELAY` on (`None` before).
pub fn expected_symbols(
    frames: &[Frame],
    mode: &VideoMode,
    cycles: usize,
) -> Vec<Option<[u16; 3]>> {
    let mut enc = [tmds::TmdsEncoder::new(); 3];
    let first = RESET_CYCLES + HDMI_DELAY;
    (0..cycles)
        .map(|c| {
            if c < first {
                return None;
            }
            let (x, y) = mode.advance((c - first) as u64);
            let p = mode.at(x, y);
            let w = fb_at(frame_at(frames, mode, c - first), x as u64, y as u64);
            let ctrl = (p.vsync as u8) << 1 | p.hsync as u8;
            Some([
                enc[0].encode(p.de, ctrl, w as u8),
                enc[1].encode(p.de, 0, (w >> 8) as u8),
                enc[2].encode(p.de, 0, (w >> 16) as u8),
            ])
        })
        .collect()
}

/// The first symbol that differs from the software twin, as a message.
pub fn first_symbol_mismatch(
    got: &[[u16; 3]],
    want: &[Option<[u16; 3]>],
    mode: &VideoMode,
) -> Option<String> {
    if got.len() != want.len() {
        return Some(format!(
            "{} cycles of output, expected {}",
            got.len(),
            want.len()
        ));
    }
    let first = RESET_CYCLES + HDMI_DELAY;
    for (c, (g, w)) in got.iter().zip(want).enumerate() {
        if let Some(w) = w {
            if let Some(lane) = (0..3).find(|&l| g[l] != w[l]) {
                let (x, y) = mode.advance((c - first) as u64);
                return Some(format!(
                    "cycle {c} (raster x={x}, y={y}) lane {lane}: expected symbol {:010b}, got {:010b}",
                    w[lane], g[lane]
                ));
            }
        }
    }
    None
}

/// Decodes frame `index` of a run back into pixels with the software decoder,
/// checking that blanking carries the right control tokens (syncs on lane 0).
pub fn decode_frame(
    got: &[[u16; 3]],
    mode: &VideoMode,
    index: usize,
    channels: usize,
) -> std::result::Result<Frame, String> {
    let (w, h) = (mode.h_active as usize, mode.v_active as usize);
    let first = RESET_CYCLES + HDMI_DELAY + index * mode.frame_cycles() as usize;
    let mut f = Frame::new(w, h, channels);
    for (k, p) in mode.frame().iter().enumerate() {
        let c = first + k;
        let sym = got
            .get(c)
            .ok_or_else(|| format!("the run ended before frame {index} did"))?;
        let d: Vec<Decoded> = sym.iter().map(|&s| tmds::decode(s)).collect();
        if p.de {
            let mut rgb = [0u8; 3];
            for lane in 0..3 {
                match d[lane] {
                    Decoded::Data(v) => rgb[2 - lane] = v,
                    Decoded::Control(t) => {
                        return Err(format!(
                            "frame {index} pixel (x={}, y={}) lane {lane}: control token {t} in the active area",
                            p.x, p.y
                        ))
                    }
                }
            }
            let (x, y) = (p.x as usize, p.y as usize);
            if channels == 3 {
                for (ch, &v) in rgb.iter().enumerate() {
                    f.set(x, y, ch, v);
                }
            } else {
                if rgb[0] != rgb[1] || rgb[1] != rgb[2] {
                    return Err(format!(
                        "frame {index} pixel (x={x}, y={y}): gray sent as R, G, B = {rgb:?}"
                    ));
                }
                f.set(x, y, 0, rgb[0]);
            }
        } else {
            let want = [(p.vsync as u8) << 1 | p.hsync as u8, 0, 0];
            for lane in 0..3 {
                if d[lane] != Decoded::Control(want[lane]) {
                    return Err(format!(
                        "frame {index} blanking (x={}, y={}) lane {lane}: {:?}, expected control {}",
                        p.x, p.y, d[lane], want[lane]
                    ));
                }
            }
        }
    }
    Ok(f)
}
