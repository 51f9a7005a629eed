//! Determinism and neighbour-list verification: each test runs one `regolith_verify::validate` case
//! group (the same checks `regolith validate` prints) and requires every check to pass.

mod common;
use common::assert_case;

#[test]
fn thread_count_does_not_change_a_bit() {
    assert_case("thread_determinism");
}

#[test]
fn neighbor_list_complete_and_keeps_history() {
    assert_case("neighbor_list");
}
