//! Parametric studies (README.md "Parametric studies"): parsing a sweep file,
//! checking its keys against the scenario schema, and planning its cases (grid or zip), their
//! names and the shard each belongs to. Running the cases is the caller's business; this
//! module serves the set-up before any case is built.
//!
//! A sweep file:
//! ```toml
//! base = "wheel"                 # built-in name or path (relative to the sweep file)
//! mode = "grid"                  # grid (cartesian product) or zip
//! [vary]
//! "wheel.lug_length" = [0.005, 0.010, 0.015]
//! [set]
//! duration = 3.0
//! ```
//!
//! ```
//! use regolith_io::sweep::SweepSpec;
//! let spec = SweepSpec::from_toml(
//!     "base = 'bed'\n[vary]\n\"bed.length\" = [0.1, 0.2]\nmaterial.friction = [0.3, 0.6]\n",
//!     "study.toml",
//! )
//! .unwrap();
//! let cases = spec.cases().unwrap();
//! assert_eq!(cases.len(), 4);
//! assert_eq!(cases[1].name, "length=0.1_friction=0.6");
//! ```

mod ordered;

use crate::scenario::keys::{closest, tables};
use crate::scenario::{syntax_error, ScenarioError, ScenarioErrors};
use ordered::Node;
use toml::Value;

/// Keys of a sweep file.
pub const SWEEP_KEYS: [&str; 6] = ["base", "mode", "vary", "set", "model", "rft"];

/// `mode` keywords.
pub const MODE_NAMES: [&str; 2] = ["grid", "zip"];

/// Most cases of one sweep file: every case is planned (and its scenario resolved) before the
/// first runs, so a bigger plan would only exhaust memory and time.
pub const MAX_CASES: usize = 100_000;

/// How the value lists of `[vary]` combine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Every combination (cartesian product); the first key varies slowest.
    Grid,
    /// The k-th case takes the k-th value of every list (lists of equal length).
    Zip,
}

/// A parsed sweep file.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// Base scenario: a built-in name or a path (relative to the sweep file).
    pub base: String,
    /// How the lists combine.
    pub mode: Mode,
    /// Varied keys (dotted paths) with their values, in file order.
    pub vary: Vec<(String, Vec<Value>)>,
    /// Fixed overrides of every case (dotted paths), in file order.
    pub set: Vec<(String, Value)>,
    /// What runs the cases (`model`, with `[rft]`).
    pub model: SweepModel,
}

/// What runs a sweep's cases: `model = "dem"` (the default) or `model = "rft"`, the
/// resistive-force surrogate (regolith-rft) with its maps from `[rft]`: `zeta` (the generic
/// form's scale factor [N/m^3]) or `maps` (an `rft.toml` of `regolith rft calibrate`, relative
/// to the sweep file; `all = true` takes its all-coefficient fit).
#[derive(Clone, Debug, PartialEq)]
pub enum SweepModel {
    /// The DEM.
    Dem,
    /// RFT.
    Rft {
        /// `rft.zeta` [N/m^3].
        zeta: Option<f64>,
        /// `rft.maps`: path of an `rft.toml`.
        maps: Option<String>,
        /// `rft.all`.
        all: bool,
    },
}

