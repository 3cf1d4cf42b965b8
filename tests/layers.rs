//! The crate's layers (docs/src/architecture.md), enforced: a module may name
//! (`crate::X`, in a `use` or inline, `use crate::{a, b}` included) only
//! modules of lower layers, and of its own layer only where [`SAME_LAYER`]
//! allows it. Every `.rs` under `src/` is read; a failure names file, line and
//! both modules.

use std::path::{Path, PathBuf};

/// Bottom to top. Root items count as their module's (`crate::Result` is
/// `error`'s, the `outln!` macro `output`'s).
const LAYERS: &[&[&str]] = &[
    &["error", "Error", "Result", "output", "outln", "device"],
    &["reference"],
    &["imageio", "calib", "scene"],
    &["hdl"],
    &["boards"],
    &["gen"],
    &["sim"],
    &["analysis"],
    &["cli"],
];

/// Imports within one layer that are allowed (from, to).
const SAME_LAYER: &[(&str, &str)] = &[
    ("output", "error"),
    ("output", "Error"),
    ("output", "Result"),
    ("device", "error"),
    ("device", "Error"),
    ("device", "Result"),
    ("calib", "imageio"),
    ("scene", "imageio"),
    ("scene", "calib"),
];

fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// One import that breaks the layering: file, line, from, to.
#[derive(Debug, PartialEq)]
struct Violation {
    file: String,
    line: usize,
    from: String,
    to: String,
}

/// The modules `text` names after each `crate::`, with the line of each
/// (`crate::{a, b::c}` names `a` and `b`). Comment lines are skipped.
fn crate_paths(text: &str) -> Vec<(usize, String)> {
    // Blank out comment lines so offsets still map to lines.
    let code: String = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("//") {
                " ".repeat(l.len())
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let line_of = |at: usize| code[..at].matches('\n').count() + 1;
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = vec![];
    for (at, _) in code.match_indices("crate::") {
        let before = code[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue; // `foo_crate::` is another path
        }
        let rest = code[at + "crate::".len()..].trim_start();
        if let Some(group) = rest.strip_prefix('{') {
            // top-level items of the group, up to its closing brace
            let (mut depth, mut item_start) = (0usize, true);
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && !c.is_whitespace() => {
                        item_start = false;
                        let name = ident(&group[i..]);
                        if !name.is_empty() {
                            out.push((line_of(at), name));
                        }
                    }
                    _ => {}
                }
            }
        } else {
            let name = ident(rest);
            if !name.is_empty() {
                out.push((line_of(at), name));
            }
        }
    }
    out
}

/// The violations in one file of top module `from` (`file` names it).
fn check_file(file: &str, from: &str, text: &str) -> Vec<Violation> {
    let Some(own) = layer(from) else {
        return vec![Violation {
            file: file.into(),
            line: 0,
            from: from.into(),
            to: "(module in no layer: add it to LAYERS)".into(),
        }];
    };
    crate_paths(text)
        .into_iter()
        .filter(|(_, to)| to != from && to != "self")
        .filter_map(|(line, to)| {
            let bad = match layer(&to) {
                None => true,
                Some(l) => l > own || (l == own && !SAME_LAYER.contains(&(from, to.as_str()))),
            };
            bad.then(|| Violation {
                file: file.into(),
                line,
                from: from.into(),
                to,
            })
        })
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_module_imports_a_higher_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![];
    rust_files(&src, &mut files);
    assert!(files.len() > 100, "only {} files under src/", files.len());
    let mut bad = vec![];
    for p in &files {
        let rel = p.strip_prefix(&src).unwrap();
        let from = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if from == "lib" || from == "main" {
            continue; // the root and the binary see everything
        }
        let text = std::fs::read_to_string(p).unwrap();
        bad.extend(check_file(&format!("src/{}", rel.display()), &from, &text));
    }
    let lines: Vec<String> = bad
        .iter()
        .map(|v| {
            format!(
                "{}:{}: {} imports {} (a higher layer)",
                v.file, v.line, v.from, v.to
            )
        })
        .collect();
    assert!(lines.is_empty(), "upward imports:\n{}", lines.join("\n"));
}

#[test]
fn the_checker_catches_upward_imports() {
    let text = "//! see crate::cli for the flags\n\
                use crate::error::Result;\n\
                use crate::{reference::Frame, hdl::core::{self, CoreConfig}};\n\
                fn f() -> crate::Result<()> {\n\
                    crate::sim::tools::available(\"x\");\n\
                    Ok(())\n\
                }\n\
                use crate::{\n    imageio,\n    cli::args,\n};\n";
    let v = check_file("src/reference/x.rs", "reference", text);
    let got: Vec<(usize, &str)> = v.iter().map(|v| (v.line, v.to.as_str())).collect();
    // the comment is skipped; error and reference itself are allowed
    assert_eq!(
        got,
        vec![(3, "hdl"), (5, "sim"), (8, "imageio"), (8, "cli")]
    );
    // same layer: listed pairs only
    assert!(check_file("src/scene/a.rs", "scene", "use crate::calib::Grid;").is_empty());
    assert_eq!(
        check_file("src/calib/a.rs", "calib", "use crate::scene::Scene;").len(),
        1
    );
    // a module outside the table is refused, and so is a file of one
    assert_eq!(
        check_file("src/hdl/a.rs", "hdl", "crate::nowhere::X").len(),
        1
    );
    assert_eq!(check_file("src/new/a.rs", "new", "").len(), 1);
    // lower layers are fine
    assert!(check_file("src/cli/a.rs", "cli", "use crate::{sim, gen::Generated};").is_empty());
}
