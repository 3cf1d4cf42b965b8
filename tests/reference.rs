//! The software reference against independent, brute-force readings of SPEC §2–3.

use proptest::prelude::*;
use refocus_hdl::reference::bound::{exact_error_bound, lut_error_bound};
use refocus_hdl::reference::lut::lut_table;
use refocus_hdl::reference::Anchor;
use refocus_hdl::reference::{refocus, refocus_float, Frame, Model};

// ---------------------------------------------------------------------------
// Independent implementation of SPEC §2 and §3, written from the text only.

/// `src(k, i) = (m − 1 − i) + m · clamp(floor((k + i·a') / m), 0, n − 1)`.
fn src(k: usize, i: usize, m: usize, a: i64, n: usize) -> usize {
    let num = k as i64 + i as i64 * a;
    let mut q = num / m as i64;
    if num % m as i64 != 0 && num < 0 {
        q -= 1; // toward −∞
    }
    let q = q.max(0).min(n as i64 - 1) as usize;
    (m - 1 - i) + m * q
}

fn px(f: &Frame, x: usize, y: usize, c: usize) -> u8 {
    f.data[(y * f.width + x) * f.channels + c]
}

/// The double sum `S[r][k]` of SPEC §2, straight from the definition.
fn brute_sum(f: &Frame, m: usize, a: i64, r: usize, k: usize, c: usize) -> u64 {
    let (ns, nt) = (f.width / m, f.height / m);
    let mut s = 0u64;
    for g in 0..m {
        for i in 0..m {
            s += px(f, src(k, i, m, a, ns), src(r, g, m, a, nt), c) as u64;
        }
    }
    s
}

fn brute_exact(f: &Frame, m: usize, a: i64) -> Frame {
    let d = (m * m) as u64;
    Frame::from_fn(f.width, f.height, f.channels, |k, r, c| {
        let s = brute_sum(f, m, a, r, k, c);
        ((2 * s + d) / (2 * d)) as u8
    })
}

/// SPEC §3 `lut`: the two 8-bit stages, each `min(255, (Σ L + 2^(F−1)) >> F)`.
fn brute_lut(f: &Frame, m: usize, a: i64, fb: u32) -> Frame {
    let l: Vec<u64> = (0..256u64)
        .map(|x| (2 * (x << fb) + m as u64) / (2 * m as u64))
        .collect();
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
                .map(|i| l[px(f, src(k, i, m, a, ns), y, c) as usize])
                .sum(),
        )
    });
    Frame::from_fn(f.width, f.height, f.channels, |x, r, c| {
        stage(
            (0..m)
                .map(|g| l[px(&h, x, src(r, g, m, a, nt), c) as usize])
                .sum(),
        )
    })
}

fn real_mean(f: &Frame, m: usize, a: i64) -> Vec<f64> {
    let mut v = Vec::new();
    for r in 0..f.height {
        for k in 0..f.width {
            for c in 0..f.channels {
                v.push(brute_sum(f, m, a, r, k, c) as f64 / (m * m) as f64);
            }
        }
    }
    v
}

