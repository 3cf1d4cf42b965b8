//! The `hdmi_in` stage of a scene: the scene's frame sent as TMDS (the software
//! encoder, `reference::tmds`) and received by the DVI receiver's pixel domain
//! (`hdl::dvi_rx`, exported as `dvi_rx_decoder`, SPEC §10); the recovered frames
//! feed the engine's refocus stage.
//!
//! The link side is [`super::hdmi_in_link`]: its raster (`rx_mode`) has the frame
//! as its active area and 12 columns of horizontal blanking (the receiver's
//! character sync needs a run of `SYNC_RUN` = 8 control tokens), syncs active
//! high. The link sends [`warmup_frames`] frames for the receiver to lock, then
//! one frame per shift. The hardware engines see each lane captured at another
//! bit phase with up to two pixels of skew (`RX_DELAYS`,
//! `reference::dvi_rx::capture`); the reference decodes the sent symbols with
//! the software decoder.
//!
//! The check, per engine: once past the warm-up, every raster position must come
//! out `locked`, with the raster's `de`, `hsync`, `vsync`, at the receiver's
//! documented latency, and the active pixels must equal the scene's frame bit
//! for bit (a mono frame is sent as gray: R = G = B).

use super::hdmi_in_link::{
    decode_reference, hw_offset, input_symbols, pack, raw_words, rx_mode, warmup_frames,
    RESET_CYCLES,
};
use super::simulate::{fmt_duration, module_names, EngineRun, Mismatch};
use crate::error::{Error, Result};
use crate::gen::dvi_rx::{decoder_verilog, DECODER_TOP};
use crate::hdl::dvi_rx::decoder::DviRxDecoder;
use crate::reference::video_timing::VideoMode;
use crate::reference::Frame;
use crate::scene::Stage;
use crate::sim::engine::Engine;
use crate::sim::tools::{scratch, CxxEffort};
use crate::sim::verilog_sim::{run_tb, Simulator};
use rust_hdl::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

/// Stimulus of a hardware run: reset, then the raw words.
fn stimulus(raw: &[[u16; 3]]) -> Vec<(bool, [u16; 3])> {
    std::iter::repeat_n((true, [0u16; 3]), RESET_CYCLES)
        .chain(raw.iter().map(|&w| (false, w)))
        .collect()
}

/// Runs `dvi_rx_decoder` in rust-hdl's simulator; the outputs after every edge.
pub fn run_rusthdl(raw: &[[u16; 3]]) -> Result<Vec<u32>> {
    let mut d = DviRxDecoder::default();
    d.connect_all();
    let mut out = vec![];
    for (reset, w) in stimulus(raw) {
        d.reset.next = reset;
        d.raw0.next = (w[0] as u64).into();
        d.raw1.next = (w[1] as u64).into();
        d.raw2.next = (w[2] as u64).into();
        d.clock.next = Clock::from(false);
        settle(&mut d)?;
        d.clock.next = Clock::from(true);
        settle(&mut d)?;
        out.push(pack(
            d.locked.val(),
            d.de.val(),
            d.hsync.val(),
            d.vsync.val(),
            [
                d.red.val().to_u64() as u8,
                d.green.val().to_u64() as u8,
                d.blue.val().to_u64() as u8,
            ],
        ));
    }
    Ok(out)
}

fn settle<B: Block>(b: &mut B) -> Result<()> {
    if simulate(b, 200) {
        Ok(())
    } else {
        Err(Error::Tool(
            "rust-hdl simulation of the DVI receiver did not settle".into(),
        ))
    }
}

