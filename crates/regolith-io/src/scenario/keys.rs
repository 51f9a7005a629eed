//! The key schema of scenario files, used before deserialisation to reject unknown keys with
//! their full path and the closest valid key, and to apply `--set KEY=VALUE` overrides.

use super::ScenarioError;
use toml::Value;

/// Valid keys of each table of a schema-kind scenario file (`bed`, `custom`, `wheel`). `[]`
/// marks the entries of an array of tables. Keep in step with the serde structs in
/// [`super::schema`] (a unit test checks that every key a resolved scenario writes is listed
/// here) and with the kinds' key descriptions (`specs`: `key_tests.rs` checks both ways).
/// `[material]` lists here only its own keys: [`tables`] adds the contact laws' keys from the
/// engine's registry ([`super::law_keys`]).
const FIXED_TABLES: &[(&str, &[&str])] = &[
    (
        "",
        &[
            "scenario",
            "dt",
            "duration",
            "settle_time",
            "thickness",
            "gravity",
            "integrator",
            "start_from",
            "start_from_bodies",
            "skin",
            "output",
            "material",
            "bed",
            "walls",
            "grains",
            "bodies",
            "wheel",
            "control",
            "observe",
            "filter",
            "photoelastic",
        ],
    ),
    (
        "output",
        &[
            "interval",
            "frames",
            "frame_formats",
            "render",
            "photoelastic",
            "report",
            "observers",
            "checkpoint",
            "save_state",
            "bed_cache",
        ],
    ),
    ("photoelastic", &super::photoelastic::KEYS),
    (
        "material",
        &[
            "density",
            "model",
            "cn",
            "ct",
            "restitution",
            "friction",
            "wall_friction",
            "body_friction",
            "rolling_friction",
        ],
    ),
    (
        "bed",
        &[
            "length",
            "depth",
            "radius",
            "radius_min",
            "radius_max",
            "packing",
            "seed",
            "gap",
        ],
    ),
    ("walls", &["friction", "kind", "height"]),
    (
        "wheel",
        &[
            "radius",
            "lugs",
            "lug_length",
            "lug_width",
            "mass",
            "inertia",
            "load",
            "friction",
            "x0",
        ],
    ),
    (
        "control",
        &[
            "mode",
            "omega",
            "slip",
            "traction_load",
            "gain",
            "torque",
            "hold_height",
        ],
    ),
    ("observe", &["high_force"]),
    ("filter", &["window", "order"]),
    ("walls[]", &["from", "to", "remove_at"]),
    ("grains[]", &["x", "y", "vx", "vy", "omega", "radius"]),
    (
        "bodies[]",
        &[
            "name",
            "circles",
            "polygon",
            "circle_radius",
            "centroid",
            "mass",
            "inertia",
            "motion",
            "velocity",
            "omega",
            "gravity",
            "class",
        ],
    ),
    ("bodies[].motion", &["vx", "vy", "omega"]),
];

/// Valid keys of each table of a schema-kind scenario file, as [`FIXED_TABLES`] with the law
/// registry's keys in `[material]` after `model`.
pub fn tables() -> &'static [(&'static str, &'static [&'static str])] {
    static TABLES: std::sync::OnceLock<Vec<(&'static str, &'static [&'static str])>> =
        std::sync::OnceLock::new();
    TABLES.get_or_init(|| {
        FIXED_TABLES
            .iter()
            .map(|&(table, keys)| {
                if table != "material" {
                    return (table, keys);
                }
                let mut all: Vec<&'static str> = Vec::new();
                for key in keys {
                    all.push(key);
                    if *key == "model" {
                        all.extend(super::law_keys::names());
                    }
                }
                let all: &'static [&'static str] = Vec::leak(all);
                (table, all)
            })
            .collect()
    })
}

fn keys_of(table: &str) -> Option<&'static [&'static str]> {
    tables().iter().find(|(t, _)| *t == table).map(|(_, k)| *k)
}

/// Levenshtein edit distance between two strings.
pub fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0usize; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The valid key closest to a misspelt `key`, when it is close enough to be a slip (at most a
/// third of its letters, at least 2, changed): the one suggestion rule of every key message.
pub fn closest<'a>(key: &str, valid: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    valid
        .into_iter()
        .map(|k| (levenshtein(key, k), k))
        .min_by_key(|(d, _)| *d)
        .filter(|(d, _)| *d <= (key.chars().count() / 3).max(2))
        .map(|(_, k)| k)
}

