//! `--interp linear` (SPEC §9) against a brute-force reading of the SPEC text.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use refocus_hdl::reference::bound::linear_lut_error_bound;
use refocus_hdl::reference::linear::{
    linear_lut_table, nearest_tap_table, refocus_interp, refocus_linear, refocus_linear_float,
    refocus_taps,
};
use refocus_hdl::reference::lut::lut_table;
use refocus_hdl::reference::Anchor;
use refocus_hdl::reference::{refocus, Frame, Interp, Model};

// ---------------------------------------------------------------------------
// Brute force, written from SPEC §9 only: integer division by hand, no shared code.

/// `P = 2·(k + i·a') − (m − 1)`, `j = floor(P / 2m)`, `w = P − 2m·j`; the two
/// sensor columns `(m−1−i) + m·clamp(j | j+1)` with weights `2m − w`, `w`.
/// Anchor `centre` (SPEC §9): `P = 2·(k + i·a') − (m − 1)·a' − (m − 1)`.
fn taps(k: usize, i: usize, m: usize, a: i64, n: usize, an: Anchor) -> [(usize, u64); 2] {
    let centre = if an == Anchor::Centre {
        (m as i64 - 1) * a
    } else {
        0
    };
    let p = 2 * (k as i64 + i as i64 * a) - (m as i64 - 1) - centre;
    let d = 2 * m as i64;
    let mut j = p / d;
    if p % d != 0 && p < 0 {
        j -= 1;
    }
    let w = p - d * j;
    assert!((0..d).contains(&w));
    let col = |l: i64| (m - 1 - i) + m * l.max(0).min(n as i64 - 1) as usize;
    [(col(j), (d - w) as u64), (col(j + 1), w as u64)]
}

fn px(f: &Frame, x: usize, y: usize, c: usize) -> u64 {
    f.data[(y * f.width + x) * f.channels + c] as u64
}

/// `T = Σ_g Σ_i Σ_b Σ_c Wv_b(r,g)·Wh_c(k,i)·E[row_b][col_c]`.
fn brute_t(f: &Frame, m: usize, a: i64, an: Anchor, r: usize, k: usize, ch: usize) -> u64 {
    let (ns, nt) = (f.width / m, f.height / m);
    let mut t = 0;
    for g in 0..m {
        for (row, wv) in taps(r, g, m, a, nt, an) {
            for i in 0..m {
                for (col, wh) in taps(k, i, m, a, ns, an) {
                    t += wv * wh * px(f, col, row, ch);
                }
            }
        }
    }
    t
}

/// `T` of every sample, in `Frame::data` order.
fn brute_ts(f: &Frame, m: usize, a: i64, an: Anchor) -> Vec<u64> {
    let mut v = vec![];
    for r in 0..f.height {
        for k in 0..f.width {
            for c in 0..f.channels {
                v.push(brute_t(f, m, a, an, r, k, c));
            }
        }
    }
    v
}

/// Each stage `min(255, (Σ_i (L_{2m−w}[x0] + L_w[x1]) + 2^(F−1)) >> F)`,
/// `L_w[x] = rdiv(x·w·2^F, 2m²)`.
fn brute_lut(f: &Frame, m: usize, a: i64, an: Anchor, fb: u32) -> Frame {
    let d = 2 * (m * m) as u64;
    let l = |w: u64, x: u64| (2 * ((x * w) << fb) + d) / (2 * d);
    let stage = |sum: u64| -> u8 {
        let v = if fb == 0 {
            sum
        } else {
            (sum + (1 << (fb - 1))) >> fb
        };
        v.min(255) as u8
    };
    let (ns, nt) = (f.width / m, f.height / m);
    let h = Frame::from_fn(f.width, f.height, f.channels, |k, y, c| {
        stage(
            (0..m)
                .flat_map(|i| taps(k, i, m, a, ns, an))
                .map(|(col, w)| l(w, px(f, col, y, c)))
                .sum(),
        )
    });
    Frame::from_fn(f.width, f.height, f.channels, |x, r, c| {
        stage(
            (0..m)
                .flat_map(|g| taps(r, g, m, a, nt, an))
                .map(|(row, w)| l(w, px(&h, x, row, c)))
                .sum(),
        )
    })
}

fn max_err(o: &Frame, truth: &[f64]) -> f64 {
    o.data
        .iter()
        .zip(truth)
        .map(|(&a, &b)| (a as f64 - b).abs())
        .fold(0.0, f64::max)
}

