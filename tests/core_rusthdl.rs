//! The RustHDL core in rust-hdl's own simulator against the software
//! reference, bit for bit, on small frames.

mod common;
use common::linear_model::*;
use common::*;
use refocus_hdl::hdl::core::{plan, CoreConfig};
use refocus_hdl::reference::{Anchor, Model};
use refocus_hdl::sim::engine::{Engine, Job};
use refocus_hdl::sim::stimulus::StreamTiming;

/// Frames back to back with no idle line between them, lines at the least
/// period (`W + dh`): every frame's last `dv` output rows come out while the
/// next frame is written. One frame per shift, then two more, `shift_sel`
/// switching every frame; expected frames and the latency from the reference.
pub fn back_to_back_job(cfg: &CoreConfig, seed: u32) -> Job {
    let (_, _, t) = plan(cfg).unwrap();
    assert_eq!(t.min_frame_idle_lines, 0, "the core needs no idle lines");
    let st = StreamTiming {
        line_period: cfg.width() + t.min_line_idle,
        frame_lines: cfg.height(),
        extra_idle: vec![],
        lead_in: 4,
    };
    let n = cfg.shifts.len() + 2;
    let (w, h, c) = (cfg.width(), cfg.height(), cfg.channels);
    let frames: Vec<_> = (0..n)
        .map(|i| test_frame(w, h, c, i + seed as usize, seed * 31 + i as u32))
        .collect();
    let sels: Vec<u8> = (0..n).map(|i| (i % cfg.shifts.len()) as u8).collect();
    Job::new(cfg, &frames, &sels, &st).unwrap()
}

/// Back-to-back frames (no idle lines), nearest and linear, both shift signs,
/// m not a power of 2: frame N + 1's rows must not corrupt frame N's tail.
#[test]
fn back_to_back_frames() {
    // The anchor alternates over the cases (the linear helper picks its own).
    let near = |m, lenses, channels, shifts: Vec<i64>, model, anchor| CoreConfig {
        m,
        lenses,
        channels,
        shifts,
        model,
        interp: Default::default(),
        anchor,
    };
    let cases = [
        (
            "b2b_m5",
            near(5, (4, 3), 1, vec![-7, 3, 9], Model::Exact, Anchor::Centre),
        ),
        (
            "b2b_m6",
            near(
                6,
                (5, 4),
                3,
                vec![4, -6, 11],
                Model::Lut { frac_bits: 4 },
                Anchor::First,
            ),
        ),
        (
            "b2b_m2",
            near(
                2,
                (3, 2),
                3,
                vec![0, 3, -2],
                Model::Lut { frac_bits: 0 },
                Anchor::Centre,
            ),
        ),
        (
            "b2b_lin_m3",
            linear(3, (4, 3), 3, vec![2, -4, 5], Model::Lut { frac_bits: 4 }),
        ),
        (
            "b2b_lin_m6",
            linear(6, (3, 4), 1, vec![-5, 7], Model::Exact),
        ),
    ];
    for (name, cfg) in cases {
        run(Engine::RustHdl, &cfg, &back_to_back_job(&cfg, 3), name);
    }
}

/// m ∈ 2..=8, every shift −2m..=2m (one single-shift core each); the model
/// cycles with the shift (each m meets every model at several shifts of both
/// signs) and the channel count flips every four shifts, so every model runs
/// mono and RGB without the full product of the four.
#[test]
fn sweep_single_shift_cores() {
    for m in 2..=8usize {
        for a in -2 * m as i64..=2 * m as i64 {
            let mi = (a + m as i64).rem_euclid(MODELS.len() as i64) as usize;
            let model = MODELS[mi];
            let channels = if a.div_euclid(4) % 2 == 0 { 3 } else { 1 };
            let cfg = CoreConfig {
                m,
                lenses: small_lenses(m),
                channels,
                shifts: vec![a],
                model,
                interp: Default::default(),
                // both anchors at every m and both signs, the edge lenses too
                anchor: Anchor::ALL[(a.rem_euclid(2)) as usize],
            };
            let job = frames_job(&cfg, (m * 100 + mi * 10) as u32 + a.unsigned_abs() as u32);
            run(Engine::RustHdl, &cfg, &job, &format!("m{m}_{mi}_{a}"));
        }
    }
}

