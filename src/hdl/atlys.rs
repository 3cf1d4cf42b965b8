//! Top level `refocus_atlys` for the Digilent Atlys (XC6SLX45-3CSG324), SPEC §5–6:
//! clocking, built-in test source, refocusing core, the 1140 × 720 refocused frame
//! centred in 1280 × 720 with black borders, three TMDS encoders, four serialised
//! TMDS lanes (blue, green, red, clock) on HDMI out J2, PLL lock on LED 0,
//! slide switches 0–3 choosing the shift at run time.
//!
//! Everything in the pixel-clock domain is [`VideoPipe`], which is simulated on its
//! own (RustHDL and exported Verilog). Its schedule:
//!
//! - two [`VideoTiming`] generators reset together: the display raster, and the
//!   source raster `lead` cycles ahead of it;
//! - the source raster's window `[border, border + W) × [0, H)` drives the test
//!   source's `valid`, so input pixel (i, j) is produced at source position
//!   (border + i, j); the core's output of that pixel appears `TEST_SOURCE_LATENCY +
//!   core_delay` cycles later, which with `lead = TEST_SOURCE_LATENCY + core_delay −
//!   DISPLAY_DELAY` is exactly one cycle after the display raster reaches
//!   (border + i, j), the cycle in which the registered display signals are used;
//! - a mux register puts the core's pixel inside the window and black outside,
//!   and the three encoders (channel 0 = blue with c0 = hsync, c1 = vsync) follow.
//!
//! The core is `crate::hdl::core::RefocusCore` (type [`Core`]); its fixed latency
//! `latency_cycles(h_total)` sets the lead.
//!
//! The core's own `out_valid`/`out_sof` are compared with the display window every
//! cycle; a mismatch sets the sticky `sync_error` (LED 1).

use crate::hdl::clocking::Clocking;
use crate::hdl::core::{self as refocus_core, CoreConfig, RefocusCore};
use crate::hdl::serializer::{TmdsLane, CLOCK_LANE_WORD};
use crate::hdl::test_source::{TestSource, TEST_SOURCE_LATENCY};
use crate::hdl::tmds::{TmdsEncoder, TMDS_LATENCY};
use crate::hdl::video_timing::{VideoTiming, TIMING_BITS};
use crate::reference::clock_plan::{self, ClockPlan};
use crate::reference::test_source::TestSourceConfig;
use crate::reference::video_timing::VideoMode;
use crate::reference::Model;
use rust_hdl::prelude::*;

/// Registers between the display timing generator and the pixel mux.
pub const DISPLAY_DELAY: usize = 1;

/// Everything `refocus_atlys` is generated from.
#[derive(Clone, Debug)]
pub struct AtlysConfig {
    pub mode: VideoMode,
    pub source: TestSourceConfig,
    /// Shifts `a'` selectable with the slide switches (index = switch value).
    pub shifts: Vec<i64>,
    /// Arithmetic model of the refocusing core (SPEC §3).
    pub model: Model,
    pub clock: ClockPlan,
}

impl AtlysConfig {
    /// 720p60, the paper's geometry and model (lut, F = 4), the given shifts,
    /// clocks from 100 MHz.
    pub fn paper(shifts: &[i64]) -> crate::Result<Self> {
        Ok(AtlysConfig {
            mode: VideoMode::CEA_720P60,
            source: TestSourceConfig::default(),
            shifts: shifts.to_vec(),
            model: Model::Lut { frac_bits: 4 },
            clock: clock_plan::plan(100.0, 74.25, &clock_plan::SPARTAN6_M3)?,
        })
    }
    /// Left/right black border of the refocused frame inside the active area.
    pub fn border(&self) -> usize {
        (self.mode.h_active as usize - self.source.width()) / 2
    }
    pub fn validate(&self) -> crate::Result<()> {
        self.source.validate()?;
        if self.source.width() > self.mode.h_active as usize
            || self.source.height() > self.mode.v_active as usize
        {
            return Err(crate::Error::usage(format!(
                "a {} x {} frame does not fit the {} x {} display",
                self.source.width(),
                self.source.height(),
                self.mode.h_active,
                self.mode.v_active
            )));
        }
        if self.shifts.is_empty() || self.shifts.len() > 16 {
            return Err(crate::Error::usage(format!(
                "{} shifts: the switches select among 1 to 16",
                self.shifts.len()
            )));
        }
        // the core's least idle time after each line and frame (SPEC §4)
        let (_, _, t) = refocus_core::plan(&core_config(self))?;
        let line_idle = (self.mode.h_total() as usize) - self.source.width();
        let frame_idle_lines = (self.mode.v_total() as usize) - self.source.height();
        if t.min_line_idle > line_idle || t.min_frame_idle_lines > frame_idle_lines {
            return Err(crate::Error::DoesNotFit(format!(
                "the core needs {} idle cycles per line and {} idle lines per frame; \
                 the {} x {} raster gives {line_idle} and {frame_idle_lines}",
                t.min_line_idle,
                t.min_frame_idle_lines,
                self.mode.h_total(),
                self.mode.v_total()
            )));
        }
        Ok(())
    }
}

