//! `refocus-hdl prepare RAW --calibration CAL.toml --m M -o ALIGNED.png [...]`.

use crate::calib::{align, AlignOptions, Calibration, Resample};
use crate::error::{Error, Result};
use crate::imageio;
use crate::output::check_png_path;
use crate::reference::Frame;
use std::path::{Path, PathBuf};

/// Resample a raw into the aligned frame every other command takes (SPEC §8):
/// the central M × M of every whole micro image, on the sensor's pixel pitch,
/// turned with the grid, 8 bits. The output goes unchanged into `refocus`,
/// `generate --tb-data`, `simulate` and the Verilog testbenches.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The raw (PNG or TIFF, 8 or 16 bit, gray or RGB).
    pub raw: PathBuf,
    /// The calibration file written by `calibrate`.
    #[arg(long)]
    pub calibration: PathBuf,
    /// Pixels per side of an aligned micro image (2..=16, at most the pitch).
    #[arg(long)]
    pub m: usize,
    /// Output PNG (8-bit).
    #[arg(short, long)]
    pub output: PathBuf,
    /// A centred window of NX,NY lenses (default: all whole lenses).
    #[arg(long, value_name = "NX,NY")]
    pub lenses: Option<String>,
    /// White image: divide by its gain (normalised in each micro image).
    #[arg(long)]
    pub white: Option<PathBuf>,
    /// Dark frame subtracted first (from the raw and the white image).
    #[arg(long)]
    pub dark: Option<PathBuf>,
    /// How to sample between raw pixels.
    #[arg(long, value_enum, default_value = "bilinear")]
    pub resample: Resample,
    /// The level that becomes 255 (default: 255 for 8-bit raws, the 99.9th
    /// percentile of the aligned values for 16-bit raws).
    #[arg(long)]
    pub full_scale: Option<f64>,
}

/// `NX,NY`.
pub fn parse_lenses(s: &str) -> Result<(usize, usize)> {
    let bad = || {
        Error::usage(format!(
            "--lenses '{s}': expected NX,NY (two positive integers)"
        ))
    };
    let (a, b) = s.split_once(',').ok_or_else(bad)?;
    let p = |t: &str| t.trim().parse::<usize>().map_err(|_| bad());
    Ok((p(a)?, p(b)?))
}

/// Loads the raw and its calibration and aligns it; prints the 8-bit rule and
/// any warning. (Also what `refocus --calibration` calls.)
pub fn aligned_frame(
    raw: &Path,
    calibration: &Path,
    opts: &AlignOptions,
    white: Option<&Path>,
    dark: Option<&Path>,
) -> Result<Frame> {
    let cal = Calibration::load(calibration)?;
    crate::calib::align::check_m(opts.m, &cal.grid())?;
    let r = imageio::load_raw(raw)?;
    let name = |p: &Path, e: Error| Error::input(format!("{}: {e}", p.display()));
    let w = white.map(imageio::load_raw).transpose()?;
    let d = dark.map(imageio::load_raw).transpose()?;
    let a = align(&r, &cal, opts, w.as_ref(), d.as_ref()).map_err(|e| match e {
        Error::Input(_) => name(raw, e),
        e => e,
    })?;
    for n in &a.notes {
        eprintln!("{n}");
    }
    Ok(a.frame)
}

/// [`aligned_frame`] with `prepare`'s defaults (all lenses, bilinear) and its
/// `--white`/`--dark`: what `refocus --calibration` uses.
pub fn aligned_default(
    raw: &Path,
    calibration: &Path,
    m: usize,
    white: Option<&Path>,
    dark: Option<&Path>,
) -> Result<Frame> {
    let opts = AlignOptions {
        m,
        lenses: None,
        resample: Resample::Bilinear,
        full_scale: None,
    };
    aligned_frame(raw, calibration, &opts, white, dark)
}

pub fn run(args: Args) -> Result<()> {
    check_png_path(&args.output)?;
    let lenses = args.lenses.as_deref().map(parse_lenses).transpose()?;
    let opts = AlignOptions {
        m: args.m,
        lenses,
        resample: args.resample,
        full_scale: args.full_scale,
    };
    let t = std::time::Instant::now();
    let f = aligned_frame(
        &args.raw,
        &args.calibration,
        &opts,
        args.white.as_deref(),
        args.dark.as_deref(),
    )?;
    imageio::save_png(&f, &args.output)?;
    eprintln!(
        "aligned {} ({} × {} lenses, m = {}, {:?}) -> {} ({} × {}, {:.3} s)",
        args.raw.display(),
        f.width / args.m,
        f.height / args.m,
        args.m,
        args.resample,
        args.output.display(),
        f.width,
        f.height,
        t.elapsed().as_secs_f64()
    );
    Ok(())
}
