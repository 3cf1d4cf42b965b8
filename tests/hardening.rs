//! Issue 13: every class of hostile input, each refused with exit 2 and one
//! line (or the documented code), no panic, within a memory limit, leaving
//! outputs all-or-nothing and inputs byte-identical. Each test checks several
//! variants of its class, not only the issue's example.

#[path = "common/cli.rs"]
mod cli_common;

use cli_common::*;
use refocus_hdl::imageio;
use refocus_hdl::reference::Frame;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

const I64_MIN: &str = "-9223372036854775808";

fn sample_png(d: &Path, name: &str) -> PathBuf {
    let f = Frame::from_fn(6 * 8, 6 * 5, 3, |x, y, c| {
        ((x * 37 + y * 11 + c * 80) % 256) as u8
    });
    let p = d.join(name);
    imageio::save_png(&f, &p).unwrap();
    p
}

fn small_scene(d: &Path, name: &str, extra: &str) -> PathBuf {
    let p = d.join(name);
    std::fs::write(
        &p,
        format!(
            "[camera]\nm = 3\nlenses = [4, 3]\nchannels = 3\n\n[[layer]]\nshift = 1\ntexture = {{ kind = \"noise\", seed = 3 }}\n{extra}"
        ),
    )
    .unwrap();
    p
}

/// A small core (fast to generate) into `out`.
fn gen_args<'a>(out: &'a Path, shifts: &'a str) -> Vec<&'a str> {
    vec![
        "generate",
        "--no-synth",
        "--board",
        "none",
        "--m",
        "3",
        "--lenses",
        "6,4",
        "--shifts",
        shifts,
        "--out",
        s(out),
    ]
}

/// Runs `args` expecting refusal mentioning `what`, with `watch` unchanged.
fn refuses_keeping(args: &[&str], what: &str, watch: &Path) {
    let before = snapshot(watch);
    let t0 = Instant::now();
    let o = run(args);
    refused(&o, what);
    assert!(
        t0.elapsed() < Duration::from_secs(10),
        "{args:?} took {:?}",
        t0.elapsed()
    );
    unchanged(watch, &before);
}

#[test]
fn class1_shift_ranges_are_bounded_before_expansion() {
    let d = dir("hardening", "class1");
    let inp = sample_png(&d, "in.png");
    let o = d.join("o");
    let full = format!("--shift={I64_MIN}..=9223372036854775807");
    for sh in [
        full.as_str(),
        "--shift=0..=1000000000",
        "--shift=0..=4096",
        "--shift=-5..-5",
        "--shift=5..=4",
    ] {
        refuses_keeping(
            &["refocus", s(&inp), "-o", s(&o), "--m", "6", sh],
            "--shift",
            &d,
        );
    }
    for sh in [
        "--shifts=0..=1000000000",
        "--shifts=0..=16",
        "--shifts=1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17",
    ] {
        let mut a = gen_args(&o, "4");
        a.retain(|x| *x != "--shifts" && *x != "4");
        a.push(sh);
        refuses_keeping(&a, "--shifts", &d);
    }
    let mut a = gen_args(&o, "4");
    a.extend(["--board-shifts=0..=99999999999"]);
    refuses_keeping(&a, "--board-shifts", &d);
}

#[test]
fn class2_i64_min_is_out_of_range_everywhere() {
    let d = dir("hardening", "class2");
    let inp = sample_png(&d, "in.png");
    let o = d.join("o.png");
    let sh = format!("--shift={I64_MIN}");
    refuses_keeping(
        &["refocus", s(&inp), "-o", s(&o), "--m", "6", &sh],
        "out of range",
        &d,
    );
    refuses_keeping(
        &["refocus", s(&inp), "-o", s(&o), "--m", "6", "--shift=-61"],
        "out of range",
        &d,
    );
    let shs = format!("--shifts={I64_MIN}");
    refuses_keeping(&gen_args(&d.join("g"), &shs[9..]), "out of range", &d);
    refuses_keeping(
        &["tradeoff", &sh, "--quick", "--out", s(&d.join("t"))],
        "out of range",
        &d,
    );
    let sc = small_scene(
        &d,
        "s.toml",
        &format!("\n[simulate]\nshifts = [{I64_MIN}]\n"),
    );
    refuses_keeping(&["simulate", s(&sc)], "s.toml:", &d);
    refuses_keeping(&["render", s(&sc), "-o", s(&o)], "out of range", &d);
}

