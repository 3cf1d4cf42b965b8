//! Clocking of the HDMI-input top (three of the XC6SLX45's four PLLs, with the
//! receiver's own):
//!
//! - **local**: 100 MHz → DCM_CLKGEN → PLL_BASE → the planned pixel clock
//!   (74.25 MHz for 720p60); its BUFG `lclk` runs the EDID's I²C slave (a PC
//!   reads EDID before it sends video) and the clock selection;
//! - **BUFGMUX** (`CLK_SEL_TYPE = "ASYNC"`): I0 = the local pixel clock, I1 =
//!   the receiver PLL's recovered pixel clock; its output `pclk` runs the pixel
//!   domain (decoder, core, transmitter words). `S` goes to the recovered clock
//!   once the receiver (PLL locked, delay loops tracking) has stayed locked for
//!   2^16 local clocks (0.9 ms), and back at once when it unlocks (a stopped
//!   input clock cannot be waited for);
//! - **transmitter**: PLL_BASE ×10 from `pclk` → BUFPLL (I/O clock, strobe) and
//!   a BUFG ×2, as the transmitter's serialisers need.
//!
//! Resets: `rst_pclk` while the local PLL is unlocked and for two clocks after
//! every switch of the mux (a switch may leave a runt pulse); `rst_pclk2x` until
//! the transmitter PLL has locked (it re-locks after each switch); `on_input`
//! (pixel domain) = the mux is on the recovered clock and the receiver locked.

use crate::hdl::dvi_rx_phy::clocking::rx_plan;
use crate::hdl::xilinx::{BufPll, Bufg, Bufgmux, DcmClkgen, PllBase};
use crate::reference::clock_plan::ClockPlan;
use rust_hdl::prelude::*;

/// Local clocks the receiver must stay locked before the mux takes its clock.
pub const SWITCH_HOLD_BITS: usize = 16;

#[derive(LogicBlock)]
pub struct HdmiClocking {
    pub clk100: Signal<In, Clock>,
    pub reset_n: Signal<In, Bit>,
    /// The receiver PLL's pixel clock (unbuffered) and its lock (asynchronous).
    pub rx_pclk: Signal<In, Clock>,
    pub rx_locked: Signal<In, Bit>,
    pub lclk: Signal<Out, Clock>,
    pub rst_lclk: Signal<Out, Bit>,
    pub pclk: Signal<Out, Clock>,
    pub pclk2x: Signal<Out, Clock>,
    pub ioclk: Signal<Out, Clock>,
    pub strobe: Signal<Out, Bit>,
    pub rst_pclk: Signal<Out, Bit>,
    pub rst_pclk2x: Signal<Out, Bit>,
    pub on_input: Signal<Out, Bit>,
    /// Local and transmitter PLLs locked.
    pub locked: Signal<Out, Bit>,
    dcm: DcmClkgen,
    pll_local: PllBase,
    bufg_l: Bufg,
    mux: Bufgmux,
    pll_tx: PllBase,
    bufg_x2: Bufg,
    bufpll: BufPll,
    // local domain
    ll1: DFF<Bit>,
    ll2: DFF<Bit>,
    rl1: DFF<Bit>,
    rl2: DFF<Bit>,
    hold: DFF<Bits<SWITCH_HOLD_BITS>>,
    sel: DFF<Bit>,
    // pixel domain
    pl1: DFF<Bit>,
    pl2: DFF<Bit>,
    ps1: DFF<Bit>,
    ps2: DFF<Bit>,
    ps3: DFF<Bit>,
    pr1: DFF<Bit>,
    pr2: DFF<Bit>,
    // 2x domain
    tl1: DFF<Bit>,
    tl2: DFF<Bit>,
    k_full: Constant<Bits<SWITCH_HOLD_BITS>>,
    k_one: Constant<Bits<SWITCH_HOLD_BITS>>,
    k_zero: Constant<Bits<SWITCH_HOLD_BITS>>,
}

