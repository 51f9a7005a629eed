//! The calibration file (`regolith calibrate CAL.toml`) and the design file (`regolith
//! optimize OPT.toml`): one schema, checked as a whole before any run, each error naming its
//! key (README.md "Calibration and design optimisation").

use crate::experiment::series::Series;
use crate::scenario::{syntax_error, ScenarioError, ScenarioErrors};
use crate::sweep::check_key;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// Top-level keys.
pub const PLAN_KEYS: [&str; 12] = [
    "base",
    "model",
    "rft",
    "seeds",
    "seed_key",
    "set",
    "parameter",
    "target",
    "objective",
    "constraint",
    "method",
    "stop",
];

/// How a parameter maps the optimiser's unit interval onto its range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// min + u (max - min).
    Lin,
    /// Geometric: min (max / min)^u.
    Log,
}

/// A varied scenario key.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Dotted scenario key.
    pub key: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Scale.
    pub scale: Scale,
    /// Rounded to a whole number (a lug count).
    pub integer: bool,
}

impl Parameter {
    /// The value at `u` in [0, 1].
    pub fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let v = match self.scale {
            Scale::Lin => self.min + u * (self.max - self.min),
            Scale::Log => (self.min.ln() + u * (self.max / self.min).ln()).exp(),
        };
        if self.integer {
            v.round().clamp(self.min.ceil(), self.max.floor())
        } else {
            v
        }
    }

    /// `u` of a value (the inverse of [`Parameter::value`] before rounding).
    pub fn unit(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Lin => (v - self.min) / (self.max - self.min),
            Scale::Log => (v / self.min).ln() / (self.max / self.min).ln(),
        }
    }

    /// The value as a scenario TOML value (an integer parameter as an integer).
    pub fn toml(&self, v: f64) -> Value {
        if self.integer {
            Value::Integer(v as i64)
        } else {
            Value::Float(v)
        }
    }
}

/// How a series target compares DEM and experiment (experiment `metrics.rs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distance {
    /// RMS difference over the window, relative to the experiment's RMS there.
    Rms,
    /// Ratio of the peaks, distance |ratio - 1|.
    PeakRatio,
    /// Offset of the peak times, relative to the window's length.
    PeakTime,
}

/// `distance` keywords.
pub const DISTANCE_NAMES: [&str; 3] = ["rms", "peak_ratio", "peak_time"];

/// What a target measures.
#[derive(Clone, Debug, PartialEq)]
pub enum Measure {
    /// A figure of `summary.json` and its measured value; distance relative to `scale`.
    Summary {
        /// Summary key.
        key: String,
        /// Measured value.
        value: f64,
        /// Scale of the relative difference (default |value|).
        scale: f64,
    },
    /// A column of an imported experiment's `timeseries.csv` against a run's column.
    Series {
        /// The experiment's file.
        file: PathBuf,
        /// Its column.
        column: String,
        /// The run's column (default: the same name).
        dem_column: String,
        /// Times and values of the experiment.
        t: Vec<f64>,
        /// Values.
        y: Vec<f64>,
        /// Distance.
        distance: Distance,
        /// Window \[s\] (default: the span both cover).
        window: Option<(f64, f64)>,
    },
}

/// One term of the loss: weight x distance^2.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// What it measures.
    pub measure: Measure,
    /// Weight.
    pub weight: f64,
}

/// A design objective (`regolith optimize`).
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    /// Summary key.
    pub key: String,
    /// Maximise (true) or minimise.
    pub maximise: bool,
}

/// A constraint on a summary figure: min <= value <= max.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// Summary key.
    pub key: String,
    /// Lower limit.
    pub min: Option<f64>,
    /// Upper limit.
    pub max: Option<f64>,
}

/// What is optimised.
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// Fit targets (calibrate).
    Fit(Vec<Target>),
    /// An objective under constraints (optimize).
    Design(Objective, Vec<Constraint>),
}

/// Settings of the method.
#[derive(Clone, Debug, PartialEq)]
pub struct Method {
    /// Base samples of the Saltelli screening (0: no screening).
    pub screening: usize,
    /// Initial CMA-ES step in the unit cube.
    pub sigma0: f64,
    /// CMA-ES population (0: 4 + 3 ln n).
    pub population: usize,
    /// Seed of the optimiser.
    pub seed: u64,
}

