//! The focal stack and all-in-focus (SPEC §11) against independent models:
//! a brute-force focus measure and argmax written here from the definition,
//! the rendered scenes' ground-truth depth, and hand-made tie cases.

#[path = "common/anchor_taps.rs"]
mod anchor_taps;

use refocus_hdl::reference::focus::luma_px;
use refocus_hdl::reference::stack::{all_in_focus, all_in_focus_with, AllInFocus, StackConfig};
use refocus_hdl::reference::{refocus_interp, Anchor, Frame, Interp, Model};
use refocus_hdl::scene::{self, truth};
use std::path::Path;

struct Lfsr(u32);
impl Lfsr {
    fn next(&mut self) -> u32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        self.0
    }
}

/// The focus measure of SPEC §11 as written: Y, forward differences (0 past the
/// edge), the (2r+1)² window clipped to the frame, one pixel at a time.
fn brute_measure(s: &Frame, r: i64) -> Vec<u64> {
    let (w, h, c) = (s.width as i64, s.height as i64, s.channels);
    let y = |x: i64, yy: i64| -> i64 {
        let i = ((yy * w + x) as usize) * c;
        luma_px(&s.data[i..i + c]) as i64
    };
    let g = |x: i64, yy: i64| -> u64 {
        let (x1, y1) = ((x + 1).min(w - 1), (yy + 1).min(h - 1));
        ((y(x1, yy) - y(x, yy)).abs() + (y(x, y1) - y(x, yy)).abs()) as u64
    };
    let mut out = vec![];
    for yy in 0..h {
        for x in 0..w {
            let mut sum = 0;
            for dy in -r..=r {
                for dx in -r..=r {
                    let (xx, yq) = (x + dx, yy + dy);
                    if (0..w).contains(&xx) && (0..h).contains(&yq) {
                        sum += g(xx, yq);
                    }
                }
            }
            out.push(sum);
        }
    }
    out
}

/// One slice under the stack's anchor, its taps written out from SPEC §2/§9.
fn brute_slice(frame: &Frame, m: usize, a: i64, cfg: &StackConfig) -> Frame {
    anchor_taps::slice(frame, m, a, cfg.model, cfg.interp, cfg.anchor)
}

/// Every slice kept (its taps from the formulas), the measure brute-forced,
/// argmax by scanning for the first maximum, the composite copied pixel by pixel.
fn brute_stack(frame: &Frame, m: usize, cfg: &StackConfig) -> AllInFocus {
    let slices: Vec<Frame> = cfg
        .shifts
        .iter()
        .map(|&a| brute_slice(frame, m, a, cfg))
        .collect();
    let f: Vec<Vec<u64>> = slices
        .iter()
        .map(|s| brute_measure(s, cfg.radius as i64))
        .collect();
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let mut depth = Frame::new(w, h, 1);
    let mut image = Frame::new(w, h, c);
    for p in 0..w * h {
        let max = f.iter().map(|v| v[p]).max().unwrap();
        let j = f.iter().position(|v| v[p] == max).unwrap();
        depth.data[p] = j as u8;
        image.data[p * c..(p + 1) * c].copy_from_slice(&slices[j].data[p * c..(p + 1) * c]);
    }
    AllInFocus { depth, image }
}

fn random_frame(w: usize, h: usize, c: usize, seed: u32) -> Frame {
    let mut r = Lfsr(seed.wrapping_mul(2654435761) | 1);
    // Blocks of random size so that focus varies across the frame.
    let block = 1 + seed as usize % 4;
    let vals: Vec<u8> = (0..w * h * c).map(|_| (r.next() >> 24) as u8).collect();
    Frame::from_fn(w, h, c, |x, y, ch| {
        vals[((y / block * block) * w + x / block * block) * c + ch]
    })
}

