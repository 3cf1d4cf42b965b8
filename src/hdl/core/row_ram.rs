//! A simple dual-port row buffer (one write port, one registered read port, one
//! clock) whose depth and stored width are generation-time values, so that Yosys
//! and XST infer exactly the block RAM the plan asks for (RAMB16BWER / RAMB8BWER).
//!
//! Read-first: a read of the address being written returns the old word, in
//! the Rust model and in the Verilog alike. Ports are [`WORD`] bits wide; only the
//! low `bits` are stored (the rest read as zero).

use super::lut_rom::WORD;
use rust_hdl::prelude::*;
use std::collections::HashMap;

#[derive(LogicBlock)]
pub struct RowRam {
    pub clock: Signal<In, Clock>,
    pub read_address: Signal<In, Bits<16>>,
    pub read_data: Signal<Out, Bits<WORD>>,
    pub write_address: Signal<In, Bits<16>>,
    pub write_data: Signal<In, Bits<WORD>>,
    pub write_enable: Signal<In, Bit>,
    _depth: usize,
    _bits: usize,
    _mem: HashMap<u64, u64>,
}

impl RowRam {
    pub fn new(depth: usize, bits: usize) -> Self {
        assert!((1..=1 << 16).contains(&depth) && (1..=WORD).contains(&bits));
        RowRam {
            clock: Default::default(),
            read_address: Default::default(),
            read_data: Default::default(),
            write_address: Default::default(),
            write_data: Default::default(),
            write_enable: Default::default(),
            _depth: depth,
            _bits: bits,
            _mem: HashMap::new(),
        }
    }
}

impl Logic for RowRam {
    fn update(&mut self) {
        if self.clock.pos_edge() {
            let ra = self.read_address.val().to_u64();
            // Never-written words read as 0 here; the cores never use them.
            let v = self._mem.get(&ra).copied().unwrap_or(0);
            self.read_data.next = v.into();
            if self.write_enable.val() {
                let wa = self.write_address.val().to_u64();
                let mask = (1u64 << self._bits) - 1;
                self._mem.insert(wa, self.write_data.val().to_u64() & mask);
            }
        }
    }

    fn connect(&mut self) {
        self.read_data.connect();
    }

    fn hdl(&self) -> Verilog {
        let b = self._bits;
        // Index with exactly clog2(depth) address bits (Verilator -Wall WIDTH).
        let ab = (usize::BITS - (self._depth.max(2) - 1).leading_zeros()) as usize;
        let rd = format!("mem[read_address[{}:0]]", ab - 1);
        let pad = if b < WORD {
            format!("{{{}'d0, {rd}}}", WORD - b)
        } else {
            rd
        };
        Verilog::Custom(format!(
            "\
// {depth} x {b} row buffer, read-first.
reg [{bm1}:0] mem [0:{dm1}];
always @(posedge clock) begin
   read_data <= {pad};
   if (write_enable) begin
      mem[write_address[{abm1}:0]] <= write_data[{bm1}:0];
   end
end
",
            depth = self._depth,
            bm1 = b - 1,
            dm1 = self._depth - 1,
            abm1 = ab - 1,
        ))
    }
}