/// Stop rules.
#[derive(Clone, Debug, PartialEq)]
pub struct Stop {
    /// Most runs (candidates x packing seeds).
    pub budget: usize,
    /// Stop when CMA-ES's largest coordinate spread in the unit cube falls below this.
    pub sigma: f64,
    /// Stop when the best loss falls below this (calibrate).
    pub tolerance: f64,
}

/// A parsed plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Base scenario: a built-in name or a path (relative to the plan file).
    pub base: String,
    /// Packing seeds of every candidate.
    pub seeds: Vec<i64>,
    /// The key the seeds set.
    pub seed_key: String,
    /// Fixed overrides.
    pub set: Vec<(String, Value)>,
    /// Varied keys.
    pub parameters: Vec<Parameter>,
    /// What is optimised.
    pub goal: Goal,
    /// Method.
    pub method: Method,
    /// Stop rules.
    pub stop: Stop,
    /// `model = "rft"`: the runs go to the RFT surrogate with this `[rft]` table (its `maps`
    /// made absolute), written into every generated sweep; `None`: the DEM.
    pub surrogate: Option<Table>,
}

/// Which command reads the file: the goal keys it takes differ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    /// `regolith calibrate`: `[[target]]`.
    Calibrate,
    /// `regolith optimize`: `[objective]`, `[[constraint]]`.
    Optimize,
}

fn err(key: &str, msg: String) -> ScenarioError {
    ScenarioError::new(key, msg)
}

fn closest_of(key: &str, valid: &[&str]) -> String {
    match crate::scenario::keys::closest(key, valid.iter().copied()) {
        Some(k) => format!("did you mean `{k}`?"),
        None => format!("valid: {}", valid.join(", ")),
    }
}

/// Unknown keys of table `t` (named `path`) against `valid`.
fn check_keys(t: &Table, path: &str, valid: &[&str], errs: &mut Vec<ScenarioError>) {
    for k in t.keys() {
        if !valid.contains(&k.as_str()) {
            let full = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            errs.push(err(&full, format!("unknown key; {}", closest_of(k, valid))));
        }
    }
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// Reads a number at `t[k]`, `None` when absent.
fn num(t: &Table, path: &str, k: &str, errs: &mut Vec<ScenarioError>) -> Option<f64> {
    let v = t.get(k)?;
    match number(v).filter(|x| x.is_finite()) {
        Some(x) => Some(x),
        None => {
            errs.push(err(
                &format!("{path}.{k}"),
                format!("= {v}: expected a number"),
            ));
            None
        }
    }
}

fn string(t: &Table, path: &str, k: &str, errs: &mut Vec<ScenarioError>) -> Option<String> {
    match t.get(k)? {
        Value::String(s) if !s.trim().is_empty() => Some(s.clone()),
        v => {
            errs.push(err(
                &format!("{path}.{k}"),
                format!("= {v}: expected a string"),
            ));
            None
        }
    }
}

fn tables<'a>(root: &'a Table, k: &str, errs: &mut Vec<ScenarioError>) -> Vec<(String, &'a Table)> {
    match root.get(k) {
        None => Vec::new(),
        Some(Value::Array(items)) => items
            .iter()
            .enumerate()
            .filter_map(|(i, v)| match v {
                Value::Table(t) => Some((format!("{k}[{}]", i + 1), t)),
                other => {
                    errs.push(err(
                        &format!("{k}[{}]", i + 1),
                        format!("= {other}: expected a table ([[{k}]])"),
                    ));
                    None
                }
            })
            .collect(),
        Some(v) => {
            errs.push(err(k, format!("= {v}: expected [[{k}]] tables")));
            Vec::new()
        }
    }
}

