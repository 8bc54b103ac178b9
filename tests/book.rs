//! The book (`docs/book`) and the README hold together: every chapter is in
//! the summary and every file the summary names exists; every relative link
//! and image, in the book and the README, points at a file that exists and,
//! for `page.md#anchor`, at a heading of that page; every chapter with Rust
//! snippets is compiled as doc tests (`src/lib.rs`'s `book` module); the
//! README stays short.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn book_src() -> PathBuf {
    root().join("docs/book/src")
}

/// The text of a Markdown file with fenced code blocks and inline code
/// spans blanked out, so that only prose links are seen.
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            out.push('\n');
            continue;
        }
        if fenced {
            out.push('\n');
            continue;
        }
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
            }
            out.push(if in_code || c == '`' { ' ' } else { c });
        }
        out.push('\n');
    }
    out
}

/// The targets of `[text](target)` and `![alt](target)` links.
fn link_targets(text: &str) -> Vec<String> {
    let text = prose(text);
    let mut targets = Vec::new();
    let mut rest = text.as_str();
    while let Some(i) = rest.find("](") {
        let after = &rest[i + 2..];
        match after.find(')') {
            Some(end) => {
                targets.push(after[..end].trim().to_string());
                rest = &after[end..];
            }
            None => break,
        }
    }
    targets
}

/// mdBook's id for a heading: lower case, spaces to dashes, only
/// alphanumerics, dashes and underscores kept.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

fn anchors(page: &Path) -> BTreeSet<String> {
    let text = fs::read_to_string(page).unwrap();
    prose(&text)
        .lines()
        .filter(|l| l.starts_with('#'))
        .map(|l| slug(l.trim_start_matches('#')))
        .collect()
}

fn chapters() -> Vec<PathBuf> {
    let mut pages: Vec<PathBuf> = fs::read_dir(book_src())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .filter(|p| !p.ends_with("SUMMARY.md"))
        .collect();
    pages.sort();
    pages
}

/// Every relative link in `page` resolves; returns what does not.
fn broken_links(page: &Path) -> Vec<String> {
    let text = fs::read_to_string(page).unwrap();
    let dir = page.parent().unwrap();
    let mut broken = Vec::new();
    for target in link_targets(&text) {
        if target.contains("://") || target.starts_with("mailto:") {
            continue;
        }
        let (file, anchor) = match target.split_once('#') {
            Some((f, a)) => (f, Some(a)),
            None => (target.as_str(), None),
        };
        let path = if file.is_empty() {
            page.to_path_buf()
        } else {
            dir.join(file)
        };
        if !path.exists() {
            broken.push(format!("{}: {target} (no such file)", page.display()));
            continue;
        }
        if let Some(anchor) = anchor
            && path.extension().is_some_and(|e| e == "md")
            && !anchors(&path).contains(anchor)
        {
            broken.push(format!("{}: {target} (no such heading)", page.display()));
        }
    }
    broken
}

#[test]
fn the_summary_lists_every_chapter_and_only_chapters_that_exist() {
    let summary = fs::read_to_string(book_src().join("SUMMARY.md")).unwrap();
    let listed: BTreeSet<PathBuf> = link_targets(&summary)
        .into_iter()
        .map(|t| book_src().join(t))
        .collect();
    for page in &listed {
        assert!(
            page.exists(),
            "SUMMARY.md lists {}, which is missing",
            page.display()
        );
    }
    for page in chapters() {
        assert!(
            listed.contains(&page),
            "{} is not in SUMMARY.md",
            page.display()
        );
    }
    assert!(listed.len() >= 15, "{} chapters", listed.len());
}

#[test]
fn every_link_in_the_book_and_the_readme_resolves() {
    let mut pages = chapters();
    pages.push(book_src().join("SUMMARY.md"));
    pages.push(root().join("README.md"));
    let broken: Vec<String> = pages.iter().flat_map(|p| broken_links(p)).collect();
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn the_link_check_sees_a_broken_link_and_a_missing_heading() {
    let dir = std::env::temp_dir().join(format!("airtens-book-{}", std::process::id()));
    fs::create_dir_all(&dir).unwrap();
    fs::write(dir.join("b.md"), "# The game's world\n").unwrap();
    let page = dir.join("a.md");
    fs::write(
        &page,
        "[ok](b.md#the-games-world) [gone](c.md) [no heading](b.md#nowhere)\n\
         `[in code](d.md)`\n```\n[fenced](e.md)\n```\n",
    )
    .unwrap();
    let broken = broken_links(&page);
    fs::remove_dir_all(&dir).unwrap();
    assert_eq!(broken.len(), 2, "{broken:?}");
    assert!(broken[0].contains("c.md (no such file)"), "{broken:?}");
    assert!(
        broken[1].contains("b.md#nowhere (no such heading)"),
        "{broken:?}"
    );
}

#[test]
fn every_chapter_with_rust_snippets_is_compiled_as_doc_tests() {
    let lib = fs::read_to_string(root().join("src/lib.rs")).unwrap();
    for page in chapters() {
        let text = fs::read_to_string(&page).unwrap();
        let has_rust = text.lines().any(|l| l.trim_start().starts_with("```rust"));
        let name = page.file_name().unwrap().to_str().unwrap();
        let included = lib.contains(&format!("include_str!(\"../docs/book/src/{name}\")"));
        assert_eq!(
            has_rust, included,
            "{name}: Rust snippets {has_rust}, in src/lib.rs's book module {included}"
        );
    }
}

#[test]
fn the_readme_stays_short() {
    let lines = fs::read_to_string(root().join("README.md"))
        .unwrap()
        .lines()
        .count();
    assert!(
        lines <= 300,
        "README.md has {lines} lines; the rest belongs in the book"
    );
}
