use super::*;

fn spec(text: &str) -> SweepSpec {
    SweepSpec::from_toml(text, "t.toml").unwrap_or_else(|e| panic!("{e}"))
}

fn errors(text: &str) -> String {
    SweepSpec::from_toml(text, "t.toml")
        .and_then(|s| s.cases().map(|_| s))
        .expect_err("refused")
        .to_string()
}

#[test]
fn grid_keeps_file_order_and_first_key_varies_slowest() {
    let s = spec(
        "base = 'wheel'\n[vary]\n\"wheel.lug_length\" = [0.01, 0.015]\n\
         control.slip = [0.1, 0.2, 0.3]\n[set]\nduration = 3.0\nbed.length = 0.5\n",
    );
    assert_eq!(s.mode, Mode::Grid);
    let keys: Vec<&str> = s.vary.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(keys, ["wheel.lug_length", "control.slip"]);
    let c = s.cases().unwrap();
    assert_eq!(c.len(), 6);
    let names: Vec<&str> = c.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "lug_length=0.01_slip=0.1",
            "lug_length=0.01_slip=0.2",
            "lug_length=0.01_slip=0.3",
            "lug_length=0.015_slip=0.1",
            "lug_length=0.015_slip=0.2",
            "lug_length=0.015_slip=0.3",
        ]
    );
    assert_eq!(
        c[4].overrides(&s),
        [
            "duration=3.0",
            "bed.length=0.5",
            "wheel.lug_length=0.015",
            "control.slip=0.2"
        ]
    );
    assert_eq!(s.describe(), "grid of 2 x 3 = 6 cases");
    let one = spec("base = 'wheel'\n[vary]\n\"wheel.lug_width\" = [0.005, 0.01]\n");
    assert_eq!(one.describe(), "2 values of wheel.lug_width");
}

#[test]
fn zip_pairs_values_and_shared_last_parts_use_full_paths() {
    let s = spec(
        "base = 'wheel'\nmode = 'zip'\n[vary]\nwheel.radius = [0.08, 0.1]\n\
         bed.radius = [0.002, 0.003]\ncontrol.mode = ['slip', 'torque']\n",
    );
    let c = s.cases().unwrap();
    assert_eq!(c.len(), 2);
    assert_eq!(
        c[1].name, "wheel.radius=0.1_bed.radius=0.003_mode=torque",
        "{c:?}"
    );
    assert_eq!(c[1].overrides(&s)[2], "control.mode=\"torque\"");
}

#[test]
fn overrides_parse_back_to_the_same_values() {
    let s = spec("base = 'bed'\n[vary]\ndt = [1e-5, 0.0001]\nbed.seed = [1, 2]\n");
    for c in s.cases().unwrap() {
        for (o, (k, v)) in c.overrides(&s).iter().zip(&c.values) {
            let (k2, v2) = crate::scenario::keys::parse_set(o).unwrap();
            assert_eq!(&k2, k);
            assert_eq!(&v2, v);
        }
    }
}

#[test]
fn bad_sweep_files_name_the_key() {
    let e = errors("base = 'wheel'\n[vary]\n\"wheel.lug_lenght\" = [0.01]\n");
    assert!(e.contains("vary.wheel.lug_lenght"), "{e}");
    assert!(e.contains("did you mean `wheel.lug_length`"), "{e}");
    let e = errors("base = 'wheel'\n[vary]\nlug_length = [0.01]\n");
    assert!(e.contains("did you mean `wheel.lug_length`"), "{e}");
    let e = errors("base = 'wheel'\n[vary]\n\"wheel.lug_length\" = []\n");
    assert!(e.contains("empty value list"), "{e}");
    let e = errors("base = 'wheel'\n[vary]\n\"wheel.lug_length\" = 0.01\n");
    assert!(e.contains("expected a list"), "{e}");
    let e = errors(
        "base = 'wheel'\nmode = 'zip'\n[vary]\nwheel.lug_length = [0.01, 0.02]\n\
         control.slip = [0.1]\n",
    );
    assert!(e.contains("wheel.lug_length: 2, control.slip: 1"), "{e}");
    let e = errors("base = 'wheel'\nmode = 'cross'\n[vary]\ndt = [1e-4]\n");
    assert!(e.contains("mode") && e.contains("grid, zip"), "{e}");
    let e = errors("bsae = 'wheel'\n[vary]\ndt = [1e-4]\n");
    assert!(e.contains("did you mean `base`"), "{e}");
    assert!(e.contains("base: missing"), "{e}");
    let e = errors("base = 'wheel'\n");
    assert!(e.contains("vary: missing"), "{e}");
    let e = errors("base = 'wheel'\n[vary]\ndt = [1e-4, 1e-4]\n");
    assert!(e.contains("both `dt=0.0001`"), "{e}");
    let e = errors("base = 'wheel'\n[vary]\ndt = [1e-4]\n[set]\ndt = 1e-5\n");
    assert!(e.contains("set.dt: is also in [vary]"), "{e}");
    let e = errors("base = 'wheel'\n[vary]\ndt = [1e-4]\n[set]\nwheel.mas = 1\n");
    assert!(
        e.contains("set.wheel.mas") && e.contains("`wheel.mass`"),
        "{e}"
    );
    let e = errors("base = 'wheel'\n[vary\n");
    assert!(
        e.starts_with("t.toml: TOML syntax error at line 2, column ") && !e.contains('\n'),
        "{e}"
    );
    let e = errors("base = 'wheel'\n[vary]\ndt = [1e-4]\nmode = 'zip'\n");
    assert!(
        e.contains("vary.mode: `mode` is a key of the sweep file"),
        "{e}"
    );
}

#[test]
fn every_key_of_the_schema_is_accepted() {
    for p in scenario_key_paths() {
        check_key(&p).unwrap_or_else(|e| panic!("{p}: {e}"));
    }
    assert!(check_key("wheel").is_ok());
    assert!(check_key("wheel.lug_length.x").is_err());
    assert!(check_key("dt.x").is_err());
    assert!(check_key("").is_err());
}

#[test]
fn shards_split_cases_once_and_refuse_bad_slices() {
    let shards: Vec<Shard> = (1..=3)
        .map(|i| Shard::parse(&format!("{i}/3")).unwrap())
        .collect();
    for case in 0..10 {
        assert_eq!(shards.iter().filter(|s| s.contains(case)).count(), 1);
    }
    for bad in ["3/2", "0/2", "1/0", "1", "a/2", "1/b", "-1/2"] {
        let e = Shard::parse(bad).expect_err(bad);
        assert_eq!(e.key, "--shard");
        assert!(e.message.contains(bad), "{e}");
    }
    assert_eq!(Shard::parse(" 2/ 2").unwrap().to_string(), "2/2");
}
