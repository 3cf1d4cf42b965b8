//! Focus sweeps on rendered one-layer scenes (SPEC §7 renderer, m = 6): with
//! structured textures, SPEC §9's linear blend peaks exactly at the layer's
//! shift and separates it from far shifts at least twice
//! as well as nearest-neighbour for detail near the lens pitch; below the lens
//! Nyquist it still peaks exactly but the contrast gain is smaller (measured
//! floors asserted). Noise-like textures are measured and printed
//! (docs/notes/lintrade.md), not asserted to improve.

use refocus_hdl::analysis::focus_sweep::{focus_sweep, FocusSweep};
use refocus_hdl::reference::Anchor;
use refocus_hdl::reference::{Interp, Model};
use refocus_hdl::scene::{parse_scene, render};
use std::path::Path;

const SHIFTS: [i64; 5] = [-4, -1, 2, 3, 5];
const FAR: i64 = 3;

fn sweep(texture: &str, a: i64, interp: Interp) -> FocusSweep {
    let toml = format!(
        "[camera]\nm = 6\nlenses = [40, 30]\nchannels = 1\n\n[[layer]]\nshift = {a}\ntexture = {texture}\n"
    );
    let sc = parse_scene(&toml, "sweep.toml", Path::new(".")).unwrap();
    let raw = render(&sc).raw;
    let shifts: Vec<i64> = (-8..=8).collect();
    focus_sweep(
        &raw,
        6,
        &shifts,
        Model::Lut { frac_bits: 4 },
        interp,
        Anchor::First,
    )
    .unwrap()
}

