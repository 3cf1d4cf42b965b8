//! `refocus-hdl views RAW (--m M | --calibration CAL.toml --m M) -o DIR
//! [--mosaic] [--epi row=Y|col=X ...]`: the sub-aperture views and epipolar
//! images of SPEC §1, written all or nothing.

use crate::error::{Error, Result};
use crate::imageio;
use crate::reference::views::{epi, mosaic, view, view_name, EpiLine};
use std::path::PathBuf;

/// Write the m × m sub-aperture views (`view_vVV_uUU.png`: view (u, v) is every
/// m-th pixel from (u, v), SPEC §1), and optionally their mosaic and epipolar
/// images, into a directory.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// An aligned frame (n_s·m × n_t·m), or a raw with --calibration.
    pub input: PathBuf,
    /// Pixels per side of one micro image (2..=16).
    #[arg(long)]
    pub m: usize,
    /// A raw with this calibration: aligned first, as `prepare --m M` does.
    #[arg(long)]
    pub calibration: Option<PathBuf>,
    /// Output directory.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also `mosaic.png`: every view, view (u, v) at (u·n_s, v·n_t).
    #[arg(long)]
    pub mosaic: bool,
    /// Also an epipolar image through frame row Y (`epi_row_YYYY.png`, n_s × m:
    /// row u = view u) or column X (`epi_col_XXXX.png`, m × n_t); repeatable.
    #[arg(long, value_name = "row=Y|col=X")]
    pub epi: Vec<String>,
}

pub fn run(args: Args) -> Result<()> {
    let m = args.m;
    if !(crate::reference::refocus::M_MIN..=crate::reference::refocus::M_MAX).contains(&m) {
        return Err(Error::usage(format!("--m {m} is out of range 2..=16")));
    }
    let lines = args
        .epi
        .iter()
        .map(|s| EpiLine::parse(s))
        .collect::<Result<Vec<_>>>()?;
    let mut names: Vec<PathBuf> = (0..m * m)
        .map(|i| PathBuf::from(format!("{}.png", view_name(i % m, i / m))))
        .collect();
    if args.mosaic {
        names.push("mosaic.png".into());
    }
    for l in &lines {
        names.push(format!("{}.png", l.name()).into());
    }
    crate::output::validate(&args.output, "-o", &names)?;
    let frame = match &args.calibration {
        Some(cal) => super::prepare::aligned_default(&args.input, cal, m, None, None)?,
        None => imageio::load(&args.input)?,
    };
    crate::reference::check_geometry(frame.width, frame.height, m)?;
    for l in &lines {
        l.check(frame.width, frame.height)?;
    }
    let mut tree = crate::output::Tree::new(&args.output, "-o");
    let mut images = Vec::with_capacity(names.len());
    for v in 0..m {
        for u in 0..m {
            images.push(view(&frame, m, u, v));
        }
    }
    if args.mosaic {
        images.push(mosaic(&frame, m));
    }
    for &l in &lines {
        images.push(epi(&frame, m, l));
    }
    let prov = super::image_out::Provenance::new(&args.input).with("m", m);
    for (i, (n, img)) in names.iter().zip(&images).enumerate() {
        let p = if i < m * m {
            prov.clone()
                .with("view", format!("u={} v={}", i % m, i / m))
        } else {
            prov.clone().with("image", n.display())
        };
        tree.add(n, super::image_out::frame_png(img, &p)?);
    }
    tree.commit()?;
    eprintln!(
        "{} views of {} x {} (m = {m}){}{} -> {}",
        m * m,
        frame.width / m,
        frame.height / m,
        if args.mosaic { " + mosaic.png" } else { "" },
        if lines.is_empty() {
            String::new()
        } else {
            format!(" + {} EPI(s)", lines.len())
        },
        args.output.display()
    );
    Ok(())
}