impl Plan {
    /// Parses a plan; `origin` names it in syntax errors and `dir` is the folder that
    /// experiment paths are relative to (experiment files are read and their columns checked
    /// here, so a missing column fails before any run).
    pub fn from_toml(
        text: &str,
        origin: &str,
        dir: &Path,
        command: Command,
    ) -> Result<Plan, ScenarioErrors> {
        let root: Table = toml::from_str(text).map_err(|e| syntax_error(text, origin, &e))?;
        let mut errs = Vec::new();
        let allowed: Vec<&str> = PLAN_KEYS
            .iter()
            .copied()
            .filter(|k| match command {
                Command::Calibrate => !matches!(*k, "objective" | "constraint"),
                Command::Optimize => *k != "target",
            })
            .collect();
        check_keys(&root, "", &allowed, &mut errs);
        let base = string(&root, "", "base", &mut errs).unwrap_or_else(|| {
            if !root.contains_key("base") {
                errs.push(err(
                    "base",
                    "missing; name the base scenario, e.g. base = \"column\"".into(),
                ));
            }
            String::new()
        });
        let seed_key = string(&root, "", "seed_key", &mut errs).unwrap_or("bed.seed".into());
        if let Err(e) = check_key(&seed_key) {
            errs.push(err("seed_key", e.message));
        }
        let seeds = match root.get("seeds") {
            None => vec![1],
            Some(Value::Array(v)) if !v.is_empty() => v
                .iter()
                .filter_map(|x| match x {
                    Value::Integer(i) => Some(*i),
                    other => {
                        errs.push(err("seeds", format!("= {other}: expected whole numbers")));
                        None
                    }
                })
                .collect(),
            Some(v) => {
                errs.push(err(
                    "seeds",
                    format!("= {v}: expected a list of whole numbers"),
                ));
                vec![1]
            }
        };
        let mut sorted = seeds.clone();
        sorted.sort_unstable();
        sorted.dedup();
        if sorted.len() != seeds.len() {
            errs.push(err("seeds", "a seed repeats; give distinct seeds".into()));
        }
        let mut set = Vec::new();
        match root.get("set") {
            None => {}
            Some(Value::Table(t)) => {
                for (k, v) in flatten(t, "") {
                    match check_key(&k) {
                        Ok(()) => set.push((k, v)),
                        Err(e) => errs.push(err(&format!("set.{k}"), e.message)),
                    }
                }
            }
            Some(v) => errs.push(err("set", format!("= {v}: expected a table"))),
        }
        let parameters = parameters(&root, command, &seed_key, &set, &mut errs);
        let goal = match command {
            Command::Calibrate => Goal::Fit(targets(&root, dir, &mut errs)),
            Command::Optimize => design(&root, &mut errs),
        };
        let method = method(&root, parameters.len(), &mut errs);
        let stop = stop(&root, &mut errs);
        let surrogate = surrogate(&root, dir, &mut errs);
        if errs.is_empty() {
            check_generation_runs(&method, &stop, &parameters, seeds.len(), &mut errs);
        }
        if !errs.is_empty() {
            return Err(ScenarioErrors(errs));
        }
        Ok(Plan {
            base,
            seeds,
            seed_key,
            set,
            parameters,
            goal,
            method,
            stop,
            surrogate,
        })
    }
}

/// `model` and `[rft]`: `None` for the DEM, else the `[rft]` table with `maps` resolved
/// against `dir` (the generated sweeps live elsewhere). The table's keys are checked when
/// the generated sweep is read (regolith-io `sweep`).
fn surrogate(root: &Table, dir: &Path, errs: &mut Vec<ScenarioError>) -> Option<Table> {
    let model = match root.get("model") {
        None => "dem",
        Some(Value::String(m)) if m == "dem" || m == "rft" => m.as_str(),
        Some(v) => {
            errs.push(err(
                "model",
                format!("= {v} is not known; valid: \"dem\", \"rft\""),
            ));
            return None;
        }
    };
    let rft = root.get("rft");
    if model == "dem" {
        if rft.is_some() {
            errs.push(err("rft", "is read only with model = \"rft\"".into()));
        }
        return None;
    }
    let Some(Value::Table(t)) = rft else {
        errs.push(err(
            "rft",
            "missing; model = \"rft\" needs the medium's maps: [rft] zeta = N_PER_M3 or \
             [rft] maps = \"rft.toml\""
                .into(),
        ));
        return None;
    };
    let mut t = t.clone();
    if let Some(Value::String(m)) = t.get("maps").cloned() {
        match std::fs::canonicalize(dir.join(&m)) {
            Ok(abs) => {
                t.insert("maps".into(), Value::String(abs.display().to_string()));
            }
            Err(e) => errs.push(err("rft.maps", format!("= {m:?}: cannot read it: {e}"))),
        }
    }
    Some(t)
}

