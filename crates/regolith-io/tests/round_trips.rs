//! Property tests of the readers' round trips: what regolith writes, it reads back as the same
//! values (checkpoints, saved states, a calibration's `state.json`, experiment series).

use proptest::prelude::*;
use regolith_io::checkpoint::{Checkpoint, SavedState};
use regolith_io::experiment::series::Series;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_checkpoint_reads_back_as_written(
        scenario in ".{0,200}",
        name in "[a-z0-9_-]{0,20}",
        bed in proptest::collection::vec(any::<u8>(), 0..512),
        outputs in proptest::collection::vec(any::<u8>(), 0..256),
    ) {
        let c = Checkpoint { scenario, name, bed, outputs };
        prop_assert_eq!(Checkpoint::decode(&c.encode()).unwrap(), c);
    }

    #[test]
    fn a_saved_state_reads_back_as_written(
        scenario in ".{0,200}",
        label in "(settled|end|time)",
        time in -1e9f64..1e9,
        bed in proptest::collection::vec(any::<u8>(), 0..512),
    ) {
        let s = SavedState { scenario, label, time, bed };
        let back = SavedState::decode(&s.encode()).unwrap();
        prop_assert_eq!(back.time.to_bits(), s.time.to_bits());
        prop_assert_eq!(back, s);
    }

    #[test]
    fn a_saved_state_with_a_non_finite_time_is_refused(
        time in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
    ) {
        let s = SavedState { scenario: String::new(), label: "time".into(), time, bed: vec![] };
        let e = SavedState::decode(&s.encode()).unwrap_err();
        prop_assert!(e.0.contains("time"), "{}", e.0);
    }

    #[test]
    fn a_series_reads_back_from_its_csv_bit_for_bit(
        steps in proptest::collection::vec(1e-9f64..10.0, 2..40),
        start in -1e3f64..1e3,
        values in proptest::collection::vec(-1e300f64..1e300, 40),
    ) {
        let mut t = Vec::with_capacity(steps.len());
        let mut now = start;
        for dt in &steps {
            now += dt;
            t.push(now);
        }
        prop_assume!(t.windows(2).all(|w| w[1] > w[0]));
        let n = t.len();
        let mut s = Series::default();
        s.push("t", t);
        s.push("torque", values[..n].to_vec());
        let back = Series::parse("round.csv", &s.to_csv()).unwrap();
        prop_assert_eq!(&back.columns, &s.columns);
        for (a, b) in back.data.iter().zip(&s.data) {
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            prop_assert_eq!(bits(a), bits(b));
        }
    }
}
