//! The largest focal stack the XC6SLX45 takes at 720p (m = 6, 190 × 120
//! lenses, shifts centred on 0 two apart: K = 5 is −4..=4), per channel count,
//! model and interpolation, from the stack core's plan (block RAM, LUT
//! estimate); with `--synth`, Yosys `synth_xilinx -family xc6s` of the largest
//! K of each row (`--only C,MODEL` for a nearest row, `--only C,MODEL,linear`
//! for a linear one). Also the per-slice-bank versus shared-raw-row-buffer
//! comparison.
//!
//!     cargo run --release --example stack_budget [-- --synth [--only 3,lut]]

use refocus_hdl::gen::stack::{centred_shifts, largest_k, stack_verilog};
use refocus_hdl::hdl::core::plan::VPlan;
use refocus_hdl::hdl::core::{bram_estimate, CoreConfig};
use refocus_hdl::hdl::stack::{plan, ram_halves, StackHwConfig, STACK_TOP};
use refocus_hdl::reference::{Interp, Model};

fn main() -> refocus_hdl::error::Result<()> {
    let synth = std::env::args().any(|a| a == "--synth");
    // `--only 3,lut`: synthesise that row only (Yosys takes minutes a row).
    let only: Option<String> = std::env::args().skip_while(|a| a != "--only").nth(1);
    let radius = 3;
    let base = |c: usize, model: Model, interp: Interp| StackHwConfig {
        m: 6,
        lenses: (190, 120),
        channels: c,
        shifts: vec![0],
        model,
        interp,
        radius,
    };
    println!("## Largest K at 720p (m = 6, 190 x 120 lenses, shifts 2 apart centred on 0, focus radius {radius})\n");
    println!("| interp | channels | model | largest K | shifts | RAMB16 (plan) | LUT (estimate) | Yosys |");
    println!("|---|---|---|---|---|---|---|---|");
    let rows = [Interp::Nearest, Interp::Linear].into_iter().flat_map(|i| {
        [1usize, 3].into_iter().flat_map(move |c| {
            [Model::Exact, Model::Lut { frac_bits: 4 }]
                .into_iter()
                .map(move |m| (i, c, m))
        })
    });
    for (interp, c, model) in rows {
        let b = base(c, model, interp);
        let row = largest_k(&b, 2);
        let (k, bram) = match row {
            Some(r) => r,
            None => {
                println!("| {interp} | {c} | {model} | 0 | - | - | - | - |");
                continue;
            }
        };
        let cfg = StackHwConfig {
            shifts: centred_shifts(k, 2),
            ..b.clone()
        };
        let p = plan(&cfg)?;
        let key = match interp {
            Interp::Nearest => format!("{c},{}", model.kind()),
            Interp::Linear => format!("{c},{},linear", model.kind()),
        };
        let want = only.as_ref().is_none_or(|o| o == &key);
        let y = if synth && want {
            let (v, _) = stack_verilog(&cfg)?;
            let dir = std::env::temp_dir().join(format!("stack_budget_{}", key.replace(',', "_")));
            let r = refocus_hdl::sim::yosys::synth_xc6s(&v, STACK_TOP, &dir, &[])?;
            r.summary(&refocus_hdl::sim::yosys::XC6SLX45)
        } else {
            "(--synth)".into()
        };
        println!(
            "| {interp} | {c} | {model} | {k} | {:?} | {bram:.1} | {} | {y} |",
            cfg.shifts, p.lut_estimate
        );
    }

    // Per-slice banks against one raw-row buffer shared by all slices.
    let shifts = centred_shifts(5, 2);
    println!("\n## Vertical storage of a' in {shifts:?}, RGB, m = 6, 1140 x 720\n");
    let vp = VPlan::new(6, 120, 1140, &shifts)?;
    for model in [Model::Lut { frac_bits: 4 }, Model::Exact] {
        let core = CoreConfig {
            m: 6,
            lenses: (190, 120),
            channels: 3,
            shifts: vec![0],
            model,
            interp: Interp::Nearest,
        };
        let per_slice: Vec<f64> = (0..shifts.len())
            .map(|j| bram_estimate(&refocus_hdl::hdl::stack::slice_vplan(&vp, j), &core))
            .collect();
        let own: Vec<f64> = shifts
            .iter()
            .map(|&a| bram_estimate(&VPlan::new(6, 120, 1140, &[a]).unwrap(), &core))
            .collect();
        println!(
            "{model}: per-slice banks at the shared lead dv = {}: {:?} = {:.1} RAMB16 (each slice at its own lead: {:?} = {:.1}, but then the slices leave {} rows apart and need that many rows of delay)",
            vp.dv,
            per_slice,
            per_slice.iter().sum::<f64>(),
            own,
            own.iter().sum::<f64>(),
            vp.dv
        );
    }
    // A raw buffer holds the union of every slice's rows once (8 bits a channel),
    // in per-view banks read by one tap of every slice.
    let raw_words: usize = vp.bank_words().iter().sum();
    let raw_halves: usize = vp
        .bank_words()
        .iter()
        .map(|&w| ram_halves(w, 8))
        .sum::<usize>()
        * 3;
    println!(
        "shared raw-row buffer: banks {:?} rows of 1140 ({raw_words} words per channel) = {:.1} RAMB16 per copy",
        vp.slots,
        raw_halves as f64 / 2.0
    );
    for (mult, label) in [(1usize, "74.25 MHz"), (2, "148.5 MHz"), (3, "222.75 MHz")] {
        // Two ports per block, one of them writes the input once per pixel.
        let reads = 2 * mult - 1;
        let copies = shifts.len().div_ceil(reads);
        println!(
            "  BRAM at {label} ({reads} reads per pixel per copy): {copies} copies = {:.1} RAMB16",
            copies as f64 * raw_halves as f64 / 2.0
        );
    }
    println!(
        "  but every slice then needs m = 6 horizontal FIRs per channel (one per row it reads: lut rounds after the horizontal stage, SPEC §3), {} in all instead of {}",
        shifts.len() * 6 * 3,
        shifts.len() * 3
    );
    Ok(())
}
