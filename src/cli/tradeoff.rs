//! `refocus-hdl tradeoff [--m 6 --shift 4 --lenses 190,120] [--interp I] [--frac-bits 0,4] [--scene FILE] [--out DIR] [--quick]`.

use crate::analysis::tradeoff::{measure, Options};
use crate::error::{Error, Result};
use crate::reference::{Interp, Model};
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
    /// The lut rows' fraction bits, comma-separated (default 0..=8; float and
    /// exact rows are always measured). Fewer rows: a shorter run.
    #[arg(long, value_name = "F,F,..")]
    pub frac_bits: Option<String>,
    /// Fewer variants (lut F = 0, 4, exact), hardware for lut F = 4 and exact
    /// only, and a small core for the hardware.
    #[arg(long)]
    pub quick: bool,
}

pub fn parse_lenses(s: &str) -> Result<(usize, usize)> {
    super::args::parse_lenses(s, "--lenses")
}

/// `0,4,8` → `[0, 4, 8]`: each in 0..=12 (SPEC §3), no repeats.
pub fn parse_frac_bits(s: &str) -> Result<Vec<u32>> {
    let mut out = vec![];
    for p in s.split(',') {
        let f: u32 = p.trim().parse().map_err(|_| {
            Error::usage(format!(
                "--frac-bits {s}: {p:?} is not a number of fraction bits"
            ))
        })?;
        Model::frac_bits_in_range(f.into(), &format!("--frac-bits {s}: F = {f}"))
            .map_err(Error::usage)?;
        if out.contains(&f) {
            return Err(Error::usage(format!("--frac-bits {s}: F = {f} repeated")));
        }
        out.push(f);
    }
    Ok(out)
}

pub fn run(args: Args) -> Result<()> {
    let mut opt = Options::paper();
    opt.m = args.m;
    opt.shift = args.shift;
    opt.lenses = parse_lenses(&args.lenses)?;
    super::args::check_shift_limit(
        &[args.shift],
        super::args::SHIFT_ABS_MAX,
        "--shift",
        "any camera",
    )?;
    super::args::check_core_frame(args.m, opt.lenses, "--lenses")?;
    // --out is checked before the (long) measurement, not after it.
    let names = [
        "tradeoff.md",
        "tradeoff.csv",
        "tradeoff.png",
        "tradeoff_focus.png",
    ]
    .map(PathBuf::from);
    crate::output::validate(&args.out, "--out", &names)?;
    // Accuracy is measured on the scene: its camera must be the one labelled.
    let sc = match &args.scene {
        Some(p) => crate::scene::load_scene(p)?,
        None => crate::scene::default_scene(),
    };
    if (sc.camera.m, sc.camera.channels) != (args.m, args.channels) {
        return Err(Error::usage(format!(
            "--m {} --channels {}: the scene {} has m = {}, {} channel(s), and accuracy is measured on it; pass matching --m/--channels or a --scene with this camera",
            args.m, args.channels, sc.name, sc.camera.m, sc.camera.channels
        )));
    }
    opt.channels = args.channels;
    opt.scene = args.scene.clone();
    if args.quick {
        opt = opt.quick();
    }
    if let Some(i) = args.interp {
        opt.interps = vec![i];
    }
    if let Some(list) = &args.frac_bits {
        let fs = parse_frac_bits(list)?;
        opt.variants.retain(|v| !matches!(v, Model::Lut { .. }));
        opt.variants
            .splice(1..1, fs.iter().map(|&f| Model::Lut { frac_bits: f }));
        if let Some(hw) = &mut opt.hw_models {
            hw.retain(|v| !matches!(v, Model::Lut { .. }) || opt.variants.contains(v));
        }
    }
    // Without --work, a scratch directory of this run only, removed at the end.
    let _scratch = match &args.work {
        Some(w) => {
            crate::output::check_dir_target(w, "--work")?;
            opt.work = w.clone();
            None
        }
        None => {
            let t = crate::output::TempDir::new("refocus-hdl-tradeoff")?;
            opt.work = t.path().to_path_buf();
            Some(t)
        }
    };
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
    if let Some(f) = &args.frac_bits {
        command.push_str(&format!(" --frac-bits {f}"));
    }
    if args.quick {
        command.push_str(" --quick");
    }
    let t = measure(&opt)?;
    // Written into scratch, then moved in all or nothing.
    let scratch = crate::output::TempDir::new("refocus-hdl-tradeoff-out")?;
    let staged = t.write(scratch.path(), &command)?;
    let mut tree = crate::output::Tree::new(&args.out, "--out");
    for f in &staged {
        let rel = f.strip_prefix(scratch.path()).unwrap_or(f);
        tree.add(rel, std::fs::read(f).map_err(|e| Error::io(f, e))?);
    }
    let files = tree.commit()?;
    crate::output::out(&t.markdown(&command))?;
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
