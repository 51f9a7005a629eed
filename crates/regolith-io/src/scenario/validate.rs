//! Range checks and defaults of a scenario file. Every error names the key path, the value and
//! the allowed range; all errors of a file are collected, not only the first.

use super::schema::{
    BedSection, BoxWalls, ControlSection, DofSpec, FilterSection, MaterialSection, MotionSpec,
    ObserveSection, ScenarioFile, WheelSection, DEFAULT_RADIUS,
};
use super::{
    body_mass_properties, kinds, wheel_params_of, Kind, Scenario, ScenarioError, ScenarioErrors,
    BODY_CLASS_NAMES, DOF_NAMES, MODEL_NAMES, WALL_KIND_NAMES,
};
use crate::output::FrameFormat;
use regolith_engine::integrate::INTEGRATOR_NAMES;
use regolith_testbeds::control::{ControlMode, CONTROL_MODES};
use regolith_testbeds::params::Keyword;
use regolith_testbeds::shapes::PACKING_NAMES;

/// Grains may overlap each other or a wall by this fraction of the smaller radius at t = 0.
pub const OVERLAP_TOLERANCE: f64 = 0.01;

/// Most cells the neighbour grid may need over the domain the engine allows (5 times the
/// scenario's extent per side), so that a scenario cannot ask for unbounded memory.
const MAX_GRID_CELLS: f64 = 2e8;

