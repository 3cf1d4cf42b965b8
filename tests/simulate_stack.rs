//! `simulate` with `[simulate] all_in_focus = true` over the hardware engines:
//! the stack core `refocus_stack` in rust-hdl, Verilator and Icarus on a
//! rendered two-layer scene, every view (all-in-focus, depth, each slice)
//! and `out_depth` bit-exact against the reference stack; a fault injected
//! into one engine's stack output is reported with the engine and the first
//! wrong pixel; what the generator refuses is refused (exit 2) before any
//! work, at the scene line that asks for it.

use refocus_hdl::analysis::simulate::{simulate_file, Options};
use refocus_hdl::hdl::stack::view_name;
use refocus_hdl::scene::Stage;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("simulate_stack")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Two noise layers in focus at a' = −1 (back) and 2 (a panel in front),
/// m = 3, 10 × 6 lenses (30 × 18 pixels): small enough for rust-hdl and
/// Icarus (whose run of the stack core is the slowest part). `front` adds a
/// third layer at a' = 0.
fn scene(channels: usize, front: bool, simulate: &str) -> String {
    let third = if front {
        "[[layer]]\nshift = 0\ntexture = { kind = \"checker\", period = 2 }\nregion = [3, 9, 12, 18]\n\n"
    } else {
        ""
    };
    format!(
        "[camera]\nm = 3\nlenses = [10, 6]\nchannels = {channels}\n\n\
         [[layer]]\nshift = -1\ntexture = {{ kind = \"noise\", seed = 1, scale = 2 }}\n\n\
         [[layer]]\nshift = 2\ntexture = {{ kind = \"noise\", seed = 2, scale = 2 }}\nregion = [12, 3, 27, 15]\n\n\
         {third}[simulate]\nanchor = \"first\"\n{simulate}"
    )
}

fn write(d: &Path, text: &str) -> PathBuf {
    let p = d.join("s.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn simulate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_refocus-hdl"))
        .arg("simulate")
        .args(args)
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Every engine, every view, bit-exact; the report says so per view and engine.
#[test]
fn all_in_focus_over_every_engine_passes() {
    passes("pass", true, &[-1, 0, 2], "");
}

/// The same with `interp = "linear"` (SPEC §9 slices): two slices, and a
/// 3 × 3 focus window (`focus_radius = 1`) in the reference and the hardware.
#[test]
fn linear_all_in_focus_over_every_engine_passes() {
    let extra = "interp = \"linear\"\nfocus_radius = 1\n";
    passes("pass_linear", false, &[-1, 2], extra);
}

/// `simulate` of the scene (third layer if `front`) with these stack
/// `shifts` and `extra` `[simulate]` lines over every engine there are tools
/// for: PASS, every view and stage bit-exact per engine, the depth scored.
fn passes(name: &str, front: bool, shifts: &[i64], extra: &str) {
    let tools = ["verilator", "iverilog"]
        .iter()
        .all(|t| refocus_hdl::sim::tools::require(t).unwrap());
    let engines = if tools {
        "[\"reference\", \"rusthdl\", \"verilator\", \"iverilog\"]"
    } else {
        "[\"reference\", \"rusthdl\"]"
    };
    let d = dir(name);
    let list: Vec<String> = shifts.iter().map(|a| a.to_string()).collect();
    let p = write(
        &d,
        &scene(
            1,
            front,
            &format!(
                "shifts = [{}]\n{extra}all_in_focus = true\nengines = {engines}\n",
                list.join(", ")
            ),
        ),
    );
    let opt = Options {
        work: d.join("work"),
        progress: false,
        ..Options::default()
    };
    let t0 = std::time::Instant::now();
    let r = simulate_file(&p, &opt).unwrap();
    let txt = r.text();
    println!("{txt}");
    println!("simulate took {:.1} s", t0.elapsed().as_secs_f64());
    assert!(r.passed(), "{:?}", r.first_mismatch());
    assert!(txt.contains("result: PASS"), "{txt}");
    assert!(txt.contains("stages built: refocus, stack\n"), "{txt}");
    let r_want = if extra.contains("focus_radius = 1") {
        1
    } else {
        3
    };
    assert!(
        txt.contains(&format!("focus radius {r_want})")),
        "focus radius {r_want} not in: {txt}"
    );
    assert!(r.modules_built.iter().any(|m| m == "refocus_stack"));
    assert!(r.modules_built.iter().any(|m| m == "refocus_core"));
    let want_views: Vec<String> = (0..shifts.len() + 2)
        .map(|v| view_name(v, shifts))
        .collect();
    assert_eq!(r.stack_views, want_views);
    let hw: &[&str] = if tools {
        &["rusthdl", "verilator", "iverilog"]
    } else {
        &["rusthdl"]
    };
    for e in hw {
        for st in [Stage::Refocus, Stage::Stack] {
            let run = r
                .runs
                .iter()
                .find(|x| x.stage == st && x.engine == *e)
                .unwrap_or_else(|| panic!("no {st:?} run of {e}"));
            assert!(run.skipped.is_none() && run.cycles > 0, "{run:?}");
            let n = shifts.len() + if st == Stage::Stack { 2 } else { 0 };
            assert_eq!(run.exact, vec![true; n], "{st:?} {e}");
        }
        assert!(
            txt.contains(&format!("stack/{e} bit-exact;")),
            "{e} not in: {txt}"
        );
    }
    for v in &want_views {
        assert!(txt.contains(&format!(", {v}:")), "view {v} not in: {txt}");
    }
    // The depth score against the scene's truth, both layers.
    let layers: &[(usize, i64)] = if front {
        &[(0, -1), (1, 2), (2, 0)]
    } else {
        &[(0, -1), (1, 2)]
    };
    assert_eq!(
        r.depth
            .iter()
            .map(|d| (d.layer, d.shift))
            .collect::<Vec<_>>(),
        layers
    );
}

