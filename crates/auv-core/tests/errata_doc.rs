//! `docs/errata.md` names, in its last column, the tests that show each entry: every one of
//! them exists (a renamed or deleted test fails here, not silently in the docs).

use std::collections::BTreeSet;
use std::path::Path;

/// The names of every `fn` in the Rust files under `dir`.
fn functions_under(dir: &Path, names: &mut BTreeSet<String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            functions_under(&path, names);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let text = std::fs::read_to_string(&path).unwrap();
            for line in text.lines() {
                if let Some(rest) = line.trim_start().strip_prefix("fn ") {
                    let name: String = rest
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    names.insert(name);
                }
            }
        }
    }
}

#[test]
fn every_test_the_errata_name_exists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut functions = BTreeSet::new();
    functions_under(&root.join("tests"), &mut functions);
    functions_under(&root.join("src"), &mut functions);
    let errata = std::fs::read_to_string(root.join("../../docs/errata.md")).unwrap();
    let mut checked = 0;
    for row in errata
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| #"))
    {
        let Some(last) = row.trim_end_matches('|').rsplit(" | ").next() else {
            continue;
        };
        // Every backticked `file.rs::name` or bare snake_case `name` in the test column.
        for quoted in last.split('`').skip(1).step_by(2) {
            let name = quoted.rsplit("::").next().unwrap_or(quoted);
            let is_test_name = name.contains('_')
                && name
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
            if is_test_name {
                assert!(
                    functions.contains(name),
                    "docs/errata.md names `{name}`: no such fn"
                );
                checked += 1;
            }
        }
    }
    assert!(
        checked > 40,
        "only {checked} test names found in the errata"
    );
}
