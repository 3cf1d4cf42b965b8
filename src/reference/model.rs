//! The arithmetic models of SPEC §3.

use std::fmt;
use std::str::FromStr;

/// How the `1/m²` average is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// `S / m²` in floating point: the accuracy yardstick, never synthesised.
    Float,
    /// `rdiv(S, m²)`: exact integer sums, one correctly rounded division.
    Exact,
    /// The paper's sorted product: two 8-bit LUT stages with `F` fraction bits.
    Lut,
}

impl FromStr for ModelKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "float" => Ok(ModelKind::Float),
            "exact" => Ok(ModelKind::Exact),
            "lut" => Ok(ModelKind::Lut),
            _ => Err(format!("unknown model '{s}' (float, exact or lut)")),
        }
    }
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ModelKind::Float => "float",
            ModelKind::Exact => "exact",
            ModelKind::Lut => "lut",
        })
    }
}

/// A model with its parameter: the thing the reference and the cores compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Model {
    Float,
    Exact,
    Lut { frac_bits: u32 },
}

impl Model {
    pub fn new(kind: ModelKind, frac_bits: u32) -> Self {
        match kind {
            ModelKind::Float => Model::Float,
            ModelKind::Exact => Model::Exact,
            ModelKind::Lut => Model::Lut { frac_bits },
        }
    }
    pub fn kind(&self) -> ModelKind {
        match self {
            Model::Float => ModelKind::Float,
            Model::Exact => ModelKind::Exact,
            Model::Lut { .. } => ModelKind::Lut,
        }
    }
    /// Largest fraction-bit count SPEC §3 allows.
    pub const MAX_FRAC_BITS: u32 = 12;

    /// The one check of `F`'s range: `f` as a `u32`, or the message
    /// "`what` is out of range 0..=12" for the caller's error kind.
    pub fn frac_bits_in_range(f: i64, what: &str) -> std::result::Result<u32, String> {
        if (0..=Self::MAX_FRAC_BITS as i64).contains(&f) {
            Ok(f as u32)
        } else {
            Err(format!(
                "{what} is out of range 0..={}",
                Self::MAX_FRAC_BITS
            ))
        }
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Model::Lut { frac_bits } => write!(f, "lut(F={frac_bits})"),
            other => write!(f, "{}", other.kind()),
        }
    }
}
