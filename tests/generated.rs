//! The checked-in generated files: they equal a fresh generation, they are
//! deterministic, and what they claim holds — the core is lint-clean for width,
//! synthesises for the XC6SLX45 without latches, runs two full 720p frames in
//! Verilator bit-exact against the reference, and the ISE script names only
//! files that exist.

use clap::Parser;
use refocus_hdl::cli::generate::{generate_files, Args};
use refocus_hdl::cli::{Cli, Command as Sub};
use refocus_hdl::gen::core::{core_verilog, CORE_TOP};
use refocus_hdl::gen::testbench::write_tb_data;
use refocus_hdl::hdl::core::CoreConfig;
use refocus_hdl::sim::tools::{self, require, run, scratch};
use refocus_hdl::sim::yosys::{synth_xc6s, XC6SLX45};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn default_args() -> Args {
    match Cli::parse_from(["refocus-hdl", "generate", "--no-synth"]).command {
        Sub::Generate(a) => a,
        _ => unreachable!(),
    }
}

fn tmp(name: &str) -> PathBuf {
    scratch(
        PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join("generated")
            .join(name),
    )
    .unwrap()
}

#[test]
fn checked_in_files_equal_a_fresh_generation() {
    let files = generate_files(&default_args()).unwrap();
    assert!(files.len() >= 7);
    for f in &files {
        let p = root().join(&f.path);
        let on_disk = std::fs::read_to_string(&p).unwrap_or_else(|e| {
            panic!(
                "{} is not checked in ({e}): run `cargo run --release -- generate`",
                p.display()
            )
        });
        assert!(
            on_disk == f.text,
            "{} differs from a fresh generation: run `cargo run --release -- generate`",
            f.path.display()
        );
        // Every file says how to regenerate it.
        assert!(
            f.text.lines().take(8).any(|l| l.contains("egenerate")),
            "{} has no regeneration header",
            f.path.display()
        );
    }
    // Same parameters, same bytes.
    let again = generate_files(&default_args()).unwrap();
    for (a, b) in files.iter().zip(&again) {
        assert_eq!(a.text, b.text, "{} is not deterministic", a.path.display());
    }
}

/// The ULX3S's checked-in project (`generate --board ulx3s`: its top, LPF and
/// Makefile; the files it shares with the default generation are the default's).
#[test]
fn checked_in_ulx3s_files_equal_a_fresh_generation() {
    let args = match Cli::parse_from(["refocus-hdl", "generate", "--no-synth", "--board", "ulx3s"])
        .command
    {
        Sub::Generate(a) => a,
        _ => unreachable!(),
    };
    let files = generate_files(&args).unwrap();
    let own = [
        "hdl_out/refocus_ulx3s.v",
        "constraints/ulx3s.lpf",
        "hdl_out/ulx3s/Makefile",
    ];
    for name in own {
        let f = files
            .iter()
            .find(|f| f.path == Path::new(name))
            .unwrap_or_else(|| panic!("generate --board ulx3s writes no {name}"));
        let on_disk = std::fs::read_to_string(root().join(name)).unwrap_or_else(|e| {
            panic!("{name} is not checked in ({e}): run `cargo run --release -- generate --board ulx3s`")
        });
        assert!(
            on_disk == f.text,
            "{name} differs from a fresh generation: run `cargo run --release -- generate --board ulx3s` \
             (then `cargo run --release -- generate` for the shared files)"
        );
        assert!(
            f.text.lines().take(8).any(|l| l.contains("egenerate")),
            "{name}: no header"
        );
    }
    // the Makefile names only files that exist, relative to its directory
    let mk = std::fs::read_to_string(root().join("hdl_out/ulx3s/Makefile")).unwrap();
    for l in mk.lines() {
        if let Some(v) = l
            .strip_prefix("SOURCES = ")
            .or_else(|| l.strip_prefix("LPF = "))
        {
            for f in v.split_whitespace() {
                assert!(
                    root().join("hdl_out/ulx3s").join(f).exists(),
                    "Makefile names {f}"
                );
            }
        }
    }
}

