//! Every number and list a user types, parsed with checked arithmetic and
//! bounded before any work: shift lists and ranges (length computed before
//! anything is expanded), lens counts, frame sizes against a stated memory
//! budget, model options. Every error is one line naming the option.

use crate::error::{Error, Result};
use crate::hdl::stack::MAX_STACK_SLICES;
use crate::reference::{Model, ModelKind};

/// Largest `|a'|` any command accepts: `m · n` for the largest documented
/// camera (m = 16, 4096 lenses). Bounding it here keeps every later
/// `k + i·a'` far from `i64` overflow, and `i64::MIN` out.
pub const SHIFT_ABS_MAX: u64 = 16 * 4096;

/// Most shifts in a focal stack (`refocus --shift A0..=A1`).
pub const MAX_STACK_SHIFTS: usize = 4096;

/// Most shifts a core selects among (`generate --shifts`, `shift_sel`).
pub const MAX_CORE_SHIFTS: usize = 16;

/// Most micro lenses along one axis (as the scene file documents).
pub const LENSES_MAX: usize = 4096;

/// A shift argument: `A`, a list `A,B,C`, a range `A0..=A1` or `A0..A1`
/// (exclusive end). At most `max` values, no duplicates, each within
/// ±[`SHIFT_ABS_MAX`]. `opt` names the option in messages (`--shift`).
pub fn shifts(s: &str, opt: &str, max: usize) -> Result<Vec<i64>> {
    let form = "an integer, a list A,B,C or a range A0..=A1";
    let int = |t: &str| -> Result<i64> {
        let t = t.trim();
        let v: i64 = t.parse().map_err(|_| {
            Error::usage(format!(
                "{opt} '{s}': '{t}' is not an integer (expected {form})"
            ))
        })?;
        if v.unsigned_abs() > SHIFT_ABS_MAX {
            return Err(Error::usage(format!(
                "{opt} '{s}': shift {v} is out of range -{SHIFT_ABS_MAX}..={SHIFT_ABS_MAX}"
            )));
        }
        Ok(v)
    };
    let range = |a: &str, b: &str, inclusive: bool| -> Result<Vec<i64>> {
        let (a, b) = (int(a)?, int(b)?);
        // Both are bounded, so the length cannot overflow; it is still checked
        // before a single value is produced.
        let n = (b as i128 - a as i128 + inclusive as i128).max(0);
        if n == 0 {
            return Err(Error::usage(format!(
                "{opt} '{s}': the range is empty (A0 must be {} A1)",
                if inclusive { "<=" } else { "<" }
            )));
        }
        if n > max as i128 {
            return Err(Error::usage(format!(
                "{opt} '{s}': {n} shifts, at most {max} allowed"
            )));
        }
        Ok((0..n as i64).map(|i| a + i).collect())
    };
    let v = if let Some((a, b)) = s.split_once("..=") {
        range(a, b, true)?
    } else if let Some((a, b)) = s.split_once("..") {
        range(a, b, false)?
    } else if s.contains(',') {
        let parts: Vec<&str> = s.split(',').collect();
        if parts.len() > max {
            return Err(Error::usage(format!(
                "{opt} '{s}': {} shifts, at most {max} allowed",
                parts.len()
            )));
        }
        parts.into_iter().map(int).collect::<Result<Vec<_>>>()?
    } else {
        vec![int(s)?]
    };
    for (i, a) in v.iter().enumerate() {
        if v[..i].contains(a) {
            return Err(Error::usage(format!(
                "{opt} '{s}': shift {a} is listed twice"
            )));
        }
    }
    Ok(v)
}

/// Whether a shift argument names more than one shift by its form (a list or
/// a range), e.g. to choose between one image and a focal stack.
pub fn is_multi(s: &str) -> bool {
    s.contains("..") || s.contains(',')
}