/// A PNG whose header claims `w × h` RGB (no real pixels): only the header
/// check can refuse it before an allocation.
fn png_header_only(p: &Path, w: u32, h: u32) {
    fn crc(data: &[u8]) -> u32 {
        let mut c = 0xffff_ffffu32;
        for &b in data {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xedb8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    let mut v = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut chunk = |kind: &[u8], data: &[u8]| {
        v.extend((data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend(data);
        v.extend(&body);
        v.extend(crc(&body).to_be_bytes());
    };
    let mut ihdr = vec![];
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 2, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    chunk(b"IDAT", &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]);
    chunk(b"IEND", &[]);
    std::fs::write(p, v).unwrap();
}

#[test]
fn class3_sizes_are_refused_up_front_with_the_numbers() {
    let d = dir("hardening", "class3");
    let g = d.join("g");
    for (lenses, what) in [
        ("18446744073709551615,1", "1..=4096"),
        ("1,100000000", "1..=4096"),
        ("0,5", "1..=4096"),
        ("4096,4096", "4095 per side"),
        ("683,10", "at most 682 lenses"),
    ] {
        let mut a = gen_args(&g, "0");
        a.retain(|x| *x != "6,4");
        let i = a.iter().position(|x| *x == "--lenses").unwrap();
        a.insert(i + 1, lenses);
        let mut a6 = a.clone();
        let i = a6.iter().position(|x| *x == "3").unwrap();
        a6[i] = "6";
        refuses_keeping(&a6, what, &d);
    }
    refuses_keeping(
        &[
            "tradeoff",
            "--lenses",
            "1,100000000",
            "--out",
            s(&d.join("t")),
        ],
        "1..=4096",
        &d,
    );
    // Inside the documented scene ranges, beyond the memory budget.
    // The last: a frame inside the budget whose three layers' ground truth is not.
    let layer = "\n[[layer]]\nshift = 0\ntexture = { kind = \"noise\", seed = 1 }\n";
    for (m, l, layers) in [
        (16, "[4096, 4096]", 1),
        (16, "[4096, 600]", 1),
        (6, "[682, 455]", 3),
    ] {
        let sc = d.join(format!("big{m}.toml"));
        std::fs::write(
            &sc,
            format!("[camera]\nm = {m}\nlenses = {l}\n{}", layer.repeat(layers)),
        )
        .unwrap();
        refuses_keeping(
            &["render", s(&sc), "-o", s(&d.join("o.png"))],
            "memory budget",
            &d,
        );
        refuses_keeping(&["simulate", s(&sc)], "samples", &d);
    }
    let huge = d.join("huge.png");
    png_header_only(&huge, 60000, 60000);
    refuses_keeping(
        &[
            "refocus",
            s(&huge),
            "-o",
            s(&d.join("o.png")),
            "--m",
            "6",
            "--shift",
            "0",
        ],
        "memory budget",
        &d,
    );
}

#[test]
fn class4_generate_and_stacks_validate_every_path_first() {
    let d = dir("hardening", "class4");
    let g = d.join("g");
    assert!(run(&gen_args(&g, "0")).status.success());
    // --tb-data onto a file: refused before anything is written.
    std::fs::write(d.join("file"), "x").unwrap();
    let (file, file_sub) = (d.join("file"), d.join("file/sub"));
    let mut a = gen_args(&g, "1");
    a.extend(["--tb-data", s(&file)]);
    refuses_keeping(&a, "is a file", &d);
    let mut a = gen_args(&g, "1");
    a.extend(["--tb-data", s(&file_sub)]);
    refuses_keeping(&a, "is a file", &d);
    // A directory where generate writes a file.
    std::fs::remove_file(g.join("testbench/refocus_core_tb.v")).unwrap();
    std::fs::create_dir(g.join("testbench/refocus_core_tb.v")).unwrap();
    refuses_keeping(&gen_args(&g, "1"), "is a directory", &d);
    // --out through a file.
    refuses_keeping(&gen_args(&d.join("file/out"), "1"), "is a file", &d);
    // Focal stack: one of its names is a directory.
    let inp = sample_png(&d, "in.png");
    let st = d.join("stack");
    std::fs::create_dir_all(st.join("slice_1_a+1.png")).unwrap();
    refuses_keeping(
        &[
            "refocus",
            s(&inp),
            "-o",
            s(&st),
            "--m",
            "6",
            "--shift",
            "0..=2",
        ],
        "is a directory",
        &d,
    );
    // render --truth, tradeoff --out: checked before any work.
    let sc = small_scene(&d, "s.toml", "");
    refuses_keeping(
        &[
            "render",
            s(&sc),
            "-o",
            s(&d.join("r.png")),
            "--truth",
            s(&d.join("file")),
        ],
        "is a file",
        &d,
    );
    refuses_keeping(&["tradeoff", "--out", s(&d.join("file"))], "is a file", &d);
}

/// Old tree, new tree and the sizes of both (bytes).
fn old_and_new_generate(d: &Path) -> (PathBuf, PathBuf) {
    let old = d.join("old");
    let new = d.join("new");
    assert!(run(&gen_args(&old, "0")).status.success());
    assert!(run(&gen_args(&new, "1,2")).status.success());
    (old, new)
}

fn total(m: &std::collections::BTreeMap<PathBuf, Vec<u8>>) -> usize {
    m.values().map(Vec::len).sum()
}

#[test]
fn class4_enospc_leaves_the_old_tree() {
    let d = dir("hardening", "enospc");
    let (old, new) = old_and_new_generate(&d);
    let new_size = total(&snapshot(&new));
    // Fault-injecting writer: a full disk half way through the new tree.
    let before = snapshot(&old);
    let mut c = command(&gen_args(&old, "1,2"), None);
    c.env("REFOCUS_TEST_WRITE_LIMIT", (new_size / 2).to_string());
    refused(&output(c), "No space left on device");
    unchanged(&old, &before);
    // A focal stack the same way (into an existing and a new directory).
    let inp = sample_png(&d, "in.png");
    let st = d.join("stack");
    assert!(run(&[
        "refocus",
        s(&inp),
        "-o",
        s(&st),
        "--m",
        "6",
        "--shift",
        "0..=3",
        "--model",
        "exact"
    ])
    .status
    .success());
    let before = snapshot(&d);
    for target in [&st, &d.join("newstack")] {
        let mut c = command(
            &[
                "refocus",
                s(&inp),
                "-o",
                s(target),
                "--m",
                "6",
                "--shift",
                "0..=3",
            ],
            None,
        );
        c.env("REFOCUS_TEST_WRITE_LIMIT", "3000");
        refused(&output(c), "No space left on device");
        unchanged(&d, &before);
    }
    // A real full file system, where this machine lets us mount one.
    let mnt = d.join("tmpfs");
    std::fs::create_dir_all(&mnt).unwrap();
    let old_size = total(&snapshot(&old));
    let size = (old_size + new_size / 2).div_ceil(4096) * 4096 + 4 * 4096;
    let mounted = std::process::Command::new("mount")
        .args([
            "-t",
            "tmpfs",
            "-o",
            &format!("size={size}"),
            "tmpfs",
            s(&mnt),
        ])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|st| st.success());
    if !mounted {
        eprintln!("note: cannot mount a tmpfs here; the fault-injecting writer covered ENOSPC");
        return;
    }
    let t = mnt.join("out");
    let cp = std::process::Command::new("cp")
        .args(["-r", s(&old), s(&t)])
        .status()
        .unwrap();
    assert!(cp.success());
    let before = snapshot(&t);
    let o = run(&gen_args(&t, "1,2"));
    let after_unmount = || {
        let _ = std::process::Command::new("umount").arg(s(&mnt)).status();
    };
    let err = stderr(&o);
    let same = snapshot(&t) == before;
    after_unmount();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("No space left on device") && err.lines().count() == 1,
        "{err}"
    );
    assert!(same, "the tmpfs target changed");
}

/// Waits until a staging directory appears under `d`.
fn wait_for_staging(d: &Path, child: &mut std::process::Child) {
    let t0 = Instant::now();
    loop {
        let found = std::fs::read_dir(d)
            .unwrap()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().contains(".refocus-staging"));
        if found {
            return;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before staging was seen"
        );
        assert!(t0.elapsed() < Duration::from_secs(30), "no staging seen");
        std::thread::sleep(Duration::from_millis(2));
    }
}

