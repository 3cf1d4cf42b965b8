//! Running the `refocus-hdl` binary in tests: fresh directories, a memory and
//! time limit on every run, and the checks every refusal must pass (exit 2,
//! one line on stderr, no panic, nothing left behind).
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

pub const BIN: &str = env!("CARGO_BIN_EXE_refocus-hdl");

/// Address-space limit of every run: an attempted huge allocation fails the
/// run (abort, not exit 2) instead of swapping the machine.
pub const MEMORY_LIMIT: u64 = 3 << 30;

/// A run taking longer is killed and fails its test.
pub const TIME_LIMIT: Duration = Duration::from_secs(60);

/// A fresh, empty directory `target/tmp/<group>/<name>`.
pub fn dir(group: &str, name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The binary with `args`, under [`MEMORY_LIMIT`], its `TMPDIR` set to `tmp`
/// when given (so scratch left behind can be seen).
pub fn command(args: &[&str], tmp: Option<&Path>) -> Command {
    let mut c = Command::new(BIN);
    c.args(args);
    if let Some(t) = tmp {
        c.env("TMPDIR", t);
    }
    // SAFETY: setrlimit is async-signal-safe; nothing else runs in the child.
    unsafe {
        c.pre_exec(|| {
            let lim = libc::rlimit {
                rlim_cur: MEMORY_LIMIT,
                rlim_max: MEMORY_LIMIT,
            };
            if libc::setrlimit(libc::RLIMIT_AS, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    c
}

/// Runs to completion within [`TIME_LIMIT`] (else kills it and panics).
pub fn output(mut c: Command) -> Output {
    c.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = c.spawn().unwrap();
    // Drain the pipes in threads so a chatty child cannot block.
    let mut so = child.stdout.take().unwrap();
    let mut se = child.stderr.take().unwrap();
    let t1 = std::thread::spawn(move || {
        let mut v = vec![];
        std::io::Read::read_to_end(&mut so, &mut v).ok();
        v
    });
    let t2 = std::thread::spawn(move || {
        let mut v = vec![];
        std::io::Read::read_to_end(&mut se, &mut v).ok();
        v
    });
    let t0 = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if t0.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{c:?} ran longer than {TIME_LIMIT:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Output {
        status,
        stdout: t1.join().unwrap(),
        stderr: t2.join().unwrap(),
    }
}

pub fn run(args: &[&str]) -> Output {
    output(command(args, None))
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Exit code `code`, exactly one line on stderr starting `error: ` and
/// mentioning `what`, no panic.
pub fn refused_with(o: &Output, code: i32, what: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.is_empty()).collect();
    let last = lines.last().copied().unwrap_or("");
    assert!(last.starts_with("error: "), "{err:?}");
    assert!(
        lines.iter().filter(|l| l.starts_with("error: ")).count() == 1
            && err.matches('\n').count() >= 1
            && last.contains(what),
        "{err:?} should be one error line mentioning {what:?}"
    );
}

/// [`refused_with`] code 2 and the whole of stderr is that one line.
pub fn refused(o: &Output, what: &str) {
    refused_with(o, 2, what);
    let err = stderr(o);
    assert_eq!(err.lines().count(), 1, "one line only: {err:?}");
}

/// Every file under `d` (relative path → bytes), hidden ones included.
pub fn snapshot(d: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut m = BTreeMap::new();
    fn walk(root: &Path, d: &Path, m: &mut BTreeMap<PathBuf, Vec<u8>>) {
        let Ok(rd) = std::fs::read_dir(d) else {
            return;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                m.insert(p.strip_prefix(root).unwrap().join(""), vec![]);
                walk(root, &p, m);
            } else {
                m.insert(
                    p.strip_prefix(root).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    walk(d, d, &mut m);
    m
}

/// `d` holds exactly what `before` recorded (names and bytes).
pub fn unchanged(d: &Path, before: &BTreeMap<PathBuf, Vec<u8>>) {
    let now = snapshot(d);
    let names = |m: &BTreeMap<PathBuf, Vec<u8>>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(names(&now), names(before), "{} changed", d.display());
    assert!(now == *before, "{}: contents changed", d.display());
}
