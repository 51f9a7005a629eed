//! Scenario kinds whose parameters are one flat engine struct: `pendulum`
//! ([`PendulumParams`]), `projectile` ([`ProjectileParams`]) and `column` ([`ColumnParams`]).
//!
//! Each kind has a table of [`Field`]s: a dotted key, a comment, and how the key reads and
//! writes its struct field. That one table gives parsing (unknown keys get the closest valid
//! key), the fully resolved `scenario.toml`, and the commented text of `regolith scenario
//! print`, so the three cannot drift apart. The kinds' own defaults (rubber disks for the
//! pendulum, nylon for the projectile, glass for the column) are the structs' `Default`s, not
//! Table 3.2: they are documented where they are derived, in the engine modules.

use super::keys::levenshtein;
use super::structure::{self, describe};
use super::{Kind, ScenarioError, ScenarioErrors};
use crate::output::FrameFormat;
use regolith_testbeds::column::{self, ColumnParams, ProfileRow};
use regolith_testbeds::params::{
    ContactModel, IntegratorKind, Keyword, ParamError, Progress, RunError,
};
use regolith_testbeds::pendulum::{self, PendulumParams};
use regolith_testbeds::projectile::{self, ProjectileParams};
use regolith_testbeds::shapes::Packing;
use toml::Value;

/// The parameters of one appendage kind.
#[derive(Clone, Debug, PartialEq)]
pub enum Appendage {
    /// `scenario = "pendulum"`.
    Pendulum(PendulumParams),
    /// `scenario = "projectile"`.
    Projectile(ProjectileParams),
    /// `scenario = "column"`.
    Column(ColumnParams),
}

/// Frame output of an appendage run (`output.frames`, `output.frame_formats`).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameOutput {
    /// Time between frames [s]; 0: none.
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
    /// The kind's default: the projectile records its grains' motion every 5 ms (the seed
    /// shows it at 10 ms intervals, Figure 2.9); the others write no frames unless asked.
    pub fn default_for(kind: Kind) -> Self {
        FrameOutput {
            frames: if kind == Kind::Projectile { 0.005 } else { 0.0 },
            ..Default::default()
        }
    }
}

impl Default for FrameOutput {
    fn default() -> Self {
        FrameOutput {
            frames: 0.0,
            frame_formats: vec!["csv".into(), "vtp".into()],
            render: false,
            photoelastic: false,
            observers: Vec::new(),
            checkpoint: None,
        }
    }
}

/// One key of a kind: how it reads and writes its parameter struct.
struct Field<P> {
    key: &'static str,
    doc: &'static str,
    /// The resolved value (an unset optional value gives the one the run will use).
    get: fn(&P) -> Value,
    set: fn(&mut P, &Value) -> Result<(), String>,
    /// Optional keys whose default is computed from others: `print` leaves them commented so
    /// that a changed key (a sweep over `column.aspect`) still moves them.
    computed: bool,
}

/// Type errors read like the other kinds' (`expected a number, found a string "a"`).
fn num(v: &Value) -> Result<f64, String> {
    match v {
        Value::Float(x) => Ok(*x),
        Value::Integer(i) => Ok(*i as f64),
        other => Err(format!("expected a number, found {}", describe(other))),
    }
}

fn count(v: &Value) -> Result<usize, String> {
    match v {
        Value::Integer(i) if *i >= 0 => Ok(*i as usize),
        other => Err(format!(
            "expected a whole number >= 0, found {}",
            describe(other)
        )),
    }
}

macro_rules! real {
    ($key:literal, $doc:literal, $($f:ident).+) => {
        Field {
            key: $key,
            doc: $doc,
            get: |p| Value::Float(p.$($f).+),
            set: |p, v| {
                p.$($f).+ = num(v)?;
                Ok(())
            },
            computed: false,
        }
    };
}

macro_rules! optional_real {
    ($key:literal, $doc:literal, $($f:ident).+ => $resolved:expr) => {
        Field {
            key: $key,
            doc: $doc,
            get: |p| Value::Float($resolved(p)),
            set: |p, v| {
                p.$($f).+ = Some(num(v)?);
                Ok(())
            },
            computed: true,
        }
    };
}

