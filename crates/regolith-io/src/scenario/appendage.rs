//! Scenario kinds whose keys are one key table over a parameter struct (`pendulum`,
//! `projectile`, `column`, each in its module of [`super::kinds`]).
//!
//! A kind's table is a list of [`Field`]s: a dotted key, a comment, and how the key reads and
//! writes its struct field. That one table gives parsing (unknown keys get the closest valid
//! key), the fully resolved `scenario.toml`, and the commented text of `regolith scenario
//! print`, so the three cannot drift apart. A kind implements [`TableKind`] for its parameter
//! struct; [`Appendage`] holds any such struct. The kinds' own defaults (rubber disks for the
//! pendulum, nylon for the projectile, glass for the column) are the structs' `Default`s, not
//! Table 3.2: they are documented where they are derived, in the engine modules.

use super::keys::closest as closest_key;
use super::keyspec::{self, KeySpec, KeyType, Range};
use super::keywords;
use super::kinds::{self, Kind};
use super::structure::{self, describe};
use super::{ScenarioError, ScenarioErrors};
use regolith_engine::World;
use regolith_formats::layout::FRAME_FORMAT_NAMES;
use regolith_testbeds::pair_materials::PairOverrides;
use regolith_testbeds::params::{Keyword, ParamError, Progress, RunError};
use regolith_testbeds::phased;
use std::any::Any;
use toml::Value;

/// The parameters of one key-table kind (any [`TableKind`]).
pub struct Appendage(Box<dyn Params>);

impl Appendage {
    /// The kind's `[material.pair.<pair>]` tables, to set (`None`: it takes none).
    pub fn pairs_mut(&mut self) -> Option<&mut PairOverrides> {
        self.0.pairs_mut()
    }

    /// The kind's `[material.pair.<pair>]` tables (`None`: it takes none).
    pub fn pairs(&self) -> Option<PairOverrides> {
        self.clone().0.pairs_mut().map(|p| *p)
    }
}

impl Clone for Appendage {
    fn clone(&self) -> Self {
        Appendage(self.0.clone_box())
    }
}

impl PartialEq for Appendage {
    fn eq(&self, other: &Appendage) -> bool {
        self.0.eq_dyn(other.0.as_ref())
    }
}

impl std::fmt::Debug for Appendage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.debug(f)
    }
}

/// Frame output of an appendage run (`output.frames`, `output.frame_formats`).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameOutput {
    /// Time between frames \[s\]; 0: none.
    pub frames: f64,
    /// Formats of each frame.
    pub frame_formats: Vec<String>,
    /// Render pictures at the end of the run (`output.render`).
    pub render: bool,
    /// Render photoelastic pictures at the end of the run (`output.photoelastic`).
    pub photoelastic: bool,
    /// Observers added to the time series (`output.observers`).
    pub observers: Vec<String>,
    /// Wall-clock seconds between checkpoints (`output.checkpoint`).
    pub checkpoint: Option<f64>,
}

impl FrameOutput {
    /// The kind's default ([`TableKind::frames`]).
    pub fn default_for(kind: Kind) -> Self {
        kind.key_table()
            .map_or_else(FrameOutput::default, |t| (t.frames)())
    }
}

impl Default for FrameOutput {
    fn default() -> Self {
        FrameOutput {
            frames: 0.0,
            frame_formats: super::schema::OutputSection::d_formats(),
            render: false,
            photoelastic: false,
            observers: Vec::new(),
            checkpoint: None,
        }
    }
}

