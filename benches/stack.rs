//! Speed of the software focal stack on the paper's frame (1140 × 720 RGB, m = 6):
//! 13 slices a' = −6..=6 plus the focus measure, depth and all-in-focus
//! composite. `BENCH_RUNS=5 cargo bench --bench stack`. Prints the median of N
//! timed runs after a warm-up, per thread count, and the stages alone
//! (13 refocus calls; 13 focus measures) for comparison.

use refocus_hdl::reference::focus::{Focus, DEFAULT_RADIUS};
use refocus_hdl::reference::stack::{all_in_focus, StackConfig};
use refocus_hdl::reference::{refocus, Anchor, Frame, Interp, Model};
use std::time::Instant;

/// CPU time of this thread in ms (Linux `/proc/thread-self/schedstat`, ns
/// resolution), so a loaded machine does not inflate the one-core figure.
fn thread_cpu_ms() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(s.split_whitespace().next()?.parse::<f64>().ok()? / 1e6)
}

/// CPU time of the whole process in ms (`getrusage`, user + system, µs
/// resolution; includes threads that have ended), for the multi-thread runs.
fn process_cpu_ms() -> f64 {
    // SAFETY: getrusage only writes the struct it is given.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) } != 0 {
        return f64::NAN;
    }
    let ms = |t: libc::timeval| t.tv_sec as f64 * 1e3 + t.tv_usec as f64 / 1e3;
    ms(u.ru_utime) + ms(u.ru_stime)
}

/// Median wall time, min, max, the median CPU time of this thread and of the
/// process (ms).
fn median(runs: usize, mut f: impl FnMut()) -> (f64, f64, f64, f64, f64) {
    f();
    let mut t = vec![];
    let mut cpu = vec![];
    let mut pcpu = vec![];
    for _ in 0..runs {
        let c0 = thread_cpu_ms();
        let p0 = process_cpu_ms();
        let t0 = Instant::now();
        f();
        t.push(t0.elapsed().as_secs_f64() * 1e3);
        cpu.push(thread_cpu_ms().zip(c0).map_or(f64::NAN, |(a, b)| a - b));
        pcpu.push(process_cpu_ms() - p0);
    }
    let sort = |v: &mut Vec<f64>| v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    sort(&mut t);
    sort(&mut cpu);
    sort(&mut pcpu);
    (
        t[runs / 2],
        t[0],
        t[runs - 1],
        cpu[runs / 2],
        pcpu[runs / 2],
    )
}

fn main() {
    let (m, lenses) = (6usize, (190usize, 120usize));
    let (w, h) = (m * lenses.0, m * lenses.1);
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let frame = Frame::from_fn(w, h, 3, |_, _, _| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 32) as u8
    });
    let runs: usize = std::env::var("BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5)
        .max(1);
    let shifts: Vec<i64> = (-6..=6).collect();
    let interps = [Interp::Nearest, Interp::Linear];
    // `BENCH_ONLY=exact,nearest,1` runs only the configurations whose label
    // contains every comma-separated word (profiling one of them).
    let only: Vec<String> = std::env::var("BENCH_ONLY")
        .map(|s| s.split(',').map(str::to_owned).collect())
        .unwrap_or_default();
    let wanted = |label: &str| only.iter().all(|w| label.contains(w.as_str()));
    println!(
        "focal stack, {w} x {h} x 3, m = {m}, {} slices a' = -6..=6, window {win}x{win}, median of {runs}",
        shifts.len(),
        win = 2 * DEFAULT_RADIUS + 1,
    );
    for model in [Model::Lut { frac_bits: 4 }, Model::Exact] {
        for &interp in &interps {
            let cfg = StackConfig {
                shifts: shifts.clone(),
                model,
                interp,
                radius: DEFAULT_RADIUS,
                anchor: Anchor::Centre,
            };
            for threads in [1, 2] {
                if !wanted(&format!("{model} {interp} {threads} stack")) {
                    continue;
                }
                let (med, lo, hi, cpu, pcpu) = median(runs, || {
                    std::hint::black_box(all_in_focus(&frame, m, &cfg, threads).unwrap());
                });
                let cpu = if threads == 1 {
                    format!(", CPU {cpu:.1} ms")
                } else {
                    format!(", CPU of all threads {pcpu:.1} ms")
                };
                println!(
                    "{:>10} {interp:>7}, {threads} thread(s): {med:7.1} ms wall (min {lo:.1}, max {hi:.1}){cpu}",
                    model.to_string()
                );
            }
        }
        if !wanted(&format!("{model} refocus")) {
            continue;
        }
        let (med, _, _, cpu, _) = median(runs, || {
            for &a in &shifts {
                std::hint::black_box(refocus(&frame, m, a, model).unwrap());
            }
        });
        println!(
            "{:>10}   13 refocus calls alone: {med:7.1} ms wall, CPU {cpu:.1} ms",
            model.to_string()
        );
    }
    if !wanted("focus") {
        return;
    }
    let slice = refocus(&frame, m, 3, Model::Exact).unwrap();
    let mut focus = Focus::new(DEFAULT_RADIUS);
    let mut out = vec![];
    let (med, _, _, cpu, _) = median(runs, || {
        for _ in 0..13 {
            focus.measure(std::hint::black_box(&slice), &mut out);
        }
    });
    println!("        13 focus measures alone: {med:7.1} ms wall, CPU {cpu:.1} ms");
}
