//! Image outputs: `--bits 16` PNG and float32 TIFF keep the float model's
//! fraction (decoded and compared with the reference), every PNG/TIFF carries
//! its provenance (text chunks / ImageDescription), `--animate` is an APNG
//! whose frames are the slices.

#[path = "common/cli.rs"]
mod cli;
use refocus_hdl::reference::{self, Model};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A rendered 120 × 84 grey raw (m = 6) with layers at a' = 0 and 6.
fn raw(group: &str) -> (PathBuf, PathBuf) {
    let d = cli::dir("outputs", group);
    let scene = d.join("scene.toml");
    std::fs::write(
        &scene,
        "[camera]\nm = 6\nlenses = [20, 14]\nchannels = 1\n[[layer]]\nshift = 0\ntexture = { kind = \"noise\", seed = 3 }\n[[layer]]\nshift = 6\ntexture = { kind = \"checker\", period = 6 }\nregion = [30, 24, 90, 60]\n",
    )
    .unwrap();
    let raw = d.join("raw.png");
    assert!(cli::run(&["render", cli::s(&scene), "-o", cli::s(&raw)])
        .status
        .success());
    (d, raw)
}

/// Text chunks, bit depth, and the frames' samples (16-bit as u16) of a PNG.
fn read_png(p: &Path) -> (BTreeMap<String, String>, u8, Vec<Vec<u16>>, u32) {
    let dec = png::Decoder::new(std::fs::File::open(p).unwrap());
    let mut r = dec.read_info().unwrap();
    let mut text = BTreeMap::new();
    for t in &r.info().uncompressed_latin1_text {
        text.insert(t.keyword.clone(), t.text.clone());
    }
    let depth = r.info().bit_depth as u8;
    let n = r
        .info()
        .animation_control
        .map(|a| a.num_frames)
        .unwrap_or(1);
    let mut frames = vec![];
    for _ in 0..n {
        let mut buf = vec![0; r.output_buffer_size()];
        let f = r.next_frame(&mut buf).unwrap();
        let b = &buf[..f.buffer_size()];
        frames.push(if depth == 16 {
            b.chunks(2)
                .map(|c| u16::from_be_bytes([c[0], c[1]]))
                .collect()
        } else {
            b.iter().map(|&v| v as u16).collect()
        });
    }
    (text, depth, frames, n)
}

fn provenance_ok(t: &BTreeMap<String, String>, raw: &Path, shift: &str, model: &str) {
    assert!(t["command"].contains("refocus-hdl"), "{t:?}");
    assert_eq!(t["input"], raw.display().to_string());
    assert_eq!(t["m"], "6");
    assert_eq!(t["shift"], shift);
    assert_eq!(t["model"], model);
    for k in ["anchor", "interp", "frac_bits"] {
        assert!(t.contains_key(k), "{k} missing: {t:?}");
    }
}

#[test]
fn sixteen_bit_png_keeps_the_float_fraction() {
    let (d, raw) = raw("png16");
    let out = d.join("f16.png");
    let r = cli::run(&[
        "refocus",
        cli::s(&raw),
        "--m",
        "6",
        "--shift",
        "3",
        "--model",
        "float",
        "--bits",
        "16",
        "-o",
        cli::s(&out),
    ]);
    assert!(r.status.success(), "{}", cli::stderr(&r));
    let (text, depth, frames, _) = read_png(&out);
    assert_eq!(depth, 16);
    provenance_ok(&text, &raw, "3", "float");
    let frame = refocus_hdl::imageio::load(&raw).unwrap();
    let want: Vec<u16> = reference::refocus_float(&frame, 6, 3)
        .unwrap()
        .iter()
        .map(|&v| (v * 257.0).round() as u16)
        .collect();
    assert_eq!(frames[0], want);
    // Not just 8 bits ×257: a' = 3 averages 36 samples, fractions are common.
    assert!(want.iter().any(|v| v % 257 != 0));

    // The lut model's 16-bit image is its 8-bit result ×257.
    let lut = d.join("lut16.png");
    assert!(cli::run(&[
        "refocus",
        cli::s(&raw),
        "--m",
        "6",
        "--shift",
        "3",
        "--bits",
        "16",
        "-o",
        cli::s(&lut)
    ])
    .status
    .success());
    let o = reference::refocus(&frame, 6, 3, Model::Lut { frac_bits: 4 }).unwrap();
    let (text, _, frames, _) = read_png(&lut);
    assert_eq!(text["frac_bits"], "4");
    assert_eq!(
        frames[0],
        o.data.iter().map(|&v| v as u16 * 257).collect::<Vec<_>>()
    );
}

