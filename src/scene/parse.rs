//! The scene file (SPEC §7): serde structures that refuse unknown keys, then
//! validation. Every error is an [`Error::Input`] that starts with
//! `file:line:col:` when the position is known.
//!
//! Keys, ranges and defaults:
//!
//! - `[camera]` (required): `m` 2..=16, `lenses = [n_s, n_t]` each 1..=4096,
//!   `channels` 1 or 3 (default 3).
//! - `[[layer]]` (at least one, back to front): `shift` (integer or fractional,
//!   `|shift| ≤ m·max(n_s, n_t)`), `texture` (below), `region = [x0, y0, x1, y1]`
//!   with `0 ≤ x0 < x1 ≤ W`, `0 ≤ y0 < y1 ≤ H` (default: everywhere).
//! - textures: `{ kind = "checker", period, colors? }`,
//!   `{ kind = "stripes", period, direction? = "vertical" | "horizontal" | "diagonal",
//!   colors? }`, `{ kind = "noise", seed, scale? = 1 }`, `{ kind = "image", path }`;
//!   `period`/`scale` 1..=100000 fine pixels; `colors = [[..], [..]]`, two colours
//!   of 1 or `channels` values 0..=255 (default `[[235], [20]]`).
//! - `[effects]` (optional): `vignetting = { strength }` in 0..=1,
//!   `noise = { sigma, seed }` with sigma in 0..=255.
//! - `[simulate]` (optional): `shifts` (non-empty, default: each layer's integer
//!   shift, or the two integers around a fractional one), `model` (default `lut`),
//!   `frac_bits` 0..=12 (default 4), `interp` nearest | linear (default nearest,
//!   SPEC §9), `stages` ⊆ {hdmi_in, refocus, hdmi} (default
//!   `["refocus"]`; `hdmi_in` only as `["hdmi_in", "refocus"]` or
//!   `["hdmi_in", "refocus", "hdmi"]`: it feeds the refocus stage), `engines` ⊆ {reference, rusthdl, verilator, iverilog}
//!   (default `["reference", "rusthdl"]`), `all_in_focus` (default false: the
//!   focal stack over `shifts`, SPEC §11: the reference's depth score, and
//!   over the hardware engines the stack core `refocus_stack`), `focus_radius`
//!   0..=15 (default 3: its `(2r + 1)²` focus window); lists may not
//!   repeat an entry. Where the file sets `shifts`, `model`, `interp` and
//!   `all_in_focus` is kept ([`super::SimulateAt`]) for `simulate`'s refusals.
//! - `[raw]` (optional): the raw sensor, see [`super::raw_camera`] and `docs/notes/calib.md`.

use super::position::Ctx;
use super::schema::{RawNoise, RawScene, RawTexture};
use super::texture::{Direction, Texture};
use super::{Camera, Effects, Engine, Layer, Noise, Region, Scene, Simulate, Stage, Vignetting};
use crate::error::{Error, Result};
use crate::reference::focus::{DEFAULT_RADIUS, MAX_RADIUS};
use crate::reference::refocus::{M_MAX, M_MIN};
use crate::reference::{Interp, Model, ModelKind};
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// Reads and parses a scene file; image textures are loaded relative to it.
pub fn load_scene(path: &Path) -> Result<Scene> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::input(format!("{}: cannot read scene file: {e}", path.display())))?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_scene(&text, &path.display().to_string(), base)
}

