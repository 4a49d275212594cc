//! Setting one field of a preset's RON text by its path (`section.field`):
//! the value's text replaces the field's, and the whole preset is then
//! parsed and validated as any preset is, so a value has exactly the type
//! and range rules of the field it sets.

/// A byte range of the text.
type Span = (usize, usize);

/// Replaces the value of the field at `path` (`a.b.c`) in the preset text
/// `text` (as `preset::to_ron` writes it) with `value`. A field of
/// `optional` (paths of fields the text may leave out at their defaults)
/// that is absent is added with `value`. The error says which part of the
/// path is not a field, and which fields there are.
pub fn set(text: &str, path: &str, value: &str, optional: &[&str]) -> Result<String, String> {
    let parts: Vec<&str> = path.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!("`{path}` is not a field path (section.field)"));
    }
    let mut span = struct_body(text, (0, text.len()))
        .ok_or_else(|| "the preset is not a RON struct".to_string())?;
    for (depth, part) in parts.iter().enumerate() {
        let fields = fields(text, span);
        let Some((_, value_span)) = fields.iter().find(|(name, _)| name == part) else {
            if depth + 1 == parts.len() && optional.contains(&path) {
                let at = span.0;
                return Ok(format!(
                    "{}\n{part}: {},{}",
                    &text[..at],
                    value.trim(),
                    &text[at..]
                ));
            }
            let parent_path = parts[..depth].join(".");
            let mut names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
            for o in optional {
                let (p, name) = o.rsplit_once('.').unwrap_or(("", o));
                if p == parent_path && !names.contains(&name) {
                    names.push(name);
                }
            }
            let parent = if depth == 0 {
                "the preset".to_string()
            } else {
                format!("`{}`", parts[..depth].join("."))
            };
            return Err(format!(
                "`{path}`: {parent} has no field `{part}` (its fields: {})",
                names.join(", ")
            ));
        };
        if depth + 1 == parts.len() {
            let (a, b) = *value_span;
            return Ok(format!("{}{}{}", &text[..a], value.trim(), &text[b..]));
        }
        span = struct_body(text, *value_span).ok_or_else(|| {
            format!(
                "`{path}`: `{}` is a value, not a section with fields",
                parts[..=depth].join(".")
            )
        })?;
    }
    unreachable!("the loop returns at the last part")
}

/// Skips whitespace and comments from `i`.
fn skip_blank(text: &str, mut i: usize, end: usize) -> usize {
    let b = text.as_bytes();
    while i < end {
        if b[i].is_ascii_whitespace() {
            i += 1;
        } else if text[i..end].starts_with("//") {
            i = text[i..end].find('\n').map_or(end, |k| i + k + 1);
        } else if text[i..end].starts_with("/*") {
            i = text[i + 2..end].find("*/").map_or(end, |k| i + 2 + k + 2);
        } else {
            break;
        }
    }
    i
}

/// The inside of a struct value `Name(...)` or `(...)` in `span` (whose
/// first entry is `ident:`), or `None` when the value is not a struct.
fn struct_body(text: &str, (a, b): Span) -> Option<Span> {
    let mut i = skip_blank(text, a, b);
    let bytes = text.as_bytes();
    while i < b && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
        i += 1;
    }
    i = skip_blank(text, i, b);
    if i >= b || bytes[i] != b'(' {
        return None;
    }
    let close = scan(text, i, b, true);
    let inner = (i + 1, close.saturating_sub(1));
    // A struct's first entry is `ident:` (a tuple's is a value).
    let j = skip_blank(text, inner.0, inner.1);
    let mut k = j;
    while k < inner.1 && (bytes[k].is_ascii_alphanumeric() || bytes[k] == b'_') {
        k += 1;
    }
    let colon = skip_blank(text, k, inner.1);
    let empty = j >= inner.1;
    (empty || (k > j && colon < inner.1 && bytes[colon] == b':')).then_some(inner)
}

/// Scans from `i` to the first `,` or unmatched closing bracket at depth 0
/// (strings, chars and comments skipped); returns its position, or the
/// position just past the bracket that closes the one at `i` when
/// `stop_at_match` and `i` is an opening bracket.
fn scan(text: &str, i: usize, end: usize, stop_at_match: bool) -> usize {
    let b = text.as_bytes();
    let mut depth = 0usize;
    let mut k = i;
    while k < end {
        match b[k] {
            quote @ (b'"' | b'\'') => {
                k += 1;
                while k < end && b[k] != quote {
                    if b[k] == b'\\' {
                        k += 1;
                    }
                    k += 1;
                }
            }
            b'/' if text[k..end].starts_with("//") || text[k..end].starts_with("/*") => {
                k = skip_blank(text, k, end);
                continue;
            }
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => {
                if depth == 0 {
                    return k;
                }
                depth -= 1;
                if depth == 0 && stop_at_match {
                    return k + 1;
                }
            }
            b',' if depth == 0 => return k,
            _ => {}
        }
        k += 1;
    }
    end
}