/// A keyword key ([`Keyword`]): an unknown text is refused with the allowed list, as the
/// other kinds refuse theirs (`integrator = "x" is not known; valid: ...`).
fn keyword<K: Keyword>(v: &Value) -> Result<K, String> {
    match v.as_str() {
        Some(s) => K::from_name(s)
            .ok_or_else(|| format!("= \"{s}\" is not known; valid: {}", K::NAMES.join(", "))),
        None => Err(format!("expected a string, found {}", describe(v))),
    }
}

macro_rules! keyword {
    ($key:literal, $doc:literal, $ty:ty, $($f:ident).+) => {
        Field {
            key: $key,
            doc: $doc,
            get: |p| Value::String(p.$($f).+.name().into()),
            set: |p, v| {
                p.$($f).+ = keyword::<$ty>(v)?;
                Ok(())
            },
            computed: false,
        }
    };
}

/// `integrator`, the same key as the other kinds'.
macro_rules! integrator {
    () => {
        keyword!(
            "integrator",
            "symplectic_euler | velocity_verlet | forward_euler | gear",
            IntegratorKind,
            integrator.kind
        )
    };
}

macro_rules! integer {
    ($key:literal, $doc:literal, $($f:ident).+) => {
        Field {
            key: $key,
            doc: $doc,
            get: |p| Value::Integer(p.$($f).+ as i64),
            set: |p, v| {
                p.$($f).+ = count(v)? as _;
                Ok(())
            },
            computed: false,
        }
    };
}

fn pendulum_fields() -> Vec<Field<PendulumParams>> {
    vec![
        real!(
            "dt",
            "time step [s] (0.15 of the critical step of a 3.5 mm disk)",
            integrator.dt
        ),
        integrator!(),
        real!(
            "settle_time",
            "bed settles, bar at rest above it [s]",
            settle_time
        ),
        optional_real!(
            "duration",
            "drive phase [s] (default: the bar sweeps through the bed and 20% more)",
            duration => |p: &PendulumParams| p.drive_duration()
        ),
        real!("thickness", "disk thickness [m] (4.76 mm sheet)", thickness),
        real!(
            "output.interval",
            "time between rows of timeseries.csv [s]",
            output_interval
        ),
        real!(
            "observe.high_force",
            "a grain whose contact-force resultant exceeds this is high-force [N]",
            high_force
        ),
        real!(
            "pendulum.length",
            "bar length from the pivot to its tip [m]",
            length
        ),
        real!("pendulum.width", "bar width [m]", width),
        real!(
            "pendulum.pivot_height",
            "pivot above the bed surface [m] (reaches 28 mm deep when vertical)",
            pivot_height
        ),
        real!(
            "pendulum.omega",
            "constant angular speed [rad/s] (seed: 8-40 in DEM, 0.409-2.454 in experiments)",
            omega
        ),
        real!(
            "pendulum.start_angle",
            "bar angle from the downward vertical at the drive's start [rad]; must clear the bed",
            start_angle
        ),
        real!(
            "pendulum.bar_thickness",
            "bar thickness [m] (mass only)",
            bar_thickness
        ),
        real!(
            "pendulum.bar_density",
            "bar density [kg/m^3] (aluminium)",
            bar_density
        ),
        optional_real!(
            "pendulum.circle_radius",
            "largest circle lining the bar [m] (default: bed.radius)",
            bar_circle_radius => |p: &PendulumParams| p.bar_circle_radius.unwrap_or(p.grain_radius)
        ),
        real!(
            "bed.length",
            "box length [m] (the experiment's 40 disks of 14 mm)",
            bed_length
        ),
        real!(
            "bed.depth",
            "filled depth [m] (13 rows of 14 mm disks)",
            bed_depth
        ),
        real!(
            "bed.radius",
            "grain radius [m] (0.0035: the seed's DEM, half the experiment's 7 mm)",
            grain_radius
        ),
        real!(
            "material.density",
            "polyurethane rubber [kg/m^3]",
            material.density
        ),
        keyword!(
            "material.model",
            "contact law: linear (kn, kt) | hertz_mindlin (young, poisson)",
            ContactModel,
            material.model
        ),
        real!(
            "material.kn",
            "normal stiffness [N/m]: E* t, E = 3.6 MPa (60A), nu = 0.5",
            material.kn
        ),
        real!(
            "material.kt",
            "tangential stiffness [N/m]: Mindlin's 2(1-nu)/(2-nu) K_n",
            material.kt
        ),
        real!(
            "material.young",
            "Young's modulus [Pa] (hertz_mindlin): 60A polyurethane",
            material.young
        ),
        real!(
            "material.poisson",
            "Poisson's ratio (hertz_mindlin), in (-1, 0.5]: rubber",
            material.poisson
        ),
        real!(
            "material.restitution",
            "head-on restitution (60A rebound resilience ~40%)",
            material.restitution
        ),
        real!(
            "material.friction",
            "rubber on rubber",
            material.friction.grain
        ),
        real!(
            "material.body_friction",
            "rubber on the aluminium bar",
            material.friction.body
        ),
        real!(
            "walls.friction",
            "rubber on the acrylic walls",
            material.friction.wall
        ),
    ]
}

