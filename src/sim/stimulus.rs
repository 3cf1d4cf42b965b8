//! Cycle-by-cycle stimulus for a core, shared by every engine (rust-hdl,
//! Verilator, Icarus), and the frame assembler for what comes out.

use crate::reference::Frame;

/// One clock cycle of the core's inputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct InCycle {
    pub reset: bool,
    pub valid: bool,
    pub sof: bool,
    pub sel: u8,
    pub data: u32,
}

impl InCycle {
    /// `{reset, sel[3:0], valid, sof, data[23:0]}` as 8 hex digits.
    pub fn hex(&self) -> String {
        let w = ((self.reset as u32) << 30)
            | ((self.sel as u32 & 0xF) << 26)
            | ((self.valid as u32) << 25)
            | ((self.sof as u32) << 24)
            | (self.data & 0xFF_FFFF);
        format!("{w:08x}")
    }
}

/// One clock cycle of the core's outputs (only valid ones are kept).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutPixel {
    /// Clock cycle (index into the stimulus) at which it came out.
    pub cycle: usize,
    pub sof: bool,
    pub data: u32,
}

/// How frames are laid out in time.
#[derive(Clone, Debug)]
pub struct StreamTiming {
    /// Cycles per line (valid pixels plus idle).
    pub line_period: usize,
    /// Lines per frame (active plus blank).
    pub frame_lines: usize,
    /// Extra idle cycles after line `i` of the whole stream (irregular gaps).
    pub extra_idle: Vec<usize>,
    /// Idle cycles before the first frame (after reset).
    pub lead_in: usize,
}

impl StreamTiming {
    /// The least timing a core with these needs allows (plus a margin).
    pub fn tight(
        width: usize,
        height: usize,
        min_line_idle: usize,
        min_frame_idle_lines: usize,
    ) -> Self {
        StreamTiming {
            line_period: width + min_line_idle + 1,
            frame_lines: height + min_frame_idle_lines + 1,
            extra_idle: vec![],
            lead_in: 4,
        }
    }
    /// 720p60 (the video-mode catalogue's): 1650 × 750 cycles a frame, input lines at the start of each line.
    pub fn hd720() -> Self {
        const HD720: crate::reference::video_timing::VideoMode =
            crate::reference::video_timing::VideoMode::CEA_720P60;
        StreamTiming {
            line_period: HD720.h_total() as usize,
            frame_lines: HD720.v_total() as usize,
            extra_idle: vec![],
            lead_in: 4,
        }
    }
}

/// A frame cut short by a reset: `reset_after` pixels of `frame` are sent,
/// then `reset` is held for two cycles. Returns the cycle where output
/// becomes meaningful again (after the reset).
pub fn push_aborted_frame(
    v: &mut Vec<InCycle>,
    frame: &Frame,
    sel: u8,
    reset_after: usize,
    t: &StreamTiming,
) -> usize {
    let mut sent = 0;
    'outer: for y in 0..frame.height {
        for x in 0..frame.width {
            if sent == reset_after {
                break 'outer;
            }
            v.push(InCycle {
                reset: false,
                valid: true,
                sof: x == 0 && y == 0,
                sel,
                data: frame.packed(x, y),
            });
            sent += 1;
        }
        v.extend(std::iter::repeat_n(
            InCycle {
                sel,
                ..Default::default()
            },
            t.line_period - frame.width,
        ));
    }
    v.extend(std::iter::repeat_n(
        InCycle {
            reset: true,
            ..Default::default()
        },
        2,
    ));
    let from = v.len();
    v.extend(std::iter::repeat_n(InCycle::default(), t.lead_in));
    from
}

/// Lays frames out cycle by cycle; `sels[i]` is frame `i`'s shift index.
pub fn build(frames: &[Frame], sels: &[u8], t: &StreamTiming) -> Vec<InCycle> {
    let mut v = vec![
        InCycle {
            reset: true,
            ..Default::default()
        };
        2
    ];
    v.extend(std::iter::repeat_n(InCycle::default(), t.lead_in));
    append(&mut v, frames, sels, t);
    v
}

/// Appends frames to a stimulus (see [`build`]).
pub fn append(v: &mut Vec<InCycle>, frames: &[Frame], sels: &[u8], t: &StreamTiming) {
    let mut line = 0usize;
    for (fi, f) in frames.iter().enumerate() {
        let sel = sels.get(fi).copied().unwrap_or(0);
        for y in 0..f.height {
            for x in 0..f.width {
                v.push(InCycle {
                    reset: false,
                    valid: true,
                    sof: x == 0 && y == 0,
                    sel,
                    data: f.packed(x, y),
                });
            }
            let idle = t.line_period - f.width + t.extra_idle.get(line).copied().unwrap_or(0);
            v.extend(std::iter::repeat_n(
                InCycle {
                    sel,
                    ..Default::default()
                },
                idle,
            ));
            line += 1;
        }
        let blank = t.frame_lines.saturating_sub(f.height) * t.line_period;
        v.extend(std::iter::repeat_n(
            InCycle {
                sel,
                ..Default::default()
            },
            blank,
        ));
    }
}

/// Cuts the output stream into frames at each `sof`; pixels before the first
/// `sof` are returned as an error, as is a frame of the wrong size.
pub fn assemble(
    out: &[OutPixel],
    width: usize,
    height: usize,
    channels: usize,
) -> Result<Vec<Frame>, String> {
    let n = width * height;
    let mut frames = Vec::new();
    let mut cur: Option<Vec<u32>> = None;
    for (i, p) in out.iter().enumerate() {
        if p.sof {
            if let Some(c) = cur.take() {
                frames.push(c);
            }
            cur = Some(Vec::with_capacity(n));
        }
        match cur.as_mut() {
            Some(c) => c.push(p.data),
            None => return Err(format!("output pixel {i} arrived before any out_sof")),
        }
    }
    if let Some(c) = cur {
        frames.push(c);
    }
    frames
        .into_iter()
        .enumerate()
        .map(|(fi, px)| {
            if px.len() != n {
                return Err(format!(
                    "output frame {fi} has {} pixels, expected {n}",
                    px.len()
                ));
            }
            Ok(Frame::from_fn(width, height, channels, |x, y, c| {
                (px[y * width + x] >> (8 * (channels - 1 - c))) as u8
            }))
        })
        .collect()
}

/// The first differing pixel between expected and produced frames, as a message.
pub fn first_mismatch(expected: &[Frame], got: &[Frame], engine: &str) -> Option<String> {
    if expected.len() != got.len() {
        return Some(format!(
            "{engine}: {} frames out, expected {}",
            got.len(),
            expected.len()
        ));
    }
    for (fi, (e, g)) in expected.iter().zip(got).enumerate() {
        for y in 0..e.height {
            for x in 0..e.width {
                if e.packed(x, y) != g.packed(x, y) {
                    return Some(format!(
                        "{engine}: frame {fi} pixel (x={x}, y={y}): expected {:06x}, got {:06x}",
                        e.packed(x, y),
                        g.packed(x, y)
                    ));
                }
            }
        }
    }
    None
}
