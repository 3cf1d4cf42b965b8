//! The documentation checks itself: every relative link and image in README.md
//! and the book (`docs/src/*.md`) points at a file of the repository (and a
//! `#anchor` at a heading there), every repository path named in backticks
//! exists, the README stays a front page (≤ 250 lines), `SUMMARY.md` lists every
//! chapter, nothing points outside the repository, and with `mdbook` installed
//! (required under `REFOCUS_REQUIRE_TOOLS=1`, as in CI) the book builds.

use std::collections::BTreeSet;
use std::path::{Component, Path, PathBuf};
use std::process::Command;

const README_MAX_LINES: usize = 250;

/// Top-level folders whose paths the text may name in backticks (checked to exist).
const REPO_DIRS: &[&str] = &[
    "src/",
    "tests/",
    "benches/",
    "examples/",
    "docs/",
    "hdl_out/",
    "constraints/",
    "testbench/",
    "templates/",
    "data/",
    ".ci/",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every Markdown file of the book, relative to the root.
fn doc_files(root: &Path) -> Vec<PathBuf> {
    let mut v = vec![PathBuf::from("README.md")];
    let src = root.join("docs/src");
    let mut stack = vec![src.clone()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "md") {
                v.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    v.sort();
    v
}

/// The text with fenced code blocks blanked (line numbers kept): links and
/// paths inside examples are not links.
fn without_fences(text: &str) -> Vec<String> {
    let mut fenced = false;
    text.lines()
        .map(|l| {
            if l.trim_start().starts_with("```") {
                fenced = !fenced;
                String::new()
            } else if fenced
                || (l.starts_with("    ") && !l.trim_start().starts_with(['-', '*', '|']))
            {
                // fenced, or an indented code block line
                String::new()
            } else {
                l.to_string()
            }
        })
        .collect()
}

/// The text outside fenced code as `(line, is_code, piece)` runs split at
/// backticks; a code span may continue onto the next line of its paragraph.
fn segments(text: &str) -> Vec<(usize, bool, String)> {
    let mut out = vec![];
    let mut code = false;
    for (n, line) in without_fences(text).iter().enumerate() {
        if line.trim().is_empty() {
            code = false; // a paragraph ends: no span runs past it
            continue;
        }
        for (i, piece) in line.split('`').enumerate() {
            if i > 0 {
                code = !code;
            }
            out.push((n + 1, code, piece.to_string()));
        }
    }
    out
}

/// Every inline link or image target `](target)` outside code, with its line.
fn links(text: &str) -> Vec<(usize, String)> {
    let mut out = vec![];
    for (n, code, piece) in segments(text) {
        if code {
            continue;
        }
        let mut rest = piece.as_str();
        while let Some(i) = rest.find("](") {
            rest = &rest[i + 2..];
            let end = rest.find(')').unwrap_or(rest.len());
            let target = rest[..end].split_whitespace().next().unwrap_or("");
            out.push((n, target.to_string()));
            rest = &rest[end..];
        }
    }
    out
}

/// mdBook's (and GitHub's) id of a heading: lower case, spaces to `-`, only
/// alphanumerics, `-` and `_` kept; markup stripped first.
fn heading_id(heading: &str) -> String {
    let mut t = String::new();
    // [text](url) → text
    let mut rest = heading;
    while let Some(i) = rest.find('[') {
        t.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        match (after.find("]("), after.find(')')) {
            (Some(j), Some(k)) if j < k => {
                t.push_str(&after[..j]);
                rest = &after[k + 1..];
            }
            _ => {
                t.push('[');
                rest = after;
            }
        }
    }
    t.push_str(rest);
    t.chars()
        .filter(|&c| c != '`' && c != '*')
        .filter_map(|c| {
            if c.is_alphanumeric() || c == '_' || c == '-' {
                Some(c.to_lowercase().next().unwrap_or(c))
            } else if c.is_whitespace() {
                Some('-')
            } else {
                None
            }
        })
        .collect()
}

/// The ids of every heading of a Markdown text (repeats get `-1`, `-2`, …).
fn heading_ids(text: &str) -> BTreeSet<String> {
    let mut ids = BTreeSet::new();
    for line in without_fences(text) {
        let t = line.trim_start();
        if t.starts_with('#') {
            let h = t.trim_start_matches('#');
            if h.starts_with(' ') {
                let base = heading_id(h.trim());
                let mut id = base.clone();
                let mut k = 1;
                while ids.contains(&id) {
                    id = format!("{base}-{k}");
                    k += 1;
                }
                ids.insert(id);
            }
        }
    }
    ids
}

/// `a/b/../c` → `a/c`; `None` if it climbs above the root.
fn normalise(p: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    Some(out)
}

/// Every broken relative link of `files` (paths relative to `root`), as
/// `file:line: target: why`.
fn broken_links(root: &Path, files: &[PathBuf]) -> Vec<String> {
    let mut errs = vec![];
    for f in files {
        let text = std::fs::read_to_string(root.join(f)).unwrap_or_default();
        let dir = f.parent().unwrap_or(Path::new(""));
        for (line, target) in links(&text) {
            let at = format!("{}:{line}: {target}", f.display());
            if target.is_empty() {
                errs.push(format!("{at}: empty link"));
                continue;
            }
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            let (path, anchor) = match target.split_once('#') {
                Some((p, a)) => (p, Some(a)),
                None => (target.as_str(), None),
            };
            let file = if path.is_empty() {
                f.clone()
            } else {
                match normalise(&dir.join(path)) {
                    Some(p) => p,
                    None => {
                        errs.push(format!("{at}: leaves the repository"));
                        continue;
                    }
                }
            };
            let full = root.join(&file);
            if !full.exists() {
                errs.push(format!("{at}: no such file {}", file.display()));
                continue;
            }
            // mdBook turns a page's `x.md` link into `x.html`, which exists
            // only for the book's own chapters.
            let md = file.extension().is_some_and(|x| x == "md");
            if md && f.starts_with("docs/src") && !file.starts_with("docs/src") {
                errs.push(format!(
                    "{at}: a book page cannot link a Markdown file outside docs/src"
                ));
                continue;
            }
            if let Some(a) = anchor {
                if file.extension().is_some_and(|x| x == "md") {
                    let ids = heading_ids(&std::fs::read_to_string(&full).unwrap_or_default());
                    if !ids.contains(a) {
                        errs.push(format!("{at}: no heading #{a} in {}", file.display()));
                    }
                }
            }
        }
    }
    errs
}

/// Every repository path named in backticks (`src/…`, `tests/…`, …) that does
/// not exist, as `file:line: path`. Globs and elisions are not paths.
fn missing_named_paths(root: &Path, files: &[PathBuf]) -> Vec<String> {
    let mut errs = vec![];
    for f in files {
        let text = std::fs::read_to_string(root.join(f)).unwrap_or_default();
        for (n, code, piece) in segments(&text) {
            let p = piece.trim();
            if !code
                || !REPO_DIRS.iter().any(|d| p.starts_with(d))
                || p.contains(|c: char| c.is_whitespace() || "*…{}<>|$".contains(c))
            {
                continue;
            }
            if !root.join(p).exists() {
                errs.push(format!("{}:{n}: {p}", f.display()));
            }
        }
    }
    errs
}

/// Chapter files of `docs/src` that `SUMMARY.md` does not link.
fn unlisted_chapters(root: &Path, files: &[PathBuf]) -> Vec<String> {
    let summary_path = Path::new("docs/src/SUMMARY.md");
    let summary = std::fs::read_to_string(root.join(summary_path)).unwrap_or_default();
    let listed: BTreeSet<PathBuf> = links(&summary)
        .into_iter()
        .filter_map(|(_, t)| normalise(&Path::new("docs/src").join(t.split('#').next()?)))
        .collect();
    files
        .iter()
        .filter(|f| f.starts_with("docs/src") && f.as_path() != summary_path)
        .filter(|f| !listed.contains(*f))
        .map(|f| f.display().to_string())
        .collect()
}

/// Lines of the text files under `dirs` that point at the folder beside the
/// repository the project once leaned on (the repository must stand alone).
fn outside_references(root: &Path, dirs: &[&str]) -> Vec<String> {
    // Spelled in two halves so that this file does not match itself.
    let needle = format!("{}/", ["sha", "red"].concat());
    let mut errs = vec![];
    let mut stack: Vec<PathBuf> = dirs.iter().map(|d| root.join(d)).collect();
    while let Some(p) = stack.pop() {
        if p.is_dir() {
            for e in std::fs::read_dir(&p).into_iter().flatten().flatten() {
                stack.push(e.path());
            }
            continue;
        }
        let Ok(text) = std::fs::read_to_string(&p) else {
            continue; // binary
        };
        for (n, line) in text.lines().enumerate() {
            if line.contains(&needle) {
                let rel = p.strip_prefix(root).unwrap_or(&p);
                errs.push(format!("{}:{}: {}", rel.display(), n + 1, line.trim()));
            }
        }
    }
    errs.sort();
    errs
}

fn report(what: &str, errs: &[String]) {
    assert!(errs.is_empty(), "{what}:\n  {}", errs.join("\n  "));
}

#[test]
fn links_and_images_resolve() {
    let r = root();
    report("broken links", &broken_links(&r, &doc_files(&r)));
}

#[test]
fn named_paths_exist() {
    let r = root();
    report(
        "paths named in the docs that do not exist",
        &missing_named_paths(&r, &doc_files(&r)),
    );
}

#[test]
fn readme_is_a_front_page() {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let n = text.lines().count();
    assert!(n <= README_MAX_LINES, "README.md has {n} lines, more than {README_MAX_LINES}: move text into the book (docs/src/)");
}

#[test]
fn summary_lists_every_chapter() {
    let r = root();
    report(
        "chapters missing from docs/src/SUMMARY.md",
        &unlisted_chapters(&r, &doc_files(&r)),
    );
}

#[test]
fn nothing_points_outside_the_repository() {
    let dirs = [
        "README.md",
        "docs",
        "src",
        "tests",
        "benches",
        "examples",
        "templates",
        ".ci",
        "Cargo.toml",
    ];
    report(
        "references outside the repository",
        &outside_references(&root(), &dirs),
    );
}

#[test]
fn the_book_builds() {
    let required = std::env::var("REFOCUS_REQUIRE_TOOLS").as_deref() == Ok("1");
    if Command::new("mdbook").arg("--version").output().is_err() {
        assert!(
            !required,
            "mdbook is required (REFOCUS_REQUIRE_TOOLS=1) but not installed"
        );
        eprintln!("mdbook not installed: the book is not built (the link checks still ran)");
        return;
    }
    let out = scratch("book");
    let status = Command::new("mdbook")
        .arg("build")
        .arg(root().join("docs"))
        .arg("--dest-dir")
        .arg(&out)
        .output()
        .expect("mdbook runs");
    let built = out.join("index.html").exists();
    let _ = std::fs::remove_dir_all(&out);
    let log = String::from_utf8_lossy(&status.stderr);
    assert!(
        status.status.success() && built,
        "mdbook build docs failed:\n{log}"
    );
    // A warning (an unclosed HTML tag, say) is a page that renders wrong.
    let warnings: Vec<&str> = log.lines().filter(|l| l.contains("WARN")).collect();
    assert!(
        warnings.is_empty(),
        "mdbook build docs warned:\n{}",
        warnings.join("\n")
    );
}

/// A fresh directory under the system's temp dir.
fn scratch(what: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let d = std::env::temp_dir().join(format!(
        "refocus-docs-{what}-{}-{nanos}",
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The checkers on a made-up repository: each must catch its fault.
#[test]
fn the_checkers_catch_broken_docs() {
    let r = scratch("fake");
    let w = |p: &str, t: &str| {
        let f = r.join(p);
        std::fs::create_dir_all(f.parent().unwrap()).unwrap();
        std::fs::write(f, t).unwrap();
    };
    w(
        "README.md",
        "# Front\n[ok](docs/src/a.md#the-first-part) [gone](docs/src/missing.md)\n\
         ![pic](docs/none.png) `src/lib.rs` `src/nowhere.rs` `src/*.rs`\n\
         ```\n[in a fence](nothing.md)\n```\n`[in code](nothing.md)`\n\
         `a span that runs\non [in code](nothing.md)` and [after it](docs/src/gone.md)\n",
    );
    w("docs/src/SUMMARY.md", "# Summary\n- [A](a.md)\n");
    w(
        "docs/src/a.md",
        "# The first part\n## `generate`: options\n[bad anchor](#no-such) [good](#generate-options)\n\
         [up and out](../../../x.md) [web](https://example.org/) [back](../../README.md#front)\n",
    );
    w("docs/src/orphan.md", "# Not in the summary\n");
    w(
        "src/lib.rs",
        &format!("// see ../{}/SPEC.md\n", ["sha", "red"].concat()),
    );
    let files = doc_files(&r);
    let links = broken_links(&r, &files);
    let has = |errs: &[String], s: &str| errs.iter().any(|e| e.contains(s));
    assert!(
        has(&links, "README.md:2: docs/src/missing.md: no such file"),
        "{links:?}"
    );
    assert!(
        has(&links, "README.md:3: docs/none.png: no such file"),
        "{links:?}"
    );
    assert!(has(&links, "a.md:3: #no-such: no heading"), "{links:?}");
    assert!(has(&links, "leaves the repository"), "{links:?}");
    assert!(!has(&links, "nothing.md"), "code is not a link: {links:?}");
    assert!(!has(&links, "#generate-options"), "{links:?}");
    assert!(!has(&links, "the-first-part"), "{links:?}");
    assert!(
        has(&links, "a.md:4: ../../README.md#front: a book page cannot"),
        "{links:?}"
    );
    assert!(has(&links, "README.md:9: docs/src/gone.md"), "{links:?}");
    assert_eq!(links.len(), 6, "{links:?}");
    let paths = missing_named_paths(&r, &files);
    assert_eq!(paths, vec!["README.md:3: src/nowhere.rs".to_string()]);
    assert_eq!(
        unlisted_chapters(&r, &files),
        vec!["docs/src/orphan.md".to_string()]
    );
    let out = outside_references(&r, &["src", "README.md"]);
    assert_eq!(out.len(), 1, "{out:?}");
    assert!(out[0].starts_with("src/lib.rs:1:"));
    assert_eq!(
        heading_id("Focal stack and all-in-focus (§11)"),
        "focal-stack-and-all-in-focus-11"
    );
    assert_eq!(
        heading_id("The `refocus_core` [ports](x.md)"),
        "the-refocus_core-ports"
    );
    let _ = std::fs::remove_dir_all(&r);
}
