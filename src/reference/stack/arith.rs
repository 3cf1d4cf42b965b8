//! The integer steps of the fast nearest slices ([`super::slices`]):
//! the final division and the `lut` stages, in forms that vectorise, each
//! verified against the exact rule for every reachable input when the slicer
//! is made (so a wrong constant makes the fast path refuse, not differ).

use crate::reference::lut::rdiv;

/// How a sum becomes an output byte: `⌊x·inv + bias⌋` with `x = mul·s + add`,
/// then clamped to `max` (verified against the exact rule for every reachable `s`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Div {
    mul: f32,
    add: f32,
    inv: f32,
    max: u32,
}

impl Div {
    /// `⌊(mul·s + add)/den⌋` for `s` in `0..=smax`, clamped to `max`, if f32 gets
    /// every one of them right against `want`.
    pub(crate) fn find(
        mul: u32,
        add: u32,
        den: u32,
        max: u32,
        smax: u32,
        want: impl Fn(u32) -> u32,
    ) -> Option<Div> {
        // Exact quotients have a fractional part that is a multiple of 1/den:
        // adding half of that keeps floor away from every rounding error.
        let inv = 1.0 / den as f32;
        let d = Div {
            mul: mul as f32,
            add: add as f32 + 0.5,
            inv,
            max,
        };
        (0..=smax).all(|s| d.apply(s) == want(s)).then_some(d)
    }

    /// `rdiv(s, den)` for `s` in `0..=smax` (`< 2^24`, so every `s` is an exact
    /// f32), clamped to 255, if f32 gets it right. Checked only on both sides
    /// of every step of `rdiv` and at the ends: `apply` is non-decreasing in `s`
    /// (each f32 operation rounds monotonically), as is `rdiv`, so agreeing there
    /// is agreeing on every `s` in between.
    pub(crate) fn find_rdiv(den: u32, smax: u32) -> Option<Div> {
        if smax >= 1 << 24 {
            return None;
        }
        let d = Div {
            mul: 1.0,
            add: (den / 2) as f32 + 0.5,
            inv: 1.0 / den as f32,
            max: 255,
        };
        let want = |s: u32| rdiv(s as u64, den as u64).min(255) as u32;
        let steps = (1..=smax / den + 1)
            .map(|k| k * den - den / 2)
            .filter(|&s| s <= smax)
            .flat_map(|s| [s - 1, s]);
        let mut probes = [0, smax].into_iter().chain(steps);
        probes.all(|s| d.apply(s) == want(s)).then_some(d)
    }

    /// Adding 2^23 makes the f32 round to an integer in its low mantissa bits
    /// (no float → int conversion, so this vectorises); the −½ turns that
    /// rounding into the floor, as the quotient is never within ½/den of a tie.
    #[inline(always)]
    pub(crate) fn apply(self, s: u32) -> u32 {
        let y = (s as f32 * self.mul + self.add) * self.inv - 0.5 + 8_388_608.0;
        (y.to_bits() & 0x007f_ffff).min(self.max)
    }
}

/// `⌊(x + add)/d⌋` as a 16-bit multiply-high and a shift, `((x + add)·mul >> 16) >> sh`
/// (one `vpmulhuw` for 16 lanes), verified for every reachable `x`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Quot {
    add: u16,
    mul: u16,
    sh: u32,
}

impl Quot {
    /// `rdiv(n, d) = ⌊(n + ⌊d/2⌋)/d⌋` for integer `n` (the half is never what
    /// crosses a multiple of `d`), for `n = base(x)`, `x` in `0..=xmax`; `None`
    /// if no 16-bit multiplier is right for all of them.
    pub(crate) fn find(d: u32, xmax: u32, base: impl Fn(u32) -> u32) -> Option<Quot> {
        let add = d / 2;
        if base(xmax) + add > u16::MAX as u32 {
            return None;
        }
        (0..16).find_map(|sh| {
            let mul = (1u64 << (16 + sh)).div_ceil(d as u64);
            let q = Quot {
                add: add as u16,
                mul: u16::try_from(mul).ok()?,
                sh,
            };
            (0..=xmax)
                .all(|x| q.apply(base(x) as u16) as u64 == rdiv(base(x) as u64, d as u64))
                .then_some(q)
        })
    }

    #[inline(always)]
    pub(crate) fn apply(self, x: u16) -> u16 {
        (((x + self.add) as u32 * self.mul as u32) >> 16) as u16 >> self.sh
    }
}

/// [`crate::reference::lut::lut_stage`] in 16 bits (so that it vectorises 16 lanes wide): the views
/// are only made when every sum plus the rounding half fits.
#[inline(always)]
pub(crate) fn stage16(a: u16, frac_bits: u32) -> u16 {
    let half = (1u16 << frac_bits) >> 1;
    ((a + half) >> frac_bits).min(255)
}
