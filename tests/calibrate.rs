//! `calibrate` against raws whose grid is known exactly (the scene raw camera,
//! SPEC §7 extended), against the measured figures of the real
//! light-field-microscope white image (SPEC §8), and its refusals.

use refocus_hdl::calib::{self, Calibration, Grid, Plane};
use refocus_hdl::imageio::{self, RawImage};
use refocus_hdl::scene::raw_camera::{Aperture, RawCamera};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_refocus-hdl");
/// The real raw, shipped in the repository (`data/lightfield/`, BSD-3).
fn real(file: &str) -> String {
    format!(
        "{}/data/lightfield/GUVExperim1/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("calibrate")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[allow(clippy::too_many_arguments)]
fn camera(
    pitch: [f64; 2],
    rot: f64,
    origin: [f64; 2],
    size: (usize, usize),
    aperture: Aperture,
    fill: f64,
    vignetting: f64,
    bits: u32,
    noise: Option<(f64, u64)>,
) -> RawCamera {
    RawCamera {
        grid: Grid {
            pitch,
            rotation_deg: rot,
            origin,
            lenses: [0, 0],
        },
        size,
        aperture,
        fill,
        vignetting,
        bits,
        level: 0.9,
        noise,
    }
}

/// RMS distance between the found grid's centres and the true centres of the
/// same lenses, over every lens the found grid counts.
fn centre_rms(found: &Grid, truth: &Grid) -> f64 {
    let mut ss = 0.0;
    let n = found.lenses[0] * found.lenses[1];
    for j in 0..found.lenses[1] {
        for i in 0..found.lenses[0] {
            let c = found.centre(i as f64, j as f64);
            let t = truth.index_of(c[0], c[1]);
            let tc = truth.centre(t[0].round(), t[1].round());
            ss += (c[0] - tc[0]).powi(2) + (c[1] - tc[1]).powi(2);
        }
    }
    (ss / n as f64).sqrt()
}

#[test]
fn rendered_raws_with_known_grids() {
    // A printed seed varies origin and rotation between the fixed cases.
    let seed: u64 = std::env::var("CALIB_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20261213);
    eprintln!("CALIB_SEED={seed}");
    let mut r = seed;
    let mut rnd = || {
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        (r >> 11) as f64 / (1u64 << 53) as f64
    };
    let cases = [
        // pitch, rotation, aperture, fill, vignetting, bits, noise sigma (LSB)
        ([15.37, 15.37], 1.0, Aperture::Round, 0.95, 0.3, 16, 300.0),
        ([16.6, 16.6], -1.0, Aperture::Square, 0.9, 0.2, 8, 2.0),
        ([15.37, 16.6], 0.3, Aperture::Round, 0.9, 0.5, 16, 100.0),
        ([16.6, 15.37], -0.6, Aperture::Square, 1.0, 0.15, 8, 1.0),
    ];
    for (k, &(pitch, rot, ap, fill, vig, bits, sigma)) in cases.iter().enumerate() {
        let rot = rot * (0.5 + 0.5 * rnd()) * if k % 2 == 0 { 1.0 } else { -1.0 };
        let origin = [3.0 + 20.0 * rnd(), 3.0 + 20.0 * rnd()];
        let size = (420 + 17 * k, 400 - 9 * k);
        let cam = camera(
            pitch,
            rot,
            origin,
            size,
            ap,
            fill,
            vig,
            bits,
            Some((sigma, seed + k as u64)),
        );
        let white = cam.white();
        let found =
            calib::calibrate(&Plane::gray(&white)).unwrap_or_else(|e| panic!("case {k}: {e}"));
        let truth = cam.calibration().unwrap().grid();
        let g = found.grid;
        let what =
            format!("case {k} (rot {rot:.3}, origin {origin:?}): found {g:?}, truth {truth:?}");
        for (a, &p) in pitch.iter().enumerate() {
            let rel = (g.pitch[a] - p).abs() / p;
            assert!(rel <= 1e-3, "pitch {a} off by {:.4} %: {what}", rel * 100.0);
        }
        assert!((g.rotation_deg - rot).abs() <= 0.05, "rotation: {what}");
        let rms = centre_rms(&g, &cam.grid);
        assert!(
            rms <= 0.15,
            "fitted centres {rms:.3} px RMS from the truth: {what}"
        );
        // The measured centroids themselves, against the true centres.
        let mut ss = 0.0;
        for &(_, _, c) in &found.centroids {
            let t = cam.grid.index_of(c[0], c[1]);
            let tc = cam.grid.centre(t[0].round(), t[1].round());
            ss += (c[0] - tc[0]).powi(2) + (c[1] - tc[1]).powi(2);
        }
        let crms = (ss / found.centroids.len() as f64).sqrt();
        assert!(crms <= 0.15, "centroids {crms:.3} px RMS: {what}");
        assert_eq!(g.lenses, truth.lenses, "whole lenses: {what}");
        let o = truth.origin;
        assert!(
            (g.origin[0] - o[0]).hypot(g.origin[1] - o[1]) < 0.15,
            "origin: {what}"
        );
        eprintln!(
            "case {k}: pitch err {:.4}/{:.4} %, rot err {:.4}°, centre RMS {rms:.4} px, centroid RMS {crms:.4}, residual {:.4}",
            (g.pitch[0] / pitch[0] - 1.0) * 100.0,
            (g.pitch[1] / pitch[1] - 1.0) * 100.0,
            g.rotation_deg - rot,
            found.residual
        );
    }
}

#[test]
fn real_white_image_matches_its_measured_grid() {
    let d = dir("real");
    let cal = d.join("cal.toml");
    let plot = d.join("plot.png");
    let out = Command::new(BIN)
        .args(["calibrate", &real("Radiometry_GUVExperim1.tif")])
        .args(["--dark", &real("DarkFrame_GUVExperim1.tif")])
        .args(["-o", s(&cal), "--plot", s(&plot)])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let c = Calibration::load(&cal).unwrap();
    // SPEC §8: 15.39 × 15.41 px measured (nominal 15.38), ~28 × 28 lenses.
    assert!((c.grid.pitch[0] - 15.39).abs() < 0.03, "{c:?}");
    assert!((c.grid.pitch[1] - 15.41).abs() < 0.03, "{c:?}");
    assert!((c.grid.pitch[0] - 15.38).abs() / 15.38 < 0.01, "{c:?}");
    assert!(c.grid.rotation_deg.abs() < 0.3, "{c:?}");
    assert_eq!(c.grid.lenses, [28, 28]);
    assert!(c.grid.residual_px < 0.2, "{c:?}");
    assert_eq!(c.sensor.size, [436, 436]);
    assert_eq!(c.sensor.bits, 16);
    // The file is SPEC §8's and starts with how to regenerate it.
    let text = std::fs::read_to_string(&cal).unwrap();
    assert!(text.starts_with("# "), "{text}");
    assert_eq!(Calibration::parse(&text, "x").unwrap(), c);
    let p = imageio::load_quiet(&plot).unwrap().0;
    assert_eq!((p.width, p.height, p.channels), (872, 872, 3));
}

/// `calibrate` warns when its input is not a white image (SPEC §8,
/// `calib/white_check.rs`): the median std/mean inside each micro image's
/// central disc (radius pitch/4) and the 90th percentile of a lens's
/// brightness against its neighbours'. On the real white both are small and
/// nothing is said; on the light-field raw of the same rig (a vesicle on a
/// dark background) both are large and the warning names the measures, while
/// the grid it finds is still written.
#[test]
fn a_light_field_raw_given_as_the_white_is_warned_about() {
    use refocus_hdl::calib::white_check::{whiteness, MAX_BETWEEN, MAX_WITHIN};
    let d = dir("whiteness");
    let dark = real("DarkFrame_GUVExperim1.tif");
    let mut cvs = vec![];
    for (name, white) in [
        ("Radiometry_GUVExperim1.tif", true),
        ("Lightfield_GUVExperim1.tif", false),
    ] {
        let cal = d.join(format!("{white}.toml"));
        let out = Command::new(BIN)
            .args(["calibrate", &real(name), "--dark", &dark, "-o", s(&cal)])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        println!("{name}: {err}");
        // The library's measure on the same plane and grid.
        let (plane, _) =
            refocus_hdl::cli::calibrate::load_white(Path::new(&real(name)), Some(Path::new(&dark)))
                .unwrap();
        let w = if out.status.success() {
            whiteness(&plane, &Calibration::load(&cal).unwrap().grid())
        } else {
            // No grid in the raw: measure it on the white's grid.
            let wc = d.join("true.toml");
            whiteness(&plane, &Calibration::load(&wc).unwrap().grid())
        };
        println!(
            "{name}: within {:.4} (median central-disc std/mean), between {:.4} (q90 lens vs neighbours), {} lenses",
            w.within, w.between, w.lenses
        );
        cvs.push(w);
        if white {
            assert!(out.status.success() && !err.contains("warning"), "{err}");
            assert!(w.is_white() && w.lenses == 28 * 28, "{w:?}");
        } else {
            assert!(!w.is_white(), "{w:?}");
            if out.status.success() {
                assert!(err.contains("does not look like a white image"), "{err}");
                assert!(err.contains("median std/mean"), "{err}");
                assert!(
                    out.status.success() && cal.is_file(),
                    "a warning, not a refusal"
                );
            }
        }
    }
    // Each limit sits well between the two (a factor ≥ 1.5 either side;
    // measured 0.038 / 0.133 within, 0.0066 / 0.287 between).
    let (w, r) = (cvs[0], cvs[1]);
    assert!(
        w.within * 1.5 <= MAX_WITHIN && MAX_WITHIN * 1.5 <= r.within,
        "{cvs:?}"
    );
    assert!(
        w.between * 1.5 <= MAX_BETWEEN && MAX_BETWEEN * 1.5 <= r.between,
        "{cvs:?}"
    );
}

fn fails(out: &Output, what: &str, d: &Path, keep: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(err.contains(what), "{err:?} should mention {what:?}");
    assert_eq!(err.trim().lines().count(), 1, "one line: {err:?}");
    let mut left: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    let mut keep: Vec<String> = keep.iter().map(|s| s.to_string()).collect();
    keep.sort();
    assert_eq!(left, keep, "nothing written");
}

fn save(img: &RawImage, p: &Path) {
    std::fs::write(p, imageio::encode_raw_png(img).unwrap()).unwrap();
}

fn gray16(w: usize, h: usize, mut f: impl FnMut(usize, usize) -> f64) -> RawImage {
    RawImage {
        width: w,
        height: h,
        channels: 1,
        bits: 16,
        data: (0..w * h)
            .map(|k| f(k % w, k / w).clamp(0.0, 65535.0) as u16)
            .collect(),
    }
}

#[test]
fn no_grid_hexagonal_and_bad_files_are_refused() {
    let d = dir("bad");
    let mut r = 12345u64;
    let noise = gray16(300, 300, |_, _| {
        r = r
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((r >> 33) % 40000) as f64
    });
    save(&noise, &d.join("noise.png"));
    save(&gray16(300, 300, |_, _| 30000.0), &d.join("flat.png"));
    // Hexagonal: rows p·√3/2 apart, every other row offset by p/2.
    let p = 15.0;
    let hex = gray16(300, 300, |x, y| {
        let row = (y as f64 / (p * 0.866)).round();
        let cx = (x as f64 - if row as i64 % 2 == 1 { p / 2.0 } else { 0.0 }) / p;
        let (dx, dy) = ((cx - cx.round()) * p, y as f64 - row * p * 0.866);
        if dx.hypot(dy) < 6.0 {
            40000.0
        } else {
            1000.0
        }
    });
    save(&hex, &d.join("hex.png"));
    let keep = ["noise.png", "flat.png", "hex.png"];
    let cal = |white: &str| {
        Command::new(BIN)
            .args(["calibrate", s(&d.join(white)), "-o", s(&d.join("cal.toml"))])
            .args(["--plot", s(&d.join("plot.png"))])
            .output()
            .unwrap()
    };
    fails(&cal("noise.png"), "no lenslet grid found", &d, &keep);
    fails(&cal("flat.png"), "flat", &d, &keep);
    fails(&cal("hex.png"), "hexagonal", &d, &keep);

    // Calibration files: missing or absurd fields, hexagonal kind.
    let good = "[grid]\nkind = \"rectangular\"\npitch = [15.0, 15.0]\nrotation_deg = 0.0\norigin = [8.0, 8.0]\nlenses = [19, 19]\nresidual_px = 0.1\n[sensor]\nsize = [300, 300]\nbits = 16\n";
    assert!(Calibration::parse(good, "good").is_ok());
    let bad = [
        (
            good.replace("pitch = [15.0, 15.0]\n", ""),
            "missing field `pitch`",
        ),
        (
            good.replace("[15.0, 15.0]", "[1.5, 15.0]"),
            "grid.pitch[0] = 1.5",
        ),
        (
            good.replace("[15.0, 15.0]", "[15.0, nan]"),
            "grid.pitch[1] = NaN",
        ),
        (
            good.replace("rotation_deg = 0.0", "rotation_deg = nan"),
            "grid.rotation_deg",
        ),
        (
            good.replace("\"rectangular\"", "\"hexagonal\""),
            "hexagonal",
        ),
        (
            good.replace("[19, 19]", "[40, 19]"),
            "not inside the 300 × 300 sensor",
        ),
        (good.replace("bits = 16", "bits = 12"), "sensor.bits"),
    ];
    let mut files = keep.to_vec();
    for (k, (text, what)) in bad.iter().enumerate() {
        let name = format!("bad{k}.toml");
        std::fs::write(d.join(&name), text).unwrap();
        files.push(Box::leak(name.clone().into_boxed_str()));
        let out = Command::new(BIN)
            .args([
                "prepare",
                s(&d.join("flat.png")),
                "--calibration",
                s(&d.join(&name)),
            ])
            .args(["--m", "6", "-o", s(&d.join("out.png"))])
            .output()
            .unwrap();
        fails(&out, what, &d, &files);
    }
}
