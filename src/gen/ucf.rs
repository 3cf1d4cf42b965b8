//! `constraints/atlys.ucf`: the pin, IO-standard and clock-period lines that
//! rust-hdl's `generate_ucf` makes from the top level's signal constraints, inside
//! an askama template (`templates/atlys.ucf`) adding what they cannot express:
//! `CONFIG VCCAUX`, timing ignores on the asynchronous inputs, a header.

use crate::hdl::atlys::{AtlysConfig, RefocusAtlys};
use askama::Template;
use rust_hdl::fpga::toolchains::ise::generate_ucf;

#[derive(Template)]
#[template(path = "atlys.ucf", escape = "none")]
struct UcfTemplate<'a> {
    header: &'a str,
    top: &'a str,
    lines: Vec<String>,
    async_inputs: Vec<String>,
    pixel_mhz: String,
    serial_mhz: String,
    ppm: String,
}

/// Converts rust-hdl's `NET name<i> ...` to UCF's quoted `NET "name<i>" ...`.
fn quote_net(line: &str) -> String {
    let line = line.trim();
    if let Some(rest) = line.strip_prefix("NET ") {
        let (name, tail) = rest.split_once(' ').unwrap_or((rest, ""));
        format!("NET \"{name}\" {tail}").trim_end().to_string()
    } else {
        line.to_string()
    }
}

/// The UCF text for `top` (deterministic: same configuration, same bytes).
pub fn atlys_ucf(top: &RefocusAtlys, cfg: &AtlysConfig, top_name: &str, header: &str) -> String {
    let raw = generate_ucf(top);
    let lines: Vec<String> = raw
        .split(";\n")
        .map(|l| l.trim().trim_end_matches(';'))
        .filter(|l| !l.is_empty())
        .map(quote_net)
        .collect();
    let t = UcfTemplate {
        header,
        top: top_name,
        lines,
        async_inputs: (0..4).map(|i| format!("sw<{i}>")).collect(),
        pixel_mhz: format!("{:.6}", cfg.clock.pixel_mhz()),
        serial_mhz: format!("{:.6}", cfg.clock.serial_mhz()),
        ppm: format!("{:+.3}", cfg.clock.ppm()),
    };
    t.render().expect("UCF template renders")
}

/// NET names (without bit index) a UCF text constrains.
pub fn ucf_nets(ucf: &str) -> Vec<String> {
    let mut v: Vec<String> = ucf
        .lines()
        .filter_map(|l| l.trim().strip_prefix("NET "))
        .map(|r| {
            let n = r.trim_start().trim_start_matches('"');
            let end = n.find(['"', ' ', '<']).unwrap_or(n.len());
            n[..end].to_string()
        })
        .collect();
    v.sort();
    v.dedup();
    v
}