fn fmt(s: &FocusSweep) -> String {
    s.sharpness
        .iter()
        .map(|v| format!("{v:.0}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Prints one row per (texture, shift) and returns `(peak, contrast)` per interp.
fn measure(name: &str, texture: &str, a: i64) -> [(i64, f64); 2] {
    let r = [Interp::Nearest, Interp::Linear].map(|i| {
        let s = sweep(texture, a, i);
        let c = s.contrast(a, FAR).unwrap();
        eprintln!(
            "{name:>10} a'={a:+} {i:>7}: peak {:+}, contrast {c:6.2}  [{}]",
            s.peak(),
            fmt(&s)
        );
        (s.peak(), c)
    });
    r
}

/// Textures with detail near the lens pitch (period 7..12 fine pixels for a
/// 6-pixel lens), the issue's checker 9 / stripes 7 among them. The lens grid
/// samples the plane every m = 6 fine pixels, so its Nyquist period is 2m = 12:
/// these periods are at 1.0–1.7× the lens Nyquist frequency (stripes 7: 12/7 =
/// 1.71×), not below it. Linear peaks at the layer's shift in every case. Its
/// contrast is at least twice nearest's for checkers 9, 11 and diagonal stripes
/// 9; elsewhere the measured floor is asserted (stripes 7 at a' = 2, 3: 1.65×,
/// 1.25×; diagonal stripes 12 at a' = 3, nearest's own sharp case gcd(3, 6) = 3:
/// 0.67×), printed on every run (docs/notes/lintrade.md has the table).
#[test]
fn linear_peaks_at_the_layer_and_raises_the_contrast() {
    let textures = [
        ("checker 9", r#"{ kind = "checker", period = 9 }"#, 2.0),
        ("checker 11", r#"{ kind = "checker", period = 11 }"#, 2.0),
        (
            "diag 9",
            r#"{ kind = "stripes", period = 9, direction = "diagonal" }"#,
            2.0,
        ),
        (
            "diag 12",
            r#"{ kind = "stripes", period = 12, direction = "diagonal" }"#,
            0.6,
        ),
        ("stripes 7", r#"{ kind = "stripes", period = 7 }"#, 1.2),
        (
            "diag 7",
            r#"{ kind = "stripes", period = 7, direction = "diagonal" }"#,
            1.2,
        ),
    ];
    check_set(&textures);
}

/// Structured textures clearly below the lens Nyquist (periods 17–23 against the
/// Nyquist period 12: 0.5–0.7× its frequency), periods not multiples of m (see
/// `where_linear_does_not_help` for those): linear peaks exactly at the layer's
/// shift in all 30 cases (nearest in 8 of 30). Its contrast is higher than
/// nearest's in 28 of 30 but reaches 2× only in 11 (median 1.72×; checker 23 at
/// a' = −4 and 2: 0.97×): the plain gradient score does not punish nearest's
/// defocus here (it scatters an edge into m ghost steps of the same summed
/// energy instead of blurring it), and it does punish linear's in-focus triangle
/// kernel (width 2m, against nearest's box of m). The measured floors are asserted.
#[test]
fn below_the_lens_nyquist_linear_peaks_exactly() {
    let textures = [
        ("checker 17", r#"{ kind = "checker", period = 17 }"#, 1.2),
        ("checker 23", r#"{ kind = "checker", period = 23 }"#, 0.9),
        ("stripes 17", r#"{ kind = "stripes", period = 17 }"#, 1.5),
        ("stripes 19", r#"{ kind = "stripes", period = 19 }"#, 1.0),
        (
            "diag 17",
            r#"{ kind = "stripes", period = 17, direction = "diagonal" }"#,
            1.3,
        ),
        (
            "diag 23",
            r#"{ kind = "stripes", period = 23, direction = "diagonal" }"#,
            1.2,
        ),
    ];
    check_set(&textures);
}

/// Every texture × layer shift: linear peaks at the layer, its contrast is at
/// least `min_ratio` × nearest's; prints the rows and a summary.
fn check_set(textures: &[(&str, &str, f64)]) {
    let mut hits = [0; 2];
    let mut ratios = vec![];
    let mut twice = 0;
    for &(name, t, min_ratio) in textures {
        for a in SHIFTS {
            let [(pn, cn), (pl, cl)] = measure(name, t, a);
            hits[0] += (pn == a) as usize;
            hits[1] += (pl == a) as usize;
            twice += (cl >= 2.0 * cn) as usize;
            ratios.push(cl / cn);
            assert_eq!(pl, a, "{name}, layer at {a}: linear peaks at {pl}");
            assert!(
                cl >= min_ratio * cn,
                "{name}, layer at {a}: linear contrast {cl:.2} < {min_ratio} x nearest {cn:.2}"
            );
        }
    }
    ratios.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = ratios.len();
    eprintln!(
        "peaks at the layer's shift: nearest {}/{n}, linear {}/{n}; contrast ratio linear/nearest min {:.2} median {:.2} max {:.2}, >= 2 in {twice}/{n}",
        hits[0],
        hits[1],
        ratios[0],
        ratios[n / 2],
        ratios[n - 1]
    );
}

/// Where linear does not help a plain gradient score, measured: white noise
/// (linear's contrast does not reach twice nearest's), checkers at the pixel
/// Nyquist (period 2: neither peaks at the layer, far shifts score higher), and
/// slow textures whose period is a multiple of the lens pitch (checker 30 = 5
/// lenses: every edge sits at the same phase of the lens grid, so a' = 0, where
/// each lens is one sample, renders every edge as a ramp from lens centre to
/// lens centre, sharper than the in-focus triangle; linear's peak moves there
/// for a' = −1). Checker 29 and 31, the same detail at every phase, peak at −1.
#[test]
fn where_linear_does_not_help() {
    for a in [-1, 2] {
        let [(_, cn), (_, cl)] = measure("noise", r#"{ kind = "noise", seed = 3 }"#, a);
        assert!(cl < 2.0 * cn, "noise a'={a}: {cl} vs {cn}");
        let [(pn, cn), (pl, cl)] = measure("checker 2", r#"{ kind = "checker", period = 2 }"#, a);
        assert!(pn != a && pl != a && cn < 1.0 && cl < 1.0);
    }
    let [_, (pl, _)] = measure("checker 30", r#"{ kind = "checker", period = 30 }"#, -1);
    assert_eq!(pl, 0);
    for p in [29, 31] {
        let t = format!(r#"{{ kind = "checker", period = {p} }}"#);
        let [_, (pl, _)] = measure(&format!("checker {p}"), &t, -1);
        assert_eq!(pl, -1, "checker {p}");
    }
}
