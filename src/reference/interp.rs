//! Upsampling between lenses (SPEC §2 and §9): nearest-neighbour (the paper's)
//! or linear (the paper's future work).

use std::fmt;
use std::str::FromStr;

/// How a fractional shift `a'/m` is resolved between neighbouring lenses.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Interp {
    /// SPEC §2: each view takes one lens (the paper's upsampling by `m`).
    #[default]
    Nearest,
    /// SPEC §9: each view blends the two lenses whose centres bracket the fine position.
    Linear,
}

impl FromStr for Interp {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "nearest" => Ok(Interp::Nearest),
            "linear" => Ok(Interp::Linear),
            _ => Err(format!("unknown interpolation '{s}' (nearest or linear)")),
        }
    }
}

impl fmt::Display for Interp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Interp::Nearest => "nearest",
            Interp::Linear => "linear",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for i in [Interp::Nearest, Interp::Linear] {
            assert_eq!(i.to_string().parse::<Interp>(), Ok(i));
        }
        assert!("cubic".parse::<Interp>().is_err());
        assert_eq!(Interp::default(), Interp::Nearest);
    }
}
