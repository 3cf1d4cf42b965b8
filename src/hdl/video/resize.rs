//! Width-exact helpers. rust-hdl's `bit_cast` is emitted as `(x) & mask` and
//! its integer literals as 32-bit constants, both of which widen expressions
//! (Verilator `-Wall` WIDTH warnings). These two leaf blocks zero-extend or
//! truncate, and multiply 16 × 16 → 32, with Verilog whose widths match exactly.

use rust_hdl::prelude::*;

/// `out = in` zero-extended or truncated from `A` to `B` bits.
#[derive(LogicBlock, Default)]
pub struct Resize<const A: usize, const B: usize> {
    pub din: Signal<In, Bits<A>>,
    pub dout: Signal<Out, Bits<B>>,
}

impl<const A: usize, const B: usize> Logic for Resize<A, B> {
    fn update(&mut self) {
        self.dout.next = bit_cast::<B, A>(self.din.val());
    }
    fn connect(&mut self) {
        self.dout.connect();
    }
    fn hdl(&self) -> Verilog {
        let rhs = match A.cmp(&B) {
            std::cmp::Ordering::Less => format!("{{{}'d0, din}}", B - A),
            std::cmp::Ordering::Equal => "din".to_string(),
            std::cmp::Ordering::Greater => format!("din[{}:0]", B - 1),
        };
        Verilog::Custom(format!("always @(*) dout = {rhs};"))
    }
}

/// `p = a · b`, 16 × 16 → 32 bits (a DSP48A1 on Spartan-6).
#[derive(LogicBlock, Default)]
pub struct Mul16 {
    pub a: Signal<In, Bits<16>>,
    pub b: Signal<In, Bits<16>>,
    pub p: Signal<Out, Bits<32>>,
}

impl Logic for Mul16 {
    fn update(&mut self) {
        self.p.next = self.a.val() * self.b.val();
    }
    fn connect(&mut self) {
        self.p.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Custom("always @(*) p = {16'd0, a} * {16'd0, b};".into())
    }
}
