use super::*;

fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::builtin(name, &sets).unwrap()
}

fn opts(threads: usize) -> SessionOptions {
    SessionOptions {
        threads,
        name: "test".into(),
        ..Default::default()
    }
}

fn never() -> bool {
    false
}

/// Rows as bits: a value that is not defined yet (NaN, e.g. a rut depth before the wheel
/// moved) equals itself.
fn bits(rows: &[Vec<f64>]) -> Vec<Vec<u64>> {
    rows.iter()
        .map(|r| r.iter().map(|v| v.to_bits()).collect())
        .collect()
}

/// A history's columns, drive start and row bits.
fn same(h: &History) -> (Vec<String>, Option<u64>, Vec<Vec<u64>>) {
    (h.columns.clone(), h.drive_start, bits(&h.rows))
}

/// The whole run in one call.
fn whole(s: &Scenario, threads: usize) -> (History, Finished) {
    let mut run = Session::start(s, opts(threads)).unwrap();
    let f = run.run_to_end(&mut never).unwrap();
    (run.history(), f)
}

const BED: [&str; 2] = ["settle_time=0.02", "output.interval=0.002"];
const WHEEL: [&str; 3] = ["settle_time=0.03", "duration=0.06", "output.interval=0.005"];

#[test]
fn pausing_every_few_steps_changes_no_result() {
    for (name, sets) in [("bed", &BED[..]), ("wheel", &WHEEL[..])] {
        let s = scenario(name, sets);
        let (all, f_all) = whole(&s, 1);
        let mut run = Session::start(&s, opts(1)).unwrap();
        let mut pauses = 0;
        while run.finished().is_none() {
            let target = run.steps() + 37;
            run.run_to(target, &mut never).unwrap();
            if run.finished().is_none() {
                assert_eq!(run.steps(), target, "{name}: pauses where asked");
                pauses += 1;
            }
        }
        assert!(pauses > 3, "{name}: {pauses} pauses");
        assert!(all.rows.len() > 5, "{name}: {} rows", all.rows.len());
        assert_eq!(same(&run.history()), same(&all), "{name}: the same rows");
        let f = run.finished().unwrap().clone().unwrap();
        assert_eq!(f.summary["steps"], f_all.summary["steps"]);
        assert_eq!(f.summary["sim_time"], f_all.summary["sim_time"]);
    }
}

#[test]
fn a_session_gives_the_same_bits_at_one_and_two_threads() {
    let s = scenario("wheel", &WHEEL);
    let (one, _) = whole(&s, 1);
    let (two, _) = whole(&s, 2);
    assert_eq!(same(&one), same(&two));
}

#[test]
fn a_run_split_around_its_saved_state_continues_bit_identically() {
    for (name, sets) in [("bed", &BED[..]), ("wheel", &WHEEL[..])] {
        let s = scenario(name, sets);
        let total = whole(&s, 1).1.summary["steps"].as_u64().unwrap();
        let mut first = Session::start(&s, opts(1)).unwrap();
        first.run_to(total / 2, &mut never).unwrap();
        let state = first.state().unwrap_or_else(|e| panic!("{name}: {e}"));
        let at = (first.steps(), first.time());
        assert!(
            at.0 >= total / 2,
            "{name}: the state is at or after the pause"
        );
        let positions = |r: &mut Session| r.with_world(|w| (w.grains.x.clone(), w.steps)).unwrap();
        let here = positions(&mut first);
        first.run_to_end(&mut never).unwrap();
        let (all, _) = (first.history(), ());

        let mut second = Session::start(
            &s,
            SessionOptions {
                state: Some(state),
                ..opts(1)
            },
        )
        .unwrap();
        assert_eq!((second.steps(), second.time()), at, "{name}");
        assert_eq!(positions(&mut second), here, "{name}: the same world");
        second.run_to_end(&mut never).unwrap();
        let rest = second.history();
        let later: Vec<Vec<f64>> = all
            .rows
            .iter()
            .filter(|r| r[0] > at.1 + 1e-12)
            .cloned()
            .collect();
        assert!(!later.is_empty(), "{name}");
        let tail = &rest.rows[rest.rows.len() - later.len()..];
        assert_eq!(
            bits(tail),
            bits(&later),
            "{name}: the same rows after the state"
        );
    }
}