/// Checks all three models and the bound on one frame; returns the lut error.
/// The anchor alternates with `F` (even: centre), so both run every sweep.
fn check_all(f: &Frame, m: usize, a: i64, fb: u32, what: &str) -> f64 {
    let an = Anchor::ALL[fb as usize % 2];
    let what = &format!("{what} {an}");
    let ts = brute_ts(f, m, a, an);
    let d = 4 * (m as u64).pow(4);
    let t: Vec<f64> = ts.iter().map(|&x| x as f64 / d as f64).collect();
    let fl = refocus_linear_float(f, m, a, an).unwrap();
    assert_eq!(fl.len(), t.len());
    for (x, y) in fl.iter().zip(&t) {
        assert!((x - y).abs() < 1e-9, "{what}: float {x} vs {y}");
    }
    let ex = Frame {
        data: ts.iter().map(|&x| ((2 * x + d) / (2 * d)) as u8).collect(),
        ..f.clone()
    };
    assert_eq!(
        refocus_linear(f, m, a, Model::Exact, an).unwrap(),
        ex,
        "{what}: exact"
    );
    // float rounded half up equals exact (module docs of reference::linear).
    assert_eq!(
        refocus_linear(f, m, a, Model::Float, an).unwrap(),
        ex,
        "{what}: float"
    );
    assert!(max_err(&ex, &t) <= 0.5, "{what}: exact error");
    let model = Model::Lut { frac_bits: fb };
    let o = refocus_linear(f, m, a, model, an).unwrap();
    assert_eq!(o, brute_lut(f, m, a, an, fb), "{what}: lut F={fb}");
    let e = max_err(&o, &t);
    let b = linear_lut_error_bound(m, fb);
    assert!(e <= b, "{what}: lut F={fb} error {e} > bound {b}");
    e
}

// ---------------------------------------------------------------------------

fn arb_case() -> impl Strategy<Value = (Frame, usize, i64, u32)> {
    (
        2usize..=16,
        1usize..=4,
        1usize..=3,
        prop_oneof![Just(1usize), Just(3usize)],
    )
        .prop_flat_map(|(m, ns, nt, c)| {
            (
                Just((m, ns, nt, c)),
                proptest::collection::vec(any::<u8>(), m * ns * m * nt * c),
                -3 * m as i64..=3 * m as i64,
                0u32..=12,
            )
        })
        .prop_map(|((m, ns, nt, c), data, a, fb)| {
            let f = Frame {
                width: m * ns,
                height: m * nt,
                channels: c,
                data,
            };
            (f, m, a, fb)
        })
}

/// Random frames, m 2..16, shifts −3m..3m, mono and RGB, every F: all three models
/// equal the brute force and lut is within its bound. Sampled with a printed seed
/// (set `LINEAR_SEED` to replay one).
#[test]
fn random_frames_equal_brute_force() {
    let seed: u64 = std::env::var("LINEAR_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs())
                .unwrap_or(1)
        });
    eprintln!("random_frames_equal_brute_force: LINEAR_SEED={seed}");
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &bytes);
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: 120,
            failure_persistence: None,
            ..Config::default()
        },
        rng,
    );
    runner
        .run(&arb_case(), |(f, m, a, fb)| {
            check_all(
                &f,
                m,
                a,
                fb,
                &format!("seed {seed} m={m} a={a} c={}", f.channels),
            );
            Ok(())
        })
        .unwrap();
}

/// Structured frames for every m 2..16: all-255, all-0, impulses in the corners
/// and inside, edge lenses that differ from the rest (the clamp), both shift signs
/// up to ±3m; every model equals the brute force.
#[test]
fn hard_cases_every_m() {
    let mut worst: Vec<(f64, usize, u32)> = vec![];
    for m in 2..=16usize {
        let (ns, nt) = (3, 2);
        let (w, h) = (m * ns, m * nt);
        let mut frames = vec![
            ("all 255", Frame::filled(w, h, 3, 255)),
            ("all 0", Frame::filled(w, h, 1, 0)),
        ];
        for (bx, by) in [(0, 0), (w - 1, h - 1), (w / 2, h / 2)] {
            frames.push((
                "impulse",
                Frame::from_fn(w, h, 1, |x, y, _| if (x, y) == (bx, by) { 255 } else { 0 }),
            ));
        }
        frames.push((
            "edge lenses",
            Frame::from_fn(w, h, 3, |x, y, c| {
                if x < m || x >= w - m || y < m {
                    (40 * c + 200) as u8
                } else {
                    (x * 7 + y * 3) as u8
                }
            }),
        ));
        let mi = m as i64;
        for a in [-3 * mi, -mi - 1, -1, 0, 1, mi, 2 * mi + 1, 3 * mi] {
            for (i, (name, f)) in frames.iter().enumerate() {
                // Two F per case (cycled) keeps the run short; every F is seen.
                let fb = ((a.unsigned_abs() as usize + 3 * i + m) % 13) as u32;
                let e = check_all(f, m, a, fb, &format!("{name} m={m} a={a}"));
                worst.push((e, m, fb));
                let lut =
                    refocus_linear(f, m, a, Model::Lut { frac_bits: 4 }, Anchor::First).unwrap();
                if *name == "all 0" {
                    assert!(lut.data.iter().all(|&v| v == 0));
                }
                if *name == "all 255" {
                    let ex = refocus_linear(f, m, a, Model::Exact, Anchor::First).unwrap();
                    assert!(ex.data.iter().all(|&v| v == 255));
                    // lut: each pair of entries errs by at most 1 (two half-up
                    // roundings), m pairs by at most m ≤ 16 < 2^F / 2 for F ≥ 6,
                    // so white stays white there (at lower F it need not).
                    for fb in [6, 12] {
                        let o =
                            refocus_linear(f, m, a, Model::Lut { frac_bits: fb }, Anchor::First)
                                .unwrap();
                        assert!(o.data.iter().all(|&v| v == 255), "m={m} a={a} F={fb}");
                    }
                }
            }
        }
    }
    worst.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
    eprintln!("largest linear lut errors (err, m, F): {:?}", &worst[..3]);
}

