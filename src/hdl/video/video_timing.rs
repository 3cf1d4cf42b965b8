//! Video timing generator (SPEC §5): a RustHDL block whose every timing is a
//! constructor parameter (`VideoMode`, plus a start offset), not a type parameter.
//!
//! Outputs `hsync`, `vsync` (pin levels, polarity applied), `de`, and the counters
//! `x`, `y` (12 bits each), all combinational from the two counter registers, so they
//! describe the same pixel clock. The vertical sync edges coincide with the leading
//! edge of the horizontal sync (CEA-861), exactly as `reference::video_timing`.
//!
//! `reset` (synchronous, active high) loads the counters with the raster position
//! `start` cycles after (0, 0): two generators reset together keep a fixed distance,
//! which is how the top level runs its test source ahead of the display raster.

use crate::reference::video_timing::VideoMode;
use rust_hdl::prelude::*;

/// Width of the `x` and `y` counters.
pub const TIMING_BITS: usize = 12;

#[derive(LogicBlock)]
pub struct VideoTiming {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub hsync: Signal<Out, Bit>,
    pub vsync: Signal<Out, Bit>,
    pub de: Signal<Out, Bit>,
    pub x: Signal<Out, Bits<TIMING_BITS>>,
    pub y: Signal<Out, Bits<TIMING_BITS>>,
    hc: DFF<Bits<TIMING_BITS>>,
    vc: DFF<Bits<TIMING_BITS>>,
    hs_act: Signal<Local, Bit>,
    vs_act: Signal<Local, Bit>,
    h_last: Constant<Bits<TIMING_BITS>>,
    v_last: Constant<Bits<TIMING_BITS>>,
    h_active: Constant<Bits<TIMING_BITS>>,
    v_active: Constant<Bits<TIMING_BITS>>,
    hs_start: Constant<Bits<TIMING_BITS>>,
    hs_end: Constant<Bits<TIMING_BITS>>,
    vs_start: Constant<Bits<TIMING_BITS>>,
    vs_end: Constant<Bits<TIMING_BITS>>,
    h_init: Constant<Bits<TIMING_BITS>>,
    v_init: Constant<Bits<TIMING_BITS>>,
    one: Constant<Bits<TIMING_BITS>>,
    zero: Constant<Bits<TIMING_BITS>>,
    hpol: Constant<Bit>,
    vpol: Constant<Bit>,
}

impl VideoTiming {
    /// A generator for `mode` whose reset position is `start` cycles after (0, 0).
    pub fn new(mode: &VideoMode, start: u64) -> crate::Result<Self> {
        mode.validate(TIMING_BITS as u32)?;
        let c = |v: u32| Constant::new((v as u64).into());
        let (x0, y0) = mode.advance(start);
        Ok(Self {
            clock: Default::default(),
            reset: Default::default(),
            hsync: Default::default(),
            vsync: Default::default(),
            de: Default::default(),
            x: Default::default(),
            y: Default::default(),
            hc: Default::default(),
            vc: Default::default(),
            hs_act: Default::default(),
            vs_act: Default::default(),
            h_last: c(mode.h_total() - 1),
            v_last: c(mode.v_total() - 1),
            h_active: c(mode.h_active),
            v_active: c(mode.v_active),
            hs_start: c(mode.hsync_start()),
            hs_end: c(mode.hsync_end()),
            vs_start: c(mode.vsync_start()),
            vs_end: c(mode.vsync_end()),
            h_init: c(x0),
            v_init: c(y0),
            one: c(1),
            zero: c(0),
            hpol: Constant::new(mode.hsync_pos),
            vpol: Constant::new(mode.vsync_pos),
        })
    }
}

impl Logic for VideoTiming {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, hc, vc);
        if self.hc.q.val() == self.h_last.val() {
            self.hc.d.next = self.zero.val();
            if self.vc.q.val() == self.v_last.val() {
                self.vc.d.next = self.zero.val();
            } else {
                self.vc.d.next = self.vc.q.val() + self.one.val();
            }
        } else {
            self.hc.d.next = self.hc.q.val() + self.one.val();
        }
        if self.reset.val() {
            self.hc.d.next = self.h_init.val();
            self.vc.d.next = self.v_init.val();
        }
        self.hs_act.next =
            (self.hc.q.val() >= self.hs_start.val()) & (self.hc.q.val() < self.hs_end.val());
        self.vs_act.next = ((self.vc.q.val() == self.vs_start.val())
            & (self.hc.q.val() >= self.hs_start.val()))
            | ((self.vc.q.val() > self.vs_start.val()) & (self.vc.q.val() < self.vs_end.val()))
            | ((self.vc.q.val() == self.vs_end.val()) & (self.hc.q.val() < self.hs_start.val()));
        self.hsync.next = self.hs_act.val() ^ !self.hpol.val();
        self.vsync.next = self.vs_act.val() ^ !self.vpol.val();
        self.de.next =
            (self.hc.q.val() < self.h_active.val()) & (self.vc.q.val() < self.v_active.val());
        self.x.next = self.hc.q.val();
        self.y.next = self.vc.q.val();
    }
}