impl Plan {
    /// Checks every summary figure the plan names (targets, objective, constraints) against
    /// `figures`, the figures the base's runs write; `observers` are the observers a run
    /// adds, whose figures (`NAME.KEY`, `NAME_KEY`) are known only once it runs and are let
    /// through. Called before any run, so a typo fails with the closest name.
    pub fn check_figures(
        &self,
        figures: &[String],
        observers: &[String],
    ) -> Result<(), ScenarioErrors> {
        let mut valid: Vec<&str> = Vec::new();
        for f in figures {
            if !valid.contains(&f.as_str()) {
                valid.push(f);
            }
        }
        let known = |key: &str| {
            valid.contains(&key)
                || observers.iter().any(|o| {
                    key.strip_prefix(o.as_str())
                        .is_some_and(|rest| rest.starts_with('.') || rest.starts_with('_'))
                })
        };
        let mut named: Vec<(String, &str)> = Vec::new();
        match &self.goal {
            Goal::Fit(targets) => {
                for (k, t) in targets.iter().enumerate() {
                    if let Measure::Summary { key, .. } = &t.measure {
                        named.push((format!("target[{}].summary", k + 1), key));
                    }
                }
            }
            Goal::Design(o, constraints) => {
                named.push(("objective.summary".into(), &o.key));
                for (k, c) in constraints.iter().enumerate() {
                    named.push((format!("constraint[{}].summary", k + 1), &c.key));
                }
            }
        }
        let errs: Vec<ScenarioError> = named
            .into_iter()
            .filter(|(_, key)| !known(key))
            .map(|(path, key)| {
                err(
                    &path,
                    format!(
                        "= \"{key}\" is not a figure of the base's summary.json; {}",
                        closest_of(key, &valid)
                    ),
                )
            })
            .collect();
        if errs.is_empty() {
            Ok(())
        } else {
            Err(ScenarioErrors(errs))
        }
    }
}

/// Dotted keys of a nested table, in the table's (sorted) order.
fn flatten(t: &Table, prefix: &str) -> Vec<(String, Value)> {
    let mut out = Vec::new();
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(sub) if !sub.is_empty() && check_key(&path).is_err() => {
                out.extend(flatten(sub, &path))
            }
            _ => out.push((path, v.clone())),
        }
    }
    out
}

fn parameters(
    root: &Table,
    command: Command,
    seed_key: &str,
    set: &[(String, Value)],
    errs: &mut Vec<ScenarioError>,
) -> Vec<Parameter> {
    let list = tables(root, "parameter", errs);
    if list.is_empty() && !root.contains_key("parameter") {
        errs.push(err(
            "parameter",
            "missing; give at least one [[parameter]] with key, min and max".into(),
        ));
    }
    let valid: &[&str] = match command {
        Command::Calibrate => &["key", "min", "max", "scale"],
        Command::Optimize => &["key", "min", "max", "scale", "integer"],
    };
    let mut out: Vec<Parameter> = Vec::new();
    for (path, t) in list {
        check_keys(t, &path, valid, errs);
        let Some(key) = string(t, &path, "key", errs) else {
            if !t.contains_key("key") {
                errs.push(err(
                    &format!("{path}.key"),
                    "missing: name a scenario key".into(),
                ));
            }
            continue;
        };
        if let Err(e) = check_key(&key) {
            errs.push(e);
            continue;
        }
        if key == seed_key || set.iter().any(|(k, _)| *k == key) {
            errs.push(err(
                &key,
                format!("is also the seed key or in [set]; give `{key}` in one place"),
            ));
            continue;
        }
        if out.iter().any(|p| p.key == key) {
            errs.push(err(&key, "is given as a parameter twice".into()));
            continue;
        }
        let (min, max) = (num(t, &path, "min", errs), num(t, &path, "max", errs));
        let (Some(min), Some(max)) = (min, max) else {
            for k in ["min", "max"] {
                if !t.contains_key(k) {
                    errs.push(err(
                        &key,
                        format!("{k} missing: give the bounds min and max"),
                    ));
                }
            }
            continue;
        };
        if min >= max {
            errs.push(err(
                &key,
                format!("min = {min} >= max = {max}: bounds are inverted or empty; need min < max"),
            ));
            continue;
        }
        let scale = match t.get("scale") {
            None => Scale::Lin,
            Some(Value::String(s)) if s == "lin" => Scale::Lin,
            Some(Value::String(s)) if s == "log" => Scale::Log,
            Some(v) => {
                errs.push(err(
                    &key,
                    format!("scale = {v} is not known; valid: lin, log"),
                ));
                continue;
            }
        };
        if scale == Scale::Log && min <= 0.0 {
            errs.push(err(
                &key,
                format!(
                    "scale = \"log\" on the range [{min}, {max}]: a log scale needs min > 0; \
                     use scale = \"lin\" or a positive min"
                ),
            ));
            continue;
        }
        let integer = match t.get("integer") {
            None => false,
            Some(Value::Boolean(b)) => *b,
            Some(v) => {
                errs.push(err(&key, format!("integer = {v}: expected true or false")));
                continue;
            }
        };
        if integer && max.floor() < min.ceil() {
            errs.push(err(
                &key,
                format!("integer in [{min}, {max}]: no whole number there"),
            ));
            continue;
        }
        out.push(Parameter {
            key,
            min,
            max,
            scale,
            integer,
        });
    }
    out
}

