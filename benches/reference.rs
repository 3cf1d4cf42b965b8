//! Speed of the software reference on the paper's frame (1140 × 720 RGB, m = 6,
//! shift 4), nearest (SPEC §2) and linear (SPEC §9), both anchors (SPEC §2) in the
//! same run: `cargo bench --bench reference`.
//! Single thread; prints the median of N timed runs after a warm-up, in ms/frame
//! and frames per second.

use refocus_hdl::reference::{refocus_interp, Anchor, Frame, Interp, Model};
use std::time::Instant;

fn main() {
    let (m, lenses, shift) = (6usize, (190usize, 120usize), 4i64);
    let (w, h) = (m * lenses.0, m * lenses.1);
    // A deterministic, busy test pattern (xorshift noise).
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
        .unwrap_or(31);
    println!(
        "reference refocus, {w} x {h} x 3, m = {m}, shift = {shift}, one thread, median of {runs}"
    );
    let cases = Anchor::ALL.into_iter().flat_map(|a| {
        [Interp::Nearest, Interp::Linear]
            .into_iter()
            .flat_map(move |i| {
                [Model::Exact, Model::Lut { frac_bits: 4 }, Model::Float].map(|m| (a, i, m))
            })
    });
    for (anchor, interp, model) in cases {
        let refocus = |f: &Frame, m, s, model| refocus_interp(f, m, s, model, interp, anchor);
        for _ in 0..3 {
            std::hint::black_box(refocus(&frame, m, shift, model).unwrap());
        }
        let mut t: Vec<f64> = (0..runs)
            .map(|_| {
                let t0 = Instant::now();
                std::hint::black_box(
                    refocus(std::hint::black_box(&frame), m, shift, model).unwrap(),
                );
                t0.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        t.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let med = t[runs / 2];
        println!(
            "{:>6} {:>8} {:>10}: {med:7.2} ms/frame ({:6.1} fps; min {:.2} ms, max {:.2} ms)",
            anchor.to_string(),
            interp.to_string(),
            model.to_string(),
            1e3 / med,
            t[0],
            t[runs - 1]
        );
    }
}
