//! Shape checks before deserialisation, and serde's messages in user terms.
//!
//! serde fills a struct from a sequence positionally (`bed = [1, 2]` would set `length` and
//! `depth` and default the rest), so every key that [`keys::tables`] lists as a table is
//! checked to hold a table before serde sees it. Leaf types are left to serde, whose messages
//! [`user_message`] rewords (`f64` -> a number, `struct WallSpec` -> a table).

use super::keys::{self, tables};
use super::ScenarioError;
use toml::Value;

/// A TOML syntax error on one line, naming `origin` and the line and column: toml's Display
/// draws the offending line over several. Shared by scenario and sweep files.
pub fn syntax_error(text: &str, origin: &str, e: &toml::de::Error) -> ScenarioError {
    let what = e.message().trim_end().replace('\n', "; ");
    let at = e.span().map_or(String::new(), |r| {
        // An error at the end of the text is shown on its last line, as toml does.
        let start = r.start.min(text.len().saturating_sub(1));
        let before = text.get(..start).unwrap_or(text);
        let line = before.matches('\n').count() + 1;
        let column = before[before.rfind('\n').map_or(0, |n| n + 1)..]
            .chars()
            .count()
            + 1;
        format!(" at line {line}, column {column}")
    });
    ScenarioError::new("", format!("{origin}: TOML syntax error{at}: {what}"))
}

/// A value as the user wrote it: `the number 0.5`, `a string "a"`, `an array`.
pub fn describe(v: &Value) -> String {
    match v {
        Value::String(s) => format!("a string {s:?}"),
        Value::Integer(i) => format!("the number {i}"),
        Value::Float(f) => format!("the number {f}"),
        Value::Boolean(b) => b.to_string(),
        Value::Datetime(d) => format!("the date-time {d}"),
        Value::Array(a) if !a.is_empty() && a.iter().all(Value::is_table) => {
            "an array of tables".into()
        }
        Value::Array(_) => "an array".into(),
        Value::Table(_) => "a table".into(),
    }
}

/// A schema: each table's path and its keys (`[]` marks arrays of tables), as [`tables`].
pub type Tables<'a> = [(&'a str, &'a [&'a str])];

/// A table's keys for a message: all of them when few, else the first two and `...`.
fn key_list(tables: &Tables, table: &str) -> String {
    let ks = tables
        .iter()
        .find(|(t, _)| *t == table)
        .map_or(&[][..], |(_, k)| *k);
    if ks.len() <= 3 {
        ks.join(", ")
    } else {
        format!("{}, {}, ...", ks[0], ks[1])
    }
}

fn has_table(tables: &Tables, schema: &str) -> bool {
    tables.iter().any(|(t, _)| *t == schema)
}

/// Checks that every key the schema gives as a table holds a table, and every array of
/// tables holds tables; one error per misshapen value. Unknown keys are skipped (they are
/// reported by [`keys::check_unknown`]).
pub fn check_shapes(root: &toml::Table) -> Vec<ScenarioError> {
    check_shapes_in(root, tables())
}

/// [`check_shapes`] against another schema (the appendage kinds build theirs from their keys).
pub fn check_shapes_in(root: &toml::Table, tables: &Tables) -> Vec<ScenarioError> {
    let mut errs = Vec::new();
    walk(tables, root, "", "", &mut errs);
    errs
}

fn walk(tables: &Tables, t: &toml::Table, schema: &str, path: &str, errs: &mut Vec<ScenarioError>) {
    for (k, v) in t {
        let sub = keys::join(schema, k);
        let p = keys::join(path, k);
        let (table, array) = (
            has_table(tables, &sub),
            has_table(tables, &format!("{sub}[]")),
        );
        // `motion = "free"` names all degrees of freedom at once.
        let word = sub == "bodies[].motion";
        match v {
            Value::Table(inner) if table => walk(tables, inner, &sub, &p, errs),
            Value::Array(items) if array && items.iter().all(Value::is_table) => {
                for (i, item) in items.iter().enumerate() {
                    if let Value::Table(inner) = item {
                        walk(
                            tables,
                            inner,
                            &format!("{sub}[]"),
                            &format!("{p}[{i}]"),
                            errs,
                        );
                    }
                }
            }
            Value::Array(items) if array => {
                for (i, item) in items.iter().enumerate().filter(|(_, x)| !x.is_table()) {
                    errs.push(ScenarioError::new(
                        &format!("{p}[{i}]"),
                        format!(
                            "expected a table of keys ({}), found {}",
                            key_list(tables, &format!("{sub}[]")),
                            describe(item)
                        ),
                    ));
                }
            }
            Value::String(_) if word => {}
            _ if table || array => {
                let expected = match (table, array) {
                    (true, true) => format!(
                        "a table [{k}] ({}) or an array of [[{k}]] tables ({})",
                        key_list(tables, &sub),
                        key_list(tables, &format!("{sub}[]"))
                    ),
                    (true, false) if word => format!(
                        "\"free\", \"fixed\" or a table of keys ({})",
                        key_list(tables, &sub)
                    ),
                    (true, false) => format!("a table of keys ({})", key_list(tables, &sub)),
                    _ => format!(
                        "an array of [[{k}]] tables ({})",
                        key_list(tables, &format!("{sub}[]"))
                    ),
                };
                errs.push(ScenarioError::new(
                    &p,
                    format!("expected {expected}, found {}", describe(v)),
                ));
            }
            _ => {}
        }
    }
}

