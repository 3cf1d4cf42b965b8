//! A board's UCF: the pin, IO-standard and clock-period lines that rust-hdl's
//! `generate_ucf` makes from the top level's signal constraints (from the board's
//! pin table), inside an askama template (`templates/atlys.ucf`) adding what they
//! cannot express, from the board data too: its `CONFIG` lines, timing ignores on
//! the asynchronous inputs, a header.

use crate::boards::BoardConfig;
use askama::Template;

#[derive(Template)]
#[template(path = "atlys.ucf", escape = "none")]
struct UcfTemplate<'a> {
    header: &'a str,
    top: &'a str,
    config_lines: &'a [&'a str],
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

/// The UCF text for a top whose rust-hdl constraint lines are `raw`
/// (deterministic: same configuration, same bytes).
pub fn board_ucf(cfg: &BoardConfig, raw: &str, top_name: &str, header: &str) -> String {
    let lines: Vec<String> = raw
        .split(";\n")
        .map(|l| l.trim().trim_end_matches(';'))
        .filter(|l| !l.is_empty())
        .map(quote_net)
        .collect();
    let t = UcfTemplate {
        header,
        top: top_name,
        config_lines: cfg.board.config_lines,
        lines,
        async_inputs: cfg.board.async_nets(),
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
