//! Every scene in `testbench/scenes/` through `simulate` (the library function
//! behind `refocus-hdl simulate`) with every engine it lists: each engine's
//! output must equal the software reference bit for bit, in every stage built.
//! The report's module list and effects list prove that nothing the scene does
//! not name was built or applied.

use refocus_hdl::analysis::simulate::{simulate_file, Options, Report};
use refocus_hdl::reference::{exact_error_bound, lut_error_bound, Model};
use refocus_hdl::scene::{self, Stage};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scene_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("testbench/scenes")
}

fn work() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("scenes")
}

/// Runs one scene and checks everything that holds for every scene.
fn run_scene(name: &str) -> Report {
    let path = scene_dir().join(format!("{name}.toml"));
    let sc = scene::load_scene(&path).unwrap();
    let opt = Options {
        work: work(),
        progress: false,
        ..Options::default()
    };
    let r = simulate_file(&path, &opt).unwrap_or_else(|e| panic!("{name}: {e}"));
    let text = r.text();
    eprintln!("{text}");
    assert!(r.passed(), "{name}: {:?}", r.first_mismatch());
    assert!(text.contains("result: PASS"), "{text}");

    // Every listed engine ran every listed stage (a missing tool fails under
    // REFOCUS_REQUIRE_TOOLS=1 inside simulate; otherwise it is reported skipped).
    let stages: Vec<Stage> = sc.simulate.stages.clone();
    for st in &stages {
        for e in &sc.simulate.engines {
            let en = format!("{e:?}").to_lowercase();
            if *st == Stage::Refocus && en == "reference" {
                continue; // the reference is the yardstick of the refocus stage
            }
            let run = r
                .runs
                .iter()
                .find(|x| x.stage == *st && x.engine == en)
                .unwrap_or_else(|| panic!("{name}: no {st:?} run for {en}"));
            if run.skipped.is_none() {
                assert_eq!(run.exact.len(), sc.simulate.shifts.len());
                assert!(run.exact.iter().all(|&x| x), "{name}: {st:?} {en}");
            }
        }
    }

    // Only the listed stages were built.
    let built_hdmi = r.built_hdmi();
    assert_eq!(
        built_hdmi,
        stages.contains(&Stage::Hdmi),
        "{name}: modules {:?}",
        r.modules_built
    );
    if !stages.contains(&Stage::Hdmi) {
        assert!(
            r.modules_built
                .iter()
                .all(|m| !m.contains("tmds") && !m.contains("timing") && !m.contains("hdmi")),
            "{name}: an HDMI module was built: {:?}",
            r.modules_built
        );
        assert!(text.contains("stages built: refocus\n"), "{text}");
    }
    if stages.contains(&Stage::Refocus) {
        assert!(r.modules_built.iter().any(|m| m == "refocus_core"));
    }

    // Only the listed effects were applied.
    let fx = &r.effects_applied;
    assert_eq!(
        fx.iter().any(|e| e.starts_with("vignetting")),
        sc.effects.vignetting.is_some()
    );
    assert_eq!(
        fx.iter().any(|e| e.starts_with("noise")),
        sc.effects.noise.is_some()
    );
    if !sc.effects.any() {
        assert!(fx.is_empty(), "{name}: {fx:?}");
        assert!(text.contains("effects applied: none"), "{text}");
    }

    // Against the ground truth (no effects: the truth is exact there): the model's
    // error bound against float, plus 1/2 for the 8-bit rounding of the raw frame.
    if !sc.effects.any() {
        let bound = match r.model {
            Model::Exact => exact_error_bound(),
            Model::Lut { frac_bits } => lut_error_bound(sc.camera.m, frac_bits),
            Model::Float => 0.0,
        } + 0.5;
        for t in &r.truth {
            assert!(
                t.float.max_abs <= 0.5 + 1e-9,
                "{name}: float vs truth {}",
                t.float.max_abs
            );
            assert!(
                t.model.max_abs <= bound + 1e-9,
                "{name}: layer {} at {}: {} > {bound}",
                t.layer,
                t.shift,
                t.model.max_abs
            );
        }
    }
    r
}

