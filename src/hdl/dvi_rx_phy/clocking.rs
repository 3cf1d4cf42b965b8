//! Receiver clocking (XAPP495 `dvi_decoder`, LiteX S6 `hdmi_in` clocking): the TMDS
//! clock lane through IBUFDS and BUFIO2 into a PLL_BASE ×10 (VCO = 10 × pixel
//! clock), CLKOUT0 ÷1 = bit clock → BUFPLL (I/O clock and SERDES strobe, DIVIDE 5),
//! CLKOUT1 ÷5 = 2× pixel clock and CLKOUT2 ÷10 = pixel clock on BUFGs.
//!
//! `reset` (asynchronous, active high) resets the PLL. The lock (PLL locked and
//! BUFPLL synchronised) releases `rst_pclk2x` / `rst_pclk` through two flip-flops
//! per domain, as in the transmitter's `hdl::video::clocking`. One PLL: the Atlys design
//! with receiver and transmitter uses two of the four.

use crate::hdl::xilinx::{bufio2::Bufio2, ibufds::Ibufds};
use crate::hdl::xilinx::{BufPll, Bufg, PllBase};
use crate::reference::clock_plan::{ClockPlan, SPARTAN6_M3};
use rust_hdl::prelude::*;

/// The receiver PLL's plan for a pixel clock: ×10 with no input divider, checked
/// against the −3 speed grade's VCO and BUFPLL limits.
pub fn rx_plan(pixel_mhz: f64) -> crate::Result<ClockPlan> {
    let plan = ClockPlan {
        input_mhz: pixel_mhz,
        dcm: None,
        divclk: 1,
        mult: 10,
        out_div: 1,
        target_mhz: pixel_mhz,
    };
    let l = &SPARTAN6_M3;
    let vco = plan.vco_mhz();
    if !(l.pll_clkin.0..=l.pll_clkin.1).contains(&pixel_mhz)
        || !(l.pll_vco.0..=l.pll_vco.1).contains(&vco)
        || plan.serial_mhz() > l.bufpll_max
    {
        return Err(crate::Error::DoesNotFit(format!(
            "the HDMI receiver's PLL multiplies the {pixel_mhz} MHz TMDS clock by 10 to \
             {vco} MHz; the XC6SLX45-3 VCO and BUFPLL allow {}..{} MHz, i.e. pixel \
             clocks {}..{} MHz: choose another video mode",
            l.pll_vco.0,
            l.pll_vco.1.min(l.bufpll_max),
            l.pll_vco.0 / 10.0,
            l.pll_vco.1.min(l.bufpll_max) / 10.0
        )));
    }
    Ok(plan)
}

#[derive(LogicBlock)]
pub struct RxClocking {
    pub clk_p: Signal<In, Bit>,
    pub clk_n: Signal<In, Bit>,
    pub reset: Signal<In, Bit>,
    pub pclk: Signal<Out, Clock>,
    /// The PLL's pixel-clock output before its BUFG (for a BUFGMUX).
    pub pclk_pll: Signal<Out, Clock>,
    pub pclk2x: Signal<Out, Clock>,
    pub ioclk: Signal<Out, Clock>,
    pub strobe: Signal<Out, Bit>,
    pub locked: Signal<Out, Bit>,
    pub rst_pclk: Signal<Out, Bit>,
    pub rst_pclk2x: Signal<Out, Bit>,
    ibuf: Ibufds,
    bufio2: Bufio2,
    pll: PllBase,
    bufg_x1: Bufg,
    bufg_x2: Bufg,
    bufpll: BufPll,
    sync1_x1: DFF<Bit>,
    sync2_x1: DFF<Bit>,
    sync1_x2: DFF<Bit>,
    sync2_x2: DFF<Bit>,
}

impl RxClocking {
    pub fn new(pixel_mhz: f64) -> crate::Result<Self> {
        Ok(Self {
            clk_p: Default::default(),
            clk_n: Default::default(),
            reset: Default::default(),
            pclk: Default::default(),
            pclk_pll: Default::default(),
            pclk2x: Default::default(),
            ioclk: Default::default(),
            strobe: Default::default(),
            locked: Default::default(),
            rst_pclk: Default::default(),
            rst_pclk2x: Default::default(),
            ibuf: Default::default(),
            bufio2: Default::default(),
            pll: PllBase::new(&rx_plan(pixel_mhz)?),
            bufg_x1: Default::default(),
            bufg_x2: Default::default(),
            bufpll: BufPll::new(5),
            sync1_x1: Default::default(),
            sync2_x1: Default::default(),
            sync1_x2: Default::default(),
            sync2_x2: Default::default(),
        })
    }
}

impl Logic for RxClocking {
    #[hdl_gen]
    fn update(&mut self) {
        self.ibuf.i.next = self.clk_p.val();
        self.ibuf.ib.next = self.clk_n.val();
        self.bufio2.i.next = self.ibuf.o.val();
        self.pll.clkin.next = self.bufio2.divclk.val();
        self.pll.rst.next = self.reset.val();
        self.bufg_x1.i.next = self.pll.clkout2.val();
        self.bufg_x2.i.next = self.pll.clkout1.val();
        self.bufpll.pllin.next = self.pll.clkout0.val();
        self.bufpll.gclk.next = self.bufg_x2.o.val();
        self.bufpll.locked.next = self.pll.locked.val();
        self.pclk.next = self.bufg_x1.o.val();
        self.pclk_pll.next = self.pll.clkout2.val();
        self.pclk2x.next = self.bufg_x2.o.val();
        self.ioclk.next = self.bufpll.ioclk.val();
        self.strobe.next = self.bufpll.serdesstrobe.val();
        self.locked.next = self.bufpll.lock.val() & self.pll.locked.val();
        self.sync1_x1.clock.next = self.bufg_x1.o.val();
        self.sync2_x1.clock.next = self.bufg_x1.o.val();
        self.sync1_x2.clock.next = self.bufg_x2.o.val();
        self.sync2_x2.clock.next = self.bufg_x2.o.val();
        self.sync1_x1.d.next = self.bufpll.lock.val() & self.pll.locked.val();
        self.sync2_x1.d.next = self.sync1_x1.q.val();
        self.sync1_x2.d.next = self.bufpll.lock.val() & self.pll.locked.val();
        self.sync2_x2.d.next = self.sync1_x2.q.val();
        self.rst_pclk.next = !self.sync2_x1.q.val();
        self.rst_pclk2x.next = !self.sync2_x2.q.val();
    }
}
