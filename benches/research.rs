//! Speed of the researcher's commands on the paper's frame (1140 × 720 RGB,
//! m = 6, 190 × 120 lenses): `views` (all 36 sub-aperture views, computed, and
//! computed + PNG-encoded with provenance as the command writes them; the
//! mosaic and two EPIs) and `distance` (the SPEC §13 model for the 61 shifts
//! a' = −30..=30, plenoptisign's default optics). Median of `BENCH_RUNS`
//! (default 5) after one warm-up; one thread; wall and thread CPU time.
//!
//! `BENCH_RUNS=5 cargo bench --bench research`

use refocus_hdl::cli::image_out::{frame_png, Provenance};
use refocus_hdl::reference::distance::{shift_slice, Aperture, Units};
use refocus_hdl::reference::optics::Optics;
use refocus_hdl::reference::views::{epi, mosaic, view, EpiLine};
use refocus_hdl::reference::Frame;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns / 1e9)
}

fn median(mut f: impl FnMut(), runs: usize) -> (f64, f64) {
    f();
    let (mut t, mut c): (Vec<f64>, Vec<f64>) = (0..runs)
        .map(|_| {
            let (t0, c0) = (Instant::now(), thread_cpu());
            f();
            (t0.elapsed().as_secs_f64(), thread_cpu() - c0)
        })
        .unzip();
    t.sort_by(|a, b| a.total_cmp(b));
    c.sort_by(|a, b| a.total_cmp(b));
    (t[t.len() / 2], c[c.len() / 2])
}

fn main() {
    let runs: usize = std::env::var("BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let m = 6;
    let frame = Frame::from_fn(1140, 720, 3, |x, y, c| {
        ((x * 7 + y * 13 + c * 5 + (x * y) % 17) % 256) as u8
    });
    let prov = Provenance::new(Path::new("paper_frame.png")).with("m", m);
    println!("research bench: 1140 x 720 RGB, m = {m}, {runs} runs (median)");
    let report = |what: &str, (t, c): (f64, f64)| {
        println!(
            "{what:<44} {:>9.3} ms wall {:>9.3} ms cpu",
            t * 1e3,
            c * 1e3
        )
    };
    report(
        "views: 36 views computed",
        median(
            || {
                for i in 0..m * m {
                    black_box(view(&frame, m, i % m, i / m));
                }
            },
            runs,
        ),
    );
    report(
        "views: 36 views computed + PNG encoded",
        median(
            || {
                for i in 0..m * m {
                    black_box(frame_png(&view(&frame, m, i % m, i / m), &prov).unwrap());
                }
            },
            runs,
        ),
    );
    report(
        "views: mosaic + EPI row + EPI col, PNG",
        median(
            || {
                black_box(frame_png(&mosaic(&frame, m), &prov).unwrap());
                black_box(frame_png(&epi(&frame, m, EpiLine::Row(361)), &prov).unwrap());
                black_box(frame_png(&epi(&frame, m, EpiLine::Col(571)), &prov).unwrap());
            },
            runs,
        ),
    );
    let o = Optics::plenoptisign_default();
    let (t, c) = median(
        || {
            for a in -30..=30 {
                black_box(shift_slice(
                    &o,
                    Units::Cropped { m },
                    Aperture::Views,
                    a as f64,
                ));
            }
        },
        runs.max(100),
    );
    println!(
        "{:<44} {:>9.3} us wall {:>9.3} us cpu",
        "distance: 61 shifts (a' = -30..=30)",
        t * 1e6,
        c * 1e6
    );
}
