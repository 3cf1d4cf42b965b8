//! `prepare` (SPEC §8 alignment) against the ideal aligned frame of raws with
//! a known grid (the scene raw camera), within a derived resampling bound; on
//! the real raw: the white image's micro images land centred in their blocks,
//! `refocus --calibration` equals prepare + the reference, and the exported
//! `refocus_core` in Verilator refocuses the prepared real frame bit for bit.

mod common;
use refocus_hdl::calib::{self, AlignOptions, Calibration, Grid, Resample};
use refocus_hdl::hdl::core::{plan, CoreConfig};
use refocus_hdl::imageio::{self, RawImage};
use refocus_hdl::reference::{self, Frame, Model};
use refocus_hdl::scene::raw_camera::{Aperture, RawCamera, EDGE};
use refocus_hdl::sim::engine::{Engine, Job};
use refocus_hdl::sim::stimulus::StreamTiming;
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
        .join("prepare")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn ok(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{err}");
    err
}

/// Per-lens brightness in 0.3..1, from the lens indices.
fn lens_level(i: i64, j: i64) -> f64 {
    let h = (i.wrapping_mul(73856093) ^ j.wrapping_mul(19349663)).rem_euclid(1000);
    0.3 + 0.7 * h as f64 / 999.0
}

/// Case: a raw of constant-per-lens content under vignetting. Inside the
/// aperture the raw is `f = F·a·(1 − k·r²/Q)`, `Q = px·py/4` (plus a constant
/// from the pixel-area average), so `f_xx = f_yy = −2kFa/Q` and bilinear
/// interpolation is off by at most `(|f_xx| + |f_yy|)/8 = kFa/(2Q)`; the raw's
/// rounding adds ½ raw LSB. Nearest sampling moves at most √2/2 px, so it is off
/// by at most `|∇f|·√2/2`, `|∇f| ≤ 2kFa·r/Q`. The 8-bit output is then
/// `round(x)` of a value `x` within `d` of the ideal's `round(y)` argument, so
/// `|out − ideal| ≤ ⌊d⌋ + 1`.
#[test]
fn rendered_raws_prepare_to_the_ideal_frame_within_the_bound() {
    struct Case {
        pitch: [f64; 2],
        rot: f64,
        origin: [f64; 2],
        aperture: Aperture,
        vig: f64,
        bits: u32,
        m: usize,
    }
    let cases = [
        Case {
            pitch: [15.37, 15.37],
            rot: 0.7,
            origin: [11.3, 9.8],
            aperture: Aperture::Round,
            vig: 0.3,
            bits: 8,
            m: 7,
        },
        Case {
            pitch: [16.6, 16.6],
            rot: -0.9,
            origin: [12.7, 14.1],
            aperture: Aperture::Square,
            vig: 0.2,
            bits: 16,
            m: 12,
        },
        Case {
            pitch: [16.6, 15.37],
            rot: 0.35,
            origin: [9.05, 20.4],
            aperture: Aperture::Square,
            vig: 0.4,
            bits: 8,
            m: 11,
        },
    ];
    for (k, c) in cases.iter().enumerate() {
        let cam = RawCamera {
            grid: Grid {
                pitch: c.pitch,
                rotation_deg: c.rot,
                origin: c.origin,
                lenses: [0, 0],
            },
            size: (300, 260),
            aperture: c.aperture,
            fill: 1.0,
            vignetting: c.vig,
            bits: c.bits,
            level: 0.9,
            noise: None,
        };
        let raw = cam.render(1, &|i, j, _, _, _| lens_level(i, j));
        let cal = cam.calibration().unwrap();
        let g = cal.grid();
        let fullraw = ((1u32 << c.bits) - 1) as f64;
        let (m, hm) = (c.m, (c.m as f64 - 1.0) / 2.0);
        let q = c.pitch[0] * c.pitch[1] / 4.0;
        // The bound applies where every raw pixel used (and its area samples)
        // is inside the aperture: check that first.
        let pmin = c.pitch[0].min(c.pitch[1]);
        let reach = match c.aperture {
            Aperture::Round => hm * 2f64.sqrt() + 1.375 * 2f64.sqrt(),
            Aperture::Square => hm + 1.375 * 1.02,
        };
        assert!(
            reach <= pmin / 2.0 - EDGE / 2.0,
            "case {k}: M = {m} reaches the edge"
        );
        let big_f = 0.9 * fullraw;
        let rmax = hm * 2f64.sqrt() + 0.5 * 2f64.sqrt();
        for resample in [Resample::Bilinear, Resample::Nearest] {
            let opts = AlignOptions {
                m,
                lenses: None,
                resample,
                full_scale: Some(fullraw),
            };
            let a = calib::align(&raw, &cal, &opts, None, None).unwrap();
            let scale = 255.0 / fullraw;
            let d = match resample {
                Resample::Bilinear => (0.5 + c.vig * big_f / (2.0 * q)) * scale,
                Resample::Nearest => {
                    (0.5 + 2.0 * c.vig * big_f * rmax / q * 2f64.sqrt() / 2.0) * scale
                }
            } + 0.01;
            let bound = d.floor() as i64 + 1;
            let (mut worst, mut sum) = (0i64, 0i64);
            let f = &a.frame;
            for y in 0..f.height {
                for x in 0..f.width {
                    let (li, lj, u, v) = (x / m, y / m, x % m, y % m);
                    let ctr = g.centre(li as f64, lj as f64);
                    let t = cam.grid.index_of(ctr[0], ctr[1]);
                    let (ti, tj) = (t[0].round() as i64, t[1].round() as i64);
                    let o = g.turn(u as f64 - hm, v as f64 - hm);
                    let p = [ctr[0] + o[0], ctr[1] + o[1]];
                    let val = big_f * lens_level(ti, tj) * cam.pixel_gain(p[0], p[1]);
                    let ideal = (val * scale + 0.5).floor() as i64;
                    let e = (f.get(x, y, 0) as i64 - ideal).abs();
                    worst = worst.max(e);
                    sum += e;
                }
            }
            let mean = sum as f64 / (f.width * f.height) as f64;
            eprintln!(
                "case {k} {resample:?}: {} × {} lenses, M = {m}, max |err| {worst} (bound {bound}), mean {mean:.3}",
                g.lenses[0], g.lenses[1]
            );
            assert!(worst <= bound, "case {k} {resample:?}: {worst} > {bound}");
            if resample == Resample::Bilinear {
                assert!(mean < 0.5, "case {k}: mean error {mean}");
            }
            assert_eq!((f.width, f.height), (g.lenses[0] * m, g.lenses[1] * m));
        }
    }
}

