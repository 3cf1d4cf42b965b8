//! `BUFIO2` (DIVIDE 1, bypass): routes the received TMDS clock from its IBUFDS to
//! the PLL's CLKIN, as XAPP495's `dvi_decoder` does. Model: `divclk` follows `i`
//! (IOCLK and SERDESSTROBE of the primitive are unused: the PLL makes the bit clock).

use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct Bufio2 {
    pub i: Signal<In, Bit>,
    pub divclk: Signal<Out, Clock>,
}

impl Logic for Bufio2 {
    fn update(&mut self) {
        self.divclk.next = Clock::from(self.i.val());
    }
    fn connect(&mut self) {
        self.divclk.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code: r#"BUFIO2 #(.DIVIDE(1), .DIVIDE_BYPASS("TRUE"), .I_INVERT("FALSE"), .USE_DOUBLER("FALSE")) bufio2_inst (
    .I(i), .DIVCLK(divclk), .IOCLK(), .SERDESSTROBE());"#
                .into(),
            cores: String::new(),
        })
    }
}
