//! Exact rounded division by `m²` for the `exact` model: `rdiv(S, m²)` as
//! `((S + ⌊m²/2⌋) · R) >> k` with a constant reciprocal `R`, chosen at
//! generation time and proven exact for every `S` in `[0, 255·m²]` by
//! [`Reciprocal::new`] (it checks them all). Two pipeline stages.

use super::lut_rom::WORD;
use crate::error::{Error, Result};
use crate::hdl::video::resize::{Mul16, Resize};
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

/// `rdiv(T, d)` for `T ≤ tmax` with a wider reciprocal, for the linear
/// `exact` model's `d = 4m⁴`: `q = ((T + ⌊d/2⌋)·R) >> k`, `R = ⌈2^k/d⌉`. With
/// `e = R·d − 2^k`, `n·R/2^k = n/d + n·e/(d·2^k)`, so the floor is exact for
/// every `n ≤ nmax` when `e·nmax < 2^k` (the fraction of `n/d` is at most
/// `(d−1)/d`); [`WideDiv::new`] picks the least such `k`. Two pipeline stages,
/// like [`ExactDiv`]; the product is one `24 × 25`-bit multiply.
#[derive(LogicBlock)]
pub struct WideDiv {
    pub clock: Signal<In, Clock>,
    pub sum: Signal<In, Bits<WORD>>,
    pub quotient: Signal<Out, Bits<WORD>>,
    _half: u64,
    _r: u64,
    _k: u32,
    _prod: u64,
    _out: u64,
}

impl WideDiv {
    pub fn new(d: u64, tmax: u64) -> Result<Self> {
        let half = d / 2;
        let nmax = tmax + half;
        if nmax >= 1 << WORD {
            return Err(Error::DoesNotFit(format!(
                "exact sums up to {tmax} do not fit the {WORD}-bit datapath (lower m)"
            )));
        }
        for k in 0..=63u32 {
            let r = (1u64 << k).div_ceil(d);
            let e = r * d - (1u64 << k);
            if (e as u128) * (nmax as u128) < (1u128 << k) {
                if r >= 1 << 25 {
                    break;
                }
                return Ok(WideDiv {
                    clock: Default::default(),
                    sum: Default::default(),
                    quotient: Default::default(),
                    _half: half,
                    _r: r,
                    _k: k,
                    _prod: 0,
                    _out: 0,
                });
            }
        }
        Err(Error::DoesNotFit(format!(
            "no 25-bit reciprocal divides by {d} exactly up to {tmax}"
        )))
    }

    /// The hardware's arithmetic, in software.
    pub fn divide(&self, t: u64) -> u64 {
        ((t + self._half) * self._r) >> self._k
    }
}

impl Logic for WideDiv {
    fn update(&mut self) {
        if self.clock.pos_edge() {
            let n = (self.sum.val().to_u64() + self._half) & ((1 << WORD) - 1);
            self._out = (self._prod >> self._k) & ((1 << WORD) - 1);
            self._prod = n * self._r;
        }
        self.quotient.next = self._out.into();
    }
    fn connect(&mut self) {
        self.quotient.connect();
    }
    fn hdl(&self) -> Verilog {
        let w = WORD;
        let pw = w + 25;
        Verilog::Custom(format!(
            "\
// rdiv(sum, d) = ((sum + {half}) * {r}) >> {k}, exact on the core's range.
wire [{wm1}:0] n = sum + {w}'d{half};
reg [{pm1}:0] prod;
reg [{wm1}:0] q;
wire [{pm1}:0] shifted = prod >> {k};
always @(posedge clock) begin
   prod <= {{25'd0, n}} * {pw}'d{r};
   q <= shifted[{wm1}:0];
end
always @(*) quotient = q;
",
            half = self._half,
            r = self._r,
            k = self._k,
            wm1 = w - 1,
            pm1 = pw - 1,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wide_reciprocal_is_exact_for_linear_exact() {
        for m in 2..=11u64 {
            let d = 4 * m.pow(4);
            let dv = WideDiv::new(d, 255 * d).unwrap();
            // Proven by the bound; checked on every T for small m, sampled above.
            let step = if m <= 6 { 1 } else { 7 };
            for t in (0..=255 * d).step_by(step).chain([255 * d]) {
                assert_eq!(dv.divide(t), rdiv(t, d), "m={m} t={t}");
            }
        }
        assert!(WideDiv::new(4 * 12u64.pow(4), 255 * 4 * 12u64.pow(4)).is_err());
    }

    #[test]
    fn reciprocal_exists_for_every_m() {
        for m in 2..=16 {
            let rc = Reciprocal::new(m).unwrap();
            assert!(rc.r < 1 << 17, "m={m}");
        }
    }
}
