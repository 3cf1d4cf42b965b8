//! `refocus-hdl tradeoff [--m 6 --shift 4 --lenses 190,120] [--interp I] [--scene FILE] [--out DIR] [--quick]`.

use crate::analysis::tradeoff::{measure, Options};
use crate::error::{Error, Result};
use crate::reference::Interp;
use std::path::PathBuf;

/// Measure, for each arithmetic choice (lut F = 0..=8 and exact, with float as
/// the yardstick) under each interpolation, the accuracy against float and the
/// ground truth, the cost in time (latency, reference, rust-hdl, Verilator) and
/// in logic (Yosys xc6s), and a focus sweep; writes tradeoff.md, tradeoff.csv,
/// tradeoff.png and tradeoff_focus.png into --out.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Pixels per side of a micro image.
    #[arg(long, default_value_t = 6)]
    pub m: usize,
    /// Shift a' the core is generated for (and accuracy is measured at).
    #[arg(long, default_value_t = 4, allow_hyphen_values = true)]
    pub shift: i64,
    /// Lenses across and down, `N_S,N_T`.
    #[arg(long, default_value = "190,120")]
    pub lenses: String,
    /// 1 (mono) or 3 (RGB).
    #[arg(long, default_value_t = 3)]
    pub channels: usize,
    /// The realistic frame's scene (default: the built-in default scene).
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "tradeoff")]
    pub out: PathBuf,
    /// Scratch directory for Verilator and Yosys.
    #[arg(long, value_name = "DIR")]
    pub work: Option<PathBuf>,
    /// Only this interpolation (nearest or linear); default: both, side by side.
    #[arg(long)]
    pub interp: Option<Interp>,
    /// Fewer variants (lut F = 0, 4, exact) and a small core for the hardware.
    #[arg(long)]
    pub quick: bool,
}

pub fn parse_lenses(s: &str) -> Result<(usize, usize)> {
    let bad = || Error::usage(format!("--lenses '{s}': expected N_S,N_T (e.g. 190,120)"));
    let (a, b) = s.split_once(',').ok_or_else(bad)?;
    let n = |t: &str| t.trim().parse::<usize>().map_err(|_| bad());
    Ok((n(a)?, n(b)?))
}

pub fn run(args: Args) -> Result<()> {
    let mut opt = Options::paper();
    opt.m = args.m;
    opt.shift = args.shift;
    opt.lenses = parse_lenses(&args.lenses)?;
    opt.channels = args.channels;
    opt.scene = args.scene.clone();
    if args.quick {
        opt = opt.quick();
    }
    if let Some(i) = args.interp {
        opt.interps = vec![i];
    }
    if let Some(w) = &args.work {
        opt.work = w.clone();
    }
    let mut command = format!(
        "refocus-hdl tradeoff --m {} --shift {} --lenses {},{}",
        opt.m, opt.shift, opt.lenses.0, opt.lenses.1
    );
    if opt.channels != 3 {
        command.push_str(&format!(" --channels {}", opt.channels));
    }
    if let Some(s) = &args.scene {
        command.push_str(&format!(" --scene {}", s.display()));
    }
    if let Some(i) = args.interp {
        command.push_str(&format!(" --interp {i}"));
    }
    if args.quick {
        command.push_str(" --quick");
    }
    let t = measure(&opt)?;
    let files = t.write(&args.out, &command)?;
    print!("{}", t.markdown(&command));
    for f in files {
        eprintln!("wrote {}", f.display());
    }
    let bad: Vec<String> = t.rows.iter().flat_map(|r| r.mismatches.clone()).collect();
    if !bad.is_empty() {
        return Err(Error::Tool(format!(
            "hardware differs from the reference: {}",
            bad.join("; ")
        )));
    }
    Ok(())
}
