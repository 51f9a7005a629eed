//! The typed description of a scenario key ([`KeySpec`]): its type, unit, default, allowed
//! range, meaning and source. Every kind lists one per key (a key-table kind from its
//! [`super::appendage::Key`]s, a schema kind in its module); range messages, the comments of
//! `regolith scenario print` and the generated key reference (`docs/src/keys.md`) read them.

/// What a key holds.
#[derive(Clone, Copy, Debug)]
pub enum KeyType {
    /// A number.
    Real,
    /// A whole number.
    Integer,
    /// `true` or `false`.
    Bool,
    /// One word of a registry's list.
    Keyword(fn() -> Vec<&'static str>),
    /// Free text (a path, a label).
    Text,
    /// An array (of numbers, words or tables, as its meaning says).
    Array,
    /// A table.
    Table,
}

impl KeyType {
    /// The type's name in the key reference.
    pub fn name(&self) -> &'static str {
        match self {
            KeyType::Real => "number",
            KeyType::Integer => "integer",
            KeyType::Bool => "boolean",
            KeyType::Keyword(_) => "keyword",
            KeyType::Text => "text",
            KeyType::Array => "array",
            KeyType::Table => "table",
        }
    }
}

/// One end of an allowed interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// No bound (-inf or inf).
    Unbounded,
    /// The value itself is allowed.
    Closed(f64),
    /// The value itself is not allowed.
    Open(f64),
}

/// The values a key allows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Not stated yet (a key declared without one): the kind's own checks decide. The test
    /// of the key tables refuses it for the built-in kinds.
    Unset,
    /// No range applies (booleans, texts, tables).
    NotApplicable,
    /// One of the words of the key's [`KeyType::Keyword`] list.
    Keywords,
    /// A finite number in an interval.
    Interval(Bound, Bound),
}

impl Range {
    /// Any finite number.
    pub const FINITE: Range = Range::Interval(Bound::Unbounded, Bound::Unbounded);
    /// (0, inf).
    pub const POSITIVE: Range = Range::Interval(Bound::Open(0.0), Bound::Unbounded);
    /// [0, inf).
    pub const NON_NEGATIVE: Range = Range::Interval(Bound::Closed(0.0), Bound::Unbounded);

    /// (lo, hi].
    pub const fn above_to(lo: f64, hi: f64) -> Range {
        Range::Interval(Bound::Open(lo), Bound::Closed(hi))
    }
    /// [lo, hi].
    pub const fn closed(lo: f64, hi: f64) -> Range {
        Range::Interval(Bound::Closed(lo), Bound::Closed(hi))
    }
    /// [lo, hi).
    pub const fn from_below(lo: f64, hi: f64) -> Range {
        Range::Interval(Bound::Closed(lo), Bound::Open(hi))
    }
    /// (lo, hi).
    pub const fn open(lo: f64, hi: f64) -> Range {
        Range::Interval(Bound::Open(lo), Bound::Open(hi))
    }
    /// [lo, inf).
    pub const fn at_least(lo: f64) -> Range {
        Range::Interval(Bound::Closed(lo), Bound::Unbounded)
    }

    /// Whether `v` is allowed (a non-interval range allows every number).
    pub fn contains(&self, v: f64) -> bool {
        let Range::Interval(lo, hi) = self else {
            return true;
        };
        let above = match lo {
            Bound::Unbounded => true,
            Bound::Closed(a) => v >= *a,
            Bound::Open(a) => v > *a,
        };
        let below = match hi {
            Bound::Unbounded => true,
            Bound::Closed(b) => v <= *b,
            Bound::Open(b) => v < *b,
        };
        v.is_finite() && above && below
    }

