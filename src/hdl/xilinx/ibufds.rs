//! `IBUFDS` differential input buffer, IOSTANDARD TMDS_33 (Atlys HDMI in).
//! Model: `o = i` (the receiver's P side; `ib` is the complement on the board).
//! Verilog model with X for equal inputs: `testbench/primitives/IBUFDS.v`.

use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct Ibufds {
    pub i: Signal<In, Bit>,
    pub ib: Signal<In, Bit>,
    pub o: Signal<Out, Bit>,
}

impl Logic for Ibufds {
    fn update(&mut self) {
        self.o.next = self.i.val();
    }
    fn connect(&mut self) {
        self.o.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code: r#"IBUFDS #(.DIFF_TERM("FALSE"), .IOSTANDARD("TMDS_33")) ibufds_inst (.I(i), .IB(ib), .O(o));"#
                .into(),
            cores: String::new(),
        })
    }
}
