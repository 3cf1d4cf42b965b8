//! `tradeoff --quick`: the table's errors against float stay within the proven
//! bounds (`lut_error_bound`, `exact_error_bound`; exact ≤ 0.5), every hardware
//! run is bit-exact with the reference, Yosys reports real resources, and the
//! Markdown, CSV and PNG are written (the PNG with text when a font is found).

use refocus_hdl::analysis::{plot, tradeoff};
use refocus_hdl::reference::{exact_error_bound, lut_error_bound, Model};
use refocus_hdl::sim::tools;
use std::path::PathBuf;

fn require_tools() -> bool {
    std::env::var("REFOCUS_REQUIRE_TOOLS").as_deref() == Ok("1")
}

#[test]
fn quick_tradeoff_within_bounds() {
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("tradeoff");
    let mut opt = tradeoff::Options::paper().quick();
    opt.work = tmp.join("work");
    opt.progress = false;
    let t = tradeoff::measure(&opt).unwrap();
    let names: Vec<String> = t.rows.iter().map(|r| r.name()).collect();
    assert_eq!(names, ["float", "lut F=0", "lut F=4", "exact"]);

    for r in &t.rows {
        assert!(r.mismatches.is_empty(), "{}: {:?}", r.name(), r.mismatches);
        let bound = match r.model {
            Model::Float => 0.0,
            Model::Exact => exact_error_bound(),
            Model::Lut { frac_bits } => lut_error_bound(opt.m, frac_bits),
        };
        assert_eq!(r.bound.unwrap_or(0.0), bound);
        for (what, e) in [("scene", &r.scene), ("noise", &r.noise)] {
            assert!(e.n > 0);
            assert!(
                e.max_abs <= bound + 1e-9,
                "{} on the {what} frame: max error {} > bound {bound}",
                r.name(),
                e.max_abs
            );
            assert!(e.mean_abs() <= e.max_abs);
        }
        if r.model == Model::Exact {
            assert!(r.scene.max_abs <= 0.5 && r.noise.max_abs <= 0.5);
        }
        // the default scene has ground truth (two layers at integer shifts)
        let truth = r.truth.expect("truth");
        assert!(
            truth.n > 0 && truth.psnr() > 30.0,
            "{}: {truth:?}",
            r.name()
        );
        if r.model != Model::Float {
            assert!(r.latency.unwrap() > 0);
            assert!(r.rusthdl_hz.unwrap() > 0.0);
        }
    }
    // F = 0 is measurably worse than F = 4 and exact (the point of the table).
    assert!(t.rows[1].noise.max_abs > t.rows[2].noise.max_abs);
    assert!(t.rows[2].noise.psnr() <= t.rows[3].noise.psnr() + 1e-9);

    let yosys = tools::available("yosys");
    let verilator = tools::available("verilator");
    if require_tools() {
        assert!(yosys && verilator, "CI must have yosys and verilator");
    }
    for r in t.rows.iter().filter(|r| r.model != Model::Float) {
        if yosys {
            let res = r.resources.as_ref().expect("resources");
            assert!(
                res.lut > 100 && res.ff > 100 && res.lut_levels > 0,
                "{res:?}"
            );
            assert_eq!(res.latches, 0);
        }
        if verilator {
            assert!(r.verilator_s.unwrap() > 0.0);
        }
    }

    // Files: the CSV rows carry the same errors, within the bounds.
    let out = tmp.join("out");
    let files = t.write(&out, "refocus-hdl tradeoff --quick").unwrap();
    assert_eq!(files.len(), 3);
    let csv = std::fs::read_to_string(out.join("tradeoff.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (cb, cs, cn) = (col("bound"), col("scene max"), col("noise max"));
    let mut rows = 0;
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        assert_eq!(c.len(), header.len(), "{l}");
        rows += 1;
        if c[0] == "float" {
            continue;
        }
        let b: f64 = c[cb].parse().unwrap();
        for i in [cs, cn] {
            let e: f64 = c[i].parse().unwrap();
            assert!(e <= b + 5e-4, "{l}");
        }
        if c[0] == "exact" {
            assert!(c[cs].parse::<f64>().unwrap() <= 0.5);
        }
    }
    assert_eq!(rows, 4);
    let md = std::fs::read_to_string(out.join("tradeoff.md")).unwrap();
    assert!(md.contains("| model | bound |"), "{md}");
    assert!(md.contains("| lut F=4 |") && md.contains("| exact |"));
    let png = png::Decoder::new(std::fs::File::open(out.join("tradeoff.png")).unwrap());
    let reader = png.read_info().unwrap();
    assert_eq!((reader.info().width, reader.info().height), (1280, 540));
}

/// The figure's text needs a font (fontconfig + sans-serif); CI must have one.
#[test]
fn plot_text_renders() {
    let ok = plot::text_renders();
    if !ok && !require_tools() {
        eprintln!("skipping: no usable font for plotters");
        return;
    }
    assert!(
        ok,
        "plotters drew no text: install fontconfig and a sans-serif font (fonts-dejavu-core)"
    );
}