/// Runs the exported `dvi_rx_decoder` in Verilator or Icarus (the stimulus
/// from a `$readmemh` memory, no `$fscanf`); the outputs after every edge.
pub fn run_verilog(sim: Engine, dir: &Path, raw: &[[u16; 3]]) -> Result<Vec<u32>> {
    let dir = scratch(dir)?;
    let write = |name: &str, text: &str| -> Result<()> {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| Error::io(&p, e))
    };
    write("dvi_rx_decoder.v", &decoder_verilog()?)?;
    let stim = stimulus(raw);
    let mut hex = String::with_capacity(stim.len() * 9);
    for (reset, w) in &stim {
        let v = (*reset as u32) << 30 | (w[2] as u32) << 20 | (w[1] as u32) << 10 | w[0] as u32;
        let _ = writeln!(hex, "{v:08x}");
    }
    write("stim.hex", &hex)?;
    let tb = format!(
        r#"`timescale 1ns / 1ps
module rx_tb;
  reg clock = 1'b0;
  reg reset = 1'b1;
  reg [9:0] raw0 = 10'd0, raw1 = 10'd0, raw2 = 10'd0;
  wire locked, de, hsync, vsync;
  wire [7:0] red, green, blue;
  reg [31:0] stim [0:{last}];
  integer i, f;
  {DECODER_TOP} dut (.clock(clock), .reset(reset), .raw0(raw0), .raw1(raw1), .raw2(raw2),
    .locked(locked), .de(de), .hsync(hsync), .vsync(vsync), .red(red), .green(green), .blue(blue));
  initial begin
    $readmemh("stim.hex", stim);
    f = $fopen("rx.txt", "w");
    for (i = 0; i < {n}; i = i + 1) begin
      reset = stim[i][30]; raw2 = stim[i][29:20]; raw1 = stim[i][19:10]; raw0 = stim[i][9:0];
      #5 clock = 1'b1;
      #1 $fwrite(f, "%h\n", {{4'd0, locked, de, hsync, vsync, red, green, blue}});
      #4 clock = 1'b0;
    end
    $fclose(f);
    $display("DONE");
    $finish;
  end
endmodule
"#,
        last = stim.len() - 1,
        n = stim.len()
    );
    write("tb.v", &tb)?;
    let tool = match sim {
        Engine::Verilator => Simulator::Verilator,
        _ => Simulator::Icarus,
    };
    let effort = CxxEffort::for_cycles(stim.len());
    let files = ["dvi_rx_decoder.v"];
    let text = run_tb(
        tool,
        &dir,
        "rx_tb",
        &files,
        effort,
        "rx.txt",
        "DVI receiver run",
    )?;
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            u32::from_str_radix(l.trim(), 16).map_err(|_| {
                Error::Tool(format!(
                    "{} DVI receiver output line {}: '{l}' (x or z on an output?)",
                    sim.name(),
                    i + 1
                ))
            })
        })
        .collect()
}

/// The frames in a receiver's outputs `out` (sent symbol `k` at `out[offset +
/// k]`): every raster position of the `n` frames after the warm-up must be
/// locked with the raster's syncs; the active pixels make the frames.
pub fn recover(
    out: &[u32],
    offset: usize,
    mode: &VideoMode,
    n: usize,
    channels: usize,
) -> std::result::Result<Vec<Frame>, (usize, String)> {
    let fc = mode.frame_cycles() as usize;
    let first = offset + warmup_frames(mode) * fc;
    let (w, h) = (mode.h_active as usize, mode.v_active as usize);
    let mut frames = vec![];
    for i in 0..n {
        let mut f = Frame::new(w, h, channels);
        for (k, p) in mode.frame().iter().enumerate() {
            let c = first + i * fc + k;
            let at = |what: &str| {
                (
                    i,
                    format!("raster x={}, y={} (cycle {c}): {what}", p.x, p.y),
                )
            };
            let o = *out.get(c).ok_or_else(|| at("the run ended before it"))?;
            if o >> 27 & 1 == 0 {
                return Err(at("receiver not locked"));
            }
            let want = pack(true, p.de, p.hsync, p.vsync, [0; 3]) >> 24;
            if o >> 24 != want {
                return Err(at(&format!(
                    "de/hsync/vsync = {}{}{}, expected {}{}{}",
                    o >> 26 & 1,
                    o >> 25 & 1,
                    o >> 24 & 1,
                    p.de as u8,
                    p.hsync as u8,
                    p.vsync as u8
                )));
            }
            if !p.de {
                continue;
            }
            let rgb = [(o >> 16) as u8, (o >> 8) as u8, o as u8];
            let (x, y) = (p.x as usize, p.y as usize);
            if channels == 3 {
                for (ch, &v) in rgb.iter().enumerate() {
                    f.set(x, y, ch, v);
                }
            } else if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
                f.set(x, y, 0, rgb[0]);
            } else {
                return Err(at(&format!("gray received as R, G, B = {rgb:?}")));
            }
        }
        frames.push(f);
    }
    Ok(frames)
}

