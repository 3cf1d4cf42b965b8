//! The pipelined 16-input adder tree both FIR stages sum their `m ≤ 16` taps
//! with: four register levels, so no adder chain is longer than one 24-bit add
//! between registers. Unused inputs are tied to zero by the parent (Yosys
//! removes their adders).

use super::lut_rom::WORD;
use rust_hdl::prelude::*;

/// Inputs of the tree (m ≤ 16).
pub const TREE: usize = 16;
/// Register levels (cycles from `x` to `sum`).
pub const TREE_LATENCY: usize = 4;

#[derive(LogicBlock)]
pub struct AdderTree {
    pub clock: Signal<In, Clock>,
    pub x: Vec<Signal<In, Bits<WORD>>>,
    pub sum: Signal<Out, Bits<WORD>>,
    l1: Vec<DFF<Bits<WORD>>>,
    l2: Vec<DFF<Bits<WORD>>>,
    l3: Vec<DFF<Bits<WORD>>>,
    l4: DFF<Bits<WORD>>,
}

impl Default for AdderTree {
    fn default() -> Self {
        let regs = |n: usize| (0..n).map(|_| DFF::default()).collect::<Vec<_>>();
        AdderTree {
            clock: Default::default(),
            x: (0..TREE).map(|_| Default::default()).collect(),
            sum: Default::default(),
            l1: regs(8),
            l2: regs(4),
            l3: regs(2),
            l4: Default::default(),
        }
    }
}

impl Logic for AdderTree {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, l4);
        for i in 0..8 {
            self.l1[i].clock.next = self.clock.val();
            self.l1[i].d.next = self.x[2 * i].val() + self.x[2 * i + 1].val();
        }
        for i in 0..4 {
            self.l2[i].clock.next = self.clock.val();
            self.l2[i].d.next = self.l1[2 * i].q.val() + self.l1[2 * i + 1].q.val();
        }
        for i in 0..2 {
            self.l3[i].clock.next = self.clock.val();
            self.l3[i].d.next = self.l2[2 * i].q.val() + self.l2[2 * i + 1].q.val();
        }
        self.l4.d.next = self.l3[0].q.val() + self.l3[1].q.val();
        self.sum.next = self.l4.q.val();
    }
}
