//! From a key path to a line and column in the scenario text, and back.

use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// A 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Location {
    /// line, from 1
    pub line: usize,
    /// column in characters, from 1
    pub column: usize,
}

/// The line and column of byte `offset` in `text`.
pub fn location_of(text: &str, offset: usize) -> Location {
    let offset = offset.min(text.len());
    let mut offset = offset;
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    Location { line, column: before[line_start..].chars().count() + 1 }
}

/// One step of a key path.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Segment<'p> {
    Key(&'p str),
    Index(usize),
}

/// Splits `network.link_delays[1].delay.cap` into keys and indices.
fn segments(path: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            out.push(Segment::Key(key));
        }
        while let Some(end) = rest.find(']') {
            if let Ok(i) = rest[1..end].parse() {
                out.push(Segment::Index(i));
            }
            rest = &rest[end + 1..];
        }
    }
    out
}

/// The byte span of the value at `path` (or of its deepest existing ancestor), if the
/// text parses as TOML.
pub fn span_of_path(text: &str, path: &str) -> Option<Range<usize>> {
    let doc = DeTable::parse(text).ok()?;
    let mut span = None;
    let mut current: Option<&DeValue<'_>> = None;
    let mut table: Option<&DeTable<'_>> = Some(doc.get_ref());
    for seg in segments(path) {
        let next = match (seg, table, current) {
            (Segment::Key(k), Some(t), _) => {
                t.iter().find(|(key, _)| key.get_ref().as_ref() == k).map(|(key, v)| (key.span(), v))
            }
            (Segment::Index(i), _, Some(DeValue::Array(a))) => a.get(i).map(|v| (v.span(), v)),
            _ => None,
        };
        let Some((key_span, value)) = next else { break };
        span = Some(if matches!(value.get_ref(), DeValue::Table(_)) { key_span } else { value.span() });
        current = Some(value.get_ref());
        table = match value.get_ref() {
            DeValue::Table(t) => Some(t),
            _ => None,
        };
    }
    span
}

/// The key path of the deepest key or value whose span contains `offset`.
pub fn path_at(text: &str, offset: usize) -> Option<String> {
    let doc = DeTable::parse(text).ok()?;
    let mut path = String::new();
    walk_table(doc.get_ref(), offset, &mut path).then_some(path)
}

fn walk_table(table: &DeTable<'_>, offset: usize, path: &mut String) -> bool {
    for (key, value) in table.iter() {
        let in_key = key.span().contains(&offset);
        let in_value =
            value.span().contains(&offset) || matches!(value.get_ref(), DeValue::Table(_) | DeValue::Array(_));
        if !(in_key || in_value) {
            continue;
        }
        let len = path.len();
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(key.get_ref());
        if in_key || walk_value(value.get_ref(), offset, path) || value.span().contains(&offset) {
            return true;
        }
        path.truncate(len);
    }
    false
}

fn walk_value(value: &DeValue<'_>, offset: usize, path: &mut String) -> bool {
    match value {
        DeValue::Table(t) => walk_table(t, offset, path),
        DeValue::Array(a) => {
            for (i, item) in a.iter().enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                if walk_value(item.get_ref(), offset, path) || item.span().contains(&offset) {
                    return true;
                }
                path.truncate(len);
            }
            false
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str =
        "name = \"x\"\n\n[network]\nloss_probability = 2.0\n\n[[agents]]\nmass = 1.0\n\n[[agents]]\nmass = -3.0\n";

    #[test]
    fn offsets_map_to_lines_and_columns() {
        assert_eq!(location_of("ab\ncd", 0), Location { line: 1, column: 1 });
        assert_eq!(location_of("ab\ncd", 4), Location { line: 2, column: 2 });
    }

    #[test]
    fn paths_resolve_to_the_value_span() {
        let span = span_of_path(DOC, "agents[1].mass").unwrap();
        assert_eq!(&DOC[span.clone()], "-3.0");
        assert_eq!(location_of(DOC, span.start), Location { line: 10, column: 8 });
        let span = span_of_path(DOC, "network.loss_probability").unwrap();
        assert_eq!(&DOC[span], "2.0");
        // a missing key falls back to its deepest existing ancestor
        let span = span_of_path(DOC, "network.delay.a").unwrap();
        assert_eq!(&DOC[span], "network");
    }

    #[test]
    fn offsets_resolve_to_key_paths() {
        let offset = DOC.find("-3.0").unwrap();
        assert_eq!(path_at(DOC, offset).as_deref(), Some("agents[1].mass"));
        let offset = DOC.find("loss_probability").unwrap();
        assert_eq!(path_at(DOC, offset).as_deref(), Some("network.loss_probability"));
    }
}