fn targets(root: &Table, dir: &Path, errs: &mut Vec<ScenarioError>) -> Vec<Target> {
    let list = tables(root, "target", errs);
    if list.is_empty() {
        errs.push(err(
            "target",
            "empty target list; give at least one [[target]] (summary = KEY, value = X; or \
             experiment = DIR, column = NAME)"
                .into(),
        ));
    }
    let mut out = Vec::new();
    for (path, t) in list {
        check_keys(
            t,
            &path,
            &[
                "summary",
                "value",
                "scale",
                "experiment",
                "column",
                "dem_column",
                "distance",
                "window",
                "weight",
            ],
            errs,
        );
        let weight = num(t, &path, "weight", errs).unwrap_or(1.0);
        if weight <= 0.0 {
            errs.push(err(
                &format!("{path}.weight"),
                format!("= {weight}: must be > 0"),
            ));
        }
        let measure = if let Some(key) = string(t, &path, "summary", errs) {
            let Some(value) = num(t, &path, "value", errs) else {
                if !t.contains_key("value") {
                    errs.push(err(
                        &format!("{path}.value"),
                        format!("missing: the measured value of `{key}`"),
                    ));
                }
                continue;
            };
            let scale = num(t, &path, "scale", errs).unwrap_or(value.abs());
            if scale <= 0.0 {
                errs.push(err(
                    &format!("{path}.scale"),
                    format!(
                        "= {scale}: the scale of `{key}` must be > 0 (set scale where value is 0)"
                    ),
                ));
                continue;
            }
            Measure::Summary { key, value, scale }
        } else if let Some(exp) = string(t, &path, "experiment", errs) {
            let Some(column) = string(t, &path, "column", errs) else {
                errs.push(err(
                    &format!("{path}.column"),
                    "missing: name the experiment's column".into(),
                ));
                continue;
            };
            let mut file = dir.join(&exp);
            if file.is_dir() {
                file = file.join("timeseries.csv");
            }
            let text = match std::fs::read_to_string(&file) {
                Ok(t) => t,
                Err(e) => {
                    errs.push(err(
                        &format!("{path}.experiment"),
                        format!("= \"{exp}\": cannot read {}: {e}", file.display()),
                    ));
                    continue;
                }
            };
            let series = match Series::parse(&file.display().to_string(), &text) {
                Ok(s) => s,
                Err(e) => {
                    errs.push(err(&format!("{path}.experiment"), e));
                    continue;
                }
            };
            let Some(y) = series.get(&column) else {
                errs.push(err(
                    &format!("{path}.column"),
                    format!(
                        "= \"{column}\" is not a column of {} ({}); {}",
                        file.display(),
                        series.columns.join(", "),
                        closest_of(
                            &column,
                            &series
                                .columns
                                .iter()
                                .map(String::as_str)
                                .collect::<Vec<_>>()
                        )
                    ),
                ));
                continue;
            };
            let distance = match t.get("distance") {
                None => Distance::Rms,
                Some(Value::String(s)) if s == "rms" => Distance::Rms,
                Some(Value::String(s)) if s == "peak_ratio" => Distance::PeakRatio,
                Some(Value::String(s)) if s == "peak_time" => Distance::PeakTime,
                Some(v) => {
                    errs.push(err(
                        &format!("{path}.distance"),
                        format!("= {v} is not known; valid: {}", DISTANCE_NAMES.join(", ")),
                    ));
                    continue;
                }
            };
            let window = match t.get("window") {
                None => None,
                Some(Value::Array(w)) if w.len() == 2 => match (number(&w[0]), number(&w[1])) {
                    (Some(a), Some(b)) if a < b => Some((a, b)),
                    _ => {
                        errs.push(err(
                            &format!("{path}.window"),
                            format!("= {}: expected [t0, t1] with t0 < t1", t["window"]),
                        ));
                        continue;
                    }
                },
                Some(v) => {
                    errs.push(err(
                        &format!("{path}.window"),
                        format!("= {v}: expected [t0, t1]"),
                    ));
                    continue;
                }
            };
            let dem_column = string(t, &path, "dem_column", errs).unwrap_or(column.clone());
            Measure::Series {
                t: series.get("t").unwrap_or(&[]).to_vec(),
                y: y.to_vec(),
                file,
                column,
                dem_column,
                distance,
                window,
            }
        } else {
            errs.push(err(
                &path,
                "give `summary = KEY` with `value`, or `experiment = DIR` with `column`".into(),
            ));
            continue;
        };
        out.push(Target { measure, weight });
    }
    out
}

