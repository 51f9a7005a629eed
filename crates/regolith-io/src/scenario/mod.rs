//! Scenario files (README.md): the serde schema, validation with key paths, and what a
//! resolved scenario runs. This module serves the set-up before the first step.
//!
//! Pipeline: TOML text (file or built-in) -> `toml::Table` (syntax errors with line and column)
//! -> `--set` overrides -> unknown-key check (full path and the closest valid key) -> serde
//! structs ([`schema`]) -> [`Scenario::resolve`] (every default made explicit, every range
//! checked) -> [`Scenario::prepare`] (`build.rs`: the kind's test bed, refused when dt exceeds
//! the critical step).
//!
//! Adding a scenario kind: ARCHITECTURE.md "Adding a test bed".
//!
//! The scenario layer, the lowest of regolith-io: may use regolith-formats,
//! regolith-testbeds and regolith-engine, never the run loop (`crate::run_loop`), the studies
//! (`crate::studies`) or experiment analysis (`crate::experiment`); its own tests aside. The
//! test `tests/layers.rs` enforces it.

#[macro_use]
pub mod appendage;
mod appendage_bed;
mod build;
pub mod builtin;
pub mod keys;
pub mod keyspec;
pub mod keywords;
pub mod kinds;
pub mod law_keys;
pub mod pairs;
pub mod photoelastic;
pub mod saved;

pub mod schema;
mod structure;
mod validate;

pub use appendage::{Appendage, FrameOutput};
pub use build::{Built, WheelBuilt};
pub use kinds::Kind;
pub use regolith_testbeds::observe::probe::{Probe, SoilProbe};
pub use schema::ScenarioFile;
pub use structure::syntax_error;

use appendage_bed::AppendageBed;
use regolith_engine::bodies::Dof;
use regolith_engine::contact::Friction;
use regolith_engine::grains::{ElementClass, Grain};
use regolith_engine::integrate::Integrator;
use regolith_engine::world::{Material, World, WorldConfig};
use regolith_testbeds::beds::stepped::SteppedBed;
use regolith_testbeds::filter::SavitzkyGolay;
use regolith_testbeds::params::{ContactModel, Keyword};
use regolith_testbeds::testbed::TestBed;
use regolith_testbeds::wheel::WheelSim;

/// Contact-law keywords of `material.model`.
pub const MODEL_NAMES: &[&str] = regolith_engine::Model::NAMES;

/// `walls.kind` keywords.
pub const WALL_KIND_NAMES: [&str; 2] = ["segments", "circles"];

/// A bad input: the key path (`bed.radius`, `grains[3].x`; empty for whole-file problems)
/// and what is wrong, with the value and the allowed range.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// Dotted key path.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

impl ScenarioError {
    /// An error about `key`.
    pub fn new(key: &str, message: String) -> Self {
        ScenarioError {
            key: key.to_string(),
            message,
        }
    }
}

impl From<regolith_testbeds::params::ParamError> for ScenarioError {
    fn from(e: regolith_testbeds::params::ParamError) -> Self {
        ScenarioError::new(&e.key, e.message())
    }
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}", self.message)
        } else if self.message.starts_with("= ") {
            write!(f, "{} {}", self.key, self.message)
        } else {
            write!(f, "{}: {}", self.key, self.message)
        }
    }
}

/// All the errors of one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioErrors(pub Vec<ScenarioError>);

impl std::fmt::Display for ScenarioErrors {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (k, e) in self.0.iter().enumerate() {
            if k > 0 {
                writeln!(f)?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ScenarioErrors {}

impl From<ScenarioError> for ScenarioErrors {
    fn from(e: ScenarioError) -> Self {
        ScenarioErrors(vec![e])
    }
}

/// A validated scenario with every default made explicit.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Its kind.
    pub kind: Kind,
    /// The resolved keys: serialising them gives a file that reproduces the run. For an
    /// appendage kind only `scenario`, `dt` and `output` are meaningful; the rest is in
    /// `appendage`.
    pub spec: ScenarioFile,
    /// The parameters of a key-table kind's scenario ([`appendage`]).
    pub appendage: Option<Appendage>,
}

impl Scenario {
    /// Remarks on output intervals shorter than dt: like every interval, they are rounded to
    /// a whole number of steps (at least one), so the run writes less often than asked.
    /// Public for the key-table kinds, whose runs are not built here.
    pub fn interval_warnings(&self) -> Vec<String> {
        let o = &self.spec.output;
        let dt = self.spec.dt;
        let mut w = Vec::new();
        let own = self
            .appendage
            .as_ref()
            .map_or_else(Vec::new, |a| a.intervals());
        for (key, v, what) in [
            ("output.interval", o.interval, "a time-series row"),
            ("output.frames", o.frames, "a frame"),
        ]
        .into_iter()
        .chain(own)
        {
            if v > 0.0 && v < dt && (key != "output.frames" || !o.frame_formats.is_empty()) {
                w.push(format!(
                    "{key} = {v} s is shorter than dt = {dt} s: {what} is written every step \
                     (every {dt} s) instead"
                ));
            }
        }
        w
    }

