//! Property test: random argument vectors at every subcommand and random
//! (often broken) scene files at `render` and `simulate`. Whatever comes in,
//! the binary exits 0 or 2 — never a panic, an abort or a signal — within
//! seconds and under a memory limit, and a refusal is one `error:` line.
//!
//! The seed is printed; rerun one with `REFOCUS_FUZZ_SEED=<seed>`, and set
//! `REFOCUS_FUZZ_CASES=<n>` for a longer run (default 40 argument vectors and
//! 16 scenes, a few seconds).

#[path = "common/cli.rs"]
mod cli_common;

use cli_common::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use refocus_hdl::imageio;
use refocus_hdl::reference::Frame;
use std::path::Path;
use std::time::{Duration, Instant};

/// One case may take this long (a generate of a big core is the slowest).
const CASE_LIMIT: Duration = Duration::from_secs(20);

fn seed() -> u64 {
    std::env::var("REFOCUS_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(1, |d| d.as_nanos() as u64)
        })
}

fn cases(default: u32) -> u32 {
    std::env::var("REFOCUS_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn runner(seed: u64, cases: u32) -> TestRunner {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            max_shrink_iters: 32,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &key),
    )
}

/// Numbers users type, edge cases first.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "0",
            "1",
            "2",
            "3",
            "4",
            "6",
            "16",
            "17",
            "-1",
            "-6",
            "4095",
            "4096",
            "65536",
            "65537",
            "-9223372036854775808",
            "9223372036854775807",
            "18446744073709551615",
            "1e9",
            "0.5",
            "nan",
            "inf",
            "-inf",
            "",
            " ",
            "0x10",
            "١",
        ])
        .prop_map(String::from),
        any::<i64>().prop_map(|v| v.to_string()),
        (-20i64..20).prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| v.to_string()),
    ]
}

/// A shift argument: single, list or range, sometimes broken.
fn shift_arg() -> impl Strategy<Value = String> {
    prop_oneof![
        number(),
        (number(), number()).prop_map(|(a, b)| format!("{a}..={b}")),
        (number(), number()).prop_map(|(a, b)| format!("{a}..{b}")),
        prop::collection::vec(-8i64..8, 0..20).prop_map(|v| {
            v.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(",")
        }),
        "[-0-9.,=]{0,12}",
    ]
}

/// Paths in the fuzz directory: files, directories, missing, the input itself.
fn path_arg(d: &Path) -> impl Strategy<Value = String> {
    let names = [
        "in.png",
        "out.png",
        "stack",
        "adir",
        "afile",
        "missing/x.png",
        "in.png/x",
        "s.toml",
        "out",
        "",
    ];
    let d = d.to_path_buf();
    prop::sample::select(names.to_vec()).prop_map(move |n| s(&d.join(n)).to_string())
}

fn token(d: &Path) -> impl Strategy<Value = String> {
    let opts = [
        "-o",
        "--output",
        "--m",
        "--shift",
        "--shifts",
        "--model",
        "--frac-bits",
        "--lenses",
        "--channels",
        "--board",
        "--board-shifts",
        "--out",
        "--tb-data",
        "--pixel",
        "--input",
        "--truth",
        "--builtin",
        "--print-builtin",
        "--quick",
        "--scene",
        "--work",
        "--inject-fault",
        "--help",
        "--version",
        "--",
        "-",
    ];
    let vals = [
        "lut",
        "exact",
        "float",
        "atlys",
        "none",
        "190,120",
        "6,4",
        "1,1",
        "0,0",
        "4096,1",
        "rusthdl:0:0,0",
    ];
    prop_oneof![
        4 => prop::sample::select(opts.to_vec()).prop_map(String::from),
        3 => number(),
        2 => shift_arg(),
        2 => path_arg(d),
        1 => prop::sample::select(vals.to_vec()).prop_map(String::from),
        1 => "\\PC{0,10}",
    ]
}

