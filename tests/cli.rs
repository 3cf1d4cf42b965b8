//! The command line: every bad input is exit code 2 with a one-line message and
//! leaves no output file; unusual but valid inputs (16-bit, palette, gray+alpha)
//! work.

use refocus_hdl::imageio;
use refocus_hdl::reference::{refocus, Frame, Model};
use std::path::{Path, PathBuf};
use std::process::Output;

#[path = "common/cli.rs"]
mod cli_common;
use cli_common::{run, s};

fn dir(name: &str) -> PathBuf {
    cli_common::dir("cli", name)
}

/// Exit code 2, one line on stderr mentioning `what`, and `dir` holds only `keep`.
fn fails(out: &Output, what: &str, dir: &Path, keep: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(err.contains(what), "{err:?} should mention {what:?}");
    assert!(!err.contains("panicked"), "{err}");
    let mut left: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    let mut keep: Vec<String> = keep.iter().map(|s| s.to_string()).collect();
    keep.sort();
    assert_eq!(left, keep, "no output or partial file may be left");
}

fn sample(m: usize, ns: usize, nt: usize, c: usize) -> Frame {
    Frame::from_fn(m * ns, m * nt, c, |x, y, ch| {
        ((x * 37 + y * 11 + ch * 80) % 256) as u8
    })
}

