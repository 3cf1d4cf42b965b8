//! A board's pixel-clock domain: **source** (the built-in test pattern) →
//! refocusing core → **sink** (the DVI transmitter's pixel half), simulated on
//! its own in rust-hdl and as exported Verilog. Its schedule:
//!
//! - the sink's display raster and a source raster `lead` cycles ahead of it,
//!   reset together (two [`VideoTiming`] counters);
//! - the source raster's window (the input frame centred in the active area)
//!   drives the source's `valid`, so input pixel (i, j) is produced at source
//!   position (x0 + i, y0 + j) and reaches the core's output
//!   `source latency + core latency` cycles later ([`Latency`]); with
//!   `lead = that − SINK_PIXEL_DELAY` it is there exactly when the sink wants the
//!   pixel for display position (x0 + i, y0 + j): the lead is derived from the
//!   parts, not timed by hand;
//! - a register of the display window puts the core's pixel inside it and black
//!   outside; a mono core is shown as gray.
//!
//! The core's own `out_valid`/`out_sof` are compared with the display window every
//! cycle; a mismatch sets the sticky `sync_error` (LED 1 on the Atlys).

use crate::hdl::video::dvi_tx::{DviTx, SINK_PIXEL_DELAY, SINK_TMDS_DELAY};
use crate::hdl::video::pipe_config::PipeConfig;
use crate::hdl::video::pipe_core::PipeCore;
use crate::hdl::video::stream::{BusToRgb, Latency, RgbToBus};
use crate::hdl::video::test_source::TestSource;
use crate::hdl::video::video_timing::{VideoTiming, TIMING_BITS};
use rust_hdl::prelude::*;

/// The pixel-clock domain of a board top; `DW = 8·C` is the core's bus width.
#[derive(LogicBlock)]
pub struct VideoPipe<const DW: usize> {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    /// Shift selection (asynchronous: slide switches; synchronised here).
    pub sw: Signal<In, Bits<4>>,
    pub tmds0: Signal<Out, Bits<10>>,
    pub tmds1: Signal<Out, Bits<10>>,
    pub tmds2: Signal<Out, Bits<10>>,
    /// Sticky: the core's output did not line up with the display window.
    pub sync_error: Signal<Out, Bit>,
    /// The shift index in use (synchronised, clamped switches).
    pub shift_index: Signal<Out, Bits<4>>,
    src_timing: VideoTiming,
    pub source: TestSource,
    to_bus: RgbToBus<DW>,
    pub core: PipeCore<DW>,
    to_rgb: BusToRgb<DW>,
    pub sink: DviTx,
    sw1: DFF<Bits<4>>,
    sw2: DFF<Bits<4>>,
    sel: DFF<Bits<4>>,
    win_d: DFF<Bit>,
    sof_d: DFF<Bit>,
    err: DFF<Bit>,
    armed_src: DFF<Bit>,
    armed: DFF<Bit>,
    x_lo: Constant<Bits<TIMING_BITS>>,
    x_hi: Constant<Bits<TIMING_BITS>>,
    y_lo: Constant<Bits<TIMING_BITS>>,
    y_hi: Constant<Bits<TIMING_BITS>>,
    zero_t: Constant<Bits<TIMING_BITS>>,
    x_last: Constant<Bits<TIMING_BITS>>,
    y_last: Constant<Bits<TIMING_BITS>>,
    last_sel: Constant<Bits<4>>,
    black: Constant<Bits<24>>,
    _lead: usize,
}

