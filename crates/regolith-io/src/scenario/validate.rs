//! Range checks and defaults of a scenario file. Every error names the key path, the value and
//! the allowed range; all errors of a file are collected, not only the first.

use super::keyspec::{self, KeySpec};
use super::schema::{BedSection, MaterialSection, ScenarioFile, DEFAULT_RADIUS};
use super::{kinds, Kind, Scenario, ScenarioError, ScenarioErrors, MODEL_NAMES};
use regolith_engine::integrate::INTEGRATOR_NAMES;
use regolith_formats::layout::FRAME_FORMAT_NAMES;
use regolith_testbeds::shapes::PACKING_NAMES;

/// Grains may overlap each other or a wall by this fraction of the smaller radius at t = 0.
pub const OVERLAP_TOLERANCE: f64 = 0.01;

/// The errors found so far, and the checks that find them.
pub struct Checker {
    pub(crate) errs: Vec<ScenarioError>,
    /// The kind's key descriptions, whose ranges [`Checker::in_range`] checks.
    specs: Vec<KeySpec>,
}

/// ` unit` for a message, nothing for a unitless value (no double space).
fn with_unit(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

impl Checker {
    /// Records an error once: two checks that reach the same fault give one line.
    pub(crate) fn err(&mut self, key: &str, msg: String) {
        let e = ScenarioError::new(key, msg);
        if !self.errs.contains(&e) {
            self.errs.push(e);
        }
    }
    /// Whether no error names `key`: checks derived from a key are skipped once the key itself
    /// is refused, so that one bad value gives one message.
    pub(crate) fn ok(&self, key: &str) -> bool {
        !self.errs.iter().any(|e| e.key == key)
    }
    pub(crate) fn finite(&mut self, key: &str, v: f64) -> bool {
        if !v.is_finite() {
            self.err(key, format!("= {v}: must be a finite number"));
            return false;
        }
        true
    }
    /// Checks `v` against the range of `key` in the kind's key table (`grains[3].x` reads
    /// `grains[].x`); a key the table does not describe must be finite.
    pub(crate) fn in_range(&mut self, key: &str, v: f64) -> bool {
        let generic = keyspec::generic_path(key);
        let message = match self.specs.iter().find(|s| s.key == generic) {
            Some(spec) => spec.out_of_range(v),
            None => return self.finite(key, v),
        };
        match message {
            Some(m) => {
                self.err(key, m);
                false
            }
            None => true,
        }
    }
    pub(crate) fn positive(&mut self, key: &str, v: f64, unit: &str) {
        if self.finite(key, v) && v <= 0.0 {
            self.err(
                key,
                format!("= {v}: must be > 0{} (allowed: (0, inf))", with_unit(unit)),
            );
        }
    }
    pub(crate) fn one_of(&mut self, key: &str, v: &str, names: &[&str]) -> bool {
        if !names.contains(&v) {
            self.err(
                key,
                format!("= \"{v}\" is not known; valid: {}", names.join(", ")),
            );
            return false;
        }
        true
    }
    pub(crate) fn not_for_kind(&mut self, key: &str, present: bool, kind: Kind, hint: &str) {
        if present {
            self.err(
                key,
                format!("is not used by scenario kind `{}`; {hint}", kind.name()),
            );
        }
    }
}

/// Validates `f` and fills every default (see [`Scenario::resolve`]).
pub fn resolve(mut f: ScenarioFile) -> Result<Scenario, ScenarioErrors> {
    let mut c = Checker {
        errs: Vec::new(),
        specs: Vec::new(),
    };
    let Some(kind) = Kind::from_name(&f.scenario) else {
        c.one_of("scenario", &f.scenario.clone(), &kinds::names());
        return Err(ScenarioErrors(c.errs));
    };
    let Some(schema) = kind.schema_keys() else {
        c.err(
            "scenario",
            format!(
                "= \"{}\": this kind is read from its TOML text (Scenario::from_toml)",
                kind.name()
            ),
        );
        return Err(ScenarioErrors(c.errs));
    };
    c.specs = kind.declared_key_specs();
    c.in_range("dt", f.dt);
    c.in_range("thickness", f.thickness);
    c.finite("gravity[0]", f.gravity[0]);
    c.finite("gravity[1]", f.gravity[1]);
    c.one_of("integrator", &f.integrator, INTEGRATOR_NAMES);
    if let Some(s) = f.skin {
        c.in_range("skin", s);
    }
    c.in_range("output.interval", f.output.interval);
    c.in_range("output.frames", f.output.frames);
    if let Some(v) = f.output.checkpoint {
        c.in_range("output.checkpoint", v);
    }
    for (k, label) in f.output.save_state.iter().enumerate() {
        if super::saved::SavePoint::parse(label).is_none() {
            c.err(
                &format!("output.save_state[{k}]"),
                format!(
                    "= \"{label}\": allowed \"settled\", \"end\" or a simulated time [s] \
                     as text (\"0.5\")"
                ),
            );
        }
    }
    if f.start_from_bodies.is_some() && f.start_from.is_none() {
        c.err(
            "start_from_bodies",
            "needs start_from (the state to take them from)".into(),
        );
    }
    for (k, fmt) in f.output.frame_formats.iter().enumerate() {
        c.one_of(
            &format!("output.frame_formats[{k}]"),
            fmt,
            &FRAME_FORMAT_NAMES,
        );
    }
    observers(&mut c, &f.output.observers);
    material(&mut c, &mut f.material);
    let photo = f.photoelastic.take().unwrap_or_default();
    c.errs.extend(super::photoelastic::errors(&photo));
    f.photoelastic = Some(photo.resolved());
    c.errs.extend(super::photoelastic::check_output(
        f.output.photoelastic,
        f.output.frames,
        &f.output.frame_formats,
    ));

    let (settle, duration) = (schema.timing)();
    let settle = *f.settle_time.get_or_insert(settle);
    let duration = *f.duration.get_or_insert(duration);
    c.in_range("settle_time", settle);
    c.in_range("duration", duration);
    if f.dt > 0.0 && (settle + duration) / f.dt > 1e13 {
        c.err(
            "duration",
            format!(
                "= {duration}: settle_time + duration needs more than 1e13 steps of dt = {}",
                f.dt
            ),
        );
    }

    // The tables only another kind reads (the kind registry's `own_tables`), by the names
    // the file gives them (an absent optional table is not written).
    let written = toml::Value::try_from(&f).ok();
    for owner in Kind::all().filter(|o| *o != kind) {
        for table in owner.schema_keys().map_or(&[][..], |s| s.own_tables) {
            let present = written.as_ref().and_then(|v| v.get(table)).is_some();
            let hint = format!("it belongs to scenario = \"{}\"", owner.name());
            c.not_for_kind(table, present, kind, &hint);
        }
    }
    check_ranges(&mut c, &f);
    let min_radius = (schema.resolve)(&mut c, &mut f);
    if f.skin.is_none() {
        f.skin = Some(if min_radius.is_finite() && min_radius > 0.0 {
            0.5 * min_radius
        } else {
            1e-3
        });
    }
    if !c.errs.is_empty() {
        return Err(ScenarioErrors(c.errs));
    }
    let s = Scenario {
        kind,
        spec: f,
        appendage: None,
    };
    (schema.check_resolved)(&mut c, &s);
    if c.errs.is_empty() {
        Ok(s)
    } else {
        Err(ScenarioErrors(c.errs))
    }
}

/// Every number of the file against its key's range in the kind's key table: the keys the
/// checks above and the kind's own do not name one by one (an identical message is kept once).
fn check_ranges(c: &mut Checker, f: &ScenarioFile) {
    let Ok(toml::Value::Table(mut t)) = toml::Value::try_from(f) else {
        return;
    };
    if let Some(w) = t.remove("wall_segments") {
        t.insert("walls".into(), w);
    }
    t.remove("photoelastic");
    numbers(c, &t, "");
}

fn numbers(c: &mut Checker, t: &toml::Table, prefix: &str) {
    for (k, v) in t {
        let key = super::keys::join(prefix, k);
        match v {
            toml::Value::Float(x) => {
                c.in_range(&key, *x);
            }
            toml::Value::Integer(i) => {
                c.in_range(&key, *i as f64);
            }
            toml::Value::Table(inner) => numbers(c, inner, &key),
            toml::Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    if let toml::Value::Table(inner) = item {
                        numbers(c, inner, &format!("{key}[{i}]"));
                    }
                }
            }
            _ => {}
        }
    }
}

