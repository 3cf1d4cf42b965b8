//! The HDMI-input top's pixel-clock domain: **source** = the DVI receiver's
//! pixel half ([`DviRxCore`] on the front end's 10-bit words) with the received
//! raster's position ([`InputRaster`]) → refocusing core → **sink** (the DVI
//! transmitter's pixel half). One clock: the recovered pixel clock drives the
//! decoder, the core and the transmitter, so there is no frame buffer and the
//! display raster is *locked* to the received one.
//!
//! Schedule (as [`VideoPipe`](crate::hdl::video::video_pipe::VideoPipe), with the
//! input raster in place of the source raster): input pixel (i, j) is the
//! received active pixel (x0 + i, y0 + j) (the window centred as on the output),
//! registered once onto the core's input; the sink raster runs `lead =
//! 1 + core latency − SINK_PIXEL_DELAY` cycles behind the input raster. When the
//! input raster shows the position `lead − 1` cycles into its frame and the sink
//! raster is not at its frame's last cycle, the sink is reset (it then shows
//! (0, 0) one cycle later): once after lock, never on a steady input.
//!
//! Fallback, never garbage: the input is *live* from a frame start at which the
//! front end (`rx_ok`) and the decoder are locked and the received raster is the
//! generated mode ([`InputRaster::mode_ok`]); it stops being live in the cycle any
//! of these drops. The display shows the core's pixels inside the window only
//! while the input is live and was live at the start of the display frame
//! (`live_disp`, taken at the display frame's last cycle); otherwise black, with
//! the sink's raster running on. So after a cut the display is black from the
//! cut's detection on, and after a re-lock the refocused picture is back from
//! the display frame of the first live input frame.

use crate::hdl::core::input_raster::InputRaster;
use crate::hdl::dvi_rx::core::DviRxCore;
use crate::hdl::video::dvi_tx::{DviTx, SINK_PIXEL_DELAY, SINK_TMDS_DELAY};
use crate::hdl::video::pipe_config::PipeConfig;
use crate::hdl::video::pipe_core::PipeCore;
use crate::hdl::video::stream::{BusToRgb, Latency, RgbToBus};
use crate::hdl::video::video_timing::TIMING_BITS;
use rust_hdl::prelude::*;

/// Cycles from the decoder's output to the core's input (one register).
pub const HDMI_SOURCE_LATENCY: usize = 1;

#[derive(LogicBlock)]
pub struct HdmiPipe<const DW: usize> {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    /// The serial front end is locked (clocks and delay loops), synchronised.
    pub rx_ok: Signal<In, Bit>,
    pub raw0: Signal<In, Bits<10>>,
    pub raw1: Signal<In, Bits<10>>,
    pub raw2: Signal<In, Bits<10>>,
    /// Shift selection (asynchronous: slide switches; synchronised here).
    pub sw: Signal<In, Bits<4>>,
    pub tmds0: Signal<Out, Bits<10>>,
    pub tmds1: Signal<Out, Bits<10>>,
    pub tmds2: Signal<Out, Bits<10>>,
    /// The input is live: locked, in the generated mode (the input-lock LED).
    pub live: Signal<Out, Bit>,
    /// Sticky: the core's output did not line up with the display window.
    pub sync_error: Signal<Out, Bit>,
    pub shift_index: Signal<Out, Bits<4>>,
    pub rx: DviRxCore,
    pub raster: InputRaster,
    to_bus: RgbToBus<DW>,
    pub core: PipeCore<DW>,
    to_rgb: BusToRgb<DW>,
    pub sink: DviTx,
    sw1: DFF<Bits<4>>,
    sw2: DFF<Bits<4>>,
    sel: DFF<Bits<4>>,
    in_valid: DFF<Bit>,
    in_sof: DFF<Bit>,
    in_rgb: DFF<Bits<24>>,
    live_r: DFF<Bit>,
    live_disp: DFF<Bit>,
    /// The sink raster has been aligned to the live input (at the sync position).
    aligned: DFF<Bit>,
    win_d: DFF<Bit>,
    sof_d: DFF<Bit>,
    err: DFF<Bit>,
    in_ok: Signal<Local, Bit>,
    sync_pos: Signal<Local, Bit>,
    win_in: Signal<Local, Bit>,
    x_lo: Constant<Bits<TIMING_BITS>>,
    x_hi: Constant<Bits<TIMING_BITS>>,
    y_lo: Constant<Bits<TIMING_BITS>>,
    y_hi: Constant<Bits<TIMING_BITS>>,
    x_last: Constant<Bits<TIMING_BITS>>,
    y_last: Constant<Bits<TIMING_BITS>>,
    x_sync: Constant<Bits<TIMING_BITS>>,
    y_sync: Constant<Bits<TIMING_BITS>>,
    last_sel: Constant<Bits<4>>,
    black: Constant<Bits<24>>,
    _lead: usize,
}