/// The refocusing core the top level uses (RGB: 24-bit pixels).
pub type Core = RefocusCore<24>;

/// The core's configuration for the top level's geometry, shifts and model.
pub fn core_config(cfg: &AtlysConfig) -> CoreConfig {
    CoreConfig {
        m: cfg.source.m,
        lenses: (cfg.source.n_s, cfg.source.n_t),
        channels: 3,
        shifts: cfg.shifts.clone(),
        model: cfg.model,
        interp: Default::default(),
    }
}

/// The core's latency as the top level schedules it: `RefocusCore::latency_cycles`
/// at the display's line period. The whole schedule (`lead`) is verified cycle by
/// cycle in `tests/hdmi.rs` (`video_pipe_*`): any other value raises `sync_error`
/// and shifts the picture.
///
/// `latency_cycles` counts from the clock edge that samples `in_*` to the edge
/// after which `out_*` shows the pixel; the source's registered outputs are
/// sampled one edge after they appear, hence the `+ 1`.
pub fn core_delay(core: &Core, line_period: usize) -> usize {
    core.latency_cycles(line_period) + 1
}

fn make_core(cfg: &AtlysConfig) -> crate::Result<Core> {
    Core::new(&core_config(cfg))
}

/// The pixel-clock domain of the top level.
#[derive(LogicBlock)]
pub struct VideoPipe {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    /// Slide switches (asynchronous; synchronised here).
    pub sw: Signal<In, Bits<4>>,
    pub tmds0: Signal<Out, Bits<10>>,
    pub tmds1: Signal<Out, Bits<10>>,
    pub tmds2: Signal<Out, Bits<10>>,
    /// Sticky: the core's output did not line up with the display window.
    pub sync_error: Signal<Out, Bit>,
    /// The shift index in use (synchronised, clamped switches).
    pub shift_index: Signal<Out, Bits<4>>,
    src_timing: VideoTiming,
    disp_timing: VideoTiming,
    pub source: TestSource,
    pub core: Core,
    enc0: TmdsEncoder,
    enc1: TmdsEncoder,
    enc2: TmdsEncoder,
    sw1: DFF<Bits<4>>,
    sw2: DFF<Bits<4>>,
    sel: DFF<Bits<4>>,
    de_d: DFF<Bit>,
    hs_d: DFF<Bit>,
    vs_d: DFF<Bit>,
    win_d: DFF<Bit>,
    sof_d: DFF<Bit>,
    de_m: DFF<Bit>,
    ctrl_m: DFF<Bits<2>>,
    pix_m: DFF<Bits<24>>,
    err: DFF<Bit>,
    armed_src: DFF<Bit>,
    armed: DFF<Bit>,
    ctrl_c: Signal<Local, Bits<2>>,
    x_lo: Constant<Bits<TIMING_BITS>>,
    x_hi: Constant<Bits<TIMING_BITS>>,
    y_hi: Constant<Bits<TIMING_BITS>>,
    zero_t: Constant<Bits<TIMING_BITS>>,
    last_sel: Constant<Bits<4>>,
    black: Constant<Bits<24>>,
    zero2: Constant<Bits<2>>,
    _lead: usize,
}