fn max_err(o: &Frame, truth: &[f64]) -> f64 {
    o.data
        .iter()
        .zip(truth)
        .map(|(&a, &b)| (a as f64 - b).abs())
        .fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------

fn arb_frame() -> impl Strategy<Value = (Frame, usize, i64, u32)> {
    (
        2usize..=16,
        1usize..=5,
        1usize..=4,
        prop_oneof![Just(1usize), Just(3usize)],
    )
        .prop_flat_map(|(m, ns, nt, c)| {
            let n = m * ns * m * nt * c;
            (
                Just((m, ns, nt, c)),
                proptest::collection::vec(any::<u8>(), n),
                -3 * m as i64..=3 * m as i64,
                0u32..=12,
            )
        })
        .prop_map(|((m, ns, nt, c), data, a, fb)| {
            (
                Frame {
                    width: m * ns,
                    height: m * nt,
                    channels: c,
                    data,
                },
                m,
                a,
                fb,
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn exact_equals_brute_force((f, m, a, _fb) in arb_frame()) {
        let o = refocus(&f, m, a, Model::Exact, Anchor::First).unwrap();
        prop_assert_eq!(o, brute_exact(&f, m, a));
    }

    #[test]
    fn lut_equals_brute_force((f, m, a, fb) in arb_frame()) {
        let o = refocus(&f, m, a, Model::Lut { frac_bits: fb }, Anchor::First).unwrap();
        prop_assert_eq!(o, brute_lut(&f, m, a, fb));
    }

    #[test]
    fn models_within_their_bounds_of_float((f, m, a, fb) in arb_frame()) {
        let t = real_mean(&f, m, a);
        let fl = refocus_float(&f, m, a, Anchor::First).unwrap();
        for (x, y) in fl.iter().zip(&t) {
            prop_assert!((x - y).abs() < 1e-9);
        }
        let e = max_err(&refocus(&f, m, a, Model::Exact, Anchor::First).unwrap(), &t);
        prop_assert!(e <= exact_error_bound());
        let e = max_err(&refocus(&f, m, a, Model::Lut { frac_bits: fb }, Anchor::First).unwrap(), &t);
        prop_assert!(e <= lut_error_bound(m, fb), "m={} F={} err={} bound={}", m, fb, e, lut_error_bound(m, fb));
    }
}

/// Hard cases for every `m` and `F`, and a few shifts of both signs.
#[test]
fn hard_cases_every_m_and_f() {
    let mut worst = vec![];
    for m in 2..=16usize {
        let (ns, nt) = (4, 3);
        let (w, h) = (m * ns, m * nt);
        let mut frames = vec![
            ("all 255", Frame::filled(w, h, 3, 255)),
            ("all 0", Frame::filled(w, h, 3, 0)),
            (
                "nyquist",
                Frame::from_fn(w, h, 1, |x, y, _| if (x + y) % 2 == 0 { 255 } else { 0 }),
            ),
        ];
        // A single bright pixel in a dark frame, in a corner and inside.
        for (bx, by) in [(0, 0), (w - 1, h - 1), (w / 2, h / 2)] {
            frames.push((
                "bright pixel",
                Frame::from_fn(w, h, 1, |x, y, _| if (x, y) == (bx, by) { 255 } else { 0 }),
            ));
        }
        // First and last lens of each row/column differ from the rest (clamp).
        frames.push((
            "edge lenses",
            Frame::from_fn(w, h, 3, |x, y, c| {
                let edge = x < m || x >= w - m || y < m || y >= h - m;
                if edge {
                    (40 * c + 200) as u8
                } else {
                    (x * 7 + y * 3) as u8
                }
            }),
        ));
        for fb in 0..=12u32 {
            let bound = lut_error_bound(m, fb);
            let lut = lut_table(m, fb);
            for a in [-(2 * m as i64) - 1, -1, 0, 1, m as i64, 2 * m as i64 + 1] {
                for (name, f) in &frames {
                    let o = refocus(f, m, a, Model::Lut { frac_bits: fb }, Anchor::First).unwrap();
                    assert_eq!(o, brute_lut(f, m, a, fb), "{name} m={m} F={fb} a={a}");
                    let e = max_err(&o, &real_mean(f, m, a));
                    assert!(e <= bound, "{name} m={m} F={fb} a={a}: {e} > {bound}");
                    worst.push((e, m, fb));
                    // White stays white once F ≥ 4 (for F < 4 some m lose up to
                    // 3 LSB, e.g. m = 7, F = 0: 7·L[255] = 7·36 = 252; the constant
                    // test below predicts those values exactly).
                    if *name == "all 255" && fb >= 4 {
                        assert!(o.data.iter().all(|&v| v == 255), "all-255 m={m} F={fb}");
                    }
                    if *name == "all 0" {
                        assert!(o.data.iter().all(|&v| v == 0));
                    }
                    if *name == "all 255" && fb == 0 {
                        let e = refocus(f, m, a, Model::Exact, Anchor::First).unwrap();
                        assert!(e.data.iter().all(|&v| v == 255));
                    }
                    if fb == 4 && a == 1 {
                        let e = refocus(f, m, a, Model::Exact, Anchor::First).unwrap();
                        assert_eq!(e, brute_exact(f, m, a), "{name} m={m} a={a}");
                    }
                }
            }
            // Constant images: exact keeps the value, lut stays within its bound;
            // the value is predicted by applying one stage twice.
            for v in 0..=255u32 {
                let f = Frame::filled(w, h, 1, v as u8);
                let o = refocus(&f, m, 3, Model::Lut { frac_bits: fb }, Anchor::First).unwrap();
                let stage = |x: u32| -> u32 {
                    let s = m as u32 * lut[x as usize];
                    (if fb == 0 {
                        s
                    } else {
                        (s + (1 << (fb - 1))) >> fb
                    })
                    .min(255)
                };
                let expect = stage(stage(v)) as u8;
                assert!(o.data.iter().all(|&x| x == expect));
                assert!((expect as f64 - v as f64).abs() <= bound);
                if fb == 0 {
                    assert_eq!(refocus(&f, m, 3, Model::Exact, Anchor::First).unwrap(), f);
                }
            }
        }
    }
    worst.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
    eprintln!("largest lut errors seen (err, m, F): {:?}", &worst[..3]);
}

/// Observed lut error on random images never exceeds the bound, for every (m, F).
#[test]
fn lut_error_bound_holds_on_random_images() {
    let mut state = 12345u64;
    let mut rnd = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) as u8
    };
    for m in 2..=16usize {
        let f = Frame::from_fn(m * 5, m * 4, 3, |_, _, _| rnd());
        for fb in 0..=12u32 {
            for a in [-7i64, 0, 2, 5, 13] {
                let t = real_mean(&f, m, a);
                let o = refocus(&f, m, a, Model::Lut { frac_bits: fb }, Anchor::First).unwrap();
                let e = max_err(&o, &t);
                assert!(e <= lut_error_bound(m, fb), "m={m} F={fb} a={a}: {e}");
                if m == 6 && fb >= 4 {
                    assert!(e <= 1.0, "m=6 F={fb}: {e}");
                }
            }
        }
    }
}

#[test]
fn rejects_bad_geometry() {
    let f = Frame::filled(13, 12, 1, 0);
    assert!(refocus(&f, 6, 0, Model::Exact, Anchor::First).is_err());
    assert!(refocus(&f, 1, 0, Model::Exact, Anchor::First).is_err());
    assert!(refocus(&f, 17, 0, Model::Exact, Anchor::First).is_err());
    let f = Frame::filled(12, 12, 1, 0);
    assert!(refocus(&f, 6, 0, Model::Lut { frac_bits: 13 }, Anchor::First).is_err());
}

/// `float` rounded to 8 bits is the correctly rounded mean, i.e. `exact`.
#[test]
fn float_rounded_equals_exact() {
    let mut state = 99u64;
    for m in 2..=16usize {
        let f = Frame::from_fn(m * 4, m * 3, 3, |_, _, _| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
            (state >> 40) as u8
        });
        for a in [-5i64, 0, 3, 7] {
            assert_eq!(
                refocus(&f, m, a, Model::Float, Anchor::First).unwrap(),
                refocus(&f, m, a, Model::Exact, Anchor::First).unwrap()
            );
        }
    }
}

/// Frames with other channel counts take the generic loop: same rules.
#[test]
fn other_channel_counts_match_brute_force() {
    for (m, c) in [(2usize, 2usize), (5, 4), (6, 2), (16, 4)] {
        let f = Frame::from_fn(m * 3, m * 2, c, |x, y, ch| {
            ((x * 31 + y * 17 + ch * 101) % 256) as u8
        });
        for a in [-(m as i64) - 1, 0, 1, 2 * m as i64 + 1] {
            assert_eq!(
                refocus(&f, m, a, Model::Exact, Anchor::First).unwrap(),
                brute_exact(&f, m, a)
            );
            for fb in [0, 4, 12] {
                assert_eq!(
                    refocus(&f, m, a, Model::Lut { frac_bits: fb }, Anchor::First).unwrap(),
                    brute_lut(&f, m, a, fb)
                );
            }
        }
    }
}
