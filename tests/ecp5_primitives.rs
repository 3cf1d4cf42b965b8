//! The ECP5 primitives against Yosys's own ECP5 declarations (`+/ecp5/cells_bb.v`):
//! - our Verilog simulation models (`testbench/primitives/EHXPLLL.v`, `ODDRX1F.v`)
//!   have exactly Yosys's ports (name, direction, width) and parameters (read by
//!   Yosys itself, `write_json`);
//! - every RustHDL wrapper (`hdl::ecp5`) connects every port of its primitive, and
//!   the exported `refocus_ulx3s` elaborates against the library with
//!   `hierarchy -check` (which rejects an unknown port or parameter, shown below on
//!   a made-up instance).

use refocus_hdl::boards::{ulx3s, BoardConfig};
use refocus_hdl::hdl::ecp5::{Ehxplll, Oddrx1f};
use refocus_hdl::hdl::xilinx::wrapper_code;
use refocus_hdl::sim::tools;
use rust_hdl::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

type Ports = BTreeMap<String, (String, usize)>;

fn work_dir(name: &str) -> PathBuf {
    tools::scratch(Path::new(env!("CARGO_TARGET_TMPDIR")).join(name)).unwrap()
}

/// Runs Yosys; `Err(log)` when it fails.
fn yosys(dir: &Path, script: &str) -> Result<String, String> {
    let o = Command::new("yosys")
        .args(["-q", "-p", script])
        .current_dir(dir)
        .output()
        .unwrap();
    let log = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    if o.status.success() {
        Ok(log)
    } else {
        Err(log)
    }
}

/// Ports and parameter names of module `m` of a file read with `read_verilog -lib`.
fn interface(dir: &Path, file: &str, m: &str) -> (Ports, Vec<String>) {
    let json = dir.join(format!("{m}_{}.json", file.len()));
    yosys(
        dir,
        &format!("read_verilog -lib {file}; write_json {}", json.display()),
    )
    .unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let module = &v["modules"][m];
    assert!(module.is_object(), "{file} has no module {m}");
    let ports = module["ports"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(k, p)| {
            (
                k.clone(),
                (
                    p["direction"].as_str().unwrap().to_string(),
                    p["bits"].as_array().unwrap().len(),
                ),
            )
        })
        .collect();
    let mut params: Vec<String> = module["parameter_default_values"]
        .as_object()
        .map(|o| o.keys().cloned().collect())
        .unwrap_or_default();
    params.sort();
    (ports, params)
}

const PRIMS: &[&str] = &["EHXPLLL", "ODDRX1F"];

#[test]
fn simulation_models_have_yosys_ports_and_parameters() {
    if !tools::require("yosys").unwrap() {
        return;
    }
    let dir = work_dir("ecp5_models");
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("testbench/primitives");
    for p in PRIMS {
        let lib = interface(&dir, "+/ecp5/cells_bb.v", p);
        let ours = interface(
            &dir,
            &models.join(format!("{p}.v")).display().to_string(),
            p,
        );
        assert!(!lib.0.is_empty(), "{p}: no ports in cells_bb.v");
        assert_eq!(ours.0, lib.0, "{p}: ports differ from Yosys's");
        assert_eq!(ours.1, lib.1, "{p}: parameters differ from Yosys's");
    }
}

/// `.NAME(` port names of the instance of `prim` in a wrapper's code.
fn connected(code: &str, prim: &str) -> Vec<String> {
    let start = code
        .find(&format!("{prim} "))
        .unwrap_or_else(|| panic!("no {prim} in {code}"));
    let body = &code[start..];
    // after the parameter list: the instance name, then its port list
    let ports_at = body.find(") ").map(|i| i + 1).unwrap_or(0);
    let body = &body[ports_at..body.find(';').unwrap()];
    let mut v: Vec<String> = body
        .split('.')
        .skip(1)
        .filter_map(|s| s.split('(').next())
        .map(|s| s.trim().to_string())
        .collect();
    v.sort();
    v
}

#[test]
fn wrappers_connect_every_port_and_the_top_elaborates() {
    if !tools::require("yosys").unwrap() {
        return;
    }
    let dir = work_dir("ecp5_wrappers");
    let plan = refocus_hdl::reference::ecp5_pll::plan(25.0, 74.25, &refocus_hdl::device::ECP5_PLL)
        .unwrap();
    for (prim, code) in [
        ("EHXPLLL", wrapper_code(&Ehxplll::new(&plan).hdl()).unwrap()),
        ("ODDRX1F", wrapper_code(&Oddrx1f::default().hdl()).unwrap()),
    ] {
        let (ports, _) = interface(&dir, "+/ecp5/cells_bb.v", prim);
        let want: Vec<String> = ports.keys().cloned().collect();
        assert_eq!(connected(&code, prim), want, "{prim}: {code}");
    }
    // the whole top, with every wrapper as it is used
    let cfg = BoardConfig::tiny()
        .unwrap()
        .on_board(ulx3s::default_board())
        .unwrap();
    std::fs::write(
        dir.join("top.v"),
        refocus_hdl::gen::ulx3s::top_verilog_with(&cfg, "test").unwrap(),
    )
    .unwrap();
    yosys(
        &dir,
        "read_verilog -lib +/ecp5/cells_bb.v; read_verilog top.v; hierarchy -check -top refocus_ulx3s",
    )
    .unwrap();
    // the check can fail: a misspelt port and an unknown parameter
    std::fs::write(
        dir.join("bad.v"),
        "module t(input wire a, output wire q);\n\
         ODDRX1F #(.GSR(\"DISABLED\")) o (.SCLK(a), .RST(1'b0), .D0(a), .D2(a), .Q(q));\nendmodule\n",
    )
    .unwrap();
    let e = yosys(
        &dir,
        "read_verilog -lib +/ecp5/cells_bb.v; read_verilog bad.v; hierarchy -check -top t",
    )
    .unwrap_err();
    assert!(e.contains("does not have a port named 'D2'"), "{e}");
}
