//! Focus sweeps on rendered one-layer scenes (SPEC §7 renderer, m = 6): with
//! structured textures well below the lens Nyquist, SPEC §9's linear blend peaks
//! exactly at the layer's shift and separates it from far shifts at least twice
//! as well as nearest-neighbour. Noise-like textures are measured and printed
//! (docs/notes/linref.md), not asserted to improve.

use refocus_hdl::analysis::focus_sweep::{focus_sweep, FocusSweep};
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
    focus_sweep(&raw, 6, &shifts, Model::Lut { frac_bits: 4 }, interp).unwrap()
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
/// 6-pixel lens), the issue's checker 9 / stripes 7 among them: linear peaks at
/// the layer's shift in every case. Its contrast is at least twice nearest's for
/// checkers and diagonal stripes 9; for stripes 7 it is higher than nearest's but
/// measured at only 1.25–1.65× for a' = 3 and 2, so ratio ≥ 1.2 is asserted there;
/// for diagonal stripes 12 at a' = 3 (gcd(3, 6) = 3, nearest's own sharp case)
/// nearest's contrast is higher (13.2 vs 8.9), so only the peak is asserted
/// (docs/notes/linref.md has the table).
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
            0.0,
        ),
        ("stripes 7", r#"{ kind = "stripes", period = 7 }"#, 1.2),
        (
            "diag 7",
            r#"{ kind = "stripes", period = 7, direction = "diagonal" }"#,
            1.2,
        ),
    ];
    let mut hits = [0; 2];
    let mut ratios = vec![];
    for (name, t, min_ratio) in textures {
        for a in SHIFTS {
            let [(pn, cn), (pl, cl)] = measure(name, t, a);
            hits[0] += (pn == a) as usize;
            hits[1] += (pl == a) as usize;
            ratios.push(cl / cn);
            assert_eq!(pl, a, "{name}, layer at {a}: linear peaks at {pl}");
            assert!(
                cl >= min_ratio * cn,
                "{name}, layer at {a}: linear contrast {cl:.2} < {min_ratio} x nearest {cn:.2}"
            );
        }
    }
    ratios.sort_by(|a, b| a.partial_cmp(b).unwrap());
    eprintln!(
        "peaks at the layer's shift: nearest {}/30, linear {}/30; contrast ratio linear/nearest min {:.2} median {:.2} max {:.2}",
        hits[0],
        hits[1],
        ratios[0],
        ratios[ratios.len() / 2],
        ratios[ratios.len() - 1]
    );
}

/// Where linear does not help a plain gradient score, as docs/notes/linref.md
/// says: white noise (linear's contrast does not reach twice nearest's), checkers
/// at the pixel Nyquist (period 2: neither peaks at the layer, far shifts score
/// higher), and slow textures (checker 30: the blur of a shift one off the layer
/// scores about the same, linear's peak moves to a neighbour for a' = −1).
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
}
