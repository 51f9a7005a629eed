//! The registry of scenario kinds: one [`KindSpec`] per kind, written in the kind's own module
//! (`bed.rs`, `wheel.rs`, ...), and one list of them, `KINDS`. Everything that depends on a
//! kind (validation, `scenario print`/`list`, sweeps, plots, the CLI, the Python package) looks
//! it up here; nothing else names a kind. ARCHITECTURE.md "Adding a test bed".
//!
//! A kind is a struct of plain data and function pointers rather than a trait: a kind has no
//! state of its own, the registry is a `static` list, and each entry reads as a table of what
//! the kind is.

#[macro_use]
pub mod shared;
mod bed;
mod column;
mod custom;
#[cfg(test)]
mod demo;
mod pendulum;
mod projectile;
mod robot;
mod wheel;

use super::appendage::{Appendage, FrameOutput};
use super::keyspec::KeySpec;
use super::schema::ScenarioFile;
use super::validate::Checker;
use super::{Scenario, ScenarioErrors};
use regolith_engine::World;
use regolith_testbeds::testbed::TestBed;

/// Every scenario kind, in the order messages and `regolith scenario list` show them (the
/// default built-in's kind first).
static KINDS: &[&KindSpec] = &[
    &wheel::KIND,
    &pendulum::KIND,
    &projectile::KIND,
    &column::KIND,
    &bed::KIND,
    &custom::KIND,
    &robot::KIND,
    #[cfg(test)]
    &demo::KIND,
];

/// What a scenario kind is: its keyword, its keys, what it writes and how it is built.
pub struct KindSpec {
    /// Keyword (`scenario = "NAME"`).
    pub name: &'static str,
    /// One line for `regolith scenario list` and help texts.
    pub about: &'static str,
    /// How its keys are read and checked.
    pub keys: Keys,
    /// Columns of its `timeseries.csv` (units: regolith-viz `plot.rs` and the README).
    pub columns: fn() -> Vec<&'static str>,
    /// Whether it can checkpoint, resume and save its state.
    pub resumable: bool,
    /// Whether its bed keeps its world after the run (a session reads the final state).
    pub keeps_world: bool,
    /// What `t` of its time series counts from.
    pub time: TimeBase,
    /// Whether `summary.json` has figures of its own (the CLI prints them as a table).
    pub own_summary: bool,
    /// Its built-in scenarios (the first named after the kind states its defaults).
    pub builtins: &'static [Builtin],
    /// The test bed of a resolved scenario of this kind.
    pub build: fn(&Scenario) -> Result<Box<dyn TestBed>, ScenarioErrors>,
}

// What the time column `t` of a kind's series counts: plain data that regolith-viz reads
// too, so it lives in regolith-formats.
pub use regolith_formats::layout::{RunKind, TimeBase};

/// A built-in scenario of a kind.
pub struct Builtin {
    /// Name (`regolith run NAME`).
    pub name: &'static str,
    /// One line for `regolith scenario list`.
    pub about: &'static str,
    /// Its text.
    pub text: BuiltinText,
}