impl VideoPipe {
    pub fn new(cfg: &AtlysConfig) -> crate::Result<Self> {
        cfg.validate()?;
        let core = make_core(cfg)?;
        let line = cfg.mode.h_total() as usize;
        let lead = TEST_SOURCE_LATENCY + core_delay(&core, line) - DISPLAY_DELAY;
        if lead as u64 >= cfg.mode.frame_cycles() {
            return Err(crate::Error::usage("core latency longer than a frame"));
        }
        let c = |v: usize| Constant::new((v as u64).into());
        let b = cfg.border();
        Ok(VideoPipe {
            clock: Default::default(),
            reset: Default::default(),
            sw: Default::default(),
            tmds0: Default::default(),
            tmds1: Default::default(),
            tmds2: Default::default(),
            sync_error: Default::default(),
            shift_index: Default::default(),
            src_timing: VideoTiming::new(&cfg.mode, lead as u64)?,
            disp_timing: VideoTiming::new(&cfg.mode, 0)?,
            source: TestSource::new(&cfg.source)?,
            core,
            enc0: Default::default(),
            enc1: Default::default(),
            enc2: Default::default(),
            sw1: Default::default(),
            sw2: Default::default(),
            sel: Default::default(),
            de_d: Default::default(),
            hs_d: Default::default(),
            vs_d: Default::default(),
            win_d: Default::default(),
            sof_d: Default::default(),
            de_m: Default::default(),
            ctrl_m: Default::default(),
            pix_m: Default::default(),
            err: Default::default(),
            armed_src: Default::default(),
            armed: Default::default(),
            ctrl_c: Default::default(),
            x_lo: c(b),
            x_hi: c(b + cfg.source.width()),
            y_hi: c(cfg.source.height()),
            zero_t: c(0),
            last_sel: Constant::new(((cfg.shifts.len() - 1) as u64).into()),
            black: Constant::new(0.into()),
            zero2: Constant::new(0.into()),
            _lead: lead,
        })
    }
    /// Cycles the source raster runs ahead of the display raster.
    pub fn lead(&self) -> usize {
        self._lead
    }
    /// Cycles from the display raster position to the TMDS word on `tmds*`.
    pub fn tmds_delay() -> usize {
        DISPLAY_DELAY + 1 + TMDS_LATENCY
    }
}