impl<const DW: usize> HdmiPipe<DW> {
    pub fn new(cfg: &PipeConfig) -> crate::Result<Self> {
        assert_eq!(DW, 8 * cfg.core.channels, "bus width must be 8 x channels");
        let mode = cfg.video.mode;
        let core = PipeCore::<DW>::new(cfg)?;
        let last_sel = core.selections() - 1;
        let line = mode.h_total() as usize;
        let lead = (HDMI_SOURCE_LATENCY + Latency::latency_cycles(&core, line))
            .checked_sub(SINK_PIXEL_DELAY)
            .filter(|&l| l >= 1)
            .ok_or_else(|| crate::Error::usage("pipeline shorter than the sink's pixel delay"))?;
        let (sx, sy) = mode.advance(lead as u64 - 1);
        if lead as u64 >= mode.frame_cycles() || sy >= mode.v_active {
            return Err(crate::Error::DoesNotFit(format!(
                "{} with --input hdmi: the input-to-display lead ({lead} cycles) must end inside the \
                 active lines of a {} frame ({} lines of {line} cycles); change --lenses or --m",
                cfg.design,
                cfg.video.name,
                mode.v_active
            )));
        }
        let c = |v: usize| Constant::new((v as u64).into());
        let (x0, y0) = cfg.window;
        Ok(HdmiPipe {
            clock: Default::default(),
            reset: Default::default(),
            rx_ok: Default::default(),
            raw0: Default::default(),
            raw1: Default::default(),
            raw2: Default::default(),
            sw: Default::default(),
            tmds0: Default::default(),
            tmds1: Default::default(),
            tmds2: Default::default(),
            live: Default::default(),
            sync_error: Default::default(),
            shift_index: Default::default(),
            rx: Default::default(),
            raster: InputRaster::new(&mode)?,
            to_bus: Default::default(),
            core,
            to_rgb: Default::default(),
            sink: DviTx::new(&mode)?,
            sw1: Default::default(),
            sw2: Default::default(),
            sel: Default::default(),
            in_valid: Default::default(),
            in_sof: Default::default(),
            in_rgb: Default::default(),
            live_r: Default::default(),
            live_disp: Default::default(),
            aligned: Default::default(),
            win_d: Default::default(),
            sof_d: Default::default(),
            err: Default::default(),
            in_ok: Default::default(),
            sync_pos: Default::default(),
            win_in: Default::default(),
            x_lo: c(x0),
            x_hi: c(x0 + cfg.core.width()),
            y_lo: c(y0),
            y_hi: c(y0 + cfg.core.height()),
            x_last: c(mode.h_total() as usize - 1),
            y_last: c(mode.v_total() as usize - 1),
            x_sync: c(sx as usize),
            y_sync: c(sy as usize),
            last_sel: Constant::new((last_sel as u64).into()),
            black: Constant::new(0.into()),
            _lead: lead,
        })
    }
    /// Cycles the sink raster runs behind the received raster (at the decoder's
    /// outputs).
    pub fn lead(&self) -> usize {
        self._lead
    }
    /// Cycles from the display raster position to the TMDS word on `tmds*`.
    pub fn tmds_delay() -> usize {
        SINK_TMDS_DELAY
    }
}

