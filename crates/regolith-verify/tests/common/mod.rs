//! Shared by the verification tests: run one `regolith_verify::validate` case group (the same checks
//! `regolith validate` prints) and require every check to pass.

/// Runs case group `name`, prints its table and fails on any failed check.
pub fn assert_case(name: &str) {
    let checks = regolith_verify::validate::run(Some(name)).expect("known case");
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