    /// The interval as the reference and messages write it: `(0, inf)`, `[0, 1)`; `None`
    /// for a range that is no interval.
    pub fn interval_text(&self) -> Option<String> {
        let Range::Interval(lo, hi) = self else {
            return None;
        };
        let lo = match lo {
            Bound::Unbounded => "(-inf".to_string(),
            Bound::Closed(a) => format!("[{a}"),
            Bound::Open(a) => format!("({a}"),
        };
        let hi = match hi {
            Bound::Unbounded => "inf)".to_string(),
            Bound::Closed(b) => format!("{b}]"),
            Bound::Open(b) => format!("{b})"),
        };
        Some(format!("{lo}, {hi}"))
    }

    /// The message for a value outside the range (`= -1: must be > 0 m (allowed: (0, inf))`,
    /// `= 2: must be in (0, 1]`), or `None` when `v` is allowed. `unit` as [`KeySpec::unit`].
    pub fn message(&self, v: f64, unit: &str) -> Option<String> {
        if self.contains(v) {
            return None;
        }
        if !v.is_finite() {
            return Some(format!("= {v}: must be a finite number"));
        }
        let unit = unit_suffix(unit);
        let text = self.interval_text()?;
        Some(match self {
            Range::Interval(Bound::Open(a), Bound::Unbounded) => {
                format!("= {v}: must be > {a}{unit} (allowed: {text})")
            }
            Range::Interval(Bound::Closed(a), Bound::Unbounded) => {
                format!("= {v}: must be >= {a}{unit} (allowed: {text})")
            }
            _ => format!("= {v}: must be in {text}{unit}"),
        })
    }
}

