//! Built-in scenarios, kept as complete, commented TOML: `regolith scenario print NAME` shows
//! exactly the text that `regolith run NAME` runs. Each kind lists its own built-ins in its
//! registry entry ([`super::kinds`]); this module serves them by name.

use super::appendage::{Appendage, FrameOutput};
use super::keywords;
use super::kinds::{self, BuiltinText, Kind};

/// Names of the built-in scenarios, kind by kind in registry order.
pub fn names() -> Vec<&'static str> {
    kinds::builtins().map(|(_, b)| b.name).collect()
}

/// One-line description of each built-in.
pub fn descriptions() -> Vec<(&'static str, &'static str)> {
    kinds::builtins().map(|(_, b)| (b.name, b.about)).collect()
}

/// The TOML text of a built-in, ending with the `[photoelastic]` table every kind takes.
pub fn text(name: &str) -> Option<&'static str> {
    use std::sync::OnceLock;
    static TEXTS: OnceLock<Vec<(&'static str, String)>> = OnceLock::new();
    let texts = TEXTS.get_or_init(|| {
        kinds::builtins()
            .map(|(kind, b)| {
                let body = match b.text {
                    BuiltinText::Toml(text) => annotate(&keywords::expand(text), kind),
                    BuiltinText::Defaults(header) => {
                        let a = Appendage::default_of(kind).expect("a key-table kind");
                        format!(
                            "{header}{}",
                            a.to_toml(&FrameOutput::default_for(kind), false)
                        )
                    }
                };
                let photo = super::photoelastic::to_toml(
                    &super::photoelastic::PhotoelasticSection::default(),
                );
                (b.name, format!("{body}\n{photo}"))
            })
            .collect()
    });
    texts.iter().find(|t| t.0 == name).map(|t| t.1.as_str())
}

/// `text` with the key table's comment (meaning, unit, source) after each key that has none,
/// the first time the key appears (an array of tables is explained once, on its first entry).
fn annotate(text: &str, kind: Kind) -> String {
    let specs = kind.declared_key_specs();
    let mut table = String::new();
    let mut seen: Vec<String> = Vec::new();
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let trimmed = line.trim();
        if let Some(header) = trimmed.strip_prefix("[[") {
            table = format!("{}[]", header.split("]]").next().unwrap_or("").trim());
        } else if let Some(header) = trimmed.strip_prefix('[') {
            table = header.split(']').next().unwrap_or("").trim().to_string();
        }
        let assigned = trimmed
            .split_once('=')
            .map(|(k, _)| k.trim())
            .filter(|k| !k.is_empty() && !k.starts_with('#') && !trimmed.starts_with('['));
        let key = assigned.map(|k| super::keys::join(&table, k));
        let spec = key
            .as_ref()
            .filter(|_| !line.contains('#'))
            .filter(|k| !seen.contains(k))
            .and_then(|k| specs.iter().find(|s| s.key == k.as_str()));
        match spec {
            Some(spec) => out.push_str(&format!("{line:<27} # {}", spec.comment())),
            None => out.push_str(line),
        }
        out.push('\n');
        if let Some(k) = key {
            seen.push(k);
        }
    }
    out
}
