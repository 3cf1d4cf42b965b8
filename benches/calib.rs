//! Speed of SPEC §8 calibration and alignment: `calibrate` on a 2048 × 2048
//! white image (pitch 15.37 px, rotated 0.4°, round vignetted micro images,
//! 16 bit, noise) and `prepare --m 6` of a 5616 × 3744 16-bit raw with the
//! paper's ≈ 29.4 px pitch (190 × 120 centred lenses, 1140 × 720 out, bilinear).
//! Raws are rendered by the scene raw camera first (not timed). Median of
//! `BENCH_RUNS` (default 3) after one warm-up; one thread.
//!
//! `BENCH_RUNS=3 cargo bench --bench calib` (`BENCH_WHITE=FILE.png` also times
//! `calibrate` on that white image)

use refocus_hdl::calib::{self, AlignOptions, Grid, Plane, Resample};
use refocus_hdl::scene::raw_camera::{Aperture, RawCamera};
use std::time::Instant;

/// CPU time of this thread in s (Linux `/proc/thread-self/schedstat`), so a
/// shared machine does not inflate the one-thread figure.
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns / 1e9)
}

/// Median wall and median CPU time (s) of `runs` runs after a warm-up.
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

fn cam(pitch: f64, rot: f64, origin: [f64; 2], size: (usize, usize)) -> RawCamera {
    RawCamera {
        grid: Grid {
            pitch: [pitch, pitch],
            rotation_deg: rot,
            origin,
            lenses: [0, 0],
        },
        size,
        aperture: Aperture::Round,
        fill: 0.95,
        vignetting: 0.3,
        bits: 16,
        level: 0.9,
        noise: Some((200.0, 1)),
    }
}

fn main() {
    let runs: usize = std::env::var("BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let white = cam(15.37, 0.4, [11.2, 9.7], (2048, 2048)).white();
    let plane = Plane::gray(&white);
    let mut found = None;
    let (t, cpu) = median(|| found = Some(calib::calibrate(&plane).unwrap()), runs);
    let f = found.unwrap();
    println!(
        "calibrate 2048 x 2048 (pitch 15.37, 0.4 deg): {:.3} s wall, {cpu:.3} s CPU, median of {runs}; found pitch {:.4} x {:.4}, rotation {:.4} deg, {} x {} lenses, residual {:.4} px",
        t, f.grid.pitch[0], f.grid.pitch[1], f.grid.rotation_deg, f.grid.lenses[0], f.grid.lenses[1], f.residual
    );
    // The same on a white image from a file (e.g. the one PlenoptiCam was timed on).
    if let Ok(path) = std::env::var("BENCH_WHITE") {
        let plane =
            Plane::gray(&refocus_hdl::imageio::load_raw(std::path::Path::new(&path)).unwrap());
        let mut found = None;
        let (t, cpu) = median(|| found = Some(calib::calibrate(&plane).unwrap()), runs);
        let f = found.unwrap();
        println!(
            "calibrate {path} ({} x {}): {t:.3} s wall, {cpu:.3} s CPU, median of {runs}; pitch {:.4} x {:.4}, {} centroids",
            plane.width, plane.height, f.grid.pitch[0], f.grid.pitch[1], f.centroids.len()
        );
    }
    let c = cam(29.4, -0.05, [16.0, 16.0], (5616, 3744));
    let cal = c.calibration().unwrap();
    let raw = c.render(1, &|i, j, du, _, _| {
        0.5 + 0.4 * ((i * 7 + j * 3) % 5) as f64 / 5.0 + 0.01 * du
    });
    let opts = AlignOptions {
        m: 6,
        lenses: Some((190, 120)),
        resample: Resample::Bilinear,
        full_scale: None,
    };
    let mut out = None;
    let (t, cpu) = median(
        || out = Some(calib::align(&raw, &cal, &opts, None, None).unwrap()),
        runs,
    );
    let a = out.unwrap();
    println!(
        "prepare 5616 x 3744 16-bit -> {} x {} (m = 6, {} x {} of {} x {} lenses, bilinear): {:.3} s wall, {cpu:.3} s CPU, median of {runs}",
        a.frame.width, a.frame.height, a.window.2, a.window.3, cal.grid.lenses[0], cal.grid.lenses[1], t
    );
}
