//! Atlys clocking (SPEC §6): 100 MHz oscillator → DCM_CLKGEN → PLL_BASE →
//! BUFG (pixel ×1, ×2) and BUFPLL (serial ×10 I/O clock + SERDES strobe), settings
//! from [`crate::reference::clock_plan`].
//!
//! Reset: the button (`reset_n`, active low) resets the DCM; the PLL is held in
//! reset until the DCM has locked; BUFPLL's LOCK (PLL locked and BUFPLL
//! synchronised) releases the design. That lock is synchronised into each clock
//! domain with two flip-flops whose configuration value is 0, so `rst_pclk` and
//! `rst_pclk2x` are high from configuration until two clocks after lock, and again
//! two clocks after lock is lost (the clocks keep running from the PLL while it
//! re-locks; a lost input clock also stops them, which is then the safe state).
//!
//! When the plan needs no DCM, the DCM_CLKGEN is kept at M = D = 2 (1:1) so the
//! structure is the same for every plan.

use crate::hdl::xilinx::{BufPll, Bufg, DcmClkgen, PllBase};
use crate::reference::clock_plan::ClockPlan;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct Clocking {
    pub clk100: Signal<In, Clock>,
    pub reset_n: Signal<In, Bit>,
    pub pclk: Signal<Out, Clock>,
    pub pclk2x: Signal<Out, Clock>,
    pub ioclk: Signal<Out, Clock>,
    pub strobe: Signal<Out, Bit>,
    pub locked: Signal<Out, Bit>,
    pub rst_pclk: Signal<Out, Bit>,
    pub rst_pclk2x: Signal<Out, Bit>,
    dcm: DcmClkgen,
    pll: PllBase,
    bufg_x1: Bufg,
    bufg_x2: Bufg,
    bufpll: BufPll,
    sync1_x1: DFF<Bit>,
    sync2_x1: DFF<Bit>,
    sync1_x2: DFF<Bit>,
    sync2_x2: DFF<Bit>,
}

impl Clocking {
    pub fn new(plan: &ClockPlan) -> Self {
        let (m, d) = plan.dcm.unwrap_or((2, 2));
        Self {
            clk100: Default::default(),
            reset_n: Default::default(),
            pclk: Default::default(),
            pclk2x: Default::default(),
            ioclk: Default::default(),
            strobe: Default::default(),
            locked: Default::default(),
            rst_pclk: Default::default(),
            rst_pclk2x: Default::default(),
            dcm: DcmClkgen::new(m, d, plan.input_mhz),
            pll: PllBase::new(plan),
            bufg_x1: Default::default(),
            bufg_x2: Default::default(),
            bufpll: BufPll::new(5),
            sync1_x1: Default::default(),
            sync2_x1: Default::default(),
            sync1_x2: Default::default(),
            sync2_x2: Default::default(),
        }
    }
}

impl Logic for Clocking {
    #[hdl_gen]
    fn update(&mut self) {
        self.dcm.clkin.next = self.clk100.val();
        self.dcm.rst.next = !self.reset_n.val();
        self.pll.clkin.next = self.dcm.clkfx.val();
        self.pll.rst.next = !self.dcm.locked.val();
        self.bufg_x1.i.next = self.pll.clkout2.val();
        self.bufg_x2.i.next = self.pll.clkout1.val();
        self.bufpll.pllin.next = self.pll.clkout0.val();
        self.bufpll.gclk.next = self.bufg_x2.o.val();
        self.bufpll.locked.next = self.pll.locked.val();
        self.pclk.next = self.bufg_x1.o.val();
        self.pclk2x.next = self.bufg_x2.o.val();
        self.ioclk.next = self.bufpll.ioclk.val();
        self.strobe.next = self.bufpll.serdesstrobe.val();
        self.locked.next = self.bufpll.lock.val() & self.pll.locked.val();
        // reset synchronisers (configuration value 0 = in reset)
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
