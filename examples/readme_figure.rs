//! Writes `docs/figure.png`: the built-in scene's raw sensor frame (a crop, micro
//! images visible) beside the same crop refocused at a' = -5 (background in focus)
//! and a' = 5 (front panel in focus), with the paper's `lut` model (F = 4).
//!
//! `cargo run --release --example readme_figure [OUT.png]`

use refocus_hdl::reference::Anchor;
use refocus_hdl::reference::{refocus, Frame, Model};
use refocus_hdl::{imageio, scene};

fn crop(f: &Frame, x0: usize, y0: usize, w: usize, h: usize) -> Frame {
    Frame::from_fn(w, h, f.channels, |x, y, c| f.get(x0 + x, y0 + y, c))
}

fn main() -> refocus_hdl::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/figure.png".into());
    let sc = scene::default_scene();
    let r = scene::render(&sc);
    let m = sc.camera.m;
    let (x0, y0, w, h) = (186, 96, 288, 192);
    let mut panels = vec![crop(&r.raw, x0, y0, w, h)];
    for a in [-5, 5] {
        let o = refocus(&r.raw, m, a, Model::Lut { frac_bits: 4 }, Anchor::First)?;
        panels.push(crop(&o, x0, y0, w, h));
    }
    let gap = 8;
    let total = panels.len() * w + (panels.len() - 1) * gap;
    let fig = Frame::from_fn(total, h, 3, |x, y, c| {
        let (p, px) = (x / (w + gap), x % (w + gap));
        if px >= w {
            255
        } else {
            panels[p].get(px, y, c)
        }
    });
    imageio::save_png(&fig, std::path::Path::new(&out))?;
    eprintln!("wrote {out}: raw crop | refocused a' = -5 | refocused a' = 5");
    Ok(())
}