/// Compares recovered frames with the scene's frame: `exact` per frame and the
/// first differing pixel.
pub fn compare(want: &Frame, got: &[Frame], run: &mut EngineRun, shifts: &[i64]) {
    run.exact = vec![false; shifts.len()];
    for (fi, g) in got.iter().enumerate() {
        let diff = (0..want.height)
            .flat_map(|y| (0..want.width).map(move |x| (x, y)))
            .find(|&(x, y)| want.packed(x, y) != g.packed(x, y));
        match diff {
            None => run.exact[fi] = true,
            Some((x, y)) => {
                if run.mismatch.is_none() {
                    run.mismatch = Some(Mismatch {
                        x,
                        y,
                        expected: want.packed(x, y),
                        got: g.packed(x, y),
                        detail: "received frame differs from the scene's frame".into(),
                        ..base(run.engine, fi, shifts)
                    });
                }
            }
        }
    }
}

fn base(engine: &'static str, frame: usize, shifts: &[i64]) -> Mismatch {
    Mismatch {
        stage: "hdmi_in",
        engine,
        frame,
        shift: shifts.get(frame).copied().unwrap_or(0),
        view: None,
        x: 0,
        y: 0,
        expected: 0,
        got: 0,
        detail: String::new(),
    }
}

/// What the stage adds to the report, and per engine the frames it received.
pub struct StageOut {
    pub runs: Vec<EngineRun>,
    pub modules: Vec<String>,
    pub times: Vec<(String, Duration)>,
    /// Per engine that ran: the frames its refocus stage gets (the scene's frame
    /// where none were recovered, with the mismatch recorded).
    pub received: Vec<(Engine, Vec<Frame>)>,
}

