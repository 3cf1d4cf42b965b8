//! Exported Verilog of a core in Verilator or Icarus, driven cycle by cycle by
//! the same stimulus as the rust-hdl simulation.

use super::stimulus::{InCycle, OutPixel};
use super::tools::{run, scratch, verilator_command, verilator_make_args, CxxEffort};
use crate::error::{Error, Result};
use askama::Template;
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

/// The simulators that run exported Verilog.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Simulator {
    Verilator,
    Icarus,
}

impl Simulator {
    pub fn tool(&self) -> &'static str {
        match self {
            Simulator::Verilator => "verilator",
            Simulator::Icarus => "iverilog",
        }
    }
}

#[derive(Template)]
#[template(path = "stream_tb.v", escape = "none")]
struct StreamTb<'a> {
    top: &'a str,
    dw: usize,
    multi: bool,
    stim: &'a str,
    out: &'a str,
}

/// An exported core as a simulator sees it.
pub struct Dut<'a> {
    pub verilog: &'a str,
    /// Top module name.
    pub top: &'a str,
    /// Pixel bus width (8·C).
    pub dw: usize,
    /// Has a `shift_sel` input.
    pub multi: bool,
}

/// Compiles the core with the stream testbench in `dir`, runs `stim` plus
/// `drain` idle cycles, and returns the valid outputs.
pub fn run_stream(
    sim: Simulator,
    dir: &Path,
    dut: &Dut,
    stim: &[InCycle],
    drain: usize,
) -> Result<Vec<OutPixel>> {
    let effort = CxxEffort::for_cycles(stim.len() + drain);
    run_stream_effort(sim, dir, dut, stim, drain, effort)
}

/// [`run_stream`] with Verilator's C++ effort chosen by the caller (a design
/// whose C++ build dominates even a whole frame runs cheaper at `Quick`).
pub fn run_stream_effort(
    sim: Simulator,
    dir: &Path,
    dut: &Dut,
    stim: &[InCycle],
    drain: usize,
    effort: CxxEffort,
) -> Result<Vec<OutPixel>> {
    let Dut {
        verilog,
        top,
        dw,
        multi,
    } = *dut;
    let dir = scratch(dir)?;
    let write = |name: &str, text: &str| -> Result<()> {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| Error::io(&p, e))
    };
    write("core.v", verilog)?;
    let mut s = String::with_capacity((stim.len() + drain) * 9);
    let idle = InCycle::default();
    for c in stim.iter().chain(std::iter::repeat_n(&idle, drain)) {
        let _ = writeln!(s, "{}", c.hex());
    }
    write("stim.hex", &s)?;
    let tb = StreamTb {
        top,
        dw,
        multi,
        stim: "stim.hex",
        out: "out.txt",
    }
    .render()
    .map_err(|e| Error::Tool(format!("testbench template: {e}")))?;
    write("tb.v", &tb)?;
    let text = run_tb(
        sim,
        &dir,
        "stream_tb",
        &["core.v"],
        effort,
        "out.txt",
        "run",
    )?;
    parse_outputs(&text, sim.tool())
}

/// Builds the testbench `tb.v` (top module `top`) with the design `files` in
/// `dir` under Verilator or Icarus, runs it, and returns what it wrote to `out`.
/// The run must print `DONE` (else an error naming `sim` and `what`, with the log).
pub fn run_tb(
    sim: Simulator,
    dir: &Path,
    top: &str,
    files: &[&str],
    effort: CxxEffort,
    out: &str,
    what: &str,
) -> Result<String> {
    let log = match sim {
        Simulator::Verilator => {
            run(verilator_command(top, effort).arg("tb.v").args(files), dir)?;
            run(&mut Command::new(format!("./obj/V{top}")), dir)?
        }
        Simulator::Icarus => {
            run(
                Command::new("iverilog")
                    .args(["-g2005", "-s", top, "-o", "sim.vvp", "tb.v"])
                    .args(files),
                dir,
            )?;
            run(Command::new("vvp").args(["-n", "sim.vvp"]), dir)?
        }
    };
    if !log.contains("DONE") {
        return Err(Error::Tool(format!(
            "{} {what} did not finish:\n{log}",
            sim.tool()
        )));
    }
    let p = dir.join(out);
    std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))
}