/// The test's own taps: SPEC §2's worked cases (`first`: eq. 18; `centre`,
/// m = 3, a' = 3: {2, 4, 6} at k = 3, {2, 1, 3} at k = 0), `first` is the
/// reference itself, and in the interior `S_centre[r][k] = S_first[r−d][k−d]`.
#[test]
fn the_tests_anchor_taps_are_spec2() {
    let src = |k: usize, anchor| -> Vec<usize> {
        let t = anchor_taps::taps(3, 3, 4, Interp::Nearest, anchor);
        (0..3).map(|i| t[k * 3 + i][0].0).collect()
    };
    assert_eq!(src(0, Anchor::First), [2, 4, 6]);
    assert_eq!(src(3, Anchor::Centre), [2, 4, 6]);
    assert_eq!(src(0, Anchor::Centre), [2, 1, 3]);
    let f = random_frame(14 * 6, 12 * 6, 3, 3);
    for interp in [Interp::Nearest, Interp::Linear] {
        for a in -7..=7 {
            let want = refocus_interp(&f, 6, a, Model::Exact, interp, Anchor::First).unwrap();
            let got = anchor_taps::slice(&f, 6, a, Model::Exact, interp, Anchor::First);
            assert_eq!(got, want, "first, {interp}, a' = {a}");
        }
    }
    // Interior identity (nearest, exact): away from the clamped edge lenses.
    let (w, h) = (f.width as i64, f.height as i64);
    for a in [-3i64, -2, 1, 2, 3] {
        let d = Anchor::Centre.offset(6, a);
        let first = anchor_taps::slice(&f, 6, a, Model::Exact, Interp::Nearest, Anchor::First);
        let centre = anchor_taps::slice(&f, 6, a, Model::Exact, Interp::Nearest, Anchor::Centre);
        // Views reach lenses ⌊(k + i·a' − d)/m⌋ for i < m: keep them inside.
        let reach = 5 * a.abs() + d.abs() + 6;
        let mut n = 0;
        for y in reach..h - reach {
            for x in reach..w - reach {
                for ch in 0..3 {
                    let c = centre.get(x as usize, y as usize, ch);
                    let f0 = first.get((x - d) as usize, (y - d) as usize, ch);
                    assert_eq!(c, f0, "a' = {a} at ({x}, {y})");
                    n += 1;
                }
            }
        }
        assert!(n > 0, "a' = {a}: no interior");
    }
}

#[test]
fn matches_the_brute_force_model() {
    let seed = 0x5eed_u32;
    println!("seed {seed:#x}");
    let mut r = Lfsr(seed);
    let models = [
        Model::Exact,
        Model::Lut { frac_bits: 4 },
        Model::Lut { frac_bits: 0 },
    ];
    for case in 0..14 {
        let m = [2usize, 3, 5, 6][case % 4];
        let c = [1usize, 3][case % 2];
        let (ns, nt) = (2 + r.next() as usize % 5, 2 + r.next() as usize % 4);
        let frame = random_frame(ns * m, nt * m, c, r.next());
        let a0 = -(r.next() as i64 % (2 * m as i64));
        let k = 1 + r.next() as usize % 7;
        let radius = r.next() as usize % 5;
        for anchor in Anchor::ALL {
            let cfg = StackConfig {
                shifts: (a0..a0 + k as i64).collect(),
                model: models[case % 3],
                interp: [Interp::Nearest, Interp::Linear][case / 2 % 2],
                radius,
                anchor,
            };
            let want = brute_stack(&frame, m, &cfg);
            for threads in [1, 3] {
                let got = all_in_focus(&frame, m, &cfg, threads).unwrap();
                assert_eq!(
                    got, want,
                    "case {case}: m={m} C={c} {cfg:?} threads={threads}"
                );
            }
        }
    }
}