/// A fault in one engine's stack output (the depth view of Verilator, RGB:
/// the 32-bit pixel + depth bus) is reported: exit 1, the stage, engine,
/// frame, view and pixel; the refocus stage and the other views still pass.
/// Faults that cannot land are refused.
#[test]
fn a_fault_in_the_stack_is_detected() {
    let e = if refocus_hdl::sim::tools::require("verilator").unwrap() {
        "verilator"
    } else {
        "rusthdl"
    };
    let d = dir("fault");
    let p = write(
        &d,
        &scene(
            3,
            false,
            &format!("shifts = [-1, 2]\nall_in_focus = true\nengines = [\"reference\", \"{e}\"]\n"),
        ),
    );
    let ps = p.to_str().unwrap();
    let o = simulate(&[ps, &format!("--inject-fault=stack:{e}:1:5,4")]);
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    println!("{out}{err}");
    assert_eq!(o.status.code(), Some(1), "{err}");
    let want =
        format!("stack stage, engine {e}: frame 1 (depth index (in every byte)) pixel (x=5, y=4)");
    assert!(err.contains(&want), "{err}");
    assert!(
        out.contains(&format!("result: FAIL, first mismatch: {want}")),
        "{out}"
    );
    for (view, verdict) in [
        ("0, all-in-focus", "bit-exact"),
        ("1, depth index (in every byte)", "MISMATCH"),
        ("2, slice 0 (a' = -1)", "bit-exact"),
        ("3, slice 1 (a' = 2)", "bit-exact"),
    ] {
        let line = format!("view {view}: stack/{e} {verdict};");
        assert!(out.contains(&line), "'{line}' not in: {out}");
    }
    assert!(out.contains(&format!("shift a' = -1: refocus/{e} bit-exact;")));
    assert!(out.contains(&format!("shift a' = 2: refocus/{e} bit-exact;")));
    // Without the fault the same scene passes: the comparison is what fails.
    let o = simulate(&[ps]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    // Faults that cannot land.
    let other = if e == "verilator" {
        "rusthdl"
    } else {
        "verilator"
    };
    for (f, needle) in [
        (format!("stack:{other}:0:0,0"), "does not run a stack stage"),
        (
            "stack:iverilog:0:0,0".to_string(),
            "does not run a stack stage",
        ),
        (format!("stack:{e}:4:0,0"), "outside the 4 frame(s)"),
        (format!("stack:{e}:0:30,0"), "outside"),
    ] {
        let o = simulate(&[ps, &format!("--inject-fault={f}")]);
        assert_eq!(o.status.code(), Some(2), "{f}");
        assert!(text(&o.stderr).contains(needle), "{f}: {}", text(&o.stderr));
    }
    // No stack stage without all_in_focus.
    let q = write(&d, &scene(1, false, "shifts = [-1, 2]\n"));
    let o = simulate(&[q.to_str().unwrap(), "--inject-fault=stack:rusthdl:0:0,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("does not run a stack stage"));
}

/// The 1-based line of the first line of `text` that contains `key`.
fn line_of(text: &str, key: &str) -> usize {
    text.lines().position(|l| l.contains(key)).unwrap() + 1
}

/// Exit 2 before any work (no output, nothing in the work directory), with
/// `file:line:` of the key that asks for what the generator refuses.
#[test]
fn refusals_point_at_the_scene() {
    let d = dir("refuse");
    let hw = "engines = [\"reference\", \"rusthdl\"]\n";
    let big = format!(
        "[camera]\nm = 6\nlenses = [190, 120]\nchannels = 1\n\n[[layer]]\nshift = 0\ntexture = {{ kind = \"noise\", seed = 1 }}\n\n\
         [simulate]\nanchor = \"first\"\nshifts = [-4, -2, 0, 2, 4]\nall_in_focus = true\n{hw}"
    );
    let cases: [(String, &str, &[&str]); 3] = [
        (
            big,
            "all_in_focus",
            &["all_in_focus = true over engines rusthdl: the stack core refocus_stack does not fit", "RAMB16", "116", "[simulate] shifts"],
        ),
        (
            scene(1, false, &format!("shifts = [15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1]\nall_in_focus = true\n{hw}")),
            "all_in_focus",
            &["refocus_stack takes 1..=14 slices"],
        ),
        (
            scene(3, false, &format!("shifts = [-1, 2]\nmodel = \"float\"\nall_in_focus = true\n{hw}")),
            "model",
            &["model = \"float\" has no hardware (engines rusthdl)"],
        ),
    ];
    for (i, (sc, key, needles)) in cases.iter().enumerate() {
        let sub = d.join(format!("c{i}"));
        std::fs::create_dir_all(&sub).unwrap();
        let p = write(&sub, sc);
        let work = sub.join("work");
        let t0 = std::time::Instant::now();
        let o = simulate(&[p.to_str().unwrap(), "--work", work.to_str().unwrap()]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{key}: {err}");
        let at = format!("{}:{}:", p.display(), line_of(sc, &format!("{key} =")));
        assert!(
            err.starts_with(&format!("error: {at}")),
            "{at} not at the start of: {err}"
        );
        for n in *needles {
            assert!(err.contains(n), "'{n}' not in: {err}");
        }
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(o.stdout.is_empty(), "{}", text(&o.stdout));
        let litter = std::fs::read_dir(&work).map(|r| r.count()).unwrap_or(0);
        assert_eq!(litter, 0, "{key}: work started in {}", work.display());
        assert!(
            t0.elapsed().as_secs_f64() < 5.0,
            "{key}: refusal took {:?}",
            t0.elapsed()
        );
    }
}
