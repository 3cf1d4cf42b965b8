//! Width-exact leaf: `ok` = the 10-bit symbol is one a DVI 1.0 encoder emits
//! (`reference::dvi_rx::symbol_valid`), as a 1024-bit constant indexed by the
//! symbol — a LUT tree in synthesis, one array read in simulation (rust-hdl's
//! `ROM` writes a 1024-way `case`, which Icarus evaluates slowly).

use crate::reference::dvi_rx::symbol_valid;
use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct SymbolCheck {
    pub sym: Signal<In, Bits<10>>,
    pub ok: Signal<Out, Bit>,
}

impl Logic for SymbolCheck {
    fn update(&mut self) {
        self.ok.next = symbol_valid(self.sym.val().index() as u16);
    }
    fn connect(&mut self) {
        self.ok.connect();
    }
    fn hdl(&self) -> Verilog {
        // hex digits, most significant (symbol 1023..1020) first
        let hex: String = (0..256)
            .rev()
            .map(|n| {
                let nib = (0..4).fold(0u32, |a, b| {
                    a | (symbol_valid((4 * n + b) as u16) as u32) << b
                });
                char::from_digit(nib, 16).unwrap()
            })
            .collect();
        Verilog::Custom(format!(
            "localparam [1023:0] VALID = 1024'h{hex};\nalways @(*) ok = VALID[sym];"
        ))
    }
}