/// The fused nearest path (`stack_slices` + `stack_select`, radius ≤ 5) and the
/// plain one (radius 6) against the brute-force model, every emitted slice
/// against `refocus`: m not a power of 2, both shift signs beyond a lens, one-lens
/// frames, all-255 frames, one and two threads.
#[test]
fn fused_nearest_path_matches_the_brute_force_model() {
    let seed = 0xfa57_u32;
    println!("seed {seed:#x}");
    let mut r = Lfsr(seed);
    let models = [
        Model::Exact,
        Model::Lut { frac_bits: 4 },
        Model::Lut { frac_bits: 0 },
        Model::Lut { frac_bits: 7 },
    ];
    for case in 0..36 {
        let m = [3usize, 5, 6, 7, 2, 6][case % 6];
        let c = [3usize, 1, 3, 2][case % 4];
        let (ns, nt) = (1 + r.next() as usize % 5, 1 + r.next() as usize % 4);
        let frame = if case % 5 == 4 {
            Frame::filled(ns * m, nt * m, c, 255)
        } else {
            random_frame(ns * m, nt * m, c, r.next())
        };
        let a0 = -(r.next() as i64 % (3 * m as i64));
        let k = 2 + r.next() as usize % 6;
        let step = 1 + r.next() as i64 % m as i64;
        let cfg = StackConfig {
            shifts: (0..k as i64).map(|j| a0 + j * step).collect(),
            model: models[case % 4],
            interp: Interp::Nearest,
            radius: [0, 1, 2, 3, 5, 6][r.next() as usize % 6],
            // Both anchors on every frame kind (case % 4 picks the model).
            anchor: Anchor::ALL[case / 3 % 2],
        };
        let what = format!("case {case}: m={m} C={c} {ns}x{nt} lenses {cfg:?}");
        let want = brute_stack(&frame, m, &cfg);
        for threads in [1, 2] {
            assert_eq!(
                all_in_focus(&frame, m, &cfg, threads).unwrap(),
                want,
                "{what} threads={threads}"
            );
        }
        let mut seen = vec![];
        let got = all_in_focus_with(&frame, m, &cfg, |j, s| {
            let a = cfg.shifts[j];
            assert_eq!(*s, brute_slice(&frame, m, a, &cfg), "{what} slice {j}");
            seen.push(j);
            Ok(())
        })
        .unwrap();
        assert_eq!(got, want, "{what} with slices");
        assert_eq!(seen, (0..k).collect::<Vec<_>>(), "{what}: slices in order");
    }
}

#[test]
fn ties_go_to_the_lower_index() {
    // Hand-made: slice 0 and slice 2 are the same shift, so their measures tie
    // everywhere; slice 2 must never be chosen, and where slice 1 does not win
    // strictly the answer is 0.
    let frame = random_frame(24, 18, 3, 7);
    let cfg = StackConfig {
        shifts: vec![2, -3, 2],
        model: Model::Exact,
        interp: Interp::Nearest,
        radius: 1,
        anchor: Anchor::First,
    };
    let got = all_in_focus(&frame, 6, &cfg, 1).unwrap();
    assert!(got.depth.data.iter().all(|&d| d < 2));
    assert!(got.depth.data.contains(&0) && got.depth.data.contains(&1));
    let f0 = brute_measure(
        &refocus_interp(&frame, 6, 2, Model::Exact, Interp::Nearest, Anchor::First).unwrap(),
        1,
    );
    let f1 = brute_measure(
        &refocus_interp(&frame, 6, -3, Model::Exact, Interp::Nearest, Anchor::First).unwrap(),
        1,
    );
    for p in 0..f0.len() {
        assert_eq!(got.depth.data[p], (f1[p] > f0[p]) as u8, "pixel {p}");
    }
    // The same slice three times: all zero.
    let cfg = StackConfig {
        shifts: vec![1, 1, 1],
        ..cfg
    };
    assert!(all_in_focus(&frame, 6, &cfg, 2)
        .unwrap()
        .depth
        .data
        .iter()
        .all(|&d| d == 0));
}

#[test]
fn constant_frames_give_a_constant_depth() {
    for (c, v) in [(1, 0u8), (3, 255), (3, 97)] {
        let frame = Frame::filled(30, 24, c, v);
        let cfg = StackConfig {
            shifts: (-4..=4).collect(),
            model: Model::Lut { frac_bits: 4 },
            interp: Interp::Linear,
            radius: 3,
            anchor: Anchor::Centre,
        };
        let a = all_in_focus(&frame, 6, &cfg, 1).unwrap();
        // Every slice is the constant (lut maps it to itself or its rounding),
        // so every measure is 0 and the tie rule picks slice 0.
        assert!(a.depth.data.iter().all(|&d| d == 0), "C={c} v={v}");
        assert_eq!(a.image, brute_slice(&frame, 6, -4, &cfg));
    }
}

