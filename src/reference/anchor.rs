//! Which view stays in place (SPEC §2 "Anchor"). Eq. 13 anchors the refocused
//! image on view 0, so a point in focus at `a'` lands `(m − 1)·a'/2` fine pixels
//! from where the central view sees it and the slices of a focal stack drift;
//! `Centre` shifts every view relative to the central view instead.

use std::fmt;
use std::str::FromStr;

/// The view a refocused image is registered to.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Anchor {
    /// Registered to the central view: an in-focus point stays in place at every shift.
    #[default]
    Centre,
    /// Paper eq. 13 exactly: registered to view 0 (the paper's worked cases).
    First,
}

impl Anchor {
    /// Both anchors, default first (for sweeps and messages).
    pub const ALL: [Anchor; 2] = [Anchor::Centre, Anchor::First];

    /// Nearest (SPEC §2): the output is moved by `d` fine pixels, `src_c(k, i) =
    /// src(k − d, i)` before the clamp; `d = floor((m − 1)·a' / 2)` for `Centre`.
    pub fn offset(self, m: usize, shift: i64) -> i64 {
        match self {
            Anchor::First => 0,
            Anchor::Centre => ((m as i64 - 1) * shift).div_euclid(2),
        }
    }

    /// Linear (SPEC §9): the same move in half-fine-pixel units, `(m − 1)·a'`
    /// exactly (no rounding), subtracted from `P`.
    pub fn half_offset(self, m: usize, shift: i64) -> i64 {
        match self {
            Anchor::First => 0,
            Anchor::Centre => (m as i64 - 1) * shift,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Anchor::Centre => "centre",
            Anchor::First => "first",
        }
    }
}

impl FromStr for Anchor {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "centre" => Ok(Anchor::Centre),
            "first" => Ok(Anchor::First),
            _ => Err(format!("unknown anchor '{s}' (centre or first)")),
        }
    }
}

impl fmt::Display for Anchor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_default_is_centre() {
        for a in Anchor::ALL {
            assert_eq!(a.to_string().parse::<Anchor>(), Ok(a));
        }
        assert!("center".parse::<Anchor>().is_err());
        assert_eq!(Anchor::default(), Anchor::Centre);
    }

    #[test]
    fn offsets_of_spec_checks() {
        // SPEC §2: m = 3, a' = 3, centre: d = 3; a' = 0: both anchors agree.
        assert_eq!(Anchor::Centre.offset(3, 3), 3);
        assert_eq!(Anchor::Centre.offset(6, 0), 0);
        assert_eq!(Anchor::First.offset(6, 5), 0);
        // floor toward −∞ for negative shifts: (5·−3)/2 = −7.5 → −8.
        assert_eq!(Anchor::Centre.offset(6, -3), -8);
        assert_eq!(Anchor::Centre.half_offset(6, -3), -15);
    }
}
