//! `refocus-hdl simulate SCENE.toml [--work DIR]`: a scene end to end through
//! the stages and engines it lists (see [`crate::analysis::simulate`]).

use crate::analysis::simulate::{simulate_file, Options};
use crate::error::{Error, Result};
use std::path::PathBuf;

/// Render a scene, build only the hardware stages it lists (`refocus`, `hdmi`),
/// run every engine it lists and compare each with the software reference, bit
/// for bit. Prints per shift the bit-exactness of every engine, the error
/// against the ground truth, the time of every stage, the hardware modules built
/// and the effects applied. Exit code 1 on any mismatch (the first differing
/// pixel is printed), 2 for bad input.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scene file (TOML, SPEC §7).
    pub scene: PathBuf,
    /// Scratch directory for the Verilog simulators.
    #[arg(long, value_name = "DIR")]
    pub work: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let mut opt = Options {
        progress: true,
        ..Options::default()
    };
    if let Some(w) = args.work {
        opt.work = w;
    }
    let report = simulate_file(&args.scene, &opt)?;
    print!("{}", report.text());
    match report.first_mismatch() {
        None => Ok(()),
        Some(m) => Err(Error::Tool(format!("mismatch: {m}"))),
    }
}