/// The errors found so far, and the checks that find them.
pub struct Checker {
    errs: Vec<ScenarioError>,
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
    fn err(&mut self, key: &str, msg: String) {
        let e = ScenarioError::new(key, msg);
        if !self.errs.contains(&e) {
            self.errs.push(e);
        }
    }
    /// Whether no error names `key`: checks derived from a key are skipped once the key itself
    /// is refused, so that one bad value gives one message.
    fn ok(&self, key: &str) -> bool {
        !self.errs.iter().any(|e| e.key == key)
    }
    fn finite(&mut self, key: &str, v: f64) -> bool {
        if !v.is_finite() {
            self.err(key, format!("= {v}: must be a finite number"));
            return false;
        }
        true
    }
    fn positive(&mut self, key: &str, v: f64, unit: &str) {
        if self.finite(key, v) && v <= 0.0 {
            self.err(
                key,
                format!("= {v}: must be > 0{} (allowed: (0, inf))", with_unit(unit)),
            );
        }
    }
    fn non_negative(&mut self, key: &str, v: f64, unit: &str) {
        if self.finite(key, v) && v < 0.0 {
            self.err(
                key,
                format!("= {v}: must be >= 0{} (allowed: [0, inf))", with_unit(unit)),
            );
        }
    }
    fn one_of(&mut self, key: &str, v: &str, names: &[&str]) -> bool {
        if !names.contains(&v) {
            self.err(
                key,
                format!("= \"{v}\" is not known; valid: {}", names.join(", ")),
            );
            return false;
        }
        true
    }
    fn not_for_kind(&mut self, key: &str, present: bool, kind: Kind, hint: &str) {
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
    let mut c = Checker { errs: Vec::new() };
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
    c.positive("dt", f.dt, "s");
    c.positive("thickness", f.thickness, "m");
    c.finite("gravity[0]", f.gravity[0]);
    c.finite("gravity[1]", f.gravity[1]);
    c.one_of("integrator", &f.integrator, INTEGRATOR_NAMES);
    if let Some(s) = f.skin {
        c.positive("skin", s, "m");
    }
    c.positive("output.interval", f.output.interval, "s");
    c.non_negative("output.frames", f.output.frames, "s (0: no frames)");
    if let Some(v) = f.output.checkpoint {
        c.non_negative("output.checkpoint", v, "s (0: no checkpoints)");
    }
    for (k, label) in f.output.save_state.iter().enumerate() {
        if crate::checkpoint::SavePoint::parse(label).is_none() {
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
            &FrameFormat::names(),
        );
    }
    observers(&mut c, &f.output.observers);
    material(&mut c, &mut f.material);
    let photo = f.photoelastic.take().unwrap_or_default();
    c.errs.extend(photo.check());
    f.photoelastic = Some(photo.resolved());
    c.errs.extend(super::photoelastic::check_output(
        f.output.photoelastic,
        f.output.frames,
        &f.output.frame_formats,
    ));

    let (settle, duration) = (schema.timing)();
    let settle = *f.settle_time.get_or_insert(settle);
    let duration = *f.duration.get_or_insert(duration);
    c.non_negative("settle_time", settle, "s");
    c.non_negative("duration", duration, "s");
    if f.dt > 0.0 && (settle + duration) / f.dt > 1e13 {
        c.err(
            "duration",
            format!(
                "= {duration}: settle_time + duration needs more than 1e13 steps of dt = {}",
                f.dt
            ),
        );
    }

    for (table, present) in [
        ("wheel", f.wheel.is_some()),
        ("control", f.control.is_some()),
        ("observe", f.observe.is_some()),
        ("filter", f.filter.is_some()),
    ] {
        if let Some(owner) = kinds::owner_of_table(table).filter(|o| *o != kind) {
            let hint = format!("it belongs to scenario = \"{}\"", owner.name());
            c.not_for_kind(table, present, kind, &hint);
        }
    }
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

fn material(c: &mut Checker, m: &mut MaterialSection) {
    c.positive("material.density", m.density, "kg/m^3");
    c.one_of("material.model", &m.model, MODEL_NAMES);
    c.positive("material.kn", m.kn, "N/m");
    c.positive("material.kt", m.kt, "N/m");
    c.positive("material.young", m.young, "Pa");
    if c.finite("material.poisson", m.poisson) && !(m.poisson > -1.0 && m.poisson < 0.5) {
        c.err(
            "material.poisson",
            format!("= {}: allowed range (-1, 0.5)", m.poisson),
        );
    }
    c.non_negative("material.friction", m.friction, "");
    c.non_negative("material.rolling_friction", m.rolling_friction, "");
    match m.restitution {
        Some(e) => {
            if c.finite("material.restitution", e) && !(e > 0.0 && e <= 1.0) {
                c.err(
                    "material.restitution",
                    format!("= {e}: allowed range (0, 1]"),
                );
            }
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
            c.non_negative("material.cn", cn, "N s/m");
            c.non_negative("material.ct", ct, "N s/m");
        }
    }
}

/// The `bed` kind's checks; returns the smallest radius.
pub(crate) fn resolve_bed(c: &mut Checker, f: &mut ScenarioFile) -> f64 {
    let k = Kind::from_name(&f.scenario).expect("a known kind");
    c.not_for_kind(
        "grains",
        !f.grains.is_empty(),
        k,
        "use scenario = \"custom\"",
    );
    c.not_for_kind(
        "bodies",
        !f.bodies.is_empty(),
        k,
        "use scenario = \"custom\"",
    );
    c.not_for_kind(
        "walls",
        !f.wall_segments.is_empty(),
        k,
        "a bed's box is the table [walls] (friction, kind, height); [[walls]] segments are \
         for scenario = \"custom\"",
    );
    c.not_for_kind(
        "material.wall_friction",
        f.material.wall_friction.is_some(),
        k,
        "a bed's box takes walls.friction",
    );
    let bf = *f
        .material
        .body_friction
        .get_or_insert(MaterialSection::DEFAULT_BODY_FRICTION);
    c.non_negative("material.body_friction", bf, "");
    let (rmin, depth) = bed_box(
        c,
        f,
        k,
        false,
        BedSection::DEFAULT_LENGTH,
        BedSection::DEFAULT_DEPTH,
    );
    let w = f.walls.get_or_insert_with(BoxWalls::default);
    c.non_negative("walls.friction", w.friction, "");
    c.one_of("walls.kind", &w.kind, &WALL_KIND_NAMES);
    let h = *w.height.get_or_insert(2.0 * depth);
    c.positive("walls.height", h, "m");
    // Grains above the walls spill over and fall away: refuse the box before the run.
    if c.ok("walls.height") && c.ok("bed.depth") && depth > h {
        c.err(
            "bed.depth",
            format!(
                "= {depth}: the bed is deeper than its box, walls.height = {h} m; allowed \
                 bed.depth <= walls.height (raise walls.height or lower bed.depth)"
            ),
        );
    }
    rmin
}

/// The `[bed]` table of a generated bed: fills the defaults and checks the ranges; returns the
/// smallest radius and the depth. `fixed_gap`: the kind's lattice gap is fixed (`bed.gap` is
/// refused).
fn bed_box(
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
    c.positive("bed.length", length, "m");
    c.positive("bed.depth", depth, "m");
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
    if c.finite("bed.gap", gap) && !(0.0..1.0).contains(&gap) {
        c.err("bed.gap", format!("= {gap}: allowed range [0, 1)"));
    }
    c.one_of("bed.packing", &b.packing, &PACKING_NAMES);
    // A monodisperse radius sets radius_min and radius_max: its own check covers them.
    let from_radius = b.radius.is_some() && b.radius_min.is_none() && b.radius_max.is_none();
    if let Some(r) = b.radius {
        c.positive("bed.radius", r, "m");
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
        c.positive("bed.radius_min", rmin, "m");
        c.positive("bed.radius_max", rmax, "m");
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
                crate::output::csv::number_text(length),
                crate::output::csv::number_text(depth),
                regolith_testbeds::params::grains_text(cells / 4.0)
            ),
        );
    }
    (rmin, depth)
}

