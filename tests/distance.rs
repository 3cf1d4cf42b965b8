//! SPEC §13 refocus distance: the model against plenoptisign 1.1.3's figures for
//! five optics (tests/data/plenoptisign_fixtures.toml, made by
//! tools/plenoptisign_fixtures.py) and a case worked by hand; the `distance`
//! command's units, output and refusals.

#[path = "common/cli.rs"]
mod cli;
use refocus_hdl::reference::distance::{shift_slice, slice, Aperture, Slice, Units};
use refocus_hdl::reference::optics::Optics;
use std::path::{Path, PathBuf};

/// `got` within `rel` of `want`, both infinite counting as equal.
fn close(got: f64, want: f64, rel: f64, what: &str) {
    if want.is_infinite() {
        assert!(got.is_infinite(), "{what}: {got} should be inf");
    } else {
        assert!(
            ((got - want) / want).abs() <= rel,
            "{what}: {got} vs {want} (more than {} %)",
            rel * 100.0
        );
    }
}

fn in_range(s: &Slice) -> (f64, f64, f64) {
    match s {
        Slice::InRange {
            distance_mm,
            near_mm,
            far_mm,
        } => (*distance_mm, *near_mm, *far_mm),
        Slice::OutOfRange(w) => panic!("out of range: {w}"),
    }
}

fn f(t: &toml::Value, k: &str) -> f64 {
    t[k].as_float()
        .unwrap_or_else(|| t[k].as_integer().unwrap() as f64)
}

#[test]
fn matches_plenoptisign_fixtures() {
    let text = std::fs::read_to_string("tests/data/plenoptisign_fixtures.toml").unwrap();
    let doc: toml::Table = text.parse().unwrap();
    let cases = doc["case"].as_array().unwrap();
    assert!(cases.len() >= 4);
    let mut checked = 0;
    for c in cases {
        let o = Optics {
            pixel_pitch: f(c, "pp"),
            ml_focal_length: f(c, "fs"),
            ml_pitch: f(c, "pm"),
            ml_principal_spacing: f(c, "hh"),
            focal_length: f(c, "fU"),
            principal_spacing: f(c, "HH"),
            exit_pupil_distance: f(c, "dA"),
            focus_distance: f(c, "df"),
            f_number: f(c, "f_num"),
            diameter_px: Some(f(c, "M")),
        };
        let name = c["name"].as_str().unwrap();
        for s in c["slice"].as_array().unwrap() {
            let a = f(s, "a");
            let got = slice(&o, a, f(c, "M"), 1.0);
            let what = format!("{name} a = {a}");
            if s.get("range").is_some() {
                assert!(matches!(got, Slice::OutOfRange(_)), "{what}: {got:?}");
                continue;
            }
            let (d, near, far) = in_range(&got);
            close(d, f(s, "distance_mm"), 1e-3, &format!("{what} distance"));
            close(near, f(s, "near_mm"), 5e-3, &format!("{what} near"));
            close(far, f(s, "far_mm"), 5e-3, &format!("{what} far"));
            checked += 1;
        }
    }
    assert!(checked >= 15, "{checked}");
}

/// SPEC §13's ready check, on the optics file's own parser.
#[test]
fn spec_check_from_default_file() {
    let o = Optics::parse(DEFAULT, "default").unwrap();
    assert_eq!(o, Optics::plenoptisign_default());
    let (d, near, far) = in_range(&slice(&o, 1.0, 13.9523, 1.0));
    close(d, 962.75, 1e-5, "a = 1");
    close(near, 846.64, 1e-5, "a = 1 near");
    close(far, 1098.28, 1e-5, "a = 1 far");
    close(
        in_range(&slice(&o, 2.0, 13.9523, 1.0)).0,
        473.64,
        1e-5,
        "a = 2",
    );
}