impl HdmiClocking {
    pub fn new(local: &ClockPlan) -> crate::Result<Self> {
        let (m, d) = local.dcm.unwrap_or((2, 2));
        Ok(Self {
            clk100: Default::default(),
            reset_n: Default::default(),
            rx_pclk: Default::default(),
            rx_locked: Default::default(),
            lclk: Default::default(),
            rst_lclk: Default::default(),
            pclk: Default::default(),
            pclk2x: Default::default(),
            ioclk: Default::default(),
            strobe: Default::default(),
            rst_pclk: Default::default(),
            rst_pclk2x: Default::default(),
            on_input: Default::default(),
            locked: Default::default(),
            dcm: DcmClkgen::new(m, d, local.input_mhz),
            pll_local: PllBase::new(local),
            bufg_l: Default::default(),
            mux: Default::default(),
            pll_tx: PllBase::new(&rx_plan(local.pixel_mhz())?),
            bufg_x2: Default::default(),
            bufpll: BufPll::new(5),
            ll1: Default::default(),
            ll2: Default::default(),
            rl1: Default::default(),
            rl2: Default::default(),
            hold: Default::default(),
            sel: Default::default(),
            pl1: Default::default(),
            pl2: Default::default(),
            ps1: Default::default(),
            ps2: Default::default(),
            ps3: Default::default(),
            pr1: Default::default(),
            pr2: Default::default(),
            tl1: Default::default(),
            tl2: Default::default(),
            k_full: Constant::new(((1u64 << SWITCH_HOLD_BITS) - 1).into()),
            k_one: Constant::new(1u64.into()),
            k_zero: Constant::new(0u64.into()),
        })
    }
}

impl Logic for HdmiClocking {
    #[hdl_gen]
    fn update(&mut self) {
        self.dcm.clkin.next = self.clk100.val();
        self.dcm.rst.next = !self.reset_n.val();
        self.pll_local.clkin.next = self.dcm.clkfx.val();
        self.pll_local.rst.next = !self.dcm.locked.val();
        self.bufg_l.i.next = self.pll_local.clkout2.val();
        self.lclk.next = self.bufg_l.o.val();
        self.mux.i0.next = self.pll_local.clkout2.val();
        self.mux.i1.next = self.rx_pclk.val();
        self.mux.s.next = self.sel.q.val();
        self.pclk.next = self.mux.o.val();
        self.pll_tx.clkin.next = self.mux.o.val();
        self.pll_tx.rst.next = !self.pll_local.locked.val();
        self.bufg_x2.i.next = self.pll_tx.clkout1.val();
        self.bufpll.pllin.next = self.pll_tx.clkout0.val();
        self.bufpll.gclk.next = self.bufg_x2.o.val();
        self.bufpll.locked.next = self.pll_tx.locked.val();
        self.pclk2x.next = self.bufg_x2.o.val();
        self.ioclk.next = self.bufpll.ioclk.val();
        self.strobe.next = self.bufpll.serdesstrobe.val();
        self.locked.next = self.pll_local.locked.val() & self.bufpll.lock.val();
        // local domain: reset, receiver lock held for 2^16 clocks -> select
        dff_setup!(self, lclk, ll1, ll2, rl1, rl2, hold, sel);
        self.ll1.d.next = self.pll_local.locked.val();
        self.ll2.d.next = self.ll1.q.val();
        self.rst_lclk.next = !self.ll2.q.val();
        self.rl1.d.next = self.rx_locked.val();
        self.rl2.d.next = self.rl1.q.val();
        if self.hold.q.val() != self.k_full.val() {
            self.hold.d.next = self.hold.q.val() + self.k_one.val();
        }
        self.sel.d.next = self.hold.q.val() == self.k_full.val();
        if !self.rl2.q.val() | !self.ll2.q.val() {
            self.hold.d.next = self.k_zero.val();
            self.sel.d.next = false;
        }
        // pixel domain: reset after local lock and around each switch
        dff_setup!(self, pclk, pl1, pl2, ps1, ps2, ps3, pr1, pr2);
        self.pl1.d.next = self.pll_local.locked.val();
        self.pl2.d.next = self.pl1.q.val();
        self.ps1.d.next = self.sel.q.val();
        self.ps2.d.next = self.ps1.q.val();
        self.ps3.d.next = self.ps2.q.val();
        self.rst_pclk.next = !self.pl2.q.val() | (self.ps2.q.val() != self.ps3.q.val());
        self.pr1.d.next = self.rx_locked.val();
        self.pr2.d.next = self.pr1.q.val();
        self.on_input.next = self.ps3.q.val() & self.pr2.q.val();
        // 2x domain: transmitter serialisers after the transmitter PLL's lock
        dff_setup!(self, pclk2x, tl1, tl2);
        self.tl1.d.next = self.bufpll.lock.val();
        self.tl2.d.next = self.tl1.q.val();
        self.rst_pclk2x.next = !self.tl2.q.val();
    }
}
