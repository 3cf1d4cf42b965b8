//! `BUFG` global clock buffer. Model: `o` follows `i`.

use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct Bufg {
    pub i: Signal<In, Clock>,
    pub o: Signal<Out, Clock>,
}

impl Logic for Bufg {
    fn update(&mut self) {
        self.o.next = self.i.val();
    }
    fn connect(&mut self) {
        self.o.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code: "BUFG bufg_inst (.I(i), .O(o));".into(),
            cores: String::new(),
        })
    }
}
