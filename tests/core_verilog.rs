//! The exported Verilog of the core in Icarus and Verilator, against the
//! software reference, bit for bit (the rust-hdl simulation alone proves
//! nothing about the Verilog: RUST-HDL-NOTES pitfall 1). Shift sweeps run as
//! multi-shift cores switching `shift_sel` every frame, so one build covers
//! many shifts; the special cases run as their own cores.

mod common;
use common::linear_model::*;
use common::*;
use refocus_hdl::gen::core::{core_verilog, regenerate_command, CORE_TOP};
use refocus_hdl::gen::testbench::{core_testbench, tb_raster, write_tb_data};
use refocus_hdl::hdl::core::{plan, CoreConfig};
use refocus_hdl::reference::{Anchor, Model};
use refocus_hdl::sim::engine::{Engine, Job};
use refocus_hdl::sim::stimulus::StreamTiming;
use refocus_hdl::sim::tools;
use refocus_hdl::sim::yosys::{synth_xc6s, XC6SLX45};

fn sweep(engine: Engine, ms: &[usize]) {
    for &m in ms {
        // Every model for m = 3 and the paper's m = 6; elsewhere one model a
        // build, exact for odd m and lut F = 4 for even m (rust-hdl runs both
        // for every m in tests/core_rusthdl.rs): a third fewer Verilog builds.
        let models = match m {
            3 | 6 => vec![
                Model::Exact,
                Model::Lut { frac_bits: 4 },
                Model::Lut { frac_bits: 0 },
                Model::Lut { frac_bits: 8 },
            ],
            _ if m % 2 == 1 => vec![Model::Exact],
            _ => vec![Model::Lut { frac_bits: 4 }],
        };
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
                    anchor: Anchor::ALL[(gi + mi + m) % 2],
                };
                let job = frames_job(&cfg, (m * 7 + mi * 3 + gi) as u32);
                run(engine, &cfg, &job, &format!("sweep_m{m}_{mi}_{gi}"));
            }
        }
    }
}

