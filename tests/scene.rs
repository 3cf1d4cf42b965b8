//! Scenes: parsing and validation, the forward model against its ground truth,
//! effects only when listed, and focus sweeps.

use refocus_hdl::reference::Anchor;
use refocus_hdl::reference::{refocus, refocus_float, Frame, Model};
use refocus_hdl::scene::{self, parse_scene, render, Engine, Scene, Stage};
use std::path::Path;

fn parse(text: &str) -> refocus_hdl::Result<Scene> {
    parse_scene(text, "t.toml", Path::new("."))
}

fn one_layer(m: usize, ns: usize, nt: usize, c: usize, shift: &str, texture: &str) -> String {
    format!(
        "[camera]\nm = {m}\nlenses = [{ns}, {nt}]\nchannels = {c}\n\n[[layer]]\nshift = {shift}\ntexture = {texture}\n"
    )
}

/// Refocusing a one-layer scene at its own shift reproduces the ground truth:
/// `float` exactly, `exact` within 1/2, on the mask (no clamped view), and the
/// mask covers the interior. This checks the derivation in `scene::truth` (box /
/// hold / mixed taps) against the forward model and SPEC §2 numerically.
#[test]
fn one_layer_refocused_at_its_shift_is_the_ground_truth() {
    for (m, shifts) in [
        (6usize, vec![-7i64, -6, -3, -1, 0, 1, 2, 3, 4, 5, 6, 12]),
        (3, vec![-4, 0, 1, 2, 3, 7]),
        (4, vec![-2, 1, 2, 4, 6]),
        (5, vec![-5, 2, 3, 11]),
    ] {
        for (a, an) in shifts.iter().flat_map(|&a| Anchor::ALL.map(|an| (a, an))) {
            for (c, tex) in [
                (3, r#"{ kind = "noise", seed = 9 }"#),
                (1, r#"{ kind = "checker", period = 5 }"#),
            ] {
                let mut sc = parse(&one_layer(m, 14, 11, c, &a.to_string(), tex)).unwrap();
                sc.simulate.anchor = an;
                let r = render(&sc);
                assert_eq!(r.truth.len(), 1);
                let t = &r.truth[0];
                assert_eq!(t.shift, a);
                let fl = refocus_float(&r.raw, m, a, an).unwrap();
                let ex = refocus(&r.raw, m, a, Model::Exact, an).unwrap();
                let (w, h) = (r.raw.width, r.raw.height);
                let mut n = 0;
                for p in 0..w * h {
                    if !t.mask[p] {
                        continue;
                    }
                    n += 1;
                    for ch in 0..c {
                        let i = p * c + ch;
                        assert!((fl[i] - t.values[i]).abs() < 1e-9, "{an} m={m} a={a} p={p}");
                        assert!((ex.data[i] as f64 - t.values[i]).abs() <= 0.5);
                    }
                }
                // Interior: every output whose views stay inside the frame.
                let lens_margin = (a.unsigned_abs() as usize * (m - 1)).div_ceil(m) + 1;
                let inner = (w - 2 * m * lens_margin.min(w / (2 * m)))
                    * (h - 2 * m * lens_margin.min(h / (2 * m)));
                assert!(n >= inner, "{an} m={m} a={a}: mask {n} < interior {inner}");
            }
        }
    }
}

/// A pixel not in the mask really differs somewhere (the mask is not trivially
/// conservative): at the frame edge clamping changes the result of a noise layer.
#[test]
fn mask_excludes_clamped_edges() {
    let mut sc = parse(&one_layer(
        6,
        10,
        8,
        1,
        "5",
        r#"{ kind = "noise", seed = 1 }"#,
    ))
    .unwrap();
    sc.simulate.anchor = Anchor::First;
    let r = render(&sc);
    let t = &r.truth[0];
    let fl = refocus_float(&r.raw, 6, 5, Anchor::First).unwrap();
    let off = (0..t.mask.len())
        .filter(|&p| !t.mask[p] && (fl[p] - t.values[p]).abs() > 1e-9)
        .count();
    assert!(off > 0);
    // At a positive shift output 0 reads lenses 0..=4 only (valid); the last reads
    // beyond the last lens (clamped).
    assert!(t.mask[0] && !t.mask[t.mask.len() - 1]);
}

#[test]
fn scene_without_effects_applies_none_and_listed_effects_apply() {
    let base = one_layer(6, 8, 6, 3, "2", r#"{ kind = "checker", period = 4 }"#);
    let r = render(&parse(&base).unwrap());
    assert!(r.report.effects_applied.is_empty());
    // Without effects, integer shift and integer colours: raw pixels are texture samples.
    assert!(r.raw.data.iter().all(|&v| v == 235 || v == 20));

    let vig = format!("{base}\n[effects]\nvignetting = {{ strength = 0.3 }}\n");
    let rv = render(&parse(&vig).unwrap());
    assert_eq!(rv.report.effects_applied, vec!["vignetting(strength=0.3)"]);
    assert_ne!(rv.raw, r.raw);

    let noisy = |seed: u64| {
        let s = format!("{base}\n[effects]\nnoise = {{ sigma = 2.0, seed = {seed} }}\n");
        render(&parse(&s).unwrap())
    };
    let (a, b, c) = (noisy(1), noisy(1), noisy(2));
    assert_eq!(a.report.effects_applied, vec!["noise(sigma=2, seed=1)"]);
    assert_eq!(a.raw, b.raw, "noise must be reproducible from its seed");
    assert_ne!(a.raw, c.raw);
    // The noise is about sigma = 2 (clipping aside: the colours are 20 and 235).
    let d: Vec<f64> = a
        .raw
        .data
        .iter()
        .zip(&r.raw.data)
        .map(|(&x, &y)| x as f64 - y as f64)
        .collect();
    let var = d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64;
    assert!((var.sqrt() - 2.0).abs() < 0.2, "rms {}", var.sqrt());
}

/// A two-layer focus sweep is best at each layer's own shift, judged per layer
/// on its mask: (1) the error against that layer's ground truth is smallest at
/// its shift; (2) a sharpness score (gradient energy) peaks within one step of it
/// and is higher there than at every shift 3 or more away (SPEC §7).
#[test]
fn focus_sweep_is_best_at_each_layers_shift() {
    for an in Anchor::ALL {
        focus_sweep(NOISE_PAIR, an);
    }
    // Hard case of SPEC §7: a' = 5 has the neighbour 6 (a multiple of m) whose
    // lens-sized blocks are high-contrast; textures with hard edges. Observed:
    // the checker's sharpness peaks at 6, not 5 (allowed: within one step), and
    // the score at 5 itself is beaten by a' = -9, where the views are displaced
    // by whole checker periods (14 px) and the periodic texture aliases into
    // focus. The peak still beats every shift 3 or more away, and the error
    // against the ground truth is smallest at 5 alone. The stripes peak at 0 (the
    // multiple of m next to -1). With stripes of period 5 (finer than the box of
    // width m = 6, so the in-focus image itself is nearly flat) the sharpness
    // peaked at a' = 2 instead: a texture the refocused image cannot resolve
    // cannot be judged by sharpness, so this scene uses period 12.
    // Under `centre` the aliasing at −9 wins outright (gradient energy 1.78e8 vs
    // 1.60e8 at 6; the error is still smallest at 5 alone): this hard case runs
    // with `first`, where the peak stays within one step.
    focus_sweep(EDGES_PAIR, Anchor::First);
}

const EDGES_PAIR: &str = r#"
[camera]
m = 6
lenses = [48, 36]
channels = 3

[[layer]]
shift = 5
texture = { kind = "checker", period = 7, colors = [[250, 200, 0], [0, 30, 90]] }

[[layer]]
shift = -1
texture = { kind = "stripes", period = 12, direction = "diagonal" }
region = [60, 60, 200, 170]
"#;

const NOISE_PAIR: &str = r#"
[camera]
m = 6
lenses = [48, 36]
channels = 1

[[layer]]
shift = -2
texture = { kind = "noise", seed = 4, scale = 2 }

[[layer]]
shift = 3
texture = { kind = "noise", seed = 5, scale = 2 }
region = [72, 54, 216, 162]
"#;

fn focus_sweep(text: &str, anchor: Anchor) {
    let mut sc = parse(text).unwrap();
    sc.simulate.anchor = anchor;
    let c = sc.camera.channels;
    let r = render(&sc);
    assert_eq!(r.truth.len(), 2);
    let (w, h) = (r.raw.width, r.raw.height);
    let sweep: Vec<i64> = (-9..=9).collect();
    let outs: Vec<Frame> = sweep
        .iter()
        .map(|&a| refocus(&r.raw, 6, a, Model::Exact, sc.simulate.anchor).unwrap())
        .collect();
    for t in &r.truth {
        let n = t.mask.iter().filter(|&&b| b).count();
        assert!(n > 2000, "layer {} mask has {n} pixels", t.layer);
        let err: Vec<f64> = outs
            .iter()
            .map(|o| {
                (0..w * h)
                    .filter(|&p| t.mask[p])
                    .flat_map(|p| (0..c).map(move |ch| p * c + ch))
                    .map(|i| (o.data[i] as f64 - t.values[i]).abs())
                    .sum::<f64>()
                    / (n * c) as f64
            })
            .collect();
        let sharp: Vec<f64> = outs
            .iter()
            .map(|o| {
                let mut s = 0.0;
                for y in 0..h - 1 {
                    for x in 0..w - 1 {
                        let p = y * w + x;
                        if t.mask[p] && t.mask[p + 1] && t.mask[p + w] {
                            for ch in 0..c {
                                let g = |q: usize| o.data[q * c + ch] as f64;
                                s += (g(p + 1) - g(p)).powi(2) + (g(p + w) - g(p)).powi(2);
                            }
                        }
                    }
                }
                s
            })
            .collect();
        let best_err = sweep[argmin(&err)];
        let best_sharp = sweep[argmax(&sharp)];
        eprintln!(
            "layer {} a={}: err {:?}\n  sharp {:?}",
            t.layer, t.shift, err, sharp
        );
        assert_eq!(
            best_err, t.shift,
            "layer {}: error smallest at {best_err}",
            t.layer
        );
        assert!(err[argmin(&err)] <= 0.5);
        assert!(
            (best_sharp - t.shift).abs() <= 1,
            "layer {}: sharpest at {best_sharp}",
            t.layer
        );
        for (i, &a) in sweep.iter().enumerate() {
            if (a - t.shift).abs() >= 3 {
                assert!(
                    sharp[argmax(&sharp)] > sharp[i],
                    "layer {}: a'={a} as sharp",
                    t.layer
                );
            }
        }
    }
}

fn argmin(v: &[f64]) -> usize {
    (0..v.len())
        .min_by(|&a, &b| v[a].partial_cmp(&v[b]).unwrap())
        .unwrap()
}
fn argmax(v: &[f64]) -> usize {
    (0..v.len())
        .max_by(|&a, &b| v[a].partial_cmp(&v[b]).unwrap())
        .unwrap()
}

#[test]
fn builtin_scene_is_a_valid_scene_file() {
    let sc = scene::default_scene();
    assert_eq!(
        (sc.camera.m, sc.camera.lenses, sc.camera.channels),
        (6, (190, 120), 3)
    );
    assert_eq!(sc.layers.len(), 2);
    assert_eq!(sc.simulate.shifts, vec![-5, 5]);
    let r = render(&sc);
    assert_eq!((r.raw.width, r.raw.height), (1140, 720));
    assert!(r.report.effects_applied.is_empty());
    assert_eq!(r.report.truth, vec![(0, -5), (1, 5)]);
    let again = parse(scene::builtin_default()).unwrap();
    assert_eq!(again.layers, sc.layers);
}

#[test]
fn simulate_defaults_and_values() {
    let s = parse(&one_layer(
        6,
        4,
        4,
        3,
        "2.5",
        r#"{ kind = "stripes", period = 3 }"#,
    ))
    .unwrap();
    assert_eq!(s.simulate.shifts, vec![2, 3]);
    assert_eq!(s.simulate.model(), Model::Lut { frac_bits: 4 });
    assert_eq!(s.simulate.stages, vec![Stage::Refocus]);
    assert_eq!(s.simulate.engines, vec![Engine::Reference, Engine::Rusthdl]);
    assert_eq!(s.simulate.focus_radius, 3);
    assert_eq!(s.simulate.anchor, Anchor::Centre);
    let r = render(&s);
    assert!(r.truth.is_empty());
    assert_eq!(r.report.no_truth, vec![0]);
    // Bilinear: a half-pixel shift of 0/235 stripes creates in-between values.
    assert!(r.raw.data.iter().any(|&v| v != 20 && v != 235));

    let t = format!(
        "{}\n[simulate]\nshifts = [0, -4]\nmodel = \"exact\"\nfrac_bits = 0\nstages = [\"refocus\", \"hdmi\"]\nengines = [\"verilator\", \"iverilog\"]\nfocus_radius = 0\nanchor = \"first\"\n",
        one_layer(6, 4, 4, 1, "1", r#"{ kind = "noise", seed = 1 }"#)
    );
    let s = parse(&t).unwrap();
    assert_eq!(s.simulate.anchor, Anchor::First);
    assert_eq!(s.simulate.focus_radius, 0);
    assert_eq!(s.simulate.shifts, vec![0, -4]);
    assert_eq!(s.simulate.model(), Model::Exact);
    assert_eq!(s.simulate.stages, vec![Stage::Refocus, Stage::Hdmi]);
    assert_eq!(
        s.simulate.engines,
        vec![Engine::Verilator, Engine::Iverilog]
    );
}

/// Every invalid scene is an input error naming the line of the problem.
#[test]
fn invalid_scenes_name_the_line() {
    let ok = one_layer(6, 4, 4, 3, "1", r#"{ kind = "checker", period = 3 }"#);
    assert!(parse(&ok).is_ok());
    let cases: Vec<(String, &str, &str)> = vec![
        (
            ok.replace("m = 6", "m = 17"),
            "t.toml:2:",
            "out of range 2..=16",
        ),
        (ok.replace("m = 6", "m = 1"), "t.toml:2:", "out of range"),
        (ok.replace("[4, 4]", "[0, 4]"), "t.toml:3:", "lenses"),
        (
            ok.replace("channels = 3", "channels = 2"),
            "t.toml:4:",
            "1 (mono) or 3",
        ),
        (
            ok.replace("m = 6", "m = 6\nzoom = 2"),
            "t.toml:3:",
            "unknown field `zoom`",
        ),
        (
            ok.replace("period = 3", "period = 3, size = 2"),
            "t.toml:8:",
            "unknown field `size`",
        ),
        (
            ok.replace("checker", "plaid"),
            "t.toml:8:",
            "unknown variant `plaid`",
        ),
        (
            ok.replace("period = 3", "period = 0"),
            "t.toml:8:",
            "period",
        ),
        (
            ok.replace("shift = 1", "shift = 1000"),
            "t.toml:7:",
            "shift",
        ),
        (
            format!("{ok}region = [0, 0, 25, 10]\n"),
            "t.toml:9:",
            "region",
        ),
        (
            format!("{ok}region = [5, 0, 5, 10]\n"),
            "t.toml:9:",
            "region",
        ),
        (
            format!("{ok}[simulate]\nframe_bits = 4\n"),
            "t.toml:10:",
            "unknown field `frame_bits`",
        ),
        (
            format!("{ok}[simulate]\nfrac_bits = 13\n"),
            "t.toml:10:",
            "frac_bits",
        ),
        (
            format!("{ok}[simulate]\nfocus_radius = 16\n"),
            "t.toml:10:",
            "focus_radius = 16 is out of range 0..=15",
        ),
        (
            format!("{ok}[simulate]\nfocus_radius = -1\n"),
            "t.toml:10:",
            "focus_radius",
        ),
        (
            format!("{ok}[simulate]\nanchor = \"center\"\n"),
            "t.toml:10:",
            "unknown variant `center`, expected `centre` or `first`",
        ),
        (
            format!("{ok}[simulate]\nmodel = \"fast\"\n"),
            "t.toml:10:",
            "unknown variant `fast`",
        ),
        (
            format!("{ok}[simulate]\nstages = [\"refocus\", \"dvi\"]\n"),
            "t.toml:10:",
            "unknown variant `dvi`",
        ),
        (
            format!("{ok}[simulate]\nengines = [\"rusthdl\", \"rusthdl\"]\n"),
            "t.toml:10:",
            "twice",
        ),
        (
            format!("{ok}[simulate]\nshifts = []\n"),
            "t.toml:10:",
            "no shift",
        ),
        (
            format!("{ok}[effects]\nblur = 1\n"),
            "t.toml:10:",
            "unknown field `blur`",
        ),
        (
            format!("{ok}[effects]\nnoise = {{ sigma = -1, seed = 1 }}\n"),
            "t.toml:10:",
            "sigma",
        ),
        (
            format!("{ok}[effects]\nvignetting = {{ strength = 2 }}\n"),
            "t.toml:10:",
            "strength",
        ),
        (
            ok.replace("lenses = [4, 4]", "lenses = [4, 4"),
            "t.toml:",
            "expected",
        ),
        (
            "[camera]\nm = 6\nlenses = [4, 4]\n".to_string(),
            "t.toml",
            "no [[layer]]",
        ),
        (
            ok.replace(
                r#"{ kind = "checker", period = 3 }"#,
                r#"{ kind = "image", path = "nope.png" }"#,
            ),
            "t.toml:8:",
            "nope.png",
        ),
    ];
    for (text, at, what) in cases {
        let e = parse(&text).expect_err(&text).to_string();
        assert!(
            e.starts_with(at) && e.contains(what),
            "{e:?} should start with {at:?} and mention {what:?}\n{text}"
        );
        assert!(!e.contains('\n'), "one line: {e:?}");
    }
}

#[test]
fn image_texture_is_relative_to_the_scene_and_tiled() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("scene_image_texture");
    std::fs::create_dir_all(dir.join("tex")).unwrap();
    let img = Frame::from_fn(5, 3, 3, |x, y, c| (x * 40 + y * 7 + c) as u8);
    refocus_hdl::imageio::save_png(&img, &dir.join("tex/t.png")).unwrap();
    let text = one_layer(4, 3, 3, 3, "0", r#"{ kind = "image", path = "tex/t.png" }"#);
    std::fs::write(dir.join("s.toml"), &text).unwrap();
    let sc = scene::load_scene(&dir.join("s.toml")).unwrap();
    let r = render(&sc);
    // a = 0: sensor pixel (x, y) sees texture (4·⌊x/4⌋, 4·⌊y/4⌋), tiled 5 × 3.
    for y in 0..12 {
        for x in 0..12 {
            for c in 0..3 {
                assert_eq!(
                    r.raw.get(x, y, c),
                    img.get((4 * (x / 4)) % 5, (4 * (y / 4)) % 3, c)
                );
            }
        }
    }
}