fn parse_outputs(text: &str, who: &str) -> Result<Vec<OutPixel>> {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            let mut it = l.split_whitespace();
            let cycle = it.next().and_then(|c| c.parse::<usize>().ok());
            let sof = it.next();
            let data = it.next().and_then(|d| u32::from_str_radix(d, 16).ok());
            match (cycle, sof, data) {
                (Some(cycle), Some(s), Some(d)) => Ok(OutPixel {
                    cycle,
                    sof: s == "1",
                    data: d,
                }),
                _ => Err(Error::Tool(format!(
                    "{who} output line {}: '{l}' (an x or z reached a valid output?)",
                    i + 1
                ))),
            }
        })
        .collect()
}

/// How a self-checking testbench is built and judged.
pub struct SelfCheck<'a> {
    /// Verilog files (testbench and designs), absolute or relative to `dir`.
    pub files: &'a [&'a Path],
    /// Testbench top module.
    pub top: &'a str,
    /// A line the run must print; any `FAIL` in the output is an error.
    pub pass: &'a str,
    /// Verilator only: instances whose width warnings are another block's
    /// business (checked in their own tests).
    pub skip_width: &'a [&'a str],
}

/// Builds and runs a self-checking testbench in `dir`: Icarus (`-g2012`) or
/// Verilator (`--binary --timing -Wall`, where any width warning on arithmetic,
/// comparison or assignment is an error, SPEC pitfall 1). Returns the output.
pub fn run_selfcheck(sim: Simulator, dir: &Path, tb: &SelfCheck) -> Result<String> {
    let out = match sim {
        Simulator::Icarus => {
            let exe = dir.join("iv.out");
            let mut c = Command::new("iverilog");
            c.arg("-g2012").arg("-s").arg(tb.top).arg("-o").arg(&exe);
            c.args(tb.files);
            run(&mut c, dir)?;
            run(Command::new("vvp").arg("-n").arg(&exe), dir)?
        }
        Simulator::Verilator => {
            let obj = dir.join("obj_dir");
            let mut c = Command::new("verilator");
            c.args(["--binary", "--timing", "-O2", "-Wall", "-Wno-DECLFILENAME"])
                .args([
                    "-Wno-UNUSEDSIGNAL",
                    "-Wno-UNUSEDPARAM",
                    "-Wno-PINCONNECTEMPTY",
                ])
                .args(["-Wno-VARHIDDEN", "-Wno-fatal"])
                .arg("--top-module")
                .arg(tb.top)
                .arg("-Mdir")
                .arg(&obj)
                .args(["-j", "2"])
                .args(verilator_make_args(CxxEffort::Long));
            c.args(tb.files);
            let build = run(&mut c, dir)?;
            let bad = arithmetic_width_warnings(&build, tb.skip_width);
            if !bad.is_empty() {
                return Err(Error::Tool(format!(
                    "verilator width warnings:\n{}",
                    bad.join("\n")
                )));
            }
            run(&mut Command::new(obj.join(format!("V{}", tb.top))), dir)?
        }
    };
    if out.contains("FAIL") {
        return Err(Error::Tool(format!(
            "{} reported a mismatch:\n{out}",
            sim.tool()
        )));
    }
    if !out.contains(tb.pass) {
        return Err(Error::Tool(format!(
            "{}: no '{}' line:\n{out}",
            sim.tool(),
            tb.pass
        )));
    }
    Ok(out)
}

/// Verilator WIDTH warnings other than the bitwise zero-extensions rust-hdl emits
/// for `bit_cast` (`x & N'hmask`) and `replace_bit` (`(b << i)`, `a ^ b` on 1-bit
/// selects), which Verilog extends correctly from the assignment context.
/// Testbenches (`tb_*.v`) and instances under `skip` are not checked.
pub fn arithmetic_width_warnings(log: &str, skip: &[&str]) -> Vec<String> {
    let benign = [
        "Operator AND ",
        "Operator OR ",
        "Operator XOR ",
        "Operator SHIFTL ",
    ];
    let lines: Vec<&str> = log.lines().collect();
    let mut bad = vec![];
    for (i, l) in lines.iter().enumerate() {
        if !l.contains("%Warning-WIDTH")
            || l.contains("/tb_")
            || benign.iter().any(|b| l.contains(b))
        {
            continue;
        }
        let inst = lines
            .get(i + 1)
            .filter(|n| n.contains("In instance"))
            .map(|n| n.trim().to_string())
            .unwrap_or_default();
        if skip.iter().any(|s| inst.contains(s)) {
            continue;
        }
        bad.push(format!("{l} {inst}"));
    }
    bad
}
