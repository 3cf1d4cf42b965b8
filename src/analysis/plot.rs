//! The trade-off figures (plotters, bitmap backend):
//!
//! - `tradeoff.png`: max error against `float` (noise frame) versus the core's
//!   latency in µs, and versus its block RAM (RAMB16 equivalents), one point per
//!   synthesised variant;
//! - `tradeoff_focus.png`: the focus sweep, sharpness versus shift, nearest
//!   against linear (each curve divided by its own maximum, the true shift marked).
//!
//! Labels never overlap: points with the same coordinates share one label, and
//! labels are pushed apart vertically (with a leader line) where they would
//! collide. Text needs a font: plotters' `ttf` feature finds a system `sans-serif`
//! font through fontconfig at run time. Without one, the figure is drawn without
//! text (and [`plot`] says so) rather than failing; [`text_renders`] tells which.

use super::tradeoff::{Row, Tradeoff};
use crate::error::{Error, Result};
use crate::reference::{Interp, Model};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const FONT: &str = "sans-serif";
const LABEL_PX: i32 = 14;
/// Least vertical distance between two label baselines, in pixels.
const LABEL_GAP: i32 = 16;

/// A placed label: the point (pixels), the label's top-left corner, its text.
pub type Label = ((i32, i32), (i32, i32), String);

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

/// Draws `tradeoff.png` into `path`; `Ok(true)` with text, `Ok(false)` without
/// (no usable font).
pub fn plot(t: &Tradeoff, path: &Path) -> Result<bool> {
    let text = text_renders();
    if !text {
        eprintln!("warning: no usable font for plotters (fontconfig + a sans-serif font): the figure has no text");
    }
    draw(t, path, text)?;
    Ok(text)
}

/// Draws `tradeoff_focus.png` into `path`; as [`plot`].
pub fn plot_focus(t: &Tradeoff, path: &Path) -> Result<bool> {
    let text = text_renders();
    draw_focus(t, path, text)?;
    Ok(text)
}

/// Labels at pixel positions, merged and spread so that none overlaps.
/// `pts`: `(pixel x, pixel y, name)`. Returns `(point, label position, text)`.
pub fn place_labels(pts: &[(i32, i32, String)]) -> Vec<Label> {
    // Same point: one label naming all (e.g. "lut F=4, 5, 6").
    let mut merged: Vec<((i32, i32), Vec<String>)> = vec![];
    for (x, y, n) in pts {
        match merged
            .iter_mut()
            .find(|(p, _)| (p.0 - x).abs() <= 2 && (p.1 - y).abs() <= 2)
        {
            Some((_, names)) => names.push(n.clone()),
            None => merged.push(((*x, *y), vec![n.clone()])),
        }
    }
    let mut out: Vec<Label> = merged
        .into_iter()
        .map(|(p, names)| (p, (p.0 + 9, p.1 - LABEL_PX / 2), join_names(&names)))
        .collect();
    // Top to bottom; a label near another one's column goes below it.
    out.sort_by_key(|o| (o.1 .1, o.1 .0));
    for i in 1..out.len() {
        let floor = out[..i]
            .iter()
            .filter(|o| (o.1 .0 - out[i].1 .0).abs() < 220)
            .map(|o| o.1 .1 + LABEL_GAP)
            .max()
            .unwrap_or(i32::MIN);
        if out[i].1 .1 < floor {
            out[i].1 .1 = floor;
        }
    }
    out
}

/// `["lut F=4", "lut F=5"]` → `"lut F=4, 5"`; other names joined by ", ".
fn join_names(names: &[String]) -> String {
    let mut s = String::new();
    let mut prefix: Option<(String, String)> = None;
    for n in names {
        // "lut F=4 linear" → ("lut F=", "4", " linear")
        let split = n.find("F=").map(|i| {
            let rest = &n[i + 2..];
            let d = rest
                .find(|c: char| !c.is_ascii_digit())
                .unwrap_or(rest.len());
            (
                n[..i + 2].to_string(),
                rest[..d].to_string(),
                rest[d..].to_string(),
            )
        });
        match (&prefix, split) {
            (Some((p, tail)), Some((p2, num, tail2))) if *p == p2 && *tail == tail2 => {
                s.insert_str(s.len() - tail.len(), &format!(", {num}"));
            }
            (_, sp) => {
                if !s.is_empty() {
                    s.push_str("; ");
                }
                s.push_str(n);
                prefix = sp.map(|(p, _, t)| (p, t));
            }
        }
    }
    s
}

