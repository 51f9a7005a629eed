//! The `[material.pair.<pair>]` tables of a scenario: per pair type (grain-wall, grain-body,
//! and the size classes of a bidisperse bed), the material keys that replace `[material]`'s
//! for that pair. Absent, the material is a single law and nothing changes; present, they
//! resolve to the engine's [`PairMaterials`] table.

use crate::params::ContactModel;
use regolith_engine::contact::pairs::{
    PairMaterials, SizeClasses, GRAIN_GRAIN, LARGE_LARGE, PAIR_NAMES, PAIR_TYPES, SMALL_LARGE,
};
use regolith_engine::contact::{Friction, LawParams, Rolling};

/// The keys that set a law's damping: one of them in a pair table replaces all of the
/// material's.
pub const DAMPING_KEYS: [&str; 3] = ["restitution", "cn", "ct"];

/// What one pair table sets: law keys (and damping keys) by name, the friction and the
/// rolling friction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairOverride {
    /// Law and damping keys given, by name.
    pub law: LawParams,
    /// `friction` of the pair.
    pub friction: Option<f64>,
    /// `rolling_friction` mu_r of the pair (its rolling stiffness is the default for the
    /// pair's `kn`, as the material's is for its own).
    pub rolling_friction: Option<f64>,
}

/// Every pair table of a scenario, by pair type ([`PAIR_NAMES`] order), and the radius that
/// splits the size classes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairOverrides {
    /// The table of each pair type, if given.
    pub pairs: [Option<PairOverride>; PAIR_TYPES],
    /// `material.pair.split_radius`: grains below it are small \[m\]; `None`: midway between
    /// the smallest and the largest radius.
    pub split_radius: Option<f64>,
}

impl PairOverrides {
    /// No pair table: the material is one law.
    pub fn is_empty(&self) -> bool {
        self.pairs.iter().all(Option::is_none)
    }

    /// Whether a size-class table (`small-small`, `small-large`, `large-large`) is given.
    pub fn has_size_classes(&self) -> bool {
        [GRAIN_GRAIN, SMALL_LARGE, LARGE_LARGE]
            .iter()
            .any(|&k| self.pairs[k as usize].is_some())
    }

    /// The engine's table: each pair type's law from `base` with its table's keys replacing
    /// the base's, of law `model`; friction from `friction` by class and the material's
    /// `rolling` unless the table sets them. `None` when no table is given.
    pub fn resolve(
        &self,
        model: ContactModel,
        base: &LawParams,
        friction: Friction,
        rolling: Rolling,
    ) -> Option<PairMaterials> {
        if self.is_empty() {
            return None;
        }
        let default = model.law(base);
        let mut out = PairMaterials::uniform(default, friction, rolling);
        for (k, p) in self.pairs.iter().enumerate() {
            let Some(p) = p else { continue };
            let params = merged(base, &p.law);
            out.laws[k] = model.law(&params);
            if let Some(mu) = p.friction {
                out.friction[k] = mu;
            }
            if let Some(mu_r) = p.rolling_friction {
                out.rolling[k] = rolling_of(mu_r, &params);
            }
        }
        out.sizes = match (self.has_size_classes(), self.split_radius) {
            (false, _) => SizeClasses::Off,
            (true, Some(r)) => SizeClasses::At(r),
            (true, None) => SizeClasses::Midway,
        };
        Some(out)
    }

    /// The tables as TOML (`[material.pair.grain_wall]` and its keys), for a resolved file;
    /// empty when none is given.
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        if self.is_empty() {
            return s;
        }
        if let Some(r) = self.split_radius {
            s.push_str("\n[material.pair]\n");
            s.push_str(&format!(
                "split_radius = {}\n",
                crate::params::number_text(r)
            ));
        }
        for (k, p) in self.pairs.iter().enumerate() {
            let Some(p) = p else { continue };
            s.push_str(&format!("\n[material.pair.\"{}\"]\n", PAIR_NAMES[k]));
            for (key, v) in p.law.entries() {
                s.push_str(&format!("{key} = {}\n", crate::params::number_text(*v)));
            }
            if let Some(mu) = p.friction {
                s.push_str(&format!("friction = {}\n", crate::params::number_text(mu)));
            }
            if let Some(mu_r) = p.rolling_friction {
                let v = crate::params::number_text(mu_r);
                s.push_str(&format!("rolling_friction = {v}\n"));
            }
        }
        s
    }
}