/// Worked by hand: pp = 0.01, fs = 1, pm = 0.1, dA = 100, fU = 100, HH = 0,
/// focus at infinity (bU = 100), M = 10, a = 1; Δs = a·(M−1)·pm = 0.9.
/// Centre: z = 0.9 / (0.9/100 − 9·0.01/1) = −100/9, b = 100 + 100/9 = 1000/9,
/// 1/100 − 9/1000 = 1/1000 → d = 1000 + 100 = 1100 mm.
/// Near: z = 1.0 / (0.009 − 0.08) = −1000/71, b = 8100/71, 1/100 − 71/8100
/// = 1/810 → 910 mm. Far: z = 0.8 / (0.009 − 0.1) = −800/91, b = 9900/91,
/// 1/100 − 91/9900 = 8/9900 → 1237.5 + 100 = 1337.5 mm.
/// With a' = 0: d at infinity (b = fU).
#[test]
fn hand_worked_case() {
    let o = Optics {
        pixel_pitch: 0.01,
        ml_focal_length: 1.0,
        ml_pitch: 0.1,
        ml_principal_spacing: 0.0,
        focal_length: 100.0,
        principal_spacing: 0.0,
        exit_pupil_distance: 100.0,
        focus_distance: f64::INFINITY,
        f_number: 8.0,
        diameter_px: Some(10.0),
    };
    let (d, near, far) = in_range(&slice(&o, 1.0, 10.0, 1.0));
    close(d, 1100.0, 1e-9, "d");
    close(near, 910.0, 1e-9, "near");
    close(far, 1337.5, 1e-9, "far");
    let (d0, _, far0) = in_range(&slice(&o, 0.0, 10.0, 1.0));
    assert!(d0.is_infinite() && far0.is_infinite());
    // The distance does not depend on the aperture (M cancels) nor on how
    // the views were made: cropped a'/m and resampled a'/p name the same rays.
    let views = in_range(&shift_slice(
        &o,
        Units::Cropped { m: 5 },
        Aperture::Views,
        5.0,
    ))
    .0;
    let res = Units::Resampled {
        m: 5,
        pitch_px: 10.0,
    };
    let resampled = in_range(&shift_slice(&o, res, Aperture::Views, 10.0)).0;
    close(views, 1100.0, 1e-9, "cropped views");
    close(resampled, 1100.0, 1e-9, "resampled views");
}

/// Focus at a finite distance: the image distance solves the thin-lens
/// equation with df = aU + bU + HH, and a = 0 gives df back.
#[test]
fn finite_focus_image_distance() {
    let mut o = Optics::plenoptisign_default();
    o.focus_distance = 4000.0;
    let b = o.image_distance();
    let a_u = 4000.0 - b - o.principal_spacing;
    close(
        1.0 / a_u + 1.0 / b,
        1.0 / o.focal_length,
        1e-12,
        "thin lens",
    );
    close(
        in_range(&slice(&o, 0.0, 13.9523, 1.0)).0,
        4000.0,
        1e-9,
        "a = 0",
    );
}

const DEFAULT: &str = r#"
[sensor]
pixel_pitch = 0.009
[microlens]
focal_length = 2.75
pitch = 0.125
principal_spacing = 0.396
[main_lens]
focal_length = 193.2935
principal_spacing = -65.5563
exit_pupil_distance = 111.0324
focus_distance = "inf"
f_number = 16.0
[micro_image]
diameter_px = 13.9523
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn slices(out: &std::process::Output) -> Vec<toml::Value> {
    assert!(out.status.success(), "{}", cli::stderr(out));
    let doc: toml::Table = cli::stdout(out).parse().unwrap();
    doc["slice"].as_array().unwrap().clone()
}