/// The `wheel` kind's checks; returns the smallest radius.
pub(crate) fn resolve_wheel(c: &mut Checker, f: &mut ScenarioFile) -> f64 {
    let k = Kind::from_name(&f.scenario).expect("a known kind");
    for (key, present) in [
        ("grains", !f.grains.is_empty()),
        ("bodies", !f.bodies.is_empty()),
    ] {
        c.not_for_kind(
            key,
            present,
            k,
            "the wheel test bed generates its grains and its wheel; use scenario = \"custom\"",
        );
    }
    c.not_for_kind(
        "walls",
        !f.wall_segments.is_empty(),
        k,
        "the wheel bed's box is the table [walls] (friction); [[walls]] segments are for \
         scenario = \"custom\"",
    );
    c.not_for_kind(
        "material.wall_friction",
        f.material.wall_friction.is_some(),
        k,
        "the box takes walls.friction",
    );
    c.not_for_kind(
        "material.body_friction",
        f.material.body_friction.is_some(),
        k,
        "the grain-wheel friction is wheel.friction",
    );
    let defaults = regolith_testbeds::wheel::BedParams::default();
    let (rmin, _) = bed_box(c, f, k, true, defaults.length, defaults.depth);
    let w = f.walls.get_or_insert_with(BoxWalls::default);
    c.non_negative("walls.friction", w.friction, "");
    if w.kind != "segments" {
        c.err(
            "walls.kind",
            format!(
                "= \"{}\": the wheel bed's box is made of analytic segments; allowed: segments",
                w.kind
            ),
        );
    }
    c.not_for_kind(
        "walls.height",
        w.height.is_some(),
        k,
        "the box is 2 max(bed.depth, wheel.radius + wheel.lug_length) tall",
    );
    let wheel = f.wheel.get_or_insert_with(WheelSection::default);
    if wheel.inertia.is_none() && wheel.mass.is_finite() && wheel.radius.is_finite() {
        wheel.inertia = Some(regolith_testbeds::wheel::default_inertia(
            wheel.mass,
            wheel.radius,
        ));
    }
    let control = f.control.get_or_insert_with(ControlSection::default);
    let mode = &control.mode;
    if ControlMode::from_name(mode).is_none() {
        // The wording of the wheel's own checks (`= "x": allowed one of ...`).
        c.err(
            "control.mode",
            format!("= \"{mode}\": allowed one of {}", CONTROL_MODES.join(", ")),
        );
    } else if control.hold_height && mode != "angular_velocity" {
        c.err(
            "control.hold_height",
            format!(
                "= true: only with control.mode = \"angular_velocity\" (here \"{mode}\"); slip \
                 mode leaves the height free under the load, torque mode has no rail"
            ),
        );
    }
    f.observe.get_or_insert_with(ObserveSection::default);
    let filter = f.filter.get_or_insert_with(FilterSection::default);
    if let Err(e) = regolith_testbeds::filter::SavitzkyGolay::new(filter.window, filter.order) {
        let key = if filter.window < 3 || filter.window.is_multiple_of(2) {
            "filter.window"
        } else {
            "filter.order"
        };
        c.err(key, format!("{e}"));
    }
    if c.errs.is_empty() {
        if let Err(e) = wheel_params_of(f).validate() {
            c.err(&e.key, e.message());
        }
    }
    rmin
}