/// `render --raw` writes a raw, its white image and exact grid; `prepare` of
/// that raw through the command line equals the library's alignment, and
/// `calibrate` of the white finds the written grid.
#[test]
fn render_raw_then_calibrate_and_prepare_on_the_command_line() {
    let d = dir("cli");
    let scene = d.join("scene.toml");
    std::fs::write(
        &scene,
        "[camera]\nm = 8\nlenses = [30, 26]\nchannels = 1\n\n[[layer]]\nshift = 3\ntexture = { kind = \"checker\", period = 16 }\n\n\
         [raw]\npitch = [15.37, 15.37]\nrotation_deg = -0.8\norigin = [12.4, 10.9]\nsize = [436, 400]\n\
         aperture = \"round\"\nfill = 0.95\nvignetting = 0.3\nbits = 16\nnoise = { sigma = 150, seed = 7 }\n",
    )
    .unwrap();
    let (aligned, raw) = (d.join("aligned.png"), d.join("raw.png"));
    ok(&run(&[
        "render",
        s(&scene),
        "-o",
        s(&aligned),
        "--raw",
        s(&raw),
    ]));
    let (white, grid) = (d.join("raw_white.png"), d.join("raw_grid.toml"));
    let truth = Calibration::load(&grid).unwrap();
    let cal = d.join("cal.toml");
    ok(&run(&["calibrate", s(&white), "-o", s(&cal)]));
    let found = Calibration::load(&cal).unwrap();
    assert_eq!(found.grid.lenses, truth.grid.lenses);
    assert!(
        (found.grid.pitch[0] / 15.37 - 1.0).abs() < 1e-3,
        "{found:?}"
    );
    assert!((found.grid.rotation_deg + 0.8).abs() < 0.05, "{found:?}");
    let out = d.join("prep.png");
    let err = ok(&run(&[
        "prepare",
        s(&raw),
        "--calibration",
        s(&cal),
        "--m",
        "8",
        "-o",
        s(&out),
    ]));
    assert!(err.contains("16-bit samples to 8 bits"), "{err}");
    let got = imageio::load_quiet(&out).unwrap().0;
    let r = imageio::load_raw(&raw).unwrap();
    assert_eq!(r.bits, 16);
    let opts = AlignOptions {
        m: 8,
        lenses: None,
        resample: Resample::Bilinear,
        full_scale: None,
    };
    let want = calib::align(&r, &found, &opts, None, None).unwrap().frame;
    assert_eq!(got, want);
    // A centred window of lenses is the matching crop of the full frame.
    let win = d.join("win.png");
    ok(&run(&[
        "prepare",
        s(&raw),
        "--calibration",
        s(&cal),
        "--m",
        "8",
        "-o",
        s(&win),
        "--lenses",
        "10,7",
        "--full-scale",
        "60000",
    ]));
    let w = imageio::load_quiet(&win).unwrap().0;
    assert_eq!((w.width, w.height), (80, 56));
    let full = calib::align(
        &r,
        &found,
        &AlignOptions {
            full_scale: Some(60000.0),
            ..opts
        },
        None,
        None,
    )
    .unwrap()
    .frame;
    let (i0, j0) = (
        (found.grid.lenses[0] - 10) / 2,
        (found.grid.lenses[1] - 7) / 2,
    );
    let crop = Frame::from_fn(80, 56, 1, |x, y, c| full.get(i0 * 8 + x, j0 * 8 + y, c));
    assert_eq!(w, crop);
}

