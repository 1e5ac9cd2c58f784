//! Every implementation the user documents name exists (issue 29 item 5: "every doc sentence that
//! names an implementation points to one that runs"). A Rust path written in backticks in
//! README.md or docs/*.md (`liquid::equations::path_balance`, `Bodies::tank_roll`,
//! `check_outputs()`, `tests/liquid_load.rs`' `wrench::increment_is_full_minus_rigid`) must name
//! an item that src/, tests/ or benches/ define: its last segment a function, type, constant,
//! module, trait, enum variant or field there. docs/benchmarks.md is a measurement log that also
//! names what was removed, so it is not checked; elsewhere a name the text itself calls removed
//! ("a function since removed") is let pass.

use std::collections::BTreeSet;
use std::path::Path;

/// Identifiers that src/, tests/ and benches/ define (items, modules and test files by file
/// name, enum variants and fields).
fn defined() -> BTreeSet<String> {
    fn walk(dir: &Path, out: &mut Vec<(String, String)>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
                out.push((stem, std::fs::read_to_string(&p).unwrap()));
            }
        }
    }
    let mut files = Vec::new();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for dir in ["src", "tests", "benches"] {
        walk(&root.join(dir), &mut files);
    }
    let mut names = BTreeSet::new();
    let keywords = [
        "fn", "struct", "enum", "const", "mod", "type", "trait", "static", "union",
    ];
    for (stem, text) in &files {
        names.insert(stem.clone());
        for line in text.lines() {
            let words: Vec<&str> = line
                .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '!'))
                .filter(|w| !w.is_empty())
                .collect();
            for w in words.windows(2) {
                if keywords.contains(&w[0]) || w[0] == "macro_rules!" {
                    names.insert(w[1].to_string());
                }
            }
            // Enum variants and struct fields: an identifier that opens a line and is followed
            // by ':', ',', '(' or '{' (after an optional `pub`).
            let t = line.trim_start();
            let t = t
                .strip_prefix("pub(crate) ")
                .or_else(|| t.strip_prefix("pub "))
                .unwrap_or(t);
            let id: String = t
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !id.is_empty() {
                let rest = t[id.len()..].trim_start();
                if rest.starts_with([':', ',', '(', '{']) && !rest.starts_with("::") {
                    names.insert(id);
                }
            }
        }
    }
    names
}

/// The Rust paths in backticks of `text`: `a::b` (two or more segments) or `name()`, except
/// those the text itself says are gone ("removed" within the next 120 characters).
fn paths(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let spans: Vec<&str> = text.split('`').collect();
    for (i, span) in spans.iter().enumerate() {
        if i % 2 == 0 {
            continue;
        }
        let next = &spans[i + 1..spans.len().min(i + 9)];
        let after: String = next.concat().chars().take(120).collect();
        if after.contains("removed") {
            continue;
        }
        let s = span.strip_suffix("()").unwrap_or(span);
        let is_ident = |x: &str| {
            !x.is_empty()
                && x.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                && !x.starts_with(|c: char| c.is_ascii_digit())
        };
        let segs: Vec<&str> = s.split("::").collect();
        let call = span.ends_with("()") && segs.len() == 1;
        if (segs.len() >= 2 || call) && segs.iter().all(|x| is_ident(x)) {
            out.push(s.to_string());
        }
    }
    out
}

#[test]
fn documented_implementations_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let names = defined();
    let mut docs = vec![root.join("README.md")];
    for e in std::fs::read_dir(root.join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") && !p.ends_with("benchmarks.md") {
            docs.push(p);
        }
    }
    docs.sort();
    let (mut checked, mut missing) = (0, Vec::new());
    for doc in &docs {
        let text = std::fs::read_to_string(doc).unwrap();
        for p in paths(&text) {
            checked += 1;
            let last = p.rsplit("::").next().unwrap();
            // `crate`, `std` and external crates' paths name nothing of ours.
            let external = ["std", "core", "nalgebra", "fmpy", "serde_json"]
                .iter()
                .any(|x| p.starts_with(&format!("{x}::")));
            if !external && !names.contains(last) {
                missing.push(format!(
                    "{}: `{p}`",
                    doc.strip_prefix(root).unwrap().display()
                ));
            }
        }
    }
    assert!(
        checked > 50,
        "the docs name {checked} implementations: too few, the scan is broken"
    );
    assert!(
        missing.is_empty(),
        "documented implementations that src/, tests/ and benches/ do not define:\n{}",
        missing.join("\n")
    );
}

/// The scan itself: a removed function written in backticks is found, a defined one is not.
#[test]
fn the_scan_finds_a_missing_name() {
    let names = defined();
    assert!(names.contains("path_balance") && names.contains("tank_roll"));
    assert!(names.contains("liquid") && names.contains("Pivot"));
    let p = paths("the `liquid::equations::path_balance` and `free_acceleration()`, not `a b`");
    assert_eq!(p, ["liquid::equations::path_balance", "free_acceleration"]);
    assert!(paths("`Model::old_fast_path` (a function since removed)").is_empty());
    assert!(!names.contains("free_acceleration"), "removed in issue 29");
}