/// The `custom` kind's checks; returns the smallest radius of grains and body circles.
pub(crate) fn resolve_custom(c: &mut Checker, f: &mut ScenarioFile) -> f64 {
    let k = Kind::from_name(&f.scenario).expect("a known kind");
    c.not_for_kind("bed", f.bed.is_some(), k, "list [[grains]] instead");
    c.not_for_kind(
        "walls",
        f.walls.is_some(),
        k,
        "list [[walls]] segments (from, to, remove_at); the wall friction is \
         material.wall_friction",
    );
    let wf = *f
        .material
        .wall_friction
        .get_or_insert(MaterialSection::DEFAULT_WALL_FRICTION);
    c.non_negative("material.wall_friction", wf, "");
    let bf = *f
        .material
        .body_friction
        .get_or_insert(MaterialSection::DEFAULT_BODY_FRICTION);
    c.non_negative("material.body_friction", bf, "");
    let mut rmin = f64::INFINITY;
    for (i, g) in f.grains.iter().enumerate() {
        let p = format!("grains[{i}]");
        for (n, v) in [
            ("x", g.x),
            ("y", g.y),
            ("vx", g.vx),
            ("vy", g.vy),
            ("omega", g.omega),
        ] {
            c.finite(&format!("{p}.{n}"), v);
        }
        c.positive(&format!("{p}.radius"), g.radius, "m");
        rmin = rmin.min(g.radius);
    }
    if f.grains.len() > 10_000_000 {
        c.err("grains", format!("{} grains: at most 1e7", f.grains.len()));
    }
    for (i, w) in f.wall_segments.iter().enumerate() {
        let p = format!("walls[{i}]");
        let ok = [w.from[0], w.from[1], w.to[0], w.to[1]]
            .iter()
            .all(|v| v.is_finite());
        if !ok {
            c.err(&p, "from and to must be finite [x, y] points".into());
        } else if w.from == w.to {
            c.err(
                &format!("{p}.to"),
                format!("= {:?}: equals from; a wall needs two distinct ends", w.to),
            );
        }
        if let Some(t) = w.remove_at {
            c.non_negative(&format!("{p}.remove_at"), t, "s");
        }
    }
    let (density, thickness) = (f.material.density, f.thickness);
    let grain_rmin = f
        .grains
        .iter()
        .map(|g| g.radius)
        .fold(f64::INFINITY, f64::min);
    for (i, b) in f.bodies.iter_mut().enumerate() {
        let p = format!("bodies[{i}]");
        if let Some(outline) = b.polygon.take() {
            let rc = b.circle_radius.take().unwrap_or(if grain_rmin.is_finite() {
                grain_rmin
            } else {
                super::schema::DEFAULT_RADIUS
            });
            if !b.circles.is_empty() {
                c.err(
                    &format!("{p}.polygon"),
                    "a body is given by circles or by a polygon, not both".into(),
                );
            } else if rc.is_finite() && rc > 0.0 {
                match regolith_testbeds::polygon::polygon_body(
                    &format!("{p}.polygon"),
                    "polygon",
                    &outline,
                    rc,
                    regolith_testbeds::polygon::DEFAULT_TOLERANCE,
                    density,
                    thickness,
                ) {
                    Ok(pb) => {
                        let o = pb.body.pos;
                        b.circles = pb
                            .body
                            .circles
                            .iter()
                            .map(|k| [o[0] + k.local[0], o[1] + k.local[1], k.radius])
                            .collect();
                        b.centroid = Some(o);
                        b.mass.get_or_insert(pb.body.mass);
                        b.inertia.get_or_insert(pb.body.inertia);
                    }
                    Err(e) => c.err(&e.key, e.message()),
                }
            } else {
                c.positive(&format!("{p}.circle_radius"), rc, "m");
            }
        } else if let Some(r) = b.circle_radius {
            c.err(
                &format!("{p}.circle_radius"),
                format!("= {r}: only a body given by a polygon takes circle_radius"),
            );
        }
        if b.circles.is_empty() && c.errs.is_empty() {
            c.err(
                &format!("{p}.circles"),
                "is empty; a body needs at least one circle [x, y, r] or a polygon [[x, y], ...]"
                    .into(),
            );
        }
        for (k, ci) in b.circles.iter().enumerate() {
            let q = format!("{p}.circles[{k}]");
            if c.finite(&q, ci[0]) && c.finite(&q, ci[1]) {
                c.positive(&format!("{q}[2]"), ci[2], "m (circle radius)");
            }
            rmin = rmin.min(ci[2]);
        }
        if let Some(m) = b.mass {
            c.positive(&format!("{p}.mass"), m, "kg");
        }
        if let Some(m) = b.inertia {
            c.positive(&format!("{p}.inertia"), m, "kg m^2");
        }
        c.finite(&format!("{p}.velocity[0]"), b.velocity[0]);
        c.finite(&format!("{p}.velocity[1]"), b.velocity[1]);
        c.finite(&format!("{p}.omega"), b.omega);
        c.one_of(&format!("{p}.class"), &b.class, &BODY_CLASS_NAMES);
        match &b.motion {
            MotionSpec::Name(n) => {
                c.one_of(&format!("{p}.motion"), n, &DOF_NAMES);
            }
            MotionSpec::Table(t) => {
                for (n, d) in [("vx", &t.vx), ("vy", &t.vy), ("omega", &t.omega)] {
                    dof(c, &format!("{p}.motion.{n}"), d);
                }
            }
        }
        if b.name.is_none() {
            b.name = Some(format!("body{i}"));
        }
        let n_ok = c.errs.is_empty();
        if n_ok && !b.circles.is_empty() {
            let (_, m, inertia) = body_mass_properties(density, thickness, b);
            b.mass = Some(m);
            b.inertia = Some(inertia);
        }
    }
    rmin
}