/// Block centroids of an aligned frame, relative to the block centres, for
/// blocks at least half as bright as the brightest.
fn block_offsets(f: &Frame, m: usize) -> Vec<f64> {
    let (nx, ny) = (f.width / m, f.height / m);
    let mean = |i: usize, j: usize| {
        (0..m * m)
            .map(|k| f.get(i * m + k % m, j * m + k / m, 0) as f64)
            .sum::<f64>()
    };
    let top = (0..nx * ny)
        .map(|k| mean(k % nx, k / nx))
        .fold(0.0, f64::max);
    let mut out = vec![];
    for j in 0..ny {
        for i in 0..nx {
            if mean(i, j) < 0.5 * top {
                continue;
            }
            let lo = (0..m * m)
                .map(|k| f.get(i * m + k % m, j * m + k / m, 0))
                .min()
                .unwrap() as f64;
            let (mut sw, mut sx, mut sy) = (0.0, 0.0, 0.0);
            for k in 0..m * m {
                let w = f.get(i * m + k % m, j * m + k / m, 0) as f64 - lo;
                sw += w;
                sx += w * (k % m) as f64;
                sy += w * (k / m) as f64;
            }
            let h = (m as f64 - 1.0) / 2.0;
            out.push((sx / sw - h).hypot(sy / sw - h));
        }
    }
    out
}

#[test]
fn real_raw_aligns_refocuses_and_matches_the_verilog_core() {
    let d = dir("real");
    let cal = d.join("cal.toml");
    let (white, dark, lf) = (
        real("Radiometry_GUVExperim1.tif"),
        real("DarkFrame_GUVExperim1.tif"),
        real("Lightfield_GUVExperim1.tif"),
    );
    let t0 = std::time::Instant::now();
    ok(&run(&["calibrate", &white, "--dark", &dark, "-o", s(&cal)]));
    // The white image with its own calibration: every bright micro image
    // centred in its block.
    let wp = d.join("white15.png");
    let err = ok(&run(&[
        "prepare",
        &white,
        "--calibration",
        s(&cal),
        "--m",
        "15",
        "--dark",
        &dark,
        "-o",
        s(&wp),
    ]));
    assert!(
        err.contains("usable M is"),
        "M = 15 exceeds the bright area: {err}"
    );
    let wf = imageio::load_quiet(&wp).unwrap().0;
    assert_eq!((wf.width, wf.height), (420, 420));
    let mut offs = block_offsets(&wf, 15);
    offs.sort_by(|a, b| a.total_cmp(b));
    let (med, max) = (offs[offs.len() / 2], offs[offs.len() - 1]);
    eprintln!(
        "white, M = 15: {} bright blocks, centroid offset median {med:.3} px, max {max:.3} px",
        offs.len()
    );
    assert!(offs.len() > 600);
    assert!(med <= 0.25 && max <= 0.4, "median {med}, max {max}");

    // refocus --calibration = prepare, then the reference (one shift, a stack).
    let m = 10;
    let prep = d.join("lf10.png");
    let err = ok(&run(&[
        "prepare",
        &lf,
        "--calibration",
        s(&cal),
        "--m",
        "10",
        "-o",
        s(&prep),
    ]));
    assert!(!err.contains("warning"), "M = 10 is the usable M: {err}");
    let frame = imageio::load_quiet(&prep).unwrap().0;
    let one = d.join("a3.png");
    ok(&run(&[
        "refocus",
        &lf,
        "--calibration",
        s(&cal),
        "--m",
        "10",
        "--shift",
        "3",
        "-o",
        s(&one),
    ]));
    let want = reference::refocus(&frame, m, 3, Model::Lut { frac_bits: 4 }).unwrap();
    assert_eq!(imageio::load_quiet(&one).unwrap().0, want);
    let stack = d.join("stack");
    ok(&run(&[
        "refocus",
        &lf,
        "--calibration",
        s(&cal),
        "--m",
        "10",
        "--shift",
        "-20..=20",
        "-o",
        s(&stack),
        "--model",
        "exact",
    ]));
    for a in [-20i64, -7, 0, 13, 20] {
        let got = imageio::load_quiet(&stack.join(format!("slice_{:02}_a{a:+}.png", a + 20)))
            .unwrap()
            .0;
        assert_eq!(
            got,
            reference::refocus(&frame, m, a, Model::Exact).unwrap(),
            "a' = {a}"
        );
    }

    eprintln!(
        "real raw before verilator: {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    // The exported core in Verilator: a centred 12 × 10-lens window of the
    // prepared frame (prepare --lenses), two consecutive frames, a' = 3.
    let t0 = std::time::Instant::now();
    let winp = d.join("lf10_win.png");
    ok(&run(&[
        "prepare",
        &lf,
        "--calibration",
        s(&cal),
        "--m",
        "10",
        "--lenses",
        "12,10",
        "-o",
        s(&winp),
    ]));
    let win = imageio::load_quiet(&winp).unwrap().0;
    let cfg = CoreConfig {
        m,
        lenses: (win.width / m, win.height / m),
        channels: 1,
        shifts: vec![3],
        model: Model::Lut { frac_bits: 4 },
        interp: Default::default(),
    };
    assert_eq!(cfg.lenses, (12, 10));
    let (_, _, t) = plan(&cfg).unwrap();
    let st = StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        t.min_line_idle,
        t.min_frame_idle_lines,
    );
    let flipped = Frame::from_fn(win.width, win.height, 1, |x, y, c| {
        win.get(win.width - 1 - x, y, c)
    });
    let job = Job::new(&cfg, &[win, flipped], &[0, 0], &st).unwrap();
    common::run(Engine::Verilator, &cfg, &job, "prepared_real_m10");
    eprintln!("verilator: {:.1} s", t0.elapsed().as_secs_f64());
}

