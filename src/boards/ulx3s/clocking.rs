//! ULX3S clocking (SPEC §12): 25 MHz → one `EHXPLLL`: CLKOP, the fast clock
//! (half the bit rate, `ODDRX1F`), CLKOS2 = CLKOP / 2 (the gearbox, a quarter
//! of the bit rate) and CLKOS = CLKOP / 5 (pixel), settings from
//! [`crate::reference::ecp5_pll`], phase-aligned at the VCO.
//!
//! Reset: PLL lock and the power button `btn[0]` (active low) are synchronised
//! into each domain by two flip-flops whose configuration value is 0, so
//! `rst_*` are high from configuration until two clocks after lock (and button
//! release), and again while the button is held.

use crate::hdl::ecp5::Ehxplll;
use crate::reference::ecp5_pll::Ecp5Plan;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct Ulx3sClocking {
    pub clk_25mhz: Signal<In, Clock>,
    /// `btn[0]`, active low.
    pub reset_n: Signal<In, Bit>,
    pub pclk: Signal<Out, Clock>,
    pub half: Signal<Out, Clock>,
    pub fast: Signal<Out, Clock>,
    pub locked: Signal<Out, Bit>,
    pub rst_pclk: Signal<Out, Bit>,
    pub rst_half: Signal<Out, Bit>,
    pub rst_fast: Signal<Out, Bit>,
    pll: Ehxplll,
    sync1_p: DFF<Bit>,
    sync2_p: DFF<Bit>,
    sync1_h: DFF<Bit>,
    sync2_h: DFF<Bit>,
    sync1_f: DFF<Bit>,
    sync2_f: DFF<Bit>,
}

impl Ulx3sClocking {
    pub fn new(plan: &Ecp5Plan) -> Self {
        Self {
            clk_25mhz: Default::default(),
            reset_n: Default::default(),
            pclk: Default::default(),
            half: Default::default(),
            fast: Default::default(),
            locked: Default::default(),
            rst_pclk: Default::default(),
            rst_half: Default::default(),
            rst_fast: Default::default(),
            pll: Ehxplll::new(plan),
            sync1_p: Default::default(),
            sync2_p: Default::default(),
            sync1_h: Default::default(),
            sync2_h: Default::default(),
            sync1_f: Default::default(),
            sync2_f: Default::default(),
        }
    }
}

impl Logic for Ulx3sClocking {
    #[hdl_gen]
    fn update(&mut self) {
        self.pll.clki.next = self.clk_25mhz.val();
        self.pclk.next = self.pll.clkos.val();
        self.half.next = self.pll.clkos2.val();
        self.fast.next = self.pll.clkop.val();
        self.locked.next = self.pll.lock.val();
        // reset synchronisers (configuration value 0 = in reset)
        self.sync1_p.clock.next = self.pll.clkos.val();
        self.sync2_p.clock.next = self.pll.clkos.val();
        self.sync1_h.clock.next = self.pll.clkos2.val();
        self.sync2_h.clock.next = self.pll.clkos2.val();
        self.sync1_f.clock.next = self.pll.clkop.val();
        self.sync2_f.clock.next = self.pll.clkop.val();
        self.sync1_p.d.next = self.pll.lock.val() & self.reset_n.val();
        self.sync2_p.d.next = self.sync1_p.q.val();
        self.sync1_h.d.next = self.pll.lock.val() & self.reset_n.val();
        self.sync2_h.d.next = self.sync1_h.q.val();
        self.sync1_f.d.next = self.pll.lock.val() & self.reset_n.val();
        self.sync2_f.d.next = self.sync1_f.q.val();
        self.rst_pclk.next = !self.sync2_p.q.val();
        self.rst_half.next = !self.sync2_h.q.val();
        self.rst_fast.next = !self.sync2_f.q.val();
    }
}