fn projectile_fields() -> Vec<Field<ProjectileParams>> {
    vec![
        real!("dt", "time step [s]", integrator.dt),
        integrator!(),
        real!(
            "settle_time",
            "bed settles before the release [s]",
            settle_time
        ),
        real!(
            "duration",
            "time after the release [s] (the seed shows 0-30 ms)",
            duration
        ),
        real!(
            "thickness",
            "disk thickness [m] (4r/3: a disk has the sphere's mass)",
            thickness
        ),
        real!("output.interval", "time between rows [s]", output_interval),
        Field {
            key: "bed.packing",
            doc: "square | hcp (closely packed rectangular bed) | random (poured: settles for settle_time)",
            get: |p| Value::String(p.packing.name().into()),
            set: |p, v| match v.as_str() {
                Some("square") => {
                    p.packing = Packing::Square;
                    Ok(())
                }
                Some("hcp") => {
                    p.packing = Packing::Hexagonal;
                    Ok(())
                }
                Some("random") => {
                    p.packing = Packing::Random;
                    Ok(())
                }
                _ => Err(format!("= {v}: allowed one of square, hcp, random")),
            },
            computed: false,
        },
        Field {
            key: "bed.bidisperse",
            doc: "random packing: radii are radius_min or radius, equally likely (else uniform)",
            get: |p| Value::Boolean(p.bidisperse),
            set: |p, v| match v.as_bool() {
                Some(b) => {
                    p.bidisperse = b;
                    Ok(())
                }
                None => Err(format!("expected true or false, found {}", describe(v))),
            },
            computed: false,
        },
        integer!("bed.columns", "grains per row", columns),
        integer!("bed.rows", "rows (47 x 7 = 329 grains)", rows),
        real!(
            "bed.play",
            "box width beyond the lattice's, half on each side [m]",
            play
        ),
        real!("bed.radius", "grain radius [m] (the largest)", grain_radius),
        optional_real!(
            "bed.radius_min",
            "smallest radius [m]: uniform in [radius_min, radius] (default: monodisperse)",
            radius_min => |p: &ProjectileParams| p.radius_min.unwrap_or(p.grain_radius)
        ),
        integer!("bed.seed", "random seed of the radii", seed),
        real!("material.density", "nylon grains [kg/m^3]", material.density),
        keyword!(
            "material.model",
            "contact law: linear (kn, kt) | hertz_mindlin (young, poisson)",
            ContactModel,
            material.model
        ),
        real!(
            "material.kn",
            "normal stiffness [N/m] (see the projectile module)",
            material.kn
        ),
        real!("material.kt", "tangential stiffness [N/m]", material.kt),
        real!(
            "material.young",
            "Young's modulus [Pa] (hertz_mindlin): nylon",
            material.young
        ),
        real!(
            "material.poisson",
            "Poisson's ratio (hertz_mindlin), in (-1, 0.5]: nylon",
            material.poisson
        ),
        real!("material.restitution", "head-on restitution", material.restitution),
        real!("material.friction", "grain-grain friction", material.friction.grain),
        real!(
            "material.body_friction",
            "grain-projectile friction",
            material.friction.body
        ),
        real!("walls.friction", "grain-wall friction", material.friction.wall),
        real!(
            "projectile.radius",
            "steel ball radius [m]",
            projectile_radius
        ),
        real!(
            "projectile.density",
            "ball density [kg/m^3] (mass of a sphere)",
            projectile_density
        ),
        Field {
            key: "projectile.thickness",
            doc: "ball thickness [m]: a disk of it (2D intruders); 0 or unset: a sphere's mass",
            get: |p| Value::Float(p.projectile_thickness.unwrap_or(0.0)),
            set: |p, v| {
                let t = num(v)?;
                p.projectile_thickness = (t != 0.0).then_some(t);
                Ok(())
            },
            computed: false,
        },
        real!(
            "projectile.speed",
            "speed at release, downwards [m/s]",
            speed
        ),
        real!(
            "projectile.gap",
            "gap between the ball and the surface at release [m]",
            gap
        ),
        optional_real!(
            "projectile.x",
            "release x from the left wall [m] (default: the box's middle)",
            x => |p: &ProjectileParams| p.x.unwrap_or(0.5 * p.box_width())
        ),
        real!(
            "projectile.drag_from",
            "drag window: from this depth of the ball's lowest point [m] (summary drag_force)",
            drag_from
        ),
        real!(
            "projectile.drag_to",
            "drag window: to this depth [m]",
            drag_to
        ),
    ]
}