/// A scene of noise layers (`(shift, region, seed)`, back to front) on the
/// camera m = 6, 40 × 30 lenses.
/// `(shift, region, seed)` of one noise layer.
type LayerSpec = (i64, Option<[i64; 4]>, u64);

fn layered_scene(layers: &[LayerSpec], channels: usize) -> scene::Scene {
    let mut s = format!("[camera]\nm = 6\nlenses = [40, 30]\nchannels = {channels}\n");
    for &(a, reg, seed) in layers {
        s += &format!(
            "\n[[layer]]\nshift = {a}\ntexture = {{ kind = \"noise\", seed = {seed}, scale = 3 }}\n"
        );
        if let Some([x0, y0, x1, y1]) = reg {
            s += &format!("region = [{x0}, {y0}, {x1}, {y1}]\n");
        }
    }
    scene::parse_scene(&s, "layers", Path::new(".")).unwrap()
}

fn psnr(a: &[u8], b: &[u8], mask: &[bool], c: usize) -> f64 {
    let (mut se, mut n) = (0.0f64, 0usize);
    for (p, _) in mask.iter().enumerate().filter(|(_, &k)| k) {
        for ch in 0..c {
            let d = a[p * c + ch] as f64 - b[p * c + ch] as f64;
            se += d * d;
            n += 1;
        }
    }
    let mse = se / n as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    }
}

/// Depth within one step of the truth on ≥ 70 % of every layer's interior, and
/// there the composite is nearer its own layer's slice than any other layer's
/// (by ≥ 2 dB). Interior: the `m + r` margin around a layer's region edges and
/// the frame edge is left out (a pixel there mixes layers, or clamped views).
#[test]
fn layered_scenes_depth_within_one_step() {
    let cases: Vec<(Vec<LayerSpec>, usize, Vec<i64>)> = vec![
        (
            vec![(-3, None, 11), (3, Some([60, 40, 180, 140]), 12)],
            3,
            (-6..=6).collect(),
        ),
        (
            vec![
                (-4, None, 1),
                (0, Some([30, 20, 130, 120]), 2),
                (4, Some([110, 60, 210, 160]), 3),
            ],
            3,
            (-6..=6).collect(),
        ),
        (
            vec![
                (6, None, 21),
                (-2, Some([0, 0, 120, 90]), 22),
                (2, Some([120, 90, 240, 180]), 23),
                (-6, Some([150, 10, 230, 80]), 24),
            ],
            1,
            (-6..=6).step_by(2).collect(),
        ),
    ];
    let model = Model::Lut { frac_bits: 4 };
    for (layers, channels, shifts) in cases {
        let sc = layered_scene(&layers, channels);
        let rd = scene::render(&sc);
        let cfg = StackConfig {
            shifts: shifts.clone(),
            model,
            interp: Interp::Linear,
            radius: 3,
            anchor: Anchor::First,
        };
        let mut slices = vec![];
        let a = all_in_focus_with(&rd.raw, 6, &cfg, |_, s| {
            slices.push(s.clone());
            Ok(())
        })
        .unwrap();
        let (w, h) = (rd.raw.width, rd.raw.height);
        let depth = truth::depth_layers(&sc);
        let index = |a: i64| shifts.iter().position(|&s| s == a).unwrap();
        for (li, &(shift, ..)) in layers.iter().enumerate() {
            let int = truth::interior(&depth, w, h, li as u16, 6 + cfg.radius);
            let n = int.iter().filter(|&&b| b).count();
            assert!(n > 500, "layer {li} has an interior of only {n} pixels");
            let j = index(shift) as i64;
            let ok = (0..w * h)
                .filter(|&p| int[p] && (a.depth.data[p] as i64 - j).abs() <= 1)
                .count();
            let frac = ok as f64 / n as f64;
            println!(
                "{} layers, C={channels}: layer {li} (a' = {shift}): {:.1} % within one step",
                layers.len(),
                100.0 * frac
            );
            assert!(frac >= 0.70, "layer {li}: only {:.1} %", 100.0 * frac);
            let own = psnr(&a.image.data, &slices[index(shift)].data, &int, channels);
            for (lo, &(other, ..)) in layers.iter().enumerate().filter(|&(lo, _)| lo != li) {
                let p = psnr(&a.image.data, &slices[index(other)].data, &int, channels);
                println!("    vs layer {lo}'s slice: {own:.1} dB own, {p:.1} dB other");
                assert!(
                    own >= p + 2.0,
                    "layer {li}: own {own:.1} dB, layer {lo}'s {p:.1} dB"
                );
            }
        }
    }
}