impl<const DW: usize> VideoPipe<DW> {
    pub fn new(cfg: &PipeConfig) -> crate::Result<Self> {
        assert_eq!(DW, 8 * cfg.core.channels, "bus width must be 8 x channels");
        let mode = cfg.video.mode;
        let source = TestSource::new(&cfg.source)?;
        let core = PipeCore::<DW>::new(cfg)?;
        let last_sel = core.selections() - 1;
        let line = mode.h_total() as usize;
        let lead = (source.latency_cycles(line) + Latency::latency_cycles(&core, line))
            .checked_sub(SINK_PIXEL_DELAY)
            .ok_or_else(|| crate::Error::usage("pipeline shorter than the sink's pixel delay"))?;
        if lead as u64 >= mode.frame_cycles() {
            return Err(crate::Error::DoesNotFit(format!(
                "{}: the source-to-display lead ({lead} cycles) is longer than a {} frame ({} cycles)",
                cfg.design,
                cfg.video.name,
                mode.frame_cycles()
            )));
        }
        let c = |v: usize| Constant::new((v as u64).into());
        let (x0, y0) = cfg.window;
        Ok(VideoPipe {
            clock: Default::default(),
            reset: Default::default(),
            sw: Default::default(),
            tmds0: Default::default(),
            tmds1: Default::default(),
            tmds2: Default::default(),
            sync_error: Default::default(),
            shift_index: Default::default(),
            src_timing: VideoTiming::new(&mode, lead as u64)?,
            source,
            to_bus: Default::default(),
            core,
            to_rgb: Default::default(),
            sink: DviTx::new(&mode)?,
            sw1: Default::default(),
            sw2: Default::default(),
            sel: Default::default(),
            win_d: Default::default(),
            sof_d: Default::default(),
            err: Default::default(),
            armed_src: Default::default(),
            armed: Default::default(),
            x_lo: c(x0),
            x_hi: c(x0 + cfg.core.width()),
            y_lo: c(y0),
            y_hi: c(y0 + cfg.core.height()),
            zero_t: c(0),
            x_last: c(mode.h_total() as usize - 1),
            y_last: c(mode.v_total() as usize - 1),
            last_sel: Constant::new((last_sel as u64).into()),
            black: Constant::new(0.into()),
            _lead: lead,
        })
    }
    /// Cycles the source raster runs ahead of the display raster.
    pub fn lead(&self) -> usize {
        self._lead
    }
    /// Cycles from the display raster position to the TMDS word on `tmds*`.
    pub fn tmds_delay() -> usize {
        SINK_TMDS_DELAY
    }
}

impl<const DW: usize> Logic for VideoPipe<DW> {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, sw1, sw2, sel, win_d, sof_d, err, armed_src, armed);
        clock!(self, clock, src_timing, source, core, sink);
        self.src_timing.reset.next = self.reset.val();
        self.sink.reset.next = self.reset.val();
        // switches: two-flop synchroniser, clamp to the generated list
        self.sw1.d.next = self.sw.val();
        self.sw2.d.next = self.sw1.q.val();
        if self.sw2.q.val() > self.last_sel.val() {
            self.sel.d.next = self.last_sel.val();
        } else {
            self.sel.d.next = self.sw2.q.val();
        }
        self.shift_index.next = self.sel.q.val();
        // source raster -> source -> core
        self.source.reset.next = self.reset.val();
        // the source restarts in the raster's last cycle, before the frame's first
        // pixel even when the window starts at (0, 0) (as a full-screen input does)
        self.source.frame_reset.next = (self.src_timing.x.val() == self.x_last.val())
            & (self.src_timing.y.val() == self.y_last.val());
        // whole frames only: nothing reaches the core before the source raster's
        // first (0, 0) after reset (the reset position is `lead` cycles into a frame)
        self.source.valid.next = (self.src_timing.x.val() >= self.x_lo.val())
            & (self.src_timing.x.val() < self.x_hi.val())
            & (self.src_timing.y.val() >= self.y_lo.val())
            & (self.src_timing.y.val() < self.y_hi.val())
            & self.armed_src.q.val();
        self.to_bus.din.next = self.source.out.data.val();
        self.core.reset.next = self.reset.val();
        self.core.in_valid.next = self.source.out.valid.val();
        self.core.in_sof.next = self.source.out.sof.val();
        self.core.in_data.next = self.to_bus.dout.val();
        self.core.shift_sel.next = self.sel.q.val();
        // display window, registered with the sink's pixel delay
        self.win_d.d.next = (self.sink.raster.x.val() >= self.x_lo.val())
            & (self.sink.raster.x.val() < self.x_hi.val())
            & (self.sink.raster.y.val() >= self.y_lo.val())
            & (self.sink.raster.y.val() < self.y_hi.val());
        self.sof_d.d.next = (self.sink.raster.x.val() == self.x_lo.val())
            & (self.sink.raster.y.val() == self.y_lo.val());
        self.to_rgb.din.next = self.core.out_data.val();
        if self.win_d.q.val() {
            self.sink.pixel.next = self.to_rgb.dout.val();
        } else {
            self.sink.pixel.next = self.black.val();
        }
        // alignment check (sticky until reset), armed from the first display frame
        // whose source frame was complete
        self.armed_src.d.next = self.armed_src.q.val() | self.source.frame_reset.val();
        self.armed.d.next = self.armed.q.val()
            | (self.armed_src.q.val()
                & (self.sink.raster.x.val() == self.zero_t.val())
                & (self.sink.raster.y.val() == self.zero_t.val()));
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
        self.tmds0.next = self.sink.tmds0.val();
        self.tmds1.next = self.sink.tmds1.val();
        self.tmds2.next = self.sink.tmds2.val();
    }
}