fn material(c: &mut Checker, m: &mut MaterialSection) {
    c.in_range("material.density", m.density);
    c.one_of("material.model", &m.model, MODEL_NAMES);
    super::law_keys::check(c, &m.law);
    m.law = super::law_keys::with_defaults(&m.law);
    c.in_range("material.friction", m.friction);
    c.in_range("material.rolling_friction", m.rolling_friction);
    match m.restitution {
        Some(e) => {
            c.in_range("material.restitution", e);
            for (key, v) in [("material.cn", m.cn), ("material.ct", m.ct)] {
                if v.is_some() {
                    c.err(
                        key,
                        "cannot be given together with material.restitution, which sets the \
                         damping; give one or the other"
                            .into(),
                    );
                }
            }
        }
        None => {
            let cn = *m.cn.get_or_insert(MaterialSection::DEFAULT_CN);
            let ct = *m.ct.get_or_insert(MaterialSection::DEFAULT_CT);
            c.in_range("material.cn", cn);
            c.in_range("material.ct", ct);
        }
    }
}

/// The `[bed]` table of a generated bed: fills the defaults and checks the ranges; returns the
/// smallest radius and the depth. `fixed_gap`: the kind's lattice gap is fixed (`bed.gap` is
/// refused).
pub(crate) fn bed_box(
    c: &mut Checker,
    f: &mut ScenarioFile,
    kind: Kind,
    fixed_gap: bool,
    default_length: f64,
    default_depth: f64,
) -> (f64, f64) {
    let b = f.bed.get_or_insert_with(BedSection::default);
    let length = *b.length.get_or_insert(default_length);
    let depth = *b.depth.get_or_insert(default_depth);
    c.in_range("bed.length", length);
    c.in_range("bed.depth", depth);
    let gap = if fixed_gap {
        c.not_for_kind(
            "bed.gap",
            b.gap.is_some(),
            kind,
            "the wheel bed's lattice gap is fixed at 0.001",
        );
        BedSection::DEFAULT_GAP
    } else {
        *b.gap.get_or_insert(BedSection::DEFAULT_GAP)
    };
    c.in_range("bed.gap", gap);
    c.one_of("bed.packing", &b.packing, &PACKING_NAMES);
    // A monodisperse radius sets radius_min and radius_max: its own check covers them.
    let from_radius = b.radius.is_some() && b.radius_min.is_none() && b.radius_max.is_none();
    if let Some(r) = b.radius {
        c.in_range("bed.radius", r);
        for (key, v) in [
            ("bed.radius_min", b.radius_min),
            ("bed.radius_max", b.radius_max),
        ] {
            if v.is_some() {
                c.err(
                    key,
                    "cannot be given together with bed.radius (a monodisperse bed); give \
                     radius alone or radius_min and radius_max"
                        .into(),
                );
            }
        }
        if b.radius_min.is_none() && b.radius_max.is_none() {
            b.radius = None;
            b.radius_min = Some(r);
            b.radius_max = Some(r);
        }
    }
    let rmin = *b
        .radius_min
        .get_or_insert(b.radius_max.unwrap_or(DEFAULT_RADIUS));
    let rmax = *b.radius_max.get_or_insert(rmin);
    if !from_radius {
        c.in_range("bed.radius_min", rmin);
        c.in_range("bed.radius_max", rmax);
    }
    if rmin > rmax {
        c.err(
            "bed.radius_min",
            format!("= {rmin}: must be <= bed.radius_max = {rmax}"),
        );
    }
    let d = 2.0 * rmax * (1.0 + gap.max(0.0));
    let inputs_ok = [
        "bed.length",
        "bed.depth",
        "bed.radius",
        "bed.radius_max",
        "bed.gap",
    ]
    .iter()
    .all(|k| c.ok(k));
    if inputs_ok && (length < d || depth < d) {
        c.err(
            if length < d {
                "bed.length"
            } else {
                "bed.depth"
            },
            format!(
                "the box {} m x {} m holds no grain of radius {rmax} m: bed.length and \
                 bed.depth must be at least {d} m",
                length, depth
            ),
        );
    }
    // Infinite counts (beds of about 1e305 m) are refused too: they would eat all memory.
    let cells = (length / rmax) * (depth / rmax);
    if inputs_ok && cells > 4.0 * regolith_testbeds::params::MAX_GRAINS {
        c.err(
            if depth > length {
                "bed.depth"
            } else {
                "bed.length"
            },
            format!(
                "a {} m x {} m bed of radius {rmax} m has {}; at most 1e7 are allowed",
                regolith_testbeds::params::number_text(length),
                regolith_testbeds::params::number_text(depth),
                regolith_testbeds::params::grains_text(cells / 4.0)
            ),
        );
    }
    (rmin, depth)
}

/// `output.observers`: known names, each once.
fn observers(c: &mut Checker, names: &[String]) {
    let known = regolith_testbeds::observe::addable_names();
    for (k, name) in names.iter().enumerate() {
        let key = format!("output.observers[{k}]");
        if c.one_of(&key, name, &known) && names[..k].contains(name) {
            c.err(&key, format!("= \"{name}\" is listed twice"));
        }
    }
}
