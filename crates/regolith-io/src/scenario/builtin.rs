//! Built-in scenarios, kept as complete, commented TOML: `regolith scenario print NAME` shows
//! exactly the text that `regolith run NAME` runs. Each kind lists its own built-ins in its
//! registry entry ([`super::kinds`]); this module serves them by name.

use super::appendage::{Appendage, FrameOutput};
use super::keywords;
use super::kinds::{self, BuiltinText};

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
                    BuiltinText::Toml(text) => keywords::expand(text),
                    BuiltinText::Defaults(header) => {
                        let a = Appendage::default_of(kind).expect("a key-table kind");
                        format!(
                            "{header}{}",
                            a.to_toml(&FrameOutput::default_for(kind), false)
                        )
                    }
                };
                let photo = super::photoelastic::PhotoelasticSection::default().to_toml();
                (b.name, format!("{body}\n{photo}"))
            })
            .collect()
    });
    texts.iter().find(|t| t.0 == name).map(|t| t.1.as_str())
}