/// Parses and validates a scene. `name` prefixes error messages; `base` is the
/// directory image-texture paths are relative to.
pub fn parse_scene(text: &str, name: &str, base: &Path) -> Result<Scene> {
    let cx = Ctx { text, name };
    let raw: RawScene = toml::from_str(text).map_err(|e| {
        let msg = e.message().trim().replace('\n', " ");
        cx.err(e.span(), msg)
    })?;

    // [camera]
    let cam = raw.camera.get_ref();
    let m = *cam.m.get_ref();
    if !(M_MIN as i64..=M_MAX as i64).contains(&m) {
        return Err(cx.err(
            Some(cam.m.span()),
            format!("m = {m} is out of range {M_MIN}..={M_MAX}"),
        ));
    }
    let m = m as usize;
    let [ns, nt] = exactly::<2>(&cx, &cam.lenses, "lenses = [n_s, n_t]")?;
    if ns < 1 || nt < 1 || ns > 4096 || nt > 4096 {
        return Err(cx.err(
            Some(cam.lenses.span()),
            format!("lenses = [{ns}, {nt}]: each count must be 1..=4096"),
        ));
    }
    let channels = match &cam.channels {
        None => 3,
        Some(c) if matches!(*c.get_ref(), 1 | 3) => *c.get_ref() as usize,
        Some(c) => {
            return Err(cx.err(
                Some(c.span()),
                format!("channels = {} must be 1 (mono) or 3 (RGB)", c.get_ref()),
            ))
        }
    };
    let camera = Camera {
        m,
        lenses: (ns as usize, nt as usize),
        channels,
    };
    crate::reference::limits::check_scene_budget(
        camera.width() as u64,
        camera.height() as u64,
        channels as u64,
        raw.layers.len() as u64,
        &format!("{name}: [camera]"),
    )?;
    let (w, h) = (camera.width() as i64, camera.height() as i64);
    let max_shift = (m as i64) * ns.max(nt);

    // [[layer]]
    if raw.layers.is_empty() {
        return Err(cx.err(None, "the scene has no [[layer]]"));
    }
    let mut layers = vec![];
    for rl in &raw.layers {
        let l = rl.get_ref();
        let shift = *l.shift.get_ref();
        if !shift.is_finite() || shift.abs() > max_shift as f64 {
            return Err(cx.err(
                Some(l.shift.span()),
                format!("shift = {shift} is out of range -{max_shift}..={max_shift}"),
            ));
        }
        let region = match &l.region {
            None => None,
            Some(r) => {
                let [x0, y0, x1, y1] = exactly::<4>(&cx, r, "region = [x0, y0, x1, y1]")?;
                if !(0 <= x0 && x0 < x1 && x1 <= w && 0 <= y0 && y0 < y1 && y1 <= h) {
                    return Err(cx.err(
                        Some(r.span()),
                        format!(
                            "region = [{x0}, {y0}, {x1}, {y1}] must satisfy 0 <= x0 < x1 <= {w} \
                             and 0 <= y0 < y1 <= {h} (the {w} x {h} frame)"
                        ),
                    ));
                }
                Some(Region { x0, y0, x1, y1 })
            }
        };
        let texture = texture(&cx, &l.texture, channels, base)?;
        layers.push(Layer {
            shift,
            texture,
            region,
        });
    }

    // [effects]
    let mut effects = Effects::default();
    if let Some(e) = &raw.effects {
        if let Some(v) = &e.vignetting {
            let s = v.get_ref().strength;
            if !(0.0..=1.0).contains(&s) {
                return Err(cx.err(
                    Some(v.span()),
                    format!("vignetting strength = {s} must be in 0..=1"),
                ));
            }
            effects.vignetting = Some(Vignetting { strength: s });
        }
        if let Some(n) = &e.noise {
            let RawNoise { sigma, seed } = *n.get_ref();
            if !sigma.is_finite() || !(0.0..=255.0).contains(&sigma) {
                return Err(cx.err(
                    Some(n.span()),
                    format!("noise sigma = {sigma} must be in 0..=255"),
                ));
            }
            effects.noise = Some(Noise { sigma, seed });
        }
    }

    // [simulate]
    let mut simulate = Simulate {
        shifts: default_shifts(&layers),
        model: ModelKind::Lut,
        frac_bits: 4,
        interp: Interp::Nearest,
        stages: vec![Stage::Refocus],
        engines: vec![Engine::Reference, Engine::Rusthdl],
        all_in_focus: false,
        focus_radius: DEFAULT_RADIUS,
        at: Default::default(),
    };
    if let Some(s) = &raw.simulate {
        if let Some(sh) = &s.shifts {
            let v = sh.get_ref();
            if v.is_empty() {
                return Err(cx.err(Some(sh.span()), "shifts = [] lists no shift"));
            }
            if let Some(bad) = v.iter().find(|a| a.unsigned_abs() > max_shift as u64) {
                return Err(cx.err(
                    Some(sh.span()),
                    format!("shift {bad} is out of range -{max_shift}..={max_shift}"),
                ));
            }
            if let Some(i) = (1..v.len()).find(|&i| v[..i].contains(&v[i])) {
                return Err(cx.err(Some(sh.span()), format!("shifts lists {} twice", v[i])));
            }
            simulate.shifts = v.clone();
            simulate.at.shifts = Some(cx.at(sh.span()));
        }
        if let Some(k) = &s.model {
            simulate.model = *k.get_ref();
            simulate.at.model = Some(cx.at(k.span()));
        }
        if let Some(f) = &s.frac_bits {
            let v = *f.get_ref();
            simulate.frac_bits = Model::frac_bits_in_range(v, &format!("frac_bits = {v}"))
                .map_err(|e| cx.err(Some(f.span()), e))?;
        }
        if let Some(i) = &s.interp {
            simulate.interp = *i.get_ref();
            simulate.at.interp = Some(cx.at(i.span()));
        }
        if let Some(st) = &s.stages {
            simulate.stages = nonempty_unique(&cx, st, "stages")?;
            check_stage_order(&cx, st)?;
        }
        if let Some(en) = &s.engines {
            simulate.engines = nonempty_unique(&cx, en, "engines")?;
        }
        if let Some(a) = &s.all_in_focus {
            simulate.all_in_focus = *a.get_ref();
            simulate.at.all_in_focus = Some(cx.at(a.span()));
        }
        if let Some(r) = &s.focus_radius {
            let v = *r.get_ref();
            if !(0..=MAX_RADIUS as i64).contains(&v) {
                return Err(cx.err(
                    Some(r.span()),
                    format!("focus_radius = {v} is out of range 0..={MAX_RADIUS}"),
                ));
            }
            simulate.focus_radius = v as usize;
            simulate.at.focus_radius = Some(cx.at(r.span()));
        }
    }

    let raw_camera = match &raw.raw {
        Some(r) => Some(
            r.get_ref()
                .validate()
                .map_err(|e| cx.err(Some(r.span()), e))?,
        ),
        None => None,
    };
    Ok(Scene {
        name: name.to_string(),
        camera,
        layers,
        effects,
        simulate,
        raw: raw_camera,
    })
}

