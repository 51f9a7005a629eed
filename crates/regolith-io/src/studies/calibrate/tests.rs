use super::plan::{Command, Plan};
use super::*;
use std::path::Path;

const PLAN: &str = r#"
base = "column"
seeds = [1, 2]
[set]
duration = 0.5
[[parameter]]
key = "material.friction"
min = 0.2
max = 0.8
[[parameter]]
key = "material.kn"
min = 1e5
max = 1e6
scale = "log"
[[target]]
summary = "runout_normalized"
value = 2.0
[method]
screening = 8
[stop]
budget = 200
"#;

fn plan(text: &str) -> Result<Plan, String> {
    Plan::from_toml(text, "cal.toml", Path::new("."), Command::Calibrate).map_err(|e| e.to_string())
}

fn fake_scores(plan: &Plan, g: &Generation) -> Vec<Vec<RunScore>> {
    // A smooth loss with its minimum at friction 0.5, kn 3e5, plus a seed-dependent offset.
    g.points
        .iter()
        .map(|v| {
            plan.seeds
                .iter()
                .map(|&s| RunScore {
                    loss: ((v[0] - 0.5) / 0.5).powi(2)
                        + (v[1] / 3e5).ln().powi(2)
                        + 1e-4 * s as f64,
                    violation: 0.0,
                })
                .collect()
        })
        .collect()
}

#[test]
fn a_calibration_finds_the_minimum_of_a_known_loss() {
    let p = plan(PLAN).unwrap();
    let mut st = State::new(&p, PLAN);
    while let Ok(g) = st.next(&p) {
        let s = fake_scores(&p, &g);
        st.tell(&p, g, &s);
    }
    let b = st.best().unwrap();
    assert!((b.values[0] - 0.5).abs() < 0.01, "{:?}", b.values);
    assert!((b.values[1] / 3e5 - 1.0).abs() < 0.02, "{:?}", b.values);
    assert!(st.runs <= 200);
    // The screening saw that kn's term (range of ln^2: 1.4) varies far more than friction's
    // (0.36).
    let sens = st.sensitivity.as_ref().unwrap();
    assert!(sens[1].1 > 0.5 && sens[1].1 > 3.0 * sens[0].1, "{sens:?}");
    // Both profiles rise far above the seed offsets.
    for pr in profile::profiles(&p, &st) {
        assert_eq!(pr.verdict, profile::Verdict::Identified, "{pr:?}");
    }
}

#[test]
fn a_saved_state_asks_for_the_same_generation() {
    let p = plan(PLAN).unwrap();
    let mut st = State::new(&p, PLAN);
    for _ in 0..3 {
        let g = st.next(&p).unwrap();
        let s = fake_scores(&p, &g);
        st.tell(&p, g, &s);
    }
    let text = serde_json::to_string(&st).unwrap();
    let back: State = serde_json::from_str(&text).unwrap();
    assert_eq!(back, st);
    assert_eq!(back.next(&p).unwrap(), st.next(&p).unwrap());
}

#[test]
fn a_one_seed_state_with_nan_noise_loads_again() {
    let text = PLAN.replace("seeds = [1, 2]", "seeds = [1]");
    let p = plan(&text).unwrap();
    let mut st = State::new(&p, &text);
    let g = st.next(&p).unwrap();
    let s = fake_scores(&p, &g);
    st.tell(&p, g, &s);
    assert!(st.history[0].noise.is_nan());
    let json = serde_json::to_string(&st).unwrap();
    let back: State = serde_json::from_str(&json).unwrap();
    assert!(back.history[0].noise.is_nan());
    assert_eq!(back.history_csv(&p), st.history_csv(&p));
    assert_eq!(back.next(&p).unwrap(), st.next(&p).unwrap());
}

#[test]
fn a_flat_parameter_is_reported_not_identifiable() {
    // The loss ignores kn; seed noise of 0.05.
    let p = plan(PLAN).unwrap();
    let mut st = State::new(&p, PLAN);
    while let Ok(g) = st.next(&p) {
        let s: Vec<Vec<RunScore>> = g
            .points
            .iter()
            .map(|v| {
                p.seeds
                    .iter()
                    .map(|&s| RunScore {
                        loss: ((v[0] - 0.5) / 0.5).powi(2) + 0.05 * (s as f64 - 1.5),
                        violation: 0.0,
                    })
                    .collect()
            })
            .collect();
        st.tell(&p, g, &s);
    }
    let pr = profile::profiles(&p, &st);
    assert_eq!(pr[0].verdict, profile::Verdict::Identified, "{:?}", pr[0]);
    assert_eq!(
        pr[1].verdict,
        profile::Verdict::NotIdentifiable,
        "{:?}",
        pr[1]
    );
}

