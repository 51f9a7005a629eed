//! The key tables: complete for every kind, in step with the schema, and the one source of
//! range messages, type messages, suggestions and printed comments.

use super::keys::tables;
use super::keyspec::{KeyType, Range};
use super::kinds::Kind;
use super::{builtin, Scenario};

/// The kinds users see (the test-only demo kind declares bare fields, as a kind may).
fn user_kinds() -> impl Iterator<Item = Kind> {
    Kind::all().filter(|k| k.name() != "drop")
}

#[test]
fn every_key_of_every_kind_has_type_unit_range_and_meaning() {
    for kind in user_kinds() {
        let specs = kind.key_specs();
        assert!(specs.len() > 10, "{kind:?}");
        for s in &specs {
            let at = format!("{}: {}", kind.name(), s.key);
            assert!(!s.unit.is_empty(), "{at}: no unit (or dimensionless/none)");
            assert!(!s.meaning.trim().is_empty(), "{at}: no meaning");
            assert!(!s.default.is_empty(), "{at}: no default (or -)");
            match (s.ty, s.range) {
                (_, Range::Unset) => panic!("{at}: no range"),
                (KeyType::Real | KeyType::Integer, Range::Interval(..)) => {}
                (KeyType::Real | KeyType::Integer, r) => panic!("{at}: a number with range {r:?}"),
                (KeyType::Keyword(names), Range::Keywords) => assert!(!names().is_empty(), "{at}"),
                (KeyType::Keyword(_), r) => panic!("{at}: a keyword with range {r:?}"),
                _ => {}
            }
        }
        let mut keys: Vec<&str> = specs.iter().map(|s| s.key).collect();
        keys.sort();
        let n = keys.len();
        keys.dedup();
        assert_eq!(keys.len(), n, "{kind:?}: a key described twice");
    }
}

/// Leaf keys of the schema's tables (`bed.radius`, `grains[].x`).
fn schema_leaves() -> Vec<String> {
    let names: Vec<&str> = tables().iter().map(|(t, _)| *t).collect();
    let mut out = Vec::new();
    for (table, keys) in tables() {
        for k in keys.iter() {
            let path = super::keys::join(table, k);
            let is_table = names
                .iter()
                .any(|t| *t == path || *t == format!("{path}[]"));
            if !is_table {
                out.push(path);
            }
        }
    }
    out
}

#[test]
fn schema_kinds_describe_exactly_the_schema_keys() {
    let leaves = schema_leaves();
    let mut described: Vec<String> = Vec::new();
    for kind in user_kinds().filter(|k| !k.has_key_table()) {
        for s in kind.key_specs() {
            let table = s.key.split('.').next().unwrap_or("");
            // `[photoelastic]` and the pair tables are read outside the schema.
            let known = leaves.iter().any(|l| l == s.key)
                || s.key == "bodies[].motion"
                || table == "photoelastic"
                || s.key.starts_with("material.pair.");
            assert!(known, "{}: {} is no key of the schema", kind.name(), s.key);
            described.push(s.key.to_string());
        }
    }
    for leaf in leaves.iter().filter(|l| !l.starts_with("photoelastic.")) {
        let skip = ["scenario"].contains(&leaf.as_str());
        assert!(
            skip || described.contains(leaf),
            "{leaf} has no description"
        );
    }
}

#[test]
fn schema_defaults_are_read_from_the_code() {
    let wheel = Kind::from_name("wheel").unwrap().key_specs();
    let get = |k: &str| {
        wheel
            .iter()
            .find(|s| s.key == k)
            .unwrap()
            .default
            .to_string()
    };
    assert_eq!(get("wheel.radius"), "0.1");
    assert_eq!(get("output.frames"), "0.5");
    assert_eq!(get("material.kn"), "10000.0");
}

fn err(text: &str, sets: &[&str]) -> String {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match Scenario::from_toml(text, "test.toml", &sets) {
        Ok(_) => panic!("accepted: {text} {sets:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_table_kind_names_the_key_the_value_and_the_range() {
    let p = "scenario = \"pendulum\"\n";
    assert_eq!(
        err(p, &["pendulum.width=-0.01"]),
        "pendulum.width = -0.01: must be > 0 m (allowed: (0, inf))"
    );
    assert_eq!(
        err(p, &["material.restitution=1.5"]),
        "material.restitution = 1.5: must be in (0, 1]"
    );
    assert_eq!(
        err(p, &["pendulum.omega=\"fast\""]),
        "pendulum.omega: expected a number, found a string \"fast\""
    );
    let e = err(p, &["pendulum.omgea=3"]);
    assert!(
        e.contains("pendulum.omgea") && e.contains("`pendulum.omega`"),
        "{e}"
    );
}

#[test]
fn a_schema_kind_names_the_key_the_value_and_the_range() {
    let w = "scenario = \"wheel\"\n";
    assert_eq!(
        err(w, &["wheel.radius=-1"]),
        "wheel.radius = -1: must be > 0 m (allowed: (0, inf))"
    );
    assert_eq!(
        err(w, &["control.slip=1.5"]),
        "control.slip = 1.5: must be in [0, 1)"
    );
    assert_eq!(
        err(w, &["wheel.radius=\"big\""]),
        "wheel.radius: expected a number, found a string \"big\""
    );
    let e = err(w, &["wheel.radus=0.1"]);
    assert!(e.contains("wheel.radus") && e.contains("`radius`"), "{e}");
}

#[test]
fn printed_builtins_comment_every_key_and_load_again() {
    for name in builtin::names() {
        let text = builtin::text(name).unwrap();
        let mut first_entry = true;
        let mut arrays: Vec<&str> = Vec::new();
        for line in text.lines() {
            let t = line.trim();
            if let Some(rest) = t.strip_prefix("[[") {
                let name = rest.split("]]").next().unwrap();
                first_entry = !arrays.contains(&name);
                arrays.push(name);
            } else if t.starts_with('[') {
                first_entry = true;
            }
            let assignment = t.contains('=') && !t.starts_with('#') && !t.starts_with('[');
            if assignment && first_entry {
                assert!(line.contains('#'), "{name}: `{line}` has no comment");
            }
        }
        Scenario::from_toml(text, name, &[]).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn comments_name_a_unit_once() {
    // A meaning that carries its unit is not given it a second time.
    for name in builtin::names() {
        let s = Scenario::builtin(name, &[]).unwrap();
        for text in [builtin::text(name).unwrap().to_string(), s.to_toml()] {
            for line in text.lines() {
                let Some((_, comment)) = line.split_once('#') else {
                    continue;
                };
                for unit in [
                    "[s]", "[m]", "[Hz]", "[kg/m^3]", "[N/m]", "[rad]", "[cycles]",
                ] {
                    assert!(
                        !comment.contains(&format!("{unit} {unit}")),
                        "{name}: {unit} twice in `{line}`"
                    );
                }
                assert!(
                    !comment.contains("[cycles] (motor group)"),
                    "{name}: a unit inside a meaning that has one: `{line}`"
                );
            }
        }
    }
}
