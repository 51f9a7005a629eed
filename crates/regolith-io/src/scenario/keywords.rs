//! Keyword lists of help texts, taken from the registries that define the keywords (kinds,
//! contact laws, integrators, packings, wall kinds, control modes, frame formats, observers), so that no
//! list is typed twice. Built-in texts and key comments name a list by a placeholder such as
//! `{integrators}`; [`expand`] writes it out.

use super::kinds;
use regolith_engine::contact::Model;
use regolith_engine::integrate::INTEGRATOR_NAMES;
use regolith_formats::layout::FRAME_FORMAT_NAMES;
use regolith_testbeds::control::CONTROL_MODES;
use regolith_testbeds::shapes::PACKING_NAMES;

/// The contact laws with the keys each reads: `linear (kn, kt) | hertz_mindlin (...)`.
pub fn models() -> String {
    Model::NAMES
        .iter()
        .zip(Model::KEYS)
        .map(|(n, k)| {
            let keys: Vec<&str> = k.iter().map(|k| k.name).collect();
            format!("{n} ({})", keys.join(", "))
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

/// Each placeholder and its list.
fn lists() -> Vec<(&'static str, String)> {
    vec![
        ("{kinds}", kinds::names().join(" | ")),
        ("{integrators}", INTEGRATOR_NAMES.join(" | ")),
        ("{models}", models()),
        (
            "{pairs}",
            regolith_engine::contact::pairs::PAIR_NAMES.join(" | "),
        ),
        ("{packings}", PACKING_NAMES.join(" | ")),
        ("{wall_kinds}", super::WALL_KIND_NAMES.join(" | ")),
        ("{dofs}", super::DOF_NAMES.join(" | ")),
        ("{body_classes}", super::BODY_CLASS_NAMES.join(" | ")),
        ("{modes}", CONTROL_MODES.join(" | ")),
        ("{frame_formats}", FRAME_FORMAT_NAMES.join(" | ")),
        (
            "{observers}",
            regolith_testbeds::observe::addable_names().join(" | "),
        ),
    ]
}

/// `text` with every placeholder replaced by its list.
pub fn expand(text: &str) -> String {
    if !text.contains('{') {
        return text.to_string();
    }
    let mut out = text.to_string();
    for (placeholder, list) in lists() {
        if out.contains(placeholder) {
            out = out.replace(placeholder, &list);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placeholders_become_the_registries_lists() {
        let s = expand("a = 1  # {integrators}; {models}; {frame_formats}");
        assert!(s.contains(&INTEGRATOR_NAMES.join(" | ")), "{s}");
        for law in Model::NAMES {
            assert!(s.contains(law), "{s}");
        }
        assert!(!s.contains('{'), "{s}");
        // Text without placeholders (inline tables included) is left alone.
        assert_eq!(expand("m = { vx = 1 }"), "m = { vx = 1 }");
    }
}
