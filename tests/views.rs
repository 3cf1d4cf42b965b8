//! `views`: sub-aperture views, mosaic and EPIs against SPEC §1's micro-image
//! layout (computed here from the formula), and on rendered scenes (SPEC §7
//! forward model) a layer at shift a' draws EPI lines of slope −a'/m lenses per
//! view, measured by matching EPI rows.

#[path = "common/cli.rs"]
mod cli;
use std::path::Path;

fn write_gray(p: &Path, w: u32, h: u32, f: impl Fn(u32, u32) -> u8) {
    image::GrayImage::from_fn(w, h, |x, y| image::Luma([f(x, y)]))
        .save(p)
        .unwrap();
}

fn gray(p: &Path) -> image::GrayImage {
    image::open(p).unwrap().into_luma8()
}

/// A value that differs between nearby pixels of the frame.
fn code(x: u32, y: u32) -> u8 {
    ((x * 7 + y * 31 + (x * y) % 13) % 251) as u8
}

#[test]
fn views_mosaic_and_epis_follow_spec_layout() {
    for (m, ns, nt) in [(5u32, 7u32, 4u32), (6, 4, 3)] {
        let d = cli::dir("views", &format!("layout_m{m}"));
        let input = d.join("frame.png");
        write_gray(&input, ns * m, nt * m, code);
        let out = d.join("v");
        let (y, x) = (m + 2, 2 * m + 1);
        let r = cli::run(&[
            "views",
            cli::s(&input),
            "--m",
            &m.to_string(),
            "-o",
            cli::s(&out),
            "--mosaic",
            "--epi",
            &format!("row={y}"),
            "--epi",
            &format!("col={x}"),
        ]);
        assert!(r.status.success(), "{}", cli::stderr(&r));
        let n = std::fs::read_dir(&out).unwrap().count() as u32;
        assert_eq!(n, m * m + 3);
        for v in 0..m {
            for u in 0..m {
                let img = gray(&out.join(format!("view_v{v:02}_u{u:02}.png")));
                assert_eq!(img.dimensions(), (ns, nt));
                for (s, t, p) in img.enumerate_pixels() {
                    assert_eq!(
                        p.0[0],
                        code(s * m + u, t * m + v),
                        "m {m} view ({u}, {v}) at ({s}, {t})"
                    );
                }
            }
        }
        let mo = gray(&out.join("mosaic.png"));
        for (px, py, p) in mo.enumerate_pixels() {
            let (u, s, v, t) = (px / ns, px % ns, py / nt, py % nt);
            assert_eq!(p.0[0], code(s * m + u, t * m + v));
        }
        let row = gray(&out.join(format!("epi_row_{y:04}.png")));
        assert_eq!(row.dimensions(), (ns, m));
        for (s, u, p) in row.enumerate_pixels() {
            assert_eq!(p.0[0], code(s * m + u, y));
        }
        let col = gray(&out.join(format!("epi_col_{x:04}.png")));
        assert_eq!(col.dimensions(), (m, nt));
        for (v, t, p) in col.enumerate_pixels() {
            assert_eq!(p.0[0], code(x, t * m + v));
        }
    }
}

/// The integer lens offset `k` that best matches line `b` to line `a`
/// (`b[s] ≈ a[s + k]`), by mean absolute difference over the overlap.
fn best_offset(a: &[i32], b: &[i32], kmax: i32) -> (i32, f64, f64) {
    let mut costs: Vec<(f64, i32)> = (-kmax..=kmax)
        .map(|k| {
            let (mut sum, mut n) = (0i64, 0i64);
            for s in 0..b.len() as i32 {
                let j = s + k;
                if j >= 0 && (j as usize) < a.len() {
                    sum += (b[s as usize] - a[j as usize]).abs() as i64;
                    n += 1;
                }
            }
            (sum as f64 / n as f64, k)
        })
        .collect();
    costs.sort_by(|x, y| x.partial_cmp(y).unwrap());
    (costs[0].1, costs[0].0, costs[1].0)
}

#[test]
fn epi_slope_is_the_layer_shift() {
    // m = 5 (not a power of 2) and 6; shifts of both signs, a' a multiple of m
    // and not (a' = 3, m = 6: half a lens per view).
    for (m, a) in [(5i32, 5i32), (5, -10), (6, 6), (6, 3), (6, -12)] {
        let d = cli::dir("views", &format!("slope_m{m}_a{a}"));
        let scene = d.join("scene.toml");
        std::fs::write(
            &scene,
            format!("[camera]\nm = {m}\nlenses = [40, 40]\nchannels = 1\n[[layer]]\nshift = {a}\ntexture = {{ kind = \"noise\", seed = 5 }}\n"),
        )
        .unwrap();
        let raw = d.join("raw.png");
        assert!(cli::run(&["render", cli::s(&scene), "-o", cli::s(&raw)])
            .status
            .success());
        let out = d.join("v");
        let (y, x) = (20 * m + 1, 17 * m + 2);
        let r = cli::run(&[
            "views",
            cli::s(&raw),
            "--m",
            &m.to_string(),
            "-o",
            cli::s(&out),
            "--epi",
            &format!("row={y}"),
            "--epi",
            &format!("col={x}"),
        ]);
        assert!(r.status.success(), "{}", cli::stderr(&r));
        let row = gray(&out.join(format!("epi_row_{y:04}.png")));
        let col = gray(&out.join(format!("epi_col_{x:04}.png")));
        let hline = |u: u32| {
            (0..40)
                .map(|s| row.get_pixel(s, u).0[0] as i32)
                .collect::<Vec<_>>()
        };
        let vline = |v: u32| {
            (0..40)
                .map(|t| col.get_pixel(v, t).0[0] as i32)
                .collect::<Vec<_>>()
        };
        let mut pairs = 0;
        for u1 in 0..m {
            for u2 in u1 + 1..m {
                // SPEC §7: E_u2(s) = E_u1(s + (u2 − u1)·a'/m).
                if ((u2 - u1) * a) % m != 0 {
                    continue;
                }
                let want = (u2 - u1) * a / m;
                for (what, l1, l2) in [
                    ("row", hline(u1 as u32), hline(u2 as u32)),
                    ("col", vline(u1 as u32), vline(u2 as u32)),
                ] {
                    let (k, best, next) = best_offset(&l1, &l2, 12);
                    assert_eq!(
                        k,
                        want,
                        "m {m} a' {a} {what} views {u1}->{u2}: slope {k}/{}",
                        u2 - u1
                    );
                    assert!(
                        best * 4.0 < next,
                        "m {m} a' {a} {what}: match {best} not clear of {next}"
                    );
                }
                pairs += 1;
            }
        }
        assert!(pairs >= 2, "m {m} a' {a}");
    }
}

#[test]
fn views_refusals() {
    let d = cli::dir("views", "bad");
    let input = d.join("frame.png");
    write_gray(&input, 30, 20, code);
    let out = d.join("v");
    for (args, what) in [
        (vec!["--m", "5", "--epi", "row=20"], "row=20"),
        (vec!["--m", "5", "--epi", "diag=3"], "diag=3"),
        (vec!["--m", "4"], "30"),
        (vec!["--m", "17"], "--m 17"),
    ] {
        let mut a = vec!["views", cli::s(&input), "-o", cli::s(&out)];
        a.extend(args);
        cli::refused(&cli::run(&a), what);
        assert!(!out.exists(), "nothing written for {what}");
    }
}