pub(crate) fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// How a table is headed in a file: `[bed]`, `[[grains]]`, `bodies[i].motion`.
fn table_label(table: &str) -> String {
    match table.strip_suffix("[]") {
        Some(a) if !a.contains("[]") => format!("[[{a}]]"),
        _ if table.contains("[]") => table.replace("[]", "[i]"),
        _ => format!("[{table}]"),
    }
}

/// The message for an unknown key. Suggestions come only from the keys of the same table
/// (a close spelling); a key that is valid elsewhere is said to be so, since TOML puts every
/// key after a `[table]` header into that table (a common slip for top-level keys).
fn suggestion(table: &str, key: &str) -> String {
    let valid = keys_of(table).unwrap_or(&[]);
    let here = if table.is_empty() {
        "unknown top-level key".to_string()
    } else {
        format!("unknown key in {}", table_label(table))
    };
    let top = keys_of("").unwrap_or(&[]);
    if !table.is_empty() && top.contains(&key) {
        return format!(
            "{here} (valid: {}); {key} is a top-level key: put it above the first [table] \
             header",
            valid.join(", ")
        );
    }
    if let Some(k) = closest(key, valid.iter().copied()) {
        return format!("{here}; did you mean `{k}`?");
    }
    let elsewhere: Vec<String> = tables()
        .iter()
        .filter(|(t, ks)| *t != table && !t.is_empty() && ks.contains(&key))
        .map(|(t, _)| {
            format!(
                "{} (`{}`)",
                table_label(t),
                join(&t.replace("[]", "[i]"), key)
            )
        })
        .collect();
    if elsewhere.is_empty() {
        format!("{here} (valid: {})", valid.join(", "))
    } else {
        format!(
            "{here} (valid: {}); {key} is a key of {}",
            valid.join(", "),
            elsewhere.join(", ")
        )
    }
}

/// Checks every key of `root` against [`tables`]; returns one error per unknown key.
pub fn check_unknown(root: &toml::Table) -> Vec<ScenarioError> {
    let mut errs = Vec::new();
    walk(root, "", "", &mut errs);
    errs
}

fn walk(t: &toml::Table, schema: &str, path: &str, errs: &mut Vec<ScenarioError>) {
    let valid = keys_of(schema).unwrap_or(&[]);
    for (k, v) in t {
        let p = join(path, k);
        if !valid.contains(&k.as_str()) {
            errs.push(ScenarioError::new(&p, suggestion(schema, k)));
            continue;
        }
        let sub = join(schema, k);
        match v {
            Value::Table(inner) if keys_of(&sub).is_some() => walk(inner, &sub, &p, errs),
            Value::Array(items) if keys_of(&format!("{sub}[]")).is_some() => {
                for (i, item) in items.iter().enumerate() {
                    if let Value::Table(inner) = item {
                        walk(inner, &format!("{sub}[]"), &format!("{p}[{i}]"), errs);
                    }
                }
            }
            _ => {}
        }
    }
}

/// Parses one `KEY=VALUE` override: the value is read as a TOML value (number, string, array,
/// boolean, inline table) and taken as a plain string when it is not valid TOML.
pub fn parse_set(arg: &str) -> Result<(String, Value), ScenarioError> {
    let Some((key, raw)) = arg.split_once('=') else {
        return Err(ScenarioError::new(
            arg,
            "--set expects KEY=VALUE (e.g. --set bed.length=0.2)".into(),
        ));
    };
    let key = key.trim().to_string();
    if key.is_empty() || key.split('.').any(|s| s.is_empty()) {
        return Err(ScenarioError::new(
            &key,
            format!("--set `{arg}`: the key must be a dotted path such as material.kn"),
        ));
    }
    let raw = raw.trim();
    let value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut t) => t.remove("v").unwrap_or_else(|| Value::String(raw.into())),
        Err(_) => Value::String(raw.to_string()),
    };
    Ok((key, value))
}

/// Keys that exclude each other: an override of the first removes the others from the file,
/// so that `--set material.restitution=0.5` works on a file that gives `cn` and `ct`.
pub const EXCLUSIVE: &[(&str, &[&str])] = &[
    ("bed.radius", &["bed.radius_min", "bed.radius_max"]),
    ("bed.radius_min", &["bed.radius"]),
    ("bed.radius_max", &["bed.radius"]),
    ("material.restitution", &["material.cn", "material.ct"]),
    ("material.cn", &["material.restitution"]),
    ("material.ct", &["material.restitution"]),
];

