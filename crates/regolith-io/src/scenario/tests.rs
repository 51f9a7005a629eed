use super::*;
use regolith_engine::contact::Model;

fn key_paths(v: &toml::Value, prefix: &str, out: &mut Vec<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                out.push(p.clone());
                key_paths(x, &p, out);
            }
        }
        toml::Value::Array(a) => {
            for x in a {
                if x.is_table() {
                    key_paths(x, &format!("{prefix}[]"), out);
                }
            }
        }
        _ => {}
    }
}

fn paths(text: &str) -> Vec<String> {
    let v: toml::Value = toml::from_str(text).unwrap();
    let mut out = Vec::new();
    key_paths(&v, "", &mut out);
    out.sort();
    out.dedup();
    out
}

#[test]
fn builtins_are_complete_and_round_trip() {
    for name in builtin::names() {
        let text = builtin::text(name).unwrap();
        let s = Scenario::builtin(name, &[]).unwrap_or_else(|e| panic!("{name}: {e}"));
        let resolved = s.to_toml();
        // Appendage kinds leave their computed keys commented (they follow the others).
        if !s.kind.has_key_table() {
            assert_eq!(
                paths(text),
                paths(&resolved),
                "{name}: built-in text is not complete"
            );
        }
        let again = Scenario::from_toml(&resolved, "resolved", &[]).unwrap();
        if s.kind.has_key_table() {
            // Computed defaults become explicit values: same run, same text.
            assert_eq!(again.to_toml(), resolved, "{name}");
        } else {
            assert_eq!(again, s, "{name}");
        }
        assert!(resolved.lines().nth(1).unwrap().starts_with("scenario = "));
        s.prepare().unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn every_resolved_key_is_in_the_schema() {
    let sets = vec![
        Scenario::builtin("bed", &[]).unwrap(),
        Scenario::builtin("custom", &[]).unwrap(),
        Scenario::from_toml("scenario = \"wheel\"\n", "t", &[]).unwrap(),
        Scenario::from_toml(
            "scenario = \"bed\"\n[material]\nrestitution = 0.5\n",
            "t",
            &[],
        )
        .unwrap(),
        Scenario::from_toml(
            "scenario = \"custom\"\n[[bodies]]\ncircles = [[0.0, 0.0, 0.01]]\nmotion = { vx = [[0.0, 1.0]] }\n",
            "t",
            &[],
        )
        .unwrap(),
    ];
    for s in sets {
        for p in paths(&s.to_toml()) {
            let (table, key) = match p.rsplit_once('.') {
                Some((t, k)) => (t.to_string(), k.to_string()),
                None => (String::new(), p.clone()),
            };
            let ok = keys::tables()
                .iter()
                .any(|(t, ks)| *t == table && ks.contains(&key.as_str()));
            assert!(ok, "{p} is not in keys::tables()");
        }
    }
}

fn err_of(text: &str, sets: &[&str]) -> String {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match Scenario::from_toml(text, "test.toml", &sets).and_then(|s| s.prepare().map(|_| s)) {
        Ok(_) => panic!("accepted: {text} {sets:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn errors_name_key_value_and_range() {
    let bed = "scenario = \"bed\"\n";
    let e = err_of(bed, &["bed.radius=-0.002"]);
    assert!(
        e.contains("bed.radius") && e.contains("-0.002") && e.contains("> 0"),
        "{e}"
    );
    let e = err_of(bed, &["material.restitution=1.5"]);
    assert!(
        e.contains("material.restitution") && e.contains("(0, 1]"),
        "{e}"
    );
    let e = err_of(
        "scenario = \"bed\"\n[material]\nrestitution = 0.5\ncn = 1.0\n",
        &[],
    );
    assert!(e.contains("material.cn"), "{e}");
    let e = err_of(bed, &["integrator=leapfrog"]);
    assert!(
        e.contains("integrator") && e.contains("velocity_verlet"),
        "{e}"
    );
    let e = err_of(bed, &["bed.packing=cubic"]);
    assert!(e.contains("bed.packing") && e.contains("hcp"), "{e}");
    let e = err_of(bed, &["material.model=hooke"]);
    assert!(
        e.contains("material.model") && e.contains("hertz_mindlin"),
        "{e}"
    );
    let e = err_of("scenario = \"wheels\"\n", &[]);
    assert!(e.contains("scenario") && e.contains("custom"), "{e}");
    let e = err_of(bed, &["material.friction=-1"]);
    assert!(e.contains("material.friction"), "{e}");
    let e = err_of(bed, &["dt=0.01"]);
    assert!(
        e.starts_with("dt = 0.01") && e.contains("stable time step"),
        "{e}"
    );
    let e = err_of(bed, &["bed.length=\"long\""]);
    assert!(e.contains("bed.length"), "{e}");
    let e = err_of("scenario = \"bed\"\ndt = [1.0\n", &[]);
    assert!(e.contains("line 2"), "{e}");
    let e = err_of("dt = 1e-4\n", &[]);
    assert!(e.starts_with("scenario:"), "{e}");
}

#[test]
fn custom_overlaps_are_refused() {
    let t = "scenario = \"custom\"\n[[grains]]\nx = 0.0\ny = 0.0\n[[grains]]\nx = 0.003\ny = 0.0\n";
    let e = err_of(t, &[]);
    assert!(e.contains("grains[1]") && e.contains("grains[0]"), "{e}");
    let t = "scenario = \"custom\"\n[[grains]]\nx = 0.0\ny = 0.001\n[[walls]]\nfrom = [-1.0, 0.0]\nto = [1.0, 0.0]\n";
    let e = err_of(t, &[]);
    assert!(e.contains("grains[0]") && e.contains("walls[0]"), "{e}");
    // Touching within the tolerance is fine.
    let t = "scenario = \"custom\"\n[[grains]]\nx = 0.0\ny = 0.002\n[[walls]]\nfrom = [-1.0, 0.0]\nto = [1.0, 0.0]\n";
    Scenario::from_toml(t, "t", &[]).unwrap().build().unwrap();
}

#[test]
fn restitution_and_hertz_build() {
    let s = Scenario::builtin(
        "bed",
        &[
            "material.restitution=0.5".into(),
            "material.model=hertz_mindlin".into(),
            "bed.radius=0.003".into(),
        ],
    );
    // An override replaces the keys it excludes (cn/ct, radius_min/max of the built-in).
    let s = s.unwrap();
    assert_eq!(s.spec.material.cn, None);
    assert_eq!(s.spec.bed.as_ref().unwrap().radius_max, Some(0.003));
    let s = Scenario::from_toml(
        "scenario = \"bed\"\n[material]\nrestitution = 0.5\nmodel = \"hertz_mindlin\"\n[bed]\nradius = 0.003\n",
        "t",
        &[],
    )
    .unwrap();
    assert_eq!(s.spec.bed.as_ref().unwrap().radius_min, Some(0.003));
    let again = Scenario::from_toml(&s.to_toml(), "t", &[]).unwrap();
    assert_eq!(again, s);
    assert!(matches!(s.material().model, Model::HertzMindlin(_)));
    s.build().unwrap();
}

#[test]
fn custom_bodies_resolve_mass_and_motion() {
    let t = r#"scenario = "custom"
[[bodies]]
circles = [[0.0, 0.0, 0.01], [0.02, 0.0, 0.01]]
motion = { vx = [[0.0, 0.1], [1.0, 0.2]], vy = "free" }
"#;
    let s = Scenario::from_toml(t, "t", &[]).unwrap();
    let b = &s.spec.bodies[0];
    assert!(b.mass.unwrap() > 0.0 && b.inertia.unwrap() > 0.0);
    assert_eq!(Scenario::from_toml(&s.to_toml(), "t", &[]).unwrap(), s);
    let w = s.build().unwrap().world;
    assert_eq!(w.bodies.len(), 1);
    assert!(matches!(w.bodies[0].motion[1], Dof::Free));
    let e = err_of(
        "scenario = \"custom\"\n[[bodies]]\ncircles = [[0.0, 0.0, 0.01]]\nmotion = { vx = \"slow\" }\n",
        &[],
    );
    assert!(e.contains("bodies[0].motion.vx"), "{e}");
}

#[test]
fn wheel_defaults_are_explicit_and_match_the_engine() {
    // The built-in text gives the engine's defaults (I_w = M_w R^2 / 2 written as 0.0025).
    let s = Scenario::from_toml(
        "scenario = \"wheel\"\n",
        "t",
        &["wheel.inertia=0.0025".into()],
    )
    .unwrap();
    let mut b = Scenario::builtin("wheel", &[]).unwrap();
    b.spec.output.frames = s.spec.output.frames;
    assert_eq!(s, b, "the built-in text is the resolved default");
    let p = s.wheel_params();
    let d = regolith_testbeds::wheel::WheelParams::default();
    assert_eq!(p.wheel.radius, d.wheel.radius);
    assert!((p.wheel.inertia() - d.wheel.inertia()).abs() < 1e-15);
    assert_eq!(p.control, d.control);
    assert_eq!(p.bed.length, d.bed.length);
    assert_eq!(p.duration, d.duration);
    assert_eq!(p.high_force, d.high_force);
    assert_eq!(p.material, d.material);
    let w = s.build_wheel().unwrap();
    assert_eq!(w.sim.world.material, d.contact_material());
    assert!((10_500..=11_000).contains(&w.sim.world.grain_count()));
}

#[test]
fn wheel_bad_input_names_the_key() {
    let wheel = "scenario = \"wheel\"\n";
    for (set, key, needle) in [
        ("wheel.lug_length=0", "wheel.lug_length", "> 0"),
        ("wheel.lug_width=-0.001", "wheel.lug_width", "> 0"),
        ("wheel.lugs=-1", "wheel.lugs", "must be in [0, 1000]"),
        ("wheel.radius=0.6", "wheel.radius", "bed.length"),
        ("control.slip=1.0", "control.slip", "[0, 1)"),
        ("control.slip=-0.1", "control.slip", "[0, 1)"),
        (
            "control.mode=cruise",
            "control.mode",
            "angular_velocity, slip, torque",
        ),
        ("filter.window=4", "filter.window", "odd"),
        ("filter.order=30", "filter.order", "smaller"),
        ("walls.kind=circles", "walls.kind", "segments"),
        ("walls.height=0.5", "walls.height", "not used"),
        ("bed.gap=0.01", "bed.gap", "not used"),
        (
            "material.body_friction=0.3",
            "material.body_friction",
            "wheel.friction",
        ),
        ("wheel.radus=0.1", "wheel.radus", "`radius`"),
    ] {
        let e = err_of(wheel, &[set]);
        assert!(e.contains(key) && e.contains(needle), "{set}: {e}");
    }
    let e = err_of("scenario = \"bed\"\n[wheel]\nradius = 0.1\n", &[]);
    assert!(e.contains("wheel") && e.contains("not used"), "{e}");
}

#[test]
fn box_walls_table_is_read() {
    let s = Scenario::from_toml(
        "scenario = \"bed\"\n[walls]\nfriction = 0.2\nheight = 0.3\n",
        "t",
        &[],
    )
    .unwrap();
    let w = s.spec.walls.as_ref().unwrap();
    assert_eq!((w.friction, w.height), (0.2, Some(0.3)));
    assert_eq!(s.material().friction.wall, 0.2);
}

#[test]
fn wheel_takes_the_scenario_material() {
    let s = Scenario::from_toml(
        "scenario = \"wheel\"\n[material]\nrestitution = 0.5\nmodel = \"hertz_mindlin\"\n",
        "t",
        &["wheel.friction=0.3".into()],
    )
    .unwrap();
    let w = s.build_wheel().unwrap();
    assert!(matches!(w.sim.world.material.model, Model::HertzMindlin(_)));
    assert_eq!(w.sim.world.material.friction.body, 0.3);
    assert_eq!(Scenario::from_toml(&s.to_toml(), "t", &[]).unwrap(), s);
}

/// The errors of a scenario as lines.
fn err_lines(text: &str, sets: &[&str]) -> Vec<String> {
    err_of(text, sets).lines().map(String::from).collect()
}

#[test]
fn tables_are_never_filled_from_arrays() {
    let bed = builtin::text("bed").unwrap();
    assert_eq!(
        err_lines(bed, &["bed=[1,2]"]),
        ["bed: expected a table of keys (length, depth, ...), found an array"]
    );
    assert_eq!(
        err_lines(bed, &["material=[3200.0]"]),
        ["material: expected a table of keys (density, model, ...), found an array"]
    );
    assert_eq!(
        err_lines(bed, &["output=[0.01,0.1]"]),
        ["output: expected a table of keys (interval, frames, ...), found an array"]
    );
    let e = err_lines("scenario = \"bed\"\nbed = [0.3, 0.05]\n", &[]);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].starts_with("bed: expected a table"), "{e:?}");
    let e = err_lines("scenario = \"bed\"\n[[bed]]\nlength = 0.3\n", &[]);
    assert!(e[0].ends_with("found an array of tables"), "{e:?}");
}

#[test]
fn type_errors_are_one_line_with_the_user_path() {
    let custom = "scenario = \"custom\"\n";
    for (text, want) in [
        (
            "walls = [0.5]\n",
            "walls[0]: expected a table of keys (from, to, remove_at), found the number 0.5",
        ),
        (
            "[[walls]]\nfrom = [0.0, 0.0]\nto = 0.5\n",
            "walls[0].to: expected an array of 2 numbers, found the number 0.5",
        ),
        (
            "[[grains]]\nx = 0.0\ny = 0.0\n[[grains]]\nx = \"a\"\ny = 0.1\n",
            "grains[1].x: expected a number, found a string \"a\"",
        ),
        (
            "[[bodies]]\ncircles = 1\n",
            "bodies[0].circles: expected an array, found the number 1",
        ),
        (
            "[[grains]]\ny = 0.1\n",
            "grains[0]: missing key `x` (required)",
        ),
    ] {
        assert_eq!(err_lines(&format!("{custom}{text}"), &[]), [want], "{text}");
    }
    let bed = "scenario = \"bed\"\n";
    assert_eq!(
        err_lines(bed, &["bed.seed=-1"]),
        ["bed.seed: expected a whole number >= 0, found the number -1"]
    );
    assert_eq!(
        err_lines(bed, &["output.render=1"]),
        ["output.render: expected true or false, found the number 1"]
    );
    let e = err_lines(bed, &["walls=1"]);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        !e[0].contains("struct") && !e[0].contains("BoxWalls"),
        "{e:?}"
    );
    // A syntax error is one line too, with its line and column.
    assert_eq!(
        err_lines("scenario = \"bed\"\n[bed]\nlength = [1\n", &[]),
        ["test.toml: TOML syntax error at line 3, column 12: invalid array; expected `]`"]
    );
}

#[test]
fn one_cause_gives_one_error() {
    let bed = builtin::text("bed").unwrap();
    assert_eq!(
        err_lines(bed, &["bed.length=0"]),
        ["bed.length = 0: must be > 0 m (allowed: (0, inf))"]
    );
    assert_eq!(
        err_lines("scenario = \"bed\"\n", &["bed.radius=-0.002"]),
        ["bed.radius = -0.002: must be > 0 m (allowed: (0, inf))"]
    );
    let custom = builtin::text("custom").unwrap();
    assert_eq!(
        err_lines(custom, &["material.wall_friction=-0.5"]),
        ["material.wall_friction = -0.5: must be >= 0 (allowed: [0, inf))"]
    );
    // One huge grain overlaps everything: a few lines and a count.
    let big = custom.replacen("radius = 0.002", "radius = 10.0", 1);
    let e = err_lines(&big, &[]);
    assert_eq!(e.len(), 4, "{e:?}");
    assert_eq!(e[3], "... and 4 more overlaps");
}

#[test]
fn unknown_keys_in_a_table_point_to_the_top_level() {
    let bed = format!("{}gravity = [0.0, -9.81]\n", builtin::text("bed").unwrap());
    assert_eq!(
        err_lines(&bed, &[]),
        [
            "photoelastic.gravity: unknown key in [photoelastic] (valid: fsigma, stress_optic, \
             wavelength, field, colour, px_per_m, px_per_radius, supersample, blur, vignetting, \
             noise, seed, light, background, contact_width, view); gravity is a top-level key: \
             put it above the first [table] header"
        ]
    );
    // A close spelling in the same table is still suggested.
    let e = err_of("scenario = \"bed\"\n[walls]\nhieght = 0.1\n", &[]);
    assert!(e.contains("did you mean `height`?"), "{e}");
}

#[test]
fn conflicting_sets_are_refused_but_may_override_the_file() {
    let bed = builtin::text("bed").unwrap();
    assert_eq!(
        err_lines(bed, &["bed.radius=0.003", "bed.radius_min=0.001"]),
        [
            "bed.radius_min: --set bed.radius_min=0.001 conflicts with --set bed.radius=0.003: \
          bed.radius_min and bed.radius cannot be given together; give one or the other"
        ]
    );
    let e = err_of(bed, &["material.restitution=0.5", "material.cn=3"]);
    assert!(
        e.contains("material.cn=3") && e.contains("material.restitution=0.5"),
        "{e}"
    );
    // Over the file's radius_min/radius_max and cn/ct, one --set each still works.
    let s = Scenario::builtin(
        "bed",
        &["bed.radius=0.003".into(), "material.restitution=0.5".into()],
    )
    .unwrap();
    assert_eq!(s.spec.bed.as_ref().unwrap().radius_min, Some(0.003));
    assert_eq!(s.spec.material.cn, None);
}

#[test]
fn sub_dt_output_intervals_warn() {
    let s = Scenario::builtin(
        "bed",
        &[
            "output.interval=1e-5".into(),
            "output.frames=5e-5".into(),
            "settle_time=0.001".into(),
        ],
    )
    .unwrap();
    let w = s.build().unwrap().warnings;
    assert!(
        w.iter()
            .any(|w| w.starts_with("output.interval = 0.00001 s is shorter than dt")),
        "{w:?}"
    );
    assert!(
        w.iter().any(|w| w.starts_with("output.frames = 0.00005 s")),
        "{w:?}"
    );
    let s = Scenario::builtin("bed", &[]).unwrap();
    assert!(s.build().unwrap().warnings.is_empty());
    // Unitless ranges have no double space.
    let e = err_of("scenario = \"bed\"\n", &["material.friction=-1"]);
    assert!(e.contains("must be >= 0 (allowed"), "{e}");
}

#[test]
fn unknown_keys_read_alike_in_every_kind() {
    // The table kinds (pendulum, projectile, column) word it as the others do.
    let e = err_of("scenario = \"pendulum\"\n[pendulum]\nomgea = 2.0\n", &[]);
    assert_eq!(
        e,
        "pendulum.omgea: unknown key in [pendulum]; did you mean `pendulum.omega`?"
    );
    let e = err_of("scenario = \"wheel\"\n[wheel]\nradious = 0.05\n", &[]);
    assert!(
        e.starts_with("wheel.radious: unknown key in [wheel]; did you mean"),
        "{e}"
    );
    let e = err_of("scenario = \"column\"\nzzzzzz = 1\n", &[]);
    assert!(
        e.starts_with("zzzzzz: unknown top-level key (valid: "),
        "{e}"
    );
}

#[test]
fn pair_tables_reach_the_material_and_round_trip() {
    use regolith_engine::contact::pairs::{GRAIN_WALL, SMALL_LARGE};
    use regolith_engine::contact::SizeClasses;
    let text = "scenario = \"bed\"\n[material]\nrestitution = 0.8\n\
                [material.pair.grain_wall]\nrestitution = 0.3\nfriction = 0.2\n\
                [material.pair.\"small-large\"]\nkn = 2e4\n[material.pair]\nsplit_radius = 0.0025\n";
    let s = Scenario::from_toml(text, "t", &[]).unwrap();
    let pairs = s.material().pairs.expect("a pair table");
    assert_eq!(pairs.friction[GRAIN_WALL as usize], 0.2);
    assert_eq!(pairs.sizes, SizeClasses::At(0.0025));
    let Model::Linear(sl) = pairs.laws[SMALL_LARGE as usize] else {
        panic!("linear")
    };
    assert_eq!(sl.kn, 2e4);
    let again = Scenario::from_toml(&s.to_toml(), "t", &[]).unwrap();
    assert_eq!(again, s);
    // Without tables, nothing changes: no per-pair table at all.
    let plain = Scenario::from_toml("scenario = \"bed\"\n", "t", &[]).unwrap();
    assert!(plain.material().pairs.is_none());
    // A key-table kind carries them as well, and writes them back.
    let p = Scenario::from_toml(
        "scenario = \"pendulum\"\n",
        "t",
        &["material.pair.grain_body.friction=0.1".into()],
    )
    .unwrap();
    assert!(p
        .to_toml()
        .contains("[material.pair.\"grain_body\"]\nfriction = 0.1"));
    let again = Scenario::from_toml(&p.to_toml(), "t", &[]).unwrap();
    assert_eq!(again.to_toml(), p.to_toml());
}
