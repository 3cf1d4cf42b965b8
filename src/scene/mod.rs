//! TOML scenes (SPEC §7): parse, render raw micro-image frames, ground truth.
//!
//! ```no_run
//! # fn main() -> refocus_hdl::Result<()> {
//! use refocus_hdl::scene;
//! let sc = scene::load_scene(std::path::Path::new("scene.toml"))?;
//! let out = scene::render(&sc);          // raw sensor frame, truth, report
//! assert!(out.report.effects_applied.is_empty() || sc.effects.any());
//! let shifts = &sc.simulate.shifts;      // what `simulate` should refocus at
//! # let _ = shifts; Ok(()) }
//! ```
//!
//! - [`parse`]: the file format, validated, with `file:line:col` errors.
//! - [`texture`]: checker, stripes, noise and image textures on the fine grid.
//! - [`render`](mod@render): the forward model of SPEC §7, layers back to front.
//! - [`effects`]: vignetting and sensor noise, only when the scene lists them.
//! - [`truth`]: the refocused image each layer must give at its own shift.
//! - [`raw_camera`]: the optional `[raw]` sensor (SPEC §8 raws with a known grid).

pub mod effects;
pub mod parse;
pub mod position;
pub mod raw_camera;
pub mod render;
pub mod schema;
pub mod texture;
pub mod truth;

pub use parse::{load_scene, parse_scene};
pub use render::{render, RenderReport, Rendered};
pub use texture::Texture;
pub use truth::Truth;

use crate::reference::{Anchor, Interp, Model, ModelKind};

/// The camera of SPEC §1.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Pixels per side of a micro image.
    pub m: usize,
    /// `(n_s, n_t)`: micro lenses across and down.
    pub lenses: (usize, usize),
    /// 1 (mono) or 3 (RGB).
    pub channels: usize,
}

impl Camera {
    pub fn width(&self) -> usize {
        self.m * self.lenses.0
    }
    pub fn height(&self) -> usize {
        self.m * self.lenses.1
    }
}

/// `[x0, y0, x1, y1]` in output pixels (`x0 ≤ x < x1`, `y0 ≤ y < y1`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Region {
    pub x0: i64,
    pub y0: i64,
    pub x1: i64,
    pub y1: i64,
}

impl Region {
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x0 as f64 && x < self.x1 as f64 && y >= self.y0 as f64 && y < self.y1 as f64
    }
}

/// One plane of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// The shift `a'` at which this plane is in focus (may be fractional).
    pub shift: f64,
    pub texture: Texture,
    /// Where the layer is (default: everywhere).
    pub region: Option<Region>,
}

impl Layer {
    /// The shift as an integer, if it is one.
    pub fn integer_shift(&self) -> Option<i64> {
        (self.shift.fract() == 0.0).then_some(self.shift as i64)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vignetting {
    /// Fall-off at the corner of every micro image, `0..=1`.
    pub strength: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// Standard deviation in 8-bit levels.
    pub sigma: f64,
    pub seed: u64,
}

/// The `[effects]` section: each one present is simulated, no other.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Effects {
    pub vignetting: Option<Vignetting>,
    pub noise: Option<Noise>,
}

impl Effects {
    pub fn any(&self) -> bool {
        self.vignetting.is_some() || self.noise.is_some()
    }
}

/// Pipeline stages `simulate` may run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stage {
    /// The scene's frame sent as TMDS and received by the DVI receiver's pixel
    /// domain (`dvi_rx_decoder`); only before `refocus`, which it feeds.
    #[serde(rename = "hdmi_in")]
    HdmiIn,
    /// The refocusing core alone.
    Refocus,
    /// HDMI 720p timing and TMDS encoding, decoded back.
    Hdmi,
    /// The focal-stack core `refocus_stack`: not listed in `stages`, it runs
    /// over the hardware engines when `all_in_focus = true`.
    #[serde(skip)]
    Stack,
}

/// Engines `simulate` may run a scene through.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// The software reference (`crate::reference`).
    Reference,
    /// RustHDL's own simulator.
    Rusthdl,
    /// The exported Verilog in Verilator.
    Verilator,
    /// The exported Verilog in Icarus Verilog.
    Iverilog,
}

/// The `[simulate]` section with SPEC §7 defaults filled in.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulate {
    /// Shifts to refocus at. Default: each layer's shift if it is an integer, or
    /// the two integers around it if it is fractional (in layer order, no repeats).
    pub shifts: Vec<i64>,
    /// Default `lut` (SPEC §3).
    pub model: ModelKind,
    /// Default 4.
    pub frac_bits: u32,
    /// Default nearest (SPEC §2); linear is SPEC §9.
    pub interp: Interp,
    /// Default `centre` (SPEC §2 "Anchor"); also what the ground truth follows.
    pub anchor: Anchor,
    /// Default `["refocus"]`: the HDMI stage only runs when named.
    pub stages: Vec<Stage>,
    /// Default `["reference", "rusthdl"]` (both in-process; the Verilog simulators
    /// only run when named).
    pub engines: Vec<Engine>,
    /// Default false: also run the focal stack over `shifts` and score its depth
    /// map against the scene's (SPEC §11).
    pub all_in_focus: bool,
    /// Default 3: the focus window radius of the stack, `(2r + 1)²` (SPEC §11).
    pub focus_radius: usize,
    /// Where the file sets the keys a refusal points at.
    pub at: SimulateAt,
}

/// `file:line:col` of `[simulate]` keys the file sets (`None`: not set, the
/// default applies); refusals of `simulate` point there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimulateAt {
    pub shifts: Option<String>,
    pub model: Option<String>,
    pub interp: Option<String>,
    pub anchor: Option<String>,
    pub all_in_focus: Option<String>,
    pub focus_radius: Option<String>,
}

impl Simulate {
    pub fn model(&self) -> Model {
        Model::new(self.model, self.frac_bits)
    }
}

/// A validated scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Where it came from (file name or `<builtin>`), for messages.
    pub name: String,
    pub camera: Camera,
    /// Back to front.
    pub layers: Vec<Layer>,
    pub effects: Effects,
    pub simulate: Simulate,
    /// `[raw]`: the raw sensor behind the micro lenses, if the scene has one.
    pub raw: Option<raw_camera::RawCamera>,
}

/// The built-in scene: the paper's geometry (m = 6, 190 × 120 lenses, RGB) with a
/// checkerboard in focus at `a' = -5` behind a striped panel in focus at `a' = 5`.
pub const BUILTIN_DEFAULT: &str = r#"# refocus-hdl built-in scene: the paper's camera, two planes.
[camera]
m = 6
lenses = [190, 120]        # 1140 x 720 sensor
channels = 3

[[layer]]                  # background, in focus at a' = -5
shift = -5
texture = { kind = "checker", period = 30, colors = [[40, 70, 200], [240, 210, 60]] }

[[layer]]                  # a panel in front, in focus at a' = 5
shift = 5
texture = { kind = "stripes", period = 12, direction = "diagonal", colors = [[220, 40, 40], [245, 245, 245]] }
region = [330, 180, 810, 540]

[simulate]
shifts = [-5, 5]
model = "lut"
frac_bits = 4
stages = ["refocus"]
engines = ["reference", "rusthdl"]
"#;

/// The built-in scene's TOML text (a real scene file: `render` accepts it).
pub fn builtin_default() -> &'static str {
    BUILTIN_DEFAULT
}

/// The built-in scene, parsed.
pub fn default_scene() -> Scene {
    parse_scene(BUILTIN_DEFAULT, "<builtin>", std::path::Path::new("."))
        .expect("the built-in scene is valid")
}