/// `model` and `[rft]` of a sweep file; problems go to `errs`.
fn parse_model(table: &toml::Table, errs: &mut Vec<ScenarioError>) -> SweepModel {
    let rft = table.get("rft");
    let model = match table.get("model") {
        None => "dem",
        Some(Value::String(s)) if s == "dem" || s == "rft" => s.as_str(),
        Some(v) => {
            errs.push(ScenarioError::new(
                "model",
                format!("= {v} is not known; valid: \"dem\", \"rft\""),
            ));
            "dem"
        }
    };
    if model == "dem" {
        if rft.is_some() {
            errs.push(ScenarioError::new(
                "rft",
                "is read only with model = \"rft\"".into(),
            ));
        }
        return SweepModel::Dem;
    }
    let Some(Value::Table(t)) = rft else {
        errs.push(ScenarioError::new(
            "rft",
            "missing; model = \"rft\" needs the medium's maps: [rft] zeta = N_PER_M3 or \
             [rft] maps = \"rft.toml\""
                .into(),
        ));
        return SweepModel::Dem;
    };
    let (mut zeta, mut maps, mut all) = (None, None, false);
    for (k, v) in t {
        match (k.as_str(), v) {
            ("zeta", Value::Float(_) | Value::Integer(_)) => {
                let z = v
                    .as_float()
                    .unwrap_or_else(|| v.as_integer().unwrap_or(0) as f64);
                if z.is_finite() && z > 0.0 {
                    zeta = Some(z);
                } else {
                    errs.push(ScenarioError::new(
                        "rft.zeta",
                        format!("= {z}: allowed a finite scale factor > 0 [N/m^3]"),
                    ));
                }
            }
            ("maps", Value::String(p)) => maps = Some(p.clone()),
            ("all", Value::Boolean(b)) => all = *b,
            _ => errs.push(ScenarioError::new(
                &format!("rft.{k}"),
                format!(
                    "= {v}: valid keys of [rft]: zeta (a number), maps (a path), all (true or \
                     false)"
                ),
            )),
        }
    }
    if zeta.is_some() == maps.is_some() {
        errs.push(ScenarioError::new(
            "rft",
            "give one of rft.zeta and rft.maps".into(),
        ));
    }
    SweepModel::Rft { zeta, maps, all }
}

/// The `[vary]` keys with their value lists, in document order.
type Vary = Vec<(String, Vec<Value>)>;

/// Top-level keys that a sweep file does not know.
fn unknown_sweep_keys(table: &toml::Table, errs: &mut Vec<ScenarioError>) {
    for k in table.keys() {
        if !SWEEP_KEYS.contains(&k.as_str()) {
            errs.push(ScenarioError::new(
                k,
                format!(
                    "unknown sweep key; {}",
                    closest(k, SWEEP_KEYS.iter().copied())
                        .map(|c| format!("did you mean `{c}`?"))
                        .unwrap_or_else(|| format!(
                            "valid keys of a sweep file: {}",
                            SWEEP_KEYS.join(", ")
                        ))
                ),
            ));
        }
    }
}

/// `base`: a built-in name or a scenario file path.
fn parse_base(table: &toml::Table, errs: &mut Vec<ScenarioError>) -> String {
    match table.get("base") {
        Some(Value::String(s)) if !s.trim().is_empty() => s.clone(),
        Some(v) => {
            errs.push(ScenarioError::new(
                "base",
                format!("= {v}: expected a built-in scenario name or a scenario file path"),
            ));
            String::new()
        }
        None => {
            errs.push(ScenarioError::new(
                "base",
                "missing; name the base scenario, e.g. base = \"wheel\" (a built-in name \
                 or a scenario file path)"
                    .into(),
            ));
            String::new()
        }
    }
}

/// `mode`: grid (every combination) or zip (the lists side by side).
fn parse_mode(table: &toml::Table, errs: &mut Vec<ScenarioError>) -> Mode {
    match table.get("mode") {
        None => Mode::Grid,
        Some(Value::String(s)) if s == "grid" => Mode::Grid,
        Some(Value::String(s)) if s == "zip" => Mode::Zip,
        Some(v) => {
            errs.push(ScenarioError::new(
                "mode",
                format!("= {v} is not known; valid: {}", MODE_NAMES.join(", ")),
            ));
            Mode::Grid
        }
    }
}

/// `[vary]`: each key checked against the scenario schema, each value a non-empty list.
fn parse_vary(doc: &ordered::Document, errs: &mut Vec<ScenarioError>) -> Vary {
    let mut vary = Vec::new();
    match doc.get("vary") {
        None => errs.push(ScenarioError::new(
            "vary",
            "missing; a sweep varies at least one key, e.g. [vary] \
             \"wheel.lug_length\" = [0.005, 0.01]"
                .into(),
        )),
        Some(Node::Table(t)) => {
            for (key, value) in ordered::flatten(t) {
                let path = format!("vary.{key}");
                if SWEEP_KEYS.contains(&key.as_str()) {
                    errs.push(misplaced(&path, &key));
                    continue;
                }
                if let Err(e) = check_key(&key) {
                    errs.push(ScenarioError::new(&path, e.message));
                    continue;
                }
                match value {
                    Value::Array(items) if items.is_empty() => errs.push(ScenarioError::new(
                        &path,
                        "= []: empty value list; give at least one value".into(),
                    )),
                    Value::Array(items) => vary.push((key, items)),
                    v => errs.push(ScenarioError::new(
                        &path,
                        format!("= {v}: expected a list of values, e.g. [{v}]"),
                    )),
                }
            }
            if t.is_empty() {
                errs.push(ScenarioError::new(
                    "vary",
                    "is empty; a sweep varies at least one key".into(),
                ));
            }
        }
        Some(Node::Leaf(v)) => errs.push(ScenarioError::new(
            "vary",
            format!("= {v}: expected a table of key = [values]"),
        )),
    }
    vary
}

