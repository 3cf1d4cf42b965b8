//! `IOBUF` as an open-drain pad (I²C SDA): the pad is driven low while `pull`,
//! else released (the pull-up is on the board); `o` reads the pad. Model: `o` is
//! low while `pull`, else high (an idle bus; tests drive the slave directly).

use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct IobufOd {
    pub pad: Signal<InOut, Bit>,
    pub pull: Signal<In, Bit>,
    pub o: Signal<Out, Bit>,
}

impl Logic for IobufOd {
    fn update(&mut self) {
        self.o.next = !self.pull.val();
    }
    fn connect(&mut self) {
        self.o.connect();
        self.pad.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code: "IOBUF iobuf_inst (.IO(pad), .I(1'b0), .T(~pull), .O(o));".into(),
            cores: String::new(),
        })
    }
}
