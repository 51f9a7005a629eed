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