/// `[set]`: keys checked as in `[vary]`, none of them varied too.
fn parse_set(
    doc: &ordered::Document,
    vary: &Vary,
    errs: &mut Vec<ScenarioError>,
) -> Vec<(String, Value)> {
    let mut set = Vec::new();
    match doc.get("set") {
        None => {}
        Some(Node::Table(t)) => {
            for (key, value) in ordered::flatten(t) {
                let path = format!("set.{key}");
                if SWEEP_KEYS.contains(&key.as_str()) {
                    errs.push(misplaced(&path, &key));
                } else if let Err(e) = check_key(&key) {
                    errs.push(ScenarioError::new(&path, e.message));
                } else if vary.iter().any(|(k, _)| *k == key) {
                    errs.push(ScenarioError::new(
                        &path,
                        format!("is also in [vary]; give `{key}` in one of them"),
                    ));
                } else {
                    set.push((key, value));
                }
            }
        }
        Some(Node::Leaf(v)) => errs.push(ScenarioError::new(
            "set",
            format!("= {v}: expected a table of key = value"),
        )),
    }
    set
}

/// Zip lists of one length, and a plan of at most [`MAX_CASES`] cases.
fn check_plan(mode: Mode, vary: &Vary, errs: &mut Vec<ScenarioError>) {
    if mode == Mode::Zip && vary.len() > 1 {
        let n0 = vary[0].1.len();
        if vary.iter().any(|(_, v)| v.len() != n0) {
            let lens: Vec<String> = vary
                .iter()
                .map(|(k, v)| format!("{k}: {}", v.len()))
                .collect();
            errs.push(ScenarioError::new(
                "vary",
                format!(
                    "mode = \"zip\" needs value lists of one length; got {}",
                    lens.join(", ")
                ),
            ));
        }
    }
    // In f64: the product of the list lengths can overflow usize.
    let lens = vary.iter().map(|(_, v)| v.len() as f64);
    let count = match mode {
        Mode::Grid => lens.product::<f64>(),
        Mode::Zip => lens.take(1).sum::<f64>(),
    };
    if count > MAX_CASES as f64 {
        errs.push(ScenarioError::new(
            "vary",
            format!(
                "the plan has {count} cases; at most {MAX_CASES} are allowed: split the \
                 study into smaller sweep files"
            ),
        ));
    }
}

/// One case of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Position in the plan (0-based; the order of `summary.csv`).
    pub index: usize,
    /// Directory name under `cases/`, made of the varied values (`lug_length=0.01_slip=0.2`).
    pub name: String,
    /// The varied keys with this case's values, in `[vary]` order.
    pub values: Vec<(String, Value)>,
}

impl SweepSpec {
    /// Parses a sweep file; `origin` names it in syntax errors. Every key of `[vary]` and
    /// `[set]` is checked against the scenario schema (the closest valid key is named).
    pub fn from_toml(text: &str, origin: &str) -> Result<SweepSpec, ScenarioErrors> {
        let table: toml::Table =
            toml::from_str(text).map_err(|e| syntax_error(text, origin, &e))?;
        let mut errs = Vec::new();
        unknown_sweep_keys(&table, &mut errs);
        let base = parse_base(&table, &mut errs);
        let mode = parse_mode(&table, &mut errs);
        // Second pass in document order (toml::Table sorts its keys).
        let doc: ordered::Document =
            toml::from_str(text).map_err(|e| syntax_error(text, origin, &e))?;
        let vary = parse_vary(&doc, &mut errs);
        let set = parse_set(&doc, &vary, &mut errs);
        check_plan(mode, &vary, &mut errs);
        let model = parse_model(&table, &mut errs);
        if !errs.is_empty() {
            return Err(ScenarioErrors(errs));
        }
        Ok(SweepSpec {
            base,
            mode,
            vary,
            set,
            model,
        })
    }