/// The same shift range through run-time `shift_sel`, one frame per shift.
#[test]
fn sweep_multi_shift_cores() {
    for m in 2..=8usize {
        // two models per m, all four over the sweep
        for mi in [m % MODELS.len(), (m + 2) % MODELS.len()] {
            let model = &MODELS[mi];
            for (gi, shifts) in shift_groups(m).into_iter().enumerate() {
                let cfg = CoreConfig {
                    m,
                    lenses: small_lenses(m),
                    channels: 3,
                    shifts,
                    model: *model,
                    interp: Default::default(),
                    anchor: Anchor::ALL[(gi + mi) % 2],
                };
                let job = frames_job(&cfg, (m + mi + gi) as u32);
                run(
                    Engine::RustHdl,
                    &cfg,
                    &job,
                    &format!("multi_m{m}_{mi}_{gi}"),
                );
            }
        }
    }
}

#[test]
fn special_configurations() {
    for (name, cfg) in special_configs() {
        run(Engine::RustHdl, &cfg, &frames_job(&cfg, 5), name);
    }
}

#[test]
fn irregular_idle_gaps() {
    for (name, cfg) in special_configs().into_iter().take(4) {
        run(Engine::RustHdl, &cfg, &irregular_job(&cfg, 9), name);
    }
}

#[test]
fn reset_in_mid_frame() {
    for (name, cfg) in special_configs().into_iter().take(4) {
        run(Engine::RustHdl, &cfg, &reset_job(&cfg, 3), name);
    }
}

#[test]
fn truncated_frame_recovers() {
    for (name, cfg) in special_configs().into_iter().take(3) {
        run(Engine::RustHdl, &cfg, &truncated_job(&cfg, 2), name);
    }
}

/// Linear (SPEC §9) cores: m ∈ 2..=8, two shifts each sampled from −2m..=2m
/// (one of each sign; seed printed, `REFOCUS_SEED` overrides), every model in
/// turn, mono and RGB; each frame set holds random, all-255, impulse, checker
/// and edge-lens frames back to back. Expected frames are the reference's,
/// itself checked against the SPEC §9 brute force in `tests/common`.
#[test]
fn linear_sampled_single_shift_cores() {
    let mut r = seeded("linear_sampled_single_shift_cores");
    for m in 2..=8usize {
        // one sampled shift per m, the sign alternating with m; the other sign
        // runs in the Verilog sweeps (m 3, 4, 5, 8), the 720p paper core (m 6)
        // and the specials (m 7 at ±2m, m 2)
        let j = m % 2;
        let a = sample_shifts(&mut r, m, 2)[j];
        let model = MODELS[m % MODELS.len()];
        // mono and RGB alternate with m / 2: m 2, 3, 6, 7 RGB; 4, 5, 8 mono
        let channels = if (m / 2) % 2 == 1 { 3 } else { 1 };
        let cfg = linear(m, small_lenses(m), channels, vec![a], model);
        let job = checked_linear_job(&cfg, (m * 10 + j) as u32);
        run(Engine::RustHdl, &cfg, &job, &format!("lin_m{m}_{a}"));
    }
}

/// Multi-shift linear cores switching `shift_sel` every frame.
#[test]
fn linear_multi_shift_cores() {
    for (m, shifts, model, ch) in [
        (
            4usize,
            vec![-8i64, -3, 0, 5, 8],
            Model::Lut { frac_bits: 4 },
            3usize,
        ),
        (5, vec![-10, 1, 7], Model::Exact, 1),
    ] {
        let cfg = linear(m, small_lenses(m), ch, shifts, model);
        let job = checked_linear_job(&cfg, m as u32);
        run(Engine::RustHdl, &cfg, &job, &format!("lin_multi_m{m}"));
    }
}

/// Edge lenses (one lens row / column, shifts far past the sensor), a reset in
/// mid-frame, irregular idle gaps and a cut frame, with linear cores.
#[test]
fn linear_special_cases() {
    for (name, cfg) in linear_specials() {
        run(Engine::RustHdl, &cfg, &checked_linear_job(&cfg, 6), name);
    }
    let cfg = linear(3, (4, 3), 3, vec![2, -4], Model::Lut { frac_bits: 4 });
    run(Engine::RustHdl, &cfg, &reset_job(&cfg, 3), "lin_reset");
    run(
        Engine::RustHdl,
        &cfg,
        &irregular_job(&cfg, 9),
        "lin_irregular",
    );
    run(
        Engine::RustHdl,
        &cfg,
        &truncated_job(&cfg, 2),
        "lin_truncated",
    );
}