impl Logic for VideoPipe {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, sw1, sw2, sel, de_d, hs_d, vs_d, win_d, sof_d, de_m, ctrl_m, pix_m, err,
            armed_src, armed
        );
        clock!(
            self,
            clock,
            src_timing,
            disp_timing,
            source,
            core,
            enc0,
            enc1,
            enc2
        );
        self.src_timing.reset.next = self.reset.val();
        self.disp_timing.reset.next = self.reset.val();
        // switches: two-flop synchroniser, clamp to the generated list
        self.sw1.d.next = self.sw.val();
        self.sw2.d.next = self.sw1.q.val();
        if self.sw2.q.val() > self.last_sel.val() {
            self.sel.d.next = self.last_sel.val();
        } else {
            self.sel.d.next = self.sw2.q.val();
        }
        self.shift_index.next = self.sel.q.val();
        // source raster -> test source -> core
        self.source.reset.next = self.reset.val();
        self.source.frame_reset.next = (self.src_timing.x.val() == self.zero_t.val())
            & (self.src_timing.y.val() == self.zero_t.val());
        // whole frames only: nothing reaches the core before the source raster's
        // first (0, 0) after reset (the reset position is `lead` cycles into a frame)
        self.source.valid.next = (self.src_timing.x.val() >= self.x_lo.val())
            & (self.src_timing.x.val() < self.x_hi.val())
            & (self.src_timing.y.val() < self.y_hi.val())
            & (self.armed_src.q.val() | self.source.frame_reset.val());
        self.core.reset.next = self.reset.val();
        self.core.in_valid.next = self.source.out_valid.val();
        self.core.in_sof.next = self.source.out_sof.val();
        self.core.in_data.next = self.source.out_data.val();
        self.core.shift_sel.next = self.sel.q.val();
        // display raster, registered once (DISPLAY_DELAY)
        self.de_d.d.next = self.disp_timing.de.val();
        self.hs_d.d.next = self.disp_timing.hsync.val();
        self.vs_d.d.next = self.disp_timing.vsync.val();
        self.win_d.d.next = (self.disp_timing.x.val() >= self.x_lo.val())
            & (self.disp_timing.x.val() < self.x_hi.val())
            & (self.disp_timing.y.val() < self.y_hi.val());
        self.sof_d.d.next = (self.disp_timing.x.val() == self.x_lo.val())
            & (self.disp_timing.y.val() == self.zero_t.val());
        // pixel mux
        self.de_m.d.next = self.de_d.q.val();
        self.ctrl_c.next = self
            .zero2
            .val()
            .replace_bit(0, self.hs_d.q.val())
            .replace_bit(1, self.vs_d.q.val());
        self.ctrl_m.d.next = self.ctrl_c.val();
        if self.win_d.q.val() {
            self.pix_m.d.next = self.core.out_data.val();
        } else {
            self.pix_m.d.next = self.black.val();
        }
        // alignment check (sticky until reset), armed from the first display frame
        // whose source frame was complete
        self.armed_src.d.next = self.armed_src.q.val() | self.source.frame_reset.val();
        self.armed.d.next = self.armed.q.val()
            | (self.armed_src.q.val()
                & (self.disp_timing.x.val() == self.zero_t.val())
                & (self.disp_timing.y.val() == self.zero_t.val()));
        self.err.d.next = self.err.q.val()
            | (self.armed.q.val()
                & ((self.win_d.q.val() != self.core.out_valid.val())
                    | (self.sof_d.q.val() != self.core.out_sof.val())));
        if self.reset.val() {
            self.err.d.next = false;
            self.armed_src.d.next = false;
            self.armed.d.next = false;
        }
        self.sync_error.next = self.err.q.val();
        // encoders: 0 = blue (+ syncs), 1 = green, 2 = red
        self.enc0.de.next = self.de_m.q.val();
        self.enc1.de.next = self.de_m.q.val();
        self.enc2.de.next = self.de_m.q.val();
        self.enc0.ctrl.next = self.ctrl_m.q.val();
        self.enc1.ctrl.next = self.zero2.val();
        self.enc2.ctrl.next = self.zero2.val();
        self.enc0.data.next = self.pix_m.q.val().get_bits::<8>(0);
        self.enc1.data.next = self.pix_m.q.val().get_bits::<8>(8);
        self.enc2.data.next = self.pix_m.q.val().get_bits::<8>(16);
        self.tmds0.next = self.enc0.tmds.val();
        self.tmds1.next = self.enc1.tmds.val();
        self.tmds2.next = self.enc2.tmds.val();
    }
}

/// Atlys pins (verified against the public Digilent Atlys constraints as used by
/// litex-boards `platforms/digilent_atlys.py`): (port, bit, LOC, IOSTANDARD).
pub const ATLYS_PINS: &[(&str, usize, &str, &str)] = &[
    ("clk100", 0, "L15", "LVCMOS33"),
    ("reset_n", 0, "T15", "LVCMOS33"),
    ("sw", 0, "A10", "LVCMOS33"),
    ("sw", 1, "D14", "LVCMOS33"),
    ("sw", 2, "C14", "LVCMOS33"),
    ("sw", 3, "P15", "LVCMOS33"),
    ("led_locked", 0, "U18", "LVCMOS33"),
    ("led_sync_error", 0, "M14", "LVCMOS33"),
    ("led_shift", 0, "N14", "LVCMOS33"),
    ("led_shift", 1, "L14", "LVCMOS33"),
    ("led_shift", 2, "M13", "LVCMOS33"),
    ("led_shift", 3, "D4", "LVCMOS33"),
    ("hdmi_clk_p", 0, "B6", "TMDS_33"),
    ("hdmi_clk_n", 0, "A6", "TMDS_33"),
    ("hdmi_d0_p", 0, "D8", "TMDS_33"),
    ("hdmi_d0_n", 0, "C8", "TMDS_33"),
    ("hdmi_d1_p", 0, "C7", "TMDS_33"),
    ("hdmi_d1_n", 0, "A7", "TMDS_33"),
    ("hdmi_d2_p", 0, "B8", "TMDS_33"),
    ("hdmi_d2_n", 0, "A8", "TMDS_33"),
];