fn interrupted(
    args: &[&str],
    watch: &Path,
    staging_in: &Path,
    sig: i32,
) -> std::process::ExitStatus {
    let mut c = command(args, None);
    // The child must start with the default dispositions even when this test
    // runs under nohup or in a script's background job (SIGINT ignored there,
    // and the command rightly keeps an inherited ignore).
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        c.pre_exec(|| {
            libc::signal(libc::SIGINT, libc::SIG_DFL);
            libc::signal(libc::SIGTERM, libc::SIG_DFL);
            Ok(())
        })
    };
    c.env("REFOCUS_TEST_WRITE_DELAY_MS", "300")
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    let mut child = c.spawn().unwrap();
    wait_for_staging(staging_in, &mut child);
    unsafe { libc::kill(child.id() as i32, sig) };
    let st = child.wait().unwrap();
    let _ = watch;
    st
}

fn no_staging(d: &Path) {
    let left: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("staging") || n.contains("partial"))
        .collect();
    assert!(left.is_empty(), "left behind in {}: {left:?}", d.display());
}

#[test]
fn class4_interrupts_leave_the_old_tree_or_the_new() {
    let d = dir("hardening", "interrupt");
    let (old, new) = old_and_new_generate(&d);
    let want_new = snapshot(&new);
    for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGKILL] {
        let before = snapshot(&old);
        let st = interrupted(&gen_args(&old, "1,2"), &old, &old, sig);
        assert_eq!(st.signal(), Some(sig), "{st:?}");
        if sig != libc::SIGKILL {
            // Caught: staging removed, then the signal re-raised.
            unchanged(&old, &before);
        } else {
            // Killed outright: only the hidden staging directory differs.
            let mut now = snapshot(&old);
            now.retain(|k, _| !k.to_string_lossy().contains(".refocus-staging"));
            assert!(now == before, "a SIGKILL changed the tree");
        }
    }
    // The next run completes the new tree and cleans what the kill left.
    assert!(run(&gen_args(&old, "1,2")).status.success());
    assert!(snapshot(&old) == want_new, "not the new tree");
    no_staging(&old);

    // A focal stack: into an existing directory, and a new one.
    let inp = sample_png(&d, "in.png");
    let st = d.join("stack");
    assert!(run(&[
        "refocus",
        s(&inp),
        "-o",
        s(&st),
        "--m",
        "6",
        "--shift",
        "0..=3",
        "--model",
        "exact"
    ])
    .status
    .success());
    let before = snapshot(&d);
    let args = [
        "refocus",
        s(&inp),
        "-o",
        s(&st),
        "--m",
        "6",
        "--shift",
        "0..=3",
    ];
    let status = interrupted(&args, &st, &st, libc::SIGINT);
    assert_eq!(status.signal(), Some(libc::SIGINT));
    unchanged(&d, &before);
    let ns = d.join("newstack");
    let args = [
        "refocus",
        s(&inp),
        "-o",
        s(&ns),
        "--m",
        "6",
        "--shift",
        "0..=3",
    ];
    let status = interrupted(&args, &ns, &d, libc::SIGINT);
    assert_eq!(status.signal(), Some(libc::SIGINT));
    unchanged(&d, &before);
    no_staging(&d);
}

