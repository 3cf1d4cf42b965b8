//! Spartan-6 primitive wrappers' ports and parameters against Yosys's
//! `cells_xtra.v`, and their elaboration there.

mod common;

use common::hdmi::*;
use rust_hdl::prelude::*;
#[allow(unused_imports)]
use std::path::{Path, PathBuf};
#[allow(unused_imports)]
use std::process::Command;

use refocus_hdl::hdl::xilinx::{self, BufPll, Bufg, DcmClkgen, Obufds, Oserdes2x5, PllBase};
use refocus_hdl::reference::clock_plan;
use std::collections::{BTreeMap, BTreeSet};

/// Yosys's Xilinx library directory (`yosys-config --datdir`/xilinx, or the usual
/// Debian path).
fn yosys_xilinx_dir() -> Option<PathBuf> {
    if let Ok(o) = Command::new("yosys-config").arg("--datdir").output() {
        let d = PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()).join("xilinx");
        if d.join("cells_xtra.v").exists() {
            return Some(d);
        }
    }
    ["/usr/share/yosys/xilinx", "/usr/local/share/yosys/xilinx"]
        .iter()
        .map(PathBuf::from)
        .find(|d| d.join("cells_xtra.v").exists())
}

/// Ports and parameters of every module in a Verilog library file.
fn parse_library(text: &str) -> BTreeMap<String, (BTreeSet<String>, BTreeSet<String>)> {
    // drop attributes and ranges
    let mut t = String::new();
    let mut depth_attr = false;
    let mut depth_range = 0;
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if !depth_attr && b[i] == b'(' && b.get(i + 1) == Some(&b'*') {
            depth_attr = true;
            i += 2;
            continue;
        }
        if depth_attr && b[i] == b'*' && b.get(i + 1) == Some(&b')') {
            depth_attr = false;
            i += 2;
            continue;
        }
        if !depth_attr {
            if b[i] == b'[' {
                depth_range += 1;
            } else if b[i] == b']' {
                depth_range -= 1;
            } else if depth_range == 0 {
                t.push(b[i] as char);
            }
        }
        i += 1;
    }
    let mut lib = BTreeMap::new();
    for chunk in t.split("endmodule") {
        let Some(pos) = chunk.find("module ") else {
            continue;
        };
        let body = &chunk[pos + 7..];
        let toks: Vec<&str> = body
            .split(|c: char| {
                !(c.is_alphanumeric() || c == '_' || c == '=' || c == ';' || c == ',' || c == ')')
            })
            .flat_map(|w| {
                // split punctuation into own tokens
                let mut v = vec![];
                let mut start = 0;
                for (j, ch) in w.char_indices() {
                    if "=;,)".contains(ch) {
                        if j > start {
                            v.push(&w[start..j]);
                        }
                        v.push(&w[j..j + 1]);
                        start = j + 1;
                    }
                }
                if start < w.len() {
                    v.push(&w[start..]);
                }
                v
            })
            .filter(|w| !w.is_empty())
            .collect();
        let name = toks[0].to_string();
        let (mut ports, mut params) = (BTreeSet::new(), BTreeSet::new());
        let skip = [
            "wire", "reg", "signed", "integer", "real", "time", "realtime",
        ];
        let mut k = 1;
        while k < toks.len() {
            match toks[k] {
                "input" | "output" | "inout" => {
                    k += 1;
                    while k < toks.len() && ![";", ")"].contains(&toks[k]) {
                        let w = toks[k];
                        if ["input", "output", "inout"].contains(&w) {
                            break;
                        }
                        if w != "," && !skip.contains(&w) {
                            ports.insert(w.to_string());
                        }
                        k += 1;
                    }
                }
                "parameter" => {
                    k += 1;
                    while k < toks.len() && skip.contains(&toks[k]) {
                        k += 1;
                    }
                    if k < toks.len() {
                        params.insert(toks[k].to_string());
                    }
                    k += 1;
                }
                _ => k += 1,
            }
        }
        lib.insert(name, (ports, params));
    }
    lib
}

/// Primitive instantiations in wrapper code: (primitive, parameters, ports).
fn parse_instances(
    code: &str,
    known: &BTreeSet<String>,
) -> Vec<(String, Vec<String>, Vec<String>)> {
    let dotted = |s: &str| -> Vec<String> {
        let mut v = vec![];
        let b: Vec<char> = s.chars().collect();
        for i in 0..b.len() {
            if b[i] == '.' && i + 1 < b.len() && (b[i + 1].is_alphabetic() || b[i + 1] == '_') {
                let name: String = b[i + 1..]
                    .iter()
                    .take_while(|c| c.is_alphanumeric() || **c == '_')
                    .collect();
                let rest: String = b[i + 1 + name.len()..].iter().collect();
                if rest.trim_start().starts_with('(') {
                    v.push(name);
                }
            }
        }
        v
    };
    let mut out = vec![];
    for stmt in code.split(';') {
        let s = stmt
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        let s = s.trim();
        let prim: String = s
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if !known.contains(&prim) {
            continue;
        }
        let rest = s[prim.len()..].trim_start();
        let (params, ports) = if let Some(r) = rest.strip_prefix('#') {
            // matching parenthesis of the parameter list
            let mut depth = 0;
            let mut end = 0;
            for (j, ch) in r.char_indices() {
                if ch == '(' {
                    depth += 1;
                } else if ch == ')' {
                    depth -= 1;
                    if depth == 0 {
                        end = j;
                        break;
                    }
                }
            }
            (dotted(&r[..end]), dotted(&r[end..]))
        } else {
            (vec![], dotted(rest))
        };
        out.push((prim, params, ports));
    }
    out
}