/// `refocus --shift`: one shift or a focal stack of up to [`MAX_STACK_SHIFTS`].
pub fn parse_shifts(s: &str) -> Result<Vec<i64>> {
    shifts(s, "--shift", MAX_STACK_SHIFTS)
}

/// `generate --shifts`: the run-time choices of one core, up to [`MAX_CORE_SHIFTS`].
pub fn parse_shift_list(s: &str) -> Result<Vec<i64>> {
    shifts(s, "--shifts", MAX_CORE_SHIFTS)
}

/// Refuses a shift beyond the frame: `|a| <= limit` (checked without `abs()`,
/// which overflows on `i64::MIN`).
pub fn check_shift_limit(shifts: &[i64], limit: u64, opt: &str, what: &str) -> Result<()> {
    match shifts.iter().find(|a| a.unsigned_abs() > limit) {
        Some(a) => Err(Error::usage(format!(
            "{opt} {a} is out of range -{limit}..={limit} for {what}"
        ))),
        None => Ok(()),
    }
}

/// Lens counts `N_S,N_T`, each `1..=`[`LENSES_MAX`].
pub fn parse_lenses(s: &str, opt: &str) -> Result<(usize, usize)> {
    let bad = || {
        Error::usage(format!(
            "{opt} '{s}': expected two counts N_S,N_T, e.g. 190,120"
        ))
    };
    let (a, b) = s.split_once(',').ok_or_else(bad)?;
    let n = |t: &str| -> Result<usize> {
        let v: u64 = t.trim().parse().map_err(|_| bad())?;
        if v == 0 || v > LENSES_MAX as u64 {
            return Err(Error::usage(format!(
                "{opt} '{s}': each count must be 1..={LENSES_MAX}, got {v}"
            )));
        }
        Ok(v as usize)
    };
    Ok((n(a)?, n(b)?))
}

/// Refuses a core frame wider or taller than the core's 12-bit counters
/// before any plan is built: `m · n ≤ 4095`.
pub fn check_core_frame(m: usize, lenses: (usize, usize), opt: &str) -> Result<()> {
    let (w, h) = (
        (m as u64).saturating_mul(lenses.0 as u64),
        (m as u64).saturating_mul(lenses.1 as u64),
    );
    if w > 4095 || h > 4095 {
        return Err(Error::DoesNotFit(format!(
            "{opt}: m = {m} with {} x {} lenses is a {w} x {h} frame; the core's 12-bit counters allow at most 4095 per side (so at most {} lenses per side at m = {m})",
            lenses.0,
            lenses.1,
            4095 / m.max(1)
        )));
    }
    Ok(())
}

/// The model from `--model` and an optional `--frac-bits`: lut defaults to
/// F = 4; `--frac-bits` with a model that has no table is refused, not ignored.
pub fn model(kind: ModelKind, frac_bits: Option<u32>) -> Result<Model> {
    match (kind, frac_bits) {
        (ModelKind::Lut, f) => {
            let f = f.unwrap_or(4);
            Model::frac_bits_in_range(f.into(), &format!("--frac-bits {f}"))
                .map_err(Error::usage)?;
            Ok(Model::Lut { frac_bits: f })
        }
        (k, Some(f)) => Err(Error::usage(format!(
            "--frac-bits {f} applies only to --model lut (the {k} model has no 1/m table)"
        ))),
        (k, None) => Ok(Model::new(k, 0)),
    }
}

/// A clap value parser for a finite, positive number (`--pixel`, `--input`).
pub fn positive_f64(s: &str) -> std::result::Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number"))?;
    if !v.is_finite() || v <= 0.0 {
        return Err(format!("'{s}' must be a finite number above 0"));
    }
    Ok(v)
}

