//! `tradeoff --quick`: the table's errors against float stay within the proven
//! bounds (`lut_error_bound`, `linear_lut_error_bound`, `exact_error_bound`;
//! exact ≤ 0.5) for both interpolations, every hardware run (nearest and linear
//! cores) is bit-exact with the reference, Yosys reports real resources, rows
//! left without hardware say why, the focus sweep is reported, and the Markdown,
//! CSV and PNGs are written (with text when a font is found).

use refocus_hdl::analysis::{plot, tradeoff};
use refocus_hdl::reference::{
    exact_error_bound, linear_lut_error_bound, lut_error_bound, Interp, Model,
};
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
    assert_eq!(
        names,
        [
            "float",
            "lut F=0",
            "lut F=4",
            "exact",
            "float linear",
            "lut F=0 linear",
            "lut F=4 linear",
            "exact linear"
        ]
    );

    for r in &t.rows {
        assert!(r.mismatches.is_empty(), "{}: {:?}", r.name(), r.mismatches);
        let bound = match (r.model, r.interp) {
            (Model::Float, _) => 0.0,
            (Model::Exact, _) => exact_error_bound(),
            (Model::Lut { frac_bits }, Interp::Nearest) => lut_error_bound(opt.m, frac_bits),
            (Model::Lut { frac_bits }, Interp::Linear) => linear_lut_error_bound(opt.m, frac_bits),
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
        // SPEC §7's truth is the nearest filtering of the texture: nearest rows
        // meet it closely; linear blurs differently (measured 28.3 dB for float).
        let truth = r.truth.expect("truth");
        let min_psnr = if r.interp == Interp::Nearest {
            30.0
        } else {
            25.0
        };
        assert!(
            truth.n > 0 && truth.psnr() > min_psnr,
            "{}: {truth:?}",
            r.name()
        );
        // A core the plan refuses has no latency, and the row says why (under
        // anchor `first` the full-size exact linear core at a' = 4 needed ~126
        // RAMB16 of 116; registered to the centre its banks are shallower).
        let too_big = r.model != Model::Float && r.latency.is_none();
        if too_big {
            let note = r.hw_note.as_deref().unwrap();
            assert!(
                note.contains("does not fit") && note.contains("116"),
                "{note}"
            );
        } else if r.model != Model::Float {
            // Latency comes from the plan for every row.
            assert!(r.latency.unwrap() > 0);
            assert!((r.latency_us().unwrap() - r.latency.unwrap() as f64 / 74.25).abs() < 1e-9);
        }
        let hw = opt.hw_models.as_ref().unwrap().contains(&r.model);
        if hw {
            // Quick mode runs the reduced core, which fits, in every tool.
            assert!(r.rusthdl_hz.unwrap() > 0.0, "{}", r.name());
            assert!(too_big || r.hw_note.is_none());
        } else if r.model != Model::Float {
            // Quick mode leaves F = 0's hardware out, and the row says so.
            assert!(r.rusthdl_hz.is_none() && r.resources.is_none());
            let note = r.hw_note.as_deref().unwrap();
            assert!(note.contains("not measured for lut(F=0)"), "{note}");
        }
        // The focus sweep ran over a' ± 6 and the in-focus shift is in it.
        assert_eq!(r.sweep.shifts.len(), 13);
        assert!(r.sweep_contrast().is_some());
    }
    // The focus sweep of the linear rows peaks at the scene's shift and separates
    // it from far shifts better than nearest (tests/focus_sweep.rs has the study).
    for (n, l) in t.rows[..4].iter().zip(&t.rows[4..]) {
        assert_eq!(l.sweep_peak(), opt.shift, "{}", l.name());
        assert!(
            l.sweep_contrast().unwrap() > n.sweep_contrast().unwrap(),
            "{}",
            l.name()
        );
    }
    // F = 0 is measurably worse than F = 4 and exact (the point of the table).
    assert!(t.rows[1].noise.max_abs > t.rows[2].noise.max_abs);
    assert!(t.rows[2].noise.psnr() <= t.rows[3].noise.psnr() + 1e-9);

    let yosys = tools::available("yosys");
    let verilator = tools::available("verilator");
    if require_tools() {
        assert!(yosys && verilator, "CI must have yosys and verilator");
    }
    for r in t
        .rows
        .iter()
        .filter(|r| opt.hw_models.as_ref().unwrap().contains(&r.model))
    {
        // Quick mode synthesises nearest only (tests/core_verilog.rs: linear).
        assert_eq!(r.resources.is_some(), yosys && r.interp == Interp::Nearest);
        if yosys && r.interp == Interp::Nearest {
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
    // Linear's pipeline is longer (SPEC §9; the README has the full-size numbers).
    for (n, l) in t.rows[..4].iter().zip(&t.rows[4..]) {
        if let (Some(ln), Some(ll)) = (n.latency, l.latency) {
            assert!(ll > ln, "{}", l.name());
        }
    }

    // Files: the CSV rows carry the same errors, within the bounds.
    let out = tmp.join("out");
    let files = t.write(&out, "refocus-hdl tradeoff --quick").unwrap();
    assert_eq!(files.len(), 4);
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
        if c[0].starts_with("float") {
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
    assert_eq!(rows, 8);
    let md = std::fs::read_to_string(out.join("tradeoff.md")).unwrap();
    assert!(md.contains("| model | interp | bound |"), "{md}");
    assert!(md.contains("| lut F=4 | nearest |") && md.contains("| exact | nearest |"));
    assert!(md.contains("| lut F=4 linear | linear |"), "{md}");
    assert!(md.contains("not measured for lut(F=0)"), "{md}");
    let png = png::Decoder::new(std::fs::File::open(out.join("tradeoff.png")).unwrap());
    let reader = png.read_info().unwrap();
    assert_eq!((reader.info().width, reader.info().height), (1280, 540));
    let png = png::Decoder::new(std::fs::File::open(out.join("tradeoff_focus.png")).unwrap());
    let reader = png.read_info().unwrap();
    assert_eq!((reader.info().width, reader.info().height), (960, 540));
}

/// `--interp linear` alone, without hardware runs (no tools needed): only linear
/// rows, within their bounds, peaking at the scene's shift, "n/a" hardware
/// columns with the reason, and both figures written.
#[test]
fn linear_rows_without_hardware() {
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("tradeoff_linear");
    let mut opt = tradeoff::Options::paper().quick();
    opt.interps = vec![Interp::Linear];
    opt.hw_models = Some(vec![]);
    opt.work = tmp.join("work");
    opt.progress = false;
    let t = tradeoff::measure(&opt).unwrap();
    assert_eq!(t.rows.len(), 4);
    for r in &t.rows {
        assert_eq!(r.interp, Interp::Linear);
        if let Model::Lut { frac_bits } = r.model {
            assert_eq!(r.bound, Some(linear_lut_error_bound(opt.m, frac_bits)));
            assert!(r.scene.max_abs <= r.bound.unwrap() && r.noise.max_abs <= r.bound.unwrap());
        }
        if r.model == Model::Exact {
            assert!(r.scene.max_abs <= 0.5 && r.noise.max_abs <= 0.5);
        }
        if r.model != Model::Float {
            let note = r.hw_note.as_deref().unwrap();
            assert!(note.contains("measured: none"), "{note}");
        }
        assert!(r.resources.is_none() && r.verilator_s.is_none() && r.rusthdl_hz.is_none());
        assert_eq!(r.sweep_peak(), opt.shift, "{}", r.name());
    }
    assert!(t.recommended().is_none());
    let out = tmp.join("out");
    let files = t
        .write(&out, "refocus-hdl tradeoff --quick --interp linear")
        .unwrap();
    assert_eq!(files.len(), 4);
    let md = std::fs::read_to_string(out.join("tradeoff.md")).unwrap();
    assert!(
        md.contains("| lut F=4 linear | linear |") && md.contains("| n/a |"),
        "{md}"
    );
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