/// The Atlys top level.
#[derive(LogicBlock)]
pub struct RefocusAtlys {
    pub clk100: Signal<In, Clock>,
    pub reset_n: Signal<In, Bit>,
    pub sw: Signal<In, Bits<4>>,
    pub led_locked: Signal<Out, Bit>,
    pub led_sync_error: Signal<Out, Bit>,
    pub led_shift: Signal<Out, Bits<4>>,
    pub hdmi_clk_p: Signal<Out, Bit>,
    pub hdmi_clk_n: Signal<Out, Bit>,
    pub hdmi_d0_p: Signal<Out, Bit>,
    pub hdmi_d0_n: Signal<Out, Bit>,
    pub hdmi_d1_p: Signal<Out, Bit>,
    pub hdmi_d1_n: Signal<Out, Bit>,
    pub hdmi_d2_p: Signal<Out, Bit>,
    pub hdmi_d2_n: Signal<Out, Bit>,
    pub clocking: Clocking,
    pub video: VideoPipe,
    lane0: TmdsLane,
    lane1: TmdsLane,
    lane2: TmdsLane,
    lane_clk: TmdsLane,
    clk_word: Constant<Bits<10>>,
}

impl RefocusAtlys {
    pub fn new(cfg: &AtlysConfig) -> crate::Result<Self> {
        let mut top = RefocusAtlys {
            clk100: Default::default(),
            reset_n: Default::default(),
            sw: Default::default(),
            led_locked: Default::default(),
            led_sync_error: Default::default(),
            led_shift: Default::default(),
            hdmi_clk_p: Default::default(),
            hdmi_clk_n: Default::default(),
            hdmi_d0_p: Default::default(),
            hdmi_d0_n: Default::default(),
            hdmi_d1_p: Default::default(),
            hdmi_d1_n: Default::default(),
            hdmi_d2_p: Default::default(),
            hdmi_d2_n: Default::default(),
            clocking: Clocking::new(&cfg.clock),
            video: VideoPipe::new(cfg)?,
            lane0: Default::default(),
            lane1: Default::default(),
            lane2: Default::default(),
            lane_clk: Default::default(),
            clk_word: Constant::new((CLOCK_LANE_WORD as u64).into()),
        };
        top.add_pins(cfg);
        Ok(top)
    }

    fn add_pins(&mut self, cfg: &AtlysConfig) {
        for &(name, bit, loc, std) in ATLYS_PINS {
            let sig: &mut dyn PinTarget = match name {
                "clk100" => &mut self.clk100,
                "reset_n" => &mut self.reset_n,
                "sw" => &mut self.sw,
                "led_locked" => &mut self.led_locked,
                "led_sync_error" => &mut self.led_sync_error,
                "led_shift" => &mut self.led_shift,
                "hdmi_clk_p" => &mut self.hdmi_clk_p,
                "hdmi_clk_n" => &mut self.hdmi_clk_n,
                "hdmi_d0_p" => &mut self.hdmi_d0_p,
                "hdmi_d0_n" => &mut self.hdmi_d0_n,
                "hdmi_d1_p" => &mut self.hdmi_d1_p,
                "hdmi_d1_n" => &mut self.hdmi_d1_n,
                "hdmi_d2_p" => &mut self.hdmi_d2_p,
                "hdmi_d2_n" => &mut self.hdmi_d2_n,
                _ => unreachable!("pin table names a port that does not exist: {name}"),
            };
            sig.pin(bit, loc, std);
        }
        self.clk100.add_constraint(PinConstraint {
            index: 0,
            constraint: Constraint::Timing(Timing::Periodic(PeriodicTiming {
                net: "clk100".into(),
                period_nanoseconds: 1000.0 / cfg.clock.input_mhz,
                duty_cycle: 50.0,
            })),
        });
    }
}

/// Adds LOC and IOSTANDARD to one bit of a port.
trait PinTarget {
    fn pin(&mut self, bit: usize, loc: &str, std: &str);
}

impl<D: Direction, T: Synth> PinTarget for Signal<D, T> {
    fn pin(&mut self, bit: usize, loc: &str, std: &str) {
        self.add_location(bit, loc);
        let kind = match std {
            "LVCMOS33" => SignalType::LowVoltageCMOS_3v3,
            other => SignalType::Custom(other.into()),
        };
        self.add_signal_type(bit, kind);
    }
}

