//! The focal stack of the public real raw (`data/lightfield/`, SPEC §8, §11):
//! calibrate the white, then `refocus RAW --calibration --white --dark --m 10
//! --shift=-12..=12 --all-in-focus`. With anchor `centre` (the stack's) the
//! object stays in place: its brightness centroid moves by at most
//! `MAX_SPREAD_PX` over the 25 slices, where `first` (eq. 13) moves it by
//! about 140 px (measured here too, so the test can tell the two apart); the
//! all-in-focus image is one object (one bright connected component) where the
//! central view sees it, where `first`'s falls apart into ring fragments.

use refocus_hdl::calib::{self, AlignOptions, Calibration, Resample};
use refocus_hdl::imageio;
use refocus_hdl::reference::stack::plain::slice;
use refocus_hdl::reference::stack::{all_in_focus, StackConfig};
use refocus_hdl::reference::{Anchor, Frame, Interp, Model};
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_refocus-hdl");
const M: usize = 10;
/// Largest distance between the slices' brightness centroids (anchor centre).
const MAX_SPREAD_PX: f64 = 6.0;

fn real(file: &str) -> String {
    format!(
        "{}/data/lightfield/GUVExperim1/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("real_stack")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> String {
    let o = Command::new(BIN).args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{args:?}: {err}");
    err
}

/// Background: the frame's median luma; the object: what is above it.
fn luma(f: &Frame) -> Vec<f64> {
    (0..f.width * f.height)
        .map(|p| {
            let px = &f.data[p * f.channels..(p + 1) * f.channels];
            px.iter().map(|&v| v as f64).sum::<f64>() / f.channels as f64
        })
        .collect()
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    s[s.len() / 2]
}

/// The brightness centroid of what lies above the median (the background).
fn centroid(f: &Frame) -> [f64; 2] {
    let y = luma(f);
    let bg = median(&y);
    let (mut sw, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for (p, &v) in y.iter().enumerate() {
        let w = (v - bg).max(0.0);
        sw += w;
        sx += w * (p % f.width) as f64;
        sy += w * (p / f.width) as f64;
    }
    [sx / sw, sy / sw]
}

/// Largest distance between two of the centroids.
fn spread(c: &[[f64; 2]]) -> f64 {
    let mut d: f64 = 0.0;
    for a in c {
        for b in c {
            d = d.max(((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt());
        }
    }
    d
}

/// 8-connected components of `mask`, their sizes, largest first.
fn components(mask: &[bool], w: usize, h: usize) -> Vec<usize> {
    let mut seen = vec![false; mask.len()];
    let mut sizes = vec![];
    for s in 0..mask.len() {
        if !mask[s] || seen[s] {
            continue;
        }
        let (mut n, mut stack) = (0, vec![s]);
        seen[s] = true;
        while let Some(p) = stack.pop() {
            n += 1;
            let (x, y) = ((p % w) as i64, (p / w) as i64);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (u, v) = (x + dx, y + dy);
                    if u < 0 || v < 0 || u >= w as i64 || v >= h as i64 {
                        continue;
                    }
                    let q = v as usize * w + u as usize;
                    if mask[q] && !seen[q] {
                        seen[q] = true;
                        stack.push(q);
                    }
                }
            }
        }
        sizes.push(n);
    }
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    sizes
}

#[test]
fn real_stack_stays_in_place_and_its_all_in_focus_is_one_object() {
    let d = dir("stack");
    let (lf, white, dark) = (
        real("Lightfield_GUVExperim1.tif"),
        real("Radiometry_GUVExperim1.tif"),
        real("DarkFrame_GUVExperim1.tif"),
    );
    let cal = d.join("cal.toml");
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    let err = run(&["calibrate", &white, "--dark", &dark, "-o", &s(&cal)]);
    assert!(!err.contains("warning"), "the white is a white: {err}");
    // --white/--dark without --calibration: one line, exit 2, nothing written.
    let lone = d.join("lone.png");
    let o = Command::new(BIN)
        .args([
            "refocus", &lf, "--m", "10", "--shift", "0", "--white", &white,
        ])
        .args(["-o", &s(&lone)])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("--calibration") && e.trim().lines().count() == 1,
        "{e}"
    );
    assert!(!lone.exists());
    let out = d.join("stack");
    run(&[
        "refocus",
        &lf,
        "--calibration",
        &s(&cal),
        "--white",
        &white,
        "--dark",
        &dark,
        "--m",
        "10",
        "--shift=-12..=12",
        "--all-in-focus",
        "-o",
        &s(&out),
    ]);
    // --white/--dark are followed: the same as prepare's alignment + the library.
    let load = |p: &str| imageio::load_raw(Path::new(p)).unwrap();
    let c = Calibration::load(&cal).unwrap();
    let opts = AlignOptions {
        m: M,
        lenses: None,
        resample: Resample::Bilinear,
        full_scale: None,
    };
    let frame = calib::align(
        &load(&lf),
        &c,
        &opts,
        Some(&load(&white)),
        Some(&load(&dark)),
    )
    .unwrap()
    .frame;
    let shifts: Vec<i64> = (-12..=12).collect();
    let cfg = StackConfig {
        shifts: shifts.clone(),
        model: Model::Lut { frac_bits: 4 },
        interp: Interp::Nearest,
        radius: refocus_hdl::reference::focus::DEFAULT_RADIUS,
        anchor: Anchor::Centre,
    };
    let want = all_in_focus(&frame, M, &cfg, 2).unwrap();
    let png = |n: &str| imageio::load_quiet(&out.join(n)).unwrap().0;
    assert_eq!(png("depth.png"), want.depth);
    assert_eq!(png("all_in_focus.png"), want.image);

    // The object stays in place (centre) and drifts (first).
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("slice_"))
        .collect();
    assert_eq!(names.len(), 25);
    let centre: Vec<[f64; 2]> = shifts
        .iter()
        .enumerate()
        .map(|(j, a)| centroid(&png(&format!("slice_{j:02}_a{a:+}.png"))))
        .collect();
    let first: Vec<[f64; 2]> = shifts
        .iter()
        .map(|&a| centroid(&slice(&frame, M, a, cfg.model, cfg.interp, Anchor::First).unwrap()))
        .collect();
    for (j, a) in shifts.iter().enumerate() {
        println!(
            "a' = {a:+3}: centroid centre ({:6.1}, {:6.1}), first ({:6.1}, {:6.1})",
            centre[j][0], centre[j][1], first[j][0], first[j][1]
        );
    }
    let (sc, sf) = (spread(&centre), spread(&first));
    let step = centre.windows(2).map(spread).fold(0.0f64, f64::max);
    println!(
        "centroid spread over the 25 slices: centre {sc:.2} px (neighbours ≤ {step:.2} px), first {sf:.1} px"
    );
    // Measured: centre 4.76 px over a' = −12..=12 (a slow 4 px drift in x as
    // the blur disc widens to ±54 px, plus ±0.5 px from d's rounding at odd
    // a'), neighbouring slices ≤ 1.07 px apart; first 143 px (4.2 px per unit
    // of a' on each axis). The bounds leave room for a change of model.
    assert!(sc <= MAX_SPREAD_PX, "centre: the object moves {sc:.2} px");
    assert!(
        step <= 1.5,
        "centre: neighbouring slices {step:.2} px apart"
    );
    assert!(sf >= 100.0, "first must drift (eq. 13): only {sf:.1} px");

    // One object: the all-in-focus image's bright pixels (above halfway from
    // the median to the 99.9th percentile) form one 8-connected component
    // holding nearly all of them, centred where the central view sees it.
    let (frac, comps) = one_object(&want.image);
    println!(
        "centre all-in-focus: largest component {frac:.3} of the bright pixels; sizes {comps:?}"
    );
    let first_aif = all_in_focus(
        &frame,
        M,
        &StackConfig {
            anchor: Anchor::First,
            ..cfg.clone()
        },
        2,
    )
    .unwrap();
    let (frac_first, comps_first) = one_object(&first_aif.image);
    println!("first all-in-focus: largest component {frac_first:.3}; sizes {comps_first:?}");
    // Measured: centre 0.98 (one ring of 6,975 pixels, the next 49), first
    // 0.377 (ring fragments of 2,815, 2,116, 286, … pixels).
    assert!(frac >= 0.9, "centre: the all-in-focus image is in pieces");
    assert!(frac_first < 0.7, "first should fragment ({frac_first:.3})");
    // The central view (views u, v ∈ {4, 5} of m = 10 averaged), each lens
    // held over its m × m output block: where the object is.
    let cview = Frame::from_fn(frame.width, frame.height, frame.channels, |x, yy, ch| {
        let (s, t) = (x / M * M, yy / M * M);
        let mut sum = 0u32;
        for v in [M / 2 - 1, M / 2] {
            for u in [M / 2 - 1, M / 2] {
                sum += frame.get(s + u, t + v, ch) as u32;
            }
        }
        (sum / 4) as u8
    });
    let (ca, cc) = (centroid(&want.image), centroid(&cview));
    let off = spread(&[ca, cc]);
    println!(
        "all-in-focus centroid ({:.1}, {:.1}), central view ({:.1}, {:.1}): {off:.2} px apart",
        ca[0], ca[1], cc[0], cc[1]
    );
    // Measured 1.3 px (the central view is one lens coarse: m = 10 px).
    assert!(
        off <= 3.0,
        "the all-in-focus object is {off:.2} px off the central view's"
    );
}

/// The largest bright component's share of the bright pixels, and the sizes.
fn one_object(f: &Frame) -> (f64, Vec<usize>) {
    let y = luma(f);
    let bg = median(&y);
    let mut s = y.clone();
    s.sort_by(|a, b| a.total_cmp(b));
    let top = s[s.len() * 999 / 1000];
    let mask: Vec<bool> = y.iter().map(|&v| v > bg + 0.5 * (top - bg)).collect();
    let comps = components(&mask, f.width, f.height);
    let total: usize = comps.iter().sum();
    let frac = comps.first().copied().unwrap_or(0) as f64 / total.max(1) as f64;
    (frac, comps.into_iter().take(8).collect())
}
