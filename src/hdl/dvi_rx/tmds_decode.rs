//! TMDS symbol decoder (DVI 1.0 §3.3), combinational: the hardware twin of
//! `reference::tmds::decode`. Undo the optional inversion (bit 9), then the
//! XOR/XNOR transition chain (bit 8 = XOR); the four control tokens give `ctl` and
//! their code `c` (bit 1 = c1, bit 0 = c0).

use crate::reference::tmds::CTRL_TOKENS;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct TmdsDecode {
    pub sym: Signal<In, Bits<10>>,
    pub data: Signal<Out, Bits<8>>,
    pub ctl: Signal<Out, Bit>,
    pub c: Signal<Out, Bits<2>>,
    q: Signal<Local, Bits<8>>,
    d: Signal<Local, Bits<8>>,
    k0: Constant<Bits<4>>,
    kff: Constant<Bits<8>>,
    kfe: Constant<Bits<8>>,
    k1: Constant<Bits<8>>,
    kc: Vec<Constant<Bits<2>>>,
    tok: Vec<Constant<Bits<10>>>,
}

impl Default for TmdsDecode {
    fn default() -> Self {
        Self {
            sym: Default::default(),
            data: Default::default(),
            ctl: Default::default(),
            c: Default::default(),
            q: Default::default(),
            d: Default::default(),
            k0: Constant::new(0u64.into()),
            kff: Constant::new(0xffu64.into()),
            kfe: Constant::new(0xfeu64.into()),
            k1: Constant::new(1u64.into()),
            kc: (0..4u64).map(|v| Constant::new(v.into())).collect(),
            tok: CTRL_TOKENS
                .iter()
                .map(|&t| Constant::new((t as u64).into()))
                .collect(),
        }
    }
}

impl Logic for TmdsDecode {
    #[hdl_gen]
    fn update(&mut self) {
        self.q.next = self.sym.val().get_bits::<8>(self.k0.val().index());
        if self.sym.val().get_bit(9) {
            self.q.next = self.sym.val().get_bits::<8>(self.k0.val().index()) ^ self.kff.val();
        }
        // d[i] = q[i] ^ q[i-1] (XOR chain) or its complement (XNOR), d[0] = q[0]
        self.d.next = self.q.val() ^ (self.q.val() << self.k1.val());
        if !self.sym.val().get_bit(8) {
            self.d.next = self.q.val() ^ (self.q.val() << self.k1.val()) ^ self.kfe.val();
        }
        self.data.next = self.d.val();
        self.ctl.next = false;
        self.c.next = self.kc[0].val();
        for t in 0..4 {
            if self.sym.val() == self.tok[t].val() {
                self.ctl.next = true;
                self.c.next = self.kc[t].val();
            }
        }
    }
}
