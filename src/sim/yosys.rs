//! Yosys `synth_xilinx -family xc6s`: resources of an exported design on
//! Spartan-6, checks for latches and undriven nets, and the logic depth
//! between registers measured on the mapped netlist.

use super::tools::{run, scratch};
use crate::error::{Error, Result};
use serde_json::Value;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::process::Command;

pub use crate::device::Capacity;

/// XC6SLX45 capacity: [`crate::device::XC6SLX45`]'s, for the reports.
pub const XC6SLX45: Capacity = crate::device::XC6SLX45.capacity;

/// What Yosys mapped a design to.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Resources {
    pub lut: usize,
    pub ff: usize,
    pub ramb16: usize,
    pub ramb8: usize,
    pub dsp: usize,
    /// Shift-register LUTs (SRL16E), counted in `lut` too.
    pub srl: usize,
    pub carry4: usize,
    pub latches: usize,
    pub undriven: usize,
    /// Most LUTs on any path between registers (MUXF7/F8 and carry cells not counted).
    pub lut_levels: usize,
    /// CARRY4 cells on that path.
    pub carry_on_path: usize,
    /// Named nets along that path, start to end (where the design names them).
    pub deepest_path: Vec<String>,
    /// Every cell type and its count.
    pub cells: BTreeMap<String, usize>,
}

impl Resources {
    /// Block RAM in RAMB16 equivalents.
    pub fn ramb16_equiv(&self) -> f64 {
        self.ramb16 as f64 + self.ramb8 as f64 / 2.0
    }
    /// `None` if it fits `cap`, else what does not fit.
    pub fn does_not_fit(&self, cap: &Capacity) -> Option<String> {
        let mut over = vec![];
        if self.lut > cap.lut {
            over.push(format!("{} LUTs of {}", self.lut, cap.lut));
        }
        if self.ff > cap.ff {
            over.push(format!("{} flip-flops of {}", self.ff, cap.ff));
        }
        if self.ramb16_equiv() > cap.ramb16 as f64 {
            over.push(format!(
                "{:.1} RAMB16 of {} ({} RAMB16 + {} RAMB8)",
                self.ramb16_equiv(),
                cap.ramb16,
                self.ramb16,
                self.ramb8
            ));
        }
        if self.dsp > cap.dsp {
            over.push(format!("{} DSP48A1 of {}", self.dsp, cap.dsp));
        }
        (!over.is_empty()).then(|| over.join(", "))
    }
    /// One line for reports.
    pub fn summary(&self, cap: &Capacity) -> String {
        format!(
            "LUT {} ({:.1}%), FF {} ({:.1}%), RAMB16 {} + RAMB8 {} = {:.1} ({:.1}%), DSP48A1 {}, LUT levels {}",
            self.lut,
            100.0 * self.lut as f64 / cap.lut as f64,
            self.ff,
            100.0 * self.ff as f64 / cap.ff as f64,
            self.ramb16,
            self.ramb8,
            self.ramb16_equiv(),
            100.0 * self.ramb16_equiv() / cap.ramb16 as f64,
            self.dsp,
            self.lut_levels
        )
    }
}

/// Synthesises `verilog` (top `top`) in `dir`. `blackboxes` are Verilog
/// declarations read with `-lib` (vendor primitives Yosys should not map).
pub fn synth_xc6s(verilog: &str, top: &str, dir: &Path, lib: &[&str]) -> Result<Resources> {
    let dir = scratch(dir)?;
    let p = dir.join("design.v");
    std::fs::write(&p, verilog).map_err(|e| Error::io(&p, e))?;
    let mut script = String::new();
    for l in lib {
        script.push_str(&format!("read_verilog -lib {l}; "));
    }
    script.push_str(&format!(
        "read_verilog design.v; synth_xilinx -flatten -family xc6s -top {top}; \
         tee -o stat.txt stat; tee -o check.txt check; write_json net.json"
    ));
    run(Command::new("yosys").args(["-q", "-p", &script]), &dir)?;
    let read = |n: &str| {
        let p = dir.join(n);
        std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))
    };
    let mut r = parse_stat(&read("stat.txt")?);
    let check = read("check.txt")?;
    r.undriven = check.matches("has no driver").count() + check.matches("undriven").count();
    let net: Value = serde_json::from_str(&read("net.json")?)
        .map_err(|e| Error::Tool(format!("yosys json: {e}")))?;
    let (levels, carry, cell) = logic_depth(&net, top)?;
    r.lut_levels = levels;
    r.carry_on_path = carry;
    r.deepest_path = cell;
    Ok(r)
}

fn parse_stat(stat: &str) -> Resources {
    let mut r = Resources::default();
    // The flattened design's totals: "     CELLTYPE   COUNT" lines after "Number of cells".
    let mut in_cells = false;
    for line in stat.lines() {
        let t = line.trim();
        if t.starts_with("Number of cells") {
            in_cells = true;
            r.cells.clear();
            continue;
        }
        if in_cells {
            let mut it = t.split_whitespace();
            match (it.next(), it.next().and_then(|n| n.parse::<usize>().ok())) {
                (Some(name), Some(n)) if it.next().is_none() => {
                    r.cells.insert(name.to_string(), n);
                }
                _ => in_cells = false,
            }
        }
    }
    for (name, &n) in &r.cells {
        match name.as_str() {
            s if s.starts_with("LUT") => r.lut += n,
            "SRL16E" | "SRLC32E" => {
                r.lut += n;
                r.srl += n;
            }
            s if s.starts_with("FD") => r.ff += n,
            s if s.starts_with("LD") || s.contains("dlatch") => r.latches += n,
            "RAMB16BWER" => r.ramb16 += n,
            "RAMB8BWER" => r.ramb8 += n,
            "DSP48A1" => r.dsp += n,
            "CARRY4" => r.carry4 += n,
            _ => {}
        }
    }
    r
}