fn design(root: &Table, errs: &mut Vec<ScenarioError>) -> Goal {
    let objective = match root.get("objective") {
        Some(Value::Table(t)) => {
            check_keys(t, "objective", &["summary", "sense"], errs);
            let key = string(t, "objective", "summary", errs).unwrap_or_else(|| {
                errs.push(err(
                    "objective.summary",
                    "missing: name a summary key".into(),
                ));
                String::new()
            });
            let maximise = match t.get("sense") {
                None => true,
                Some(Value::String(s)) if s == "max" => true,
                Some(Value::String(s)) if s == "min" => false,
                Some(v) => {
                    errs.push(err("objective.sense", format!("= {v}: valid: max, min")));
                    true
                }
            };
            Objective { key, maximise }
        }
        other => {
            errs.push(err(
                "objective",
                match other {
                    None => "missing; e.g. [objective] summary = \"tractive_efficiency\", \
                             sense = \"max\""
                        .into(),
                    Some(v) => format!("= {v}: expected a table"),
                },
            ));
            Objective {
                key: String::new(),
                maximise: true,
            }
        }
    };
    let mut constraints = Vec::new();
    for (path, t) in tables(root, "constraint", errs) {
        check_keys(t, &path, &["summary", "min", "max"], errs);
        let Some(key) = string(t, &path, "summary", errs) else {
            errs.push(err(
                &format!("{path}.summary"),
                "missing: name a summary key".into(),
            ));
            continue;
        };
        let (min, max) = (num(t, &path, "min", errs), num(t, &path, "max", errs));
        if min.is_none() && max.is_none() {
            errs.push(err(&path, format!("`{key}`: give min, max or both")));
            continue;
        }
        if let (Some(a), Some(b)) = (min, max) {
            if a > b {
                errs.push(err(&path, format!("`{key}`: min = {a} > max = {b}")));
                continue;
            }
        }
        constraints.push(Constraint { key, min, max });
    }
    Goal::Design(objective, constraints)
}

fn method(root: &Table, n: usize, errs: &mut Vec<ScenarioError>) -> Method {
    let mut m = Method {
        screening: 0,
        sigma0: 0.3,
        population: 0,
        seed: 1,
    };
    let Some(v) = root.get("method") else {
        return m;
    };
    let Value::Table(t) = v else {
        errs.push(err("method", format!("= {v}: expected a table")));
        return m;
    };
    check_keys(
        t,
        "method",
        &["screening", "sigma0", "population", "seed"],
        errs,
    );
    let whole = |k: &str, errs: &mut Vec<ScenarioError>| match t.get(k) {
        None => None,
        Some(Value::Integer(i)) if *i >= 0 => Some(*i as u64),
        Some(v) => {
            errs.push(err(
                &format!("method.{k}"),
                format!("= {v}: expected a whole number >= 0"),
            ));
            None
        }
    };
    if let Some(s) = whole("screening", errs) {
        m.screening = s as usize;
    }
    if m.screening > 0 && n > super::sobol::MAX_PARAMETERS {
        errs.push(err(
            "method.screening",
            format!(
                "Sobol screening takes at most {} parameters; {n} given (set screening = 0)",
                super::sobol::MAX_PARAMETERS
            ),
        ));
    }
    if let Some(p) = whole("population", errs) {
        if p == 1 {
            errs.push(err(
                "method.population",
                "= 1: at least 2 (0: default)".into(),
            ));
        }
        m.population = p as usize;
    }
    if let Some(s) = whole("seed", errs) {
        m.seed = s;
    }
    if let Some(s) = num(t, "method", "sigma0", errs) {
        if s <= 0.0 || s > 1.0 {
            errs.push(err(
                "method.sigma0",
                format!("= {s}: the initial step in the unit cube must be in (0, 1]"),
            ));
        }
        m.sigma0 = s;
    }
    m
}

