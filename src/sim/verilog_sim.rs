//! Exported Verilog of a core in Verilator or Icarus, driven cycle by cycle by
//! the same stimulus as the rust-hdl simulation.

use super::stimulus::{InCycle, OutPixel};
use super::tools::{run, scratch};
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
    let log = match sim {
        Simulator::Verilator => {
            run(
                Command::new("verilator").args([
                    "--binary",
                    "--timing",
                    "-O1",
                    "-Wno-fatal",
                    "-Wno-lint",
                    "-Wno-style",
                    "--top-module",
                    "stream_tb",
                    "-Mdir",
                    "obj",
                    "-j",
                    "2",
                    "tb.v",
                    "core.v",
                ]),
                &dir,
            )?;
            run(&mut Command::new("./obj/Vstream_tb"), &dir)?
        }
        Simulator::Icarus => {
            run(
                Command::new("iverilog").args([
                    "-g2005",
                    "-s",
                    "stream_tb",
                    "-o",
                    "sim.vvp",
                    "tb.v",
                    "core.v",
                ]),
                &dir,
            )?;
            run(Command::new("vvp").args(["-n", "sim.vvp"]), &dir)?
        }
    };
    if !log.contains("DONE") {
        return Err(Error::Tool(format!(
            "{} run did not finish:\n{log}",
            sim.tool()
        )));
    }
    let p = dir.join("out.txt");
    let text = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
    parse_outputs(&text, sim.tool())
}

fn parse_outputs(text: &str, who: &str) -> Result<Vec<OutPixel>> {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            let mut it = l.split_whitespace();
            let sof = it.next();
            let data = it.next().and_then(|d| u32::from_str_radix(d, 16).ok());
            match (sof, data) {
                (Some(s), Some(d)) => Ok(OutPixel {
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