/// Runs the stage in every engine: one frame per shift, each `frame`.
pub fn run_stage(
    engines: &[Engine],
    frame: &Frame,
    shifts: &[i64],
    work: &Path,
    progress: bool,
) -> Result<StageOut> {
    let mode = rx_mode(frame.width, frame.height)?;
    let n = shifts.len();
    let frames = vec![frame.clone(); n];
    let symbols = input_symbols(&frames, &mode);
    let raw = raw_words(&symbols);
    let cycles = RESET_CYCLES + raw.len();
    let mut so = StageOut {
        runs: vec![],
        modules: vec![],
        times: vec![],
        received: vec![],
    };
    for &e in engines {
        let mut r = EngineRun::start(Stage::HdmiIn, e, cycles)?;
        r.exact = vec![false; n];
        if r.skipped.is_some() {
            so.runs.push(r);
            continue;
        }
        if progress {
            eprintln!("simulate: hdmi_in stage in {} ({cycles} cycles)", e.name());
        }
        let t0 = Instant::now();
        let (out, offset) = match e {
            Engine::Reference => (decode_reference(&symbols), 0),
            Engine::RustHdl => (run_rusthdl(&raw)?, hw_offset()),
            Engine::Verilator | Engine::Icarus => (
                run_verilog(e, &work.join(format!("{}_hdmi_in", e.name())), &raw)?,
                hw_offset(),
            ),
        };
        r.time = t0.elapsed();
        so.times.push((
            if e == Engine::Reference {
                "hdmi_in / reference (software TMDS encoder + decoder)".to_string()
            } else {
                format!("hdmi_in / {} ({cycles} cycles)", e.name())
            },
            r.time,
        ));
        if e != Engine::Reference && so.modules.is_empty() {
            so.modules = module_names(&decoder_verilog()?);
        }
        let got = match recover(&out, offset, &mode, n, frame.channels) {
            Ok(g) => {
                compare(frame, &g, &mut r, shifts);
                g
            }
            Err((fi, msg)) => {
                r.mismatch = Some(Mismatch {
                    detail: msg,
                    ..base(e.name(), fi, shifts)
                });
                frames.clone()
            }
        };
        if progress {
            eprintln!(
                "simulate: hdmi_in stage in {} took {}",
                e.name(),
                fmt_duration(r.time)
            );
        }
        so.received.push((e, got));
        so.runs.push(r);
    }
    Ok(so)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(channels: usize) -> Frame {
        let mut f = Frame::new(9, 6, channels);
        for (i, v) in f.data.iter_mut().enumerate() {
            *v = (i * 37 % 256) as u8;
        }
        f.data[0] = 255;
        f.data[1] = 0;
        f
    }

    fn run_of(engine: &'static str, n: usize) -> EngineRun {
        EngineRun {
            stage: Stage::HdmiIn,
            engine,
            skipped: None,
            time: Duration::ZERO,
            cycles: 0,
            exact: vec![false; n],
            mismatch: None,
        }
    }

    #[test]
    fn software_link_recovers_the_frame_and_a_flipped_pixel_is_caught() {
        for ch in [1, 3] {
            let f = frame(ch);
            let mode = rx_mode(f.width, f.height).unwrap();
            let shifts = [-1, 2];
            let sym = input_symbols(&[f.clone(), f.clone()], &mode);
            let mut out = decode_reference(&sym);
            let got = recover(&out, 0, &mode, 2, ch).unwrap();
            let mut r = run_of("reference", 2);
            compare(&f, &got, &mut r, &shifts);
            assert!(r.mismatch.is_none() && r.exact == [true, true], "{ch}");

            // Bit 0 of blue of pixel (4, 3) of the second frame: all channels of a
            // gray pixel must agree, so mono fails in `recover`, RGB in `compare`.
            let fc = mode.frame_cycles() as usize;
            let k = (warmup_frames(&mode) + 1) * fc + 3 * mode.h_total() as usize + 4;
            out[k] ^= 1;
            let mut r = run_of("reference", 2);
            match recover(&out, 0, &mode, 2, ch) {
                Ok(g) => compare(&f, &g, &mut r, &shifts),
                Err((fi, msg)) => {
                    assert_eq!(ch, 1);
                    assert_eq!(fi, 1);
                    assert!(msg.contains("x=4, y=3"), "{msg}");
                    continue;
                }
            }
            assert_eq!(r.exact, [true, false]);
            let m = r.mismatch.unwrap();
            assert_eq!(
                (m.stage, m.frame, m.shift, m.x, m.y),
                ("hdmi_in", 1, 2, 4, 3)
            );
            assert_eq!(m.expected ^ m.got, 1);
        }
    }

    #[test]
    fn lost_lock_or_wrong_sync_is_reported() {
        let f = frame(3);
        let mode = rx_mode(f.width, f.height).unwrap();
        let sym = input_symbols(std::slice::from_ref(&f), &mode);
        let out = decode_reference(&sym);
        let k = warmup_frames(&mode) * mode.frame_cycles() as usize + 10;
        let mut a = out.clone();
        a[k] &= !(1 << 27);
        assert!(recover(&a, 0, &mode, 1, 3)
            .unwrap_err()
            .1
            .contains("not locked"));
        let mut b = out.clone();
        b[k + 2] ^= 1 << 25;
        assert!(recover(&b, 0, &mode, 1, 3).unwrap_err().1.contains("hsync"));
        // Shifted by one cycle: the syncs no longer line up.
        assert!(recover(&out, 1, &mode, 1, 3).is_err());
    }

    #[test]
    fn rusthdl_receiver_recovers_a_frame_at_the_documented_latency() {
        let f = frame(3);
        let mode = rx_mode(f.width, f.height).unwrap();
        let sym = input_symbols(std::slice::from_ref(&f), &mode);
        let out = run_rusthdl(&raw_words(&sym)).unwrap();
        let got = recover(&out, hw_offset(), &mode, 1, 3).unwrap();
        assert_eq!(got[0], f);
        // One cycle early or late is caught.
        assert!(recover(&out, hw_offset() + 1, &mode, 1, 3).is_err());
        assert!(recover(&out, hw_offset() - 1, &mode, 1, 3).is_err());
    }

    #[test]
    fn too_long_a_line_is_refused() {
        let e = rx_mode(4090, 4).unwrap_err().to_string();
        assert!(e.contains("watchdog") && e.contains("4102"), "{e}");
    }
}
