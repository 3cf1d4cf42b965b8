//! The exported Verilog of the core in Icarus and Verilator, against the
//! software reference, bit for bit (the rust-hdl simulation alone proves
//! nothing about the Verilog: RUST-HDL-NOTES pitfall 1). Shift sweeps run as
//! multi-shift cores switching `shift_sel` every frame, so one build covers
//! many shifts; the special cases run as their own cores.

mod common;
use common::*;
use refocus_hdl::hdl::core::CoreConfig;
use refocus_hdl::reference::Model;
use refocus_hdl::sim::engine::Engine;

fn sweep(engine: Engine, ms: &[usize]) {
    for &m in ms {
        let mut models = vec![Model::Exact, Model::Lut { frac_bits: 4 }];
        if m == 3 || m == 6 {
            models.extend([Model::Lut { frac_bits: 0 }, Model::Lut { frac_bits: 8 }]);
        }
        for (mi, model) in models.into_iter().enumerate() {
            for (gi, shifts) in shift_groups(m).into_iter().enumerate() {
                let channels = if (m + mi) % 2 == 0 { 3 } else { 1 };
                let cfg = CoreConfig {
                    m,
                    lenses: small_lenses(m),
                    channels,
                    shifts,
                    model,
                    interp: Default::default(),
                };
                let job = frames_job(&cfg, (m * 7 + mi * 3 + gi) as u32);
                run(engine, &cfg, &job, &format!("sweep_m{m}_{mi}_{gi}"));
            }
        }
    }
}

fn specials(engine: Engine) {
    for (name, cfg) in special_configs() {
        run(engine, &cfg, &frames_job(&cfg, 11), name);
    }
    for (name, cfg) in special_configs().into_iter().take(2) {
        run(
            engine,
            &cfg,
            &irregular_job(&cfg, 4),
            &format!("{name}_irregular"),
        );
        run(engine, &cfg, &reset_job(&cfg, 8), &format!("{name}_reset"));
    }
}

#[test]
fn icarus_shift_sweep() {
    // Icarus is ~50x slower than Verilator: a subset of m (odd, even, 2^k).
    sweep(Engine::Icarus, &[2, 3, 4, 5]);
}

#[test]
fn verilator_shift_sweep() {
    sweep(Engine::Verilator, &[2, 3, 4, 5, 6, 7, 8]);
}

#[test]
fn icarus_special_cases() {
    specials(Engine::Icarus);
}

#[test]
fn verilator_special_cases() {
    specials(Engine::Verilator);
}