fn single_layer(shift: i64, channels: usize, texture: &str, step: usize) -> (f64, Vec<usize>) {
    let text = format!(
        "[camera]\nm = 6\nlenses = [40, 30]\nchannels = {channels}\n\n[[layer]]\nshift = {shift}\ntexture = {texture}\n"
    );
    let sc = scene::parse_scene(&text, "single", Path::new(".")).unwrap();
    let rd = scene::render(&sc);
    let s = step as i64;
    let cfg = StackConfig {
        shifts: (shift - 3 * s..=shift + 3 * s).step_by(step).collect(),
        model: Model::Lut { frac_bits: 4 },
        interp: Interp::Linear,
        radius: 3,
        anchor: Anchor::First,
    };
    let a = all_in_focus(&rd.raw, 6, &cfg, 2).unwrap();
    let (w, h) = (rd.raw.width, rd.raw.height);
    let int = truth::interior(&truth::depth_layers(&sc), w, h, 0, 6 + cfg.radius);
    let hist: Vec<usize> = (0..7)
        .map(|i| {
            (0..w * h)
                .filter(|&p| int[p] && a.depth.data[p] as usize == i)
                .count()
        })
        .collect();
    let n: usize = hist.iter().sum();
    println!(
        "single layer a' = {shift}, {texture}, step {step}: interior depth histogram {hist:?}"
    );
    (hist[3] as f64 / n as f64, hist)
}