/// Where a built-in's TOML text comes from.
pub enum BuiltinText {
    /// Written out, comments included; placeholders such as `{integrators}` in it become the
    /// registries' keyword lists ([`super::keywords`]), and a key without a comment gets its
    /// key table's (meaning, unit, source) when printed.
    Toml(&'static str),
    /// The kind's key table at its defaults, after this comment header.
    Defaults(&'static str),
}

/// How a kind's keys are read.
pub enum Keys {
    /// The shared serde schema ([`super::schema`]) with the kind's own checks.
    Schema(SchemaKeys),
    /// One key table over the kind's parameter struct ([`super::appendage`]).
    Table(TableKeys),
}

/// A kind read through the shared serde schema (`bed`, `custom`, `wheel`).
pub struct SchemaKeys {
    /// Default `settle_time` and `duration` \[s\].
    pub timing: fn() -> (f64, f64),
    /// Tables that only this kind reads: the other kinds refuse them, naming this one.
    pub own_tables: &'static [&'static str],
    /// Defaults that differ from the schema's, filled into the file's table before it is read.
    pub table_defaults: fn(&mut toml::Table),
    /// The kind's own checks and defaults; returns the smallest grain radius (for the skin).
    pub(crate) resolve: fn(&mut Checker, &mut ScenarioFile) -> f64,
    /// Checks of the resolved scenario as a whole (overlaps of listed grains).
    pub(crate) check_resolved: fn(&mut Checker, &Scenario),
    /// How [`Scenario::build`] makes its world; `None`: the kind has its own phases.
    pub furnish: Option<Furnish>,
    /// The typed description of every key it takes ([`shared::schema_common`] and its own
    /// tables'); defaults left `-` are read from the kind's resolved minimal scenario.
    pub specs: fn() -> Vec<KeySpec>,
}

/// A kind read from one key table ([`super::appendage`]'s `TableKind`).
pub struct TableKeys {
    /// Parses the file's table (overrides applied).
    pub parse: fn(&toml::Table) -> Result<(Appendage, FrameOutput), ScenarioErrors>,
    /// The kind's parameters at their defaults.
    pub defaults: fn() -> Appendage,
    /// Every key of the table (sweeps, `--set` hints).
    pub keys: fn() -> Vec<&'static str>,
    /// The kind's default frame output.
    pub frames: fn() -> FrameOutput,
    /// The typed description of every key, defaults included.
    pub specs: fn() -> Vec<KeySpec>,
}

/// A scenario kind: a handle on its [`KindSpec`] in the registry.
#[derive(Clone, Copy)]
pub struct Kind(&'static KindSpec);

impl PartialEq for Kind {
    fn eq(&self, other: &Kind) -> bool {
        self.0.name == other.0.name
    }
}

impl Eq for Kind {}

impl std::fmt::Debug for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Kind({})", self.0.name)
    }
}

impl Kind {
    /// Kind by keyword.
    pub fn from_name(s: &str) -> Option<Kind> {
        KINDS.iter().find(|k| k.name == s).map(|k| Kind(k))
    }

    /// Every kind, in registry order.
    pub fn all() -> impl Iterator<Item = Kind> {
        KINDS.iter().map(|k| Kind(k))
    }

    /// Keyword.
    pub fn name(self) -> &'static str {
        self.0.name
    }

    /// The kind's description.
    pub fn spec(self) -> &'static KindSpec {
        self.0
    }

    /// Columns of the kind's `timeseries.csv`, so that readers (`regolith render`) can check
    /// a run directory against what its kind writes.
    pub fn timeseries_columns(self) -> Vec<&'static str> {
        (self.0.columns)()
    }

    /// The key table of a kind read from one ([`Keys::Table`]).
    pub fn key_table(self) -> Option<&'static TableKeys> {
        match &self.0.keys {
            Keys::Table(t) => Some(t),
            Keys::Schema(_) => None,
        }
    }

    /// The schema checks of a kind read through the serde schema ([`Keys::Schema`]).
    pub fn schema_keys(self) -> Option<&'static SchemaKeys> {
        match &self.0.keys {
            Keys::Schema(s) => Some(s),
            Keys::Table(_) => None,
        }
    }

    /// The typed description of every key of the kind, with its default: the one table that
    /// range messages, printed comments and the key reference read.
    pub fn key_specs(self) -> Vec<KeySpec> {
        match &self.0.keys {
            Keys::Table(t) => (t.specs)(),
            Keys::Schema(s) => with_resolved_defaults(self, (s.specs)()),
        }
    }

    /// The key descriptions as declared, without defaults read from a resolved scenario
    /// (the validation of a schema kind reads these: it is what resolves one).
    pub(crate) fn declared_key_specs(self) -> Vec<KeySpec> {
        match &self.0.keys {
            Keys::Table(t) => (t.specs)(),
            Keys::Schema(s) => (s.specs)(),
        }
    }

    /// Whether the kind reads one key table.
    pub fn has_key_table(self) -> bool {
        self.key_table().is_some()
    }

    /// Whether the series' time counts from a drive phase's start.
    pub fn driven(self) -> bool {
        matches!(self.0.time, TimeBase::Drive(_))
    }

    /// What a reader of a run directory (regolith-viz) needs to know of this kind.
    pub fn run_kind(self) -> RunKind {
        RunKind {
            name: self.name(),
            columns: self.timeseries_columns(),
            time: self.0.time,
        }
    }
}

