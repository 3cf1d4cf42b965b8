//! `--interp` on the command line and `[simulate] interp` in scenes: the option
//! reaches the reference (output equals `refocus_linear`), bad values exit 2, and
//! hardware engines refuse linear by name until the core supports it.

use refocus_hdl::analysis::simulate::{simulate_scene, Options};
use refocus_hdl::imageio;
use refocus_hdl::reference::{refocus, refocus_linear, Frame, Interp, Model};
use refocus_hdl::scene::parse_scene;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_refocus-hdl");

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("linear_cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn refocus_interp_linear_single_and_stack() {
    let d = dir("refocus");
    let f = Frame::from_fn(6 * 8, 6 * 5, 3, |x, y, c| {
        ((x * 37 + y * 11 + c * 80) % 256) as u8
    });
    imageio::save_png(&f, &d.join("in.png")).unwrap();
    let (i, o) = (d.join("in.png"), d.join("o.png"));
    let args = ["refocus", s(&i), "-o", s(&o), "--m", "6", "--shift", "-3"];
    for (extra, model) in [
        (vec!["--interp", "linear"], Model::Lut { frac_bits: 4 }),
        (vec!["--interp", "linear", "--model", "exact"], Model::Exact),
    ] {
        let mut a = args.to_vec();
        a.extend(extra);
        ok(&run(&a));
        let got = imageio::load_quiet(&o).unwrap().0;
        assert_eq!(got, refocus_linear(&f, 6, -3, model).unwrap());
        assert_ne!(
            got,
            refocus(&f, 6, -3, model).unwrap(),
            "linear must differ here"
        );
    }
    // Default stays nearest.
    ok(&run(&args));
    let got = imageio::load_quiet(&o).unwrap().0;
    assert_eq!(
        got,
        refocus(&f, 6, -3, Model::Lut { frac_bits: 4 }).unwrap()
    );
    // Focal stack.
    let st = d.join("stack");
    ok(&run(&[
        "refocus",
        s(&i),
        "-o",
        s(&st),
        "--m",
        "6",
        "--shift=-1..=2",
        "--interp",
        "linear",
    ]));
    for a in -1..=2i64 {
        let got = imageio::load_quiet(&st.join(format!("slice_{}_a{a:+}.png", a + 1)))
            .unwrap()
            .0;
        assert_eq!(
            got,
            refocus_linear(&f, 6, a, Model::Lut { frac_bits: 4 }).unwrap()
        );
    }
    // A bad value: exit 2, one line naming the choices, no output.
    let bad = d.join("bad.png");
    let out = run(&[
        "refocus",
        s(&i),
        "-o",
        s(&bad),
        "--m",
        "6",
        "--shift",
        "1",
        "--interp",
        "cubic",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("nearest") && err.contains("linear"), "{err}");
    assert!(!bad.exists());
}

#[test]
fn tradeoff_interp_bad_value_exits_2() {
    let d = dir("tradeoff");
    let out = run(&[
        "tradeoff",
        "--quick",
        "--interp",
        "cubic",
        "--out",
        s(&d.join("o")),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cubic") && err.contains("linear"), "{err}");
    assert!(!d.join("o").exists());
}

fn scene(simulate: &str) -> String {
    format!(
        r#"
[camera]
m = 6
lenses = [12, 8]
channels = 1

[[layer]]
shift = 2
texture = {{ kind = "checker", period = 9 }}

[simulate]
{simulate}
"#
    )
}

#[test]
fn scene_interp_parses_with_default_and_errors() {
    let p = Path::new(".");
    let sc = parse_scene(&scene("shifts = [2]"), "t.toml", p).unwrap();
    assert_eq!(sc.simulate.interp, Interp::Nearest);
    let sc = parse_scene(&scene("interp = \"linear\""), "t.toml", p).unwrap();
    assert_eq!(sc.simulate.interp, Interp::Linear);
    let e = parse_scene(&scene("interp = \"cubic\""), "t.toml", p).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("cubic"), "{e}");
}

#[test]
fn simulate_linear_reference_and_hardware_agree() {
    let p = Path::new(".");
    let opt = Options {
        work: Path::new(env!("CARGO_TARGET_TMPDIR")).join("linear_cli_sim"),
        progress: false,
        inject_fault: None,
    };
    let run_scene = |extra: &str| {
        let sc = parse_scene(&scene(extra), "t.toml", p).unwrap();
        simulate_scene(&sc, &opt)
    };
    // Reference only: runs. At the layer's shift, nearest float equals the scene's
    // ground truth (SPEC §7), linear float does not (another filter): so the
    // linear rule really ran, and its lut output stays within its bound of it.
    let near = run_scene("engines = [\"reference\"]").unwrap();
    let lin = run_scene("engines = [\"reference\"]\ninterp = \"linear\"").unwrap();
    assert!(near.passed() && lin.passed());
    let (tn, tl) = (&near.truth[0], &lin.truth[0]);
    assert!(tn.float.max_abs < 1e-9, "{:?}", tn.float);
    assert!(tl.float.max_abs > 1.0, "{:?}", tl.float);
    let b = refocus_hdl::reference::linear_lut_error_bound(6, 4);
    assert!((tl.model.max_abs - tl.float.max_abs).abs() <= b);
    // The rust-hdl engine runs the linear core and must match the reference.
    let hw = run_scene("engines = [\"reference\", \"rusthdl\"]\ninterp = \"linear\"").unwrap();
    assert!(hw.passed(), "{}", hw.text());
    assert!(
        hw.runs
            .iter()
            .any(|r| r.engine == "rusthdl" && r.skipped.is_none()),
        "the rust-hdl engine ran"
    );
}
