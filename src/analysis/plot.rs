//! The trade-off figure (plotters, bitmap backend): max error against `float`
//! versus the LUT fraction bits `F` (with the proven bound and `exact`), and
//! versus the LUTs Yosys maps the core to.
//!
//! Text needs a font: plotters' `ttf` feature finds a system `sans-serif` font
//! through fontconfig at run time. Without one, the figure is drawn without text
//! (and [`plot`] says so) rather than failing; [`text_renders`] tells which.

use super::tradeoff::{Row, Tradeoff};
use crate::error::{Error, Result};
use crate::reference::Model;
use plotters::prelude::*;
use std::path::Path;

const FONT: &str = "sans-serif";

/// A line of the left panel: name, colour, value of a row.
type Series = (&'static str, RGBColor, fn(&Row) -> f64);

/// Whether plotters can draw text here (a font is found and rasterised).
pub fn text_renders() -> bool {
    let (w, h) = (160u32, 40u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        if root
            .draw(&Text::new(
                "F=4 exact 0.5",
                (4, 8),
                (FONT, 20).into_font().color(&BLACK),
            ))
            .is_err()
        {
            return false;
        }
        if root.present().is_err() {
            return false;
        }
    }
    buf.iter().filter(|&&b| b < 128).count() > 20
}

fn err<E: std::fmt::Debug>(e: E) -> Error {
    Error::Tool(format!("plot: {e:?}"))
}

/// Draws the figure into `path` (PNG); `Ok(true)` with text, `Ok(false)`
/// without (no usable font).
pub fn plot(t: &Tradeoff, path: &Path) -> Result<bool> {
    let text = text_renders();
    if !text {
        eprintln!("warning: no usable font for plotters (fontconfig + a sans-serif font): the figure has no text");
    }
    draw(t, path, text)?;
    Ok(text)
}

fn draw(t: &Tradeoff, path: &Path, text: bool) -> Result<()> {
    let root = BitMapBackend::new(path, (1280, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (left, right) = root.split_horizontally(640);
    let lut: Vec<&Row> = t
        .rows
        .iter()
        .filter(|r| matches!(r.model, Model::Lut { .. }))
        .collect();
    let exact = t.rows.iter().find(|r| r.model == Model::Exact);
    let f_of = |r: &Row| match r.model {
        Model::Lut { frac_bits } => frac_bits as f64,
        _ => 0.0,
    };
    let ymax = t
        .rows
        .iter()
        .flat_map(|r| [r.scene.max_abs, r.noise.max_abs, r.bound.unwrap_or(0.0)])
        .fold(1.0f64, f64::max)
        * 1.1;
    let fmax = lut.iter().map(|r| f_of(r)).fold(1.0, f64::max);
    let label = |s: &str| if text { s.to_string() } else { String::new() };
    let size = |n: u32| if text { n } else { 0 };

    // Left: error versus F.
    {
        let mut b = ChartBuilder::on(&left);
        b.margin(12)
            .x_label_area_size(size(40))
            .y_label_area_size(size(50));
        if text {
            b.caption("max |error| vs float, by LUT fraction bits F", (FONT, 20));
        }
        let mut c = b
            .build_cartesian_2d(-0.3f64..fmax + 0.3, 0f64..ymax)
            .map_err(err)?;
        let mut mesh = c.configure_mesh();
        if text {
            mesh.x_desc("F (fraction bits of the 1/m table)")
                .y_desc("8-bit levels")
                .x_labels(fmax as usize + 1)
                .x_label_formatter(&|v| format!("{v:.0}"));
        } else {
            mesh.x_labels(0).y_labels(0);
        }
        mesh.draw().map_err(err)?;
        let series: [Series; 3] = [
            ("bound (proven)", RGBColor(150, 150, 150), |r| {
                r.bound.unwrap_or(0.0)
            }),
            ("scene max", RGBColor(200, 40, 40), |r| r.scene.max_abs),
            ("noise max", RGBColor(40, 80, 200), |r| r.noise.max_abs),
        ];
        for (name, col, f) in series {
            let pts: Vec<(f64, f64)> = lut.iter().map(|r| (f_of(r), f(r))).collect();
            let s = c
                .draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))
                .map_err(err)?;
            if text {
                s.label(label(name)).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                });
            }
            c.draw_series(pts.iter().map(|&p| Circle::new(p, 4, col.filled())))
                .map_err(err)?;
        }
        if let Some(e) = exact {
            let col = RGBColor(30, 150, 60);
            let s = c
                .draw_series(LineSeries::new(
                    vec![(-0.3, e.noise.max_abs), (fmax + 0.3, e.noise.max_abs)],
                    col.stroke_width(2),
                ))
                .map_err(err)?;
            if text {
                s.label("exact (max, noise)").legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                });
            }
        }
        if text {
            c.configure_series_labels()
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .label_font((FONT, 15))
                .draw()
                .map_err(err)?;
        }
    }

    // Right: error versus LUTs (synthesised variants only).
    let synth: Vec<&Row> = t
        .rows
        .iter()
        .filter(|r| r.model != Model::Float && r.resources.is_some())
        .collect();
    if !synth.is_empty() {
        let luts = |r: &Row| r.resources.as_ref().unwrap().lut as f64;
        let lo = synth.iter().map(|r| luts(r)).fold(f64::MAX, f64::min);
        let hi = synth.iter().map(|r| luts(r)).fold(0.0, f64::max);
        let pad = ((hi - lo) * 0.1).max(10.0);
        let mut b = ChartBuilder::on(&right);
        b.margin(12)
            .x_label_area_size(size(40))
            .y_label_area_size(size(50));
        if text {
            b.caption(
                "max |error| (noise frame) vs LUTs (Yosys, xc6s)",
                (FONT, 20),
            );
        }
        let mut c = b
            .build_cartesian_2d((lo - pad)..(hi + pad), 0f64..ymax)
            .map_err(err)?;
        let mut mesh = c.configure_mesh();
        if text {
            mesh.x_desc("LUTs of refocus_core")
                .y_desc("8-bit levels")
                .x_label_formatter(&|v| format!("{v:.0}"));
        } else {
            mesh.x_labels(0).y_labels(0);
        }
        mesh.draw().map_err(err)?;
        for r in &synth {
            let col = if r.model == Model::Exact {
                RGBColor(30, 150, 60)
            } else {
                RGBColor(40, 80, 200)
            };
            let p = (luts(r), r.noise.max_abs);
            c.draw_series(std::iter::once(Circle::new(p, 5, col.filled())))
                .map_err(err)?;
            if text {
                c.draw_series(std::iter::once(Text::new(
                    r.name(),
                    p,
                    (FONT, 14).into_font().color(&BLACK),
                )))
                .map_err(err)?;
            }
        }
    }
    root.present().map_err(err)?;
    Ok(())
}
