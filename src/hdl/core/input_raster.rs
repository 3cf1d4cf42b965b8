//! The received raster's position and mode check, from the decoder's `de`,
//! `hsync`, `vsync` (SPEC §10): the HDMI source's equivalent of the display
//! [`VideoTiming`](crate::hdl::video::video_timing::VideoTiming) counters.
//!
//! - `x` is the cycle offset from the last rising `de` (0 = first active pixel
//!   of a line, through the blanking up to `h_total - 1`), `y` the index of the
//!   active line since the last vsync (0 = first active line); both are
//!   combinational, valid in the cycle the decoder shows the pixel.
//! - `mode_ok` (registered) is high from the end of a whole frame in which every
//!   line had `h_total` cycles and `h_active` of them with `de`, the frame
//!   `v_active` active lines and `v_total` lines (hsync leading edges) between
//!   vsync leading edges — exactly the mode the top was generated for. One bad
//!   line or frame, or `locked` low, drops it at once; a `de` held past
//!   `h_active` (a dead link decodes as data) is a bad line in that cycle.
//! - `frame_start` pulses at the first active pixel of a frame.

use crate::hdl::video::video_timing::TIMING_BITS;
use crate::reference::video_timing::VideoMode;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct InputRaster {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset (also: the decoder is not locked).
    pub reset: Signal<In, Bit>,
    pub de: Signal<In, Bit>,
    pub hsync: Signal<In, Bit>,
    pub vsync: Signal<In, Bit>,
    pub x: Signal<Out, Bits<TIMING_BITS>>,
    pub y: Signal<Out, Bits<TIMING_BITS>>,
    pub frame_start: Signal<Out, Bit>,
    pub mode_ok: Signal<Out, Bit>,
    de_p: DFF<Bit>,
    hs_p: DFF<Bit>,
    vs_p: DFF<Bit>,
    hc: DFF<Bits<TIMING_BITS>>,
    ln: DFF<Bits<TIMING_BITS>>,
    yc: DFF<Bits<TIMING_BITS>>,
    hl: DFF<Bits<TIMING_BITS>>,
    seen_vs: DFF<Bit>,
    bad: DFF<Bit>,
    ok: DFF<Bit>,
    rise: Signal<Local, Bit>,
    fall: Signal<Local, Bit>,
    hs_rise: Signal<Local, Bit>,
    vs_rise: Signal<Local, Bit>,
    x_now: Signal<Local, Bits<TIMING_BITS>>,
    hl_now: Signal<Local, Bits<TIMING_BITS>>,
    line_bad: Signal<Local, Bit>,
    frame_bad: Signal<Local, Bit>,
    k_h_last: Constant<Bits<TIMING_BITS>>,
    k_h_active: Constant<Bits<TIMING_BITS>>,
    k_v_active: Constant<Bits<TIMING_BITS>>,
    k_v_total: Constant<Bits<TIMING_BITS>>,
    k_max: Constant<Bits<TIMING_BITS>>,
    k_zero: Constant<Bits<TIMING_BITS>>,
    k_one: Constant<Bits<TIMING_BITS>>,
    hpol: Constant<Bit>,
    vpol: Constant<Bit>,
}

impl InputRaster {
    pub fn new(mode: &VideoMode) -> crate::Result<Self> {
        mode.validate(TIMING_BITS as u32)?;
        let c = |v: u32| Constant::new((v as u64).into());
        Ok(Self {
            clock: Default::default(),
            reset: Default::default(),
            de: Default::default(),
            hsync: Default::default(),
            vsync: Default::default(),
            x: Default::default(),
            y: Default::default(),
            frame_start: Default::default(),
            mode_ok: Default::default(),
            de_p: Default::default(),
            hs_p: Default::default(),
            vs_p: Default::default(),
            hc: Default::default(),
            ln: Default::default(),
            yc: Default::default(),
            hl: Default::default(),
            seen_vs: Default::default(),
            bad: Default::default(),
            ok: Default::default(),
            rise: Default::default(),
            fall: Default::default(),
            hs_rise: Default::default(),
            vs_rise: Default::default(),
            x_now: Default::default(),
            hl_now: Default::default(),
            line_bad: Default::default(),
            frame_bad: Default::default(),
            k_h_last: c(mode.h_total() - 1),
            k_h_active: c(mode.h_active),
            k_v_active: c(mode.v_active),
            k_v_total: c(mode.v_total()),
            k_max: c((1 << TIMING_BITS) - 1),
            k_zero: c(0),
            k_one: c(1),
            hpol: Constant::new(mode.hsync_pos),
            vpol: Constant::new(mode.vsync_pos),
        })
    }
}

