//! `refocus-hdl refocus IN -o OUT --m M --shift A [--model M] [--frac-bits F] [--interp I]`.

use super::stack_list::{slice_names, stack_toml, STACK_TOML};
use crate::error::{Error, Result};
use crate::imageio;
use crate::output::check_png_path;
use crate::reference::{self, Frame, Interp, Model, ModelKind};
use std::path::PathBuf;

/// Refocus a raw micro-image frame (PNG or TIFF, 8 or 16 bit, gray or RGB) with
/// the software reference, bit-exact to the hardware for `exact` and `lut`.
///
/// `--shift A` writes one PNG; `--shift A0..=A1` (or `A,B,C`) writes a focal stack, one PNG
/// per shift (`slice_00_a-2.png`, `slice_01_a-1.png`, ...: they sort in index
/// order) and `stack.toml` (index, a', a = a'/m) into the directory `-o` names
/// (created if needed).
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
    /// With a shift range: also write `all_in_focus.png`, `depth.png` (grey =
    /// slice index, 0 = A0) and `depth_colour.png` (SPEC §11).
    #[arg(long)]
    pub all_in_focus: bool,
    /// Focus-measure window radius r ((2r+1)² pixels) for --all-in-focus.
    #[arg(long, default_value_t = reference::focus::DEFAULT_RADIUS)]
    pub focus_radius: usize,
    /// A raw with this calibration (from `calibrate`): aligned first, exactly
    /// as `prepare --m M` with its defaults (and --white/--dark) does.
    #[arg(long)]
    pub calibration: Option<PathBuf>,
    /// With --calibration: white image to divide by, as `prepare --white`.
    #[arg(long)]
    pub white: Option<PathBuf>,
    /// With --calibration: dark frame subtracted first, as `prepare --dark`.
    #[arg(long)]
    pub dark: Option<PathBuf>,
    /// With --all-in-focus: the optics file (SPEC §13); the stack directory
    /// also gets `distance.toml` and a 16-bit `depth_mm.png` (1 mm a level).
    #[arg(long)]
    pub optics: Option<PathBuf>,
    /// Bits per sample of the images written: 8, or 16 (the float model's
    /// fraction kept: level = round(S/m² · 257); exact and lut are 8-bit
    /// results, written ×257). `-o X.tif` writes TIFF (float32 for --model float).
    #[arg(long, default_value_t = 8)]
    pub bits: u32,
    /// With a shift range: also an animated PNG of the slices in shift order
    /// (250 ms each, looping).
    #[arg(long, value_name = "STACK.png")]
    pub animate: Option<PathBuf>,
}

/// One refocused image, encoded as `-o`, `--bits` and the model ask.
fn encode_slice(
    frame: &Frame,
    m: usize,
    a: i64,
    args: &Args,
    model: Model,
    tiff: bool,
) -> Result<Vec<u8>> {
    use super::image_out::{encode_png, encode_tiff, Samples};
    let anchor = "first"; // eq. 13 as written: what this reference computes
    let p = super::image_out::Provenance::new(&args.input)
        .with("m", m)
        .with("shift", a)
        .with("anchor", anchor)
        .with("model", args.model)
        .with("interp", args.interp)
        .with(
            "frac_bits",
            match model {
                Model::Lut { frac_bits } => frac_bits.to_string(),
                _ => "-".into(),
            },
        )
        .with(
            "bits",
            if tiff && model.kind() == ModelKind::Float {
                32
            } else {
                args.bits
            },
        );
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let wide = |v: &[u8]| v.iter().map(|&x| x as u16 * 257).collect::<Vec<u16>>();
    if model.kind() == ModelKind::Float && (tiff || args.bits == 16) {
        let v = match args.interp {
            Interp::Nearest => reference::refocus_float(frame, m, a)?,
            Interp::Linear => reference::refocus_linear_float(frame, m, a)?,
        };
        if tiff {
            let f: Vec<f32> = v.iter().map(|&x| x as f32).collect();
            return encode_tiff(w, h, c, Samples::F32(&f), &p);
        }
        let q: Vec<u16> = v.iter().map(|&x| (x * 257.0).round() as u16).collect();
        return encode_png(w, h, c, Samples::U16(&q), &p);
    }
    let o = reference::refocus_interp(frame, m, a, model, args.interp)?;
    match (tiff, args.bits) {
        (false, 8) => encode_png(w, h, c, Samples::U8(&o.data), &p),
        (false, _) => encode_png(w, h, c, Samples::U16(&wide(&o.data)), &p),
        (true, 8) => encode_tiff(w, h, c, Samples::U8(&o.data), &p),
        (true, _) => encode_tiff(w, h, c, Samples::U16(&wide(&o.data)), &p),
    }
}

pub use super::args::parse_shifts;