#[test]
fn class4_an_inherited_ignore_of_sigint_is_kept() {
    // Under nohup (SIGINT ignored) an interrupt must neither kill nor abort
    // the write: the command finishes and the new tree is in place.
    let d = dir("hardening", "sigign");
    let (old, new) = old_and_new_generate(&d);
    let want_new = snapshot(&new);
    let mut c = command(&gen_args(&old, "1,2"), None);
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        c.pre_exec(|| {
            libc::signal(libc::SIGINT, libc::SIG_IGN);
            Ok(())
        })
    };
    c.env("REFOCUS_TEST_WRITE_DELAY_MS", "300")
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    let mut child = c.spawn().unwrap();
    wait_for_staging(&old, &mut child);
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let st = child.wait().unwrap();
    assert!(st.success(), "{st:?}");
    assert!(snapshot(&old) == want_new, "not the new tree");
    no_staging(&old);
}

#[test]
fn class5_closed_and_full_stdout() {
    let d = dir("hardening", "class5");
    for args in [
        vec!["clocks"],
        vec!["render", "--print-builtin"],
        vec!["--help"],
        vec!["clocks", "--help"],
    ] {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let mut c = command(&args, None);
        c.stdout(f).stderr(Stdio::piped());
        let o = c.output().unwrap();
        refused(&o, "No space left on device");
    }
    // `generate | head -1`: the pipe closes after one line; the tree is still written.
    let g = d.join("g");
    let mut c = command(&gen_args(&g, "0"), None);
    c.stdout(Stdio::piped()).stderr(Stdio::piped());
    let mut child = c.spawn().unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "{err}");
    assert!(g.join("hdl_out/refocus_core.v").is_file());
    // simulate keeps its verdict with stdout closed: 1 on a mismatch, 0 on a pass.
    let sc = small_scene(&d, "s.toml", "\n[simulate]\nshifts = [1, -2]\n");
    for (extra, code) in [(Some("--inject-fault=rusthdl:1:2,1"), 1), (None, 0)] {
        let mut a = vec!["simulate", s(&sc)];
        a.extend(extra);
        let mut c = command(&a, None);
        c.stdout(Stdio::piped()).stderr(Stdio::piped());
        let mut child = c.spawn().unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(code), "{}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

#[test]
fn class6_concurrent_simulate_runs_do_not_collide_or_litter() {
    let d = dir("hardening", "class6");
    let tmp = d.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::create_dir_all(d.join("a")).unwrap();
    std::fs::create_dir_all(d.join("b")).unwrap();
    let extra = "\n[simulate]\nengines = [\"reference\", \"rusthdl\"]\n";
    let sa = small_scene(&d.join("a"), "same.toml", extra);
    let sb = small_scene(&d.join("b"), "same.toml", extra);
    let spawn = |sc: &Path| {
        let mut c = command(&["simulate", s(sc)], Some(&tmp));
        c.stdout(Stdio::piped()).stderr(Stdio::piped());
        c.spawn().unwrap()
    };
    let kids: Vec<_> = (0..2).flat_map(|_| [spawn(&sa), spawn(&sb)]).collect();
    for k in kids {
        let o = k.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stdout(&o).contains("result: PASS"));
    }
    let left: Vec<_> = std::fs::read_dir(&tmp)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert!(left.is_empty(), "scratch left in TMPDIR: {left:?}");
}

