//! The contact laws' own keys at the top of `[material]` (`kn`, `kt`, `young`, `poisson`, and
//! whatever a new law registers), for the kinds read through the serde schema (`bed`,
//! `custom`, `wheel`). No key is typed here: they come from the engine's law registry
//! ([`Model::all_keys`]), so a new law's keys work in a scenario file with no edit in this
//! crate. They are taken out of the file's table before serde reads the rest, range-checked
//! with the other material keys ([`check`]) and written back into the resolved file.

use super::appendage::num;
use super::validate::Checker;
use super::{ScenarioError, ScenarioErrors};
use regolith_engine::contact::{LawParams, Model};
use toml::Value;

/// The names of the registered law keys, in registry order (`material.<name>`).
pub fn names() -> Vec<&'static str> {
    Model::all_keys().into_iter().map(|k| k.name).collect()
}

/// Removes every registered law key from `table`'s `[material]` and reads it as a number.
/// The range checks come later, with the other material keys ([`check`]).
pub fn take(table: &mut toml::Table) -> Result<LawParams, ScenarioErrors> {
    let mut law = LawParams::default();
    let Some(Value::Table(material)) = table.get_mut("material") else {
        return Ok(law);
    };
    let mut errs = Vec::new();
    for key in Model::all_keys() {
        let Some(v) = material.remove(key.name) else {
            continue;
        };
        match num(&v) {
            Ok(x) => {
                law.set(key.name, x);
            }
            Err(m) => errs.push(ScenarioError::new(&format!("material.{}", key.name), m)),
        }
    }
    if errs.is_empty() {
        Ok(law)
    } else {
        Err(ScenarioErrors(errs))
    }
}

/// The value of `key` in `law`, or the registry's default for it (NaN: no law has it).
pub fn value(law: &LawParams, key: &str) -> f64 {
    law.value_or_default(key)
}

/// Every registered law key, in registry order, at its value in `law` or its default: the
/// resolved form (the same whatever order the file gave the keys in).
pub fn with_defaults(law: &LawParams) -> LawParams {
    let mut out = LawParams::default();
    for key in Model::all_keys() {
        out.set(key.name, value(law, key.name));
    }
    out
}

/// Checks each registered key of `law` against its range (the message names the key, the
/// value and the range), in registry order.
pub(crate) fn check(c: &mut Checker, law: &LawParams) {
    for key in Model::all_keys() {
        c.in_range(&format!("material.{}", key.name), value(law, key.name));
    }
}

/// Writes every key of `law` into the resolved file's `[material]` table.
pub fn write(material: &mut toml::Table, law: &LawParams) {
    for (key, v) in with_defaults(law).entries() {
        material.insert((*key).into(), Value::Float(*v));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// Every registered key, given at the top of `[material]`, reaches the law's values and
    /// the resolved file, and is range-checked, with no key named here.
    #[test]
    fn every_registered_law_key_is_read_checked_and_written() {
        for key in Model::all_keys() {
            let v = if key.range.contains(key.default * 0.5) {
                key.default * 0.5
            } else {
                key.default
            };
            let text = format!("scenario = \"bed\"\n[material]\n{} = {v:?}\n", key.name);
            let s = Scenario::from_toml(&text, "test", &[]).expect("loads");
            assert_eq!(s.spec.material.law_value(key.name), v, "{}", key.name);
            let printed = s.to_toml();
            assert!(
                printed.contains(&format!("{} = {v:?}", key.name)),
                "{}: {printed}",
                key.name
            );
            let again = Scenario::from_toml(&printed, "resolved", &[]).expect("reloads");
            assert_eq!(again.spec.material, s.spec.material, "{}", key.name);
            let bad = format!("scenario = \"bed\"\n[material]\n{} = -1\n", key.name);
            let e = Scenario::from_toml(&bad, "test", &[])
                .unwrap_err()
                .to_string();
            assert!(
                e.contains(&format!("material.{} = -1: must be", key.name)),
                "{}: {e}",
                key.name
            );
        }
    }

    #[test]
    fn a_misspelt_law_key_gets_the_closest_registered_one() {
        let e = Scenario::from_toml("scenario = \"bed\"\n[material]\nyuong = 1e7\n", "t", &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("material.yuong") && e.contains("`young`"), "{e}");
        let e = Scenario::from_toml("scenario = \"bed\"\n[material]\nkn = \"x\"\n", "t", &[])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("material.kn") && e.contains("expected a number"),
            "{e}"
        );
    }

    /// The engine's test-only `toy` law (registered with the `toy-law` feature: `cargo test
    /// -p regolith-io --features toy-law`) works at the top of `[material]` through this
    /// crate untouched: its key is read, checked, printed and reaches the world.
    #[cfg(feature = "toy-law")]
    #[test]
    fn a_new_laws_key_works_at_the_top_of_material() {
        let text = "scenario = \"bed\"\n[material]\nmodel = \"toy\"\nk_toy = 3e4\n";
        let s = Scenario::from_toml(text, "test", &[]).expect("loads");
        assert!(s.to_toml().contains("k_toy = 30000.0"));
        let m = s.material();
        assert_eq!(m.model.name(), "toy");
        assert_eq!(m.model.stiffness_for_dt(1.0), 3e4);
        let bad = "scenario = \"bed\"\n[material]\nmodel = \"toy\"\nk_toy = 0\n";
        let e = Scenario::from_toml(bad, "test", &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("material.k_toy = 0: must be > 0"), "{e}");
        let typo = "scenario = \"bed\"\n[material]\nmodel = \"toy\"\nk_tyo = 3e4\n";
        let e = Scenario::from_toml(typo, "test", &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("`k_toy`"), "{e}");
    }

    /// The same `toy` law in a key-table kind (the pendulum): its key at the top of
    /// `[material]` is read into the bed's material, printed, range-checked and reaches the
    /// world's law, with no key typed in this crate.
    #[cfg(feature = "toy-law")]
    #[test]
    fn a_new_laws_key_works_in_a_key_table_kind() {
        use regolith_testbeds::pendulum::PendulumParams;
        let text = "scenario = \"pendulum\"\n[material]\nmodel = \"toy\"\nk_toy = 3e4\n";
        let s = Scenario::from_toml(text, "test", &[]).expect("loads");
        let material = |s: &Scenario| {
            let p = s
                .appendage
                .as_ref()
                .and_then(|a| a.params::<PendulumParams>());
            p.expect("a pendulum").material
        };
        let m = material(&s).material();
        assert_eq!(m.model.name(), "toy");
        assert_eq!(m.model.stiffness_for_dt(1.0), 3e4);
        let printed = s.to_toml();
        assert!(printed.contains("k_toy = 30000.0"), "{printed}");
        let again = Scenario::from_toml(&printed, "resolved", &[]).expect("reloads");
        assert_eq!(material(&again), material(&s));
        let bad = "scenario = \"pendulum\"\n[material]\nmodel = \"toy\"\nk_toy = 0\n";
        let e = Scenario::from_toml(bad, "test", &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("material.k_toy = 0"), "{e}");
        let typo = "scenario = \"pendulum\"\n[material]\nk_tyo = 3e4\n";
        let e = Scenario::from_toml(typo, "test", &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("`material.k_toy`"), "{e}");
    }
}