/// SPEC §9: `L_{2m} = L` for every m and F, and with every weight 0 (the nearest
/// rule written as taps `(src, 2m), (src, 0)`) the linear engine is exactly
/// SPEC §3's `lut`, `exact` and `float`.
#[test]
fn weight_zero_is_spec3_lut() {
    for m in 2..=16usize {
        for fb in 0..=12 {
            assert_eq!(linear_lut_table(m, 2 * m as u32, fb), lut_table(m, fb));
        }
        let (w, h) = (m * 4, m * 3);
        let mut s = 7u64 + m as u64;
        for c in [1usize, 3] {
            let f = Frame::from_fn(w, h, c, |_, _, _| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 56) as u8
            });
            for a in [-(m as i64) - 2, -1, 0, 1, 2 * m as i64 + 1] {
                let ht = nearest_tap_table(m, a, w / m, Anchor::First);
                let vt = nearest_tap_table(m, a, h / m, Anchor::First);
                for model in [
                    Model::Exact,
                    Model::Float,
                    Model::Lut {
                        frac_bits: (m % 13) as u32,
                    },
                ] {
                    assert_eq!(
                        refocus_taps(&f, m, &ht, &vt, model).unwrap(),
                        refocus(&f, m, a, model, Anchor::First).unwrap(),
                        "m={m} a={a} {model}"
                    );
                }
                for fb in [0, 4, 12] {
                    let model = Model::Lut { frac_bits: fb };
                    assert_eq!(
                        refocus_taps(&f, m, &ht, &vt, model).unwrap(),
                        refocus(&f, m, a, model, Anchor::First).unwrap()
                    );
                }
            }
        }
    }
}

/// The dispatcher runs the rule its `Interp` names; bad input is an error.
#[test]
fn dispatcher_and_bad_input() {
    let f = Frame::from_fn(18, 12, 3, |x, y, c| (x * 13 + y * 7 + c * 50) as u8);
    for model in [Model::Exact, Model::Lut { frac_bits: 4 }] {
        assert_eq!(
            refocus_interp(&f, 6, 2, model, Interp::Nearest, Anchor::First).unwrap(),
            refocus(&f, 6, 2, model, Anchor::First).unwrap()
        );
        assert_eq!(
            refocus_interp(&f, 6, 2, model, Interp::Linear, Anchor::First).unwrap(),
            refocus_linear(&f, 6, 2, model, Anchor::First).unwrap()
        );
    }
    assert!(refocus_linear(
        &Frame::filled(13, 12, 1, 0),
        6,
        0,
        Model::Exact,
        Anchor::First
    )
    .is_err());
    assert!(refocus_linear(&f, 17, 0, Model::Exact, Anchor::First).is_err());
    assert!(refocus_linear(&f, 6, 0, Model::Lut { frac_bits: 13 }, Anchor::First).is_err());
    let bad = vec![[(0usize, 12u32), (0, 0)]; 17];
    assert!(refocus_taps(&f, 6, &bad, &bad, Model::Exact).is_err());
}

/// Frames of 2 and 4 channels take the generic loops: same rules.
#[test]
fn other_channel_counts_equal_brute_force() {
    for (m, c) in [(2usize, 2usize), (5, 4), (6, 2)] {
        let f = Frame::from_fn(m * 3, m * 2, c, |x, y, ch| {
            ((x * 31 + y * 17 + ch * 101) % 256) as u8
        });
        for a in [-(m as i64) - 1, 0, 1, 2 * m as i64 + 1] {
            check_all(
                &f,
                m,
                a,
                (m as u32 + a.unsigned_abs() as u32) % 13,
                "channels",
            );
        }
    }
}
