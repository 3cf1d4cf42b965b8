//! The optics file of SPEC §13 (TOML, lengths in mm): a standard plenoptic
//! camera as the refocus-distance model ([`super::distance`]) sees it.
//!
//! Read by hand rather than through serde so that every refusal is one line
//! naming the key (`main_lens.focal_length`), not serde's "missing field".

use crate::error::{Error, Result};
use std::path::Path;

/// A standard plenoptic camera (micro lenses one focal length before the sensor).
#[derive(Clone, Debug, PartialEq)]
pub struct Optics {
    /// `sensor.pixel_pitch` (pp).
    pub pixel_pitch: f64,
    /// `microlens.focal_length` (fs).
    pub ml_focal_length: f64,
    /// `microlens.pitch` (pm).
    pub ml_pitch: f64,
    /// `microlens.principal_spacing` (hh): validated, unused by the distance
    /// model (plenoptisign uses it only for triangulation).
    pub ml_principal_spacing: f64,
    /// `main_lens.focal_length` (fU).
    pub focal_length: f64,
    /// `main_lens.principal_spacing` (HH, may be negative).
    pub principal_spacing: f64,
    /// `main_lens.exit_pupil_distance` (dA).
    pub exit_pupil_distance: f64,
    /// `main_lens.focus_distance` (df), `f64::INFINITY` for `"inf"`.
    pub focus_distance: f64,
    /// `main_lens.f_number`: validated, unused by the distance model.
    pub f_number: f64,
    /// `micro_image.diameter_px` (M), optional.
    pub diameter_px: Option<f64>,
}

/// Every key the file may hold: (section, key, must be > 0).
const KEYS: [(&str, &str, bool); 10] = [
    ("sensor", "pixel_pitch", true),
    ("microlens", "focal_length", true),
    ("microlens", "pitch", true),
    ("microlens", "principal_spacing", false),
    ("main_lens", "focal_length", true),
    ("main_lens", "principal_spacing", false),
    ("main_lens", "exit_pupil_distance", true),
    ("main_lens", "focus_distance", true),
    ("main_lens", "f_number", true),
    ("micro_image", "diameter_px", true),
];

impl Optics {
    /// The camera of plenoptisign 1.1.3's `MainClass` defaults (SPEC §13).
    pub fn plenoptisign_default() -> Optics {
        Optics {
            pixel_pitch: 0.009,
            ml_focal_length: 2.75,
            ml_pitch: 0.125,
            ml_principal_spacing: 0.396,
            focal_length: 193.2935,
            principal_spacing: -65.5563,
            exit_pupil_distance: 111.0324,
            focus_distance: f64::INFINITY,
            f_number: 16.0,
            diameter_px: Some(13.9523),
        }
    }

    /// Reads and validates an optics file.
    pub fn load(path: &Path) -> Result<Optics> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            Error::input(format!("{}: cannot read optics file: {e}", path.display()))
        })?;
        Optics::parse(&text, &path.display().to_string())
    }

    /// Parses and validates an optics file's text; `name` is for messages.
    pub fn parse(text: &str, name: &str) -> Result<Optics> {
        let bad = |what: String| Error::input(format!("{name}: {what}"));
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| bad(e.message().trim().replace('\n', " ")))?;
        for (section, v) in &table {
            let Some(t) = v.as_table() else {
                return Err(bad(format!("{section}: expected a [{section}] section")));
            };
            for key in t.keys() {
                if !KEYS.iter().any(|(s, k, _)| s == section && k == key) {
                    return Err(bad(format!(
                        "{section}.{key}: unknown key (SPEC §13 lists the keys)"
                    )));
                }
            }
        }
        let get = |section: &str, key: &str| -> Result<Option<f64>> {
            let Some(v) = table.get(section).and_then(|s| s.get(key)) else {
                return Ok(None);
            };
            let x = match v {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                toml::Value::String(s) if s == "inf" && key == "focus_distance" => f64::INFINITY,
                _ => {
                    let want = if key == "focus_distance" {
                        "a number in mm or \"inf\""
                    } else {
                        "a number"
                    };
                    return Err(bad(format!("{section}.{key} = {v}: expected {want}")));
                }
            };
            let positive = KEYS
                .iter()
                .any(|(s, k, p)| *s == section && *k == key && *p);
            let inf_ok = key == "focus_distance" && x == f64::INFINITY;
            if x.is_nan() || (x.is_infinite() && !inf_ok) || (positive && x <= 0.0) {
                let want = if positive {
                    "a finite length > 0"
                } else {
                    "a finite number"
                };
                return Err(bad(format!("{section}.{key} = {x}: must be {want}")));
            }
            Ok(Some(x))
        };
        let need = |section: &str, key: &str| -> Result<f64> {
            get(section, key)?.ok_or_else(|| {
                bad(format!(
                    "{section}.{key}: missing (SPEC §13 lists the keys)"
                ))
            })
        };
        let o = Optics {
            pixel_pitch: need("sensor", "pixel_pitch")?,
            ml_focal_length: need("microlens", "focal_length")?,
            ml_pitch: need("microlens", "pitch")?,
            ml_principal_spacing: need("microlens", "principal_spacing")?,
            focal_length: need("main_lens", "focal_length")?,
            principal_spacing: need("main_lens", "principal_spacing")?,
            exit_pupil_distance: need("main_lens", "exit_pupil_distance")?,
            focus_distance: need("main_lens", "focus_distance")?,
            f_number: need("main_lens", "f_number")?,
            diameter_px: get("micro_image", "diameter_px")?,
        };
        o.check_focus().map_err(bad)?;
        Ok(o)
    }

    /// A real image of the focus plane needs `df − HH ≥ 4·fU` (a thin lens's
    /// object–image distance is at least four focal lengths).
    fn check_focus(&self) -> std::result::Result<(), String> {
        let (df, f, hh) = (
            self.focus_distance,
            self.focal_length,
            self.principal_spacing,
        );
        if df.is_infinite() {
            return Ok(());
        }
        if df <= f {
            return Err(format!(
                "main_lens.focus_distance = {df} mm: inside the focal length ({f} mm)"
            ));
        }
        if df - hh < 4.0 * f {
            return Err(format!(
                "main_lens.focus_distance = {df} mm: nearer than this lens can focus (4·focal_length + principal_spacing = {} mm)",
                4.0 * f + hh
            ));
        }
        Ok(())
    }

    /// Main-lens image distance `bU` of the focus plane: the conjugate of
    /// `aU = df − bU − HH`, the root of `b² − L·b + fU·L = 0` (L = df − HH)
    /// nearer `fU`; `fU` for focus at infinity.
    pub fn image_distance(&self) -> f64 {
        let f = self.focal_length;
        if self.focus_distance.is_infinite() {
            return f;
        }
        let l = self.focus_distance - self.principal_spacing;
        // The smaller root, written so that it does not cancel for large L.
        2.0 * f * l / (l + (l * l - 4.0 * f * l).sqrt())
    }
}
