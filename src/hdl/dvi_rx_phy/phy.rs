//! The receiver's serial front end for the three TMDS lanes: [`RxClocking`], and per
//! lane [`LaneCapture`] and [`Gearbox5to10`]. `raw0..2` (lane 0 = blue) are the
//! inputs of `dvi_rx_decoder` (SPEC §10) in the `pclk` domain; `locked` = clocks
//! locked and all three delay loops tracking.

use super::capture::LaneCapture;
use super::clocking::RxClocking;
use super::gearbox::Gearbox5to10;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct DviRxPhy {
    pub clk_p: Signal<In, Bit>,
    pub clk_n: Signal<In, Bit>,
    pub d0_p: Signal<In, Bit>,
    pub d0_n: Signal<In, Bit>,
    pub d1_p: Signal<In, Bit>,
    pub d1_n: Signal<In, Bit>,
    pub d2_p: Signal<In, Bit>,
    pub d2_n: Signal<In, Bit>,
    pub reset: Signal<In, Bit>,
    pub pclk: Signal<Out, Clock>,
    /// The receiver PLL's pixel clock before its BUFG (for a BUFGMUX).
    pub pclk_pll: Signal<Out, Clock>,
    /// Synchronous reset in the `pclk` domain (clocks not locked).
    pub rst_pclk: Signal<Out, Bit>,
    pub raw0: Signal<Out, Bits<10>>,
    pub raw1: Signal<Out, Bits<10>>,
    pub raw2: Signal<Out, Bits<10>>,
    pub locked: Signal<Out, Bit>,
    /// Each lane's delay position (128 = as calibrated), for monitoring.
    pub tap0: Signal<Out, Bits<8>>,
    pub tap1: Signal<Out, Bits<8>>,
    pub tap2: Signal<Out, Bits<8>>,
    pub clocking: RxClocking,
    cap0: LaneCapture,
    cap1: LaneCapture,
    cap2: LaneCapture,
    gb0: Gearbox5to10,
    gb1: Gearbox5to10,
    gb2: Gearbox5to10,
}

impl DviRxPhy {
    pub fn new(pixel_mhz: f64) -> crate::Result<Self> {
        Ok(Self {
            clk_p: Default::default(),
            clk_n: Default::default(),
            d0_p: Default::default(),
            d0_n: Default::default(),
            d1_p: Default::default(),
            d1_n: Default::default(),
            d2_p: Default::default(),
            d2_n: Default::default(),
            reset: Default::default(),
            pclk: Default::default(),
            pclk_pll: Default::default(),
            rst_pclk: Default::default(),
            raw0: Default::default(),
            raw1: Default::default(),
            raw2: Default::default(),
            locked: Default::default(),
            tap0: Default::default(),
            tap1: Default::default(),
            tap2: Default::default(),
            clocking: RxClocking::new(pixel_mhz)?,
            cap0: Default::default(),
            cap1: Default::default(),
            cap2: Default::default(),
            gb0: Default::default(),
            gb1: Default::default(),
            gb2: Default::default(),
        })
    }
}

impl Logic for DviRxPhy {
    #[hdl_gen]
    fn update(&mut self) {
        self.clocking.clk_p.next = self.clk_p.val();
        self.clocking.clk_n.next = self.clk_n.val();
        self.clocking.reset.next = self.reset.val();
        self.pclk.next = self.clocking.pclk.val();
        self.pclk_pll.next = self.clocking.pclk_pll.val();
        self.rst_pclk.next = self.clocking.rst_pclk.val();
        self.cap0.in_p.next = self.d0_p.val();
        self.cap0.in_n.next = self.d0_n.val();
        self.cap1.in_p.next = self.d1_p.val();
        self.cap1.in_n.next = self.d1_n.val();
        self.cap2.in_p.next = self.d2_p.val();
        self.cap2.in_n.next = self.d2_n.val();
        self.cap0.gclk.next = self.clocking.pclk2x.val();
        self.cap1.gclk.next = self.clocking.pclk2x.val();
        self.cap2.gclk.next = self.clocking.pclk2x.val();
        self.cap0.ioclk.next = self.clocking.ioclk.val();
        self.cap1.ioclk.next = self.clocking.ioclk.val();
        self.cap2.ioclk.next = self.clocking.ioclk.val();
        self.cap0.strobe.next = self.clocking.strobe.val();
        self.cap1.strobe.next = self.clocking.strobe.val();
        self.cap2.strobe.next = self.clocking.strobe.val();
        self.cap0.reset.next = self.clocking.rst_pclk2x.val();
        self.cap1.reset.next = self.clocking.rst_pclk2x.val();
        self.cap2.reset.next = self.clocking.rst_pclk2x.val();
        self.gb0.gclk.next = self.clocking.pclk2x.val();
        self.gb1.gclk.next = self.clocking.pclk2x.val();
        self.gb2.gclk.next = self.clocking.pclk2x.val();
        self.gb0.pclk.next = self.clocking.pclk.val();
        self.gb1.pclk.next = self.clocking.pclk.val();
        self.gb2.pclk.next = self.clocking.pclk.val();
        self.gb0.d5.next = self.cap0.q.val();
        self.gb1.d5.next = self.cap1.q.val();
        self.gb2.d5.next = self.cap2.q.val();
        self.raw0.next = self.gb0.word.val();
        self.raw1.next = self.gb1.word.val();
        self.raw2.next = self.gb2.word.val();
        self.tap0.next = self.cap0.tap.val();
        self.tap1.next = self.cap1.tap.val();
        self.tap2.next = self.cap2.tap.val();
        self.locked.next = self.clocking.locked.val()
            & self.cap0.tracking.val()
            & self.cap1.tracking.val()
            & self.cap2.tracking.val();
    }
}