/// serde's name of an expected type in user terms.
fn expected_term(e: &str) -> String {
    match e {
        "f64" | "f32" => "a number".into(),
        "u64" | "u32" | "usize" => "a whole number >= 0".into(),
        "i64" | "i32" => "a whole number".into(),
        "a boolean" => "true or false".into(),
        "a sequence" => "an array".into(),
        _ if e.starts_with("struct ") || e == "a map" => "a table".into(),
        _ => match e.strip_prefix("an array of length ") {
            // Every fixed-length array of the schema holds numbers ([x, y], [x, y, r], [t, v]).
            Some(n) => format!("an array of {n} numbers"),
            None => e.into(),
        },
    }
}

/// serde's description of a found value in user terms.
fn found_term(f: &str) -> String {
    let inner = |s: &str| s.trim_matches('`').to_string();
    if let Some(v) = f
        .strip_prefix("floating point ")
        .or_else(|| f.strip_prefix("integer "))
    {
        format!("the number {}", inner(v))
    } else if let Some(v) = f.strip_prefix("boolean ") {
        inner(v)
    } else if f.starts_with("string ") {
        format!("a {f}")
    } else if f == "map" {
        "a table".into()
    } else if f == "sequence" {
        "an array".into()
    } else {
        f.into()
    }
}

/// One serde error message in user terms: `expected a number, found a string "a"`.
pub fn user_message(msg: &str) -> String {
    let msg = msg.trim_end();
    if let Some(rest) = msg
        .strip_prefix("invalid type: ")
        .or_else(|| msg.strip_prefix("invalid value: "))
    {
        if let Some((found, expected)) = rest.rsplit_once(", expected ") {
            return format!(
                "expected {}, found {}",
                expected_term(expected),
                found_term(found)
            );
        }
    }
    if let Some((n, expected)) = msg
        .strip_prefix("invalid length ")
        .and_then(|r| r.split_once(", expected "))
    {
        return format!(
            "expected {}, found an array of {n}",
            expected_term(expected)
        );
    }
    if let Some(field) = msg.strip_prefix("missing field ") {
        return format!("missing key {field} (required)");
    }
    msg.into()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shapes(text: &str) -> Vec<String> {
        let t: toml::Table = toml::from_str(text).unwrap();
        check_shapes(&t).iter().map(|e| e.to_string()).collect()
    }

    #[test]
    fn tables_given_as_other_values_are_refused() {
        assert_eq!(
            shapes("bed = [0.3, 0.05]\n"),
            ["bed: expected a table of keys (length, depth, ...), found an array"]
        );
        assert_eq!(
            shapes("[[bed]]\nlength = 1.0\n"),
            ["bed: expected a table of keys (length, depth, ...), found an array of tables"]
        );
        assert_eq!(
            shapes("output = \"x\"\n"),
            ["output: expected a table of keys (interval, frames, ...), found a string \"x\""]
        );
        assert_eq!(
            shapes("walls = [0.5]\n"),
            ["walls[0]: expected a table of keys (from, to, remove_at), found the number 0.5"]
        );
        let e = shapes("walls = 1\n");
        assert!(
            e[0].contains("a table [walls] (friction, kind, height)"),
            "{e:?}"
        );
        let e = shapes("[[bodies]]\nmotion = [1.0]\n");
        assert!(
            e[0].starts_with("bodies[0].motion: expected \"free\""),
            "{e:?}"
        );
        assert!(shapes("[[bodies]]\nmotion = \"free\"\n[walls]\nkind = 'x'\n").is_empty());
    }

    #[test]
    fn serde_messages_use_user_terms() {
        for (serde, user) in [
            (
                "invalid type: floating point `0.5`, expected struct WallSpec",
                "expected a table, found the number 0.5",
            ),
            (
                "invalid type: string \"a\", expected f64",
                "expected a number, found a string \"a\"",
            ),
            (
                "invalid value: integer `-1`, expected u64",
                "expected a whole number >= 0, found the number -1",
            ),
            (
                "invalid type: integer `1`, expected a boolean",
                "expected true or false, found the number 1",
            ),
            (
                "invalid type: integer `1`, expected a sequence",
                "expected an array, found the number 1",
            ),
            (
                "invalid length 1, expected an array of length 2",
                "expected an array of 2 numbers, found an array of 1",
            ),
        ] {
            assert_eq!(user_message(serde), user);
        }
    }
}
