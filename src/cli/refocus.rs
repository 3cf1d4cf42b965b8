//! `refocus-hdl refocus IN -o OUT --m M --shift A [--model M] [--frac-bits F]`.

use super::render::{check_png_path, shift_name};
use crate::error::{Error, Result};
use crate::imageio;
use crate::reference::{self, Model, ModelKind};
use std::path::PathBuf;

/// Refocus a raw micro-image frame (PNG or TIFF, 8 or 16 bit, gray or RGB) with
/// the software reference, bit-exact to the hardware for `exact` and `lut`.
///
/// `--shift A` writes one PNG; `--shift A0..=A1` writes a focal stack, one PNG
/// per shift (`shift_-02.png`, `shift_+00.png`, ...) into the directory `-o`
/// names (created if needed).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input image: n_s·m × n_t·m pixels of micro images.
    pub input: PathBuf,
    /// Output PNG, or for a shift range the output directory.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Pixels per side of one micro image (2..=16).
    #[arg(long)]
    pub m: usize,
    /// Shift a' in upsampled pixels per view (any sign), or a range `A0..=A1`.
    #[arg(long, allow_hyphen_values = true)]
    pub shift: String,
    /// Arithmetic model (SPEC §3): float, exact or lut (the paper's).
    #[arg(long, default_value = "lut")]
    pub model: ModelKind,
    /// Fraction bits F of the lut model's 1/m table (0..=12).
    #[arg(long, default_value_t = 4)]
    pub frac_bits: u32,
    /// A raw with this calibration (from `calibrate`): aligned first, exactly
    /// as `prepare --m M` with its defaults does.
    #[arg(long)]
    pub calibration: Option<PathBuf>,
}

/// `A`, `A0..=A1` or `A0..A1` (exclusive end).
pub fn parse_shifts(s: &str) -> Result<Vec<i64>> {
    let bad = || {
        Error::usage(format!(
            "--shift '{s}': expected an integer or a range A0..=A1 (A0 <= A1, at most 4096 shifts)"
        ))
    };
    let int = |t: &str| t.trim().parse::<i64>().map_err(|_| bad());
    let v: Vec<i64> = if let Some((a, b)) = s.split_once("..=") {
        (int(a)?..=int(b)?).collect()
    } else if let Some((a, b)) = s.split_once("..") {
        (int(a)?..int(b)?).collect()
    } else {
        return Ok(vec![int(s)?]);
    };
    if v.is_empty() || v.len() > 4096 {
        return Err(bad());
    }
    Ok(v)
}

pub fn run(args: Args) -> Result<()> {
    let shifts = parse_shifts(&args.shift)?;
    let is_range = args.shift.contains("..");
    let model = Model::new(args.model, args.frac_bits);
    reference::check_model(model)?;
    if !(reference::refocus::M_MIN..=reference::refocus::M_MAX).contains(&args.m) {
        return Err(Error::usage(format!(
            "--m {} is out of range 2..=16",
            args.m
        )));
    }
    if is_range {
        if args.output.exists() && !args.output.is_dir() {
            return Err(Error::usage(format!(
                "{}: a shift range writes a directory, but this is a file",
                args.output.display()
            )));
        }
    } else {
        check_png_path(&args.output)?;
    }
    let frame = match &args.calibration {
        Some(cal) => super::prepare::aligned_default(&args.input, cal, args.m)?,
        None => imageio::load(&args.input)?,
    };
    reference::check_geometry(frame.width, frame.height, args.m)?;
    let limit = (args.m * (frame.width.max(frame.height) / args.m)) as i64;
    if let Some(a) = shifts.iter().find(|a| a.abs() > limit) {
        return Err(Error::usage(format!(
            "--shift {a} is out of range -{limit}..={limit} for this image"
        )));
    }
    if !is_range {
        let o = reference::refocus(&frame, args.m, shifts[0], model)?;
        imageio::save_png(&o, &args.output)?;
        eprintln!(
            "refocused {} at a' = {} ({model}) -> {}",
            args.input.display(),
            shifts[0],
            args.output.display()
        );
        return Ok(());
    }
    std::fs::create_dir_all(&args.output).map_err(|e| Error::io(&args.output, e))?;
    for &a in &shifts {
        let o = reference::refocus(&frame, args.m, a, model)?;
        imageio::save_png(&o, &args.output.join(format!("{}.png", shift_name(a))))?;
    }
    eprintln!(
        "focal stack of {} shifts ({}..={}, {model}) -> {}",
        shifts.len(),
        shifts[0],
        shifts[shifts.len() - 1],
        args.output.display()
    );
    Ok(())
}