    /// The cases in plan order. Refuses repeated values (two cases of one name).
    pub fn cases(&self) -> Result<Vec<Case>, ScenarioErrors> {
        let combos: Vec<Vec<usize>> = match self.mode {
            Mode::Zip => {
                let n = self.vary.first().map_or(0, |(_, v)| v.len());
                (0..n).map(|k| vec![k; self.vary.len()]).collect()
            }
            Mode::Grid => {
                let mut combos = vec![Vec::new()];
                for (_, values) in &self.vary {
                    combos = combos
                        .into_iter()
                        .flat_map(|c| {
                            (0..values.len()).map(move |k| {
                                let mut c = c.clone();
                                c.push(k);
                                c
                            })
                        })
                        .collect();
                }
                combos
            }
        };
        let labels = self.short_keys();
        let mut cases: Vec<Case> = Vec::with_capacity(combos.len());
        // Case names seen so far and their positions (a linear search is quadratic).
        let mut seen = std::collections::HashMap::with_capacity(combos.len());
        for (index, combo) in combos.into_iter().enumerate() {
            let values: Vec<(String, Value)> = combo
                .iter()
                .zip(&self.vary)
                .map(|(&k, (key, vals))| (key.clone(), vals[k].clone()))
                .collect();
            let name = values
                .iter()
                .zip(&labels)
                .map(|((_, v), l)| format!("{l}={}", file_label(v)))
                .collect::<Vec<_>>()
                .join("_");
            if let Some(other) = seen.insert(name.clone(), index) {
                return Err(ScenarioError::new(
                    "vary",
                    format!(
                        "cases {} and {} are both `{name}`: a value repeats in a list",
                        other + 1,
                        index + 1
                    ),
                )
                .into());
            }
            cases.push(Case {
                index,
                name,
                values,
            });
        }
        Ok(cases)
    }

    /// Names of the varied keys in case names: the last part of the path, or the whole path
    /// where two keys share their last part.
    fn short_keys(&self) -> Vec<String> {
        let last = |k: &str| k.rsplit('.').next().unwrap_or(k).to_string();
        self.vary
            .iter()
            .map(|(k, _)| {
                let l = last(k);
                let shared = self.vary.iter().filter(|(o, _)| last(o) == l).count() > 1;
                if shared {
                    k.clone()
                } else {
                    l
                }
            })
            .collect()
    }

    /// A description of the plan: `grid of 3 x 2 = 6 cases`.
    pub fn describe(&self) -> String {
        let sizes: Vec<String> = self.vary.iter().map(|(_, v)| v.len().to_string()).collect();
        let n = match self.mode {
            Mode::Grid => self.vary.iter().map(|(_, v)| v.len()).product::<usize>(),
            Mode::Zip => self.vary.first().map_or(0, |(_, v)| v.len()),
        };
        match self.mode {
            Mode::Grid if self.vary.len() == 1 => format!("{n} values of {}", self.vary[0].0),
            Mode::Grid => format!("grid of {} = {n} cases", sizes.join(" x ")),
            Mode::Zip => format!("zip of {} lists = {n} cases", self.vary.len()),
        }
    }
}

impl Case {
    /// `KEY=VALUE` overrides of this case: the sweep's `[set]`, then its varied values (the
    /// form [`crate::scenario::Scenario::from_toml`] takes).
    pub fn overrides(&self, spec: &SweepSpec) -> Vec<String> {
        spec.set
            .iter()
            .chain(self.values.iter())
            .map(|(k, v)| format!("{k}={v}"))
            .collect()
    }
}

/// A value as a table cell: numbers in Rust's shortest round-trip form, strings unquoted.
pub fn value_label(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Float(x) => format!("{x}"),
        Value::Integer(i) => format!("{i}"),
        Value::Boolean(b) => format!("{b}"),
        Value::Array(items) => items.iter().map(value_label).collect::<Vec<_>>().join(" "),
        other => other.to_string(),
    }
}

/// The numeric value of a cell, when it has one.
pub fn value_number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// A value as part of a directory name: [`value_label`] with every character outside
/// `A-Za-z0-9.+-` replaced by `-`.
fn file_label(v: &Value) -> String {
    value_label(v)
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '+' | '-') {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// Keys of the kinds read from one key table each.
fn appendage_keys() -> Vec<&'static str> {
    use crate::scenario::{Appendage, Kind};
    let mut keys: Vec<&'static str> = Kind::all().flat_map(Appendage::keys).collect();
    keys.sort_unstable();
    keys.dedup();
    keys
}