/// [`Kind::run_kind`] of the kind named `name` (`None`: no such kind); what
/// `regolith_viz::RenderOptions::kind_of` takes.
pub fn run_kind(name: &str) -> Option<RunKind> {
    Kind::from_name(name).map(Kind::run_kind)
}

/// Keywords of every kind, for messages.
pub fn names() -> Vec<&'static str> {
    KINDS.iter().map(|k| k.name).collect()
}

/// The kinds that can checkpoint and save their state, as prose (`a, b and c`).
pub fn resumable_names() -> String {
    names_where(|k| k.resumable)
}

/// The kinds whose beds keep no world after their run, as prose.
pub fn worldless_names() -> String {
    names_where(|k| !k.keeps_world)
}

/// The kinds for which `pick` holds, as prose (`a, b and c`).
fn names_where(pick: fn(&KindSpec) -> bool) -> String {
    let n: Vec<&str> = KINDS.iter().filter(|k| pick(k)).map(|k| k.name).collect();
    match n.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        Some((last, _)) => last.to_string(),
        None => String::new(),
    }
}

/// The kind that owns a schema table only one kind reads (`wheel`, `control`, ...).
pub fn owner_of_table(table: &str) -> Option<Kind> {
    Kind::all().find(|k| {
        k.schema_keys()
            .is_some_and(|s| s.own_tables.contains(&table))
    })
}

/// Every built-in with its kind, in registry order.
pub fn builtins() -> impl Iterator<Item = (Kind, &'static Builtin)> {
    Kind::all().flat_map(|k| k.0.builtins.iter().map(move |b| (k, b)))
}

/// The built-in that `regolith run` runs when it is given no scenario.
pub const DEFAULT_BUILTIN: &str = wheel::DEFAULT_BUILTIN;

/// A world's grains as the scenario starts them: centre, radius, velocity, spin.
pub type GrainStart = ([f64; 2], f64, [f64; 2], f64);

/// A kind built by [`Scenario::build`] (`bed`, `custom`): its grains and what else its
/// world holds.
pub struct Furnish {
    /// The grains at t = 0, in id order.
    pub grains: fn(&Scenario) -> Vec<GrainStart>,
    /// Walls and bodies added to the world after the grains.
    pub rest: fn(&Scenario, &mut World),
}

/// A schema kind's key descriptions with each unstated default (`-`) read from the kind's
/// minimal scenario (`scenario = "NAME"`) once resolved: the defaults the code applies.
fn with_resolved_defaults(kind: Kind, mut specs: Vec<KeySpec>) -> Vec<KeySpec> {
    let text = format!("scenario = \"{}\"\n", kind.name());
    let Ok(resolved) = Scenario::from_toml(&text, "defaults", &[]) else {
        return specs;
    };
    let Ok(table) = toml::from_str::<toml::Table>(&resolved.to_toml()) else {
        return specs;
    };
    for spec in specs.iter_mut().filter(|s| s.default == "-") {
        let mut at = Some(&table);
        let mut value = None;
        for part in spec.key.split('.') {
            value = at.and_then(|t| t.get(part));
            at = value.and_then(|v| v.as_table());
        }
        if let Some(v) = value.filter(|v| !v.is_table()) {
            spec.default = v.to_string().into();
        }
    }
    specs
}