/// Rolling resistance `mu_r` of the default stiffness for the normal stiffness `kn` of
/// `params` (the registry's default `kn` when it has none), as a material's own
/// (`material.rolling_friction`); 0: none.
pub fn rolling_of(mu_r: f64, params: &LawParams) -> Rolling {
    if mu_r > 0.0 {
        Rolling::with_default_stiffness(mu_r, params.value_or_default("kn"))
    } else {
        Rolling::NONE
    }
}

/// `base` with the keys of `over` replacing its own; a damping key in `over` drops all of
/// `base`'s damping keys (a pair given `restitution` does not keep the material's `cn`).
fn merged(base: &LawParams, over: &LawParams) -> LawParams {
    let sets_damping = DAMPING_KEYS.iter().any(|k| over.get(k).is_some());
    let mut p = LawParams::default();
    for &(key, v) in base.entries() {
        if !(sets_damping && DAMPING_KEYS.contains(&key)) {
            p.set(key, v);
        }
    }
    for &(key, v) in over.entries() {
        p.set(key, v);
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use regolith_engine::contact::pairs::GRAIN_WALL;
    use regolith_engine::contact::Damping;
    use regolith_engine::Model;

    const FRICTION: Friction = Friction {
        grain: 0.5,
        wall: 0.3,
        body: 0.2,
    };

    #[test]
    fn no_table_resolves_to_nothing() {
        let base = LawParams::default().with("kn", 1e4);
        assert!(PairOverrides::default()
            .resolve(ContactModel::LINEAR, &base, FRICTION, Rolling::NONE)
            .is_none());
    }

    #[test]
    fn a_pair_table_replaces_only_its_keys_and_damping() {
        let base = LawParams::default()
            .with("kn", 1e4)
            .with("kt", 500.0)
            .with("cn", 9.0)
            .with("ct", 2.0);
        let mut o = PairOverrides::default();
        o.pairs[GRAIN_WALL as usize] = Some(PairOverride {
            law: LawParams::default()
                .with("restitution", 0.4)
                .with("kn", 2e4),
            friction: Some(0.9),
            rolling_friction: Some(0.1),
        });
        let rolling = Rolling::with_default_stiffness(0.3, 1e4);
        let t = o
            .resolve(ContactModel::LINEAR, &base, FRICTION, rolling)
            .expect("a table");
        assert_eq!(t.rolling[GRAIN_GRAIN as usize], rolling);
        assert_eq!(
            t.rolling[GRAIN_WALL as usize],
            Rolling::with_default_stiffness(0.1, 2e4)
        );
        let Model::Linear(wall) = t.laws[GRAIN_WALL as usize] else {
            panic!("linear")
        };
        assert_eq!(wall.kn, 2e4);
        assert_eq!(wall.damping, Damping::from_restitution(0.4));
        let Model::Linear(grain) = t.laws[GRAIN_GRAIN as usize] else {
            panic!("linear")
        };
        assert_eq!(grain.damping, Damping::absolute(9.0, 2.0));
        assert_eq!(t.friction, [0.5, 0.9, 0.2, 0.5, 0.5]);
        assert_eq!(t.sizes, SizeClasses::Off);
    }

    #[test]
    fn a_size_class_table_turns_size_classes_on() {
        let base = LawParams::default().with("kn", 1e4);
        let mut o = PairOverrides::default();
        o.pairs[SMALL_LARGE as usize] = Some(PairOverride {
            friction: Some(0.1),
            ..Default::default()
        });
        let t = o
            .resolve(ContactModel::LINEAR, &base, FRICTION, Rolling::NONE)
            .unwrap();
        assert_eq!(t.sizes, SizeClasses::Midway);
        o.split_radius = Some(0.003);
        let t = o
            .resolve(ContactModel::LINEAR, &base, FRICTION, Rolling::NONE)
            .unwrap();
        assert_eq!(t.sizes, SizeClasses::At(0.003));
        assert!(o
            .to_toml()
            .contains("[material.pair.\"small-large\"]\nfriction = 0.1"));
    }
}
