//! Keys every kind shares, described once: the time step and integrator, the output keys and
//! the grain material. The schema kinds (`bed`, `custom`, `wheel`) take [`schema_common`]; the
//! key-table kinds take the same descriptions as [`Key`] rows over their parameter structs
//! ([`time_step`], [`material`]) with their own defaults and sources.

use crate::scenario::appendage::{keyword, num, Field, Key, TableKind};
use crate::scenario::keyspec::{KeySpec, KeyType, Range, DIMENSIONLESS, NO_UNIT};
use crate::scenario::MODEL_NAMES;
use regolith_engine::contact::Model;
use regolith_engine::integrate::INTEGRATOR_NAMES;
use regolith_formats::layout::FRAME_FORMAT_NAMES;
use regolith_testbeds::material::{IntegratorParams, MaterialParams};
use regolith_testbeds::params::{ContactModel, IntegratorKind, Keyword};
use toml::Value;

fn integrators() -> Vec<&'static str> {
    INTEGRATOR_NAMES.to_vec()
}

fn models() -> Vec<&'static str> {
    MODEL_NAMES.to_vec()
}

fn kind_names() -> Vec<&'static str> {
    super::names()
}

/// `scenario`, the first key of every file.
pub fn scenario_spec(kind: &'static str) -> KeySpec {
    KeySpec::keyword("scenario", kind_names, "kind: {kinds}").default(match kind {
        "" => "-".to_string(),
        k => format!("\"{k}\""),
    })
}

/// `dt` and `integrator`.
pub fn time_specs() -> Vec<KeySpec> {
    vec![
        KeySpec::real(
            "dt",
            "s",
            Range::POSITIVE,
            "time step; refused above the stable step",
        ),
        KeySpec::keyword("integrator", integrators, "time integrator: {integrators}"),
    ]
}

/// The `output.*` keys.
pub fn output_specs() -> Vec<KeySpec> {
    vec![
        KeySpec::real(
            "output.interval",
            "s",
            Range::POSITIVE,
            "time between rows of timeseries.csv",
        ),
        KeySpec::real(
            "output.frames",
            "s",
            Range::NON_NEGATIVE,
            "time between grain frames; 0: none",
        ),
        KeySpec::other(
            "output.frame_formats",
            KeyType::Array,
            NO_UNIT,
            "formats of each frame, any of {frame_formats}",
        ),
        KeySpec::boolean(
            "output.render",
            "pictures of the run at its end (regolith render)",
        ),
        KeySpec::boolean(
            "output.photoelastic",
            "photoelastic pictures at its end (regolith photoelastic render; needs vtp and contacts frames)",
        ),
        KeySpec::boolean(
            "output.report",
            "the run's browser page report.html at its end (regolith report)",
        )
        .default("false"),
        KeySpec::other(
            "output.observers",
            KeyType::Array,
            NO_UNIT,
            "observers added to the time series: {observers}",
        )
        .default("[]"),
        KeySpec::real(
            "output.checkpoint",
            "s",
            Range::NON_NEGATIVE,
            "wall-clock seconds between checkpoints; 0: none",
        )
        .default("every minute for long runs"),
    ]
}

/// Frame format keywords (for texts that list them).
pub fn frame_formats() -> Vec<&'static str> {
    FRAME_FORMAT_NAMES.to_vec()
}

/// The `material.*` keys and `walls.friction`, with the ranges every kind checks; the laws'
/// own keys come from the engine's law registry ([`Model::all_keys`]).
pub fn material_specs() -> Vec<KeySpec> {
    let friction = |key, meaning| KeySpec::real(key, DIMENSIONLESS, Range::NON_NEGATIVE, meaning);
    let laws = Model::all_keys()
        .into_iter()
        .map(|k| crate::scenario::pairs::law_key_spec("material", k));
    let head = [
        KeySpec::real(
            "material.density",
            "kg/m^3",
            Range::POSITIVE,
            "grain density",
        ),
        KeySpec::keyword("material.model", models, "contact law: {models}"),
    ];
    head.into_iter()
        .chain(laws)
        .chain([
            KeySpec::real(
                "material.cn",
                "N s/m",
                Range::NON_NEGATIVE,
                "normal damping C_n; or restitution instead",
            ),
            KeySpec::real(
                "material.ct",
                "N s/m",
                Range::NON_NEGATIVE,
                "tangential damping C_t",
            ),
            KeySpec::real(
                "material.restitution",
                DIMENSIONLESS,
                Range::above_to(0.0, 1.0),
                "head-on coefficient of restitution (sets the damping)",
            ),
            friction("material.friction", "grain-grain friction mu_p"),
            friction("material.wall_friction", "grain-wall friction mu_b"),
            friction("material.body_friction", "grain-body friction mu_w"),
            friction(
                "material.rolling_friction",
                "rolling friction mu_r (0: none)",
            ),
            friction("walls.friction", "grain-wall friction mu_b"),
        ])
        .collect()
}

