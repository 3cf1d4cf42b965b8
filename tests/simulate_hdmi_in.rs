//! `simulate` with `stages = ["hdmi_in", "refocus", "hdmi"]`: a scene's frame
//! sent as TMDS by the software encoder, received by the DVI receiver's pixel
//! domain (the software decoder, rust-hdl, the exported `dvi_rx_decoder` in
//! Verilator or Icarus) and compared bit for bit with the rendered frame, then
//! refocused and sent and decoded back, each stage against the reference. The
//! stage orders `simulate` refuses. (A flipped received pixel being caught is a
//! unit test in `analysis::hdmi_in_stage`.)

#[path = "common/cli.rs"]
mod cli_common;

use cli_common::{dir, refused, run, s, stderr};
use refocus_hdl::analysis::simulate::{simulate_file, Options};
use refocus_hdl::scene::{self, Stage};
use std::path::{Path, PathBuf};

fn scene_text(channels: usize, stages: &str, engines: &str) -> String {
    let colors = if channels == 3 {
        "[[250, 30, 90], [10, 200, 255]]"
    } else {
        "[[255], [0]]"
    };
    format!(
        r#"[camera]
m = 3
lenses = [6, 4]
channels = {channels}

[[layer]]
shift = 1
texture = {{ kind = "checker", period = 2, colors = {colors} }}

[[layer]]
shift = -2
texture = {{ kind = "noise", seed = 7 }}
region = [4, 3, 14, 10]

[simulate]
shifts = [1, -2]
model = "lut"
stages = {stages}
engines = {engines}
"#
    )
}

fn write_scene(d: &Path, name: &str, text: &str) -> PathBuf {
    let p = d.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

fn full_chain(channels: usize, engines: &[&str]) {
    let d = dir("simulate_hdmi_in", &format!("chain{channels}"));
    let list = format!(
        "[{}]",
        engines
            .iter()
            .map(|e| format!("\"{e}\""))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let path = write_scene(
        &d,
        &format!("hdmi_in_{channels}"),
        &scene_text(channels, r#"["hdmi_in", "refocus", "hdmi"]"#, &list),
    );
    let sc = scene::load_scene(&path).unwrap();
    assert_eq!(
        sc.simulate.stages,
        [Stage::HdmiIn, Stage::Refocus, Stage::Hdmi]
    );
    let opt = Options {
        work: d.join("work"),
        ..Options::default()
    };
    let r = simulate_file(&path, &opt).unwrap();
    let text = r.text();
    eprintln!("{text}");
    assert!(r.passed(), "{:?}", r.first_mismatch());
    assert!(text.contains("result: PASS"), "{text}");
    assert_eq!(r.stages, ["hdmi_in", "refocus", "hdmi"]);
    for m in ["dvi_rx_decoder", "hdmi_stage"] {
        assert!(r.modules_built.iter().any(|x| x == m), "{m}: {text}");
    }
    // Every engine ran every stage (the reference is the refocus yardstick),
    // bit-exact on both frames.
    for e in engines {
        for st in [Stage::HdmiIn, Stage::Refocus, Stage::Hdmi] {
            if st == Stage::Refocus && *e == "reference" {
                continue;
            }
            let run = r
                .runs
                .iter()
                .find(|x| x.stage == st && x.engine == *e)
                .unwrap_or_else(|| panic!("no {st:?} run for {e}: {text}"));
            assert!(run.skipped.is_none(), "{e} {st:?} skipped");
            assert_eq!(run.exact, [true, true], "{e} {st:?}");
        }
        assert!(
            r.times
                .iter()
                .any(|(w, _)| w.starts_with(&format!("hdmi_in / {e}"))),
            "{text}"
        );
        assert!(text.contains(&format!("hdmi_in/{e} bit-exact")), "{text}");
    }
}

#[test]
fn mono_scene_through_hdmi_in_refocus_hdmi_reference_rusthdl_icarus() {
    full_chain(1, &["reference", "rusthdl", "iverilog"]);
}

#[test]
fn rgb_scene_through_hdmi_in_refocus_hdmi_reference_rusthdl_verilator() {
    full_chain(3, &["reference", "rusthdl", "verilator"]);
}

#[test]
fn hdmi_in_outside_its_order_is_refused_with_exit_2() {
    let d = dir("simulate_hdmi_in", "orders");
    for (i, st) in [
        r#"["hdmi_in"]"#,
        r#"["hdmi_in", "hdmi"]"#,
        r#"["refocus", "hdmi_in"]"#,
        r#"["hdmi_in", "hdmi", "refocus"]"#,
        r#"["refocus", "hdmi_in", "hdmi"]"#,
    ]
    .iter()
    .enumerate()
    {
        let name = format!("order{i}");
        let p = write_scene(&d, &name, &scene_text(1, st, r#"["reference"]"#));
        let o = run(&["simulate", s(&p)]);
        refused(&o, "hdmi_in, refocus[, hdmi]");
        let err = stderr(&o);
        assert!(err.contains(&format!("{name}.toml")), "{err}");
    }
    // The two orders it takes parse.
    for st in [
        r#"["hdmi_in", "refocus"]"#,
        r#"["hdmi_in", "refocus", "hdmi"]"#,
    ] {
        let p = write_scene(&d, "ok", &scene_text(1, st, r#"["reference"]"#));
        scene::load_scene(&p).unwrap();
    }
}
