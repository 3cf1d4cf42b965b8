//! `refocus-hdl calibrate WHITE -o CAL.toml [--dark DARK] [--plot PNG]`.

use crate::calib::{self, plot, Calibration, Plane};
use crate::error::{Error, Result};
use crate::imageio;
use crate::output::check_png_path;
use std::path::{Path, PathBuf};

/// Find the lenslet grid in a white (flat-field) image and write the
/// calibration file of SPEC §8: pitch on both axes, rotation, origin (centre of
/// the first whole micro image), whole-lens counts, RMS residual of the
/// centroids. Rectangular grids only; a hexagonal grid, a flat or a noise image
/// is refused; an image whose micro images are not near-uniform discs (a
/// light-field raw, not a white) is warned about.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The white image (PNG or TIFF, 8 or 16 bit).
    pub white: PathBuf,
    /// Output calibration file (.toml).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Dark frame subtracted from the white image first.
    #[arg(long)]
    pub dark: Option<PathBuf>,
    /// Also draw the white image with the fitted centres (red) and the
    /// measured centroids (green) into this PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Checks an output path ends in `ext` and its directory exists.
pub fn check_out_path(p: &Path, ext: &str) -> Result<()> {
    let ok = p
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if ok.as_deref() != Some(ext) {
        return Err(Error::usage(format!(
            "{}: output must be a .{ext} file",
            p.display()
        )));
    }
    if let Some(d) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
        if !d.is_dir() {
            return Err(Error::usage(format!(
                "{}: directory {} does not exist",
                p.display(),
                d.display()
            )));
        }
    }
    Ok(())
}

/// Loads a white image as one plane, dark frame subtracted.
pub fn load_white(white: &Path, dark: Option<&Path>) -> Result<(Plane, imageio::RawImage)> {
    let raw = imageio::load_raw(white)?;
    let mut p = Plane::gray(&raw);
    if let Some(d) = dark {
        let dr = imageio::load_raw(d)?;
        if (dr.width, dr.height) != (raw.width, raw.height) {
            return Err(Error::input(format!(
                "{}: dark frame is {} × {}, the white image {} × {}",
                d.display(),
                dr.width,
                dr.height,
                raw.width,
                raw.height
            )));
        }
        for (a, b) in p.data.iter_mut().zip(Plane::gray(&dr).data) {
            *a -= b;
        }
    }
    Ok((p, raw))
}

pub fn run(args: Args) -> Result<()> {
    check_out_path(&args.output, "toml")?;
    if let Some(p) = &args.plot {
        check_png_path(p)?;
    }
    let (white, raw) = load_white(&args.white, args.dark.as_deref())?;
    let t = std::time::Instant::now();
    let found = calib::calibrate(&white)
        .map_err(|e| Error::input(format!("{}: {e}", args.white.display())))?;
    let secs = t.elapsed().as_secs_f64();
    // A warning, not a refusal: the grid is measured from the micro images'
    // periodicity, which a bright raw can show too, and a user without a white
    // may want that grid; but its vignetting is not a flat field's.
    let wh = calib::white_check::whiteness(&white, &found.grid);
    if !wh.is_white() {
        use calib::white_check::{MAX_BETWEEN, MAX_WITHIN};
        eprintln!(
            "warning: {} does not look like a white image: its micro images are not near-uniform discs alike (median std/mean {:.3} inside the central discs, a white ≤ {MAX_WITHIN}; 90th percentile lens-to-neighbours difference {:.3}, a white ≤ {MAX_BETWEEN}; {} lenses): calibrate a white (flat-field) image, not a light-field raw",
            args.white.display(),
            wh.within,
            wh.between,
            wh.lenses
        );
    }
    let cal = Calibration::new(
        &found.grid,
        found.residual,
        (raw.width, raw.height),
        raw.bits,
    );
    let mut cmd = format!(
        "refocus-hdl calibrate {} -o {}",
        args.white.display(),
        args.output.display()
    );
    if let Some(d) = &args.dark {
        cmd += &format!(" --dark {}", d.display());
    }
    let text = cal.to_toml(&cmd);
    let plot_png = match &args.plot {
        Some(_) => {
            let pts: Vec<[f64; 2]> = found.centroids.iter().map(|c| c.2).collect();
            let f = plot::overlay(
                &white,
                [0, 0, white.width, white.height],
                2,
                &found.grid,
                &pts,
            );
            Some(imageio::encode_png(&f)?)
        }
        None => None,
    };
    imageio::write_atomic(&args.output, text.as_bytes())?;
    if let (Some(p), Some(bytes)) = (&args.plot, plot_png) {
        imageio::write_atomic(p, &bytes)?;
    }
    let g = &found.grid;
    eprintln!(
        "grid: rectangular, pitch {:.4} × {:.4} px, rotation {:.4}°, origin ({:.3}, {:.3}), {} × {} whole lenses, {} centroids, residual {:.3} px RMS ({:.2} s) -> {}",
        g.pitch[0],
        g.pitch[1],
        g.rotation_deg,
        g.origin[0],
        g.origin[1],
        g.lenses[0],
        g.lenses[1],
        found.centroids.len(),
        found.residual,
        secs,
        args.output.display()
    );
    if let Some(p) = &args.plot {
        eprintln!("plot: {}", p.display());
    }
    Ok(())
}
