//! The `hdmi` stage of a scene: video timing and three TMDS encoders (DVI mode,
//! SPEC §5) for a frame of any size, fed from a frame buffer holding the refocused
//! frame an engine produced, and decoded back with the software decoder.
//!
//! The block ([`HdmiStage`]) is the same DVI transmitter ([`DviTx`], the sink of
//! the Atlys top) behind one register for the frame buffer's read (a dual-port
//! RAM with registered output): a [`VideoTiming`](crate::hdl::video::video_timing)
//! raster for [`stage_mode`] (the frame as the active area, short porches), its
//! position `x`, `y` on output ports for the frame buffer, which returns the
//! pixel combinationally; encoders 0 = blue (c0 = hsync, c1 = vsync), 1 = green,
//! 2 = red. A mono frame is sent as gray (R = G = B).
//!
//! The symbols on `tmds*` after clock edge `n + HDMI_DELAY` belong to the raster
//! position the timing generator showed during cycle `n` (checked against the
//! software twin symbol by symbol in every run).

use crate::error::{Error, Result};
use crate::hdl::video::dvi_tx::{DviTx, SINK_TMDS_DELAY};
use crate::hdl::video::video_timing::TIMING_BITS;
use crate::reference::video_timing::VideoMode;
use crate::reference::Frame;
use crate::sim::tools::{scratch, CxxEffort};
use crate::sim::verilog_sim::{run_tb, Simulator};
use rust_hdl::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Name of the exported stage's top module.
pub const HDMI_TOP: &str = "hdmi_stage";

/// Clock edges from the one that registers a raster position (with its pixel,
/// read in the same cycle) to the one after which its TMDS symbols are on
/// `tmds*`: the sink's delay from the raster position, less the cycle in which
/// the raster shows it.
pub const HDMI_DELAY: usize = SINK_TMDS_DELAY - 1;

/// Cycles of reset before the raster runs.
pub(super) const RESET_CYCLES: usize = 2;

/// The raster for a `width × height` frame: the frame is the active area,
/// with 2 + 2 + 2 columns and 1 + 1 + 1 lines of blanking, syncs active high.
pub fn stage_mode(width: usize, height: usize) -> Result<VideoMode> {
    let m = VideoMode {
        h_active: width as u32,
        h_front: 2,
        h_sync: 2,
        h_back: 2,
        v_active: height as u32,
        v_front: 1,
        v_sync: 1,
        v_back: 1,
        hsync_pos: true,
        vsync_pos: true,
    };
    m.validate(TIMING_BITS as u32)?;
    Ok(m)
}

/// The DVI transmitter behind the frame buffer's read register; the pixel comes
/// from outside for the raster position on `x`, `y`.
#[derive(LogicBlock)]
pub struct HdmiStage {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    /// The frame buffer's pixel at (`x`, `y`) (R in the top byte), don't care in blanking.
    pub pixel: Signal<In, Bits<24>>,
    pub x: Signal<Out, Bits<TIMING_BITS>>,
    pub y: Signal<Out, Bits<TIMING_BITS>>,
    pub tmds0: Signal<Out, Bits<10>>,
    pub tmds1: Signal<Out, Bits<10>>,
    pub tmds2: Signal<Out, Bits<10>>,
    sink: DviTx,
    /// The frame buffer's output register (the sink's one cycle of pixel delay).
    fb_q: DFF<Bits<24>>,
}

impl HdmiStage {
    pub fn new(mode: &VideoMode) -> Result<Self> {
        Ok(HdmiStage {
            clock: Default::default(),
            reset: Default::default(),
            pixel: Default::default(),
            x: Default::default(),
            y: Default::default(),
            tmds0: Default::default(),
            tmds1: Default::default(),
            tmds2: Default::default(),
            sink: DviTx::new(mode)?,
            fb_q: Default::default(),
        })
    }
}

impl Logic for HdmiStage {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, fb_q);
        clock!(self, clock, sink);
        self.sink.reset.next = self.reset.val();
        self.x.next = self.sink.raster.x.val();
        self.y.next = self.sink.raster.y.val();
        self.fb_q.d.next = self.pixel.val();
        self.sink.pixel.next = self.fb_q.q.val();
        self.tmds0.next = self.sink.tmds0.val();
        self.tmds1.next = self.sink.tmds1.val();
        self.tmds2.next = self.sink.tmds2.val();
    }
}

/// The 24-bit word the frame buffer holds for `(x, y)`: RGB as the bus, gray
/// replicated into R, G and B.
pub fn fb_word(f: &Frame, x: usize, y: usize) -> u32 {
    if f.channels == 3 {
        f.packed(x, y)
    } else {
        let g = f.get(x, y, 0) as u32;
        (g << 16) | (g << 8) | g
    }
}

/// Which of `frames` the raster shows at raster cycle `k` (counted from the
/// first cycle after reset): one frame after the other, the last one repeated.
pub(super) fn frame_at<'a>(frames: &'a [Frame], mode: &VideoMode, k: usize) -> &'a Frame {
    let i = k / mode.frame_cycles() as usize;
    &frames[i.min(frames.len() - 1)]
}

pub(super) fn fb_at(f: &Frame, x: u64, y: u64) -> u32 {
    if (x as usize) < f.width && (y as usize) < f.height {
        fb_word(f, x as usize, y as usize)
    } else {
        0
    }
}

/// Clock cycles a run of `frames` frames takes (reset, frames, pipeline drain).
pub fn run_cycles(mode: &VideoMode, frames: usize) -> usize {
    RESET_CYCLES + frames * mode.frame_cycles() as usize + HDMI_DELAY + 1
}

