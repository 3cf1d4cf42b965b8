//! Width-exact leaf for character sync: the 20-bit window `{hi, lo}` of two raw
//! words and, for each phase p = 1..=10, whether window bits p..p+9 are one of the
//! four control tokens (`hits` bit p − 1). Hand-written Verilog (rust-hdl has no
//! concatenation and its bit updates widen to 32 bits); the Rust model below is
//! checked against it by the exported-Verilog tests.

use crate::reference::tmds::CTRL_TOKENS;
use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct TokenWindow {
    pub lo: Signal<In, Bits<10>>,
    pub hi: Signal<In, Bits<10>>,
    pub win: Signal<Out, Bits<20>>,
    pub hits: Signal<Out, Bits<10>>,
}

impl Logic for TokenWindow {
    fn update(&mut self) {
        let w = self.lo.val().index() as u32 | (self.hi.val().index() as u32) << 10;
        let mut h = 0u64;
        for p in 1..=10 {
            if CTRL_TOKENS.contains(&(((w >> p) & 0x3ff) as u16)) {
                h |= 1 << (p - 1);
            }
        }
        self.win.next = (w as u64).into();
        self.hits.next = h.into();
    }
    fn connect(&mut self) {
        self.win.connect();
        self.hits.connect();
    }
    fn hdl(&self) -> Verilog {
        let mut v = String::from("always @(*) begin\n    win = {hi, lo};\n");
        for p in 1..=10 {
            let cmp: Vec<String> = CTRL_TOKENS
                .iter()
                .map(|t| format!("(win[{}:{p}] == 10'h{t:03x})", p + 9))
                .collect();
            v.push_str(&format!("    hits[{}] = {};\n", p - 1, cmp.join(" | ")));
        }
        v.push_str("end");
        Verilog::Custom(v)
    }
}
