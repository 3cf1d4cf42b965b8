//! A master/slave pair of `OSERDES2` at 5:1 SDR (the 5-bit half of a 10-bit TMDS
//! word per 2× pixel clock), cascaded as in Xilinx XAPP495 (`serdes_n_to_1`):
//! slave D1..D4 = d[0..3], master D1 = d[4], master OQ is the serial output; the
//! first bit on the wire is d[0].
//!
//! Model: `d` is captured at each rising edge of `divclk`; at a rising edge of
//! `ioclk` with `ioce` (the BUFPLL strobe) the captured word is loaded and its bit 0
//! driven on `oq`, the next four I/O clocks shift out bits 1..4.

use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct Oserdes2x5 {
    pub ioclk: Signal<In, Clock>,
    pub divclk: Signal<In, Clock>,
    pub ioce: Signal<In, Bit>,
    pub rst: Signal<In, Bit>,
    pub d: Signal<In, Bits<5>>,
    pub oq: Signal<Out, Bit>,
    _dreg: Bits<5>,
    _sh: Bits<5>,
}

impl Logic for Oserdes2x5 {
    fn update(&mut self) {
        if self.ioclk.pos_edge() {
            if self.ioce.val() {
                self.oq.next = self._dreg.get_bit(0);
                self._sh = self._dreg >> 1;
            } else {
                self.oq.next = self._sh.get_bit(0);
                self._sh = self._sh >> 1;
            }
        }
        if self.divclk.pos_edge() {
            self._dreg = self.d.val();
        }
        if self.rst.val() {
            self._dreg = 0.into();
            self._sh = 0.into();
            self.oq.next = false;
        }
    }
    fn connect(&mut self) {
        self.oq.connect();
    }
    fn hdl(&self) -> Verilog {
        let common = r#".DATA_WIDTH(5), .DATA_RATE_OQ("SDR"), .DATA_RATE_OT("SDR"), .OUTPUT_MODE("SINGLE_ENDED")"#;
        Verilog::Wrapper(Wrapper {
            code: format!(
                r#"wire cascade_di, cascade_ti, cascade_do, cascade_to;
OSERDES2 #({common}, .SERDES_MODE("MASTER")) oserdes_m (
    .OQ(oq), .OCE(1'b1), .CLK0(ioclk), .CLK1(1'b0), .IOCE(ioce), .RST(rst), .CLKDIV(divclk),
    .D4(1'b0), .D3(1'b0), .D2(1'b0), .D1(d[4]),
    .TQ(), .T1(1'b0), .T2(1'b0), .T3(1'b0), .T4(1'b0), .TRAIN(1'b0), .TCE(1'b1),
    .SHIFTIN1(1'b1), .SHIFTIN2(1'b1), .SHIFTIN3(cascade_do), .SHIFTIN4(cascade_to),
    .SHIFTOUT1(cascade_di), .SHIFTOUT2(cascade_ti), .SHIFTOUT3(), .SHIFTOUT4());
OSERDES2 #({common}, .SERDES_MODE("SLAVE")) oserdes_s (
    .OQ(), .OCE(1'b1), .CLK0(ioclk), .CLK1(1'b0), .IOCE(ioce), .RST(rst), .CLKDIV(divclk),
    .D4(d[3]), .D3(d[2]), .D2(d[1]), .D1(d[0]),
    .TQ(), .T1(1'b0), .T2(1'b0), .T3(1'b0), .T4(1'b0), .TRAIN(1'b0), .TCE(1'b1),
    .SHIFTIN1(cascade_di), .SHIFTIN2(cascade_ti), .SHIFTIN3(1'b1), .SHIFTIN4(1'b1),
    .SHIFTOUT1(), .SHIFTOUT2(), .SHIFTOUT3(cascade_do), .SHIFTOUT4(cascade_to));"#
            ),
            cores: String::new(),
        })
    }
}