/// Applies `--set KEY=VALUE` overrides in order. An override may replace a key of the file
/// that it excludes ([`EXCLUSIVE`]: `--set bed.radius=...` on a polydisperse file), but two
/// overrides that exclude each other are refused, since the order of the options should not
/// silently decide which one is dropped.
pub fn apply_sets(root: &mut toml::Table, sets: &[String]) -> Result<(), ScenarioError> {
    let mut given: Vec<(String, &str)> = Vec::new();
    for arg in sets {
        let (key, value) = parse_set(arg)?;
        if let Some((_, others)) = EXCLUSIVE.iter().find(|(k, _)| *k == key) {
            if let Some((other, earlier)) = given.iter().find(|(g, _)| others.contains(&g.as_str()))
            {
                return Err(ScenarioError::new(
                    &key,
                    format!(
                        "--set {arg} conflicts with --set {earlier}: {key} and {other} cannot \
                         be given together; give one or the other"
                    ),
                ));
            }
        }
        apply_set(root, &key, value)?;
        given.push((key, arg));
    }
    Ok(())
}

/// Sets `key` (dotted) to `value` in `root`, creating tables on the way, and removes the keys
/// it excludes ([`EXCLUSIVE`]).
pub fn apply_set(root: &mut toml::Table, key: &str, value: Value) -> Result<(), ScenarioError> {
    if let Some((_, others)) = EXCLUSIVE.iter().find(|(k, _)| *k == key) {
        for other in others.iter() {
            let (table, leaf) = other.split_once('.').expect("dotted");
            if let Some(Value::Table(t)) = root.get_mut(table) {
                t.remove(leaf);
            }
        }
    }
    let parts: Vec<&str> = key.split('.').collect();
    let mut t = root;
    for (n, part) in parts[..parts.len() - 1].iter().enumerate() {
        let entry = t
            .entry(part.to_string())
            .or_insert_with(|| Value::Table(toml::Table::new()));
        match entry {
            Value::Table(inner) => t = inner,
            _ => {
                return Err(ScenarioError::new(
                    key,
                    format!(
                        "--set cannot go inside `{}`, which is not a table",
                        parts[..=n].join(".")
                    ),
                ))
            }
        }
    }
    t.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levenshtein_basics() {
        assert_eq!(levenshtein("radus", "radius"), 1);
        assert_eq!(levenshtein("", "abc"), 3);
        assert_eq!(levenshtein("kitten", "sitting"), 3);
    }

    #[test]
    fn unknown_keys_get_paths_and_suggestions() {
        let t: toml::Table =
            toml::from_str("scenario = 'bed'\n[bed]\nradus = 1\n[[grains]]\nxx = 1\n").unwrap();
        let e = check_unknown(&t);
        assert_eq!(e.len(), 2);
        assert_eq!(e[0].key, "bed.radus");
        assert!(e[0].message.contains("`radius`"), "{}", e[0].message);
        assert_eq!(e[1].key, "grains[0].xx");
        let t: toml::Table = toml::from_str("scenario = 'bed'\npacking = 'hcp'\n").unwrap();
        let e = check_unknown(&t);
        assert!(e[0].message.contains("bed.packing"), "{}", e[0].message);
    }

    #[test]
    fn set_parses_toml_or_string() {
        let (k, v) = parse_set("material.kn=2e4").unwrap();
        assert_eq!(k, "material.kn");
        assert_eq!(v.as_float(), Some(2e4));
        let (_, v) = parse_set("bed.packing=square").unwrap();
        assert_eq!(v.as_str(), Some("square"));
        let mut t = toml::Table::new();
        apply_set(&mut t, "bed.seed", Value::Integer(3)).unwrap();
        assert_eq!(t["bed"]["seed"].as_integer(), Some(3));
        assert!(apply_set(&mut t, "bed.seed.x", Value::Integer(3)).is_err());
        apply_set(&mut t, "bed.radius_min", Value::Float(1e-3)).unwrap();
        apply_set(&mut t, "bed.radius", Value::Float(2e-3)).unwrap();
        assert!(t["bed"].get("radius_min").is_none());
    }
}