/// A generation's runs must fit the budget and the sweep's case limit, so that a plan that
/// could never finish its first generation (or would plan millions of runs) fails before any
/// run: the screening takes the distinct points of N (d + 2) candidates, a CMA-ES generation
/// its population, each on every seed.
fn check_generation_runs(
    method: &Method,
    stop: &Stop,
    parameters: &[Parameter],
    seeds: usize,
    errs: &mut Vec<ScenarioError>,
) {
    let limit = crate::sweep::MAX_CASES;
    let d = parameters.len();
    if method.screening > 0 {
        let nominal = (method.screening as f64) * (d as f64 + 2.0) * seeds as f64;
        // The design is built only when it is small enough to plan at all.
        let need = if nominal <= limit as f64 {
            distinct_screening_points(method.screening, parameters) * seeds
        } else {
            usize::MAX
        };
        if need > stop.budget.min(limit) {
            let (what, cap) = if stop.budget < limit {
                ("stop.budget", stop.budget)
            } else {
                ("the most runs of a generation", limit)
            };
            let shown = if need == usize::MAX {
                format!("{nominal:e}")
            } else {
                need.to_string()
            };
            errs.push(err(
                "method.screening",
                format!(
                    "= {}: the screening needs N (d + 2) candidates on {seeds} seed(s) = {shown} \
                     runs (d = {d} parameters), more than {what} = {cap}",
                    method.screening
                ),
            ));
        }
    }
    let population = (method.population as f64) * seeds as f64;
    // CMA-ES's default population (cmaes.rs) where none is given.
    let lambda = match method.population {
        0 => 4 + (3.0 * (d.max(1) as f64).ln()).floor() as usize,
        p => p,
    };
    if method.screening == 0 && population <= limit as f64 && lambda * seeds > stop.budget {
        errs.push(err(
            "stop.budget",
            format!(
                "= {}: the first generation needs population x seeds = {lambda} x {seeds} = {} \
                 runs, so nothing would run; give budget >= {}",
                stop.budget,
                lambda * seeds,
                lambda * seeds
            ),
        ));
    }
    if population > limit as f64 {
        errs.push(err(
            "method.population",
            format!(
                "= {}: a generation of {population} runs (population x seeds); at most {limit}",
                method.population
            ),
        ));
    }
}

/// Distinct parameter points of the Saltelli design of `n` base samples (integer parameters
/// make some candidates the same point, which is run once).
fn distinct_screening_points(n: usize, parameters: &[Parameter]) -> usize {
    let mut points: Vec<Vec<u64>> = super::sobol::saltelli(n, parameters.len())
        .iter()
        .map(|u| {
            parameters
                .iter()
                .zip(u)
                .map(|(p, &x)| p.value(x).to_bits())
                .collect()
        })
        .collect();
    points.sort_unstable();
    points.dedup();
    points.len()
}

fn stop(root: &Table, errs: &mut Vec<ScenarioError>) -> Stop {
    let mut s = Stop {
        budget: 0,
        sigma: 1e-3,
        tolerance: 0.0,
    };
    let t = match root.get("stop") {
        Some(Value::Table(t)) => t,
        other => {
            errs.push(err(
                "stop.budget",
                match other {
                    None => "missing; give [stop] budget = RUNS (the most runs)".into(),
                    Some(v) => format!("stop = {v}: expected a table"),
                },
            ));
            return s;
        }
    };
    check_keys(t, "stop", &["budget", "sigma", "tolerance"], errs);
    match t.get("budget") {
        Some(Value::Integer(b)) if *b >= 1 => s.budget = *b as usize,
        Some(v) => errs.push(err(
            "stop.budget",
            format!("= {v}: the budget is a number of runs, at least 1"),
        )),
        None => errs.push(err(
            "stop.budget",
            "missing; give budget = RUNS (the most runs)".into(),
        )),
    }
    if let Some(x) = num(t, "stop", "sigma", errs) {
        if x < 0.0 {
            errs.push(err("stop.sigma", format!("= {x}: must be >= 0")));
        }
        s.sigma = x;
    }
    if let Some(x) = num(t, "stop", "tolerance", errs) {
        if x < 0.0 {
            errs.push(err("stop.tolerance", format!("= {x}: must be >= 0")));
        }
        s.tolerance = x;
    }
    s
}
