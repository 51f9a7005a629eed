//! The parameter keys of the contact laws and the values a law is built from.
//!
//! Each law lists its `material` keys ([`LawKey`]: name, unit, default, range, meaning,
//! source) next to its code; the scenario layer's key tables, range checks and key reference
//! read them from the registry ([`super::Model::KEYS`]), so a law with new parameters needs no
//! key typed anywhere else. The values reach the law as [`LawParams`], a small table by key.

/// An interval of allowed values (`min_open`: `min` itself is not allowed; infinite ends are
/// open).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawRange {
    /// Lower end.
    pub min: f64,
    /// Whether `min` is excluded.
    pub min_open: bool,
    /// Upper end.
    pub max: f64,
    /// Whether `max` is excluded.
    pub max_open: bool,
}

impl LawRange {
    /// (0, inf).
    pub const POSITIVE: LawRange = LawRange {
        min: 0.0,
        min_open: true,
        max: f64::INFINITY,
        max_open: true,
    };
    /// [0, inf).
    pub const NON_NEGATIVE: LawRange = LawRange {
        min: 0.0,
        min_open: false,
        max: f64::INFINITY,
        max_open: true,
    };

    /// (min, max].
    pub const fn above_to(min: f64, max: f64) -> LawRange {
        LawRange {
            min,
            min_open: true,
            max,
            max_open: false,
        }
    }

    /// Whether `v` is allowed (a finite number inside the interval).
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.min_open {
            v > self.min
        } else {
            v >= self.min
        };
        let below = if self.max_open {
            v < self.max
        } else {
            v <= self.max
        };
        v.is_finite() && above && below
    }
}

/// One parameter of a law, read as the scenario key `material.<name>` (and in the per-pair
/// tables `material.pair.<pair>.<name>`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawKey {
    /// Key name under `material` (`kn`).
    pub name: &'static str,
    /// Unit (`N/m`; `dimensionless`).
    pub unit: &'static str,
    /// Value when the scenario does not set it (a kind may state its own).
    pub default: f64,
    /// Allowed values.
    pub range: LawRange,
    /// One line on what it means.
    pub meaning: &'static str,
    /// Where it comes from (the seed's equation); empty when none.
    pub source: &'static str,
}

/// Most values a [`LawParams`] holds.
const CAPACITY: usize = 16;

/// The values a law is built from, by key (`kn`, `young`; the damping keys `restitution`,
/// `cn`, `ct`). Small and `Copy`: a material holds one per pair type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawParams {
    entries: [(&'static str, f64); CAPACITY],
    len: usize,
}

impl Default for LawParams {
    fn default() -> Self {
        LawParams {
            entries: [("", 0.0); CAPACITY],
            len: 0,
        }
    }
}

impl LawParams {
    /// Sets `key` to `value` (replacing an earlier value).
    ///
    /// # Panics
    /// When more than 16 keys are set: no law has that many parameters.
    pub fn set(&mut self, key: &'static str, value: f64) -> &mut Self {
        if let Some(e) = self.entries[..self.len].iter_mut().find(|e| e.0 == key) {
            e.1 = value;
            return self;
        }
        assert!(self.len < CAPACITY, "more than {CAPACITY} law parameters");
        self.entries[self.len] = (key, value);
        self.len += 1;
        self
    }

    /// With `key` set to `value`.
    pub fn with(mut self, key: &'static str, value: f64) -> Self {
        self.set(key, value);
        self
    }

    /// The value of `key`, if set.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.entries[..self.len]
            .iter()
            .find(|e| e.0 == key)
            .map(|e| e.1)
    }

    /// The value of `key`, which the law's [`super::ContactLaw::KEYS`] guarantee is set
    /// (`super::Model::from_name` fills the defaults in); NaN if not.
    pub fn value(&self, key: &str) -> f64 {
        self.get(key).unwrap_or(f64::NAN)
    }

    /// The value of `key`, or the law registry's default for it when not set (NaN: no
    /// registered law has the key).
    pub fn value_or_default(&self, key: &str) -> f64 {
        self.get(key).unwrap_or_else(|| {
            super::Model::all_keys()
                .into_iter()
                .find(|k| k.name == key)
                .map_or(f64::NAN, |k| k.default)
        })
    }

    /// The values set, in the order they were set.
    pub fn entries(&self) -> &[(&'static str, f64)] {
        &self.entries[..self.len]
    }

    /// These values, then every key of `keys` not set at its default.
    pub fn with_defaults(&self, keys: &[LawKey]) -> LawParams {
        let mut p = *self;
        for k in keys {
            if p.get(k.name).is_none() {
                p.set(k.name, k.default);
            }
        }
        p
    }

    /// The damping: from `restitution` through the law's own `mapping` when it is set,
    /// otherwise the absolute `cn`, `ct` (0 when unset).
    pub fn damping(&self, mapping: fn(f64) -> super::Damping) -> super::Damping {
        match self.get("restitution") {
            Some(e) => mapping(e),
            None => super::Damping::absolute(
                self.get("cn").unwrap_or(0.0),
                self.get("ct").unwrap_or(0.0),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Damping, Model};

    #[test]
    fn later_values_replace_earlier_ones_and_defaults_fill_the_rest() {
        let p = LawParams::default().with("kn", 1.0).with("kn", 2.0);
        assert_eq!(p.get("kn"), Some(2.0));
        assert_eq!(p.entries().len(), 1);
        let keys = Model::keys_of("linear").expect("linear is registered");
        let full = p.with_defaults(keys);
        assert_eq!(full.get("kn"), Some(2.0));
        let kt = keys.iter().find(|k| k.name == "kt").expect("kt");
        assert_eq!(full.get("kt"), Some(kt.default));
    }

    #[test]
    fn restitution_takes_precedence_over_absolute_damping() {
        let abs = LawParams::default().with("cn", 3.0).with("ct", 1.0);
        assert_eq!(
            abs.damping(Damping::from_restitution),
            Damping::absolute(3.0, 1.0)
        );
        let rel = abs.with("restitution", 0.5);
        assert_eq!(
            rel.damping(Damping::from_restitution),
            Damping::from_restitution(0.5)
        );
    }

    #[test]
    fn every_key_default_is_in_its_range() {
        for key in Model::all_keys() {
            assert!(key.range.contains(key.default), "{}", key.name);
            assert!(
                !key.meaning.is_empty() && !key.unit.is_empty(),
                "{}",
                key.name
            );
        }
    }
}