#[test]
fn a_state_of_another_scenario_is_refused_naming_the_key() {
    let s = scenario("bed", &BED);
    let mut run = Session::start(&s, opts(1)).unwrap();
    run.run_to(10, &mut never).unwrap();
    let state = run.state().unwrap();
    let other = scenario("bed", &["settle_time=0.02", "material.friction=0.2"]);
    let e = Session::start(
        &other,
        SessionOptions {
            state: Some(state),
            ..opts(1)
        },
    )
    .err()
    .unwrap();
    match e {
        SessionError::Input(m) => assert!(m.contains("friction"), "{m}"),
        e => panic!("{e:?}"),
    }
}

#[test]
fn a_torque_set_from_outside_wins_over_the_drive() {
    let s = scenario("wheel", &WHEEL);
    let omega_after = |torque: Option<f64>| {
        let mut run = Session::start(&s, opts(1)).unwrap();
        while run.history().drive_start.is_none() {
            let next = run.steps() + 10;
            run.run_to(next, &mut never).unwrap();
        }
        let wheel = run
            .with_world(|w| w.bodies.iter().position(|b| b.name == "wheel"))
            .unwrap()
            .unwrap();
        run.set_torque(wheel, torque);
        let next = run.steps() + 100;
        run.run_to(next, &mut never).unwrap();
        run.with_world(move |w| (w.bodies[wheel].applied_torque, w.bodies[wheel].omega))
            .unwrap()
    };
    let (driven, omega_driven) = omega_after(None);
    let (applied, omega_pushed) = omega_after(Some(5.0));
    assert_ne!(driven, 5.0);
    assert_eq!(applied, 5.0);
    assert!(
        omega_pushed > omega_driven + 0.1,
        "a counter-clockwise torque turns it that way: {omega_driven} -> {omega_pushed}"
    );
}

#[test]
fn set_points_of_the_wheel_drive_are_checked_and_taken() {
    let s = scenario("wheel", &WHEEL);
    let mut run = Session::start(&s, opts(1)).unwrap();
    let e = run.with_world(|w| w.set_point("omega", 1.0)).unwrap();
    assert!(e.unwrap_err().contains("no drive"), "settling has none");
    run.run_to(u64::MAX / 2, &mut || false).ok();
    // Runs to the end: the finished wheel bed keeps its world.
    let names = run.with_world(|w| w.set_points()).unwrap();
    assert_eq!(names, ["omega", "gain", "traction_load", "load"]);
    let bad = run.with_world(|w| w.set_point("gain", -1.0)).unwrap();
    assert!(bad.unwrap_err().contains("> 0"));
}

#[test]
fn an_interrupted_wait_pauses_after_the_current_step() {
    let s = scenario("bed", &["settle_time=5"]);
    let mut run = Session::start(&s, opts(1)).unwrap();
    let mut polls = 0;
    run.run_to(u64::MAX, &mut || {
        polls += 1;
        true
    })
    .unwrap();
    assert!(run.finished().is_none(), "paused, not finished");
    assert!(run.steps() > 0 && polls == 1);
}

#[test]
fn a_batch_gives_each_case_what_a_session_gives() {
    let cases: Vec<BatchCase> = ["0.3", "0.6"]
        .iter()
        .map(|mu| BatchCase {
            scenario: scenario("bed", &[BED[0], BED[1], &format!("material.friction={mu}")]),
            name: mu.to_string(),
        })
        .collect();
    let batch = run_batch(&cases, 2, 1);
    for (case, got) in cases.iter().zip(batch) {
        let (h, _) = got.unwrap();
        assert_eq!(h, whole(&case.scenario, 1).0, "{}", case.name);
    }
}