fn wrapper_samples() -> Vec<(&'static str, String)> {
    let plan = clock_plan::plan(100.0, 74.25, &clock_plan::SPARTAN6_M3).unwrap();
    let (m, d) = plan.dcm.unwrap();
    let code = |v: Verilog| xilinx::wrapper_code(&v).expect("a Verilog::Wrapper");
    vec![
        ("BUFG", code(Bufg::default().hdl())),
        ("OBUFDS", code(Obufds::default().hdl())),
        ("BUFPLL", code(BufPll::new(5).hdl())),
        ("OSERDES2", code(Oserdes2x5::default().hdl())),
        ("PLL_BASE", code(PllBase::new(&plan).hdl())),
        ("DCM_CLKGEN", code(DcmClkgen::new(m, d, 100.0).hdl())),
    ]
}

#[test]
fn primitive_wrappers_use_yosys_port_and_parameter_names() {
    let Some(dir) = yosys_xilinx_dir() else {
        if require_tools() {
            panic!("Yosys Xilinx library (cells_xtra.v) not found and REFOCUS_REQUIRE_TOOLS=1");
        }
        eprintln!("SKIP: cells_xtra.v not found");
        return;
    };
    let mut lib = parse_library(&std::fs::read_to_string(dir.join("cells_xtra.v")).unwrap());
    lib.extend(parse_library(
        &std::fs::read_to_string(dir.join("cells_sim.v")).unwrap(),
    ));
    assert!(lib["OSERDES2"].0.contains("SHIFTIN3") && lib["PLL_BASE"].1.contains("CLKFBOUT_MULT"));
    let known: BTreeSet<String> = lib.keys().cloned().collect();
    for (prim, code) in wrapper_samples() {
        let inst = parse_instances(&code, &known);
        assert!(
            !inst.is_empty() && inst.iter().all(|i| i.0 == prim),
            "{prim}: {code}"
        );
        for (p, params, ports) in inst {
            let (lports, lparams) = &lib[&p];
            for x in &ports {
                assert!(lports.contains(x), "{p} has no port {x} (has {lports:?})");
            }
            for x in &params {
                assert!(
                    lparams.contains(x),
                    "{p} has no parameter {x} (has {lparams:?})"
                );
            }
            // every output and input of the primitive is connected (possibly empty)
            let missing: Vec<_> = lports.iter().filter(|x| !ports.contains(x)).collect();
            assert!(missing.is_empty(), "{p}: unconnected ports {missing:?}");
        }
    }
}

#[test]
fn primitive_wrappers_elaborate_in_yosys_against_cells_xtra() {
    if !have("yosys") {
        return;
    }
    let work = work_dir("prims_yosys");
    for (prim, code) in wrapper_samples() {
        // a module with the wrapper's nets as ports, the way rust-hdl emits it
        let nets = [
            "i",
            "o",
            "ob",
            "pllin",
            "gclk",
            "locked",
            "ioclk",
            "serdesstrobe",
            "lock",
            "divclk",
            "ioce",
            "rst",
            "oq",
            "clkin",
            "clkout0",
            "clkout1",
            "clkout2",
            "clkfx",
        ];
        let used: Vec<&str> = nets
            .iter()
            .copied()
            .filter(|n| code.contains(&format!("({n})")) || code.contains(&format!("({n}[")))
            .collect();
        let decl: String = used
            .iter()
            .map(|n| format!("  inout wire {n};\n"))
            .collect();
        let d = if code.contains("(d[") {
            "  input wire [4:0] d;\n"
        } else {
            ""
        };
        let ports: Vec<&str> = used
            .iter()
            .copied()
            .chain(if d.is_empty() { None } else { Some("d") })
            .collect();
        let v = format!(
            "module wrap_{prim}({});\n{decl}{d}{code}\nendmodule\n",
            ports.join(", ")
        );
        let f = work.join(format!("wrap_{prim}.v"));
        std::fs::write(&f, v).unwrap();
        let log = run(Command::new("yosys").arg("-q").arg("-p").arg(format!(
            "read_verilog -lib +/xilinx/cells_xtra.v +/xilinx/cells_sim.v; read_verilog {}; hierarchy -check -top wrap_{prim}",
            f.display()
        )));
        assert!(!log.contains("ERROR"), "{prim}: {log}");
    }
}