/// Every dotted key path a scenario file can set (tables of arrays left out).
pub fn scenario_key_paths() -> Vec<String> {
    let mut out: Vec<String> = appendage_keys().iter().map(|k| k.to_string()).collect();
    for (table, keys) in tables() {
        if table.contains("[]") {
            continue;
        }
        for k in keys.iter() {
            let path = if table.is_empty() {
                k.to_string()
            } else {
                format!("{table}.{k}")
            };
            // A key that is itself a table is listed through its own keys.
            if !tables().iter().any(|(t, _)| *t == path) {
                out.push(path);
            }
        }
    }
    out
}

/// A sweep key written under `[vary]` or `[set]`: TOML puts every key after a header into
/// that table, so this is a misplaced line rather than a misspelt scenario key.
fn misplaced(path: &str, key: &str) -> ScenarioError {
    ScenarioError::new(
        path,
        format!(
            "`{key}` is a key of the sweep file, not of the scenario: put it above the first \
             [table] header"
        ),
    )
}

/// Checks that `path` (dotted) names a scenario key; the error names the closest valid key.
pub fn check_key(path: &str) -> Result<(), ScenarioError> {
    if appendage_keys().contains(&path) {
        return Ok(());
    }
    let parts: Vec<&str> = path.split('.').collect();
    let mut table = String::new();
    let mut ok = !parts.iter().any(|p| p.is_empty());
    for (n, part) in parts.iter().enumerate() {
        if !ok {
            break;
        }
        let keys = tables()
            .iter()
            .find(|(t, _)| *t == table)
            .map(|(_, k)| *k)
            .unwrap_or(&[]);
        if !keys.contains(part) {
            ok = false;
            break;
        }
        let sub = if table.is_empty() {
            part.to_string()
        } else {
            format!("{table}.{part}")
        };
        let is_table = tables().iter().any(|(t, _)| *t == sub);
        if n + 1 < parts.len() && !is_table {
            ok = false;
        }
        table = sub;
    }
    if ok {
        return Ok(());
    }
    let paths = scenario_key_paths();
    let leaf = parts.last().copied().unwrap_or("");
    let same_leaf = paths
        .iter()
        .find(|p| p.rsplit('.').next() == Some(leaf) && p.as_str() != path);
    let hint = match same_leaf.map(String::as_str).or_else(|| {
        closest(path, paths.iter().map(String::as_str))
            .or_else(|| closest(leaf, paths.iter().map(String::as_str)))
    }) {
        Some(k) => format!("did you mean `{k}`?"),
        None => {
            let prefix = parts[0];
            let near: Vec<&str> = paths
                .iter()
                .map(String::as_str)
                .filter(|p| p.starts_with(&format!("{prefix}.")))
                .collect();
            if near.is_empty() {
                "see `regolith scenario print NAME` for every key".to_string()
            } else {
                format!("valid keys here: {}", near.join(", "))
            }
        }
    };
    Err(ScenarioError::new(
        path,
        format!("`{path}` is not a scenario key; {hint}"),
    ))
}

/// One slice of a sweep's cases for a cluster job array: shard `index` of `count` (1-based)
/// takes the cases whose plan position is `index - 1` modulo `count`, so shards stay balanced
/// along every axis of a grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, 1..=count.
    pub index: usize,
    /// Number of slices.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` with 1 <= I <= N.
    pub fn parse(s: &str) -> Result<Shard, ScenarioError> {
        let bad = |why: &str| {
            ScenarioError::new(
                "--shard",
                format!("= {s}: {why}; expected I/N with 1 <= I <= N, e.g. --shard 1/4"),
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(|| bad("no `/`"))?;
        let i: usize = i
            .trim()
            .parse()
            .map_err(|_| bad("I is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 {
            return Err(bad("N must be at least 1"));
        }
        if i == 0 || i > n {
            return Err(bad(&format!("I must be in 1..={n}")));
        }
        Ok(Shard { index: i, count: n })
    }

    /// Whether the case at plan position `index` belongs to this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.count == self.index - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests;