#[test]
fn generate_refuses_bad_configurations_with_exit_code_2() {
    let exe = env!("CARGO_BIN_EXE_refocus-hdl");
    let out = tmp("bad");
    for args in [
        vec!["--m", "1"],
        vec!["--m", "17"],
        vec!["--channels", "2"],
        vec!["--shifts=-40"],
        vec!["--model", "float"],
        vec!["--frac-bits", "13"],
        vec!["--lenses", "190"],
        vec!["--board-shifts", "0,18"],
        vec!["--board-shifts", "0,12", "--anchor", "first"],
        vec!["--anchor", "center"],
        vec!["--video", "4k"],
        vec!["--lenses", "320,180"],
        vec!["--board-shifts=0,-40"],
        vec!["--board", "ulx3s", "--device", "95k"],
        vec!["--board", "ulx3s", "--input", "hdmi"],
        vec!["--board", "atlys", "--device", "lfe5u-85f"],
        vec!["--board", "none", "--device", "xc7a35t"],
        vec![
            "--board",
            "ulx3s",
            "--device",
            "12k",
            "--stack=0,2,4,6,8,10,12,14",
            "--anchor",
            "first",
        ],
    ] {
        let o = Command::new(exe)
            .args(["generate", "--no-synth", "--out"])
            .arg(&out)
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
        assert!(
            std::fs::read_dir(&out).unwrap().next().is_none(),
            "{args:?} wrote files"
        );
    }
}

fn args(extra: &[&str]) -> Args {
    let mut v = vec!["refocus-hdl", "generate", "--no-synth"];
    v.extend(extra);
    match Cli::parse_from(v).command {
        Sub::Generate(a) => a,
        _ => unreachable!(),
    }
}

fn file<'a>(files: &'a [refocus_hdl::gen::Generated], path: &str) -> &'a str {
    &files
        .iter()
        .find(|f| f.path == Path::new(path))
        .unwrap_or_else(|| panic!("{path} not generated"))
        .text
}

/// The issue's first example: the top must be the core the user asked for,
/// and every file's header must carry every option.
#[test]
fn board_top_is_built_from_the_core_options() {
    let a = args(&[
        "--m",
        "4",
        "--lenses",
        "20,12",
        "--channels",
        "1",
        "--shifts",
        "0,2",
    ]);
    let files = generate_files(&a).unwrap();
    let top = file(&files, "hdl_out/refocus_atlys.v");
    assert!(
        top.contains("m = 4, 20 x 12 lenses, 1 channel(s), lut(F=4); shifts [0, 2, 4, 6]"),
        "{}",
        &top[..600]
    );
    assert!(
        top.contains("80 x 48 input at (600, 336) in 720p60"),
        "{}",
        &top[..600]
    );
    let cmd = "refocus-hdl generate --m 4 --lenses 20,12 --channels 1 --shifts=0,2 --model lut \
               --frac-bits 4 --anchor centre --board atlys --board-shifts=0,2,4,6 --video 720p60";
    for f in &files {
        assert!(
            f.text.lines().take(8).any(|l| l.contains(cmd)),
            "{}: header lacks `{cmd}`",
            f.path.display()
        );
    }
    // the second: an m = 4 mono exact board top is no longer refused for the
    // paper's RGB 1140-wide banks
    let a = args(&[
        "--m",
        "4",
        "--shifts",
        "6",
        "--lenses",
        "10,6",
        "--channels",
        "1",
        "--model",
        "exact",
    ]);
    let files = generate_files(&a).unwrap();
    assert!(file(&files, "hdl_out/refocus_atlys.v")
        .contains("m = 4, 10 x 6 lenses, 1 channel(s), exact"));
    // 1080p30, full screen
    let a = args(&["--lenses", "320,180", "--video", "1080p30"]);
    let files = generate_files(&a).unwrap();
    let top = file(&files, "hdl_out/refocus_atlys.v");
    assert!(top.contains("1920 x 1080 input at (0, 0) in 1080p30 (2200 x 1125)"));
    assert!(file(&files, "constraints/atlys.ucf").contains("--video 1080p30"));
}

#[test]
fn board_refusals_name_the_design_limit_and_parameter() {
    let msg = |extra: &[&str]| match generate_files(&args(extra)) {
        Err(e) => {
            assert_eq!(e.exit_code(), 2, "{e}");
            e.to_string()
        }
        Ok(_) => panic!("{extra:?} was not refused"),
    };
    // shifts past the vertical blank are taken (centre: a' = 16 leads by 40
    // lines, 720p blanks 30); past block RAM they are refused
    generate_files(&args(&["--board-shifts", "0,4,16"])).unwrap();
    let m = msg(&["--board-shifts", "0,4,18"]);
    assert!(
        m.contains("refocus_atlys (720p60)'s multi-shift core")
            && m.contains("RAMB16")
            && m.contains("fits is 17")
            && m.contains("--board-shifts"),
        "{m}"
    );
    let m = msg(&["--board-shifts=0,-40"]);
    assert!(
        m.contains("refocus_atlys (720p60)'s multi-shift core") && m.contains("RAMB16"),
        "{m}"
    );
    let m = msg(&["--shifts=-40"]);
    assert!(
        m.contains("the core refocus_core does not fit") && m.contains("--shifts"),
        "{m}"
    );
    let m = msg(&["--lenses", "320,180"]);
    assert!(
        m.contains("1280 x 720 active area") && m.contains("--video"),
        "{m}"
    );
    let m = msg(&["--video", "480p"]);
    assert!(
        m.contains("--video 480p") && m.contains("720p60, 1080p30, tiny"),
        "{m}"
    );
}

