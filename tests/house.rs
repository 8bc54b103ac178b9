//! The house stays legible: no function in the workspace (or the Python
//! package's Rust) is over 150 lines,
//! and the core has at most ten modules at its root, each in lib.rs's index.

use std::fs;
use std::path::{Path, PathBuf};

/// The longest a function may be, in lines.
const MOST_LINES: usize = 150;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}

/// A line without its string and char literals and its comment, for
/// counting braces.
fn code_of(line: &str) -> String {
    let mut out = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                while let Some(d) = chars.next() {
                    match d {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
            }
            '\'' if chars.clone().nth(1) == Some('\'') => {
                chars.next();
                chars.next();
            }
            '/' if chars.peek() == Some(&'/') => break,
            _ => out.push(c),
        }
    }
    out
}

/// The functions of `text` longer than `most` lines: (first line, name,
/// lines).
fn long_functions(text: &str, most: usize) -> Vec<(usize, String, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut long = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let code = code_of(line);
        let Some(at) = code.find("fn ") else { continue };
        let before = code[..at].trim();
        let prefix_ok = before.split_whitespace().all(|w| {
            matches!(w, "pub" | "const" | "async" | "unsafe" | "extern") || w.starts_with("pub(")
        });
        if !prefix_ok {
            continue;
        }
        let name: String = code[at + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if name.is_empty() {
            continue;
        }
        let (mut depth, mut started) = (0i64, false);
        for (j, later) in lines[i..].iter().enumerate() {
            let code = code_of(later);
            for c in code.chars() {
                match c {
                    '{' => {
                        depth += 1;
                        started = true;
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
            }
            if !started && code.trim_end().ends_with(';') {
                break;
            }
            if started && depth == 0 {
                if j + 1 > most {
                    long.push((i + 1, name.clone(), j + 1));
                }
                break;
            }
        }
    }
    long
}

#[test]
fn no_function_is_over_150_lines() {
    let mut files = Vec::new();
    for dir in ["src", "crates", "tests", "examples", "python/src"] {
        rust_files(&root().join(dir), &mut files);
    }
    assert!(files.len() > 100, "{} files", files.len());
    let mut long = Vec::new();
    for file in &files {
        let text = fs::read_to_string(file).unwrap();
        for (line, name, n) in long_functions(&text, MOST_LINES) {
            long.push(format!("{}:{line} {name}: {n} lines", file.display()));
        }
    }
    assert!(
        long.is_empty(),
        "over {MOST_LINES} lines:\n{}",
        long.join("\n")
    );
}

#[test]
fn the_length_check_counts_a_function_and_skips_braces_in_strings() {
    let mut text = String::from("pub(crate) fn long() {\n    let s = \"{{{\"; // {\n");
    text += &"    x += 1;\n".repeat(10);
    text += "}\nfn short() {}\n";
    assert_eq!(long_functions(&text, 5), vec![(1, "long".to_owned(), 13)]);
    assert!(long_functions(&text, 13).is_empty());
}

#[test]
fn the_core_has_at_most_ten_modules_at_its_root_all_in_its_index() {
    let lib = fs::read_to_string(root().join("crates/airtens_physics/src/lib.rs")).unwrap();
    let modules: Vec<&str> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|m| m.trim_end_matches(';'))
        .collect();
    assert!(
        (5..=10).contains(&modules.len()),
        "{} modules: {modules:?}",
        modules.len()
    );
    for m in &modules {
        assert!(
            lib.contains(&format!("//! - [`{m}`]")),
            "{m} is not in lib.rs's index"
        );
    }
}
