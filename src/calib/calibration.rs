//! The calibration file of SPEC §8 (TOML, serde), validated on reading: every
//! problem is one line naming the file and the field.

use super::grid::Grid;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `[grid]` of the calibration file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSection {
    pub kind: String,
    pub pitch: [f64; 2],
    pub rotation_deg: f64,
    pub origin: [f64; 2],
    pub lenses: [usize; 2],
    pub residual_px: f64,
}

/// `[sensor]` of the calibration file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSection {
    pub size: [usize; 2],
    pub bits: u32,
}

/// A lenslet-grid calibration: what `calibrate` writes and `prepare` reads.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    pub grid: GridSection,
    pub sensor: SensorSection,
}

/// The largest pitch accepted (a micro image this big is not a light field).
pub const PITCH_MAX: f64 = 1000.0;

impl Calibration {
    pub fn new(grid: &Grid, residual_px: f64, size: (usize, usize), bits: u32) -> Self {
        let r = |v: f64, d: i32| (v * 10f64.powi(d)).round() / 10f64.powi(d);
        Calibration {
            grid: GridSection {
                kind: "rectangular".into(),
                pitch: [r(grid.pitch[0], 5), r(grid.pitch[1], 5)],
                rotation_deg: r(grid.rotation_deg, 5),
                origin: [r(grid.origin[0], 4), r(grid.origin[1], 4)],
                lenses: grid.lenses,
                residual_px: r(residual_px, 4),
            },
            sensor: SensorSection {
                size: [size.0, size.1],
                bits,
            },
        }
    }

    /// The grid model.
    pub fn grid(&self) -> Grid {
        Grid {
            pitch: self.grid.pitch,
            rotation_deg: self.grid.rotation_deg,
            origin: self.grid.origin,
            lenses: self.grid.lenses,
        }
    }

    /// The file text, with a header saying how it was made.
    pub fn to_toml(&self, made_by: &str) -> String {
        let body = toml::to_string(self).expect("a calibration serialises");
        format!("# Lenslet-grid calibration (refocus-hdl, SPEC §8). Regenerate: {made_by}\n{body}")
    }

    /// Parses and validates a calibration file's text; `name` is for messages.
    pub fn parse(text: &str, name: &str) -> Result<Self> {
        let c: Calibration = toml::from_str(text).map_err(|e| {
            let at = e
                .span()
                .map(|s| {
                    let line = text[..s.start].matches('\n').count() + 1;
                    format!("line {line}: ")
                })
                .unwrap_or_default();
            Error::input(format!(
                "{name}: {at}{}",
                e.message().trim().replace('\n', " ")
            ))
        })?;
        c.validate(name)?;
        Ok(c)
    }

    /// Reads a calibration file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            Error::input(format!("{}: cannot read calibration: {e}", path.display()))
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    fn validate(&self, name: &str) -> Result<()> {
        let bad = |what: String| Err(Error::input(format!("{name}: {what}")));
        let g = &self.grid;
        if g.kind == "hexagonal" {
            return bad(
                "grid.kind = \"hexagonal\": hexagonal lenslet grids are not supported (rectangular only)"
                    .into(),
            );
        }
        if g.kind != "rectangular" {
            return bad(format!(
                "grid.kind = {:?}: expected \"rectangular\"",
                g.kind
            ));
        }
        for (k, p) in g.pitch.iter().enumerate() {
            if !p.is_finite() || *p < 2.0 || *p > PITCH_MAX {
                return bad(format!(
                    "grid.pitch[{k}] = {p}: must be a number in 2..={PITCH_MAX} pixels"
                ));
            }
        }
        if !g.rotation_deg.is_finite() || g.rotation_deg.abs() > 45.0 {
            return bad(format!(
                "grid.rotation_deg = {}: must be a number in -45..=45",
                g.rotation_deg
            ));
        }
        if !g.residual_px.is_finite() || g.residual_px < 0.0 {
            return bad(format!(
                "grid.residual_px = {}: must be a number >= 0",
                g.residual_px
            ));
        }
        let s = &self.sensor;
        if s.size[0] == 0 || s.size[1] == 0 || s.size[0] > 65536 || s.size[1] > 65536 {
            return bad(format!(
                "sensor.size = {:?}: must be two sizes in 1..=65536",
                s.size
            ));
        }
        if s.bits != 8 && s.bits != 16 {
            return bad(format!("sensor.bits = {}: must be 8 or 16", s.bits));
        }
        if g.lenses[0] == 0 || g.lenses[1] == 0 {
            return bad(format!(
                "grid.lenses = {:?}: must be at least 1 × 1",
                g.lenses
            ));
        }
        let grid = self.grid();
        if g.origin.iter().any(|v| !v.is_finite()) {
            return bad(format!("grid.origin = {:?}: must be two numbers", g.origin));
        }
        let (w, h) = (s.size[0], s.size[1]);
        let (nx, ny) = (g.lenses[0] as i64 - 1, g.lenses[1] as i64 - 1);
        for (i, j) in [(0, 0), (nx, 0), (0, ny), (nx, ny)] {
            if !grid.is_whole(i, j, w, h) {
                return bad(format!(
                    "lens ({i}, {j}) of grid.lenses = {:?} (origin {:?}, pitch {:?}) is not inside the {w} × {h} sensor",
                    g.lenses, g.origin, g.pitch
                ));
            }
        }
        Ok(())
    }
}