impl<const DW: usize> Logic for HdmiPipe<DW> {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, sw1, sw2, sel, in_valid, in_sof, in_rgb, live_r, live_disp, aligned,
            win_d, sof_d, err
        );
        clock!(self, clock, rx, raster, core, sink);
        // switches: two-flop synchroniser, clamp to the generated list
        self.sw1.d.next = self.sw.val();
        self.sw2.d.next = self.sw1.q.val();
        if self.sw2.q.val() > self.last_sel.val() {
            self.sel.d.next = self.last_sel.val();
        } else {
            self.sel.d.next = self.sw2.q.val();
        }
        self.shift_index.next = self.sel.q.val();
        // receiver -> received raster
        self.rx.reset.next = self.reset.val() | !self.rx_ok.val();
        self.rx.raw0.next = self.raw0.val();
        self.rx.raw1.next = self.raw1.val();
        self.rx.raw2.next = self.raw2.val();
        self.raster.reset.next = self.reset.val() | !self.rx.locked.val();
        self.raster.de.next = self.rx.de.val();
        self.raster.hsync.next = self.rx.hsync.val();
        self.raster.vsync.next = self.rx.vsync.val();
        self.in_ok.next = self.rx_ok.val() & self.rx.locked.val() & self.raster.mode_ok.val();
        // live from a whole frame's start, dropped at once
        if self.raster.frame_start.val() & self.in_ok.val() {
            self.live_r.d.next = true;
        }
        if !self.in_ok.val() | self.reset.val() {
            self.live_r.d.next = false;
        }
        self.live.next = self.live_r.q.val();
        // the input window -> core (one register)
        self.win_in.next = self.rx.de.val()
            & (self.raster.x.val() >= self.x_lo.val())
            & (self.raster.x.val() < self.x_hi.val())
            & (self.raster.y.val() >= self.y_lo.val())
            & (self.raster.y.val() < self.y_hi.val());
        self.in_valid.d.next = self.win_in.val()
            & self.in_ok.val()
            & (self.live_r.q.val() | self.raster.frame_start.val());
        self.in_sof.d.next = self.win_in.val()
            & self.in_ok.val()
            & (self.live_r.q.val() | self.raster.frame_start.val())
            & (self.raster.x.val() == self.x_lo.val())
            & (self.raster.y.val() == self.y_lo.val());
        self.in_rgb.d.next = (bit_cast::<24, 8>(self.rx.red.val()) << 16)
            | (bit_cast::<24, 8>(self.rx.green.val()) << 8)
            | bit_cast::<24, 8>(self.rx.blue.val());
        if self.reset.val() {
            self.in_valid.d.next = false;
            self.in_sof.d.next = false;
        }
        self.to_bus.din.next = self.in_rgb.q.val();
        // the core restarts with each lock: nothing of a cut frame stays in it
        self.core.reset.next = self.reset.val() | !self.live_r.q.val();
        self.core.in_valid.next = self.in_valid.q.val();
        self.core.in_sof.next = self.in_sof.q.val();
        self.core.in_data.next = self.to_bus.dout.val();
        self.core.shift_sel.next = self.sel.q.val();
        // the sink raster follows the received one, `lead` cycles behind
        self.sync_pos.next = self.live_r.q.val()
            & (self.raster.x.val() == self.x_sync.val())
            & (self.raster.y.val() == self.y_sync.val());
        self.sink.reset.next = self.reset.val()
            | (self.sync_pos.val()
                & !((self.sink.raster.x.val() == self.x_last.val())
                    & (self.sink.raster.y.val() == self.y_last.val())));
        if self.sync_pos.val() {
            self.aligned.d.next = true;
        }
        if !self.live_r.q.val() | self.reset.val() {
            self.aligned.d.next = false;
        }
        // display window, registered with the sink's pixel delay
        self.win_d.d.next = (self.sink.raster.x.val() >= self.x_lo.val())
            & (self.sink.raster.x.val() < self.x_hi.val())
            & (self.sink.raster.y.val() >= self.y_lo.val())
            & (self.sink.raster.y.val() < self.y_hi.val());
        self.sof_d.d.next = (self.sink.raster.x.val() == self.x_lo.val())
            & (self.sink.raster.y.val() == self.y_lo.val());
        // at a re-alignment the registered window belongs to the old raster
        if self.sink.reset.val() {
            self.win_d.d.next = false;
            self.sof_d.d.next = false;
        }
        // the display frame shows the input only if it was live at its start
        // and the sink raster already aligned to it (or at the re-alignment,
        // which starts the display frame of the first live input frame): a
        // display frame starting between live and the re-alignment stays black
        if ((self.sink.raster.x.val() == self.x_last.val())
            & (self.sink.raster.y.val() == self.y_last.val()))
            | self.sink.reset.val()
        {
            self.live_disp.d.next = self.live_r.q.val()
                & !self.reset.val()
                & (self.aligned.q.val() | self.sync_pos.val());
        }
        if !self.live_r.q.val() | self.reset.val() {
            self.live_disp.d.next = false;
        }
        self.to_rgb.din.next = self.core.out_data.val();
        if self.win_d.q.val() & self.live_disp.q.val() & self.live_r.q.val() {
            self.sink.pixel.next = self.to_rgb.dout.val();
        } else {
            self.sink.pixel.next = self.black.val();
        }
        // alignment check while the picture is shown (sticky until reset)
        self.err.d.next = self.err.q.val()
            | (self.live_disp.q.val()
                & self.live_r.q.val()
                & ((self.win_d.q.val() != self.core.out_valid.val())
                    | (self.sof_d.q.val() != self.core.out_sof.val())));
        if self.reset.val() {
            self.err.d.next = false;
        }
        self.sync_error.next = self.err.q.val();
        self.tmds0.next = self.sink.tmds0.val();
        self.tmds1.next = self.sink.tmds1.val();
        self.tmds2.next = self.sink.tmds2.val();
    }
}