fn dof(c: &mut Checker, key: &str, d: &DofSpec) {
    match d {
        DofSpec::Name(n) => {
            c.one_of(key, n, &DOF_NAMES);
        }
        DofSpec::Table(points) => {
            if points.is_empty() {
                c.err(key, "is an empty table; give [[t, v], ...]".into());
            }
            for (k, pt) in points.iter().enumerate() {
                c.finite(&format!("{key}[{k}]"), pt[0]);
                c.finite(&format!("{key}[{k}]"), pt[1]);
                if k > 0 && pt[0] < points[k - 1][0] {
                    c.err(
                        &format!("{key}[{k}]"),
                        format!(
                            "t = {} comes before the previous point's t = {}; times must \
                             increase",
                            pt[0],
                            points[k - 1][0]
                        ),
                    );
                }
            }
        }
    }
}

/// Checks of listed grains and bodies as a whole: overlaps and the grid's size.
pub(crate) fn check_listed(c: &mut Checker, s: &Scenario) {
    overlaps(c, s);
    grid_size(c, s);
}

/// Overlaps reported one by one; the rest are counted in one line.
const OVERLAPS_SHOWN: usize = 3;

/// The scan stops after this many overlaps (a pile of grains at one point would otherwise
/// take quadratic time just to count them).
const OVERLAPS_COUNTED: usize = 1000;

