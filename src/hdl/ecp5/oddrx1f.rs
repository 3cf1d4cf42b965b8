//! `ODDRX1F`: 2:1 DDR output — `d[0]` while `sclk` is high after a rising edge,
//! `d[1]` while it is low, both captured at the rising edge.
//!
//! Model (as `testbench/primitives/ODDRX1F.v`): at a rising edge of `sclk` the
//! word is captured and bit 0 driven on `q`; at the falling edge bit 1. `rst`
//! clears it.

use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct Oddrx1f {
    pub sclk: Signal<In, Clock>,
    pub rst: Signal<In, Bit>,
    pub d: Signal<In, Bits<2>>,
    pub q: Signal<Out, Bit>,
    _word: Bits<2>,
}

impl Logic for Oddrx1f {
    fn update(&mut self) {
        if self.sclk.pos_edge() {
            self._word = self.d.val();
        }
        if self.rst.val() {
            self._word = 0.into();
        }
        self.q.next = self._word.get_bit(if self.sclk.val().clk { 0 } else { 1 });
    }
    fn connect(&mut self) {
        self.q.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code: r#"ODDRX1F #(.GSR("DISABLED")) oddr_inst (
    .SCLK(sclk), .RST(rst), .D0(d[0]), .D1(d[1]), .Q(q));"#
                .into(),
            cores: String::new(),
        })
    }
}