    /// The observers added to the run's time series (`output.observers`), fresh.
    pub fn observers(&self) -> Vec<(&'static str, Box<dyn Probe>)> {
        self.spec
            .output
            .observers
            .iter()
            .map(|n| regolith_testbeds::observe::addable(n).expect("output.observers was checked"))
            .collect()
    }

    /// World steps between frames (`output.frames` over `dt`), when frames are written.
    pub fn frame_every(&self) -> Option<u64> {
        let s = &self.spec;
        (s.output.frames > 0.0 && !s.output.frame_formats.is_empty())
            .then(|| ((s.output.frames / s.dt).round() as u64).max(1))
    }

    /// Parses, overrides (`KEY=VALUE` strings) and resolves a scenario text. `origin` names the
    /// file in syntax errors.
    pub fn from_toml(
        text: &str,
        origin: &str,
        sets: &[String],
    ) -> Result<Scenario, ScenarioErrors> {
        let mut table: toml::Table =
            toml::from_str(text).map_err(|e| structure::syntax_error(text, origin, &e))?;
        keys::apply_sets(&mut table, sets)?;
        let pairs = pairs::take(&mut table)?;
        let kind = table
            .get("scenario")
            .and_then(|v| v.as_str())
            .and_then(Kind::from_name);
        if let Some(kind) = kind.filter(|k| k.has_key_table()) {
            let mut s = Scenario::from_appendage_table(kind, &table)?;
            let a = s.appendage.as_mut().expect("a key-table kind");
            return match a.pairs_mut() {
                Some(p) => {
                    *p = pairs;
                    Ok(s)
                }
                None if pairs.is_empty() => Ok(s),
                None => Err(ScenarioError::new(
                    "material.pair",
                    format!("the {} kind takes no per-pair material tables", kind.name()),
                )
                .into()),
            };
        }
        let law = law_keys::take(&mut table)?;
        let unknown = keys::check_unknown(&table);
        if !unknown.is_empty() {
            return Err(ScenarioErrors(unknown));
        }
        let misshapen = structure::check_shapes(&table);
        if !misshapen.is_empty() {
            return Err(ScenarioErrors(misshapen));
        }
        if let Some(schema) = kind.and_then(|k| k.schema_keys()) {
            (schema.table_defaults)(&mut table);
        }
        if !table.contains_key("scenario") {
            return Err(ScenarioError::new(
                "scenario",
                format!(
                    "missing; a scenario file names its kind in its first key, e.g. \
                     scenario = \"bed\" (one of: {})",
                    kinds::names().join(", ")
                ),
            )
            .into());
        }
        // `[[walls]]` (segments) and `[walls]` (a box) share a name in TOML; only the array
        // form moves (the table form stays `walls`).
        if matches!(table.get("walls"), Some(toml::Value::Array(_))) {
            if let Some(w) = table.remove("walls") {
                table.insert("wall_segments".into(), w);
            }
        }
        let mut file: ScenarioFile = serde_path_to_error::deserialize(toml::Value::Table(table))
            .map_err(|e| {
                let path = e.path().to_string().replace("wall_segments", "walls");
                // The bare message: toml's Display adds a second line `in <internal path>`.
                let msg = e.inner().message();
                let msg = if msg.contains("untagged enum DofSpec") {
                    "expected \"free\", \"fixed\" or a velocity table [[t, v], ...]".to_string()
                } else if msg.contains("untagged enum MotionSpec") {
                    "expected \"free\", \"fixed\" or a table { vx = ..., vy = ..., omega = ... } \
                     whose entries are \"free\", \"fixed\" or [[t, v], ...]"
                        .to_string()
                } else {
                    structure::user_message(msg)
                };
                ScenarioError::new(if path == "." { "" } else { &path }, msg)
            })?;
        file.material.law = law;
        file.material.pairs = pairs;
        Scenario::resolve(file)
    }

