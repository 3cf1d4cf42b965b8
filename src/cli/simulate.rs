//! `refocus-hdl simulate SCENE.toml [--work DIR]`: a scene end to end through
//! the stages and engines it lists (see [`crate::analysis::simulate`]).

use crate::analysis::simulate::{simulate_file, Fault, Options};
use crate::error::{Error, Result};
use crate::scene::Stage;
use std::path::PathBuf;

/// Render a scene, build only the hardware stages it lists (`hdmi_in`, `refocus`, `hdmi`),
/// run every engine it lists and compare each with the software reference, bit
/// for bit. Prints per shift the bit-exactness of every engine, the error
/// against the ground truth, the time of every stage, the hardware modules built
/// and the effects applied. Exit code 1 on any mismatch (the first differing
/// pixel is printed), 2 for bad input.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scene file (TOML, SPEC §7).
    pub scene: PathBuf,
    /// Scratch directory for the Verilog simulators (kept). Default: a fresh
    /// directory of this run in $TMPDIR, removed at the end.
    #[arg(long, value_name = "DIR")]
    pub work: Option<PathBuf>,
    /// Test only: flip bit 0 of one pixel of one engine's refocus output
    /// (`ENGINE:FRAME:X,Y`) or, with `all_in_focus = true`, of its stack
    /// output (`stack:ENGINE:VIEW:X,Y`), to show the comparison catches it.
    #[arg(long, value_name = "[STAGE:]ENGINE:FRAME:X,Y", hide = true, value_parser = parse_fault)]
    pub inject_fault: Option<Fault>,
}

/// `rusthdl:0:3,2` (the refocus stage) or `stack:rusthdl:0:3,2` (STAGE is
/// `refocus` or `stack`).
pub fn parse_fault(s: &str) -> std::result::Result<Fault, String> {
    let bad = || {
        format!(
            "'{s}': expected [STAGE:]ENGINE:FRAME:X,Y (e.g. rusthdl:0:3,2 or stack:rusthdl:0:3,2)"
        )
    };
    let parts: Vec<&str> = s.split(':').collect();
    let (stage, e, f, xy) = match parts.as_slice() {
        [e, f, xy] => (Stage::Refocus, *e, *f, *xy),
        [st, e, f, xy] => {
            let stage = match *st {
                "refocus" => Stage::Refocus,
                "stack" => Stage::Stack,
                _ => return Err(format!("'{s}': stage must be refocus or stack")),
            };
            (stage, *e, *f, *xy)
        }
        _ => return Err(bad()),
    };
    let engine = match e {
        "rusthdl" | "verilator" | "iverilog" => e.to_string(),
        _ => {
            return Err(format!(
                "'{s}': engine must be rusthdl, verilator or iverilog"
            ))
        }
    };
    let (x, y) = xy.split_once(',').ok_or_else(bad)?;
    let n = |t: &str| t.trim().parse::<usize>().map_err(|_| bad());
    Ok(Fault {
        stage,
        engine,
        frame: n(f)?,
        x: n(x)?,
        y: n(y)?,
    })
}

pub fn run(args: Args) -> Result<()> {
    // A run of its own: concurrent runs never share a scratch directory.
    let (work, _scratch) = match &args.work {
        Some(w) => {
            crate::output::check_dir_target(w, "--work")?;
            (w.clone(), None)
        }
        None => {
            let t = crate::output::TempDir::new("refocus-hdl-simulate")?;
            (t.path().to_path_buf(), Some(t))
        }
    };
    let opt = Options {
        progress: true,
        work,
        inject_fault: args.inject_fault.clone(),
    };
    let report = simulate_file(&args.scene, &opt)?;
    // A closed stdout does not change the verdict (exit 1 on a mismatch).
    crate::output::out(&report.text())?;
    match report.first_mismatch() {
        None => Ok(()),
        Some(m) => Err(Error::Tool(format!("mismatch: {m}"))),
    }
}
