//! An independent brute-force model of SPEC §9 (written from the SPEC text, not
//! from `src/`): every output sample recomputed from its formula, so linear
//! cores are checked against two models (this and `reference::linear`).
#![allow(dead_code)]

use refocus_hdl::hdl::core::CoreConfig;
use refocus_hdl::reference::{Anchor, Frame, Interp, Model};

/// `[(index, weight); 2]` of output position `k`, view `i`: SPEC §9 verbatim
/// (`centre`: `P = 2(k + i·a') − (m − 1)·a' − (m − 1)`).
fn taps(k: usize, i: usize, m: usize, a: i64, n: usize, an: Anchor) -> [(usize, u64); 2] {
    let (m_, k_, i_) = (m as i64, k as i64, i as i64);
    let centre = if an == Anchor::Centre {
        (m_ - 1) * a
    } else {
        0
    };
    let p = 2 * (k_ + i_ * a) - (m_ - 1) - centre;
    let j = p.div_euclid(2 * m_);
    let w = p - 2 * m_ * j;
    let src = |l: i64| ((m_ - 1 - i_) + m_ * l.clamp(0, n as i64 - 1)) as usize;
    [(src(j), (2 * m_ - w) as u64), (src(j + 1), w as u64)]
}

fn rdiv(n: u64, d: u64) -> u64 {
    (2 * n + d) / (2 * d)
}

fn lut_stage(vals: &[(u64, u64)], m: usize, f: u32) -> u8 {
    // Σ L_w[x] with L_w[x] = rdiv(x·w·2^F, 2m²), then (Σ + 2^(F−1)) >> F, saturated.
    let s: u64 = vals
        .iter()
        .map(|&(x, w)| rdiv((x * w) << f, 2 * (m * m) as u64))
        .sum();
    let v = if f == 0 { s } else { (s + (1 << (f - 1))) >> f };
    v.min(255) as u8
}

/// SPEC §9 under `exact` or `lut` (float is `exact` rounded, not needed here).
pub fn brute_linear(e: &Frame, m: usize, a: i64, model: Model, an: Anchor) -> Frame {
    let (w, h, c) = (e.width, e.height, e.channels);
    let (ns, nt) = (w / m, h / m);
    match model {
        Model::Lut { frac_bits } => {
            let hs = Frame::from_fn(w, h, c, |k, y, ch| {
                let v: Vec<(u64, u64)> = (0..m)
                    .flat_map(|i| taps(k, i, m, a, ns, an))
                    .map(|(x, wt)| (e.get(x, y, ch) as u64, wt))
                    .collect();
                lut_stage(&v, m, frac_bits)
            });
            Frame::from_fn(w, h, c, |k, r, ch| {
                let v: Vec<(u64, u64)> = (0..m)
                    .flat_map(|g| taps(r, g, m, a, nt, an))
                    .map(|(y, wt)| (hs.get(k, y, ch) as u64, wt))
                    .collect();
                lut_stage(&v, m, frac_bits)
            })
        }
        _ => Frame::from_fn(w, h, c, |k, r, ch| {
            let mut t = 0u64;
            for g in 0..m {
                for (y, wv) in taps(r, g, m, a, nt, an) {
                    for i in 0..m {
                        for (x, wh) in taps(k, i, m, a, ns, an) {
                            t += wv * wh * e.get(x, y, ch) as u64;
                        }
                    }
                }
            }
            rdiv(t, 4 * (m as u64).pow(4)) as u8
        }),
    }
}

/// One frame per shift of `cfg` (then one more), contents cycling through
/// [`super::test_frame`] (random, all-255, impulse, checker, edge lenses), at
/// the tightest timing; the reference's expected frames are first checked
/// against [`brute_linear`].
pub fn checked_linear_job(
    cfg: &refocus_hdl::hdl::core::CoreConfig,
    seed: u32,
) -> refocus_hdl::sim::engine::Job {
    let (_, _, t) = refocus_hdl::hdl::core::plan(cfg).unwrap();
    let st = refocus_hdl::sim::stimulus::StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        t.min_line_idle,
        t.min_frame_idle_lines,
    );
    let n = cfg.shifts.len();
    let frames: Vec<Frame> = (0..=n)
        .map(|i| {
            super::test_frame(
                cfg.width(),
                cfg.height(),
                cfg.channels,
                i + seed as usize,
                seed * 17 + i as u32,
            )
        })
        .collect();
    let sels: Vec<u8> = (0..=n).map(|i| (i % n) as u8).collect();
    let job = refocus_hdl::sim::engine::Job::new(cfg, &frames, &sels, &st).unwrap();
    for (i, f) in frames.iter().enumerate() {
        let a = cfg.shifts[sels[i] as usize];
        assert!(
            job.expected[i] == brute_linear(f, cfg.m, a, cfg.model, cfg.anchor),
            "reference differs from the SPEC §9 brute force: {} m={} a={a} {:?}",
            cfg.anchor,
            cfg.m,
            cfg.model
        );
    }
    job
}

/// A linear core configuration: anchor `centre` where the core takes it
/// (odd `m`, or shifts of one parity: one weight-table parity), else `first`,
/// so the linear tests run both anchors.
pub fn linear(
    m: usize,
    lenses: (usize, usize),
    channels: usize,
    shifts: Vec<i64>,
    model: Model,
) -> CoreConfig {
    CoreConfig {
        m,
        lenses,
        channels,
        anchor: if m % 2 == 1 || shifts.iter().all(|a| (a - shifts[0]) % 2 == 0) {
            Anchor::Centre
        } else {
            Anchor::First
        },
        shifts,
        model,
        interp: Interp::Linear,
    }
}

/// The sweep's random source: seed from `REFOCUS_SEED` or fixed, printed.
pub fn seeded(test: &str) -> super::Lfsr {
    let seed = std::env::var("REFOCUS_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20261213u32);
    eprintln!("{test}: seed {seed} (REFOCUS_SEED to change)");
    super::Lfsr::new(seed)
}

/// `n` shifts from −2m..=2m: alternately negative (−2m..=−1) and not (0..=2m).
pub fn sample_shifts(r: &mut super::Lfsr, m: usize, n: usize) -> Vec<i64> {
    let m2 = 2 * m as i64;
    (0..n)
        .map(|j| {
            let v = (r.next() % (m2 as u32)) as i64;
            if j % 2 == 0 {
                -1 - v
            } else {
                v + (r.next() % 2) as i64
            }
        })
        .collect()
}

/// Linear configurations at the edges (beside the sweeps).
pub fn linear_specials() -> Vec<(&'static str, CoreConfig)> {
    vec![
        (
            "lin_one_lens_row",
            linear(4, (5, 1), 1, vec![3, -8], Model::Lut { frac_bits: 2 }),
        ),
        (
            "lin_one_lens_column",
            linear(3, (1, 3), 3, vec![-6, 5], Model::Exact),
        ),
        (
            "lin_m7_far_shift",
            linear(7, (3, 2), 1, vec![14, -14], Model::Lut { frac_bits: 8 }),
        ),
        (
            "lin_m2_exact",
            linear(2, (4, 3), 3, vec![-4, 0, 4], Model::Exact),
        ),
    ]
}