/// The end (exclusive, untrimmed) of the value starting at `i`.
fn value_end(text: &str, i: usize, end: usize) -> usize {
    scan(text, i, end, false)
}

/// The entries `name: value` of a struct body, with each value's span
/// (trimmed).
fn fields(text: &str, (a, b): Span) -> Vec<(String, Span)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = a;
    loop {
        i = skip_blank(text, i, b);
        if i >= b {
            break;
        }
        let start = i;
        while i < b && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
            i += 1;
        }
        let name = text[start..i].to_string();
        i = skip_blank(text, i, b);
        if name.is_empty() || i >= b || bytes[i] != b':' {
            break;
        }
        let v = skip_blank(text, i + 1, b);
        let e = value_end(text, v, b);
        let trimmed = text[v..e].trim_end().len();
        out.push((name, (v, v + trimmed)));
        i = e;
        if i < b && bytes[i] == b',' {
            i += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const PRESET: &str = "(\n    name: \"a, (b)\",\n    sensing: (\n        delay: 0.1,\n        estimator: ForwardModel(Anchored),\n    ),\n    motor_noise: SignalDependent(0.02),\n    goal: [0.25, 0.3], // a comment, with (brackets)\n    reward: (w: (initial: 3.0, final: 3.0)),\n)";

    #[test]
    fn fields_are_set_at_any_depth() {
        let t = set(PRESET, "sensing.delay", "0.2", &[]).unwrap();
        assert!(t.contains("delay: 0.2,"));
        assert!(t.contains("estimator: ForwardModel(Anchored)"));
        let t = set(PRESET, "motor_noise", "Constant(0.014)", &[]).unwrap();
        assert!(t.contains("motor_noise: Constant(0.014),"));
        let t = set(PRESET, "sensing.estimator", "None", &[]).unwrap();
        assert!(t.contains("estimator: None,\n"));
        let t = set(PRESET, "goal", "[0.2, 0.35]", &[]).unwrap();
        assert!(t.contains("goal: [0.2, 0.35], // a comment"));
        let t = set(PRESET, "reward.w.final", "10.0", &[]).unwrap();
        assert!(t.contains("(initial: 3.0, final: 10.0)"));
        let t = set(PRESET, "name", "\"x\"", &[]).unwrap();
        assert!(t.contains("name: \"x\",\n"));
    }

    #[test]
    fn unknown_paths_name_the_missing_part_and_the_fields() {
        let e = set(PRESET, "sensing.dleay", "1", &[]).unwrap_err();
        assert!(e.contains("`sensing` has no field `dleay`"), "{e}");
        assert!(e.contains("its fields: delay, estimator"), "{e}");
        let e = set(PRESET, "colour", "1", &[]).unwrap_err();
        assert!(e.contains("the preset has no field `colour`"), "{e}");
        let e = set(PRESET, "motor_noise.sd", "1", &[]).unwrap_err();
        assert!(e.contains("`motor_noise` is a value"), "{e}");
        let e = set(PRESET, "sensing..delay", "1", &[]).unwrap_err();
        assert!(e.contains("not a field path"), "{e}");
    }

    #[test]
    fn an_optional_field_left_out_is_added_and_named() {
        let optional = ["sensing.delay_change", "task.force_field"];
        let t = set(
            PRESET,
            "sensing.delay_change",
            "Some((at: 5, delay: 0.2))",
            &optional,
        )
        .unwrap();
        assert!(
            t.contains("sensing: (\ndelay_change: Some((at: 5, delay: 0.2)),"),
            "{t}"
        );
        assert!(t.contains("delay: 0.1,"));
        // Present, it is replaced as any field is.
        let again = set(&t, "sensing.delay_change", "None", &optional).unwrap();
        assert!(again.contains("delay_change: None,"), "{again}");
        // Not a section the text has: still an error.
        assert!(set(PRESET, "task.force_field", "Off", &optional).is_err());
        let e = set(PRESET, "sensing.dleay", "1", &optional).unwrap_err();
        assert!(
            e.contains("its fields: delay, estimator, delay_change"),
            "{e}"
        );
    }
}
