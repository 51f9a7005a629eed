//! `[material.pair.<pair>]`: contact parameters per material pair, for every kind that builds
//! its material from `[material]`. Read from the file before the kind's own keys (each kind
//! then carries the result), checked against the law's keys from the engine's registry:
//! a pair table takes the chosen law's keys, the damping keys, `friction` and
//! `rolling_friction`.

use super::appendage::num;
use super::keyspec::{Bound, KeySpec, KeyType, Range, DIMENSIONLESS, NO_UNIT};
use super::{ScenarioError, ScenarioErrors};
use regolith_engine::contact::pairs::PAIR_NAMES;
use regolith_engine::contact::{LawKey, LawRange, Model};
use regolith_testbeds::pair_materials::{PairOverride, PairOverrides};
use regolith_testbeds::params::{ContactModel, Keyword};
use toml::Value;

/// The key under `material` that holds the pair tables.
const PAIR: &str = "pair";

/// A law key's range as a key table writes it.
pub fn range_of(r: &LawRange) -> Range {
    let end = |v: f64, open: bool| match (v.is_finite(), open) {
        (false, _) => Bound::Unbounded,
        (true, true) => Bound::Open(v),
        (true, false) => Bound::Closed(v),
    };
    Range::Interval(end(r.min, r.min_open), end(r.max, r.max_open))
}

/// `key` as a `'static` name (a key table's names are static; the registry's keys are
/// joined to their prefix once each and kept).
pub fn static_key(key: String) -> &'static str {
    use std::collections::HashSet;
    use std::sync::{Mutex, OnceLock};
    static NAMES: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut names = NAMES
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(k) = names.get(key.as_str()) {
        return k;
    }
    let k: &'static str = Box::leak(key.into_boxed_str());
    names.insert(k);
    k
}

/// The key table row of a law key under `prefix` (`material`).
pub fn law_key_spec(prefix: &str, k: &LawKey) -> KeySpec {
    KeySpec::real(
        static_key(format!("{prefix}.{}", k.name)),
        k.unit,
        range_of(&k.range),
        k.meaning,
    )
    .source(k.source)
}

/// The keys a pair table takes besides the law's own: the damping, the friction and the
/// rolling friction of the pair.
fn shared_pair_specs(prefix: &str) -> Vec<KeySpec> {
    let key = |k: &str| static_key(format!("{prefix}.{k}"));
    vec![
        KeySpec::real(
            key("restitution"),
            DIMENSIONLESS,
            Range::above_to(0.0, 1.0),
            "head-on coefficient of restitution of the pair (sets its damping)",
        ),
        KeySpec::real(
            key("cn"),
            "N s/m",
            Range::NON_NEGATIVE,
            "normal damping C_n of the pair",
        ),
        KeySpec::real(
            key("ct"),
            "N s/m",
            Range::NON_NEGATIVE,
            "tangential damping C_t of the pair",
        ),
        KeySpec::real(
            key("friction"),
            DIMENSIONLESS,
            Range::NON_NEGATIVE,
            "friction coefficient of the pair",
        ),
        KeySpec::real(
            key("rolling_friction"),
            DIMENSIONLESS,
            Range::NON_NEGATIVE,
            "rolling friction mu_r of the pair (0: none; its rolling stiffness follows its kn)",
        ),
    ]
}

/// The rows of the key reference for the pair tables (`<pair>` stands for a pair name).
pub fn pair_specs() -> Vec<KeySpec> {
    let prefix = "material.pair.<pair>";
    let mut k = vec![
        KeySpec::other(
            "material.pair.<pair>",
            KeyType::Table,
            NO_UNIT,
            "keys replacing [material]'s for one pair type: {pairs}",
        )
        .default("none: one law for every pair"),
        KeySpec::real(
            "material.pair.split_radius",
            "m",
            Range::POSITIVE,
            "grains below this radius are small, the others large (size-class tables)",
        )
        .default("midway between the smallest and largest grain radius"),
    ];
    let same = |s: KeySpec| s.default("[material]'s value");
    k.extend(shared_pair_specs(prefix).into_iter().map(same));
    for key in Model::all_keys() {
        k.push(same(law_key_spec(prefix, key)));
    }
    k
}

/// Removes `material.pair` from `table` and reads it: the pair tables, each key checked
/// against the law `material.model` names (the default law when unset). Absent: no tables.
pub fn take(table: &mut toml::Table) -> Result<PairOverrides, ScenarioErrors> {
    let Some(Value::Table(material)) = table.get_mut("material") else {
        return Ok(PairOverrides::default());
    };
    let Some(pairs) = material.remove(PAIR) else {
        return Ok(PairOverrides::default());
    };
    let model = material
        .get("model")
        .and_then(Value::as_str)
        .unwrap_or(ContactModel::default().name())
        .to_string();
    let Value::Table(pairs) = pairs else {
        return Err(ScenarioError::new(
            "material.pair",
            format!(
                "expected a table of pair tables ({})",
                PAIR_NAMES.join(", ")
            ),
        )
        .into());
    };
    let mut out = PairOverrides::default();
    let mut errs = Vec::new();
    for (name, v) in &pairs {
        let key = format!("material.pair.{name}");
        if name == "split_radius" {
            match checked(&key, v, &pair_specs()[1]) {
                Ok(r) => out.split_radius = Some(r),
                Err(e) => errs.push(e),
            }
            continue;
        }
        let Some(k) = PAIR_NAMES.iter().position(|n| n == name) else {
            errs.push(ScenarioError::new(
                &key,
                format!(
                    "unknown pair `{name}`; pairs: {} (and split_radius)",
                    PAIR_NAMES.join(", ")
                ),
            ));
            continue;
        };
        match pair_table(&key, v, &model) {
            Ok(p) => out.pairs[k] = Some(p),
            Err(mut e) => errs.append(&mut e),
        }
    }
    if out.split_radius.is_some() && !out.has_size_classes() {
        errs.push(ScenarioError::new(
            "material.pair.split_radius",
            "splits grains into size classes, but no size-class table (small-small, \
             small-large, large-large) is given"
                .into(),
        ));
    }
    if errs.is_empty() {
        Ok(out)
    } else {
        Err(ScenarioErrors(errs))
    }
}

