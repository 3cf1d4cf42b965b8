//! Exact rounded division by `m²` for the `exact` model: `rdiv(S, m²)` as
//! `((S + ⌊m²/2⌋) · R) >> k` with a constant reciprocal `R`, chosen at
//! generation time and proven exact for every `S` in `[0, 255·m²]` by
//! [`Reciprocal::new`] (it checks them all). Two pipeline stages.

use super::lut_rom::WORD;
use super::resize::{Mul16, Resize};
use crate::error::{Error, Result};
use crate::reference::lut::rdiv;
use rust_hdl::prelude::*;

/// `R = rhi·2^16 + rlo`, shift `k`, offset `half = ⌊d/2⌋`, for divisor `d = m²`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reciprocal {
    pub d: u64,
    pub half: u64,
    pub r: u64,
    pub k: u32,
}

impl Reciprocal {
    /// Smallest `k` whose `R = ⌈2^k / d⌉` (below 2^17) is exact on the whole range.
    pub fn new(m: usize) -> Result<Self> {
        let d = (m * m) as u64;
        let half = d / 2;
        for k in 0..=40u32 {
            let r = (1u64 << k).div_ceil(d);
            if r >= 1 << 17 {
                break;
            }
            if (0..=255 * d).all(|s| ((s + half) * r) >> k == rdiv(s, d)) {
                return Ok(Reciprocal { d, half, r, k });
            }
        }
        Err(Error::usage(format!(
            "no 17-bit reciprocal is exact for m = {m}"
        )))
    }

    /// The hardware's arithmetic, in software.
    pub fn divide(&self, s: u64) -> u64 {
        ((s + self.half) * self.r) >> self.k
    }
}

#[derive(LogicBlock)]
pub struct ExactDiv {
    pub clock: Signal<In, Clock>,
    pub sum: Signal<In, Bits<WORD>>,
    pub quotient: Signal<Out, Bits<WORD>>,
    n: Signal<Local, Bits<16>>,
    mul: Mul16,
    n32: Resize<16, 32>,
    shifted: Signal<Local, Bits<32>>,
    prod: DFF<Bits<32>>,
    out: DFF<Bits<WORD>>,
    c_zero5: Constant<Bits<5>>,
    c_16: Constant<Bits<5>>,
    c_half: Constant<Bits<16>>,
    c_rlo: Constant<Bits<16>>,
    c_rhi: Constant<Bit>,
    c_k: Constant<Bits<8>>,
}

impl ExactDiv {
    pub fn new(rc: Reciprocal) -> Self {
        ExactDiv {
            clock: Default::default(),
            sum: Default::default(),
            quotient: Default::default(),
            n: Default::default(),
            mul: Default::default(),
            n32: Default::default(),
            shifted: Default::default(),
            prod: Default::default(),
            out: Default::default(),
            c_zero5: Constant::new(0.into()),
            c_16: Constant::new(16.into()),
            c_half: Constant::new(rc.half.into()),
            c_rlo: Constant::new((rc.r & 0xffff).into()),
            c_rhi: Constant::new(rc.r >> 16 != 0),
            c_k: Constant::new((rc.k as u64).into()),
        }
    }
}

impl Logic for ExactDiv {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, prod, out);
        // S ≤ 255·256 and S + ⌊d/2⌋ < 2^16: one 16 × 16 multiply (a DSP48A1).
        self.n.next = self.sum.val().get_bits::<16>(self.c_zero5.val().index()) + self.c_half.val();
        self.mul.a.next = self.n.val();
        self.mul.b.next = self.c_rlo.val();
        self.n32.din.next = self.n.val();
        self.prod.d.next = self.mul.p.val();
        if self.c_rhi.val() {
            self.prod.d.next = self.mul.p.val() + (self.n32.dout.val() << self.c_16.val());
        }
        self.shifted.next = self.prod.q.val() >> self.c_k.val();
        self.out.d.next = self
            .shifted
            .val()
            .get_bits::<WORD>(self.c_zero5.val().index());
        self.quotient.next = self.out.q.val();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reciprocal_exists_for_every_m() {
        for m in 2..=16 {
            let rc = Reciprocal::new(m).unwrap();
            assert!(rc.r < 1 << 17, "m={m}");
        }
    }
}