/// Frames back to back with no idle line, lines at the least period `W + dh`
/// (as in tests/core_rusthdl.rs): each frame's last rows come out while the next
/// is written; `shift_sel` switches every frame.
fn back_to_back_job(cfg: &CoreConfig, seed: u32) -> Job {
    let (_, _, t) = plan(cfg).unwrap();
    assert_eq!(t.min_frame_idle_lines, 0);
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

fn specials(engine: Engine) {
    for (name, cfg) in special_configs() {
        run(engine, &cfg, &frames_job(&cfg, 11), name);
    }
    // back to back: the paper's m = 6 (a' = 4, RGB) and m = 5 with both signs
    for (name, cfg) in special_configs().into_iter().step_by(2).take(2) {
        run(
            engine,
            &cfg,
            &back_to_back_job(&cfg, 6),
            &format!("{name}_b2b"),
        );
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

/// Linear (SPEC §9) cores as exported Verilog: one multi-shift core per m
/// (shifts sampled from −2m..=2m with both signs and the extremes, seed
/// printed), the models in turn, mono and RGB; frames as in the rust-hdl tests.
fn linear_sweep(engine: Engine, ms: &[usize], test: &str) {
    let mut r = seeded(test);
    for &m in ms {
        let mut shifts = sample_shifts(&mut r, m, 3);
        shifts.extend([-2 * m as i64, 2 * m as i64]);
        let model = MODELS[m % MODELS.len()];
        let channels = if m % 2 == 0 { 3 } else { 1 };
        let cfg = linear(m, small_lenses(m), channels, shifts, model);
        let job = checked_linear_job(&cfg, m as u32 + 40);
        run(engine, &cfg, &job, &format!("lin_sweep_m{m}"));
    }
}

#[test]
fn verilator_linear_sweep() {
    // m = 6 runs as the 720p paper core below, 3 and 4 in Icarus, all m in
    // rust-hdl; here one odd m that is not a power of 2 and the largest (each
    // is one Verilator build).
    linear_sweep(Engine::Verilator, &[5, 8], "verilator_linear_sweep");
    let cfg = linear(6, (3, 4), 1, vec![-5, 7], Model::Exact);
    let job = back_to_back_job(&cfg, 5);
    run(Engine::Verilator, &cfg, &job, "lin_b2b_m6");
}

#[test]
fn icarus_linear_sweep_and_specials() {
    linear_sweep(Engine::Icarus, &[3, 4], "icarus_linear_sweep");
    let (name, cfg) = linear_specials().swap_remove(1);
    run(Engine::Icarus, &cfg, &checked_linear_job(&cfg, 2), name);
    let cfg = linear(3, (4, 3), 3, vec![2, -4], Model::Lut { frac_bits: 4 });
    run(Engine::Icarus, &cfg, &reset_job(&cfg, 8), "lin_reset");
    run(Engine::Icarus, &cfg, &back_to_back_job(&cfg, 4), "lin_b2b");
}

/// The paper's configuration with `--interp linear` (1140 × 720 RGB, a' = 4,
/// lut F = 4), two frames at real 720p timing through the generated testbench in
/// Verilator: every pixel against the reference (golden.hex).
#[test]
fn verilator_linear_paper_720p_frames() {
    if !refocus_hdl::sim::tools::require("verilator").unwrap() {
        return;
    }
    let mut cfg = CoreConfig::paper();
    cfg.interp = refocus_hdl::reference::Interp::Linear;
    let dir = workdir("lin_720p");
    std::fs::create_dir_all(&dir).unwrap();
    let (v, t) = core_verilog(&cfg).unwrap();
    let tb = core_testbench(&cfg, &t, &regenerate_command(&cfg)).unwrap();
    assert_eq!(
        tb_raster(&cfg, &t),
        (1650, 750),
        "the linear core must fit 720p timing"
    );
    std::fs::write(dir.join("core.v"), v).unwrap();
    std::fs::write(dir.join("tb.v"), tb).unwrap();
    write_tb_data(&cfg, &dir).unwrap();
    let top = format!("{CORE_TOP}_tb");
    tools::run(
        tools::verilator_command(&top, tools::CxxEffort::Long).args(["tb.v", "core.v"]),
        &dir,
    )
    .unwrap();
    let log = tools::run(
        std::process::Command::new(format!("./obj/V{top}"))
            .args(["+input=input.hex", "+golden=golden.hex"]),
        &dir,
    )
    .unwrap();
    assert!(
        log.contains("PASS 2 frames, 1641600 pixels bit-exact"),
        "{log}"
    );
}

/// Yosys `synth_xilinx -family xc6s` of the linear core at the paper's geometry
/// (m = 6, 190 × 120, a' = 4, lut F = 4), one channel: it fits the XC6SLX45,
/// has no latches or undriven nets, and no register-to-register path is deeper
/// than 6 LUTs (74.25 MHz on the −3 part). Mono keeps this run at a third of
/// the RGB core's four CPU minutes (its 36 ROMs of 1.5 K entries dominate);
/// the channels are identical datapaths, and the RGB core's resources are
/// measured by `generate --board none --interp linear` (README).
#[test]
fn linear_paper_core_synthesises_for_xc6slx45() {
    if !refocus_hdl::sim::tools::require("yosys").unwrap() {
        return;
    }
    let mut cfg = CoreConfig::paper();
    cfg.interp = refocus_hdl::reference::Interp::Linear;
    cfg.channels = 1;
    let (v, _) = core_verilog(&cfg).unwrap();
    let r = synth_xc6s(&v, CORE_TOP, &workdir("lin_synth"), &[]).unwrap();
    eprintln!("{}", r.summary(&XC6SLX45));
    assert_eq!(r.latches, 0, "latches: {:?}", r.cells);
    assert_eq!(r.undriven, 0);
    assert!(
        r.does_not_fit(&XC6SLX45).is_none(),
        "{}",
        r.summary(&XC6SLX45)
    );
    assert!(
        r.lut_levels <= 6,
        "{} LUT levels: {:?}",
        r.lut_levels,
        r.deepest_path
    );
    assert!(r.ramb16 + r.ramb8 > 0, "row banks must be block RAM");
}

/// `generate --interp linear` writes a linear core (its header says how to
/// regenerate it), and the Atlys top takes it like every other core option.
#[test]
fn generate_takes_interp_for_the_core_and_the_atlys_top() {
    use clap::Parser;
    use refocus_hdl::cli::{generate::generate_files, Cli, Command as Sub};
    let args = |extra: &[&str]| {
        let mut a = vec![
            "refocus-hdl",
            "generate",
            "--no-synth",
            "--interp",
            "linear",
            "--m",
            "3",
            "--lenses",
            "4,3",
        ];
        a.extend_from_slice(extra);
        match Cli::parse_from(a).command {
            Sub::Generate(g) => g,
            _ => unreachable!(),
        }
    };
    let files = generate_files(&args(&["--board", "none"])).unwrap();
    let core = &files[0].text;
    assert!(core.contains("--interp linear") && core.contains("interp = linear"));
    let files = generate_files(&args(&["--board-shifts", "0,1"])).unwrap();
    let top = files
        .iter()
        .find(|f| f.path.ends_with("refocus_atlys.v"))
        .expect("the Atlys top is written");
    assert!(
        top.text.contains("--interp linear"),
        "header carries --interp"
    );
    // the top's core is the linear one: its logic differs from the nearest top's
    let nearest = Cli::parse_from([
        "refocus-hdl",
        "generate",
        "--no-synth",
        "--m",
        "3",
        "--lenses",
        "4,3",
        "--board-shifts",
        "0,1",
    ]);
    let Sub::Generate(n) = nearest.command else {
        unreachable!()
    };
    let nf = generate_files(&n).unwrap();
    let ntop = nf
        .iter()
        .find(|f| f.path.ends_with("refocus_atlys.v"))
        .unwrap();
    let body = |t: &str| {
        t.lines()
            .filter(|l| !l.starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_ne!(
        body(&top.text),
        body(&ntop.text),
        "linear must change the top's logic"
    );
}