    /// A key-table kind's scenario from its table.
    fn from_appendage_table(kind: Kind, table: &toml::Table) -> Result<Scenario, ScenarioErrors> {
        // `[photoelastic]` is common to every kind; the kind's own keys are the rest.
        let mut table = table.clone();
        let photo = match table.remove("photoelastic") {
            Some(v) => Some(photoelastic::parse(&v).map_err(ScenarioErrors)?),
            None => None,
        };
        let report = take_report(&mut table).map_err(|e| ScenarioErrors(vec![e]))?;
        let (a, out) = (kind.key_table().expect("a key-table kind").parse)(&table)?;
        let mut base = toml::Table::new();
        base.insert("scenario".into(), toml::Value::String(kind.name().into()));
        let mut spec: ScenarioFile = toml::Value::Table(base)
            .try_into()
            .expect("defaults deserialise");
        let (dt, interval) = a.timing();
        spec.dt = dt;
        spec.output.interval = interval;
        spec.output.frames = out.frames;
        spec.output.frame_formats = out.frame_formats;
        spec.output.render = out.render;
        spec.output.photoelastic = out.photoelastic;
        spec.output.report = report;
        spec.output.observers = out.observers;
        spec.output.checkpoint = out.checkpoint;
        spec.photoelastic = Some(photo.unwrap_or_default().resolved());
        if let Some(e) = photoelastic::check_output(
            spec.output.photoelastic,
            spec.output.frames,
            &spec.output.frame_formats,
        ) {
            return Err(ScenarioErrors(vec![e]));
        }
        Ok(Scenario {
            kind,
            spec,
            appendage: Some(a),
        })
    }

    /// Frame output of the scenario.
    pub fn frame_output(&self) -> FrameOutput {
        FrameOutput {
            frames: self.spec.output.frames,
            frame_formats: self.spec.output.frame_formats.clone(),
            render: self.spec.output.render,
            photoelastic: self.spec.output.photoelastic,
            observers: self.spec.output.observers.clone(),
            checkpoint: self.spec.output.checkpoint,
        }
    }

    /// A built-in scenario by name, with overrides.
    pub fn builtin(name: &str, sets: &[String]) -> Result<Scenario, ScenarioErrors> {
        let text = builtin::text(name).ok_or_else(|| {
            ScenarioError::new(
                "",
                format!(
                    "no built-in scenario `{name}`; built-ins: {}",
                    builtin::names().join(", ")
                ),
            )
        })?;
        Scenario::from_toml(text, name, sets)
    }

    /// Validates `file` and fills in every default.
    pub fn resolve(file: ScenarioFile) -> Result<Scenario, ScenarioErrors> {
        validate::resolve(file)
    }

    /// The resolved scenario as TOML (every key explicit).
    pub fn to_toml(&self) -> String {
        if let Some(a) = &self.appendage {
            return format!(
                "# Resolved by regolith: every key is explicit; `regolith run` on this file \
                 reproduces the run.\n{}",
                a.to_toml(&self.frame_output(), true)
            ) + &a.pairs().map_or(String::new(), |p| p.to_toml())
                + "\n"
                + &photoelastic::to_toml(&self.photoelastic());
        }
        let mut v = toml::Value::try_from(&self.spec).expect("scenario serialises");
        if let toml::Value::Table(t) = &mut v {
            if let Some(w) = t.remove("wall_segments") {
                t.insert("walls".into(), w);
            }
            // Written below with its comments.
            t.remove("photoelastic");
            if let Some(toml::Value::Table(m)) = t.get_mut("material") {
                law_keys::write(m, &self.spec.material.law);
            }
        }
        let body = toml::to_string(&v).expect("scenario serialises");
        // The kind first, as the contract asks.
        let (first, rest): (Vec<&str>, Vec<&str>) =
            body.lines().partition(|l| l.starts_with("scenario = "));
        let mut out = String::from(
            "# Resolved by regolith: every key is explicit; `regolith run` on this file \
             reproduces the run.\n",
        );
        for l in first.iter().chain(rest.iter()) {
            out.push_str(l);
            out.push('\n');
        }
        out.push_str(&self.spec.material.pairs.to_toml());
        out.push('\n');
        out.push_str(&photoelastic::to_toml(&self.photoelastic()));
        out
    }

