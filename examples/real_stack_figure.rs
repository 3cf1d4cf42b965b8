//! Writes `docs/real_stack.png`: the focal stack of the public real raw
//! (`data/lightfield/GUVExperim1/`, m = 10, a' = −12..=12, anchor `centre`,
//! SPEC §11): three slices (a' = −12, 0, +12), the all-in-focus image and the
//! depth colour map with its legend. The same as
//!
//! ```sh
//! D=data/lightfield/GUVExperim1
//! refocus-hdl calibrate $D/Radiometry_GUVExperim1.tif --dark $D/DarkFrame_GUVExperim1.tif -o cal.toml
//! refocus-hdl refocus $D/Lightfield_GUVExperim1.tif --calibration cal.toml \
//!     --white $D/Radiometry_GUVExperim1.tif --dark $D/DarkFrame_GUVExperim1.tif \
//!     --m 10 --shift=-12..=12 --all-in-focus -o stack/
//! ```
//!
//! `cargo run --release --example real_stack_figure [OUT.png] [ANCHOR]`
//! (`first` draws the same figure with eq. 13's drifting slices, for comparison).

use refocus_hdl::calib::{self, AlignOptions, Calibration, Plane, Resample};
use refocus_hdl::imageio;
use refocus_hdl::reference::depth_legend::depth_colour_legend;
use refocus_hdl::reference::stack::{all_in_focus_with, StackConfig};
use refocus_hdl::reference::{Anchor, Frame, Interp, Model};
use std::path::Path;

fn real(file: &str) -> String {
    format!(
        "{}/data/lightfield/GUVExperim1/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn rgb(f: &Frame) -> Frame {
    Frame::from_fn(f.width, f.height, 3, |x, y, c| {
        f.get(x, y, if f.channels == 1 { 0 } else { c })
    })
}

fn main() -> refocus_hdl::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = args
        .first()
        .cloned()
        .unwrap_or_else(|| "docs/real_stack.png".into());
    let anchor: Anchor = match args.get(1) {
        Some(a) => a.parse().map_err(refocus_hdl::Error::usage)?,
        None => Anchor::Centre,
    };
    let load = |f: &str| imageio::load_raw(Path::new(&real(f)));
    let (white, dark, raw) = (
        load("Radiometry_GUVExperim1.tif")?,
        load("DarkFrame_GUVExperim1.tif")?,
        load("Lightfield_GUVExperim1.tif")?,
    );
    let mut wp = Plane::gray(&white);
    for (a, b) in wp.data.iter_mut().zip(Plane::gray(&dark).data) {
        *a -= b;
    }
    let found = calib::calibrate(&wp)?;
    let cal = Calibration::new(
        &found.grid,
        found.residual,
        (raw.width, raw.height),
        raw.bits,
    );
    let m = 10;
    let opts = AlignOptions {
        m,
        lenses: None,
        resample: Resample::Bilinear,
        full_scale: None,
    };
    let frame = calib::align(&raw, &cal, &opts, Some(&white), Some(&dark))?.frame;
    let cfg = StackConfig {
        shifts: (-12..=12).collect(),
        model: Model::Lut { frac_bits: 4 },
        interp: Interp::Nearest,
        radius: refocus_hdl::reference::focus::DEFAULT_RADIUS,
        anchor,
    };
    let show = [-12i64, 0, 12];
    let mut panels = vec![];
    let aif = all_in_focus_with(&frame, m, &cfg, |j, s| {
        if show.contains(&cfg.shifts[j]) {
            panels.push(rgb(s));
        }
        Ok(())
    })?;
    panels.push(rgb(&aif.image));
    panels.push(depth_colour_legend(&aif.depth, &cfg.shifts));
    let side = panels.iter().map(|p| p.height).max().unwrap_or(0);
    let gap = 8;
    let total: usize = panels.iter().map(|p| p.width).sum::<usize>() + gap * (panels.len() - 1);
    let mut fig = Frame::filled(total, side, 3, 255);
    let mut x = 0;
    for p in &panels {
        for y in 0..p.height {
            for px in 0..p.width {
                for c in 0..3 {
                    fig.set(x + px, y, c, p.get(px, y, c));
                }
            }
        }
        x += p.width + gap;
    }
    imageio::save_png(&fig, Path::new(&out))?;
    eprintln!(
        "slices a' = {show:?}, all-in-focus, depth colour ({anchor}, {} x {} each) -> {out}",
        frame.width, frame.height
    );
    Ok(())
}
