//! The RustHDL core in rust-hdl's own simulator against the software
//! reference, bit for bit, on small frames.

mod common;
use common::*;
use refocus_hdl::hdl::core::CoreConfig;
use refocus_hdl::reference::{Interp, Model};
use refocus_hdl::sim::engine::Engine;

/// m ∈ 2..=8, every shift −2m..=2m (one single-shift core each), all models.
#[test]
fn sweep_single_shift_cores() {
    for m in 2..=8usize {
        for (mi, model) in MODELS.iter().enumerate() {
            for a in -2 * m as i64..=2 * m as i64 {
                let channels = if (a + mi as i64) % 2 == 0 { 3 } else { 1 };
                let cfg = CoreConfig {
                    m,
                    lenses: small_lenses(m),
                    channels,
                    shifts: vec![a],
                    model: *model,
                    interp: Default::default(),
                };
                let job = frames_job(&cfg, (m * 100 + mi * 10) as u32 + a.unsigned_abs() as u32);
                run(Engine::RustHdl, &cfg, &job, &format!("m{m}_{mi}_{a}"));
            }
        }
    }
}

/// The same shift range through run-time `shift_sel`, one frame per shift.
#[test]
fn sweep_multi_shift_cores() {
    for m in 2..=8usize {
        for (mi, model) in MODELS.iter().enumerate() {
            for (gi, shifts) in shift_groups(m).into_iter().enumerate() {
                let cfg = CoreConfig {
                    m,
                    lenses: small_lenses(m),
                    channels: 3,
                    shifts,
                    model: *model,
                    interp: Default::default(),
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

fn lin(m: usize, lenses: (usize, usize), channels: usize, shifts: Vec<i64>, model: Model) -> CoreConfig {
    CoreConfig {
        m,
        lenses,
        channels,
        shifts,
        model,
        interp: Interp::Linear,
    }
}

#[test]
fn linear_smoke() {
    for (m, a, model) in [(3usize, 1i64, Model::Lut { frac_bits: 4 }), (4, -3, Model::Exact), (6, 4, Model::Lut { frac_bits: 4 })] {
        let cfg = lin(m, small_lenses(m), 1, vec![a], model);
        let job = common::linear_model::checked_linear_job(&cfg, 3);
        let t = std::time::Instant::now();
        run(Engine::RustHdl, &cfg, &job, &format!("lin_smoke_{m}_{a}"));
        eprintln!("m={m} a={a} {:?}: {:?} for {} cycles", model, t.elapsed(), job.stim.len() + job.drain);
    }
}
