//! How far each integer model can be from `float` (the real mean `S / m²`).
//!
//! # `exact`
//!
//! `O = rdiv(S, m²)` is `S / m²` rounded half up to an integer, so
//! `|O − S/m²| ≤ 1/2` ([`exact_error_bound`]). Since `S/m²` is a multiple of `1/m²`,
//! the error is in `(−1/2, 1/2]`.
//!
//! # `lut` (SPEC §3), derivation of [`lut_error_bound`]
//!
//! Write `q = 2^F` and `ε_L = max_x |L[x] − x·q/m|` for the table
//! `L[x] = rdiv(x·q, m)`, `x ∈ 0..=255`.
//!
//! 1. **Table.** `x·q/m` has a fractional part that is a multiple of `1/m`; half-up
//!    rounding moves it by at most `⌊m/2⌋/m ≤ 1/2` (exactly `1/2` for even `m`,
//!    `(m−1)/(2m)` for odd `m`). When `m` divides `x·q` for every `x` (e.g. `m = 4`,
//!    `F ≥ 2`) the table is exact. `ε_L` is this maximum over the 256 entries,
//!    computed from the table itself, so `ε_L ≤ ⌊m/2⌋/m`.
//! 2. **One stage, before its final rounding.** The stage adds `m` entries, so
//!    `V = Σ_i L[x_i] / q` differs from the true mean `μ = Σ_i x_i / m` by at most
//!    `m·ε_L / q` (in output LSBs).
//! 3. **Final rounding.** For `F ≥ 1`, `(ΣL + q/2) >> F` rounds `V` half up to an
//!    integer: at most `1/2` more. For `F = 0` there is no rounding step (the sum is
//!    already an integer). The `min(255, ·)` only moves a value that is above 255
//!    down towards `μ ≤ 255`, so it never increases the error.
//!    One stage: `e₁ = m·ε_L/q + (F ≥ 1 ? 1/2 : 0)`.
//! 4. **Two stages.** The vertical stage receives the `m` horizontal outputs
//!    `y_g = h_g + d_g`, `|d_g| ≤ e₁`, where `h_g` is the true horizontal mean of row
//!    `g`. Its output `O` is within `e₁` of `mean(y_g)` (step 2–3 again, the inputs
//!    being 8-bit integers), and `mean(y_g)` is within `mean|d_g| ≤ e₁` of
//!    `mean(h_g) = S/m²`: averaging does not shrink a worst case in which every
//!    row errs the same way (a constant image does exactly that). Hence
//!
//! ```text
//!     |O_lut − S/m²| ≤ 2·e₁ = 2·m·ε_L / 2^F + (F ≥ 1 ? 1 : 0)
//!                    ≤ 2·⌊m/2⌋ / 2^F    + (F ≥ 1 ? 1 : 0)
//! ```
//!
//! For the paper's `m = 6` (`ε_L = 1/2` at `F = 0`, `1/3` for `F ≥ 1` because
//! `x·2^F/6 = x·2^(F−1)/3`): `F = 0` → 6, `F = 4` → 1.25, `F = 12` → ≈ 1.001.
//! The bound is conservative: it assumes both final roundings and all table errors
//! line up. Measured (tests/reference.rs, random images): for `m = 6`, `F ≥ 4`,
//! `lut` stays within 1 LSB of the real mean. `F = 0` is coarse: each entry may be
//! half an output LSB off and `m` of them add up (for `m = 6` a constant 3 becomes
//! 6 after one stage, and `m = 7` turns white, 255, into 252).

use super::lut::lut_table;

/// `|exact − float| ≤ 1/2`: one correctly rounded division.
pub fn exact_error_bound() -> f64 {
    0.5
}

/// `max_x |m·L[x] − x·2^F|`, an integer: `m·ε_L`.
fn lut_entry_error_times_m(m: usize, frac_bits: u32) -> u64 {
    lut_table(m, frac_bits)
        .iter()
        .enumerate()
        .map(|(x, &l)| (m as i64 * l as i64 - ((x as i64) << frac_bits)).unsigned_abs())
        .max()
        .unwrap_or(0)
}

/// Largest `|L[x] − x·2^F/m|` over the table: at most `⌊m/2⌋/m ≤ 1/2`.
pub fn lut_entry_error(m: usize, frac_bits: u32) -> f64 {
    lut_entry_error_times_m(m, frac_bits) as f64 / m as f64
}

/// Error bound of one LUT stage against the true mean of its `m` inputs:
/// `m·ε_L/2^F + (F ≥ 1 ? 1/2 : 0)` (computed exactly: `m·ε_L` is an integer).
pub fn lut_stage_error_bound(m: usize, frac_bits: u32) -> f64 {
    let rounding = if frac_bits == 0 { 0.0 } else { 0.5 };
    lut_entry_error_times_m(m, frac_bits) as f64 / (1u64 << frac_bits) as f64 + rounding
}

/// `|lut − float| ≤ lut_error_bound(m, F)` for every image and shift, where
/// `float` is the real `S/m²` (not rounded). See the module documentation for the
/// derivation: `2·m·ε_L/2^F + (F ≥ 1 ? 1 : 0)`, with `ε_L ≤ ⌊m/2⌋/m`.
pub fn lut_error_bound(m: usize, frac_bits: u32) -> f64 {
    2.0 * lut_stage_error_bound(m, frac_bits)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_error_is_at_most_half_floor_m_over_m() {
        for m in 2..=16 {
            for f in 0..=12 {
                let e = lut_entry_error(m, f);
                assert!(e <= (m / 2) as f64 / m as f64 + 1e-12, "m={m} F={f} e={e}");
            }
        }
        // Exact tables: m a power of two not above 2^F.
        assert_eq!(lut_entry_error(4, 2), 0.0);
        assert_eq!(lut_entry_error(16, 4), 0.0);
    }

    #[test]
    fn paper_values() {
        assert_eq!(lut_error_bound(6, 0), 6.0);
        assert_eq!(lut_error_bound(6, 4), 1.25);
    }
}
