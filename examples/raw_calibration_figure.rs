//! Writes `docs/raw_calibration.png` from the real light-field-microscope raw
//! (`data/lightfield/GUVExperim1/`, SPEC §8): a crop of the raw with
//! the fitted lens centres (red) and the measured white-image centroids
//! (green), the aligned frame (`prepare --m 10`, the usable M, dark subtracted,
//! white-corrected), and two refocused slices (`lut`, F = 4).
//!
//! `cargo run --release --example raw_calibration_figure [OUT.png] [A1 A2]`

use refocus_hdl::calib::{self, plot, AlignOptions, Calibration, Plane, Resample};
use refocus_hdl::imageio;
use refocus_hdl::reference::{refocus, Frame, Model};
use std::path::Path;

fn real(file: &str) -> String {
    format!(
        "{}/data/lightfield/GUVExperim1/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Nearest-neighbour enlargement by `k`.
fn enlarge(f: &Frame, k: usize) -> Frame {
    Frame::from_fn(f.width * k, f.height * k, f.channels, |x, y, c| {
        f.get(x / k, y / k, c)
    })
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
        .unwrap_or_else(|| "docs/raw_calibration.png".into());
    let shifts: Vec<i64> = if args.len() >= 3 {
        args[1..]
            .iter()
            .map(|a| a.parse().expect("shift"))
            .collect()
    } else {
        vec![0, 8]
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
    let g = found.grid;
    eprintln!(
        "pitch {:.4} × {:.4} px, rotation {:.4}°, {} × {} lenses, residual {:.3} px",
        g.pitch[0], g.pitch[1], g.rotation_deg, g.lenses[0], g.lenses[1], found.residual
    );
    let cal = Calibration::new(&g, found.residual, (raw.width, raw.height), raw.bits);
    let m = 10;
    let opts = AlignOptions {
        m,
        lenses: None,
        resample: Resample::Bilinear,
        full_scale: None,
    };
    let a = calib::align(&raw, &cal, &opts, Some(&white), Some(&dark))?;
    for n in &a.notes {
        eprintln!("{n}");
    }
    // Panel 1: a 140 × 140 crop of the raw at 2×, centres over it.
    let pts: Vec<[f64; 2]> = found.centroids.iter().map(|c| c.2).collect();
    let mut rp = Plane::gray(&raw);
    for (v, d) in rp.data.iter_mut().zip(Plane::gray(&dark).data) {
        *v -= d;
    }
    let (x0, y0) = (148, 148);
    let mut panels = vec![plot::overlay(
        &rp,
        [x0, y0, x0 + 140, y0 + 140],
        2,
        &g,
        &pts,
    )];
    panels.push(rgb(&a.frame));
    for &s in &shifts {
        panels.push(rgb(&refocus(&a.frame, m, s, Model::Lut { frac_bits: 4 })?));
    }
    let side = panels.iter().map(|p| p.height).max().unwrap();
    let panels: Vec<Frame> = panels
        .into_iter()
        .map(|p| {
            if p.height * 2 <= side {
                enlarge(&p, 2)
            } else {
                p
            }
        })
        .collect();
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
        "wrote {out}: raw crop with centres | aligned (m = {m}) | refocused a' = {:?}",
        shifts
    );
    Ok(())
}
