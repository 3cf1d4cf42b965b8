//! The scene file's serde schema (SPEC §7): every table refuses unknown keys,
//! values keep their spans so [`super::parse`] can say `file:line:col`.

use super::texture::Direction;
use super::{Engine, Stage};
use crate::reference::{Anchor, Interp, ModelKind};
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub(super) camera: Spanned<RawCamera>,
    #[serde(default, rename = "layer")]
    pub(super) layers: Vec<Spanned<RawLayer>>,
    #[serde(default)]
    pub(super) effects: Option<RawEffects>,
    #[serde(default)]
    pub(super) simulate: Option<RawSimulate>,
    #[serde(default)]
    pub(super) raw: Option<Spanned<super::raw_camera::RawSpec>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCamera {
    pub(super) m: Spanned<i64>,
    pub(super) lenses: Spanned<Vec<i64>>,
    #[serde(default)]
    pub(super) channels: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLayer {
    pub(super) shift: Spanned<f64>,
    pub(super) texture: Spanned<RawTexture>,
    #[serde(default)]
    pub(super) region: Option<Spanned<Vec<i64>>>,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub(super) enum RawTexture {
    Checker {
        period: i64,
        #[serde(default)]
        colors: Option<Vec<Vec<i64>>>,
    },
    Stripes {
        period: i64,
        #[serde(default)]
        direction: Option<Direction>,
        #[serde(default)]
        colors: Option<Vec<Vec<i64>>>,
    },
    Noise {
        seed: u64,
        #[serde(default)]
        scale: Option<i64>,
    },
    Image {
        path: String,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawEffects {
    #[serde(default)]
    pub(super) vignetting: Option<Spanned<RawVignetting>>,
    #[serde(default)]
    pub(super) noise: Option<Spanned<RawNoise>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawVignetting {
    pub(super) strength: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawNoise {
    pub(super) sigma: f64,
    pub(super) seed: u64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSimulate {
    #[serde(default)]
    pub(super) shifts: Option<Spanned<Vec<i64>>>,
    #[serde(default)]
    pub(super) model: Option<Spanned<ModelKind>>,
    #[serde(default)]
    pub(super) frac_bits: Option<Spanned<i64>>,
    #[serde(default)]
    pub(super) interp: Option<Spanned<Interp>>,
    #[serde(default)]
    pub(super) anchor: Option<Spanned<Anchor>>,
    #[serde(default)]
    pub(super) stages: Option<Spanned<Vec<Stage>>>,
    #[serde(default)]
    pub(super) engines: Option<Spanned<Vec<Engine>>>,
    #[serde(default)]
    pub(super) all_in_focus: Option<Spanned<bool>>,
    #[serde(default)]
    pub(super) focus_radius: Option<Spanned<i64>>,
}
