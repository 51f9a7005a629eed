//! Physics verification against theory: each test runs one `regolith_verify::validate` case group
//! (the same checks `regolith validate` prints) and requires every check to pass.

mod common;
use common::assert_case;

#[test]
fn restitution_and_contact_duration() {
    assert_case("restitution");
}

#[test]
fn momentum_conservation() {
    assert_case("momentum");
}

#[test]
fn incline_rolling_and_sliding() {
    assert_case("incline");
}

#[test]
fn incline_clump_sticks_and_slides() {
    assert_case("incline_clump");
}

#[test]
fn energy_conservation() {
    assert_case("energy");
}

#[test]
fn integrator_order_of_accuracy() {
    assert_case("integrator_order");
}

#[test]
fn rolling_resistance() {
    assert_case("rolling_resistance");
}

#[test]
fn hertz_collision_duration() {
    assert_case("hertz");
}

#[test]
fn settled_bed_rests_and_loads_floor() {
    assert_case("settled_bed");
}

#[test]
fn case_names_are_unique_and_unknown_names_refused() {
    let names = regolith_verify::validate::case_names();
    let mut sorted = names.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), names.len());
    assert!(names.len() >= 10);
    assert!(regolith_verify::validate::run(Some("no_such_case")).is_none());
}

#[test]
fn stable_time_step_estimate_is_safe_and_tight() {
    assert_case("stable_dt");
}