macro_rules! scene_tests {
    ($($name:ident),* $(,)?) => {
        $(#[test] fn $name() { run_scene(stringify!($name)); })*
        const SCENES: &[&str] = &[$(stringify!($name)),*, "hdmi_rgb"];
    };
}

/// The HDMI scene builds the video timing and three encoders, and its lanes,
/// compared with the software encoder symbol by symbol and decoded with the
/// software decoder, give back the refocused frames of every engine.
#[test]
fn hdmi_rgb() {
    let r = run_scene("hdmi_rgb");
    let m = &r.modules_built;
    assert!(m.iter().any(|m| m == "hdmi_stage"), "{m:?}");
    assert!(m.iter().any(|m| m.contains("timing")), "{m:?}");
    assert!(m.iter().filter(|m| m.contains("enc")).count() >= 1, "{m:?}");
    let hdmi: Vec<_> = r.runs.iter().filter(|x| x.stage == Stage::Hdmi).collect();
    assert!(hdmi
        .iter()
        .any(|x| x.engine == "rusthdl" && x.skipped.is_none()));
    for x in hdmi.iter().filter(|x| x.skipped.is_none()) {
        assert!(x.mismatch.is_none(), "{:?}", x.mismatch);
        assert_eq!(x.exact, vec![true; r.shifts.len()]);
    }
}

scene_tests!(
    white,
    black,
    impulse,
    nyquist,
    occlusion,
    fractional,
    vignetting,
    noise,
    m7,
    m16,
    largest_shift,
    negative_shift,
    hdmi_mono,
);

/// No scene file is left out of the tests above.
#[test]
fn every_scene_file_is_tested() {
    let mut files: Vec<String> = std::fs::read_dir(scene_dir())
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "toml").then(|| p.file_stem().unwrap().to_string_lossy().into())
        })
        .collect();
    files.sort();
    let mut listed: Vec<String> = SCENES.iter().map(|s| s.to_string()).collect();
    listed.sort();
    assert_eq!(files, listed);
}

/// A scene without `hdmi` and without effects, reference and rust-hdl only,
/// through the binary: exit 0, its printed module list has no HDMI module and
/// its effects line says none.
#[test]
fn binary_prints_modules_and_effects() {
    let dir = work().join("binary");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("plain.toml");
    std::fs::write(
        &p,
        "[camera]\nm = 3\nlenses = [3, 2]\nchannels = 1\n\n[[layer]]\nshift = 1\n\
         texture = { kind = \"noise\", seed = 1 }\n\n[simulate]\nshifts = [1, -2]\n\
         engines = [\"reference\", \"rusthdl\"]\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_refocus-hdl"))
        .args([
            "simulate",
            p.to_str().unwrap(),
            "--work",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let modules = text
        .lines()
        .find(|l| l.starts_with("hardware modules built"))
        .unwrap();
    assert!(modules.contains("refocus_core"), "{modules}");
    assert!(
        !modules.contains("tmds") && !modules.contains("timing"),
        "{modules}"
    );
    assert!(text.contains("effects applied: none"), "{text}");
    assert!(
        text.contains("shift a' = -2: refocus/rusthdl bit-exact;"),
        "{text}"
    );
}

/// Bad input exits 2 (nothing simulated); a float model with hardware engines too.
#[test]
fn binary_bad_input_exits_2() {
    let dir = work().join("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("nosuch.toml", None),
        ("badm.toml", Some("[camera]\nm = 1\nlenses = [3, 2]\n[[layer]]\nshift = 0\ntexture = { kind = \"noise\", seed = 1 }\n")),
        ("float.toml", Some("[camera]\nm = 3\nlenses = [3, 2]\n[[layer]]\nshift = 0\ntexture = { kind = \"noise\", seed = 1 }\n[simulate]\nmodel = \"float\"\nengines = [\"reference\", \"rusthdl\"]\n")),
    ];
    for (name, text) in cases {
        let p = dir.join(name);
        if let Some(t) = text {
            std::fs::write(&p, t).unwrap();
        }
        let out = Command::new(env!("CARGO_BIN_EXE_refocus-hdl"))
            .args([
                "simulate",
                p.to_str().unwrap(),
                "--work",
                dir.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(2),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