fn core_path() -> PathBuf {
    root().join("hdl_out").join(format!("{CORE_TOP}.v"))
}

fn lint_width(verilog: &Path, name: &str) {
    let dir = tmp(name);
    // Waived, with reasons: DECLFILENAME (module names are the generator's),
    // UNUSEDSIGNAL/UNUSEDPARAM (rust-hdl declares every child port and
    // constant, used or not), UNSIGNED (generation-time constants make some
    // bounds checks constant, e.g. lens >= 0). WIDTH is never waived.
    let o = Command::new("verilator")
        .args([
            "--lint-only",
            "-Wall",
            "-Wno-DECLFILENAME",
            "-Wno-UNUSEDSIGNAL",
            "-Wno-UNUSEDPARAM",
            "-Wno-UNSIGNED",
        ])
        .args(["--top-module", CORE_TOP])
        .arg(verilog)
        .current_dir(&dir)
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&o.stderr);
    let warnings: Vec<&str> = log.lines().filter(|l| l.starts_with("%Warning")).collect();
    assert!(
        warnings.is_empty(),
        "{name}: lint warnings:\n{}",
        warnings.join("\n")
    );
    assert!(o.status.success() && !log.contains("%Error"), "{log}");
}

#[test]
fn cores_are_lint_clean_for_width() {
    if !require("verilator").unwrap() {
        return;
    }
    lint_width(&core_path(), "lint_default");
    // Mono, exact (divider, 12-bit banks), several shifts (shift_sel).
    let cfg = CoreConfig {
        m: 7,
        lenses: (4, 3),
        channels: 1,
        shifts: vec![-3, 0, 5],
        model: refocus_hdl::reference::Model::Exact,
        interp: Default::default(),
        anchor: Default::default(),
    };
    let dir = tmp("lint_exact_src");
    let p = dir.join("core.v");
    std::fs::write(&p, core_verilog(&cfg).unwrap().0).unwrap();
    lint_width(&p, "lint_exact");
}

/// The linear cores (SPEC §9: two products per tap), generated to a temp dir:
/// the paper's lut core, and a mono exact one with several shifts of both signs
/// (divider, 12-bit banks, shift_sel) for m = 5.
#[test]
fn linear_cores_are_lint_clean_for_width() {
    if !require("verilator").unwrap() {
        return;
    }
    let paper = CoreConfig {
        interp: refocus_hdl::reference::Interp::Linear,
        ..CoreConfig::paper()
    };
    let exact = CoreConfig {
        m: 5,
        lenses: (4, 3),
        channels: 1,
        shifts: vec![-4, 0, 3],
        model: refocus_hdl::reference::Model::Exact,
        interp: refocus_hdl::reference::Interp::Linear,
        anchor: Default::default(),
    };
    for (name, cfg) in [("lint_linear_lut", paper), ("lint_linear_exact", exact)] {
        let dir = tmp(&format!("{name}_src"));
        let p = dir.join("core.v");
        std::fs::write(&p, core_verilog(&cfg).unwrap().0).unwrap();
        lint_width(&p, name);
    }
}

#[test]
fn default_core_synthesises_for_xc6slx45() {
    if !require("yosys").unwrap() {
        return;
    }
    let v = std::fs::read_to_string(core_path()).unwrap();
    let r = synth_xc6s(&v, CORE_TOP, &tmp("synth"), &[]).unwrap();
    eprintln!("{}", r.summary(&XC6SLX45));
    assert_eq!(r.latches, 0, "latches: {:?}", r.cells);
    assert_eq!(r.undriven, 0);
    assert!(r.does_not_fit(&XC6SLX45).is_none());
    // 74.25 MHz on a -3 part: at most 6 LUT levels between registers.
    assert!(r.lut_levels <= 6, "{} LUT levels", r.lut_levels);
    assert_eq!(r.dsp, 0, "the lut model needs no multiplier");
    assert!(r.ramb16 + r.ramb8 > 0, "row buffers must be block RAM");
}