impl Logic for InputRaster {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, de_p, hs_p, vs_p, hc, ln, yc, hl, seen_vs, bad, ok);
        self.de_p.d.next = self.de.val();
        // sync levels as "active" (polarity removed)
        self.hs_p.d.next = self.hsync.val() == self.hpol.val();
        self.vs_p.d.next = self.vsync.val() == self.vpol.val();
        self.rise.next = self.de.val() & !self.de_p.q.val();
        self.fall.next = !self.de.val() & self.de_p.q.val();
        self.hs_rise.next = (self.hsync.val() == self.hpol.val()) & !self.hs_p.q.val();
        self.vs_rise.next = (self.vsync.val() == self.vpol.val()) & !self.vs_p.q.val();
        // x: cycles since the rising de (saturating)
        if self.rise.val() {
            self.x_now.next = self.k_zero.val();
        } else if self.hc.q.val() == self.k_max.val() {
            self.x_now.next = self.k_max.val();
        } else {
            self.x_now.next = self.hc.q.val() + self.k_one.val();
        }
        self.hc.d.next = self.x_now.val();
        self.x.next = self.x_now.val();
        // y: active line index since vsync
        self.y.next = self.yc.q.val();
        if self.rise.val() {
            self.y.next = self.ln.q.val();
            self.yc.d.next = self.ln.q.val();
            if self.ln.q.val() != self.k_max.val() {
                self.ln.d.next = self.ln.q.val() + self.k_one.val();
            }
        }
        self.frame_start.next = self.rise.val() & (self.ln.q.val() == self.k_zero.val());
        // line checks: period at each rise after a frame's first, active width at
        // each fall
        self.line_bad.next = (self.rise.val()
            & (self.ln.q.val() != self.k_zero.val())
            & (self.ln.q.val() != self.k_max.val())
            & (self.hc.q.val() != self.k_h_last.val()))
            | (self.fall.val() & (self.x_now.val() != self.k_h_active.val()))
            | (self.de.val() & (self.x_now.val() >= self.k_h_active.val()));
        // lines between vsync leading edges: hsync leading edges, the one at the
        // vsync edge counted in the frame it ends
        self.hl_now.next = self.hl.q.val();
        if self.hs_rise.val() {
            self.hl_now.next = self.hl.q.val() + self.k_one.val();
        }
        if self.hs_rise.val() & (self.hl.q.val() != self.k_max.val()) {
            self.hl.d.next = self.hl.q.val() + self.k_one.val();
        }
        self.frame_bad.next = self.vs_rise.val()
            & ((self.hl_now.val() != self.k_v_total.val())
                | (self.ln.q.val() != self.k_v_active.val()));
        if self.vs_rise.val() {
            self.hl.d.next = self.k_zero.val();
            self.ln.d.next = self.k_zero.val();
            self.seen_vs.d.next = true;
            // a whole frame seen (from a vsync edge) without fault
            self.ok.d.next = self.seen_vs.q.val()
                & !self.bad.q.val()
                & !self.line_bad.val()
                & !self.frame_bad.val();
            self.bad.d.next = false;
        }
        if self.line_bad.val() {
            self.bad.d.next = true;
            self.ok.d.next = false;
        }
        if self.reset.val() {
            self.seen_vs.d.next = false;
            self.bad.d.next = false;
            self.ok.d.next = false;
            self.hl.d.next = self.k_zero.val();
            self.ln.d.next = self.k_max.val();
        }
        self.mode_ok.next = self.ok.q.val();
    }
}