fn column_fields() -> Vec<Field<ColumnParams>> {
    vec![
        real!(
            "dt",
            "time step [s] (0.16 of the critical step of the lightest grain)",
            integrator.dt
        ),
        integrator!(),
        optional_real!(
            "settle_time",
            "settling before the wall goes [s] (default grows with the column height)",
            settle_time => |p: &ColumnParams| p.settle()
        ),
        optional_real!(
            "duration",
            "collapse, at most [s] (default 0.5 + 8 sqrt(a L0 / g)); stops at rest",
            duration => |p: &ColumnParams| p.collapse_duration()
        ),
        real!("thickness", "out-of-plane depth [m]", thickness),
        real!(
            "output.interval",
            "time between rows of timeseries.csv [s]",
            output_interval
        ),
        real!(
            "output.profile_interval",
            "time between profiles h(x, t) in profile.csv [s]",
            profile_interval
        ),
        real!("column.aspect", "a = H0 / L0", aspect),
        real!("column.width", "L0 [m]", width),
        optional_real!(
            "column.remove_at",
            "time the right wall is removed [s] (default settle_time + 0.1)",
            remove_at => |p: &ColumnParams| p.removal_time()
        ),
        real!(
            "column.rest_fraction",
            "at rest: kinetic energy below this fraction of its peak ...",
            rest_fraction
        ),
        real!("column.rest_hold", "... for this long [s]", rest_hold),
        real!(
            "bed.radius_min",
            "smallest grain radius [m] (Appendix A)",
            radius_min
        ),
        real!(
            "bed.radius_max",
            "largest grain radius [m] (Appendix A)",
            radius_max
        ),
        integer!("bed.seed", "random seed of the fill", seed),
        real!(
            "material.density",
            "glass-like grains [kg/m^3]",
            material.density
        ),
        keyword!(
            "material.model",
            "contact law: linear (kn, kt) | hertz_mindlin (young, poisson)",
            ContactModel,
            material.model
        ),
        real!("material.kn", "normal stiffness [N/m]", material.kn),
        real!("material.kt", "tangential stiffness [N/m]", material.kt),
        real!(
            "material.young",
            "Young's modulus [Pa] (hertz_mindlin): as soft as kn, see the column module",
            material.young
        ),
        real!(
            "material.poisson",
            "Poisson's ratio (hertz_mindlin), in (-1, 0.5]",
            material.poisson
        ),
        real!(
            "material.restitution",
            "head-on restitution",
            material.restitution
        ),
        real!(
            "material.friction",
            "grain-grain friction",
            material.friction.grain
        ),
        real!(
            "material.rolling_friction",
            "rolling friction mu_r (0: none)",
            material.rolling_friction
        ),
        real!(
            "walls.friction",
            "grain-wall and floor friction",
            material.friction.wall
        ),
    ]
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

/// Applies every key of `table` to the kind's defaults, then validates.
fn parse_with<P: Clone>(
    kind: Kind,
    table: &toml::Table,
    fields: &[Field<P>],
    mut params: P,
    validate: fn(&P) -> Result<(), ParamError>,
) -> Result<(P, FrameOutput), ScenarioErrors> {
    let keys: Vec<&'static str> = fields.iter().map(|f| f.key).chain(OUTPUT_KEYS).collect();
    let tables = schema(&keys);
    let borrowed: Vec<(&str, &[&str])> = tables.iter().map(|(t, k)| (*t, &k[..])).collect();
    let misshapen = structure::check_shapes_in(table, &borrowed);
    if !misshapen.is_empty() {
        return Err(ScenarioErrors(misshapen));
    }
    let mut flat = Vec::new();
    flatten(&tables, "", table, &mut flat);
    let mut errs = Vec::new();
    let mut out = FrameOutput::default_for(kind);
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
                Ok(x) if x > 0.0 && x.is_finite() && kind == Kind::Column => {
                    errs.push(ScenarioError::new(
                        &key,
                        format!(
                            "= {x}: the {} kind cannot checkpoint yet (bed, custom, wheel, \
                             pendulum and projectile can); leave it out or set 0",
                            kind.name()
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
                            Some(s) if FrameFormat::from_name(s).is_some() => {
                                out.frame_formats.push(s.to_string())
                            }
                            _ => errs.push(ScenarioError::new(
                                &format!("{key}[{k}]"),
                                format!(
                                    "= {item}: allowed one of {}",
                                    FrameFormat::names().join(", ")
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
        match fields.iter().find(|f| f.key == key) {
            Some(f) => {
                if let Err(m) = (f.set)(&mut params, &v) {
                    errs.push(ScenarioError::new(&key, m));
                }
            }
            None => errs.push(ScenarioError::new(
                &key,
                format!(
                    "unknown key for scenario = \"{}\"; {}",
                    kind.name(),
                    closest(&key, &keys, &tables)
                ),
            )),
        }
    }
    if errs.is_empty() {
        if let Err(e) = validate(&params) {
            errs.push(e.into());
        }
    }
    if errs.is_empty() {
        Ok((params, out))
    } else {
        Err(ScenarioErrors(errs))
    }
}

/// The closest valid key of the kind (a key put in the wrong table is a common slip), else
/// the valid keys of the unknown key's table.
fn closest(key: &str, all: &[&str], tables: &[(&str, Vec<&str>)]) -> String {
    let (d, best) = all
        .iter()
        .map(|k| (levenshtein(key, k), *k))
        .min_by_key(|(d, _)| *d)
        .expect("fields");
    if d <= (key.chars().count() / 3).max(2) {
        format!("did you mean `{best}`?")
    } else {
        let (table, _) = key.split_once('.').unwrap_or(("", key));
        let here = tables.iter().find(|t| t.0 == table).unwrap_or(&tables[0]);
        match here.0 {
            "" => format!("valid top-level keys: {}", here.1.join(", ")),
            t => format!("valid keys in [{t}]: {}", here.1.join(", ")),
        }
    }
}

/// Parses an appendage kind's table (overrides already applied).
pub(crate) fn parse(
    kind: Kind,
    table: &toml::Table,
) -> Result<(Appendage, FrameOutput), ScenarioErrors> {
    match kind {
        Kind::Pendulum => parse_with(
            kind,
            table,
            &pendulum_fields(),
            PendulumParams::default(),
            PendulumParams::validate,
        )
        .map(|(p, o)| (Appendage::Pendulum(p), o)),
        Kind::Projectile => parse_with(
            kind,
            table,
            &projectile_fields(),
            ProjectileParams::default(),
            ProjectileParams::validate,
        )
        .map(|(p, o)| (Appendage::Projectile(p), o)),
        Kind::Column => parse_with(
            kind,
            table,
            &column_fields(),
            ColumnParams::default(),
            ColumnParams::validate,
        )
        .map(|(p, o)| (Appendage::Column(p), o)),
        _ => unreachable!("not an appendage kind"),
    }
}

/// Writes `[table]` groups of `key = value  # doc` lines; `resolved`: every key explicit,
/// otherwise computed keys are commented out (the built-in text).
fn write_fields<P>(
    kind: Kind,
    p: &P,
    fields: &[Field<P>],
    out: &FrameOutput,
    resolved: bool,
) -> String {
    let mut groups: Vec<(&str, Vec<String>)> = vec![("", Vec::new())];
    let mut push = |table: &'static str, line: String| {
        if let Some(g) = groups.iter_mut().find(|g| g.0 == table) {
            g.1.push(line);
        } else {
            groups.push((table, vec![line]));
        }
    };
    push("", format!("scenario = \"{}\"", kind.name()));
    for f in fields {
        let (table, name) = f.key.rsplit_once('.').unwrap_or(("", f.key));
        let assign = format!("{name} = {}", (f.get)(p));
        let line = if f.computed && !resolved {
            format!("# {assign:<30} # {} (computed; set it to fix it)", f.doc)
        } else {
            format!("{assign:<32} # {}", f.doc)
        };
        push(table, line);
        if f.key == "output.interval" {
            push(
                "output",
                format!(
                    "{:<32} # time between grain frames [s]; 0: none",
                    format!("frames = {}", Value::Float(out.frames))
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
                    FrameFormat::names().join(" | ")
                ),
            );
            push(
                "output",
                format!(
                    "{:<32} # pictures of the run at its end (regolith render)",
                    format!("render = {}", out.render)
                ),
            );
            push(
                "output",
                format!(
                    "{:<32} # photoelastic pictures at its end (regolith photoelastic render)",
                    format!("photoelastic = {}", out.photoelastic)
                ),
            );
            let observers: Vec<String> = out.observers.iter().map(|s| format!("\"{s}\"")).collect();
            let line = format!("observers = [{}]", observers.join(", "));
            let doc = format!(
                "observers added to the time series: {}",
                regolith_testbeds::observe::addable_names().join(" | ")
            );
            if !out.observers.is_empty() {
                push("output", format!("{line:<32} # {doc}"));
            } else if !resolved {
                push("output", format!("# {line:<30} # {doc}"));
            }
            if let Some(c) = out.checkpoint {
                push(
                    "output",
                    format!(
                        "{:<32} # wall-clock seconds between checkpoints; 0: none",
                        format!("checkpoint = {}", Value::Float(c))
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

/// A finished appendage run, in the shape the run directory takes.
#[derive(Clone, Debug, PartialEq)]
pub struct AppendageRun {
    /// Rows of `timeseries.csv` (the kind's [`Kind::timeseries_columns`]).
    pub rows: Vec<Vec<f64>>,
    /// `summary.json` figures, the documented keys first.
    pub summary: Vec<(&'static str, f64)>,
    /// `profile.csv` rows (t, x, h) of a column run.
    pub profile: Option<Vec<ProfileRow>>,
}

impl Appendage {
    /// The kind's `summary.json` figures with default values: their names, before a run.
    pub fn default_summary(&self) -> Vec<(&'static str, f64)> {
        match self {
            Appendage::Pendulum(_) => pendulum::PendulumSummary::default().entries(),
            Appendage::Projectile(_) => projectile::ProjectileSummary::default().entries(),
            Appendage::Column(_) => column::ColumnSummary::default().entries(),
        }
    }

    /// Builds the world and runs it: settle, then the measured phase. `prepare` sees the world
    /// once it is built, before its first step; `on_sample` sees every sample of both phases
    /// (progress, frames). Bad parameters give [`RunError::Param`], a failed simulation
    /// [`RunError::Sim`].
    pub fn run(
        &self,
        prepare: impl FnOnce(&mut regolith_engine::World),
        on_sample: impl FnMut(&Progress),
    ) -> Result<AppendageRun, RunError> {
        Ok(match self {
            Appendage::Pendulum(p) => {
                let mut setup = pendulum::pendulum_world(p)?;
                prepare(&mut setup.world);
                let r = pendulum::run_pendulum(setup, on_sample)?;
                AppendageRun {
                    rows: r.rows.iter().map(|r| r.to_vec()).collect(),
                    summary: r.summary.entries(),
                    profile: None,
                }
            }
            Appendage::Projectile(p) => {
                let mut setup = projectile::projectile_world(p)?;
                prepare(&mut setup.world);
                let r = projectile::run_projectile(setup, on_sample)?;
                AppendageRun {
                    rows: r.rows.iter().map(|r| r.to_vec()).collect(),
                    summary: r.summary.entries(),
                    profile: None,
                }
            }
            Appendage::Column(p) => {
                let mut setup = column::column_world(p)?;
                prepare(&mut setup.world);
                let r = column::run_column(setup, on_sample)?;
                AppendageRun {
                    rows: r.rows.iter().map(|r| r.to_vec()).collect(),
                    summary: r.summary.entries(),
                    profile: Some(r.profile),
                }
            }
        })
    }

    /// Time step [s].
    pub fn dt(&self) -> f64 {
        self.timing().0
    }

    /// Time step and `output.interval` [s].
    pub fn timing(&self) -> (f64, f64) {
        match self {
            Appendage::Pendulum(p) => (p.integrator.dt, p.output_interval),
            Appendage::Projectile(p) => (p.integrator.dt, p.output_interval),
            Appendage::Column(p) => (p.integrator.dt, p.output_interval),
        }
    }

    /// Its kind.
    pub fn kind(&self) -> Kind {
        match self {
            Appendage::Pendulum(_) => Kind::Pendulum,
            Appendage::Projectile(_) => Kind::Projectile,
            Appendage::Column(_) => Kind::Column,
        }
    }

    /// The kind's defaults.
    pub fn default_of(kind: Kind) -> Self {
        match kind {
            Kind::Pendulum => Appendage::Pendulum(PendulumParams::default()),
            Kind::Projectile => Appendage::Projectile(ProjectileParams::default()),
            Kind::Column => Appendage::Column(ColumnParams::default()),
            _ => unreachable!("not an appendage kind"),
        }
    }

    /// TOML text of every key; `resolved = false` leaves keys whose default is computed from
    /// others commented out.
    pub fn to_toml(&self, out: &FrameOutput, resolved: bool) -> String {
        let k = self.kind();
        match self {
            Appendage::Pendulum(p) => write_fields(k, p, &pendulum_fields(), out, resolved),
            Appendage::Projectile(p) => write_fields(k, p, &projectile_fields(), out, resolved),
            Appendage::Column(p) => write_fields(k, p, &column_fields(), out, resolved),
        }
    }

    /// Every key of the kind, for sweeps and `--set` hints.
    pub fn keys(kind: Kind) -> Vec<&'static str> {
        let mut keys: Vec<&'static str> = match kind {
            Kind::Pendulum => pendulum_fields().iter().map(|f| f.key).collect(),
            Kind::Projectile => projectile_fields().iter().map(|f| f.key).collect(),
            Kind::Column => column_fields().iter().map(|f| f.key).collect(),
            _ => Vec::new(),
        };
        keys.extend(OUTPUT_KEYS);
        keys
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

    #[test]
    fn every_kind_round_trips_through_its_resolved_text() {
        for kind in [Kind::Pendulum, Kind::Projectile, Kind::Column] {
            let a = Appendage::default_of(kind);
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
            Kind::Pendulum,
            &table("scenario = \"pendulum\"\n[pendulum]\nomega = 20\n"),
        )
        .unwrap();
        match a {
            Appendage::Pendulum(p) => assert_eq!(p.omega, 20.0),
            _ => panic!("kind"),
        }
        let e = parse(
            Kind::Column,
            &table("scenario = \"column\"\n[column]\naspekt = 2\n"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("column.aspekt") && e.contains("`column.aspect`"),
            "{e}"
        );
        let e = parse(
            Kind::Projectile,
            &table("scenario = \"projectile\"\n[bed]\nrows = -3\n"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("bed.rows") && e.contains(">= 0"), "{e}");
    }

    #[test]
    fn shapes_and_types_read_like_the_other_kinds() {
        let err = |text: &str| parse(Kind::Pendulum, &table(text)).unwrap_err().to_string();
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
        assert!(err("[pendulum]\nfoo = 1\n").contains("valid keys in [pendulum]: length,"));
    }
}
