//! A fixed delay of `n ≥ 0` clock cycles on a datapath word.

use crate::hdl::core::lut_rom::WORD;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct Delay {
    pub clock: Signal<In, Clock>,
    pub d: Signal<In, Bits<WORD>>,
    pub q: Signal<Out, Bits<WORD>>,
    regs: Vec<DFF<Bits<WORD>>>,
    _n: usize,
    _n1: usize,
}

impl Delay {
    pub fn new(n: usize) -> Self {
        Delay {
            clock: Default::default(),
            d: Default::default(),
            q: Default::default(),
            regs: (0..n).map(|_| DFF::default()).collect(),
            _n: n,
            _n1: n.min(1),
        }
    }
}

impl Logic for Delay {
    #[hdl_gen]
    fn update(&mut self) {
        for i in 0..self._n {
            self.regs[i].clock.next = self.clock.val();
        }
        self.q.next = self.d.val();
        for i in 0..self._n {
            self.q.next = self.regs[i].q.val();
        }
        for i in 0..self._n1 {
            self.regs[i].d.next = self.d.val();
        }
        for i in 1..self._n {
            self.regs[i].d.next = self.regs[i - 1].q.val();
        }
    }
}