#[test]
fn refocus_writes_one_image_and_a_focal_stack() {
    let d = dir("refocus_ok");
    let f = sample(6, 8, 5, 3);
    imageio::save_png(&f, &d.join("in.png")).unwrap();
    let out = run(&[
        "refocus",
        s(&d.join("in.png")),
        "-o",
        s(&d.join("o.png")),
        "--m",
        "6",
        "--shift",
        "-3",
        "--model",
        "exact",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let o = imageio::load_quiet(&d.join("o.png")).unwrap().0;
    assert_eq!(o, refocus(&f, 6, -3, Model::Exact).unwrap());

    let st = d.join("stack");
    let out = run(&[
        "refocus",
        s(&d.join("in.png")),
        "-o",
        s(&st),
        "--m",
        "6",
        "--shift=-2..=4",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for a in -2..=4i64 {
        let p = st.join(format!("slice_{}_a{a:+}.png", a + 2));
        let o = imageio::load_quiet(&p).unwrap().0;
        assert_eq!(
            o,
            refocus(&f, 6, a, Model::Lut { frac_bits: 4 }).unwrap(),
            "{}",
            p.display()
        );
    }
    assert!(st.join("slice_6_a+4.png").is_file() && st.join("slice_0_a-2.png").is_file());
    // Seven slices and stack.toml.
    assert!(st.join("stack.toml").is_file());
    assert_eq!(std::fs::read_dir(&st).unwrap().count(), 8);
}

#[test]
fn refocus_bad_inputs_exit_2_and_write_nothing() {
    let d = dir("refocus_bad");
    imageio::save_png(&sample(6, 4, 3, 1), &d.join("in.png")).unwrap();
    imageio::save_png(&Frame::filled(13, 12, 1, 9), &d.join("odd.png")).unwrap();
    std::fs::write(d.join("junk.png"), b"this is not a png").unwrap();
    std::fs::write(
        d.join("cut.png"),
        &std::fs::read(d.join("in.png")).unwrap()[..60],
    )
    .unwrap();
    let inputs = ["in.png", "odd.png", "junk.png", "cut.png"];
    let i = s(&d.join("in.png")).to_string();
    let o = s(&d.join("out.png")).to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["--m", "1", "--shift", "0"], "out of range"),
        (vec!["--m", "17", "--shift", "0"], "out of range"),
        (vec!["--m", "5", "--shift", "0"], "not a whole number"),
        (
            vec!["--m", "6", "--shift", "0", "--frac-bits", "13"],
            "frac-bits",
        ),
        (vec!["--m", "6", "--shift", "0", "--model", "fast"], "fast"),
        (vec!["--m", "6", "--shift", "x"], "--shift"),
        (vec!["--m", "6", "--shift", "5..=2"], "--shift"),
        (vec!["--m", "6", "--shift", "1..=x"], "--shift"),
        (vec!["--m", "6", "--shift", "0..=100000"], "--shift"),
        (vec!["--m", "6", "--shift", "9999"], "out of range"),
    ]
    .into_iter()
    .map(|(v, w)| (v.into_iter().map(String::from).collect(), w))
    .collect();
    for (extra, what) in cases {
        let mut a = vec!["refocus".to_string(), i.clone(), "-o".into(), o.clone()];
        a.extend(extra);
        let a: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
        fails(&run(&a), what, &d, &inputs);
    }
    for (input, what) in [
        ("odd.png", "not a whole number"),
        ("junk.png", "junk.png"),
        ("cut.png", "cut.png"),
        ("missing.png", "missing.png"),
    ] {
        let out = run(&[
            "refocus",
            s(&d.join(input)),
            "-o",
            &o,
            "--m",
            "6",
            "--shift",
            "1",
        ]);
        fails(&out, what, &d, &inputs);
        assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
    }
    // Output in a missing directory, or not a .png.
    let out = run(&[
        "refocus",
        &i,
        "-o",
        s(&d.join("no/such/dir/o.png")),
        "--m",
        "6",
        "--shift",
        "1",
    ]);
    fails(&out, "does not exist", &d, &inputs);
    let out = run(&[
        "refocus",
        &i,
        "-o",
        s(&d.join("o.jpg")),
        "--m",
        "6",
        "--shift",
        "1",
    ]);
    fails(&out, ".png", &d, &inputs);
    // A bad shift range writes no stack directory.
    let out = run(&[
        "refocus",
        &i,
        "-o",
        s(&d.join("stack")),
        "--m",
        "6",
        "--shift",
        "3..=1",
    ]);
    fails(&out, "--shift", &d, &inputs);
    let out = run(&[
        "refocus",
        s(&d.join("odd.png")),
        "-o",
        s(&d.join("stack")),
        "--m",
        "6",
        "--shift",
        "0..=2",
    ]);
    fails(&out, "not a whole number", &d, &inputs);
}

#[test]
fn sixteen_bit_palette_and_gray_alpha_inputs_work() {
    let d = dir("formats");
    let (w, h) = (12u32, 6u32);
    // 16-bit RGB: reduced by rounding, with a one-line warning.
    let v16: Vec<u16> = (0..w * h * 3).map(|i| (i * 911 % 65536) as u16).collect();
    let img = image::ImageBuffer::<image::Rgb<u16>, _>::from_raw(w, h, v16.clone()).unwrap();
    img.save(d.join("rgb16.png")).unwrap();
    let out = run(&[
        "refocus",
        s(&d.join("rgb16.png")),
        "-o",
        s(&d.join("o16.png")),
        "--m",
        "6",
        "--shift",
        "1",
        "--model",
        "exact",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.lines()
            .any(|l| l.starts_with("warning:") && l.contains("16-bit")),
        "{err}"
    );
    let want = Frame {
        width: 12,
        height: 6,
        channels: 3,
        data: v16
            .iter()
            .map(|&v| ((v as u32 * 255 + 32767) / 65535) as u8)
            .collect(),
    };
    let got = imageio::load_quiet(&d.join("o16.png")).unwrap().0;
    assert_eq!(got, refocus(&want, 6, 1, Model::Exact).unwrap());

    // Palette PNG (written with the png crate): expanded to RGB.
    let palette: Vec<u8> = (0..16u8)
        .flat_map(|i| [i * 16, 255 - i * 16, i * 7])
        .collect();
    let idx: Vec<u8> = (0..w * h).map(|i| (i % 16) as u8).collect();
    {
        let f = std::fs::File::create(d.join("pal.png")).unwrap();
        let mut e = png::Encoder::new(std::io::BufWriter::new(f), w, h);
        e.set_color(png::ColorType::Indexed);
        e.set_depth(png::BitDepth::Eight);
        e.set_palette(palette.clone());
        e.write_header().unwrap().write_image_data(&idx).unwrap();
    }
    let (pf, warn) = imageio::load_quiet(&d.join("pal.png")).unwrap();
    assert!(warn.is_empty(), "{warn:?}");
    let want = Frame {
        width: 12,
        height: 6,
        channels: 3,
        data: idx
            .iter()
            .flat_map(|&i| palette[3 * i as usize..3 * i as usize + 3].to_vec())
            .collect(),
    };
    assert_eq!(pf, want);
    let out = run(&[
        "refocus",
        s(&d.join("pal.png")),
        "-o",
        s(&d.join("opal.png")),
        "--m",
        "6",
        "--shift",
        "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        imageio::load_quiet(&d.join("opal.png")).unwrap().0,
        refocus(&want, 6, 2, Model::Lut { frac_bits: 4 }).unwrap()
    );

    // Gray + alpha: gray, alpha dropped (warned).
    let la: Vec<u8> = (0..w * h).flat_map(|i| [(i * 3) as u8, 77]).collect();
    image::ImageBuffer::<image::LumaA<u8>, _>::from_raw(w, h, la.clone())
        .unwrap()
        .save(d.join("la.png"))
        .unwrap();
    let (g, warn) = imageio::load_quiet(&d.join("la.png")).unwrap();
    assert_eq!(g.channels, 1);
    assert_eq!(g.data, la.chunks(2).map(|p| p[0]).collect::<Vec<_>>());
    assert!(warn.iter().any(|w| w.contains("alpha")));

    // TIFF, 8-bit gray.
    let t = Frame::from_fn(12, 6, 1, |x, y, _| (x * 9 + y) as u8);
    image::GrayImage::from_raw(12, 6, t.data.clone())
        .unwrap()
        .save(d.join("g.tif"))
        .unwrap();
    assert_eq!(imageio::load_quiet(&d.join("g.tif")).unwrap().0, t);
}

#[test]
fn render_writes_raw_and_truth_and_refuses_bad_scenes() {
    let d = dir("render");
    let good = "[camera]\nm = 4\nlenses = [6, 5]\nchannels = 1\n\n[[layer]]\nshift = 3\ntexture = { kind = \"noise\", seed = 2 }\n";
    std::fs::write(d.join("ok.toml"), good).unwrap();
    let out = run(&[
        "render",
        s(&d.join("ok.toml")),
        "-o",
        s(&d.join("raw.png")),
        "--truth",
        s(&d.join("truth")),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("effects: none"), "{err}");
    let raw = imageio::load_quiet(&d.join("raw.png")).unwrap().0;
    assert_eq!((raw.width, raw.height, raw.channels), (24, 20, 1));
    assert!(d.join("truth/truth_layer0_shift_+03.png").is_file());
    assert!(d.join("truth/mask_layer0_shift_+03.png").is_file());

    let bad = [
        (
            "syntax.toml",
            good.replace("[6, 5]", "[6, 5"),
            "syntax.toml:4:",
        ),
        (
            "unknown.toml",
            good.replace("channels = 1", "channels = 1\ncolour = true"),
            "unknown.toml:5:",
        ),
        (
            "range.toml",
            good.replace("m = 4", "m = 40"),
            "range.toml:2:",
        ),
        (
            "region.toml",
            format!("{good}region = [0, 0, 30, 5]\n"),
            "region.toml:9:",
        ),
    ];
    let mut keep = vec!["ok.toml", "raw.png", "truth"];
    for (name, text, _) in &bad {
        std::fs::write(d.join(name), text).unwrap();
        keep.push(name);
    }
    for (name, _, what) in &bad {
        let out = run(&[
            "render",
            s(&d.join(name)),
            "-o",
            s(&d.join("r2.png")),
            "--truth",
            s(&d.join("t2")),
        ]);
        fails(&out, what, &d, &keep);
        assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
    }
    let out = run(&[
        "render",
        s(&d.join("missing.toml")),
        "-o",
        s(&d.join("r2.png")),
    ]);
    fails(&out, "missing.toml", &d, &keep);
    let out = run(&["render", s(&d.join("ok.toml")), "-o", s(&d.join("r2.tif"))]);
    fails(&out, ".png", &d, &keep);
}

#[test]
fn builtin_scene_renders_and_prints() {
    let d = dir("builtin");
    let out = run(&["render", "--print-builtin"]);
    assert!(out.status.success());
    std::fs::write(d.join("b.toml"), &out.stdout).unwrap();
    let out = run(&["render", s(&d.join("b.toml")), "-o", s(&d.join("a.png"))]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = run(&["render", "--builtin", "-o", s(&d.join("b.png"))]);
    assert!(out.status.success());
    assert_eq!(
        std::fs::read(d.join("a.png")).unwrap(),
        std::fs::read(d.join("b.png")).unwrap()
    );
}

#[test]
fn every_command_has_help() {
    for cmd in [
        "refocus", "render", "generate", "clocks", "tradeoff", "simulate",
    ] {
        let out = run(&[cmd, "--help"]);
        assert!(out.status.success(), "{cmd} --help");
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage"));
    }
    let out = run(&["refocus"]);
    assert_eq!(out.status.code(), Some(2));
}