#[test]
fn bad_prepare_inputs_exit_2_and_write_nothing() {
    let d = dir("bad");
    let cal = d.join("cal.toml");
    let c = Calibration::new(
        &Grid {
            pitch: [15.0, 15.0],
            rotation_deg: 0.0,
            origin: [8.0, 8.0],
            lenses: [19, 19],
        },
        0.1,
        (300, 300),
        16,
    );
    std::fs::write(&cal, c.to_toml("test")).unwrap();
    let small = RawImage {
        width: 300,
        height: 290,
        channels: 1,
        bits: 16,
        data: vec![1000; 300 * 290],
    };
    std::fs::write(
        d.join("small.png"),
        imageio::encode_raw_png(&small).unwrap(),
    )
    .unwrap();
    let good = RawImage {
        height: 300,
        data: vec![1000; 300 * 300],
        ..small
    };
    std::fs::write(d.join("good.png"), imageio::encode_raw_png(&good).unwrap()).unwrap();
    let keep = ["cal.toml", "small.png", "good.png"];
    let out = s(&d.join("out.png")).to_string();
    let prep = |raw: &str, extra: &[&str]| {
        let mut a = vec!["prepare", raw, "--calibration", s(&cal), "-o", &out];
        a.extend_from_slice(extra);
        run(&a)
    };
    let check = |o: Output, what: &str| {
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(what), "{err:?} should mention {what:?}");
        assert_eq!(err.trim().lines().count(), 1, "{err:?}");
        let mut left: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        let mut k: Vec<String> = keep.iter().map(|s| s.to_string()).collect();
        k.sort();
        assert_eq!(left, k);
    };
    let small_p = s(&d.join("small.png")).to_string();
    let good_p = s(&d.join("good.png")).to_string();
    check(
        prep(&small_p, &["--m", "6"]),
        "300 × 290 but the calibration is for a 300 × 300",
    );
    check(prep(&good_p, &["--m", "1"]), "--m 1 is out of range");
    check(
        prep(&good_p, &["--m", "16"]),
        "larger than the micro-image pitch",
    );
    check(
        prep(&good_p, &["--m", "6", "--lenses", "20,5"]),
        "--lenses 20,5",
    );
    check(
        prep(&good_p, &["--m", "6", "--white", &small_p]),
        "the white image is 300 × 290",
    );
    check(
        run(&[
            "refocus",
            &good_p,
            "--calibration",
            s(&cal),
            "--m",
            "1",
            "--shift",
            "0",
            "-o",
            &out,
        ]),
        "--m 1",
    );
    check(
        run(&[
            "refocus",
            &small_p,
            "--calibration",
            s(&cal),
            "--m",
            "6",
            "--shift",
            "0",
            "-o",
            &out,
        ]),
        "the calibration is for",
    );
}
