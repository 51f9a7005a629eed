//! Reproducibility of the built-ins: a minimal file `scenario = "KIND"` is the built-in of its
//! kind, key for key and bit for bit (defaults computed from other keys included).

use regolith_io::scenario::{builtin, Kind, Scenario};

/// Built-ins that state their kind's defaults: those named after their kind. The `custom`
/// built-in is an example of parts (grains, walls, a bar), not the defaults of an empty custom
/// file; the rigs (`pendulum_experiment`, `wheel_experiment`) are variants of their kinds.
fn default_builtins() -> Vec<&'static str> {
    builtin::names()
        .into_iter()
        .filter(|n| *n != "custom" && Kind::from_name(n).is_some())
        .collect()
}

#[test]
fn a_minimal_file_of_each_kind_resolves_to_its_builtin() {
    let names = default_builtins();
    assert!(names.len() >= 5, "{names:?}");
    for name in names {
        let minimal = format!("scenario = \"{name}\"\n");
        let m = Scenario::from_toml(&minimal, "minimal.toml", &[]).unwrap();
        let b = Scenario::builtin(name, &[]).unwrap();
        assert_eq!(m.to_toml(), b.to_toml(), "{name}");
        assert_eq!(m, b, "{name}");
    }
}

#[test]
fn the_default_wheel_inertia_is_the_printed_one() {
    let inertia = |s: &Scenario| s.spec.wheel.as_ref().unwrap().inertia.unwrap();
    let m = Scenario::from_toml("scenario = \"wheel\"\n", "minimal.toml", &[]).unwrap();
    let printed = inertia(&Scenario::builtin("wheel", &[]).unwrap());
    assert_eq!(inertia(&m).to_bits(), printed.to_bits(), "{}", inertia(&m));
    assert_eq!(
        regolith_testbeds::wheel::WheelParams::default()
            .wheel
            .inertia(),
        printed
    );
}