/// One key of a kind: how it reads and writes its parameter struct.
pub struct Field<P> {
    /// Dotted key.
    pub key: &'static str,
    /// Comment; placeholders such as `{integrators}` become keyword lists ([`keywords`]).
    pub doc: &'static str,
    /// The resolved value (an unset optional value gives the one the run will use). It is
    /// given the key, so that one function serves a family of keys (the laws' own keys,
    /// [`super::kinds::shared::material`]).
    pub get: fn(&P, &'static str) -> Value,
    /// Sets the field from a value (given the key, as `get` is), or says what is wrong with
    /// it.
    pub set: fn(&mut P, &'static str, &Value) -> Result<(), String>,
    /// Optional keys whose default is computed from others: `print` leaves them commented so
    /// that a changed key (a sweep over `column.aspect`) still moves them.
    pub computed: bool,
}

/// One key of a kind with its typed description: its [`Field`] (key, meaning, how it reads
/// and writes the struct) and its unit, range, type and source ([`KeySpec`]). Built from a
/// field by the builder methods: `real!("bed.radius", "grain radius", grain_radius)
/// .unit("m").range(Range::POSITIVE).source("Table 3.2")`. A bare [`Field`] converts with
/// `.into()` (unit and range then unstated: the kind's own checks decide).
pub struct Key<P> {
    /// Key, meaning, access.
    pub field: Field<P>,
    /// Its type; `None`: from its default value (number, whole number, boolean, text).
    pub ty: Option<KeyType>,
    /// Its unit, [`keyspec::DIMENSIONLESS`] or [`keyspec::NO_UNIT`]; empty: not stated.
    pub unit: &'static str,
    /// The values it allows, checked when the key is read.
    pub range: Range,
    /// Where its default comes from (the seed's table or section, a paper).
    pub source: &'static str,
}

impl<P> From<Field<P>> for Key<P> {
    fn from(field: Field<P>) -> Self {
        Key {
            field,
            ty: None,
            unit: "",
            range: Range::Unset,
            source: "",
        }
    }
}

impl<P> Key<P> {
    /// With its unit.
    pub fn unit(mut self, unit: &'static str) -> Self {
        self.unit = unit;
        self
    }
    /// With its allowed range.
    pub fn range(mut self, range: Range) -> Self {
        self.range = range;
        self
    }
    /// With its source.
    pub fn source(mut self, source: &'static str) -> Self {
        self.source = source;
        self
    }
    /// A keyword key: one of `names` (unit none, range the list).
    pub fn keywords(mut self, names: fn() -> Vec<&'static str>) -> Self {
        self.ty = Some(KeyType::Keyword(names));
        self.unit = keyspec::NO_UNIT;
        self.range = Range::Keywords;
        self
    }
    /// Unit, type and range of a shared key's description (`material.kn`: [`super::kinds::shared`]).
    pub fn like(mut self, spec: &KeySpec) -> Self {
        self.ty = Some(spec.ty);
        self.unit = spec.unit;
        self.range = spec.range;
        self
    }

    /// The typed description, with the default read from `defaults`.
    pub fn spec(&self, defaults: &P) -> KeySpec {
        let value = (self.field.get)(defaults, self.field.key);
        let ty = self.ty.unwrap_or(match value {
            Value::Float(_) => KeyType::Real,
            Value::Integer(_) => KeyType::Integer,
            Value::Boolean(_) => KeyType::Bool,
            Value::Array(_) => KeyType::Array,
            Value::Table(_) => KeyType::Table,
            _ => KeyType::Text,
        });
        let range = match (self.range, ty) {
            (Range::Unset, KeyType::Bool | KeyType::Text) if !self.unit.is_empty() => {
                Range::NotApplicable
            }
            (r, _) => r,
        };
        let default = if self.field.computed {
            format!("computed ({value} at the other defaults)")
        } else {
            value.to_string()
        };
        KeySpec {
            key: self.field.key,
            ty,
            unit: self.unit,
            default: default.into(),
            range,
            meaning: self.field.doc,
            source: self.source,
        }
    }

    /// The comment of a printed file: meaning, unit and source; a key without a stated unit
    /// prints its meaning as written.
    fn comment(&self) -> String {
        if self.unit.is_empty() {
            return keywords::expand(self.field.doc);
        }
        KeySpec {
            key: self.field.key,
            ty: KeyType::Text,
            unit: self.unit,
            default: "".into(),
            range: self.range,
            meaning: self.field.doc,
            source: self.source,
        }
        .comment()
    }
}

impl<P> Field<P> {
    /// The key with its unit ([`Key::unit`]).
    pub fn unit(self, unit: &'static str) -> Key<P> {
        Key::from(self).unit(unit)
    }
    /// The key with a shared key's unit, type and range ([`Key::like`]).
    pub fn like(self, spec: &KeySpec) -> Key<P> {
        Key::from(self).like(spec)
    }
    /// The key as a keyword key ([`Key::keywords`]).
    pub fn keywords(self, names: fn() -> Vec<&'static str>) -> Key<P> {
        Key::from(self).keywords(names)
    }
}

/// Type errors read like the other kinds' (`expected a number, found a string "a"`).
pub fn num(v: &Value) -> Result<f64, String> {
    match v {
        Value::Float(x) => Ok(*x),
        Value::Integer(i) => Ok(*i as f64),
        other => Err(format!("expected a number, found {}", describe(other))),
    }
}

/// A whole number >= 0.
pub fn count(v: &Value) -> Result<usize, String> {
    match v {
        Value::Integer(i) if *i >= 0 => Ok(*i as usize),
        other => Err(format!(
            "expected a whole number >= 0, found {}",
            describe(other)
        )),
    }
}

/// A boolean.
pub fn boolean(v: &Value) -> Result<bool, String> {
    v.as_bool()
        .ok_or_else(|| format!("expected true or false, found {}", describe(v)))
}

/// A real-valued key of a struct field.
macro_rules! real {
    ($key:literal, $doc:literal, $($f:ident).+) => {
        $crate::scenario::appendage::Field::<Self> {
            key: $key,
            doc: $doc,
            get: |p, _| ::toml::Value::Float(p.$($f).+),
            set: |p, _, v| {
                p.$($f).+ = $crate::scenario::appendage::num(v)?;
                Ok(())
            },
            computed: false,
        }
    };
}

/// An optional real whose default is computed from other keys.
macro_rules! optional_real {
    ($key:literal, $doc:literal, $($f:ident).+ => $resolved:expr) => {
        $crate::scenario::appendage::Field::<Self> {
            key: $key,
            doc: $doc,
            get: |p, _| ::toml::Value::Float($resolved(p)),
            set: |p, _, v| {
                p.$($f).+ = Some($crate::scenario::appendage::num(v)?);
                Ok(())
            },
            computed: true,
        }
    };
}

/// A keyword key ([`Keyword`]): an unknown text is refused with the allowed list, as the
/// other kinds refuse theirs (`integrator = "x" is not known; valid: ...`).
pub fn keyword<K: Keyword>(v: &Value) -> Result<K, String> {
    match v.as_str() {
        Some(s) => K::from_name(s)
            .ok_or_else(|| format!("= \"{s}\" is not known; valid: {}", K::NAMES.join(", "))),
        None => Err(format!("expected a string, found {}", describe(v))),
    }
}

/// A keyword key of a struct field.
#[allow(unused_macros)]
macro_rules! keyword {
    ($key:literal, $doc:literal, $ty:ty, $($f:ident).+) => {
        $crate::scenario::appendage::Field::<Self> {
            key: $key,
            doc: $doc,
            get: |p, _| {
                ::toml::Value::String(
                    <$ty as regolith_testbeds::params::Keyword>::name(p.$($f).+).into(),
                )
            },
            set: |p, _, v| {
                p.$($f).+ = $crate::scenario::appendage::keyword::<$ty>(v)?;
                Ok(())
            },
            computed: false,
        }
    };
}

/// `integrator`, the same key as the other kinds'.
#[allow(unused_macros)]
macro_rules! integrator {
    () => {
        keyword!(
            "integrator",
            "{integrators}",
            regolith_testbeds::params::IntegratorKind,
            integrator
        )
    };
    ($($f:ident).+) => {
        keyword!(
            "integrator",
            "{integrators}",
            regolith_testbeds::params::IntegratorKind,
            $($f).+
        )
    };
}

/// `material.model`, the same key as the other kinds'.
#[allow(unused_macros)]
macro_rules! model {
    ($($f:ident).+) => {
        keyword!(
            "material.model",
            "contact law: {models}",
            regolith_testbeds::params::ContactModel,
            $($f).+
        )
    };
}

/// A whole-number key of a struct field.
macro_rules! integer {
    ($key:literal, $doc:literal, $($f:ident).+) => {
        $crate::scenario::appendage::Field::<Self> {
            key: $key,
            doc: $doc,
            get: |p, _| ::toml::Value::Integer(p.$($f).+ as i64),
            set: |p, _, v| {
                p.$($f).+ = $crate::scenario::appendage::count(v)? as _;
                Ok(())
            },
            computed: false,
        }
    };
}

/// A kind read from one key table: its parameter struct, its keys and how it runs. The
/// kind's [`kinds::KindSpec`] points at `table_keys` of it.
pub trait TableKind: Clone + std::fmt::Debug + PartialEq + Default + Send + Sync + 'static {
    /// The kind's keyword, as in its registry entry.
    const NAME: &'static str;
    /// Its keys as bare fields: a kind gives [`TableKind::keys`] or this (then its keys have
    /// no stated unit or range); the default reads [`TableKind::keys`].
    fn fields() -> Vec<Field<Self>> {
        Self::keys().into_iter().map(|k| k.field).collect()
    }
    /// Its keys with their units, ranges and sources (the default: [`TableKind::fields`]
    /// with none stated). A kind implements one of the two.
    fn keys() -> Vec<Key<Self>> {
        Self::fields().into_iter().map(Key::from).collect()
    }
    /// Checks that need several keys (ranges, consistency).
    fn check(&self) -> Result<(), ParamError>;
    /// Its `[material.pair.<pair>]` tables, when its material takes them
    /// ([`crate::scenario::pairs`]); `None`: it refuses them.
    fn pairs_mut(&mut self) -> Option<&mut PairOverrides> {
        None
    }
    /// Time step and `output.interval` \[s\].
    fn timing(&self) -> (f64, f64);
    /// Its own `summary.json` figures with default values: their names, before a run (a
    /// calibration checks the figures it names).
    fn default_summary(&self) -> Vec<(&'static str, f64)>;
    /// Output intervals beyond `output.interval`: (key, seconds, what is written).
    fn intervals(&self) -> Vec<(&'static str, f64, &'static str)> {
        Vec::new()
    }
    /// The kind's default frame output.
    fn frames() -> FrameOutput {
        FrameOutput::default()
    }
    /// A run that goes in pieces, with checkpoints between them; `None`: it runs whole
    /// ([`TableKind::run`]). `prepare` sees the world once it is built.
    fn pieces(
        &self,
        _prepare: &mut dyn FnMut(&mut World),
    ) -> Result<Option<Box<dyn phased::Runner>>, RunError> {
        Ok(None)
    }
    /// The whole run: settle, then the measured phase; `on_sample` sees every sample of both
    /// phases. The default runs the pieces.
    fn run(
        &self,
        prepare: &mut dyn FnMut(&mut World),
        on_sample: &mut dyn FnMut(&Progress),
    ) -> Result<AppendageRun, RunError> {
        let mut p = self
            .pieces(prepare)?
            .expect("a kind without pieces runs whole");
        while !p.advance(u64::MAX, on_sample)? {}
        Ok(p.finish().into())
    }
}

/// The object-safe face of a [`TableKind`], which [`Appendage`] holds.
trait Params: Send + Sync {
    fn kind(&self) -> Kind;
    fn pairs_mut(&mut self) -> Option<&mut PairOverrides>;
    fn timing(&self) -> (f64, f64);
    fn default_summary(&self) -> Vec<(&'static str, f64)>;
    fn intervals(&self) -> Vec<(&'static str, f64, &'static str)>;
    fn to_toml(&self, out: &FrameOutput, resolved: bool) -> String;
    fn pieces(
        &self,
        prepare: &mut dyn FnMut(&mut World),
    ) -> Result<Option<Box<dyn phased::Runner>>, RunError>;
    fn run(
        &self,
        prepare: &mut dyn FnMut(&mut World),
        on_sample: &mut dyn FnMut(&Progress),
    ) -> Result<AppendageRun, RunError>;
    fn clone_box(&self) -> Box<dyn Params>;
    fn eq_dyn(&self, other: &dyn Params) -> bool;
    fn as_any(&self) -> &dyn Any;
    fn debug(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result;
}

impl<P: TableKind> Params for P {
    fn kind(&self) -> Kind {
        Kind::from_name(P::NAME).expect("a table kind is in the registry")
    }
    fn pairs_mut(&mut self) -> Option<&mut PairOverrides> {
        TableKind::pairs_mut(self)
    }
    fn timing(&self) -> (f64, f64) {
        TableKind::timing(self)
    }
    fn default_summary(&self) -> Vec<(&'static str, f64)> {
        TableKind::default_summary(self)
    }
    fn intervals(&self) -> Vec<(&'static str, f64, &'static str)> {
        TableKind::intervals(self)
    }
    fn to_toml(&self, out: &FrameOutput, resolved: bool) -> String {
        write_fields(P::NAME, self, &P::keys(), out, resolved)
    }
    fn pieces(
        &self,
        prepare: &mut dyn FnMut(&mut World),
    ) -> Result<Option<Box<dyn phased::Runner>>, RunError> {
        TableKind::pieces(self, prepare)
    }
    fn run(
        &self,
        prepare: &mut dyn FnMut(&mut World),
        on_sample: &mut dyn FnMut(&Progress),
    ) -> Result<AppendageRun, RunError> {
        TableKind::run(self, prepare, on_sample)
    }
    fn clone_box(&self) -> Box<dyn Params> {
        Box::new(self.clone())
    }
    fn eq_dyn(&self, other: &dyn Params) -> bool {
        other.as_any().downcast_ref::<P>() == Some(self)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn debug(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self, f)
    }
}

/// The registry's description of the keys of kind `P`.
pub(crate) const fn table_keys<P: TableKind>() -> kinds::TableKeys {
    kinds::TableKeys {
        parse: parse::<P>,
        defaults: || Appendage(Box::new(P::default())),
        keys: keys::<P>,
        frames: P::frames,
        specs: specs::<P>,
    }
}

/// Keys read by [`parse_with`] itself rather than by a [`Field`].
const OUTPUT_KEYS: [&str; 6] = [
    "output.frames",
    "output.frame_formats",
    "output.render",
    "output.photoelastic",
    "output.observers",
    "output.checkpoint",
];

/// The kind's schema for [`structure::check_shapes_in`]: the root's keys (leaves and table
/// names) and each table's keys, from the dotted field keys.
fn schema(keys: &[&'static str]) -> Vec<(&'static str, Vec<&'static str>)> {
    let mut tables: Vec<(&'static str, Vec<&'static str>)> = vec![("", Vec::new())];
    for key in keys {
        let (table, name) = key.split_once('.').unwrap_or(("", key));
        if !table.is_empty() && !tables[0].1.contains(&table) {
            tables[0].1.push(table);
        }
        match tables.iter_mut().find(|t| t.0 == table) {
            Some(t) => t.1.push(name),
            None => tables.push((table, vec![name])),
        }
    }
    tables
}

/// The keys a table flattens to: `("pendulum.omega", value)`, in file order. Only the kind's
/// tables are opened, so that a table where a number belongs is a type error, not a set of
/// unknown keys.
fn flatten(
    tables: &[(&str, Vec<&str>)],
    prefix: &str,
    t: &toml::Table,
    out: &mut Vec<(String, Value)>,
) {
    for (k, v) in t {
        let key = super::keys::join(prefix, k);
        match v {
            Value::Table(inner) if prefix.is_empty() && tables.iter().any(|t| t.0 == key) => {
                flatten(tables, &key, inner, out)
            }
            _ => out.push((key, v.clone())),
        }
    }
}

/// Parses a key-table kind's table (overrides already applied): every key applied to the
/// kind's defaults, then its checks.
fn parse<P: TableKind>(table: &toml::Table) -> Result<(Appendage, FrameOutput), ScenarioErrors> {
    let (p, out) = parse_params::<P>(table)?;
    Ok((Appendage(Box::new(p)), out))
}

/// [`parse`], giving the kind's own struct.
fn parse_params<P: TableKind>(table: &toml::Table) -> Result<(P, FrameOutput), ScenarioErrors> {
    let kind = Kind::from_name(P::NAME).expect("a table kind is in the registry");
    let fields = P::keys();
    let mut params = P::default();
    let keys: Vec<&'static str> = fields
        .iter()
        .map(|f| f.field.key)
        .chain(OUTPUT_KEYS)
        .collect();
    let tables = schema(&keys);
    let borrowed: Vec<(&str, &[&str])> = tables.iter().map(|(t, k)| (*t, &k[..])).collect();
    let misshapen = structure::check_shapes_in(table, &borrowed);
    if !misshapen.is_empty() {
        return Err(ScenarioErrors(misshapen));
    }
    let mut flat = Vec::new();
    flatten(&tables, "", table, &mut flat);
    let mut errs = Vec::new();
    let mut out = P::frames();
    for (key, v) in flat {
        if key == "scenario" {
            continue;
        }
        if key == "output.frames" {
            match num(&v) {
                Ok(x) if x.is_finite() && x >= 0.0 => out.frames = x,
                Ok(x) => errs.push(ScenarioError::new(
                    &key,
                    format!("= {x}: allowed >= 0 s (0: no frames)"),
                )),
                Err(m) => errs.push(ScenarioError::new(&key, m)),
            }
            continue;
        }
        if key == "output.checkpoint" {
            match num(&v) {
                Ok(x) if x > 0.0 && x.is_finite() && !kind.spec().resumable => {
                    errs.push(ScenarioError::new(
                        &key,
                        format!(
                            "= {x}: the {} kind cannot checkpoint yet ({} can); leave it out \
                             or set 0",
                            kind.name(),
                            kinds::resumable_names()
                        ),
                    ))
                }
                Ok(x) if x.is_finite() && x >= 0.0 => out.checkpoint = Some(x),
                Ok(x) => errs.push(ScenarioError::new(
                    &key,
                    format!("= {x}: allowed >= 0 s (0: no checkpoints)"),
                )),
                Err(m) => errs.push(ScenarioError::new(&key, m)),
            }
            continue;
        }
        if key == "output.render" || key == "output.photoelastic" {
            match v.as_bool() {
                Some(b) if key == "output.render" => out.render = b,
                Some(b) => out.photoelastic = b,
                None => errs.push(ScenarioError::new(
                    &key,
                    format!("expected true or false, found {}", describe(&v)),
                )),
            }
            continue;
        }
        if key == "output.observers" {
            out.observers = string_list(&key, &v, &mut errs);
            for (k, name) in out.observers.iter().enumerate() {
                let known = regolith_testbeds::observe::addable_names();
                let at = format!("{key}[{k}]");
                if !known.contains(&name.as_str()) {
                    errs.push(ScenarioError::new(
                        &at,
                        format!("= \"{name}\" is not known; valid: {}", known.join(", ")),
                    ));
                } else if out.observers[..k].contains(name) {
                    errs.push(ScenarioError::new(
                        &at,
                        format!("= \"{name}\" is listed twice"),
                    ));
                }
            }
            continue;
        }
        if key == "output.frame_formats" {
            match v.as_array() {
                Some(items) => {
                    out.frame_formats.clear();
                    for (k, item) in items.iter().enumerate() {
                        match item.as_str() {
                            Some(s) if FRAME_FORMAT_NAMES.contains(&s) => {
                                out.frame_formats.push(s.to_string())
                            }
                            _ => errs.push(ScenarioError::new(
                                &format!("{key}[{k}]"),
                                format!(
                                    "= {item}: allowed one of {}",
                                    FRAME_FORMAT_NAMES.join(", ")
                                ),
                            )),
                        }
                    }
                }
                None => errs.push(ScenarioError::new(
                    &key,
                    format!(
                        "expected an array such as [\"csv\"], found {}",
                        describe(&v)
                    ),
                )),
            }
            continue;
        }
        match fields.iter().find(|f| f.field.key == key) {
            Some(f) => {
                let range = v
                    .as_float()
                    .or(v.as_integer().map(|i| i as f64))
                    .and_then(|x| f.range.message(x, f.unit));
                if let Err(m) = (f.field.set)(&mut params, f.field.key, &v) {
                    errs.push(ScenarioError::new(&key, m));
                } else if let Some(m) = range {
                    errs.push(ScenarioError::new(&key, m));
                }
            }
            None => errs.push(ScenarioError::new(&key, closest(&key, &keys, &tables))),
        }
    }
    if errs.is_empty() {
        if let Err(e) = params.check() {
            errs.push(e.into());
        }
    }
    if errs.is_empty() {
        Ok((params, out))
    } else {
        Err(ScenarioErrors(errs))
    }
}

/// The message for an unknown key, in the same words as the other kinds' (`keys.rs`): where
/// it is unknown, then the closest valid key of the kind (a key put in the wrong table is a
/// common slip), else the valid keys of its table.
fn closest(key: &str, all: &[&str], tables: &[(&str, Vec<&str>)]) -> String {
    let (table, _) = key.rsplit_once('.').unwrap_or(("", key));
    let here = match table {
        "" => "unknown top-level key".to_string(),
        t => format!("unknown key in [{t}]"),
    };
    if let Some(best) = closest_key(key, all.iter().copied()) {
        format!("{here}; did you mean `{best}`?")
    } else {
        let valid = tables.iter().find(|t| t.0 == table).unwrap_or(&tables[0]);
        format!("{here} (valid: {})", valid.1.join(", "))
    }
}

/// Writes `[table]` groups of `key = value  # doc` lines; `resolved`: every key explicit,
/// otherwise computed keys are commented out (the built-in text).
fn write_fields<P>(
    kind: &str,
    p: &P,
    fields: &[Key<P>],
    out: &FrameOutput,
    resolved: bool,
) -> String {
    let output = output_specs();
    let comment = |key: &str| {
        output
            .iter()
            .find(|s| s.key == key)
            .map_or_else(String::new, KeySpec::comment)
    };
    let mut groups: Vec<(&str, Vec<String>)> = vec![("", Vec::new())];
    let mut push = |table: &'static str, line: String| {
        if let Some(g) = groups.iter_mut().find(|g| g.0 == table) {
            g.1.push(line);
        } else {
            groups.push((table, vec![line]));
        }
    };
    // The resolved file keeps its first line bare: readers take the kind from it.
    let scenario = format!("scenario = \"{kind}\"");
    let about = super::kinds::shared::scenario_spec("").comment();
    push(
        "",
        if resolved {
            scenario
        } else {
            format!("{scenario:<32} # {about}")
        },
    );
    for key in fields {
        let f = &key.field;
        let (table, name) = f.key.rsplit_once('.').unwrap_or(("", f.key));
        let assign = format!("{name} = {}", (f.get)(p, f.key));
        let doc = key.comment();
        let line = if f.computed && !resolved {
            format!("# {assign:<30} # {doc} (computed; set it to fix it)")
        } else {
            format!("{assign:<32} # {doc}")
        };
        push(table, line);
        if f.key == "output.interval" {
            push(
                "output",
                format!(
                    "{:<32} # {}",
                    format!("frames = {}", Value::Float(out.frames)),
                    comment("output.frames")
                ),
            );
            let formats: Vec<String> = out
                .frame_formats
                .iter()
                .map(|s| format!("\"{s}\""))
                .collect();
            push(
                "output",
                format!(
                    "{:<32} # {}",
                    format!("frame_formats = [{}]", formats.join(", ")),
                    comment("output.frame_formats")
                ),
            );
            push(
                "output",
                format!(
                    "{:<32} # {}",
                    format!("render = {}", out.render),
                    comment("output.render")
                ),
            );
            push(
                "output",
                format!(
                    "{:<32} # {}",
                    format!("photoelastic = {}", out.photoelastic),
                    comment("output.photoelastic")
                ),
            );
            let observers: Vec<String> = out.observers.iter().map(|s| format!("\"{s}\"")).collect();
            let line = format!("observers = [{}]", observers.join(", "));
            let doc = comment("output.observers");
            if !out.observers.is_empty() {
                push("output", format!("{line:<32} # {doc}"));
            } else if !resolved {
                push("output", format!("# {line:<30} # {doc}"));
            }
            if let Some(c) = out.checkpoint {
                push(
                    "output",
                    format!(
                        "{:<32} # {}",
                        format!("checkpoint = {}", Value::Float(c)),
                        comment("output.checkpoint")
                    ),
                );
            }
        }
    }
    let mut s = String::new();
    for (table, lines) in groups {
        if !table.is_empty() {
            s.push_str(&format!("\n[{table}]\n"));
        }
        for l in lines {
            s.push_str(&l);
            s.push('\n');
        }
    }
    s
}

/// A table of a run directory besides `timeseries.csv`: file name, columns, rows.
pub type ExtraTable = (&'static str, Vec<&'static str>, Vec<Vec<f64>>);

/// A finished appendage run, in the shape the run directory takes.
#[derive(Clone, Debug, PartialEq)]
pub struct AppendageRun {
    /// Rows of `timeseries.csv` (the kind's [`Kind::timeseries_columns`]).
    pub rows: Vec<Vec<f64>>,
    /// `summary.json` figures, the documented keys first.
    pub summary: Vec<(&'static str, f64)>,
    /// Further tables of the run directory: file name, columns, rows (a column's
    /// `profile.csv`).
    pub tables: Vec<ExtraTable>,
}

impl From<phased::Output> for AppendageRun {
    /// A phased run's rows, summary and further tables.
    fn from(out: phased::Output) -> Self {
        AppendageRun {
            rows: out.rows,
            summary: out.summary,
            tables: out.tables,
        }
    }
}

/// Every key of kind `P`, for sweeps and `--set` hints.
fn keys<P: TableKind>() -> Vec<&'static str> {
    let mut keys: Vec<&'static str> = P::keys().iter().map(|f| f.field.key).collect();
    keys.extend(OUTPUT_KEYS);
    keys
}

/// The typed description of every key of kind `P`, defaults read from its struct's; the
/// output keys it reads besides its fields come from [`output_specs`].
fn specs<P: TableKind>() -> Vec<KeySpec> {
    let defaults = P::default();
    let frames = P::frames();
    let mut specs = vec![super::kinds::shared::scenario_spec(P::NAME)];
    specs.extend(P::keys().iter().map(|k| k.spec(&defaults)));
    let output = output_specs();
    for key in OUTPUT_KEYS.iter().chain(["output.report"].iter()) {
        let mut spec = output
            .iter()
            .find(|s| s.key == *key)
            .expect("every output key is described")
            .clone();
        match *key {
            "output.frames" => spec.default = Value::Float(frames.frames).to_string().into(),
            "output.frame_formats" => {
                spec.default = Value::try_from(&frames.frame_formats)
                    .map_or_else(|_| "-".into(), |v| v.to_string().into())
            }
            _ => {}
        }
        specs.push(spec);
    }
    specs
}

/// The `output.*` keys every kind reads besides `output.interval` (described once, in
/// [`super::kinds::shared`]).
fn output_specs() -> Vec<KeySpec> {
    super::kinds::shared::output_specs()
}

impl Appendage {
    /// The kind's `summary.json` figures with default values: their names, before a run.
    pub fn default_summary(&self) -> Vec<(&'static str, f64)> {
        self.0.default_summary()
    }

    /// Builds the world and runs it whole: settle, then the measured phase. `prepare` sees the
    /// world once it is built, before its first step; `on_sample` sees every sample of both
    /// phases (progress, frames). Bad parameters give [`RunError::Param`], a failed
    /// simulation [`RunError::Sim`].
    pub fn run(
        &self,
        prepare: impl FnOnce(&mut World),
        mut on_sample: impl FnMut(&Progress),
    ) -> Result<AppendageRun, RunError> {
        let mut prepare = Some(prepare);
        self.0.run(
            &mut |w| {
                if let Some(p) = prepare.take() {
                    p(w)
                }
            },
            &mut on_sample,
        )
    }

    /// A run in pieces (the kinds that checkpoint); `None` for a kind that runs whole.
    pub fn pieces(
        &self,
        prepare: impl FnOnce(&mut World),
    ) -> Result<Option<Box<dyn phased::Runner>>, RunError> {
        let mut prepare = Some(prepare);
        self.0.pieces(&mut |w| {
            if let Some(p) = prepare.take() {
                p(w)
            }
        })
    }

    /// Time step \[s\].
    pub fn dt(&self) -> f64 {
        self.timing().0
    }

    /// Time step and `output.interval` \[s\].
    pub fn timing(&self) -> (f64, f64) {
        self.0.timing()
    }

    /// Output intervals beyond `output.interval`: (key, seconds, what is written).
    pub fn intervals(&self) -> Vec<(&'static str, f64, &'static str)> {
        self.0.intervals()
    }

    /// Its kind.
    pub fn kind(&self) -> Kind {
        self.0.kind()
    }

    /// The kind's defaults; `None` for a kind read through the schema.
    pub fn default_of(kind: Kind) -> Option<Self> {
        kind.key_table().map(|t| (t.defaults)())
    }

    /// The parameter struct, when it is a `P`.
    pub fn params<P: TableKind>(&self) -> Option<&P> {
        self.0.as_any().downcast_ref()
    }

    /// TOML text of every key; `resolved = false` leaves keys whose default is computed from
    /// others commented out.
    pub fn to_toml(&self, out: &FrameOutput, resolved: bool) -> String {
        self.0.to_toml(out, resolved)
    }

    /// Every key of the kind, for sweeps and `--set` hints (none for a schema kind).
    pub fn keys(kind: Kind) -> Vec<&'static str> {
        kind.key_table().map_or_else(Vec::new, |t| (t.keys)())
    }
}

/// An array of strings (`output.observers`); anything else is an error, pushed to `errs`.
fn string_list(key: &str, v: &Value, errs: &mut Vec<ScenarioError>) -> Vec<String> {
    let Some(items) = v.as_array() else {
        errs.push(ScenarioError::new(
            key,
            format!(
                "expected an array such as [\"soil\"], found {}",
                describe(v)
            ),
        ));
        return Vec::new();
    };
    let mut out = Vec::new();
    for (k, item) in items.iter().enumerate() {
        match item.as_str() {
            Some(s) => out.push(s.to_string()),
            None => errs.push(ScenarioError::new(
                &format!("{key}[{k}]"),
                format!("expected a string, found {}", describe(item)),
            )),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        toml::from_str(text).unwrap()
    }

    fn kind(name: &str) -> Kind {
        Kind::from_name(name).unwrap()
    }

    fn parse(kind: Kind, t: &toml::Table) -> Result<(Appendage, FrameOutput), ScenarioErrors> {
        (kind.key_table().unwrap().parse)(t)
    }

    #[test]
    fn every_kind_round_trips_through_its_resolved_text() {
        for kind in Kind::all().filter(|k| k.has_key_table()) {
            let a = Appendage::default_of(kind).unwrap();
            let out = FrameOutput::default_for(kind);
            for resolved in [true, false] {
                let text = a.to_toml(&out, resolved);
                let (b, o) = parse(kind, &table(&text)).unwrap_or_else(|e| panic!("{e}\n{text}"));
                let again = b.to_toml(&o, true);
                assert_eq!(again, a.to_toml(&out, true), "{kind:?} resolved={resolved}");
            }
        }
    }

    #[test]
    fn keys_set_their_fields_and_unknown_keys_get_the_closest() {
        let (a, _) = parse(
            kind("pendulum"),
            &table("scenario = \"pendulum\"\n[pendulum]\nomega = 20\n"),
        )
        .unwrap();
        let p: &regolith_testbeds::pendulum::PendulumParams = a.params().unwrap();
        assert_eq!(p.omega, 20.0);
        let e = parse(
            kind("column"),
            &table("scenario = \"column\"\n[column]\naspekt = 2\n"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("column.aspekt") && e.contains("`column.aspect`"),
            "{e}"
        );
        let e = parse(
            kind("projectile"),
            &table("scenario = \"projectile\"\n[bed]\nrows = -3\n"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("bed.rows") && e.contains(">= 0"), "{e}");
    }

    #[test]
    fn shapes_and_types_read_like_the_other_kinds() {
        let err = |text: &str| {
            parse(kind("pendulum"), &table(text))
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            err("pendulum = [1, 2]\n"),
            "pendulum: expected a table of keys (length, width, ...), found an array"
        );
        assert_eq!(
            err("[pendulum]\nomega = \"a\"\n"),
            "pendulum.omega: expected a number, found a string \"a\""
        );
        assert_eq!(
            err("[pendulum.omega]\na = 1\n"),
            "pendulum.omega: expected a number, found a table"
        );
        assert_eq!(
            err("[output]\nrender = 1\n"),
            "output.render: expected true or false, found the number 1"
        );
        assert!(err("[pendulum]\nfoo = 1\n").contains("unknown key in [pendulum] (valid: length,"));
    }
}