/// One pair table at `key`, for law `model`.
fn pair_table(key: &str, v: &Value, model: &str) -> Result<PairOverride, Vec<ScenarioError>> {
    let Value::Table(t) = v else {
        return Err(vec![ScenarioError::new(
            key,
            "expected a table of material keys".into(),
        )]);
    };
    let law_keys = Model::keys_of(model).unwrap_or(&[]);
    let mut specs = shared_pair_specs(key);
    specs.extend(law_keys.iter().map(|k| law_key_spec(key, k)));
    let mut p = PairOverride::default();
    let mut errs = Vec::new();
    for (name, value) in t {
        let full = format!("{key}.{name}");
        let Some(spec) = specs.iter().find(|s| s.key == full) else {
            let allowed: Vec<&str> = specs
                .iter()
                .map(|s| s.key.rsplit('.').next().unwrap_or(s.key))
                .collect();
            errs.push(ScenarioError::new(
                &full,
                format!(
                    "not a key of a pair table of the {model} law; keys: {}",
                    allowed.join(", ")
                ),
            ));
            continue;
        };
        match checked(&full, value, spec) {
            Ok(x) if name == "friction" => p.friction = Some(x),
            Ok(x) if name == "rolling_friction" => p.rolling_friction = Some(x),
            Ok(x) => {
                let static_name = spec.key.rsplit('.').next().unwrap_or(spec.key);
                p.law.set(static_name, x);
            }
            Err(e) => errs.push(e),
        }
    }
    if errs.is_empty() {
        Ok(p)
    } else {
        Err(errs)
    }
}

/// The number at `key`, inside the range of `spec`.
fn checked(key: &str, v: &Value, spec: &KeySpec) -> Result<f64, ScenarioError> {
    let x = num(v).map_err(|m| ScenarioError::new(key, m))?;
    match spec.out_of_range(x) {
        Some(m) => Err(ScenarioError::new(key, m)),
        None => Ok(x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use regolith_engine::contact::pairs::{GRAIN_WALL, SMALL_LARGE};

    fn read(text: &str) -> Result<PairOverrides, String> {
        let mut t: toml::Table = toml::from_str(text).expect("toml");
        take(&mut t).map_err(|e| e.to_string())
    }

    #[test]
    fn pair_tables_are_read_and_removed() {
        let text = "[material]\nkn = 1e4\n[material.pair.grain_wall]\nrestitution = 0.5\n\
                    friction = 0.2\nrolling_friction = 0.1\n[material.pair.\"small-large\"]\nkn = 2e4\n";
        let mut t: toml::Table = toml::from_str(text).unwrap();
        let p = take(&mut t).unwrap();
        assert!(!t["material"].as_table().unwrap().contains_key("pair"));
        let wall = p.pairs[GRAIN_WALL as usize].unwrap();
        assert_eq!(wall.law.get("restitution"), Some(0.5));
        assert_eq!(wall.friction, Some(0.2));
        assert_eq!(wall.rolling_friction, Some(0.1));
        assert_eq!(
            p.pairs[SMALL_LARGE as usize].unwrap().law.get("kn"),
            Some(2e4)
        );
        // What the resolved file writes reads back the same.
        let again = read(&format!("[material]\n{}", p.to_toml())).unwrap();
        assert_eq!(again, p);
    }

    #[test]
    fn bad_pair_keys_name_the_key_the_value_and_the_range() {
        let e = read("[material.pair.grain_wall]\nrestitution = 1.5\n").unwrap_err();
        assert_eq!(
            e,
            "material.pair.grain_wall.restitution = 1.5: must be in (0, 1]"
        );
        let e = read("[material.pair.grain_wall]\nfriction = -1\n").unwrap_err();
        assert!(
            e.starts_with("material.pair.grain_wall.friction = -1: must be >= 0"),
            "{e}"
        );
        let e = read("[material.pair.grain_wal]\nfriction = 1\n").unwrap_err();
        assert!(e.contains("unknown pair `grain_wal`"), "{e}");
        // A Hertz key in a linear material's pair table.
        let e = read("[material.pair.grain_wall]\nyoung = 1e7\n").unwrap_err();
        assert!(
            e.contains("not a key of a pair table of the linear law"),
            "{e}"
        );
        let e = read(
            "[material]\nmodel = \"hertz_mindlin\"\n[material.pair.grain_body]\npoisson = 0.7\n",
        )
        .unwrap_err();
        assert_eq!(
            e,
            "material.pair.grain_body.poisson = 0.7: must be in (-1, 0.5]"
        );
        let e = read("[material.pair]\nsplit_radius = 0.002\n").unwrap_err();
        assert!(e.contains("no size-class table"), "{e}");
    }
}