/// ` m` after a number, nothing for a dimensionless or unitless key.
pub fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() || unit == DIMENSIONLESS || unit == NO_UNIT {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// The unit of a number without one (a ratio, a count, a coefficient).
pub const DIMENSIONLESS: &str = "dimensionless";
/// The unit of a key that is no number (a keyword, a boolean, a text).
pub const NO_UNIT: &str = "none";

use std::borrow::Cow;

/// The typed description of one key of a kind.
#[derive(Clone, Debug)]
pub struct KeySpec {
    /// Dotted key path (`bed.radius`; `grains[].x` for the entries of an array of tables).
    pub key: &'static str,
    /// What it holds.
    pub ty: KeyType,
    /// Its unit (`m`, `N s/m`), [`DIMENSIONLESS`] or [`NO_UNIT`].
    pub unit: &'static str,
    /// Its default as TOML text, or how it is computed (`M_w R^2 / 2`); `-` when unset.
    pub default: Cow<'static, str>,
    /// The values it allows.
    pub range: Range,
    /// One line on what it means; `{integrators}` and the like become the registries' lists
    /// ([`super::keywords::expand`]).
    pub meaning: &'static str,
    /// Where its value comes from (the seed's table or equation, a paper); empty when none.
    pub source: &'static str,
}

impl KeySpec {
    /// A key whose default is filled in later (from the kind's defaults) or stated with
    /// [`KeySpec::default`].
    pub fn new(
        key: &'static str,
        ty: KeyType,
        unit: &'static str,
        range: Range,
        meaning: &'static str,
    ) -> KeySpec {
        KeySpec {
            key,
            ty,
            unit,
            default: Cow::Borrowed("-"),
            range,
            meaning,
            source: "",
        }
    }

    /// A real-valued key.
    pub fn real(
        key: &'static str,
        unit: &'static str,
        range: Range,
        meaning: &'static str,
    ) -> Self {
        KeySpec::new(key, KeyType::Real, unit, range, meaning)
    }

    /// A whole-number key (dimensionless).
    pub fn integer(key: &'static str, range: Range, meaning: &'static str) -> Self {
        KeySpec::new(key, KeyType::Integer, DIMENSIONLESS, range, meaning)
    }

    /// A `true`/`false` key.
    pub fn boolean(key: &'static str, meaning: &'static str) -> Self {
        KeySpec::new(key, KeyType::Bool, NO_UNIT, Range::NotApplicable, meaning)
    }

    /// A keyword key: one word of `names` (a registry's list).
    pub fn keyword(
        key: &'static str,
        names: fn() -> Vec<&'static str>,
        meaning: &'static str,
    ) -> Self {
        KeySpec::new(
            key,
            KeyType::Keyword(names),
            NO_UNIT,
            Range::Keywords,
            meaning,
        )
    }

    /// A key of another shape (text, array, table) with no numeric range.
    pub fn other(
        key: &'static str,
        ty: KeyType,
        unit: &'static str,
        meaning: &'static str,
    ) -> Self {
        KeySpec::new(key, ty, unit, Range::NotApplicable, meaning)
    }

    /// With its source.
    pub fn source(mut self, source: &'static str) -> Self {
        self.source = source;
        self
    }

    /// With its default stated (a text, or how it is computed).
    pub fn default(mut self, default: impl Into<Cow<'static, str>>) -> Self {
        self.default = default.into();
        self
    }

    /// The allowed values as the reference writes them: an interval, the keyword list, `-`.
    pub fn range_text(&self) -> String {
        match (&self.range, &self.ty) {
            (Range::Keywords, KeyType::Keyword(names)) => names().join(" | "),
            (Range::Interval(..), _) => self.range.interval_text().unwrap_or_default(),
            (Range::Unset, _) => "(not stated)".into(),
            _ => "-".into(),
        }
    }

    /// The comment of `regolith scenario print`: meaning, unit, source.
    pub fn comment(&self) -> String {
        let meaning = super::keywords::expand(self.meaning);
        let source = if self.source.is_empty() {
            String::new()
        } else {
            format!(" ({})", self.source)
        };
        let unit = match self.unit {
            "" | DIMENSIONLESS | NO_UNIT => return format!("{meaning}{source}"),
            // A meaning that names its unit already keeps it where it stands.
            u if meaning.contains(&format!("[{u}]")) => return format!("{meaning}{source}"),
            u => format!(" [{u}]"),
        };
        // The unit after the quantity it measures: before the first `;` or ` (`.
        let at = [meaning.find(';'), meaning.find(" (")]
            .into_iter()
            .flatten()
            .min()
            .unwrap_or(meaning.len());
        format!("{}{unit}{}{source}", &meaning[..at], &meaning[at..])
    }

    /// The message for a number outside the key's range, `None` when it is allowed.
    pub fn out_of_range(&self, v: f64) -> Option<String> {
        self.range.message(v, self.unit)
    }
}

/// A key path with its array indices removed (`grains[3].x` -> `grains[].x`), as
/// [`KeySpec::key`] writes it.
pub fn generic_path(key: &str) -> String {
    let mut out = String::with_capacity(key.len());
    let mut in_index = false;
    for ch in key.chars() {
        match ch {
            '[' => {
                in_index = true;
                out.push('[');
            }
            ']' => {
                in_index = false;
                out.push(']');
            }
            _ if in_index => {}
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_messages_name_the_value_the_interval_and_the_unit() {
        assert_eq!(
            Range::POSITIVE.message(-1.0, "m").unwrap(),
            "= -1: must be > 0 m (allowed: (0, inf))"
        );
        assert_eq!(
            Range::NON_NEGATIVE.message(-0.5, DIMENSIONLESS).unwrap(),
            "= -0.5: must be >= 0 (allowed: [0, inf))"
        );
        assert_eq!(
            Range::above_to(0.0, 10.0).message(11.0, "m").unwrap(),
            "= 11: must be in (0, 10] m"
        );
        assert_eq!(
            Range::from_below(0.0, 1.0).message(1.0, "").unwrap(),
            "= 1: must be in [0, 1)"
        );
        assert_eq!(
            Range::POSITIVE.message(f64::NAN, "m").unwrap(),
            "= NaN: must be a finite number"
        );
        assert!(Range::POSITIVE.message(1.0, "m").is_none());
        assert!(Range::NotApplicable.message(-1.0, "").is_none());
    }

    #[test]
    fn generic_paths_drop_indices() {
        assert_eq!(generic_path("grains[3].x"), "grains[].x");
        assert_eq!(generic_path("bodies[0].motion.vx"), "bodies[].motion.vx");
        assert_eq!(generic_path("bed.radius"), "bed.radius");
    }
}
