//! The anchor (SPEC §2 "Anchor"): a brute force written from the SPEC text
//! (`src_c` from its formula, the sums and both models by hand) against every
//! fast path of the reference, for both anchors, a sampled sweep of `m`
//! (2..=16), both shift signs, edge lenses and saturation; the SPEC's worked
//! check and the interior identity `S_centre[r][k] = S_first[r − d][k − d]`.

use refocus_hdl::reference::shift::src_index;
use refocus_hdl::reference::{
    hstage_lut, refocus, refocus_float, refocus_sums, Anchor, Frame, Model,
};

/// `src_c(k, i) = (m − 1 − i) + m·clamp(floor((k + i·a' − d)/m), 0, n − 1)`,
/// `d = floor((m − 1)·a'/2)` for centre, 0 for first (SPEC §2, by hand).
fn src(k: usize, i: usize, m: usize, a: i64, n: usize, an: Anchor) -> usize {
    let fl = |x: i64, y: i64| {
        let q = x / y;
        if x % y != 0 && (x < 0) != (y < 0) {
            q - 1
        } else {
            q
        }
    };
    let d = match an {
        Anchor::Centre => fl((m as i64 - 1) * a, 2),
        Anchor::First => 0,
    };
    let lens = fl(k as i64 + i as i64 * a - d, m as i64)
        .max(0)
        .min(n as i64 - 1);
    (m - 1 - i) + m * lens as usize
}

fn px(f: &Frame, x: usize, y: usize, c: usize) -> u32 {
    f.data[(y * f.width + x) * f.channels + c] as u32
}

/// `S[r][k] = Σ_g Σ_i E[srcv(r, g)][src(k, i)]` for every sample.
fn brute_sums(f: &Frame, m: usize, a: i64, an: Anchor) -> Vec<u32> {
    let (ns, nt) = (f.width / m, f.height / m);
    let mut v = Vec::with_capacity(f.data.len());
    for r in 0..f.height {
        for k in 0..f.width {
            for c in 0..f.channels {
                let mut s = 0;
                for g in 0..m {
                    for i in 0..m {
                        s += px(f, src(k, i, m, a, ns, an), src(r, g, m, a, nt, an), c);
                    }
                }
                v.push(s);
            }
        }
    }
    v
}