/// Grains overlapping each other, a wall or a body circle by more than
/// [`OVERLAP_TOLERANCE`] of the smaller radius at t = 0. One misplaced grain can overlap
/// many others, so only the first few are listed.
fn overlaps(c: &mut Checker, s: &Scenario) {
    let g = &s.spec.grains;
    let tol = |a: f64, b: f64| OVERLAP_TOLERANCE * a.min(b);
    let mut order: Vec<usize> = (0..g.len()).collect();
    order.sort_by(|&a, &b| g[a].x.total_cmp(&g[b].x));
    let rmax = g.iter().map(|q| q.radius).fold(0.0f64, f64::max);
    let mut found: Vec<(String, String)> = Vec::new();
    'outer: for (n, &i) in order.iter().enumerate() {
        for &j in &order[n + 1..] {
            if g[j].x - g[i].x > g[i].radius + rmax {
                break;
            }
            let d = ((g[i].x - g[j].x).powi(2) + (g[i].y - g[j].y).powi(2)).sqrt();
            let overlap = g[i].radius + g[j].radius - d;
            if overlap > tol(g[i].radius, g[j].radius) {
                let (a, b) = (i.min(j), i.max(j));
                found.push((
                    format!("grains[{b}]"),
                    format!(
                        "overlaps grains[{a}] by {overlap:.3e} m; allowed at most {} of the \
                         smaller radius ({:.3e} m)",
                        OVERLAP_TOLERANCE,
                        tol(g[i].radius, g[j].radius)
                    ),
                ));
                if found.len() >= OVERLAPS_COUNTED {
                    break 'outer;
                }
            }
        }
    }
    'grains: for (i, q) in g.iter().enumerate() {
        for (k, w) in s.spec.wall_segments.iter().enumerate() {
            if found.len() >= OVERLAPS_COUNTED {
                break 'grains;
            }
            let wall = regolith_engine::walls::Wall::new(w.from, w.to);
            let overlap = q.radius - wall.distance([q.x, q.y]);
            if overlap > OVERLAP_TOLERANCE * q.radius {
                found.push((
                    format!("grains[{i}]"),
                    format!(
                        "overlaps walls[{k}] by {overlap:.3e} m; allowed at most {} of its \
                         radius",
                        OVERLAP_TOLERANCE
                    ),
                ));
            }
        }
        for (k, b) in s.spec.bodies.iter().enumerate() {
            if found.len() >= OVERLAPS_COUNTED {
                break 'grains;
            }
            for ci in &b.circles {
                let d = ((q.x - ci[0]).powi(2) + (q.y - ci[1]).powi(2)).sqrt();
                let overlap = q.radius + ci[2] - d;
                if overlap > tol(q.radius, ci[2]) {
                    found.push((
                        format!("grains[{i}]"),
                        format!(
                            "overlaps a circle of bodies[{k}] by {overlap:.3e} m; allowed at \
                             most {} of the smaller radius",
                            OVERLAP_TOLERANCE
                        ),
                    ));
                    break;
                }
            }
        }
    }
    for (key, msg) in found.iter().take(OVERLAPS_SHOWN) {
        c.err(key, msg.clone());
    }
    if found.len() > OVERLAPS_SHOWN {
        let more = found.len() - OVERLAPS_SHOWN;
        let at_least = if found.len() >= OVERLAPS_COUNTED {
            "at least "
        } else {
            ""
        };
        c.err("", format!("... and {at_least}{more} more overlaps"));
    }
}

/// The engine's cell grid spans the elements' bounding box, which can grow to 5 times the
/// scenario's extent; refuse extents that would need an absurd number of cells.
fn grid_size(c: &mut Checker, s: &Scenario) {
    let mut pts: Vec<([f64; 2], f64)> = s
        .spec
        .grains
        .iter()
        .map(|g| ([g.x, g.y], g.radius))
        .collect();
    for b in &s.spec.bodies {
        pts.extend(b.circles.iter().map(|c| ([c[0], c[1]], c[2])));
    }
    let mut ext = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for (p, _) in &pts {
        ext = [
            ext[0].min(p[0]),
            ext[1].max(p[0]),
            ext[2].min(p[1]),
            ext[3].max(p[1]),
        ];
    }
    for w in &s.spec.wall_segments {
        for p in [w.from, w.to] {
            ext = [
                ext[0].min(p[0]),
                ext[1].max(p[0]),
                ext[2].min(p[1]),
                ext[3].max(p[1]),
            ];
        }
    }
    let rmax = pts.iter().map(|p| p.1).fold(0.0f64, f64::max);
    if pts.is_empty() || rmax <= 0.0 {
        return;
    }
    let span = (ext[1] - ext[0]).max(ext[3] - ext[2]).max(0.1);
    let cells = (5.0 * span / (2.0 * rmax)).powi(2);
    if cells > MAX_GRID_CELLS {
        c.err(
            "grains",
            format!(
                "the scenario spans {span:.3e} m, {:.1e} times the largest radius {rmax:.3e} m; \
                 the neighbour grid would need {cells:.1e} cells (at most {MAX_GRID_CELLS:.0e}): \
                 bring the parts closer together",
                span / rmax
            ),
        );
    }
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