/// Longest register-to-register path counted in LUTs (and the CARRY4 cells on it).
fn logic_depth(net: &Value, top: &str) -> Result<(usize, usize, Vec<String>)> {
    let cells = net["modules"][top]["cells"]
        .as_object()
        .ok_or_else(|| Error::Tool(format!("no module {top} in yosys json")))?;
    let comb =
        |t: &str| t.starts_with("LUT") || t.starts_with("MUXF") || t == "CARRY4" || t == "INV";
    // bit -> driving combinational cell
    let mut driver: HashMap<i64, usize> = HashMap::new();
    let names: Vec<&String> = cells.keys().collect();
    let mut types = Vec::with_capacity(names.len());
    for (i, n) in names.iter().enumerate() {
        let c = &cells[*n];
        let t = c["type"].as_str().unwrap_or("").to_string();
        if comb(&t) {
            if let (Some(conns), Some(dirs)) = (
                c["connections"].as_object(),
                c["port_directions"].as_object(),
            ) {
                for (port, bits) in conns {
                    if dirs.get(port).and_then(|d| d.as_str()) == Some("output") {
                        for b in bits.as_array().into_iter().flatten() {
                            if let Some(b) = b.as_i64() {
                                driver.insert(b, i);
                            }
                        }
                    }
                }
            }
        }
        types.push(t);
    }
    let inputs = |i: usize| -> Vec<i64> {
        let c = &cells[names[i]];
        let mut v = vec![];
        if let (Some(conns), Some(dirs)) = (
            c["connections"].as_object(),
            c["port_directions"].as_object(),
        ) {
            for (port, bits) in conns {
                if dirs.get(port).and_then(|d| d.as_str()) == Some("input") {
                    v.extend(
                        bits.as_array()
                            .into_iter()
                            .flatten()
                            .filter_map(|b| b.as_i64()),
                    );
                }
            }
        }
        v
    };
    // (luts, carries) of the deepest path ending at each combinational cell.
    let mut memo: Vec<Option<(usize, usize)>> = vec![None; names.len()];
    let mut pred: Vec<Option<usize>> = vec![None; names.len()];
    let mut state = vec![0u8; names.len()];
    let mut best = (0, 0);
    let mut best_cell: Option<usize> = None;
    for start in 0..names.len() {
        if !comb(&types[start]) || memo[start].is_some() {
            continue;
        }
        // Iterative DFS (paths can be thousands of cells long).
        let mut stack = vec![(start, false)];
        while let Some((i, done)) = stack.pop() {
            if done {
                let mut d = (0, 0);
                for b in inputs(i) {
                    if let Some(&p) = driver.get(&b) {
                        if let Some(pd) = memo[p] {
                            if pd > d {
                                d = pd;
                                pred[i] = Some(p);
                            }
                        }
                    }
                }
                let t = &types[i];
                if t.starts_with("LUT") {
                    d.0 += 1;
                } else if t == "CARRY4" {
                    d.1 += 1;
                }
                memo[i] = Some(d);
                state[i] = 2;
                if d > best {
                    best = d;
                    best_cell = Some(i);
                }
                continue;
            }
            if state[i] == 2 {
                continue;
            }
            if state[i] == 1 {
                return Err(Error::Tool(format!(
                    "combinational loop through {}",
                    names[i]
                )));
            }
            state[i] = 1;
            stack.push((i, true));
            for b in inputs(i) {
                if let Some(&p) = driver.get(&b) {
                    if state[p] == 0 {
                        stack.push((p, false));
                    } else if state[p] == 1 && p != i {
                        return Err(Error::Tool(format!(
                            "combinational loop through {}",
                            names[p]
                        )));
                    }
                }
            }
        }
    }
    // Name the path by the public nets its cells drive.
    let mut bit_name: HashMap<i64, String> = HashMap::new();
    if let Some(nn) = net["modules"][top]["netnames"].as_object() {
        for (name, n) in nn {
            if name.starts_with('$') || n["hide_name"].as_i64() == Some(1) {
                continue;
            }
            for b in n["bits"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|b| b.as_i64())
            {
                bit_name.entry(b).or_insert_with(|| name.clone());
            }
        }
    }
    let mut path = vec![];
    let mut at = best_cell;
    while let Some(i) = at {
        let c = &cells[names[i]];
        if let Some(conns) = c["connections"].as_object() {
            let named = conns
                .values()
                .flat_map(|b| b.as_array().cloned().unwrap_or_default())
                .filter_map(|b| b.as_i64())
                .find_map(|b| bit_name.get(&b).cloned());
            if let Some(n) = named {
                if path.last() != Some(&n) {
                    path.push(n);
                }
            }
        }
        at = pred[i];
    }
    path.reverse();
    Ok((best.0, best.1, path))
}
