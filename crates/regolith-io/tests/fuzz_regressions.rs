//! Inputs that made the scenario or sweep-file parser panic or run away (found by `fuzz/`,
//! targets `scenario` and `sweep`, or by reading the code the targets cover): each returns
//! an error now.

use regolith_io::sweep::{SweepSpec, MAX_CASES};

/// A sweep file with `keys` varied over `values` values each (`base = "bed"`, grid).
fn grid(keys: &[&str], values: usize) -> String {
    let list: Vec<String> = (1..=values).map(|v| v.to_string()).collect();
    let mut text = String::from("base = \"bed\"\n[vary]\n");
    for k in keys {
        text.push_str(&format!("\"{k}\" = [{}]\n", list.join(", ")));
    }
    text
}

const KEYS: [&str; 7] = [
    "bed.seed",
    "duration",
    "settle_time",
    "material.friction",
    "dt",
    "bed.gap",
    "material.kn",
];

/// A 600-byte file asked for 30^6 = 729 million cases: `regolith sweep --list` ran out of
/// memory and time planning them. Refused before any case is made.
#[test]
fn a_sweep_with_too_many_cases_is_refused() {
    let e = SweepSpec::from_toml(&grid(&KEYS[..6], 30), "big.toml").unwrap_err();
    assert_eq!(e.0.len(), 1, "{e}");
    assert_eq!(e.0[0].key, "vary");
    assert_eq!(
        e.0[0].message,
        format!(
            "the plan has 729000000 cases; at most {MAX_CASES} are allowed: split the study \
             into smaller sweep files"
        )
    );
}

/// 600^7 cases overflow usize (`describe` multiplied the list lengths in usize).
#[test]
fn a_case_count_beyond_usize_is_refused() {
    let e = SweepSpec::from_toml(&grid(&KEYS, 600), "huge.toml").unwrap_err();
    assert!(
        e.0[0]
            .message
            .starts_with("the plan has 27993600000000000000 cases"),
        "{e}"
    );
}

/// The largest plan allowed is planned in full (and quickly: repeated names are found with a
/// hash map, not by comparing every pair).
#[test]
fn the_largest_allowed_plan_is_made() {
    let n = (MAX_CASES as f64).sqrt() as usize;
    let spec = SweepSpec::from_toml(&grid(&KEYS[..2], n), "ok.toml").unwrap();
    assert_eq!(spec.cases().unwrap().len(), n * n);
}

/// The plan of the calibration states below and a state made from it (`fuzz/seeds/state/`).
fn calibration(
    state: &str,
) -> (
    regolith_io::calibrate::plan::Plan,
    regolith_io::calibrate::State,
) {
    use regolith_io::calibrate::plan::{Command, Plan};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_inputs/state");
    let text = std::fs::read_to_string(dir.join("plan.toml")).unwrap();
    let plan = Plan::from_toml(&text, "plan.toml", &dir, Command::Calibrate).unwrap();
    let state = std::fs::read_to_string(dir.join(state)).unwrap();
    (plan, serde_json::from_str(&state).unwrap())
}

/// A `state.json` whose CMA-ES dimension (`cma.n = 4`) is not its vectors' (2): resuming
/// the calibration indexed past them in the eigendecomposition and panicked (target `state`).
/// The check a resume makes first refuses it, naming the field.
#[test]
fn a_calibration_state_of_the_wrong_dimension_is_refused() {
    let (plan, state) = calibration("cma-dimension.json");
    let e = state.check(&plan).unwrap_err();
    assert!(e.contains("cma.n = 4") && e.contains("2 parameters"), "{e}");
    // The same state with its dimension consistent goes on.
    let (plan, good) = calibration("good.json");
    good.check(&plan).unwrap();
    // (Its next generation would pass the budget: the stop rule says so, as it did.)
    let stop = good.next(&plan).err().unwrap_or_default();
    assert!(
        stop.starts_with("budget: generation 4 needs 8 runs"),
        "{stop}"
    );
    let mut bad = good.clone();
    bad.cma.as_mut().unwrap().lambda = 1 << 40;
    assert!(bad.check(&plan).unwrap_err().contains("cma.lambda"));
    let mut bad = good.clone();
    bad.history[0].unit.pop();
    assert!(bad.check(&plan).unwrap_err().contains("history[0]"));
    let mut bad = good;
    bad.cma.as_mut().unwrap().sigma = f64::NAN;
    assert!(bad.check(&plan).unwrap_err().contains("not finite"));
}

/// Found by fuzz/ (target `robot`): the `wheel_leg` robot with a chassis of 5.3 m rather than
/// 0.3 m took 11 s in the target, because the check of each link's lining measured every point
/// of its outline against every circle (time growing with the square of the link's length: a
/// 40 m link took about a minute before its refusal). The check now looks at the circles near
/// each point; the oversized robot is refused at once, naming `robot.x`.
#[test]
fn a_robot_with_a_very_long_link_is_refused_at_once() {
    use regolith_io::scenario::Scenario;
    let base = Scenario::builtin("wheel_leg", &[]).unwrap().to_toml();
    let long = base.replacen("length = 0.3", "length = 40.0", 1);
    assert_ne!(long, base, "the chassis' length is in the resolved file");
    let start = std::time::Instant::now();
    let e = Scenario::from_toml(&long, "long.toml", &[]).unwrap_err();
    let took = start.elapsed().as_secs_f64();
    assert!(e.to_string().contains("links[0].shape"), "{e}");
    assert!(e.to_string().contains("no longer than the bed"), "{e}");
    assert!(took < 10.0, "refused in {took:.1} s");
    // A C-leg of 20 m (the fuzzer's slow input: its lining took seconds) is refused before
    // it is lined with circles.
    let base = Scenario::builtin("hexapod", &[]).unwrap().to_toml();
    let huge = base.replacen("radius = 0.03,", "radius = 20.0,", 1);
    assert_ne!(huge, base, "the front leg's radius is in the resolved file");
    let e = Scenario::from_toml(&huge, "huge.toml", &[]).unwrap_err();
    assert!(e.to_string().contains("links[1].shape"), "{e}");
    assert!(e.to_string().contains("no longer than the bed"), "{e}");
}