/// Exported Verilog of the stage.
pub fn stage_verilog(mode: &VideoMode) -> Result<String> {
    let mut s = HdmiStage::new(mode)?;
    s.connect_all();
    crate::gen::verilog::export_verilog(
        &s,
        HDMI_TOP,
        &[
            format!(
                "{HDMI_TOP}: video timing ({} x {} active, {} x {} total) + 3 TMDS encoders, generated by refocus-hdl",
                mode.h_active,
                mode.v_active,
                mode.h_total(),
                mode.v_total()
            ),
            format!("latency: {HDMI_DELAY} cycles from raster position (x, y) to its tmds words"),
        ],
    )
}

/// Runs the stage in rust-hdl's simulator for `cycles` cycles, the frame buffer
/// holding `frames[0]` for the first raster frame, then `frames[1]`, ...;
/// returns the three lanes' symbols after every clock edge.
pub fn run_rusthdl(frames: &[Frame], mode: &VideoMode, cycles: usize) -> Result<Vec<[u16; 3]>> {
    let mut s = HdmiStage::new(mode)?;
    s.connect_all();
    let mut out = Vec::with_capacity(cycles);
    for n in 0..cycles {
        s.reset.next = n < RESET_CYCLES;
        s.clock.next = Clock::from(false);
        settle(&mut s)?;
        let f = frame_at(frames, mode, n.saturating_sub(RESET_CYCLES));
        s.pixel.next = (fb_at(f, s.x.val().to_u64(), s.y.val().to_u64()) as u64).into();
        settle(&mut s)?;
        s.clock.next = Clock::from(true);
        settle(&mut s)?;
        out.push([
            s.tmds0.val().to_u64() as u16,
            s.tmds1.val().to_u64() as u16,
            s.tmds2.val().to_u64() as u16,
        ]);
    }
    Ok(out)
}

fn settle<B: Block>(b: &mut B) -> Result<()> {
    if simulate(b, 200) {
        Ok(())
    } else {
        Err(Error::Tool(
            "rust-hdl simulation of the HDMI stage did not settle".into(),
        ))
    }
}

/// Runs the exported stage in Verilator or Icarus (testbench: the frame buffer
/// as a memory read combinationally at `x`, `y`), frames as in [`run_rusthdl`].
pub fn run_verilog(
    sim: Simulator,
    dir: &Path,
    frames: &[Frame],
    mode: &VideoMode,
    cycles: usize,
) -> Result<Vec<[u16; 3]>> {
    let dir = scratch(dir)?;
    let write = |name: &str, text: &str| -> Result<()> {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| Error::io(&p, e))
    };
    write("hdmi_stage.v", &stage_verilog(mode)?)?;
    let (w, h) = (mode.h_active as usize, mode.v_active as usize);
    let mut hex = String::with_capacity(frames.len() * w * h * 7);
    for frame in frames {
        if (frame.width, frame.height) != (w, h) {
            return Err(Error::usage("HDMI stage: frame size differs from the mode"));
        }
        for y in 0..h {
            for x in 0..w {
                let _ = writeln!(hex, "{:06x}", fb_word(frame, x, y));
            }
        }
    }
    write("fb.hex", &hex)?;
    let tb = format!(
        r#"`timescale 1ns / 1ps
module hdmi_tb;
  reg clock = 1'b0;
  reg reset = 1'b1;
  wire [11:0] x;
  wire [11:0] y;
  wire [9:0] t0;
  wire [9:0] t1;
  wire [9:0] t2;
  reg [23:0] fb [0:{n}];
  integer fi = 0;
  wire [23:0] pixel = (x < {w} && y < {h}) ? fb[fi * {wh} + y * {w} + x] : 24'd0;
  {HDMI_TOP} dut (.clock(clock), .reset(reset), .pixel(pixel), .x(x), .y(y),
                  .tmds0(t0), .tmds1(t1), .tmds2(t2));
  integer n, f;
  initial begin
    $readmemh("fb.hex", fb);
    f = $fopen("tmds.txt", "w");
    for (n = 0; n < {cycles}; n = n + 1) begin
      reset = (n < {RESET_CYCLES});
      fi = (n < {RESET_CYCLES}) ? 0 : (n - {RESET_CYCLES}) / {fc};
      if (fi > {last}) fi = {last};
      #5 clock = 1'b1;
      #1 $fwrite(f, "%h %h %h\n", t0, t1, t2);
      #4 clock = 1'b0;
    end
    $fclose(f);
    $display("DONE");
    $finish;
  end
endmodule
"#,
        n = frames.len() * w * h - 1,
        wh = w * h,
        fc = mode.frame_cycles(),
        last = frames.len() - 1,
    );
    write("tb.v", &tb)?;
    let text = run_tb(
        sim,
        &dir,
        "hdmi_tb",
        &["hdmi_stage.v"],
        CxxEffort::Long,
        "tmds.txt",
        "HDMI run",
    )?;
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            let v: Vec<Option<u16>> = l
                .split_whitespace()
                .map(|t| u16::from_str_radix(t, 16).ok())
                .collect();
            match v.as_slice() {
                [Some(a), Some(b), Some(c)] => Ok([*a, *b, *c]),
                _ => Err(Error::Tool(format!(
                    "{} HDMI output line {}: '{l}' (x or z on a lane?)",
                    sim.tool(),
                    i + 1
                ))),
            }
        })
        .collect()
}