#[test]
fn a_session_writes_the_run_directory_of_the_cli() {
    let dir = std::env::temp_dir().join(format!("regolith-session-{}", std::process::id()));
    let out = dir.join("run");
    let s = scenario("bed", &BED);
    let mut run = Session::start(
        &s,
        SessionOptions {
            out: Some(out.clone()),
            ..opts(1)
        },
    )
    .unwrap();
    run.run_to(50, &mut never).unwrap();
    let f = run.run_to_end(&mut never).unwrap();
    assert_eq!(f.dir.as_deref(), Some(out.as_path()));
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), run.history().rows.len() + 1);
    assert!(out.join("scenario.toml").is_file() && out.join("summary.json").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The hexapod with velocity servos on its hips under `controller.kind = kind`, briefly.
fn velocity_hexapod(kind: &str) -> Scenario {
    let text = crate::scenario::builtin::text("hexapod").unwrap();
    let pd = r#"mode = "position", kp = 20.0, kd = 0.2,"#;
    assert_eq!(text.matches(pd).count(), 2, "the hexapod's PD hips");
    let text = text.replace(pd, r#"mode = "velocity","#);
    let sets: Vec<String> = [
        "settle_time=0.01",
        "duration=0.02",
        "output.interval=0.001",
        "controller.speed=6.0",
        "controller.direction=-1.0",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([format!("controller.kind=\"{kind}\"")])
    .collect();
    Scenario::from_toml(&text, "hexapod", &sets).unwrap()
}

#[test]
fn a_controller_reading_the_view_and_posting_set_points_is_the_built_in_gait() {
    let (own, _) = whole(&velocity_hexapod("constant"), 1);
    let mut run = Session::start(&velocity_hexapod("none"), opts(1)).unwrap();
    let bad = run.set_point("front_hip", f64::NAN).unwrap_err();
    assert!(bad.to_string().contains("finite"), "{bad}");
    // A kept target is there for the next question, and the last one set wins.
    run.set_point("front_hip", 1.25).unwrap();
    let now = run.with_world(|w| w.set_point_values()).unwrap();
    assert!(now.contains(&("front_hip", 1.25)), "{now:?}");
    run.set_point("front_hip", 2.5).unwrap();
    run.set_point("front_hip", 0.0).unwrap();
    let now = run.with_world(|w| w.set_point_values()).unwrap();
    assert!(
        now.contains(&("front_hip", 0.0)),
        "back at the start's: {now:?}"
    );
    let settle_end = 100;
    let mut posted = 0;
    while run.finished().is_none() {
        let view = run.view().expect("a paused run shows its world");
        assert!(view.body("chassis").is_some());
        let legs = ["front_hip", "rear_hip"];
        assert!(legs.iter().all(|l| view.joint_points.contains(l)));
        if run.steps() >= settle_end {
            for leg in legs {
                run.set_point(leg, -6.0).unwrap();
                posted += 1;
            }
        }
        let next = run.steps() + 10;
        run.run_to(next, &mut never).unwrap();
    }
    assert!(posted > 10 && own.rows.len() > 10, "{posted} set points");
    assert_eq!(same(&run.history()), same(&own), "the same rows to the bit");
    assert!(
        run.view().is_none(),
        "finished: the last pause's view is gone"
    );
}

#[test]
fn the_view_is_the_world_at_each_pause_and_after_each_call() {
    let s = scenario("wheel", &WHEEL);
    let mut run = Session::start(&s, opts(1)).unwrap();
    let bodies = |w: &mut World| w.bodies.iter().map(BodyView::of).collect::<Vec<_>>();
    for _ in 0..6 {
        let next = run.steps() + 97;
        run.run_to(next, &mut never).unwrap();
        let seen = run.view().unwrap().clone();
        assert_eq!(seen.bodies, run.with_world(bodies).unwrap());
        assert!(seen.joint_points.is_empty(), "{:?}", seen.joint_points);
    }
    run.with_world(|w| w.bodies[0].omega = 3.5).unwrap();
    assert_eq!(
        run.view().unwrap().bodies[0].omega,
        3.5,
        "a call's change shows"
    );
    // The drive's set points are not the joints': they wait for the drive's answer.
    while run.drive_start().is_none() {
        let next = run.steps() + 50;
        run.run_to(next, &mut never).unwrap();
    }
    let bad = run.set_point("gain", -1.0).unwrap_err();
    assert!(bad.to_string().contains("> 0"), "{bad}");
    assert!(run.set_point("no_such", 1.0).is_err());
    run.set_point("omega", 1.5).unwrap();
    let omega = run.with_world(|w| w.set_point_values()).unwrap();
    assert!(omega.contains(&("omega", 1.5)), "{omega:?}");
}