/// A list that must have exactly `N` values (TOML arrays of another length
/// are refused, not truncated).
fn exactly<const N: usize>(cx: &Ctx, v: &Spanned<Vec<i64>>, what: &str) -> Result<[i64; N]> {
    <[i64; N]>::try_from(v.get_ref().as_slice()).map_err(|_| {
        cx.err(
            Some(v.span()),
            format!("{what} needs exactly {N} values, got {}", v.get_ref().len()),
        )
    })
}

fn nonempty_unique<T: Copy + PartialEq + std::fmt::Debug>(
    cx: &Ctx,
    v: &Spanned<Vec<T>>,
    what: &str,
) -> Result<Vec<T>> {
    let list = v.get_ref();
    if list.is_empty() {
        return Err(cx.err(Some(v.span()), format!("{what} = [] lists nothing")));
    }
    for (i, x) in list.iter().enumerate() {
        if list[..i].contains(x) {
            return Err(cx.err(Some(v.span()), format!("{what} lists {x:?} twice")));
        }
    }
    Ok(list.clone())
}

/// `hdmi_in` feeds the refocus stage: only `hdmi_in, refocus[, hdmi]`.
fn check_stage_order(cx: &Ctx, st: &Spanned<Vec<Stage>>) -> Result<()> {
    use Stage::*;
    let list = st.get_ref();
    if list.contains(&HdmiIn)
        && !matches!(list.as_slice(), [HdmiIn, Refocus] | [HdmiIn, Refocus, Hdmi])
    {
        let names: Vec<String> = list
            .iter()
            .map(|s| format!("\"{}\"", stage_key(*s)))
            .collect();
        return Err(cx.err(
            Some(st.span()),
            format!(
                "stages = [{}]: hdmi_in feeds the refocus stage, so the order must be hdmi_in, refocus[, hdmi]",
                names.join(", ")
            ),
        ));
    }
    Ok(())
}