#[test]
fn class7_wrong_successes_are_refused() {
    let d = dir("hardening", "class7");
    for px in ["0.000001", "1", "3.0"] {
        refuses_keeping(&["clocks", "--pixel", px], "ppm", &d);
    }
    for px in ["0", "-74.25", "nan", "inf", "x"] {
        refuses_keeping(&["clocks", &format!("--pixel={px}")], "--pixel", &d);
    }
    refuses_keeping(&["clocks", "--input", "0"], "--input", &d);
    // tradeoff: the label must be the scene's camera.
    let t = d.join("t");
    refuses_keeping(
        &["tradeoff", "--quick", "--m", "4", "--out", s(&t)],
        "m = 6",
        &d,
    );
    refuses_keeping(
        &["tradeoff", "--channels", "1", "--out", s(&t)],
        "channel",
        &d,
    );
    // Scene lists of the wrong length name their line.
    for (body, line) in [
        ("[camera]\nm = 6\nlenses = [6, 5, 4]\n[[layer]]\nshift = 0\ntexture = { kind = \"noise\", seed = 1 }\n", "x.toml:3:"),
        ("[camera]\nm = 6\nlenses = [6]\n[[layer]]\nshift = 0\ntexture = { kind = \"noise\", seed = 1 }\n", "x.toml:3:"),
        ("[camera]\nm = 6\nlenses = [6, 5]\n[[layer]]\nshift = 0\ntexture = { kind = \"noise\", seed = 1 }\nregion = [0, 0, 6, 6, 9]\n", "x.toml:7:"),
        ("[camera]\nm = 6\nlenses = [6, 5]\n[[layer]]\nshift = 0\ntexture = { kind = \"noise\", seed = 1 }\n[simulate]\nshifts = [2, 2]\n", "twice"),
    ] {
        let p = d.join("x.toml");
        std::fs::write(&p, body).unwrap();
        refuses_keeping(&["render", s(&p), "-o", s(&d.join("o.png"))], line, &d);
        refuses_keeping(&["simulate", s(&p)], line, &d);
        std::fs::remove_file(&p).unwrap();
    }
    // --frac-bits with a model that has no table.
    let inp = sample_png(&d, "in.png");
    for m in ["exact", "float"] {
        refuses_keeping(
            &[
                "refocus",
                s(&inp),
                "-o",
                s(&d.join("o.png")),
                "--m",
                "6",
                "--shift",
                "0",
                "--model",
                m,
                "--frac-bits",
                "99",
            ],
            "only to --model lut",
            &d,
        );
    }
    let g = d.join("g");
    let mut a = gen_args(&g, "0");
    a.extend(["--model", "exact", "--frac-bits", "4"]);
    refuses_keeping(&a, "only to --model lut", &d);
    // Duplicate shifts.
    refuses_keeping(&gen_args(&d.join("g"), "2,2"), "twice", &d);
    refuses_keeping(
        &[
            "refocus",
            s(&inp),
            "-o",
            s(&d.join("st")),
            "--m",
            "6",
            "--shift",
            "0,1,0",
        ],
        "twice",
        &d,
    );
}