/// The shared description of `key` (a key of [`time_specs`], [`output_specs`] or
/// [`material_specs`]).
pub fn spec(key: &str) -> KeySpec {
    time_specs()
        .into_iter()
        .chain(output_specs())
        .chain(material_specs())
        .find(|s| s.key == key)
        .unwrap_or_else(|| panic!("no shared key {key}"))
}

/// The keys of every schema kind (`bed`, `custom`, `wheel`) besides their own tables, with
/// the sources of their defaults (seed Table 3.2).
pub fn schema_common() -> Vec<KeySpec> {
    let mut k = vec![scenario_spec("")];
    k.extend(time_specs());
    k[1] = k[1].clone().source("Table 3.2: 1e-4");
    k.extend([
        KeySpec::real(
            "duration",
            "s",
            Range::NON_NEGATIVE,
            "simulated time of the drive (bed, custom: of the run after settling)",
        ),
        KeySpec::real("settle_time", "s", Range::NON_NEGATIVE, "settle phase"),
        KeySpec::real(
            "thickness",
            "m",
            Range::POSITIVE,
            "out-of-plane depth: grain mass = density pi r^2 thickness",
        ),
        KeySpec::other("gravity", KeyType::Array, "m/s^2", "gravity [gx, gy]"),
        KeySpec::real("skin", "m", Range::POSITIVE, "neighbour-list skin")
            .default("half the smallest grain radius"),
        KeySpec::other(
            "start_from",
            KeyType::Text,
            NO_UNIT,
            "a state file whose grains the run takes instead of building them",
        ),
        KeySpec::boolean(
            "start_from_bodies",
            "with start_from: take the state's whole world and go on after its settle phase",
        ),
    ]);
    k.extend(output_specs());
    k.push(KeySpec::other(
        "output.save_state",
        KeyType::Array,
        NO_UNIT,
        "moments whose state the run writes: \"settled\", \"end\" or a time [s] as text",
    ));
    k.push(
        KeySpec::boolean(
            "output.bed_cache",
            "start from a cached settled bed when one matches (wheel runs); false: always settle anew",
        )
        .default("true"),
    );
    let sources = [
        ("material.kn", "Table 3.2: 10000"),
        ("material.kt", "Table 3.2: 500"),
        ("material.cn", "Table 3.2: 8.97"),
        ("material.ct", "Table 3.2: 2.01"),
        ("material.friction", "Table 3.2: 0.75"),
        ("material.wall_friction", "Table 3.2: 0.5"),
        ("material.body_friction", "Table 3.2: 0.5"),
        ("walls.friction", "Table 3.2: 0.5"),
    ];
    k.extend(material_specs().into_iter().map(|mut s| {
        if s.key == "material.poisson" {
            // The schema kinds' Hertz law takes nu < 0.5 (an incompressible grain, nu = 0.5,
            // is a key-table kind's rubber).
            s.range = Range::open(-1.0, 0.5);
        }
        match sources.iter().find(|(key, _)| *key == s.key) {
            Some((_, source)) => s.source(source),
            None => s,
        }
    }));
    k.extend(crate::scenario::pairs::pair_specs());
    k
}

/// The material and integrator structs a key-table kind's parameters hold.
pub trait SharedParams {
    /// The grain material.
    fn material(&self) -> &MaterialParams;
    /// The grain material, to set.
    fn material_mut(&mut self) -> &mut MaterialParams;
    /// The time integration.
    fn integrator(&self) -> &IntegratorParams;
    /// The time integration, to set.
    fn integrator_mut(&mut self) -> &mut IntegratorParams;
}

/// [`SharedParams`] of a parameter struct whose fields are `material` and `integrator`.
macro_rules! shared_params {
    ($t:ty) => {
        impl $crate::scenario::kinds::shared::SharedParams for $t {
            fn material(&self) -> &regolith_testbeds::material::MaterialParams {
                &self.material
            }
            fn material_mut(&mut self) -> &mut regolith_testbeds::material::MaterialParams {
                &mut self.material
            }
            fn integrator(&self) -> &regolith_testbeds::material::IntegratorParams {
                &self.integrator
            }
            fn integrator_mut(&mut self) -> &mut regolith_testbeds::material::IntegratorParams {
                &mut self.integrator
            }
        }
    };
}