#[test]
fn bad_plans_name_the_key() {
    let cases = [
        (
            PLAN.replace("material.friction", "material.fricton"),
            "did you mean `material.friction`",
        ),
        (
            PLAN.replace("max = 0.8", "max = 0.1"),
            "material.friction: min = 0.2 >= max = 0.1",
        ),
        (
            PLAN.replace("min = 1e5", "min = 0.0"),
            "material.kn: scale = \"log\"",
        ),
        (
            PLAN.replace("budget = 200", "budget = 0"),
            "stop.budget = 0",
        ),
        (
            PLAN.replace(
                "[[target]]\nsummary = \"runout_normalized\"\nvalue = 2.0\n",
                "",
            ),
            "target: empty target list",
        ),
    ];
    for (text, want) in cases {
        let e = plan(&text).unwrap_err();
        assert!(e.contains(want), "{e}\nwanted: {want}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}

#[test]
fn the_sweep_file_of_a_generation_parses() {
    let p = plan(PLAN).unwrap();
    let st = State::new(&p, PLAN);
    let g = st.next(&p).unwrap();
    let text = sweep_toml(&p, "column", &g.points);
    let spec = crate::sweep::SweepSpec::from_toml(&text, "gen.toml").unwrap();
    let cases = spec.cases().unwrap();
    assert_eq!(cases.len(), g.runs(&p));
    // Values survive the file exactly.
    let v = crate::sweep::value_number(&cases[2].values[0].1).unwrap();
    assert_eq!(v, g.points[1][0]);
}

const OPT: &str = r#"
base = "wheel"
[[parameter]]
key = "wheel.lugs"
min = 6
max = 24
integer = true
[[parameter]]
key = "wheel.lug_length"
min = 0.004
max = 0.02
[objective]
summary = "tractive_efficiency"
[[constraint]]
summary = "mean_sinkage"
max = 0.01
[stop]
budget = 400
"#;

#[test]
fn a_design_search_keeps_to_its_constraint_and_whole_numbers() {
    // Efficiency grows with lug length and count; sinkage too: the best feasible design sits
    // on the constraint, sinkage = 0.01, i.e. lugs * length = 0.2 (so the unconstrained
    // corner, 24 x 0.02, is infeasible).
    let p = Plan::from_toml(OPT, "opt.toml", Path::new("."), Command::Optimize).unwrap();
    let mut st = State::new(&p, OPT);
    let goal = p.goal.clone();
    while let Ok(g) = st.next(&p) {
        let s: Vec<Vec<RunScore>> = g
            .points
            .iter()
            .map(|v| {
                let mut m = serde_json::Map::new();
                let eff = v[0] * v[1] + 0.001 * v[1];
                m.insert("tractive_efficiency".into(), eff.into());
                m.insert("mean_sinkage".into(), (0.05 * v[0] * v[1]).into());
                vec![loss::score(&goal, &m, None).unwrap()]
            })
            .collect();
        st.tell(&p, g, &s);
    }
    let b = st.best().unwrap();
    assert_eq!(b.violation, 0.0);
    assert_eq!(b.values[0].fract(), 0.0, "{:?}", b.values);
    assert!(st.history.iter().all(|e| e.values[0].fract() == 0.0));
    let product = b.values[0] * b.values[1];
    assert!((product - 0.2).abs() < 0.005, "{:?}: {product}", b.values);
    // Some candidates were infeasible, and none of those is the best.
    assert!(st.history.iter().any(|e| e.violation > 0.0));
}

#[test]
fn the_shipped_studies_parse() {
    let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies");
    for (file, cmd) in [
        ("calibrate_column.toml", Command::Calibrate),
        ("calibrate_bed.toml", Command::Calibrate),
        ("lug_geometry_opt.toml", Command::Optimize),
    ] {
        let text = std::fs::read_to_string(studies.join(file)).unwrap();
        let p =
            Plan::from_toml(&text, file, &studies, cmd).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(p.stop.budget > 0);
    }
}
