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
//!
//! # `lut` with `--interp linear` (SPEC §9), derivation of [`linear_lut_error_bound`]
//!
//! Each view now reads two taps, `L_{2m−w}[x₀] + L_w[x₁]`, with
//! `L_w[x] = rdiv(x·w·q, 2m²)`; `w ≡ m − 1 (mod 2)` because `P = 2(k + i·a') − (m−1)`
//! and `2m·j` is even, so for odd `m` `w ∈ {0, 2, …, 2m−2}` and for even `m`
//! `w ∈ {1, 3, …, 2m−1}`.
//!
//! 1. **Tables.** `ε_w = max_x |L_w[x] − x·w·q/(2m²)| ≤ 1/2` (half-up rounding of a
//!    multiple of `1/(2m²)`), computed from the tables as an integer `2m²·ε_w`.
//!    One view's pair errs by at most `ε_pair = max_w (ε_{2m−w} + ε_w)` over the
//!    `w` that occur (`ε_0 = 0`, `ε_{2m} = ε_L` of the nearest table).
//! 2. **One stage.** `V = Σ_i (L_{2m−w_i}[x_{i,0}] + L_{w_i}[x_{i,1}]) / q` is within
//!    `m·ε_pair / q` of the true blend `μ = Σ_i ((2m−w_i)·x_{i,0} + w_i·x_{i,1}) / 2m²`,
//!    a weighted mean of 8-bit samples (`0 ≤ μ ≤ 255`).
//! 3. **Final rounding** as for nearest: `+1/2` for `F ≥ 1`, none for `F = 0`; the
//!    `min(255, ·)` only moves a value above 255 towards `μ ≤ 255`.
//!    `e₁ = m·ε_pair/q + (F ≥ 1 ? 1/2 : 0)`.
//! 4. **Two stages.** The vertical stage blends the 8-bit horizontal outputs
//!    `y = h + d`, `|d| ≤ e₁`, with non-negative weights summing to 1, so its input
//!    error is still at most `e₁`, and it adds its own `e₁`; the blend of the true
//!    `h` is `T / 4m⁴` (the weights are separable). Hence
//!
//! ```text
//!     |O_lut,linear − T/4m⁴| ≤ 2·e₁ = 2·m·ε_pair / 2^F + (F ≥ 1 ? 1 : 0)
//!                            ≤ 2·m / 2^F + (F ≥ 1 ? 1 : 0)      (ε_pair ≤ 1)
//! ```
//!
//! Both tables of a pair may now be off, so the table term is up to twice the
//! nearest one's: `m = 6` gives `F = 0` → 12 (nearest 6), `F = 4` → 5/3 (nearest
//! 1.25), `F = 12` → ≈ 1.0026. Measured errors are far smaller (tests/linear.rs).

use super::linear::linear_lut_table;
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

/// `max_x |2m²·L_w[x] − x·w·2^F|`, an integer: `2m²·ε_w`.
fn linear_entry_error_times_2m2(m: usize, w: u32, frac_bits: u32) -> u64 {
    let d = 2 * (m * m) as i64;
    linear_lut_table(m, w, frac_bits)
        .iter()
        .enumerate()
        .map(|(x, &l)| (d * l as i64 - ((x as i64 * w as i64) << frac_bits)).unsigned_abs())
        .max()
        .unwrap_or(0)
}

/// `2m²·ε_pair`: the worst `ε_{2m−w} + ε_w` over the weights `w ≡ m − 1 (mod 2)`,
/// `0 ≤ w < 2m`, that SPEC §9 produces.
fn linear_pair_error_times_2m2(m: usize, frac_bits: u32) -> u64 {
    let two_m = 2 * m as u32;
    ((m as u32 - 1) % 2..two_m)
        .step_by(2)
        .map(|w| {
            linear_entry_error_times_2m2(m, two_m - w, frac_bits)
                + linear_entry_error_times_2m2(m, w, frac_bits)
        })
        .max()
        .unwrap_or(0)
}

/// Error bound of one linear LUT stage against its true blend:
/// `m·ε_pair/2^F + (F ≥ 1 ? 1/2 : 0)`.
pub fn linear_lut_stage_error_bound(m: usize, frac_bits: u32) -> f64 {
    let rounding = if frac_bits == 0 { 0.0 } else { 0.5 };
    let pair = linear_pair_error_times_2m2(m, frac_bits) as f64 / (2 * m * m) as f64;
    m as f64 * pair / (1u64 << frac_bits) as f64 + rounding
}

/// `|lut − float| ≤ linear_lut_error_bound(m, F)` under `--interp linear` for every
/// image and shift, `float` being the real `T / 4m⁴`. Derivation in the module
/// documentation: `2·m·ε_pair/2^F + (F ≥ 1 ? 1 : 0)`, `ε_pair ≤ 1`.
pub fn linear_lut_error_bound(m: usize, frac_bits: u32) -> f64 {
    2.0 * linear_lut_stage_error_bound(m, frac_bits)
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

    #[test]
    fn linear_bound_within_its_closed_form() {
        for m in 2..=16 {
            for f in 0..=12 {
                let b = linear_lut_error_bound(m, f);
                let rounding = if f == 0 { 0.0 } else { 1.0 };
                let closed = 2.0 * m as f64 / (1u64 << f) as f64 + rounding;
                assert!(b <= closed + 1e-12, "m={m} F={f}: {b} > {closed}");
                // Never below the rounding term, and never below nearest's table
                // term for odd m (w = 0 makes the pair L_{2m} + L_0 = L).
                assert!(b >= rounding);
                if m % 2 == 1 {
                    assert!(b >= lut_error_bound(m, f) - 1e-12, "m={m} F={f}");
                }
            }
        }
    }

    #[test]
    fn linear_paper_value() {
        // m = 6, F = 4: L_w[x] = rdiv(16·x·w, 72) = rdiv(2·x·w, 9): ε_w ≤ 4/9, and
        // the worst pair measured from the tables gives m·ε_pair/16 + 1/2 per stage.
        let b = linear_lut_error_bound(6, 4);
        assert!(
            b > 1.0 && b <= 2.0 * 6.0 * (8.0 / 9.0) / 16.0 + 1.0 + 1e-12,
            "{b}"
        );
    }
}