/// `--stack A0..=A1[:STEP]` or a list `A,B,C`: the slices' shifts in order.
pub fn parse_stack(s: &str) -> Result<Vec<i64>> {
    let (range, step) = match s.rsplit_once(':') {
        Some((r, st)) => {
            let step: usize = st.trim().parse().ok().filter(|&v| v >= 1).ok_or_else(|| {
                Error::usage(format!(
                    "--stack '{s}': step '{st}' is not a positive integer"
                ))
            })?;
            (r, step)
        }
        None => (s, 1),
    };
    if step > 1 && !range.contains("..") {
        return Err(Error::usage(format!(
            "--stack '{s}': a step needs a range A0..=A1:STEP"
        )));
    }
    let all = shifts(range, "--stack", 1 << 16)?;
    let v: Vec<i64> = all.into_iter().step_by(step).collect();
    if v.len() > MAX_STACK_SLICES {
        return Err(Error::usage(format!(
            "--stack '{s}': {} slices, the stack core takes at most {MAX_STACK_SLICES}",
            v.len()
        )));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shift_forms() {
        assert_eq!(parse_shifts("4").unwrap(), vec![4]);
        assert_eq!(parse_shifts("-2..=1").unwrap(), vec![-2, -1, 0, 1]);
        assert_eq!(parse_shifts("-2..1").unwrap(), vec![-2, -1, 0]);
        assert_eq!(parse_shift_list("0, 2,4,6").unwrap(), vec![0, 2, 4, 6]);
    }

    #[test]
    fn shift_refusals_are_bounded_and_name_the_option() {
        for (s, what) in [
            ("-9223372036854775808..=9223372036854775807", "out of range"),
            ("-9223372036854775808", "out of range"),
            ("0..=1000000000", "out of range"),
            ("0..=4096", "4097 shifts, at most 4096"),
            ("3..=2", "empty"),
            ("3..3", "empty"),
            ("2,2", "twice"),
            ("x", "not an integer"),
            ("1,,2", "not an integer"),
        ] {
            let e = parse_shifts(s).unwrap_err().to_string();
            assert!(e.contains(what) && e.starts_with("--shift '"), "{s}: {e}");
        }
        let e = parse_shift_list("0..=16").unwrap_err().to_string();
        assert!(
            e.contains("--shifts") && e.contains("17 shifts, at most 16"),
            "{e}"
        );
        assert!(shifts("0..=65536", "--x", usize::MAX).is_ok());
    }

    #[test]
    fn i64_min_is_out_of_every_limit() {
        assert!(check_shift_limit(&[i64::MIN], 60, "--shift", "this image").is_err());
        assert!(check_shift_limit(&[-60, 60], 60, "--shift", "this image").is_ok());
    }

    #[test]
    fn lenses_and_budget() {
        assert_eq!(parse_lenses("190, 120", "--lenses").unwrap(), (190, 120));
        for s in [
            "18446744073709551615,1",
            "0,1",
            "4097,1",
            "1",
            "a,b",
            "1,-1",
        ] {
            assert!(parse_lenses(s, "--lenses").is_err(), "{s}");
        }
        assert!(check_core_frame(6, (682, 120), "--lenses").is_ok());
        assert!(check_core_frame(6, (683, 120), "--lenses").is_err());
    }

    #[test]
    fn frac_bits_only_with_lut() {
        assert_eq!(
            model(ModelKind::Lut, None).unwrap(),
            Model::Lut { frac_bits: 4 }
        );
        assert_eq!(model(ModelKind::Exact, None).unwrap(), Model::Exact);
        assert!(model(ModelKind::Exact, Some(4)).is_err());
        assert!(model(ModelKind::Lut, Some(13)).is_err());
    }

    #[test]
    fn stack_argument() {
        assert_eq!(parse_stack("-4..=4:2").unwrap(), vec![-4, -2, 0, 2, 4]);
        assert_eq!(parse_stack("0,3").unwrap(), vec![0, 3]);
        assert_eq!(parse_stack("-1..=1").unwrap(), vec![-1, 0, 1]);
        assert!(parse_stack("0..=4:0").is_err());
        assert!(parse_stack("0..=40").is_err());
    }
}