    /// The `[photoelastic]` table, defaults filled in.
    pub fn photoelastic(&self) -> photoelastic::PhotoelasticSection {
        self.spec.photoelastic.clone().unwrap_or_default()
    }
}

/// `output.report` of an appendage kind, taken out of its table before the kind's key table
/// reads the rest (the page is no part of the run's results, so the kind need not know it).
fn take_report(table: &mut toml::Table) -> Result<bool, ScenarioError> {
    let Some(toml::Value::Table(out)) = table.get_mut("output") else {
        return Ok(false);
    };
    match out.remove("report") {
        None => Ok(false),
        Some(toml::Value::Boolean(b)) => Ok(b),
        Some(v) => Err(ScenarioError::new(
            "output.report",
            format!("expected true or false, found {v} ({})", v.type_str()),
        )),
    }
}

/// `walls.kind` of a bed's box.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WallKind {
    /// `segments`: analytic wall segments.
    Segments,
    /// `circles`: fixed bodies of circles of the largest grain radius.
    Circles,
}

impl Keyword for WallKind {
    const NAMES: &'static [&'static str] = &WALL_KIND_NAMES;
    fn name(self) -> &'static str {
        match self {
            WallKind::Segments => WALL_KIND_NAMES[0],
            WallKind::Circles => WALL_KIND_NAMES[1],
        }
    }
    fn from_name(s: &str) -> Option<Self> {
        [WallKind::Segments, WallKind::Circles]
            .into_iter()
            .find(|k| k.name() == s)
    }
}

/// Keywords of a custom body's `motion` and of each of its degrees of freedom.
pub const DOF_NAMES: [&str; 2] = ["fixed", "free"];

/// A degree of freedom by keyword (one of [`DOF_NAMES`]).
pub fn dof_of(name: &str) -> Option<Dof> {
    match name {
        "fixed" => Some(Dof::fixed()),
        "free" => Some(Dof::Free),
        _ => None,
    }
}

/// Keywords of a custom body's `class`.
pub const BODY_CLASS_NAMES: [&str; 2] = ["body", "wall"];

/// A custom body's element class by keyword (one of [`BODY_CLASS_NAMES`]).
pub fn body_class_of(name: &str) -> Option<ElementClass> {
    match name {
        "body" => Some(ElementClass::Body),
        "wall" => Some(ElementClass::Wall),
        _ => None,
    }
}

/// Centre of mass (`centroid`, else the area-weighted centre of the circles), mass and inertia
/// of a custom body:
/// the given values, else density * area * thickness and the sum of the disks' inertias about
/// the centre (overlaps counted twice: give `mass`/`inertia` for exact values).
pub fn body_mass_properties(
    density: f64,
    thickness: f64,
    b: &schema::BodySpec,
) -> ([f64; 2], f64, f64) {
    let disk = |r: f64| density * std::f64::consts::PI * r * r * thickness;
    let areas: Vec<f64> = b.circles.iter().map(|c| c[2] * c[2]).collect();
    let total: f64 = areas.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let com = b.centroid.unwrap_or([
        b.circles
            .iter()
            .zip(&areas)
            .map(|(c, a)| c[0] * a)
            .sum::<f64>()
            / total,
        b.circles
            .iter()
            .zip(&areas)
            .map(|(c, a)| c[1] * a)
            .sum::<f64>()
            / total,
    ]);
    let mass = b
        .mass
        .unwrap_or_else(|| b.circles.iter().map(|c| disk(c[2])).sum());
    let inertia = b.inertia.unwrap_or_else(|| {
        let m_of = |c: &[f64; 3]| mass * c[2] * c[2] / total;
        b.circles
            .iter()
            .map(|c| {
                let d2 = (c[0] - com[0]).powi(2) + (c[1] - com[1]).powi(2);
                m_of(c) * (0.5 * c[2] * c[2] + d2)
            })
            .sum::<f64>()
    });
    (com, mass, inertia)
}

#[cfg(test)]
mod key_tests;
#[cfg(test)]
mod tests;
