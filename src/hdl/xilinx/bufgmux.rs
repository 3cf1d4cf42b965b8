//! `BUFGMUX` global clock multiplexer, `CLK_SEL_TYPE = "ASYNC"`: it switches at
//! once even when the selected clock has stopped (a pulled HDMI cable), which
//! the synchronous type cannot (it waits for an edge of the current clock); the
//! possible runt pulse at the switch is absorbed by the resets that follow it.
//! Model: `o` follows `i1` while `s`, else `i0`.

use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct Bufgmux {
    pub i0: Signal<In, Clock>,
    pub i1: Signal<In, Clock>,
    pub s: Signal<In, Bit>,
    pub o: Signal<Out, Clock>,
}

impl Logic for Bufgmux {
    fn update(&mut self) {
        self.o.next = if self.s.val() {
            self.i1.val()
        } else {
            self.i0.val()
        };
    }
    fn connect(&mut self) {
        self.o.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code:
                "BUFGMUX #(.CLK_SEL_TYPE(\"ASYNC\")) bufgmux_inst (.I0(i0), .I1(i1), .S(s), .O(o));"
                    .into(),
            cores: String::new(),
        })
    }
}