#[test]
fn class8_outputs_never_overwrite_inputs() {
    let d = dir("hardening", "class8");
    let inp = sample_png(&d, "x.png");
    refuses_keeping(
        &[
            "refocus",
            s(&inp),
            "-o",
            s(&inp),
            "--m",
            "6",
            "--shift",
            "0",
        ],
        "destroy the input",
        &d,
    );
    let alias = d.join("sub/../x.png");
    std::fs::create_dir_all(d.join("sub")).unwrap();
    refuses_keeping(
        &[
            "refocus",
            s(&inp),
            "-o",
            s(&alias),
            "--m",
            "6",
            "--shift",
            "1",
        ],
        "destroy the input",
        &d,
    );
    std::fs::hard_link(&inp, d.join("link.png")).unwrap();
    refuses_keeping(
        &[
            "refocus",
            s(&inp),
            "-o",
            s(&d.join("link.png")),
            "--m",
            "6",
            "--shift",
            "0",
        ],
        "destroy the input",
        &d,
    );
    // A focal stack into the directory of its own input named like a member.
    let st = d.join("st");
    std::fs::create_dir_all(&st).unwrap();
    std::fs::copy(&inp, st.join("slice_0_a+0.png")).unwrap();
    refuses_keeping(
        &[
            "refocus",
            s(&st.join("slice_0_a+0.png")),
            "-o",
            s(&st),
            "--m",
            "6",
            "--shift",
            "0..=1",
        ],
        "destroy the input",
        &d,
    );
    // render -o onto the scene's own texture, or the scene file's own path.
    let tex = sample_png(&d, "tex.png");
    let sc = d.join("s.toml");
    std::fs::write(
        &sc,
        "[camera]\nm = 3\nlenses = [4, 3]\n[[layer]]\nshift = 1\ntexture = { kind = \"image\", path = \"tex.png\" }\n",
    )
    .unwrap();
    refuses_keeping(&["render", s(&sc), "-o", s(&tex)], "destroy the input", &d);
    let _ = tex;
}

