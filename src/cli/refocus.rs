//! `refocus-hdl refocus IN -o OUT --m M --shift A [--model M] [--frac-bits F] [--interp I]
//! [--anchor centre|first]`.

use super::render::{check_png_path, shift_name};
use crate::error::{Error, Result};
use crate::imageio;
use crate::reference::{self, Anchor, Interp, ModelKind};
use std::path::PathBuf;

/// Refocus a raw micro-image frame (PNG or TIFF, 8 or 16 bit, gray or RGB) with
/// the software reference, bit-exact to the hardware for `exact` and `lut`.
///
/// `--shift A` writes one PNG; `--shift A0..=A1` (or `A,B,C`) writes a focal stack, one PNG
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
    /// Shift a' in upsampled pixels per view (any sign), or a range `A0..=A1`
    /// or list `A,B,C` for a focal stack (at most 4096, no repeats).
    #[arg(long, allow_hyphen_values = true)]
    pub shift: String,
    /// Arithmetic model (SPEC §3): float, exact or lut (the paper's).
    #[arg(long, default_value = "lut")]
    pub model: ModelKind,
    /// Fraction bits F of the lut model's 1/m table (0..=12, default 4; lut only).
    #[arg(long)]
    pub frac_bits: Option<u32>,
    /// Upsampling between lenses: nearest (the paper's, SPEC §2) or linear (SPEC §9).
    #[arg(long, default_value = "nearest")]
    pub interp: Interp,
    /// Which view stays in place (SPEC §2): centre (registered slices) or
    /// first (eq. 13 exactly, the paper's worked cases).
    #[arg(long, default_value = "centre")]
    pub anchor: Anchor,
    /// With a shift range: also write `all_in_focus.png`, `depth.png` (grey =
    /// slice index, 0 = A0) and `depth_colour.png` (SPEC §11).
    #[arg(long)]
    pub all_in_focus: bool,
    /// Focus-measure window radius r ((2r+1)² pixels) for --all-in-focus.
    #[arg(long, default_value_t = reference::focus::DEFAULT_RADIUS)]
    pub focus_radius: usize,
    /// A raw with this calibration (from `calibrate`): aligned first, exactly
    /// as `prepare --m M` with its defaults does.
    #[arg(long)]
    pub calibration: Option<PathBuf>,
}

pub use super::args::parse_shifts;

pub fn run(args: Args) -> Result<()> {
    let shifts = parse_shifts(&args.shift)?;
    let is_range = super::args::is_multi(&args.shift);
    let model = super::args::model(args.model, args.frac_bits)?;
    if !(reference::refocus::M_MIN..=reference::refocus::M_MAX).contains(&args.m) {
        return Err(Error::usage(format!(
            "--m {} is out of range 2..=16",
            args.m
        )));
    }
    let names: Vec<PathBuf> = shifts
        .iter()
        .map(|&a| PathBuf::from(format!("{}.png", shift_name(a))))
        .collect();
    if is_range {
        if args.output.exists() && !args.output.is_dir() {
            return Err(Error::usage(format!(
                "{}: a shift range or list writes a directory, but this is a file",
                args.output.display()
            )));
        }
        crate::output::validate(&args.output, "-o", &names)?;
        for n in &names {
            crate::output::check_not_input(&args.output.join(n), &[&args.input])?;
        }
    } else if args.all_in_focus {
        return Err(Error::usage(
            "--all-in-focus needs a shift range A0..=A1 (and -o a directory)",
        ));
    } else {
        check_png_path(&args.output)?;
        crate::output::check_not_input(&args.output, &[&args.input])?;
    }
    let frame = match &args.calibration {
        Some(cal) => super::prepare::aligned_default(&args.input, cal, args.m)?,
        None => imageio::load(&args.input)?,
    };
    reference::check_geometry(frame.width, frame.height, args.m)?;
    let limit = (args.m * (frame.width.max(frame.height) / args.m)) as u64;
    super::args::check_shift_limit(&shifts, limit, "--shift", "this image")?;
    if !is_range {
        let o =
            reference::refocus_interp(&frame, args.m, shifts[0], model, args.interp, args.anchor)?;
        imageio::save_png(&o, &args.output)?;
        eprintln!(
            "refocused {} at a' = {} ({model}, {}, anchor {}) -> {}",
            args.input.display(),
            shifts[0],
            args.interp,
            args.anchor,
            args.output.display()
        );
        return Ok(());
    }
    if args.all_in_focus {
        let cfg = reference::stack::StackConfig {
            shifts,
            model,
            interp: args.interp,
            radius: args.focus_radius,
        };
        return super::focal_stack::run(&frame, args.m, &cfg, &args.output);
    }
    // All or nothing: each image is staged as it is made, then all move in.
    let mut stack = crate::output::Staged::begin(&args.output, "-o", &names)?;
    for (&a, n) in shifts.iter().zip(&names) {
        let o = reference::refocus_interp(&frame, args.m, a, model, args.interp, args.anchor)?;
        stack.put(n, &imageio::encode_png(&o)?)?;
    }
    stack.commit()?;
    eprintln!(
        "focal stack of {} shifts ({}..={}, {model}, {}, anchor {}) -> {}",
        shifts.len(),
        shifts[0],
        shifts[shifts.len() - 1],
        args.interp,
        args.anchor,
        args.output.display()
    );
    Ok(())
}