/// SPEC §3 `lut`, both stages by hand: `L[x] = rdiv(x·2^F, m)`, each stage
/// `min(255, (Σ L + 2^(F−1)) >> F)`; returns (horizontal stage, output).
fn brute_lut(f: &Frame, m: usize, a: i64, an: Anchor, fb: u32) -> (Frame, Frame) {
    let l = |x: u32| (2 * ((x as u64) << fb) + m as u64) / (2 * m as u64);
    let stage = |s: u64| -> u8 {
        let v = if fb == 0 {
            s
        } else {
            (s + (1 << (fb - 1))) >> fb
        };
        v.min(255) as u8
    };
    let (ns, nt) = (f.width / m, f.height / m);
    let h = Frame::from_fn(f.width, f.height, f.channels, |k, y, c| {
        stage(
            (0..m)
                .map(|i| l(px(f, src(k, i, m, a, ns, an), y, c)))
                .sum(),
        )
    });
    let o = Frame::from_fn(f.width, f.height, f.channels, |k, r, c| {
        stage(
            (0..m)
                .map(|g| l(px(&h, k, src(r, g, m, a, nt, an), c)))
                .sum(),
        )
    });
    (h, o)
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

fn seed() -> u64 {
    let s = std::env::var("REFOCUS_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_a4c4);
    println!("anchor sweep seed {s} (REFOCUS_SEED replays it)");
    s | 1
}

#[test]
fn spec2_centre_worked_check() {
    // m = 3, a' = 3, centre: k = 3 → {2, 4, 6}; k = 0 → {2, 1, 3}.
    let at = |k| -> Vec<usize> {
        (0..3)
            .map(|i| src(k, i, 3, 3, 10, Anchor::Centre))
            .collect()
    };
    assert_eq!(at(3), vec![2, 4, 6]);
    assert_eq!(at(0), vec![2, 1, 3]);
    for k in 0..30 {
        for i in 0..3 {
            for an in Anchor::ALL {
                assert_eq!(src_index(k, i, 3, 3, 10, an), src(k, i, 3, 3, 10, an));
            }
        }
    }
}

/// Every fast path of the nearest reference equals the brute force, both
/// anchors, m 2..=16 (each m twice: one shift of each sign, sampled up to
/// ±3m so edge lenses clamp), mono and RGB, random and all-255 frames.
#[test]
fn fast_paths_equal_the_definition_for_both_anchors() {
    let mut r = Rng(seed());
    for m in 2..=16usize {
        for sign in [-1i64, 1] {
            let a = sign * (1 + r.below(3 * m as u64) as i64);
            let (ns, nt) = (1 + r.below(4) as usize, 1 + r.below(3) as usize);
            let c = if r.below(2) == 0 { 1 } else { 3 };
            let sat = r.below(4) == 0;
            let f = Frame::from_fn(m * ns, m * nt, c, |_, _, _| {
                if sat {
                    255
                } else {
                    (r.next() >> 56) as u8
                }
            });
            let fb = r.below(13) as u32;
            for an in Anchor::ALL {
                let what = format!("{an} m={m} a={a} {ns}x{nt} c={c} sat={sat} F={fb}");
                let s = brute_sums(&f, m, a, an);
                assert_eq!(refocus_sums(&f, m, a, an).unwrap(), s, "{what}: sums");
                let d = (m * m) as u64;
                let fl = refocus_float(&f, m, a, an).unwrap();
                for (x, &y) in fl.iter().zip(&s) {
                    assert!((x - y as f64 / d as f64).abs() < 1e-9, "{what}: float");
                }
                let ex: Vec<u8> = s
                    .iter()
                    .map(|&v| ((2 * v as u64 + d) / (2 * d)) as u8)
                    .collect();
                assert_eq!(
                    refocus(&f, m, a, Model::Exact, an).unwrap().data,
                    ex,
                    "{what}"
                );
                assert_eq!(
                    refocus(&f, m, a, Model::Float, an).unwrap().data,
                    ex,
                    "{what}"
                );
                let (h, o) = brute_lut(&f, m, a, an, fb);
                assert_eq!(hstage_lut(&f, m, a, an, fb), h, "{what}: lut h stage");
                let lut = Model::Lut { frac_bits: fb };
                assert_eq!(refocus(&f, m, a, lut, an).unwrap(), o, "{what}: lut");
            }
        }
    }
}

/// In the interior (no view clamped under either anchor) the centre image is the
/// first image moved by `d = floor((m − 1)·a'/2)` along both axes; at a' = 0
/// the two are the same image everywhere.
#[test]
fn interior_identity_and_zero_shift() {
    let mut r = Rng(seed() ^ 0x9e37);
    for (m, a) in [
        (3usize, 3i64),
        (6, 4),
        (6, -3),
        (5, -7),
        (7, 2),
        (16, 1),
        (2, -5),
    ] {
        let (ns, nt) = (12usize, 10usize);
        let f = Frame::from_fn(m * ns, m * nt, 1, |_, _, _| (r.next() >> 56) as u8);
        let sc = refocus_sums(&f, m, a, Anchor::Centre).unwrap();
        let sf = refocus_sums(&f, m, a, Anchor::First).unwrap();
        let d = Anchor::Centre.offset(m, a);
        let (w, h) = (f.width as i64, f.height as i64);
        let inside = |k: i64, n: i64| {
            // every view of `first` at k and of `centre` at k + d unclamped
            (0..m as i64).all(|i| {
                let l = (k + i * a).div_euclid(m as i64);
                (0..n).contains(&l)
            })
        };
        let mut n = 0;
        for rr in 0..h {
            for k in 0..w {
                let (k0, r0) = (k - d, rr - d);
                if k0 < 0 || r0 < 0 || k0 >= w || r0 >= h {
                    continue;
                }
                if inside(k0, ns as i64) && inside(r0, nt as i64) {
                    n += 1;
                    assert_eq!(
                        sc[(rr * w + k) as usize],
                        sf[(r0 * w + k0) as usize],
                        "m={m} a={a} r={rr} k={k}"
                    );
                }
            }
        }
        assert!(n > 0, "m={m} a={a}: no interior");
        let s0c = refocus_sums(&f, m, 0, Anchor::Centre).unwrap();
        assert_eq!(s0c, refocus_sums(&f, m, 0, Anchor::First).unwrap());
    }
}