fn stage_key(s: Stage) -> &'static str {
    match s {
        Stage::HdmiIn => "hdmi_in",
        Stage::Refocus => "refocus",
        Stage::Hdmi => "hdmi",
        Stage::Stack => "stack",
    }
}

/// Each layer's shift if it is an integer, else the two integers around it.
fn default_shifts(layers: &[Layer]) -> Vec<i64> {
    let mut v = vec![];
    for l in layers {
        let cands = match l.integer_shift() {
            Some(a) => vec![a],
            None => vec![l.shift.floor() as i64, l.shift.ceil() as i64],
        };
        for a in cands {
            if !v.contains(&a) {
                v.push(a);
            }
        }
    }
    v
}

fn colors(
    cx: &Ctx,
    span: Range<usize>,
    given: &Option<Vec<Vec<i64>>>,
    channels: usize,
) -> Result<[[f64; 3]; 2]> {
    let Some(list) = given else {
        return Ok([[235.0; 3], [20.0; 3]]);
    };
    if list.len() != 2 {
        return Err(cx.err(
            Some(span),
            format!("colors must list 2 colours, not {}", list.len()),
        ));
    }
    let mut out = [[0.0; 3]; 2];
    for (o, c) in out.iter_mut().zip(list) {
        if !(c.len() == 1 || c.len() == channels) || c.iter().any(|v| !(0..=255).contains(v)) {
            return Err(cx.err(
                Some(span),
                format!("each colour must be 1 or {channels} values in 0..=255, got {c:?}"),
            ));
        }
        for (ch, v) in o.iter_mut().enumerate() {
            *v = c[ch.min(c.len() - 1)] as f64;
        }
    }
    Ok(out)
}

fn texture(cx: &Ctx, t: &Spanned<RawTexture>, channels: usize, base: &Path) -> Result<Texture> {
    let span = t.span();
    let period = |p: i64| -> Result<u32> {
        if (1..=100_000).contains(&p) {
            Ok(p as u32)
        } else {
            Err(cx.err(
                Some(span.clone()),
                format!("period = {p} must be 1..=100000"),
            ))
        }
    };
    Ok(match t.get_ref() {
        RawTexture::Checker {
            period: p,
            colors: c,
        } => Texture::Checker {
            period: period(*p)?,
            colors: colors(cx, span.clone(), c, channels)?,
        },
        RawTexture::Stripes {
            period: p,
            direction,
            colors: c,
        } => Texture::Stripes {
            period: period(*p)?,
            direction: direction.unwrap_or(Direction::Vertical),
            colors: colors(cx, span.clone(), c, channels)?,
        },
        RawTexture::Noise { seed, scale } => {
            let scale = scale.unwrap_or(1);
            Texture::Noise {
                seed: *seed,
                scale: period(scale)?,
            }
        }
        RawTexture::Image { path } => {
            let p = base.join(path);
            let (frame, _) = crate::imageio::load_quiet(&p)
                .map_err(|e| cx.err(Some(span.clone()), format!("image texture: {e}")))?;
            Texture::image(frame, channels, path)
        }
    })
}