#[test]
fn command_toml_units_and_range() {
    let d = cli::dir("distance", "toml");
    let opt = write(&d, "optics.toml", DEFAULT);
    let o = cli::s(&opt);
    let out = cli::run(&[
        "distance",
        "--optics",
        o,
        "--m",
        "6",
        "--shift",
        "-6,0,6,12,30",
        "--format",
        "toml",
        "--dof",
        "micro-image",
    ]);
    let s = slices(&out);
    assert!(cli::stdout(&out).starts_with("# Refocus distances"));
    assert_eq!(s.len(), 5);
    assert_eq!(
        s[0]["range"].as_str(),
        Some("out"),
        "a = -1 is beyond infinity"
    );
    assert!(f(&s[1], "distance_mm").is_infinite() && f(&s[1], "far_mm").is_infinite());
    assert_eq!(f(&s[2], "a"), 1.0);
    close(f(&s[2], "distance_mm"), 962.75, 1e-5, "a' = 6");
    close(f(&s[2], "near_mm"), 846.64, 1e-5, "a' = 6 near");
    close(f(&s[2], "far_mm"), 1098.28, 1e-5, "a' = 6 far");
    close(f(&s[3], "distance_mm"), 473.64, 1e-5, "a' = 12");
    assert_eq!(s[4]["range"].as_str(), Some("out"));
    assert!(s[4]["note"].as_str().unwrap().contains("too large"));

    // Resampled from a 12-px pitch: a = a'/12, the same distance at a' = 12;
    // the calibration's pitch is the diameter when the optics file has none.
    let cal = write(
        &d,
        "cal.toml",
        "[grid]\nkind = \"rectangular\"\npitch = [12.0, 12.0]\nrotation_deg = 0.0\norigin = [6.0, 6.0]\nlenses = [10, 10]\nresidual_px = 0.1\n[sensor]\nsize = [130, 130]\nbits = 8\n",
    );
    let no_m = write(
        &d,
        "no_m.toml",
        &DEFAULT.replace("diameter_px = 13.9523", ""),
    );
    let out = cli::run(&[
        "distance",
        "--optics",
        cli::s(&no_m),
        "--m",
        "6",
        "--calibration",
        cli::s(&cal),
        "--resampled",
        "--shift",
        "12",
        "--format",
        "toml",
        "--dof",
        "micro-image",
    ]);
    let s = slices(&out);
    assert_eq!(f(&s[0], "a"), 1.0);
    close(f(&s[0], "distance_mm"), 962.75, 1e-5, "resampled a' = 12");
    assert!(cli::stdout(&out).contains("a = a'/p = a'/12"));

    // The default depth of field is that of the m views summed: wider.
    let out = cli::run(&[
        "distance", "--optics", o, "--m", "6", "--shift", "6", "--format", "toml",
    ]);
    let s = slices(&out);
    close(f(&s[0], "distance_mm"), 962.75, 1e-5, "views a' = 6");
    assert!(f(&s[0], "near_mm") < 846.0 && f(&s[0], "far_mm") > 1099.0);

    // The table says the units and marks the out-of-range shift.
    let out = cli::run(&["distance", "--optics", o, "--m", "6", "--shift", "6,30"]);
    let t = cli::stdout(&out);
    assert!(t.contains("a = a'/m = a'/6") && t.contains("962.75"), "{t}");
    assert!(
        t.lines()
            .any(|l| l.trim_start().starts_with("+30") && l.contains("out of range")),
        "{t}"
    );
}

#[test]
fn bad_optics_refused_naming_the_key() {
    let d = cli::dir("distance", "bad");
    let cases: [(&str, String, &str); 8] = [
        (
            "negative",
            DEFAULT.replace("pitch = 0.125", "pitch = -0.125"),
            "microlens.pitch",
        ),
        (
            "zero",
            DEFAULT.replace("pixel_pitch = 0.009", "pixel_pitch = 0"),
            "sensor.pixel_pitch",
        ),
        (
            "inside_focal",
            DEFAULT.replace("focus_distance = \"inf\"", "focus_distance = 150.0"),
            "main_lens.focus_distance",
        ),
        (
            "too_close",
            DEFAULT.replace("focus_distance = \"inf\"", "focus_distance = 500.0"),
            "main_lens.focus_distance",
        ),
        (
            "missing",
            DEFAULT.replace("exit_pupil_distance = 111.0324", ""),
            "main_lens.exit_pupil_distance",
        ),
        (
            "unknown",
            DEFAULT.replace("f_number = 16.0", "f_number = 16.0\nzoom = 2"),
            "main_lens.zoom",
        ),
        (
            "not_a_number",
            DEFAULT.replace("f_number = 16.0", "f_number = \"f/16\""),
            "main_lens.f_number",
        ),
        (
            "nan",
            DEFAULT.replace("focal_length = 2.75", "focal_length = nan"),
            "microlens.focal_length",
        ),
    ];
    for (name, text, key) in cases {
        let p = write(&d, &format!("{name}.toml"), &text);
        let out = cli::run(&[
            "distance",
            "--optics",
            cli::s(&p),
            "--m",
            "6",
            "--shift",
            "6",
        ]);
        cli::refused(&out, key);
        assert!(out.stdout.is_empty(), "{name}: nothing on stdout");
    }
    let p = write(&d, "ok.toml", DEFAULT);
    cli::refused(
        &cli::run(&[
            "distance",
            "--optics",
            cli::s(&p),
            "--m",
            "6",
            "--shift",
            "6",
            "--resampled",
        ]),
        "--resampled",
    );
    cli::refused(
        &cli::run(&[
            "distance",
            "--optics",
            cli::s(&p),
            "--m",
            "1",
            "--shift",
            "6",
        ]),
        "--m 1",
    );
}

