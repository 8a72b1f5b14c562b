//! A strict well-formedness check of the SVG the reports inline (no XML crate in the tree):
//! every element closed in order, attributes `name="value"` without `<` or a bare `&`, text
//! without a bare `&` or `<`.

/// `Err` says what is wrong and where (byte offset in `svg`).
pub fn well_formed(svg: &str) -> Result<(), String> {
    let bytes = svg.as_bytes();
    let mut stack: Vec<&str> = Vec::new();
    let mut k = 0;
    let mut seen_root = false;
    while k < bytes.len() {
        if bytes[k] != b'<' {
            let end = svg[k..].find('<').map_or(bytes.len(), |e| k + e);
            entities(&svg[k..end]).map_err(|e| format!("text at {k}: {e}"))?;
            if stack.is_empty() && !svg[k..end].trim().is_empty() {
                return Err(format!("text outside the root at {k}"));
            }
            k = end;
            continue;
        }
        let end = svg[k..].find('>').map(|e| k + e).ok_or(format!("unclosed tag at {k}"))?;
        let tag = &svg[k + 1..end];
        if let Some(name) = tag.strip_prefix('/') {
            match stack.pop() {
                Some(open) if open == name.trim() => {}
                other => return Err(format!("</{name}> at {k} closes {other:?}")),
            }
        } else {
            let self_closing = tag.ends_with('/');
            let body = tag.trim_end_matches('/');
            let name_end = body.find(|c: char| c.is_whitespace()).unwrap_or(body.len());
            let name = &body[..name_end];
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == ':') {
                return Err(format!("bad element name `{name}` at {k}"));
            }
            if stack.is_empty() && seen_root {
                return Err(format!("a second root <{name}> at {k}"));
            }
            attributes(&body[name_end..]).map_err(|e| format!("<{name}> at {k}: {e}"))?;
            seen_root = true;
            if !self_closing {
                stack.push(name);
            }
        }
        k = end + 1;
    }
    match stack.last() {
        None if seen_root => Ok(()),
        None => Err("no element".into()),
        Some(open) => Err(format!("<{open}> is never closed")),
    }
}

fn attributes(mut s: &str) -> Result<(), String> {
    let mut names = Vec::new();
    loop {
        s = s.trim_start();
        if s.is_empty() {
            return Ok(());
        }
        let eq = s.find('=').ok_or(format!("attribute without a value: `{s}`"))?;
        let name = s[..eq].trim();
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || "-:_".contains(c)) {
            return Err(format!("bad attribute name `{name}`"));
        }
        if names.contains(&name) {
            return Err(format!("attribute `{name}` twice"));
        }
        names.push(name);
        let rest = &s[eq + 1..];
        let quote = rest.chars().next().filter(|q| *q == '"' || *q == '\'').ok_or(format!("`{name}` not quoted"))?;
        let close = rest[1..].find(quote).ok_or(format!("`{name}` quote not closed"))?;
        let value = &rest[1..1 + close];
        if value.contains('<') {
            return Err(format!("`<` in the value of `{name}`"));
        }
        entities(value).map_err(|e| format!("`{name}`: {e}"))?;
        s = &rest[close + 2..];
    }
}

fn entities(s: &str) -> Result<(), String> {
    let mut rest = s;
    while let Some(a) = rest.find('&') {
        let after = &rest[a + 1..];
        let semi = after.find(';').ok_or("a bare `&`")?;
        let entity = &after[..semi];
        let known = ["amp", "lt", "gt", "quot", "apos"].contains(&entity)
            || entity.strip_prefix('#').is_some_and(|n| n.chars().all(|c| c.is_ascii_digit()) && !n.is_empty())
            || entity.strip_prefix("#x").is_some_and(|n| n.chars().all(|c| c.is_ascii_hexdigit()) && !n.is_empty());
        if !known {
            return Err(format!("unknown entity `&{entity};`"));
        }
        rest = &after[semi + 1..];
    }
    Ok(())
}

/// Every `<svg ...>...</svg>` of `html`.
pub fn svgs(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(a) = rest.find("<svg ") {
        let Some(b) = rest[a..].find("</svg>") else { break };
        out.push(&rest[a..a + b + "</svg>".len()]);
        rest = &rest[a + b..];
    }
    out
}