/// An argument vector for one subcommand. `generate` never synthesises and
/// gets no board (the Atlys top takes seconds); `tradeoff` always has an
/// unusable `--out`, so it stops after checking its arguments.
fn argv(d: &Path) -> impl Strategy<Value = Vec<String>> {
    let subs = [
        "refocus", "render", "generate", "clocks", "tradeoff", "simulate", "nosuch", "",
    ];
    let d2 = d.to_path_buf();
    (
        prop::sample::select(subs.to_vec()),
        prop::collection::vec(token(d), 0..9),
    )
        .prop_map(move |(sub, toks)| {
            let mut v = vec![];
            if !sub.is_empty() {
                v.push(sub.to_string());
            }
            match sub {
                "refocus" => v.push(s(&d2.join("in.png")).into()),
                "generate" => {
                    v.extend(["--no-synth", "--board", "none", "--out"].map(String::from));
                    v.push(s(&d2.join("gen")).into());
                }
                "tradeoff" => {
                    v.push("--out".into());
                    v.push(s(&d2.join("afile")).into());
                }
                _ => {}
            }
            v.extend(toks);
            v
        })
}

/// A scene file: mostly well-formed with edge values, sometimes cut or garbled.
fn scene_text() -> impl Strategy<Value = String> {
    // Mostly valid (so rendering and simulating run), edge values mixed in.
    let m = prop_oneof![
        12 => prop::sample::select(vec!["2", "3", "6"]),
        1 => prop::sample::select(vec!["16", "1", "17", "0", "-9223372036854775808", "2.5"]),
    ];
    let lens = prop::sample::select(vec![
        "1",
        "2",
        "3",
        "4",
        "40",
        "0",
        "-1",
        "4096",
        "4097",
        "18446744073709551615",
    ]);
    let lenses = prop_oneof![
        12 => (1u32..8, 1u32..6).prop_map(|(a, b)| format!("[{a}, {b}]")),
        1 => prop::collection::vec(lens, 0..4).prop_map(|v| format!("[{}]", v.join(", "))),
    ];
    let shift = prop_oneof![
        12 => (-6i64..7).prop_map(|v| v.to_string()),
        1 => (-30.0f64..30.0).prop_map(|v| v.to_string()),
        1 => number(),
    ];
    let texture = prop_oneof![
        12 => prop::sample::select(vec![
            r#"{ kind = "noise", seed = 3 }"#,
            r#"{ kind = "checker", period = 2 }"#,
            r#"{ kind = "stripes", period = 3, direction = "diagonal" }"#,
            r#"{ kind = "image", path = "in.png" }"#,
        ]),
        1 => prop::sample::select(vec![
            r#"{ kind = "stripes", period = 0 }"#,
            r#"{ kind = "checker", period = 3, colors = [[1, 2, 3], [300]] }"#,
            r#"{ kind = "image", path = "adir" }"#,
            r#"{ kind = "wood" }"#,
        ]),
    ];
    let region = prop_oneof![
        12 => (0i64..2, 0i64..2, 2i64..5, 2i64..4).prop_map(|(a, b, c, d)| format!("region = [{a}, {b}, {c}, {d}]\n")),
        1 => prop::collection::vec(-2i64..20, 0..6)
            .prop_map(|v| format!("region = [{}]\n", v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", "))),
    ];
    let shifts = prop_oneof![
        12 => prop::collection::vec(-6i64..6, 1..4).prop_map(|v| {
            let mut u: Vec<i64> = vec![];
            for x in v {
                if !u.contains(&x) {
                    u.push(x);
                }
            }
            u.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ")
        }),
        1 => prop::collection::vec(number(), 0..5).prop_map(|v| v.join(", ")),
    ]
    .prop_map(|v| format!("shifts = [{v}]\n"));
    let engines = prop_oneof![
        12 => Just(r#"engines = ["reference"]"#),
        1 => prop::sample::select(vec![r#"engines = []"#, r#"engines = ["reference", "reference"]"#, r#"engines = ["nope"]"#]),
    ];
    let model = prop::sample::select(vec![
        "",
        "model = \"exact\"\n",
        "model = \"float\"\n",
        "frac_bits = 99\n",
        "model = \"lut\"\nfrac_bits = 0\n",
    ]);
    (
        (m, lenses, prop::sample::select(vec!["", "", "", "channels = 1\n", "channels = 1\n", "channels = 2\n"])),
        prop::collection::vec((shift, texture, prop::option::of(region)), 0..4),
        (prop::option::of(shifts), engines, model, any::<bool>()),
        (any::<u8>(), any::<usize>(), "\\PC{0,6}"),
    )
        .prop_map(|((m, lenses, ch), layers, (shifts, engines, model, effects), (garble, at, junk))| {
            // [simulate] first, so a cut never drops its engines (rust-hdl
            // would then simulate a possibly large camera: slow, not wrong).
            let mut t = format!("[simulate]\n{}{engines}\n{model}", shifts.unwrap_or_default());
            let keep = t.len();
            t.push_str(&format!("\n[camera]\nm = {m}\nlenses = {lenses}\n{ch}"));
            for (sh, tex, reg) in layers {
                t.push_str(&format!("\n[[layer]]\nshift = {sh}\ntexture = {tex}\n{}", reg.unwrap_or_default()));
            }
            if effects {
                t.push_str("\n[effects]\nnoise = { sigma = 2, seed = 1 }\nvignetting = { strength = 0.5 }\n");
            }
            // Sometimes cut it short or splice in junk.
            let at = keep + at % (t.len() - keep + 1);
            let at = (0..=at).rev().find(|&i| t.is_char_boundary(i)).unwrap_or(0);
            match garble % 16 {
                0 => t.truncate(at),
                1 => t.insert_str(at, &junk),
                _ => {}
            }
            t
        })
}

static OK: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
static REFUSED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Exit 0 or 2, no panic or signal, in time, one error line on refusal.
fn check(args: &[String], d: &Path) -> Result<(), TestCaseError> {
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let t0 = Instant::now();
    let o = output(command(&a, Some(&d.join("tmp"))));
    let el = t0.elapsed();
    let err = stderr(&o);
    prop_assert!(!err.contains("panicked"), "{args:?}: {err}");
    prop_assert!(
        matches!(o.status.code(), Some(0) | Some(2)),
        "{args:?}: {:?} {err}",
        o.status
    );
    prop_assert!(el < CASE_LIMIT, "{args:?} took {el:?}");
    let c = if o.status.code() == Some(0) {
        &OK
    } else {
        &REFUSED
    };
    c.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    if std::env::var("REFOCUS_FUZZ_VERBOSE").is_ok() {
        eprintln!(
            "{:?} {args:?} {}",
            o.status.code(),
            err.lines().last().unwrap_or("")
        );
    }
    if o.status.code() == Some(2) {
        let errors = err.lines().filter(|l| l.starts_with("error: ")).count();
        prop_assert!(
            errors == 1
                && err
                    .trim_end()
                    .lines()
                    .last()
                    .is_some_and(|l| l.starts_with("error: ")),
            "{args:?}: {err:?}"
        );
    }
    Ok(())
}

fn setup(name: &str) -> std::path::PathBuf {
    let d = dir("cli_fuzz", name);
    let f = Frame::from_fn(12, 9, 3, |x, y, c| (x * 29 + y * 7 + c * 50) as u8);
    imageio::save_png(&f, &d.join("in.png")).unwrap();
    std::fs::create_dir_all(d.join("adir")).unwrap();
    std::fs::create_dir_all(d.join("tmp")).unwrap();
    std::fs::write(d.join("afile"), "x").unwrap();
    d
}

#[test]
fn random_argument_vectors_exit_0_or_2() {
    let d = setup("argv");
    let seed = seed();
    let n = cases(40);
    eprintln!("cli_fuzz argv: seed {seed} ({n} cases); rerun with REFOCUS_FUZZ_SEED={seed}");
    runner(seed, n)
        .run(&argv(&d), |args| check(&args, &d))
        .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
}

#[test]
fn random_scene_files_exit_0_or_2() {
    let d = setup("scenes");
    let seed = seed().wrapping_add(1);
    let n = cases(16);
    eprintln!(
        "cli_fuzz scenes: seed {seed} ({n} cases); rerun with REFOCUS_FUZZ_SEED={}",
        seed - 1
    );
    runner(seed, n)
        .run(&scene_text(), |text| {
            let sc = d.join("s.toml");
            std::fs::write(&sc, &text).unwrap();
            let out = s(&d.join("out.png")).to_string();
            let truth = s(&d.join("truth")).to_string();
            check(
                &[
                    "render".into(),
                    s(&sc).into(),
                    "-o".into(),
                    out,
                    "--truth".into(),
                    truth,
                ],
                &d,
            )?;
            check(&["simulate".into(), s(&sc).into()], &d)
        })
        .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    let left: Vec<_> = std::fs::read_dir(d.join("tmp"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert!(left.is_empty(), "scratch left behind: {left:?}");
}