/// A single plane: the depth is constant (the plane's index, 3 of 7) on its
/// interior. Holds exactly for an 8-pixel checker; on noise a few low-contrast
/// windows pick another slice: there it is not constant (measured 94.5 % and
/// 96.7 % at the plane's index, docs/notes/stack.md) and the test asks ≥ 90 %.
#[test]
fn single_layer_scene_gives_a_constant_depth() {
    let checker = "{ kind = \"checker\", period = 8 }";
    for (shift, channels, step) in [(2i64, 3usize, 2usize), (0, 1, 3), (2, 1, 3)] {
        let (frac, hist) = single_layer(shift, channels, checker, step);
        assert_eq!(frac, 1.0, "a' = {shift}: {hist:?}");
    }
    let noise = "{ kind = \"noise\", seed = 5, scale = 4 }";
    for (shift, channels, step) in [(2i64, 3usize, 3usize), (-5, 1, 4)] {
        let (frac, hist) = single_layer(shift, channels, noise, step);
        assert!(frac >= 0.90, "a' = {shift}: {hist:?}");
    }
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("stack")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn refocus_cmd(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_refocus-hdl"))
        .arg("refocus")
        .args(args)
        .output()
        .unwrap()
}

/// `refocus --all-in-focus`: every file, equal to the library's results; the
/// directory replaced whole; refusals with exit code 2 that leave things as
/// they were.
#[test]
fn cli_writes_the_stack_all_or_nothing() {
    let dir = tmp("cli");
    let sc = layered_scene(&[(-3, None, 1), (3, Some([60, 40, 180, 140]), 2)], 3);
    let raw = scene::render(&sc).raw;
    let raw_png = dir.join("raw.png");
    refocus_hdl::imageio::save_png(&raw, &raw_png).unwrap();
    let out = dir.join("out");
    let raw_s = raw_png.to_str().unwrap();
    let out_s = out.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut a = vec![
            raw_s,
            "--m",
            "6",
            "--shift=-4..=4",
            "--all-in-focus",
            "-o",
            out_s,
        ];
        a.extend_from_slice(extra);
        refocus_cmd(&a)
    };
    let o = run(&["--focus-radius", "2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("   0 -4") && stdout.contains("   8 +4"),
        "{stdout}"
    );
    let cfg = StackConfig {
        shifts: (-4..=4).collect(),
        model: Model::Lut { frac_bits: 4 },
        interp: Interp::Nearest,
        radius: 2,
        anchor: Anchor::Centre,
    };
    let want = all_in_focus(&raw, 6, &cfg, 1).unwrap();
    let load = |n: &str| refocus_hdl::imageio::load(&out.join(n)).unwrap();
    assert_eq!(load("depth.png"), want.depth);
    assert_eq!(load("all_in_focus.png"), want.image);
    // The coloured map with its legend strip below (tested in depth_legend.rs).
    let colour = load("depth_colour.png");
    assert_eq!((colour.channels, colour.width), (3, raw.width));
    assert!(colour.height > raw.height);
    // Slices registered (centre) and named in index order; stack.toml lists them.
    let list = std::fs::read_to_string(out.join("stack.toml")).unwrap();
    let list: toml::Value = toml::from_str(&list).unwrap();
    assert_eq!(list["anchor"].as_str(), Some("centre"));
    let entries = list["slice"].as_array().unwrap();
    assert_eq!(entries.len(), 9);
    for a in -4..=4i64 {
        let j = (a + 4) as usize;
        let name = format!("slice_{j}_a{a:+}.png");
        let e = &entries[j];
        assert_eq!(e["index"].as_integer(), Some(j as i64));
        assert_eq!(e["shift"].as_integer(), Some(a));
        assert_eq!(e["a"].as_float(), Some(a as f64 / 6.0));
        assert_eq!(e["file"].as_str(), Some(name.as_str()));
        assert_eq!(load(&name), brute_slice(&raw, 6, a, &cfg), "a' = {a}");
    }
    // --interp linear is followed.
    let o = run(&["--interp", "linear"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let lin = StackConfig {
        interp: Interp::Linear,
        radius: refocus_hdl::reference::focus::DEFAULT_RADIUS,
        ..cfg.clone()
    };
    assert_eq!(
        load("depth.png"),
        all_in_focus(&raw, 6, &lin, 1).unwrap().depth
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("linear"));
    // Again into the same directory: replaced whole (a smaller range leaves no
    // stale slice behind).
    let o = refocus_cmd(&[
        raw_s,
        "--m",
        "6",
        "--shift=0..=1",
        "--all-in-focus",
        "-o",
        out_s,
    ]);
    assert!(o.status.success());
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "all_in_focus.png",
            "depth.png",
            "depth_colour.png",
            "slice_0_a+0.png",
            "slice_1_a+1.png",
            "stack.toml"
        ]
    );
    // A directory holding something else is refused and left alone.
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("notes.txt"));
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(out.join("slice_1_a+1.png").exists() && !out.join("slice_2_a+2.png").exists());
    // Usage errors.
    for bad in [
        vec![
            raw_s,
            "--m",
            "6",
            "--shift",
            "2",
            "--all-in-focus",
            "-o",
            out_s,
        ],
        vec![
            raw_s,
            "--m",
            "6",
            "--shift=0..=2",
            "--all-in-focus",
            "--focus-radius",
            "99",
            "-o",
            out_s,
        ],
    ] {
        let o = refocus_cmd(&bad);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
    }
    // No temporary directory left beside it.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// `[simulate] all_in_focus = true` scores the depth per layer; a 13-slice RGB
/// stack over a hardware engine does not fit the XC6SLX45 and is refused at
/// the `all_in_focus` key (tests/simulate_stack.rs runs the hardware engines).
#[test]
fn simulate_scores_the_depth() {
    let mut text = String::from("[camera]\nm = 6\nlenses = [30, 24]\nchannels = 3\n");
    text += "\n[[layer]]\nshift = -3\ntexture = { kind = \"noise\", seed = 1, scale = 3 }\n";
    text += "\n[[layer]]\nshift = 3\ntexture = { kind = \"noise\", seed = 2, scale = 3 }\nregion = [40, 30, 140, 110]\n";
    let sim = "\n[simulate]\nshifts = [-6, -5, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5, 6]\nall_in_focus = true\ninterp = \"linear\"\n";
    let opt = refocus_hdl::analysis::simulate::Options::default();
    let sc = scene::parse_scene(
        &format!("{text}{sim}engines = [\"reference\"]\n"),
        "s",
        Path::new("."),
    )
    .unwrap();
    let rep = refocus_hdl::analysis::simulate::simulate_scene(&sc, &opt).unwrap();
    print!("{}", rep.text());
    // The same count made here from the library's stack and the truth map.
    let raw = scene::render(&sc).raw;
    let cfg = StackConfig {
        shifts: (-6..=6).collect(),
        model: Model::Lut { frac_bits: 4 },
        interp: Interp::Linear,
        radius: refocus_hdl::reference::focus::DEFAULT_RADIUS,
        // The scene's anchor (the default, centre): simulate scores that stack.
        anchor: sc.simulate.anchor,
    };
    let a = all_in_focus(&raw, 6, &cfg, 2).unwrap();
    let depth = truth::depth_layers(&sc);
    assert_eq!(rep.depth.len(), 2);
    for (d, (li, j)) in rep.depth.iter().zip([(0u16, 3i64), (1, 9)]) {
        let int = truth::interior(&depth, raw.width, raw.height, li, 6 + cfg.radius);
        let n = int.iter().filter(|&&b| b).count();
        let near = (0..int.len())
            .filter(|&p| int[p] && (a.depth.data[p] as i64 - j).abs() <= 1)
            .count();
        assert_eq!(
            (d.layer, d.interior, d.within_one),
            (li as usize, n, near),
            "{d:?}"
        );
        assert!(n > 1000 && d.fraction_within_one() >= 0.7, "{d:?}");
    }
    assert!(rep.text().contains("all-in-focus depth, layer 1 (a' = 3)"));
    // Nearest here, so that the refusal is the stack's and not linear's.
    // The hardware stack is anchor `first` only: ask for it, to reach the fit check.
    let sim_nearest = sim.replace("interp = \"linear\"\n", "anchor = \"first\"\n");
    let sc = scene::parse_scene(
        &format!("{text}{sim_nearest}engines = [\"reference\", \"rusthdl\"]\n"),
        "s",
        Path::new("."),
    )
    .unwrap();
    let e = refocus_hdl::analysis::simulate::simulate_scene(&sc, &opt).unwrap_err();
    assert!(e.to_string().contains("all_in_focus"), "{e}");
    assert!(e.to_string().contains("does not fit"), "{e}");
    // Off by default.
    let sc = scene::parse_scene(&text, "s", Path::new(".")).unwrap();
    assert!(!sc.simulate.all_in_focus);
}

/// `render --truth` writes the depth truth: grey = front-most layer index.
#[test]
fn render_writes_the_depth_truth() {
    let dir = tmp("render");
    let scene_path = dir.join("s.toml");
    std::fs::write(
        &scene_path,
        "[camera]\nm = 4\nlenses = [10, 8]\nchannels = 1\n\n[[layer]]\nshift = 1\ntexture = { kind = \"noise\", seed = 1 }\n\n[[layer]]\nshift = -2\ntexture = { kind = \"noise\", seed = 2 }\nregion = [8, 4, 20, 16]\n",
    )
    .unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_refocus-hdl"))
        .args(["render"])
        .arg(&scene_path)
        .arg("-o")
        .arg(dir.join("raw.png"))
        .arg("--truth")
        .arg(dir.join("truth"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let d = refocus_hdl::imageio::load(&dir.join("truth").join("depth_truth.png")).unwrap();
    assert_eq!((d.width, d.height, d.channels), (40, 32, 1));
    for y in 0..32 {
        for x in 0..40 {
            let want = ((8..20).contains(&x) && (4..16).contains(&y)) as u8;
            assert_eq!(d.get(x, y, 0), want, "({x}, {y})");
        }
    }
}
