use super::*;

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
        if !s.kind.is_appendage() {
            assert_eq!(
                paths(text),
                paths(&resolved),
                "{name}: built-in text is not complete"
            );
        }
        let again = Scenario::from_toml(&resolved, "resolved", &[]).unwrap();
        if s.kind.is_appendage() {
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
            let ok = keys::TABLES
                .iter()
                .any(|(t, ks)| *t == table && ks.contains(&key.as_str()));
            assert!(ok, "{p} is not in keys::TABLES");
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
    let d = crate::wheel::WheelParams::default();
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
        ("wheel.lugs=-1", "wheel.lugs", ">= 0"),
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
