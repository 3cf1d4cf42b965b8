//! The DVI transmitter's pixel-clock half (the **sink** of a board's stream,
//! SPEC §5): a display [`VideoTiming`] raster shown on `raster`, the pixel for
//! each position taken [`SINK_PIXEL_DELAY`] cycle later on `pixel`, and three
//! TMDS encoders (0 = blue with c0 = hsync, c1 = vsync; 1 = green; 2 = red). The
//! serial half (OSERDES2 lanes in other clock domains) is `hdl::video::dvi_phy`, as in
//! litevideo's split of the video core from its PHY.
//!
//! Schedule: the raster shows position `(x, y)` during cycle `n`; `de` and the
//! syncs are registered once (for the pixel's one cycle of delay), then the pixel
//! and they are registered together into the encoders. `de` is held low during
//! reset, so the encoders leave reset in blanking with a cleared disparity.
//! The symbols for `(x, y)` are on `tmds*` after edge `n + SINK_TMDS_DELAY`.
//!
//! Used by the Atlys top (`hdl::video::video_pipe`) and by the scenes' HDMI stage
//! (`analysis::hdmi_stage`): one display half, not two.

use crate::hdl::video::stream::RasterOut;
use crate::hdl::video::tmds::{TmdsEncoder, TMDS_LATENCY};
use crate::hdl::video::video_timing::VideoTiming;
use crate::reference::video_timing::VideoMode;
use rust_hdl::prelude::*;

/// Cycles after the raster shows a position that its pixel must be on `pixel`
/// (e.g. the read latency of a registered RAM, or the window mux's register).
pub const SINK_PIXEL_DELAY: usize = 1;

/// Clock edges from the one after which the raster shows `(x, y)` (edge `n`)
/// to the one after which its TMDS symbols are on `tmds*`: the `de`/sync
/// register (the pixel's delay), the register feeding the encoders, then the
/// encoder's own latency.
pub const SINK_TMDS_DELAY: usize = SINK_PIXEL_DELAY + 1 + TMDS_LATENCY;

#[derive(LogicBlock)]
pub struct DviTx {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    /// The raster position whose pixel is wanted [`SINK_PIXEL_DELAY`] cycle later.
    pub raster: RasterOut,
    /// RGB (R in the top byte) for the position `raster` showed one cycle ago;
    /// don't care in blanking.
    pub pixel: Signal<In, Bits<24>>,
    pub tmds0: Signal<Out, Bits<10>>,
    pub tmds1: Signal<Out, Bits<10>>,
    pub tmds2: Signal<Out, Bits<10>>,
    timing: VideoTiming,
    de_d: DFF<Bit>,
    ctrl_d: DFF<Bits<2>>,
    de_m: DFF<Bit>,
    ctrl_m: DFF<Bits<2>>,
    pix_m: DFF<Bits<24>>,
    enc0: TmdsEncoder,
    enc1: TmdsEncoder,
    enc2: TmdsEncoder,
    ctrl_c: Signal<Local, Bits<2>>,
    zero2: Constant<Bits<2>>,
}

impl DviTx {
    pub fn new(mode: &VideoMode) -> crate::Result<Self> {
        Ok(DviTx {
            clock: Default::default(),
            reset: Default::default(),
            raster: Default::default(),
            pixel: Default::default(),
            tmds0: Default::default(),
            tmds1: Default::default(),
            tmds2: Default::default(),
            timing: VideoTiming::new(mode, 0)?,
            de_d: Default::default(),
            ctrl_d: Default::default(),
            de_m: Default::default(),
            ctrl_m: Default::default(),
            pix_m: Default::default(),
            enc0: Default::default(),
            enc1: Default::default(),
            enc2: Default::default(),
            ctrl_c: Default::default(),
            zero2: Constant::new(0.into()),
        })
    }
}

impl Logic for DviTx {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, de_d, ctrl_d, de_m, ctrl_m, pix_m);
        clock!(self, clock, timing, enc0, enc1, enc2);
        self.timing.reset.next = self.reset.val();
        self.raster.de.next = self.timing.de.val();
        self.raster.hsync.next = self.timing.hsync.val();
        self.raster.vsync.next = self.timing.vsync.val();
        self.raster.x.next = self.timing.x.val();
        self.raster.y.next = self.timing.y.val();
        // blanking during reset: the encoders' disparity starts from 0
        self.de_d.d.next = self.timing.de.val() & !self.reset.val();
        self.ctrl_c.next = self
            .zero2
            .val()
            .replace_bit(0, self.timing.hsync.val())
            .replace_bit(1, self.timing.vsync.val());
        self.ctrl_d.d.next = self.ctrl_c.val();
        self.de_m.d.next = self.de_d.q.val();
        self.ctrl_m.d.next = self.ctrl_d.q.val();
        self.pix_m.d.next = self.pixel.val();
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