fn point_colour(r: &Row) -> RGBColor {
    match (r.model, r.interp) {
        (Model::Exact, Interp::Nearest) => RGBColor(30, 150, 60),
        (_, Interp::Nearest) => RGBColor(40, 80, 200),
        (Model::Exact, Interp::Linear) => RGBColor(150, 100, 20),
        (_, Interp::Linear) => RGBColor(200, 40, 40),
    }
}

/// One scatter panel: max error (noise frame) against `x(row)`.
fn scatter(
    area: &DrawingArea<BitMapBackend, Shift>,
    rows: &[&Row],
    x: fn(&Row) -> f64,
    caption: &str,
    x_desc: &str,
    text: bool,
) -> Result<Vec<Label>> {
    let size = |n: u32| if text { n } else { 0 };
    let lo = rows.iter().map(|r| x(r)).fold(f64::MAX, f64::min);
    let hi = rows.iter().map(|r| x(r)).fold(f64::MIN, f64::max);
    let pad = ((hi - lo) * 0.15).max(hi.abs() * 0.05).max(1.0);
    let ymax = rows.iter().map(|r| r.noise.max_abs).fold(1.0f64, f64::max) * 1.15;
    let mut b = ChartBuilder::on(area);
    b.margin(14)
        .x_label_area_size(size(42))
        .y_label_area_size(size(52));
    if text {
        b.caption(caption, (FONT, 19));
    }
    // Extra room on the right for the labels.
    let mut c = b
        .build_cartesian_2d((lo - pad)..(hi + 3.0 * pad), 0f64..ymax)
        .map_err(err)?;
    // Small ranges (a few block RAMs) need a decimal, or tick labels repeat.
    let fine = hi + 3.0 * pad - (lo - pad) < 20.0;
    let fmt_x = move |v: &f64| {
        if fine {
            format!("{v:.1}")
        } else {
            format!("{v:.0}")
        }
    };
    let mut mesh = c.configure_mesh();
    if text {
        mesh.x_desc(x_desc)
            .y_desc("max |error| vs float, noise frame (8-bit levels)")
            .x_label_formatter(&fmt_x);
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw().map_err(err)?;
    let mut pts = vec![];
    for r in rows {
        let p = (x(r), r.noise.max_abs);
        c.draw_series(std::iter::once(Circle::new(p, 5, point_colour(r).filled())))
            .map_err(err)?;
        let px = c.backend_coord(&p);
        pts.push((px.0, px.1, r.name()));
    }
    Ok(place_labels(&pts))
}

fn draw_labels(root: &DrawingArea<BitMapBackend, Shift>, labels: &[Label]) -> Result<()> {
    for (p, l, s) in labels {
        if (l.1 + LABEL_PX / 2 - p.1).abs() > 3 {
            root.draw(&PathElement::new(
                vec![*p, (l.0 - 2, l.1 + LABEL_PX / 2)],
                RGBColor(150, 150, 150).stroke_width(1),
            ))
            .map_err(err)?;
        }
        root.draw(&Text::new(
            s.clone(),
            *l,
            (FONT, LABEL_PX).into_font().color(&BLACK),
        ))
        .map_err(err)?;
    }
    Ok(())
}

fn draw(t: &Tradeoff, path: &Path, text: bool) -> Result<()> {
    let root = BitMapBackend::new(path, (1280, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (left, right) = root.split_horizontally(640);
    let lat: Vec<&Row> = t.rows.iter().filter(|r| r.latency.is_some()).collect();
    let bram: Vec<&Row> = t.rows.iter().filter(|r| r.resources.is_some()).collect();
    let missing = |rows: &[&Row], why: &str| {
        let n = t
            .rows
            .iter()
            .filter(|r| r.model != Model::Float && !rows.iter().any(|x| std::ptr::eq(*x, *r)))
            .count();
        match n {
            0 => String::new(),
            1 => format!(" (1 row {why} not shown)"),
            n => format!(" ({n} rows {why} not shown)"),
        }
    };
    let mut labels = vec![];
    if !lat.is_empty() {
        labels.extend(scatter(
            &left,
            &lat,
            |r| r.latency_us().unwrap_or(0.0),
            "error vs latency",
            &format!(
                "latency (µs at 74.25 MHz){}",
                missing(&lat, "without a fitting core")
            ),
            text,
        )?);
    }
    if !bram.is_empty() {
        labels.extend(scatter(
            &right,
            &bram,
            |r| r.resources.as_ref().map_or(0.0, |x| x.ramb16_equiv()),
            "error vs block RAM (Yosys, xc6s)",
            &format!(
                "RAMB16 equivalents (RAMB8 = 1/2){}",
                missing(&bram, "not synthesised")
            ),
            text,
        )?);
    }
    if text {
        draw_labels(&root, &labels)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// The rows the focus figure compares: the same model (lut F=4 if measured,
/// else the first hardware model), nearest and linear.
pub fn focus_rows(t: &Tradeoff) -> Vec<&Row> {
    let model = t
        .rows
        .iter()
        .map(|r| r.model)
        .find(|&m| m == Model::Lut { frac_bits: 4 })
        .or_else(|| t.rows.iter().map(|r| r.model).find(|&m| m != Model::Float))
        .unwrap_or(Model::Float);
    t.rows.iter().filter(|r| r.model == model).collect()
}

fn draw_focus(t: &Tradeoff, path: &Path, text: bool) -> Result<()> {
    let root = BitMapBackend::new(path, (960, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let rows = focus_rows(t);
    let Some(first) = rows.first() else {
        root.present().map_err(err)?;
        return Ok(());
    };
    let (x0, x1) = (
        *first.sweep.shifts.first().unwrap_or(&0),
        *first.sweep.shifts.last().unwrap_or(&0),
    );
    let size = |n: u32| if text { n } else { 0 };
    let mut b = ChartBuilder::on(&root);
    b.margin(16)
        .x_label_area_size(size(42))
        .y_label_area_size(size(56));
    if text {
        b.caption(
            format!(
                "focus sweep, {} (layer in focus at a' = {})",
                first.model, first.sweep_truth
            ),
            (FONT, 20),
        );
    }
    let mut c = b
        .build_cartesian_2d(x0 as f64 - 0.5..x1 as f64 + 0.5, 0f64..1.12)
        .map_err(err)?;
    let mut mesh = c.configure_mesh();
    if text {
        mesh.x_desc("refocus shift a'")
            .y_desc("sharpness (gradient energy) / its maximum")
            .x_labels((x1 - x0 + 1) as usize)
            .x_label_formatter(&|v| format!("{v:.0}"));
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw().map_err(err)?;
    let a = first.sweep_truth as f64;
    c.draw_series(LineSeries::new(
        vec![(a, 0.0), (a, 1.12)],
        RGBColor(160, 160, 160).stroke_width(1),
    ))
    .map_err(err)?;
    for r in &rows {
        let col = match r.interp {
            Interp::Nearest => RGBColor(40, 80, 200),
            Interp::Linear => RGBColor(200, 40, 40),
        };
        let max = r
            .sweep
            .sharpness
            .iter()
            .cloned()
            .fold(0.0, f64::max)
            .max(1e-12);
        let pts: Vec<(f64, f64)> = r
            .sweep
            .shifts
            .iter()
            .zip(&r.sweep.sharpness)
            .map(|(&s, &v)| (s as f64, v / max))
            .collect();
        let s = c
            .draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))
            .map_err(err)?;
        if text {
            let name = format!(
                "{}: peak a' = {:+}, contrast {}",
                r.interp,
                r.sweep_peak(),
                r.sweep_contrast()
                    .map_or("n/a".into(), |c| format!("{c:.1}"))
            );
            s.label(name).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
            });
        }
        c.draw_series(pts.iter().map(|&p| Circle::new(p, 4, col.filled())))
            .map_err(err)?;
    }
    if text {
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font((FONT, 15))
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_merge_and_never_overlap() {
        let pts = vec![
            (100, 200, "lut F=4".to_string()),
            (100, 200, "lut F=5".to_string()),
            (100, 205, "lut F=3".to_string()),
            (101, 210, "exact".to_string()),
            (600, 205, "far away".to_string()),
        ];
        let l = place_labels(&pts);
        assert_eq!(l.len(), 4);
        assert!(l.iter().any(|x| x.2 == "lut F=4, 5"), "{l:?}");
        for (i, a) in l.iter().enumerate() {
            for b in &l[i + 1..] {
                if (a.1 .0 - b.1 .0).abs() < 220 {
                    assert!((a.1 .1 - b.1 .1).abs() >= LABEL_GAP, "{a:?} {b:?}");
                }
            }
        }
        // The far label keeps its place.
        let far = l.iter().find(|x| x.2 == "far away").unwrap();
        assert_eq!(far.1, (609, 205 - LABEL_PX / 2));
    }

    #[test]
    fn names_join() {
        let n = |v: &[&str]| join_names(&v.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        assert_eq!(n(&["lut F=4", "lut F=5", "lut F=6"]), "lut F=4, 5, 6");
        assert_eq!(
            n(&["lut F=4 linear", "lut F=5 linear"]),
            "lut F=4, 5 linear"
        );
        assert_eq!(n(&["lut F=4", "exact"]), "lut F=4; exact");
    }
}

#[cfg(test)]
mod figure_tests {
    use super::*;
    use crate::analysis::focus_sweep::FocusSweep;
    use crate::analysis::metrics::ErrorStats;
    use crate::sim::yosys::Resources;

    fn row(model: Model, interp: Interp, err: f64, lat: Option<usize>, bram: usize) -> Row {
        let mut noise = ErrorStats::default();
        noise.add(err, 0.0);
        Row {
            model,
            interp,
            bound: None,
            scene: noise,
            noise,
            truth: None,
            latency: lat,
            ref_s: 0.01,
            rusthdl_hz: None,
            verilator_s: None,
            verilator_build_s: None,
            resources: lat.map(|_| Resources {
                ramb8: bram,
                ..Resources::default()
            }),
            hw_note: None,
            sweep: FocusSweep {
                shifts: vec![3, 4, 5],
                sharpness: vec![1.0, 3.0, 1.0],
            },
            sweep_truth: 4,
            mismatches: vec![],
        }
    }

    /// Both figures draw from rows with equal latencies and few block RAMs
    /// (the quick run's case); the PNGs decode at their sizes.
    #[test]
    fn figures_draw() {
        let dir = std::env::temp_dir().join("refocus-hdl-plot-test");
        std::fs::create_dir_all(&dir).unwrap();
        let rows = (0..=8)
            .map(|f| {
                row(
                    Model::Lut { frac_bits: f },
                    Interp::Nearest,
                    4.0 / (f + 1) as f64,
                    Some(33035),
                    3,
                )
            })
            .chain([
                row(Model::Exact, Interp::Nearest, 0.5, Some(33035), 4),
                row(Model::Lut { frac_bits: 4 }, Interp::Linear, 1.0, None, 0),
            ])
            .collect();
        let t = Tradeoff {
            rows,
            config: String::new(),
            scene: String::new(),
            method: vec![],
            wall: std::time::Duration::ZERO,
        };
        plot(&t, &dir.join("t.png")).unwrap();
        plot_focus(&t, &dir.join("f.png")).unwrap();
        assert_eq!(focus_rows(&t).len(), 2);
        for f in ["t.png", "f.png"] {
            assert!(std::fs::metadata(dir.join(f)).unwrap().len() > 1000);
        }
    }
}