#[test]
fn float_tiff_with_description() {
    use tiff::decoder::{Decoder, DecodingResult};
    let (d, raw) = raw("tiff");
    let out = d.join("f.tif");
    let r = cli::run(&[
        "refocus",
        cli::s(&raw),
        "--m",
        "6",
        "--shift",
        "-4",
        "--model",
        "float",
        "-o",
        cli::s(&out),
    ]);
    assert!(r.status.success(), "{}", cli::stderr(&r));
    let mut dec = Decoder::new(std::fs::File::open(&out).unwrap()).unwrap();
    let desc = dec
        .get_tag_ascii_string(tiff::tags::Tag::ImageDescription)
        .unwrap();
    let kv: BTreeMap<String, String> = desc
        .lines()
        .filter_map(|l| {
            l.split_once('=')
                .map(|(k, v)| (k.to_string(), v.to_string()))
        })
        .collect();
    provenance_ok(&kv, &raw, "-4", "float");
    assert_eq!(kv["bits"], "32");
    let frame = refocus_hdl::imageio::load(&raw).unwrap();
    let want: Vec<f32> = reference::refocus_float(&frame, 6, -4)
        .unwrap()
        .iter()
        .map(|&v| v as f32)
        .collect();
    match dec.read_image().unwrap() {
        DecodingResult::F32(v) => assert_eq!(v, want),
        _ => panic!("float32 expected"),
    }
}

#[test]
fn stack_slices_views_and_animation_carry_provenance() {
    let (d, raw) = raw("stack");
    let st = d.join("st");
    let anim = d.join("stack_anim.png");
    let r = cli::run(&[
        "refocus",
        cli::s(&raw),
        "--m",
        "6",
        "--shift",
        "-1..=2",
        "-o",
        cli::s(&st),
        "--animate",
        cli::s(&anim),
    ]);
    assert!(r.status.success(), "{}", cli::stderr(&r));
    let (_, depth, frames, n) = read_png(&anim);
    assert_eq!((depth, n), (8, 4));
    for (j, a) in (-1i64..=2).enumerate() {
        let (text, _, slice, _) = read_png(&st.join(format!("slice_{j}_a{a:+}.png")));
        provenance_ok(&text, &raw, &a.to_string(), "lut");
        assert_eq!(frames[j], slice[0], "frame {j} is slice a' = {a}");
    }
    let v = d.join("views");
    assert!(
        cli::run(&["views", cli::s(&raw), "--m", "6", "-o", cli::s(&v)])
            .status
            .success()
    );
    let (text, _, _, _) = read_png(&v.join("view_v01_u04.png"));
    assert_eq!(text["view"], "u=4 v=1");
    assert_eq!(text["m"], "6");
    assert_eq!(text["input"], raw.display().to_string());
}

#[test]
fn output_options_refused() {
    let (d, raw) = raw("bad");
    let o = d.join("o.png");
    let st = d.join("st");
    let r = cli::s(&raw);
    cli::refused(
        &cli::run(&[
            "refocus",
            r,
            "--m",
            "6",
            "--shift",
            "3",
            "--bits",
            "12",
            "-o",
            cli::s(&o),
        ]),
        "--bits 12",
    );
    cli::refused(
        &cli::run(&[
            "refocus",
            r,
            "--m",
            "6",
            "--shift",
            "0..=2",
            "--all-in-focus",
            "--bits",
            "16",
            "-o",
            cli::s(&st),
        ]),
        "--bits 16",
    );
    cli::refused(
        &cli::run(&[
            "refocus",
            r,
            "--m",
            "6",
            "--shift",
            "3",
            "--animate",
            cli::s(&d.join("a.png")),
            "-o",
            cli::s(&o),
        ]),
        "--animate",
    );
    assert!(!o.exists() && !st.exists() && !d.join("a.png").exists());
}
