//! `refocus-hdl distance --optics OPTICS.toml (--m M | --calibration CAL.toml --m M)
//! --shift LIST [--format table|toml]`: at what distance is slice `a'` sharp (SPEC §13).

use crate::calib::Calibration;
use crate::error::{Error, Result};
use crate::reference::distance::{self, mm, Aperture, Slice, Units};
use crate::reference::optics::Optics;
use std::path::{Path, PathBuf};

/// The refocus distance and depth of field of each shift, in mm from the
/// micro-lens plane, by the ray model of Hahne et al. (Optics Express 2016).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The optics file (SPEC §13, lengths in mm).
    #[arg(long)]
    pub optics: PathBuf,
    /// Pixels per side of one prepared micro image (2..=16).
    #[arg(long)]
    pub m: usize,
    /// The calibration the frame was prepared with: its pitch is the micro
    /// image's diameter M when the optics file gives none.
    #[arg(long)]
    pub calibration: Option<PathBuf>,
    /// The m samples were resampled from the whole pitch p (a = a'/p), not
    /// cropped at the sensor's pixel pitch as `prepare` does (a = a'/m).
    #[arg(long)]
    pub resampled: bool,
    /// Shifts a': one, a range A0..=A1 or a list A,B,C.
    #[arg(long, allow_hyphen_values = true)]
    pub shift: String,
    /// Which pixels bound the depth of field: the m views summed (the image
    /// refocusing makes) or the whole micro image (plenoptisign's figure).
    #[arg(long, value_enum, default_value = "views")]
    pub dof: DofAperture,
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Table,
    Toml,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum DofAperture {
    Views,
    MicroImage,
}

/// What the distances of a set of shifts were computed from.
pub struct Setup {
    pub optics: Optics,
    pub units: Units,
    pub aperture: Aperture,
    /// One line saying the units and the aperture.
    pub note: String,
}

/// Reads the optics (and calibration) and settles the units, before any work.
pub fn setup(
    optics: &Path,
    m: usize,
    calibration: Option<&Path>,
    resampled: bool,
    dof: DofAperture,
) -> Result<Setup> {
    if !(crate::reference::refocus::M_MIN..=crate::reference::refocus::M_MAX).contains(&m) {
        return Err(Error::usage(format!("--m {m} is out of range 2..=16")));
    }
    let o = Optics::load(optics)?;
    let pitch = match calibration {
        Some(c) => {
            let p = Calibration::load(c)?.grid.pitch;
            Some((p[0] + p[1]) / 2.0)
        }
        None => None,
    };
    let units = match (resampled, pitch) {
        (false, _) => Units::Cropped { m },
        (true, Some(pitch_px)) => Units::Resampled { m, pitch_px },
        (true, None) => {
            return Err(Error::usage(
                "--resampled needs --calibration CAL.toml (its pitch p gives a = a'/p)",
            ))
        }
    };
    let (aperture, which) = match dof {
        DofAperture::Views => (
            Aperture::Views,
            format!("depth of field of the {m} views summed"),
        ),
        DofAperture::MicroImage => {
            let (d, from) = match (o.diameter_px, pitch) {
                (Some(d), _) => (d, "micro_image.diameter_px"),
                (None, Some(p)) => (p, "the calibration's mean pitch"),
                (None, None) => {
                    return Err(Error::input(format!(
                        "{}: micro_image.diameter_px: missing (--dof micro-image needs it, or --calibration)",
                        optics.display()
                    )))
                }
            };
            (
                Aperture::MicroImage(d),
                format!("depth of field of the whole micro image, M = {d} px ({from})"),
            )
        }
    };
    let note = format!("{}; {which}", units.describe());
    Ok(Setup {
        optics: o,
        units,
        aperture,
        note,
    })
}

impl Setup {
    /// `(a', a, slice)` of every shift.
    pub fn rows(&self, shifts: &[i64]) -> Vec<(i64, f64, Slice)> {
        shifts
            .iter()
            .map(|&s| {
                let sl = distance::shift_slice(&self.optics, self.units, self.aperture, s as f64);
                (s, self.units.a(s as f64), sl)
            })
            .collect()
    }
}

pub fn run(args: Args) -> Result<()> {
    let shifts = super::args::parse_shifts(&args.shift)?;
    let s = setup(
        &args.optics,
        args.m,
        args.calibration.as_deref(),
        args.resampled,
        args.dof,
    )?;
    let rows = s.rows(&shifts);
    let command: Vec<String> = std::env::args().collect();
    match args.format {
        Format::Toml => {
            crate::outln!(
                "# Refocus distances (SPEC §13), mm from the micro-lens plane. Regenerate: {}",
                command.join(" ")
            )?;
            crate::outln!("# {}", s.note)?;
            crate::output::out(&distance::slices_toml(&rows))?;
        }
        Format::Table => {
            crate::outln!("# {}; mm from the micro-lens plane", s.note)?;
            crate::outln!(
                "{:>6} {:>9} {:>12} {:>12} {:>12}",
                "a'",
                "a",
                "distance_mm",
                "near_mm",
                "far_mm"
            )?;
            for (shift, a, sl) in &rows {
                match sl {
                    Slice::InRange {
                        distance_mm,
                        near_mm,
                        far_mm,
                    } => crate::outln!(
                        "{shift:>+6} {a:>9.4} {:>12} {:>12} {:>12}",
                        mm(*distance_mm),
                        mm(*near_mm),
                        mm(*far_mm)
                    )?,
                    Slice::OutOfRange(why) => {
                        crate::outln!("{shift:>+6} {a:>9.4}  out of range: {why}")?
                    }
                }
            }
        }
    }
    Ok(())
}
