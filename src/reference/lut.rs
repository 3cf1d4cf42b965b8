//! The "sorted product" table of SPEC §3: `1/m` products with `F` fraction bits.
//!
//! This one function fills both the software model and the hardware ROMs
//! (`hdl::core::lut_rom`), so the two can never disagree about the table itself.

/// Half-up rounding division `floor((2n + d) / (2d))`, for `n ≥ 0`, `d > 0`.
pub fn rdiv(n: u64, d: u64) -> u64 {
    (2 * n + d) / (2 * d)
}

/// `L[x] = rdiv(x · 2^F, m)` for `x` in `0..=255`.
pub fn lut_table(m: usize, frac_bits: u32) -> [u32; 256] {
    let mut t = [0u32; 256];
    for (x, e) in t.iter_mut().enumerate() {
        *e = rdiv((x as u64) << frac_bits, m as u64) as u32;
    }
    t
}

/// One LUT stage's output from the sum of its `m` table entries:
/// `min(255, (Σ L + 2^(F−1)) >> F)`, and for `F = 0` `min(255, Σ L)`.
pub fn lut_stage(sum: u32, frac_bits: u32) -> u8 {
    let v = if frac_bits == 0 {
        sum
    } else {
        (sum + (1 << (frac_bits - 1))) >> frac_bits
    };
    v.min(255) as u8
}

/// Largest `L[x]`, used to size the hardware datapath.
pub fn lut_max(m: usize, frac_bits: u32) -> u32 {
    lut_table(m, frac_bits)[255]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rdiv_rounds_half_up() {
        assert_eq!(rdiv(0, 6), 0);
        assert_eq!(rdiv(2, 6), 0); // 0.333
        assert_eq!(rdiv(3, 6), 1); // 0.5 rounds up
        assert_eq!(rdiv(8, 6), 1); // 1.333
        assert_eq!(rdiv(9, 6), 2); // 1.5
    }

    #[test]
    fn spec_example_m6_f0_saturates() {
        // SPEC §3: with m = 6, F = 0, L[255] = 43 and six of them make 258.
        let t = lut_table(6, 0);
        assert_eq!(t[255], 43);
        assert_eq!(lut_stage(6 * t[255], 0), 255);
    }

    #[test]
    fn table_is_monotonic_and_starts_at_zero() {
        for m in 2..=16 {
            for f in 0..=12 {
                let t = lut_table(m, f);
                assert_eq!(t[0], 0);
                assert!(t.windows(2).all(|w| w[0] <= w[1]));
            }
        }
    }
}
