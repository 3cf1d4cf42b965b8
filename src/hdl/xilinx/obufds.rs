//! `OBUFDS` differential output buffer, IOSTANDARD TMDS_33 (Atlys HDMI out).
//! Model: `o = i`, `ob = !i`.

use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct Obufds {
    pub i: Signal<In, Bit>,
    pub o: Signal<Out, Bit>,
    pub ob: Signal<Out, Bit>,
}

impl Logic for Obufds {
    fn update(&mut self) {
        self.o.next = self.i.val();
        self.ob.next = !self.i.val();
    }
    fn connect(&mut self) {
        self.o.connect();
        self.ob.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code: r#"OBUFDS #(.IOSTANDARD("TMDS_33")) obufds_inst (.I(i), .O(o), .OB(ob));"#.into(),
            cores: String::new(),
        })
    }
}