/// `dt` and `integrator` of a key-table kind; `dt_source` says where its default comes from.
pub fn time_step<P: TableKind + SharedParams>(dt_source: &'static str) -> Vec<Key<P>> {
    let specs = time_specs();
    vec![
        Field {
            key: "dt",
            doc: specs[0].meaning,
            get: |p: &P, _| Value::Float(p.integrator().dt),
            set: |p: &mut P, _, v| {
                p.integrator_mut().dt = num(v)?;
                Ok(())
            },
            computed: false,
        }
        .like(&specs[0])
        .source(dt_source),
        Field {
            key: "integrator",
            doc: specs[1].meaning,
            get: |p: &P, _| Value::String(p.integrator().kind.name().into()),
            set: |p: &mut P, _, v| {
                p.integrator_mut().kind = keyword::<IntegratorKind>(v)?;
                Ok(())
            },
            computed: false,
        }
        .like(&specs[1]),
    ]
}

/// A real-valued material key of [`MaterialParams`].
fn material_real<P: SharedParams>(
    key: &'static str,
    get: fn(&P, &'static str) -> Value,
    set: fn(&mut P, &'static str, &Value) -> Result<(), String>,
) -> Key<P> {
    let s = spec(key);
    Field {
        key,
        doc: s.meaning,
        get,
        set,
        computed: false,
    }
    .like(&s)
}

/// The law key `material.<name>` (any registered law's, [`Model::all_keys`]): its value in
/// [`MaterialParams::law`], its description from the registry.
fn law_key<P: SharedParams>(name: &str) -> Key<P> {
    material_real(
        crate::scenario::pairs::static_key(format!("material.{name}")),
        |p: &P, key| Value::Float(p.material().law_value(law_name(key))),
        |p: &mut P, key, v| {
            p.material_mut().law.set(law_name(key), num(v)?);
            Ok(())
        },
    )
}

/// The law's name of a `material.<name>` key.
fn law_name(key: &'static str) -> &'static str {
    key.strip_prefix("material.").unwrap_or(key)
}

/// Sets a real field of the material from a value.
macro_rules! set_material {
    ($($f:ident).+) => {
        |p: &mut P, _, v: &Value| {
            p.material_mut().$($f).+ = num(v)?;
            Ok(())
        }
    };
}

/// The material keys of a key-table kind: those of every such kind, then `extra` (any of
/// `material.body_friction`, `material.rolling_friction`) and `walls.friction`; `sources`
/// names where the kind's defaults come from, key by key.
pub fn material<P: TableKind + SharedParams>(
    extra: &[&str],
    sources: &[(&str, &'static str)],
) -> Vec<Key<P>> {
    let model = spec("material.model");
    let mut keys = vec![
        material_real(
            "material.density",
            |p: &P, _| Value::Float(p.material().density),
            set_material!(density),
        ),
        Field {
            key: "material.model",
            doc: model.meaning,
            get: |p: &P, _| Value::String(p.material().model.name().into()),
            set: |p: &mut P, _, v| {
                p.material_mut().model = keyword::<ContactModel>(v)?;
                Ok(())
            },
            computed: false,
        }
        .like(&model),
    ];
    keys.extend(Model::all_keys().into_iter().map(|k| law_key(k.name)));
    keys.extend([
        material_real(
            "material.restitution",
            |p: &P, _| Value::Float(p.material().restitution),
            set_material!(restitution),
        ),
        material_real(
            "material.friction",
            |p: &P, _| Value::Float(p.material().friction.grain),
            set_material!(friction.grain),
        ),
    ]);
    if extra.contains(&"material.body_friction") {
        keys.push(material_real(
            "material.body_friction",
            |p: &P, _| Value::Float(p.material().friction.body),
            set_material!(friction.body),
        ));
    }
    if extra.contains(&"material.rolling_friction") {
        keys.push(material_real(
            "material.rolling_friction",
            |p: &P, _| Value::Float(p.material().rolling_friction),
            set_material!(rolling_friction),
        ));
    }
    keys.push(material_real(
        "walls.friction",
        |p: &P, _| Value::Float(p.material().friction.wall),
        set_material!(friction.wall),
    ));
    for k in &mut keys {
        if let Some((_, source)) = sources.iter().find(|(key, _)| *key == k.field.key) {
            k.source = source;
        }
    }
    keys
}