pub fn run(args: Args) -> Result<()> {
    if args.calibration.is_none() && (args.white.is_some() || args.dark.is_some()) {
        return Err(Error::usage(
            "--white and --dark correct a raw: they need --calibration CAL.toml (as prepare)",
        ));
    }
    let shifts = parse_shifts(&args.shift)?;
    let is_range = super::args::is_multi(&args.shift);
    let model = super::args::model(args.model, args.frac_bits)?;
    if !(reference::refocus::M_MIN..=reference::refocus::M_MAX).contains(&args.m) {
        return Err(Error::usage(format!(
            "--m {} is out of range {}..={}",
            args.m,
            reference::refocus::M_MIN,
            reference::refocus::M_MAX
        )));
    }
    if args.bits != 8 && args.bits != 16 {
        return Err(Error::usage(format!("--bits {}: 8 or 16", args.bits)));
    }
    let tiff = super::image_out::is_tiff(&args.output);
    if args.all_in_focus && args.bits != 8 {
        return Err(Error::usage(
            "--bits 16 is not available with --all-in-focus (its slices are 8-bit)",
        ));
    }
    if let Some(p) = &args.animate {
        if !is_range || args.all_in_focus {
            return Err(Error::usage(
                "--animate needs a shift range A0..=A1 without --all-in-focus",
            ));
        }
        check_png_path(p)?;
        crate::output::check_not_input(p, &[&args.input])?;
    }
    let mut names: Vec<PathBuf> = slice_names(&shifts)
        .into_iter()
        .map(PathBuf::from)
        .collect();
    names.push(PathBuf::from(STACK_TOML));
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
        if !tiff {
            check_png_path(&args.output)?;
        } else if args.output.is_dir() {
            return Err(Error::usage(format!(
                "{}: is a directory",
                args.output.display()
            )));
        }
        crate::output::check_not_input(&args.output, &[&args.input])?;
    }
    let optics = match &args.optics {
        Some(_) if !args.all_in_focus => {
            return Err(Error::usage(
                "--optics needs --all-in-focus (see also `refocus-hdl distance`)",
            ))
        }
        Some(o) => Some(super::distance::setup(
            o,
            args.m,
            args.calibration.as_deref(),
            false,
            super::distance::DofAperture::Views,
        )?),
        None => None,
    };
    let frame = match &args.calibration {
        Some(cal) => super::prepare::aligned_default(
            &args.input,
            cal,
            args.m,
            args.white.as_deref(),
            args.dark.as_deref(),
        )?,
        None => imageio::load(&args.input)?,
    };
    reference::check_geometry(frame.width, frame.height, args.m)?;
    let limit = (args.m * (frame.width.max(frame.height) / args.m)) as u64;
    super::args::check_shift_limit(&shifts, limit, "--shift", "this image")?;
    if !is_range {
        let bytes = encode_slice(&frame, args.m, shifts[0], &args, model, tiff)?;
        imageio::write_atomic(&args.output, &bytes)?;
        eprintln!(
            "refocused {} at a' = {} ({model}, {}) -> {}",
            args.input.display(),
            shifts[0],
            args.interp,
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
            anchor: crate::reference::Anchor::Centre,
        };
        return super::focal_stack::run(&frame, args.m, &cfg, &args.output, optics.as_ref());
    }
    // All or nothing: each image is staged as it is made, then all move in.
    let mut stack = crate::output::Staged::begin(&args.output, "-o", &names)?;
    let mut frames = vec![];
    for (&a, n) in shifts.iter().zip(&names) {
        stack.put(n, &encode_slice(&frame, args.m, a, &args, model, false)?)?;
        if args.animate.is_some() {
            frames.push(reference::refocus_interp(
                &frame,
                args.m,
                a,
                model,
                args.interp,
            )?);
        }
    }
    // The index → shift list beside the slices (SPEC §11).
    let list = stack_toml(
        args.m,
        &shifts,
        model,
        args.interp,
        reference::Anchor::First,
    );
    stack.put(&names[shifts.len()], list.as_bytes())?;
    if let Some(p) = &args.animate {
        let prov = super::image_out::Provenance::new(&args.input)
            .with("m", args.m)
            .with(
                "shift",
                format!("{}..={}", shifts[0], shifts[shifts.len() - 1]),
            )
            .with("model", args.model)
            .with("interp", args.interp);
        // Staged with the slices' bytes ready, written just before they move in.
        let bytes = super::image_out::encode_apng(&frames, 250, &prov)?;
        stack.commit()?;
        imageio::write_atomic(p, &bytes)?;
        eprintln!("animated PNG of {} slices -> {}", frames.len(), p.display());
    } else {
        stack.commit()?;
    }
    eprintln!(
        "focal stack of {} shifts ({}..={}, {model}, {}) -> {}",
        shifts.len(),
        shifts[0],
        shifts[shifts.len() - 1],
        args.interp,
        args.output.display()
    );
    Ok(())
}
