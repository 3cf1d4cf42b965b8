//! `EHXPLLL` with feedback from CLKOP, configured from an [`Ecp5Plan`]: CLKOP =
//! the `ODDRX1F` clock (half the bit rate), CLKOS2 = CLKOP / 2 (the gearbox's
//! half-rate clock), CLKOS = the pixel clock (CLKOP / 5), all from one VCO; phase 0 (`CPHASE = DIV − 1`, as LUNA's and LiteX's ECP5
//! PLLs set it), no dynamic phase, standby or reset input.
//!
//! Model: RustHDL cannot make new frequencies inside a block, so both outputs
//! follow `clki` (the frequencies are `reference::ecp5_pll`'s business and are
//! checked there and in the Verilog model); `lock` rises after 16 rising edges of
//! `clki`.

use crate::reference::ecp5_pll::Ecp5Plan;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct Ehxplll {
    pub clki: Signal<In, Clock>,
    pub clkop: Signal<Out, Clock>,
    pub clkos: Signal<Out, Clock>,
    pub clkos2: Signal<Out, Clock>,
    pub lock: Signal<Out, Bit>,
    _plan: Ecp5Plan,
    _edges: u32,
}

impl Ehxplll {
    pub fn new(plan: &Ecp5Plan) -> Self {
        Self {
            clki: Default::default(),
            clkop: Default::default(),
            clkos: Default::default(),
            clkos2: Default::default(),
            lock: Default::default(),
            _plan: *plan,
            _edges: 0,
        }
    }
}

impl Logic for Ehxplll {
    fn update(&mut self) {
        self.clkop.next = self.clki.val();
        self.clkos.next = self.clki.val();
        self.clkos2.next = self.clki.val();
        if self.clki.pos_edge() && self._edges < 16 {
            self._edges += 1;
        }
        self.lock.next = self._edges >= 16;
    }
    fn connect(&mut self) {
        self.clkop.connect();
        self.clkos.connect();
        self.clkos2.connect();
        self.lock.connect();
    }
    fn hdl(&self) -> Verilog {
        let p = &self._plan;
        let (op, os, os2) = (p.clkop_div, p.clkos_div(), p.clkos2_div());
        Verilog::Wrapper(Wrapper {
            code: format!(
                r#"wire clkfb;
// PFD {pfd:.4} MHz, VCO {vco:.4} MHz, CLKOP (ODDRX1F) {fast:.4} MHz, CLKOS2 (gearbox) {half:.4} MHz, CLKOS (pixel) {px:.4} MHz ({ppm:+.1} ppm)
(* FREQUENCY_PIN_CLKI="{fin:.6}" *)
(* FREQUENCY_PIN_CLKOP="{fast:.6}" *)
(* FREQUENCY_PIN_CLKOS="{px:.6}" *)
(* FREQUENCY_PIN_CLKOS2="{half:.6}" *)
(* ICP_CURRENT="12" *) (* LPF_RESISTOR="8" *) (* MFG_ENABLE_FILTEROPAMP="1" *) (* MFG_GMCREF_SEL="2" *)
EHXPLLL #(
    .PLLRST_ENA("DISABLED"), .INTFB_WAKE("DISABLED"), .STDBY_ENABLE("DISABLED"),
    .DPHASE_SOURCE("DISABLED"), .OUTDIVIDER_MUXA("DIVA"), .OUTDIVIDER_MUXB("DIVB"),
    .OUTDIVIDER_MUXC("DIVC"), .OUTDIVIDER_MUXD("DIVD"),
    .CLKI_DIV({clki_div}), .CLKFB_DIV({clkfb_div}), .FEEDBK_PATH("CLKOP"),
    .CLKOP_ENABLE("ENABLED"), .CLKOP_DIV({op}), .CLKOP_CPHASE({op1}), .CLKOP_FPHASE(0),
    .CLKOS_ENABLE("ENABLED"), .CLKOS_DIV({os}), .CLKOS_CPHASE({os1}), .CLKOS_FPHASE(0),
    .CLKOS2_ENABLE("ENABLED"), .CLKOS2_DIV({os2}), .CLKOS2_CPHASE({os21}), .CLKOS2_FPHASE(0)
) pll_inst (
    .CLKI(clki), .CLKFB(clkfb), .CLKOP(clkfb), .CLKOS(clkos), .CLKOS2(clkos2), .CLKOS3(),
    .LOCK(lock), .INTLOCK(), .REFCLK(), .CLKINTFB(),
    .RST(1'b0), .STDBY(1'b0), .PHASESEL0(1'b0), .PHASESEL1(1'b0), .PHASEDIR(1'b0),
    .PHASESTEP(1'b0), .PHASELOADREG(1'b0), .PLLWAKESYNC(1'b0),
    .ENCLKOP(1'b0), .ENCLKOS(1'b0), .ENCLKOS2(1'b0), .ENCLKOS3(1'b0));
assign clkop = clkfb;"#,
                pfd = p.pfd_mhz(),
                vco = p.vco_mhz(),
                fast = p.fast_mhz(),
                half = p.half_mhz(),
                px = p.pixel_mhz(),
                ppm = p.ppm(),
                fin = p.input_mhz,
                clki_div = p.clki_div,
                clkfb_div = p.clkfb_div,
                op1 = op - 1,
                os1 = os - 1,
                os21 = os2 - 1,
            ),
            cores: String::new(),
        })
    }
}