#[test]
fn class9_every_message_is_one_clear_line() {
    let d = dir("hardening", "class9");
    for args in [
        vec![],
        vec!["nosuch"],
        vec!["refocus"],
        vec!["refocus", "--bogus"],
        vec![
            "refocus", "a.png", "-o", "b.png", "--m", "x", "--shift", "0",
        ],
        vec!["generate", "--m"],
        vec!["generate", "--board", "zed"],
        vec!["render"],
        vec!["clocks", "--pixel"],
        vec!["tradeoff", "--shift", "x"],
        vec!["simulate"],
        vec!["simulate", "s.toml", "--inject-fault", "nope"],
    ] {
        let o = run(&args);
        refused(&o, "see 'refocus-hdl");
    }
    let inp = sample_png(&d, "in.png");
    std::fs::create_dir_all(d.join("adir")).unwrap();
    std::fs::create_dir_all(d.join("adir.png")).unwrap();
    refuses_keeping(
        &[
            "refocus",
            s(&d.join("adir")),
            "-o",
            s(&d.join("o.png")),
            "--m",
            "6",
            "--shift",
            "0",
        ],
        "is a directory, not an image",
        &d,
    );
    refuses_keeping(
        &[
            "refocus",
            s(&inp),
            "-o",
            s(&d.join("adir.png")),
            "--m",
            "6",
            "--shift",
            "0",
        ],
        "is a directory",
        &d,
    );
    refuses_keeping(
        &[
            "refocus",
            s(&inp),
            "-o",
            s(&d.join("in.png/o.png")),
            "--m",
            "6",
            "--shift",
            "0",
        ],
        "is a file",
        &d,
    );
    refuses_keeping(
        &[
            "refocus",
            s(&inp),
            "-o",
            s(&inp),
            "--m",
            "6",
            "--shift",
            "0..=1",
        ],
        "is a file",
        &d,
    );
    refuses_keeping(&gen_args(&d.join("in.png"), "0"), "is a file", &d);
    let sc = small_scene(&d, "s.toml", "");
    let under_file = d.join("in.png/work");
    refuses_keeping(
        &["simulate", s(&sc), "--work", s(&under_file)],
        "is a file",
        &d,
    );
    refuses_keeping(
        &["tradeoff", "--work", s(&inp), "--out", s(&d.join("t"))],
        "is a file",
        &d,
    );
    refuses_keeping(
        &gen_args(&d.join("g"), "0..=20"),
        "--shifts '0..=20': 21 shifts, at most 16",
        &d,
    );
}

#[test]
fn class10_simulate_reports_an_injected_fault() {
    let d = dir("hardening", "class10");
    let sc = small_scene(&d, "s.toml", "\n[simulate]\nshifts = [1, -2, 0]\n");
    let before = snapshot(&d);
    for (frame, x, y) in [(1usize, 2usize, 1usize), (0, 0, 0), (2, 11, 8)] {
        let f = format!("--inject-fault=rusthdl:{frame}:{x},{y}");
        let o = run(&["simulate", s(&sc), &f]);
        refused_with(&o, 1, "mismatch");
        let a = [1, -2, 0][frame];
        let want = format!("engine rusthdl: frame {frame} (a' = {a}) pixel (x={x}, y={y})");
        assert!(stderr(&o).contains(&want), "{}", stderr(&o));
        assert!(stdout(&o).contains(&format!(
            "result: FAIL, first mismatch: refocus stage, {want}"
        )));
        assert!(stdout(&o).contains(&format!("shift a' = {a}: refocus/rusthdl MISMATCH")));
    }
    // Without the fault the same scene passes: the comparison is what fails.
    let o = run(&["simulate", s(&sc)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // A fault that cannot land is refused.
    refuses_keeping(
        &["simulate", s(&sc), "--inject-fault=verilator:0:0,0"],
        "verilator",
        &d,
    );
    refuses_keeping(
        &["simulate", s(&sc), "--inject-fault=rusthdl:3:0,0"],
        "outside",
        &d,
    );
    unchanged(&d, &before);
}