impl Logic for RefocusAtlys {
    #[hdl_gen]
    fn update(&mut self) {
        self.clocking.clk100.next = self.clk100.val();
        self.clocking.reset_n.next = self.reset_n.val();
        self.video.clock.next = self.clocking.pclk.val();
        self.video.reset.next = self.clocking.rst_pclk.val();
        self.video.sw.next = self.sw.val();
        // lanes: 0 = blue, 1 = green, 2 = red, clock
        self.lane0.word.next = self.video.tmds0.val();
        self.lane1.word.next = self.video.tmds1.val();
        self.lane2.word.next = self.video.tmds2.val();
        self.lane_clk.word.next = self.clk_word.val();
        self.lane0.pclk.next = self.clocking.pclk.val();
        self.lane1.pclk.next = self.clocking.pclk.val();
        self.lane2.pclk.next = self.clocking.pclk.val();
        self.lane_clk.pclk.next = self.clocking.pclk.val();
        self.lane0.pclk2x.next = self.clocking.pclk2x.val();
        self.lane1.pclk2x.next = self.clocking.pclk2x.val();
        self.lane2.pclk2x.next = self.clocking.pclk2x.val();
        self.lane_clk.pclk2x.next = self.clocking.pclk2x.val();
        self.lane0.ioclk.next = self.clocking.ioclk.val();
        self.lane1.ioclk.next = self.clocking.ioclk.val();
        self.lane2.ioclk.next = self.clocking.ioclk.val();
        self.lane_clk.ioclk.next = self.clocking.ioclk.val();
        self.lane0.strobe.next = self.clocking.strobe.val();
        self.lane1.strobe.next = self.clocking.strobe.val();
        self.lane2.strobe.next = self.clocking.strobe.val();
        self.lane_clk.strobe.next = self.clocking.strobe.val();
        self.lane0.rst.next = self.clocking.rst_pclk2x.val();
        self.lane1.rst.next = self.clocking.rst_pclk2x.val();
        self.lane2.rst.next = self.clocking.rst_pclk2x.val();
        self.lane_clk.rst.next = self.clocking.rst_pclk2x.val();
        self.hdmi_d0_p.next = self.lane0.out_p.val();
        self.hdmi_d0_n.next = self.lane0.out_n.val();
        self.hdmi_d1_p.next = self.lane1.out_p.val();
        self.hdmi_d1_n.next = self.lane1.out_n.val();
        self.hdmi_d2_p.next = self.lane2.out_p.val();
        self.hdmi_d2_n.next = self.lane2.out_n.val();
        self.hdmi_clk_p.next = self.lane_clk.out_p.val();
        self.hdmi_clk_n.next = self.lane_clk.out_n.val();
        self.led_locked.next = self.clocking.locked.val();
        self.led_sync_error.next = self.video.sync_error.val();
        self.led_shift.next = self.video.shift_index.val();
    }
}

/// The refocused frame the top level shows for shift index `sel`: the software
/// reference (`reference::refocus`) of the test source's frame.
pub fn expected_frame(cfg: &AtlysConfig, sel: usize) -> crate::Result<crate::reference::Frame> {
    let shift = cfg.shifts[sel.min(cfg.shifts.len() - 1)];
    crate::reference::refocus(&cfg.source.frame(), cfg.source.m, shift, cfg.model)
}

/// The three TMDS symbols (blue, green, red) the top level must send for display
/// raster position (x, y), from the software models only.
pub fn expected_symbols(
    cfg: &AtlysConfig,
    frame: &crate::reference::Frame,
    enc: &mut [crate::reference::tmds::TmdsEncoder; 3],
    x: u32,
    y: u32,
) -> [u16; 3] {
    let p = cfg.mode.at(x, y);
    let b = cfg.border() as u32;
    let mut rgb = [0u8; 3];
    if p.de && x >= b && x < b + frame.width as u32 && y < frame.height as u32 {
        for (c, v) in rgb.iter_mut().enumerate() {
            *v = frame.get((x - b) as usize, y as usize, c);
        }
    }
    let ctrl0 = ((p.vsync as u8) << 1) | p.hsync as u8;
    [
        enc[0].encode(p.de, ctrl0, rgb[2]),
        enc[1].encode(p.de, 0, rgb[1]),
        enc[2].encode(p.de, 0, rgb[0]),
    ]
}
