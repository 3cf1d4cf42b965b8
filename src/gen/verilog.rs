//! Verilog export: rust-hdl's generator, made fit for an ISE project.
//!
//! rust-hdl names the top `top` and every instance's module `top$path$to$child`,
//! one module per instance. Here the design checks become errors (not panics),
//! identical modules are merged (a design has hundreds of identical registers),
//! modules get readable unique names under the chosen top name, every `$` in an
//! identifier becomes `__` (rust-hdl's own names never contain `__`, so the
//! mapping is one-to-one), and the file gets a header and `default_nettype none`.

use crate::error::{Error, Result};
use rust_hdl::prelude::*;
use std::collections::{BTreeMap, HashMap};

/// Exports `uut` as Verilog with top module `top_name`; `header` lines are
/// written as `//` comments at the top.
pub fn export_verilog(uut: &dyn Block, top_name: &str, header: &[String]) -> Result<String> {
    check_all(uut).map_err(|e| Error::Tool(format!("rust-hdl design check failed: {e:?}")))?;
    // rust-hdl's `generate_verilog_unchecked`, for a `dyn Block` (a board's top
    // of either bus width).
    let mut defines = ModuleDefines::default();
    uut.accept("top", &mut defines);
    let raw = defines.defines();
    let body = rename_and_merge(&raw, top_name)?;
    let mut out = String::new();
    for h in header {
        if h.is_empty() {
            out.push_str("//\n");
        } else {
            out.push_str(&format!("// {h}\n"));
        }
    }
    out.push_str("`timescale 1ns / 1ps\n`default_nettype none\n\n");
    out.push_str(&body);
    out.push_str("\n`default_nettype wire\n");
    Ok(out)
}

struct Module {
    name: String,
    text: String,
}

fn split_modules(v: &str) -> Result<Vec<Module>> {
    let mut mods = Vec::new();
    let mut cur: Option<(String, String)> = None;
    for line in v.lines() {
        if let Some(rest) = line.strip_prefix("module ") {
            let name = rest.split('(').next().unwrap_or("").trim().to_string();
            cur = Some((name, String::new()));
        }
        if let Some((_, text)) = cur.as_mut() {
            text.push_str(line.trim_end());
            text.push('\n');
        }
        if line.starts_with("endmodule") {
            let (name, text) = cur
                .take()
                .ok_or_else(|| Error::Tool("unbalanced endmodule in rust-hdl output".into()))?;
            mods.push(Module { name, text });
        }
    }
    Ok(mods)
}

/// Replaces every whole-word occurrence of a module name via `map`.
fn replace_names(text: &str, map: &HashMap<String, String>) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let is_id = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'$';
    let mut i = 0;
    while i < b.len() {
        if is_id(b[i]) && (i == 0 || !is_id(b[i - 1])) {
            let mut j = i;
            while j < b.len() && is_id(b[j]) {
                j += 1;
            }
            let word = &text[i..j];
            out.push_str(map.get(word).map(String::as_str).unwrap_or(word));
            i = j;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// `$` inside identifiers becomes `__` (system tasks like `$signed` are untouched).
fn dollar_free(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / 8);
    let mut prev_id = false;
    for c in text.chars() {
        if c == '$' && prev_id {
            out.push_str("__");
            continue;
        }
        prev_id = c.is_ascii_alphanumeric() || c == '_';
        out.push(c);
    }
    out
}

fn rename_and_merge(raw: &str, top: &str) -> Result<String> {
    if raw.contains("__") {
        return Err(Error::Tool(
            "rust-hdl output already contains '__'; renaming would not be one-to-one".into(),
        ));
    }
    let mods = split_modules(raw)?;
    // Children first: deeper paths have more '$'.
    let mut order: Vec<usize> = (0..mods.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(mods[i].name.matches('$').count()));
    let mut canon: HashMap<String, String> = HashMap::new();
    let mut by_body: HashMap<String, String> = HashMap::new();
    let mut used: BTreeMap<String, usize> = BTreeMap::new();
    let mut bodies: HashMap<String, String> = HashMap::new();
    for &i in &order {
        let m = &mods[i];
        let text = replace_names(&m.text, &canon);
        let key = replace_names(&text, &HashMap::from([(m.name.clone(), "@".to_string())]));
        if let Some(existing) = by_body.get(&key) {
            canon.insert(m.name.clone(), existing.clone());
            continue;
        }
        let name = if m.name == "top" {
            top.to_string()
        } else {
            let leaf = m
                .name
                .split('$')
                .rfind(|p| !p.chars().all(|c| c.is_ascii_digit()))
                .unwrap_or("m");
            let base = format!("{top}__{leaf}");
            let n = used.entry(base.clone()).or_insert(0);
            *n += 1;
            if *n == 1 {
                base
            } else {
                format!("{base}_{n}")
            }
        };
        canon.insert(m.name.clone(), name.clone());
        by_body.insert(key, name.clone());
        bodies.insert(
            name.clone(),
            replace_names(&text, &HashMap::from([(m.name.clone(), name.clone())])),
        );
    }
    // Emit in rust-hdl's order (top first), each merged module once.
    let mut out = String::new();
    let mut emitted = std::collections::HashSet::new();
    for m in &mods {
        let name = &canon[&m.name];
        if emitted.insert(name.clone()) {
            out.push_str(&dollar_free(&bodies[name]));
            out.push('\n');
        }
    }
    Ok(out)
}

/// Removes an unused input from the top module (e.g. `shift_sel` of a
/// single-shift core) and ties it to zero inside.
pub fn drop_top_input(verilog: &str, top: &str, port: &str, width: usize) -> String {
    let mut out = String::with_capacity(verilog.len());
    let mut in_top = false;
    for line in verilog.lines() {
        let mut l = line.to_string();
        if line.starts_with(&format!("module {top}(")) {
            in_top = true;
            l = l
                .replace(&format!(",{port},"), ",")
                .replace(&format!("({port},"), "(");
        } else if in_top
            && line.trim_start().starts_with("input wire")
            && line.trim_end().ends_with(&format!(" {port};"))
        {
            l = format!("    wire [{}:0] {port} = {width}'d0;", width - 1);
        } else if line.starts_with("endmodule") {
            in_top = false;
        }
        out.push_str(&l);
        out.push('\n');
    }
    out
}