/// `refocus --all-in-focus --optics`: `distance.toml` holds what `distance`
/// prints, and every pixel of the 16-bit `depth_mm.png` is the rounded
/// distance of the slice `depth.png` chose there (65535 = infinity).
#[test]
fn all_in_focus_writes_distances() {
    let d = cli::dir("distance", "stack");
    let opt = write(&d, "optics.toml", DEFAULT);
    let scene = write(
        &d,
        "scene.toml",
        "[camera]\nm = 6\nlenses = [20, 14]\nchannels = 1\n[[layer]]\nshift = 0\ntexture = { kind = \"noise\", seed = 3 }\n[[layer]]\nshift = 6\ntexture = { kind = \"checker\", period = 6 }\nregion = [30, 24, 90, 60]\n",
    );
    let raw = d.join("raw.png");
    assert!(cli::run(&["render", cli::s(&scene), "-o", cli::s(&raw)])
        .status
        .success());
    let st = d.join("st");
    let args = [
        "refocus",
        cli::s(&raw),
        "--m",
        "6",
        "--shift",
        "0..=8",
        "--all-in-focus",
    ];
    let no_aif = cli::run(&[
        "refocus",
        cli::s(&raw),
        "--m",
        "6",
        "--shift",
        "0..=8",
        "-o",
        cli::s(&st),
        "--optics",
        cli::s(&opt),
    ]);
    cli::refused(&no_aif, "--optics needs --all-in-focus");
    assert!(!st.exists());
    let mut with = args.to_vec();
    with.extend(["--optics", cli::s(&opt), "-o", cli::s(&st)]);
    let out = cli::run(&with);
    assert!(out.status.success(), "{}", cli::stderr(&out));
    assert!(cli::stderr(&out).contains("1 mm a level"));

    let doc: toml::Table = std::fs::read_to_string(st.join("distance.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let rows = doc["slice"].as_array().unwrap();
    let printed = slices(&cli::run(&[
        "distance",
        "--optics",
        cli::s(&opt),
        "--m",
        "6",
        "--shift",
        "0..=8",
        "--format",
        "toml",
    ]));
    assert_eq!(rows, &printed);
    let level = |r: &toml::Value| {
        let x = f(r, "distance_mm");
        if x.is_infinite() {
            65535
        } else {
            x.round() as u16
        }
    };

    let depth = image::open(st.join("depth.png")).unwrap().into_luma8();
    let mm = image::open(st.join("depth_mm.png")).unwrap();
    let mm = match mm {
        image::DynamicImage::ImageLuma16(b) => b,
        other => panic!("depth_mm.png should be 16-bit grey, is {:?}", other.color()),
    };
    assert_eq!(mm.dimensions(), depth.dimensions());
    let mut seen = std::collections::BTreeSet::new();
    for (p, q) in depth.pixels().zip(mm.pixels()) {
        assert_eq!(q.0[0], level(&rows[p.0[0] as usize]));
        seen.insert(q.0[0]);
    }
    // The checker at a' = 6 is at 962.75 mm, the noise at a' = 0 at infinity.
    assert!(seen.contains(&963) && seen.contains(&65535), "{seen:?}");
}
