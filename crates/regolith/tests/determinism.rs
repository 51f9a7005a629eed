//! Determinism and neighbour-list verification: each test runs one `regolith::validate` case
//! group (the same checks `regolith validate` prints) and requires every check to pass.

fn assert_case(name: &str) {
    let checks = regolith::validate::run(Some(name)).expect("known case");
    assert!(!checks.is_empty(), "case {name} produced no checks");
    let mut failed = Vec::new();
    for c in &checks {
        println!(
            "{} {}: expected {:.6e}, measured {:.6e}, error {:.3e} (tolerance {:.1e}) - {}",
            if c.ok { "ok  " } else { "FAIL" },
            c.case,
            c.expected,
            c.measured,
            c.error,
            c.tolerance,
            c.note
        );
        if !c.ok {
            failed.push(c.case.clone());
        }
    }
    assert!(failed.is_empty(), "failed checks: {failed:?}");
}

#[test]
fn thread_count_does_not_change_a_bit() {
    assert_case("thread_determinism");
}

#[test]
fn neighbor_list_complete_and_keeps_history() {
    assert_case("neighbor_list");
}