/// The paper's configuration, 1140 × 720 RGB at real 720p timing (1650 × 750
/// cycles a frame), two frames, through the checked-in testbench and core.
#[test]
fn default_core_two_720p_frames_in_verilator() {
    if !require("verilator").unwrap() {
        return;
    }
    let dir = tmp("full_frame");
    write_tb_data(&CoreConfig::paper(), &dir).unwrap();
    let tb = root().join("testbench").join(format!("{CORE_TOP}_tb.v"));
    run(
        tools::verilator_command(&format!("{CORE_TOP}_tb"), tools::CxxEffort::Long)
            .arg(&tb)
            .arg(core_path()),
        &dir,
    )
    .unwrap();
    let log = run(
        Command::new(format!("./obj/V{CORE_TOP}_tb"))
            .args(["+input=input.hex", "+golden=golden.hex"]),
        &dir,
    )
    .unwrap();
    assert!(
        log.contains("PASS 2 frames, 1641600 pixels bit-exact"),
        "{log}"
    );
}

/// The same testbench catches a wrong golden frame (it can fail).
#[test]
fn testbench_detects_a_wrong_pixel() {
    if !require("iverilog").unwrap() {
        return;
    }
    let cfg = CoreConfig {
        m: 3,
        lenses: (4, 3),
        channels: 3,
        shifts: vec![2],
        model: refocus_hdl::reference::Model::Lut { frac_bits: 4 },
        interp: Default::default(),
        anchor: Default::default(),
    };
    let dir = tmp("tb_fail");
    let (v, t) = core_verilog(&cfg).unwrap();
    let tb = refocus_hdl::gen::testbench::core_testbench(&cfg, &t, "test").unwrap();
    std::fs::write(dir.join("core.v"), v).unwrap();
    std::fs::write(dir.join("tb.v"), tb).unwrap();
    write_tb_data(&cfg, &dir).unwrap();
    let sim = |dir: &Path| {
        run(
            Command::new("iverilog").args(["-g2005", "-o", "tb.vvp", "tb.v", "core.v"]),
            dir,
        )
        .unwrap();
        run(Command::new("vvp").args(["-n", "tb.vvp"]), dir).unwrap()
    };
    assert!(sim(&dir).contains("PASS 2 frames"));
    let g = std::fs::read_to_string(dir.join("golden.hex")).unwrap();
    let mut lines: Vec<String> = g.lines().map(String::from).collect();
    lines[40] = if lines[40] == "000000" {
        "000001".into()
    } else {
        "000000".into()
    };
    std::fs::write(dir.join("golden.hex"), lines.join("\n") + "\n").unwrap();
    let log = sim(&dir);
    assert!(log.contains("FAIL frame 0 pixel (x=4, y=3)"), "{log}");
}

#[test]
fn ise_script_names_only_existing_files() {
    if !require("tclsh").unwrap() {
        return;
    }
    let ise = root().join("hdl_out").join("ise");
    let stub = r#"
set ::xfiles {}
proc project {args} { if {[lindex $args 0] eq "set" && [llength $args] < 3} { error "project set: $args" } }
proc xfile {cmd f} { if {$cmd ne "add"} { error "xfile $cmd" }; if {![file exists $f]} { error "missing file $f" }; lappend ::xfiles $f }
proc process {cmd step args} { if {$cmd eq "get"} { return "up_to_date" } }
source build.tcl
puts "TCL-OK [join $::xfiles ,]"
"#;
    let dir = tmp("tcl");
    std::fs::write(dir.join("stub.tcl"), stub).unwrap();
    let out = run(Command::new("tclsh").arg(dir.join("stub.tcl")), &ise).unwrap();
    assert!(
        out.contains("TCL-OK ../refocus_atlys.v,../../constraints/atlys.ucf"),
        "{out}"
    );
    // Every UCF net is a port of the checked-in top level.
    let top = std::fs::read_to_string(root().join("hdl_out/refocus_atlys.v")).unwrap();
    let ucf = std::fs::read_to_string(root().join("constraints/atlys.ucf")).unwrap();
    let header = top
        .lines()
        .find(|l| l.starts_with("module refocus_atlys("))
        .unwrap();
    for net in refocus_hdl::gen::ucf::ucf_nets(&ucf) {
        assert!(
            header.contains(&net),
            "UCF net {net} is not a port of refocus_atlys"
        );
    }
    assert!(ucf.contains("CONFIG VCCAUX = \"3.3\";"));
}
