//! Source-layout rules that the compiler cannot check.
//!
//! The scenario parser reads every key by name (`key!(keys::SIM, "dt")`, checked at compile
//! time), never by its position in a key table (`&k[3]`, `&keys::SIM[0]`, `&k[7..]`): a
//! position silently reads another key once a table is reordered or extended.

use std::fs;
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.expect("directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push(path);
        }
    }
}

/// The positional key reads in `line`: `NAME[<digits>` where NAME is `k` or an upper-case
/// table constant (lower-case names such as `v[0]` or `a[1]` index values, not key tables).
fn positional_reads(line: &str) -> Vec<String> {
    let code = line.split("//").next().unwrap_or("");
    let b = code.as_bytes();
    let mut found = Vec::new();
    for (open, _) in code.match_indices('[') {
        let start = code[..open]
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .map_or(0, |i| i + 1);
        let name = &code[start..open];
        let table = name == "k"
            || (name.len() > 1
                && name.starts_with(|c: char| c.is_ascii_uppercase())
                && name
                    .chars()
                    .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_'));
        if table && b.get(open + 1).is_some_and(u8::is_ascii_digit) {
            found.push(name.to_string());
        }
    }
    found
}

#[test]
fn positional_reads_are_detected() {
    assert_eq!(positional_reads("t.real_req(&k[3])?"), ["k"]);
    assert_eq!(
        positional_reads("x(&keys::SIM[0]), &CTRL_MPC[11]"),
        ["SIM", "CTRL_MPC"]
    );
    assert_eq!(positional_reads("zip(&k[7..])"), ["k"]);
    assert!(positional_reads("ms: v[0], a[1], [0.0; 4], key!(keys::SIM, \"dt\")").is_empty());
    assert!(positional_reads("// k[0] in a comment").is_empty());
}

#[test]
fn no_positional_key_reads_in_scenario() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/scenario");
    let mut files = Vec::new();
    rust_files(&dir, &mut files);
    assert!(!files.is_empty(), "no sources under {}", dir.display());
    let mut hits = Vec::new();
    for file in &files {
        let text = fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        for (n, line) in text.lines().enumerate() {
            if !positional_reads(line).is_empty() {
                hits.push(format!("{}:{}: {}", file.display(), n + 1, line.trim()));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "keys read by position (use key!(TABLE, \"name\")):\n{}",
        hits.join("\n")
    );
}
