//! Finding where in a design file an element or one of its fields is, for
//! errors found after parsing (the parser itself reports its own positions).

/// Line and column (1-based) of `field` inside the element called `name`,
/// or of the element's name if the field is not written there, or of the
/// first top-level `field` when there is no name.
pub(crate) fn locate(
    text: &str,
    name: Option<&str>,
    field: Option<&str>,
) -> Option<(usize, usize)> {
    let start = match name {
        Some(name) => {
            let quoted = format!("\"{name}\"");
            // Prefer the element's own `name: "..."` over references to it.
            let mut best = None;
            let mut from = 0;
            while let Some(i) = text[from..].find(&quoted) {
                let at = from + i;
                let before = text[..at].trim_end();
                if before.ends_with("name:") {
                    best = Some(at);
                    break;
                }
                best.get_or_insert(at);
                from = at + quoted.len();
            }
            best?
        }
        None => 0,
    };
    locate_from(text, start, name.is_some(), field)
}

/// Line and column of `field` in the top-level section `section` (such as
/// `steering: (...)`), or of the section itself.
pub(crate) fn locate_in_section(
    text: &str,
    section: &str,
    field: Option<&str>,
) -> Option<(usize, usize)> {
    let start = find_key(text, 0, text.len(), section)?;
    locate_from(text, start, false, field)
}

/// Position of `key:` at a word boundary in `text[from..end]`.
fn find_key(text: &str, mut from: usize, end: usize, key: &str) -> Option<usize> {
    let pattern = format!("{key}:");
    while let Some(i) = text[from..end].find(&pattern) {
        let k = from + i;
        let prev = k.checked_sub(1).map(|j| text.as_bytes()[j]);
        if !prev.is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_') {
            return Some(k);
        }
        from = k + pattern.len();
    }
    None
}

fn locate_from(
    text: &str,
    start: usize,
    named: bool,
    field: Option<&str>,
) -> Option<(usize, usize)> {
    let mut at = start;
    if let Some(field) = field {
        // Search up to the next element's name.
        let end = match named {
            true => text[start + 1..]
                .find("name:")
                .map_or(text.len(), |i| start + 1 + i),
            false => text.len(),
        };
        if let Some(k) = find_key(text, start, end, field) {
            at = k;
        }
    }
    let line = text[..at].matches('\n').count() + 1;
    let column = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    Some((line, column))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_field_of_the_named_element() {
        let text = "(\n  rods: [\n    (name: \"a\", mass: 1),\n    (name: \"b\",\n     mass: -1),\n  ],\n  cables: [(name: \"c\", a: Rod(\"b\", 0.5))],\n)";
        assert_eq!(locate(text, Some("b"), Some("mass")), Some((5, 6)));
        assert_eq!(locate(text, Some("a"), Some("mass")), Some((3, 17)));
        // A field not written in the element: the element's name.
        assert_eq!(locate(text, Some("b"), Some("length")), Some((4, 12)));
        assert_eq!(locate(text, None, Some("cables")), Some((7, 3)));
        assert_eq!(locate(text, Some("zzz"), None), None);
        assert_eq!(locate_in_section(text, "cables", Some("a")), Some((7, 24)));
    }
}
