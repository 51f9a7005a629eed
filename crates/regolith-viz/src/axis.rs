//! The one axis routine of every plot (the time-series PNGs of [`crate::plot`] and the sweep
//! SVGs of [`crate::sweep_plot`]): the range of the data, widened when it has no width and
//! padded, round ticks of 1, 2 or 5 times a power of ten, and their labels.

/// An axis: its range, its ticks and their labels.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Lower end of the drawn range.
    pub lo: f64,
    /// Upper end of the drawn range (> `lo`).
    pub hi: f64,
    /// Distance between ticks.
    pub step: f64,
    /// Tick positions, in `[lo, hi]`, increasing.
    pub ticks: Vec<f64>,
    /// One label per tick ([`tick_labels`]).
    pub labels: Vec<String>,
}

/// Clamps to the finite numbers (an axis near `f64::MAX` stays drawable).
fn finite(v: f64) -> f64 {
    v.clamp(-f64::MAX, f64::MAX)
}

impl Axis {
    /// The axis of data spanning `[lo, hi]` (either order): widened when it has no width
    /// ([`widen`]), then padded by `pad` times its span at both ends, with ticks about `n`
    /// steps apart ([`ticks`]). A non-finite end gives the axis of [0, 1].
    pub fn new(lo: f64, hi: f64, pad: f64, n: usize) -> Axis {
        let (lo, hi) = if lo.is_finite() && hi.is_finite() {
            (lo.min(hi), lo.max(hi))
        } else {
            (0.0, 1.0)
        };
        let (lo, hi) = widen(lo, hi);
        // pad * (hi - lo) without overflowing when the ends are near +-f64::MAX.
        let p = pad * hi - pad * lo;
        let (lo, hi) = (finite(lo - p), finite(hi + p));
        let (ticks, step) = ticks(lo, hi, n);
        let labels = tick_labels(&ticks, step);
        Axis {
            lo,
            hi,
            step,
            ticks,
            labels,
        }
    }

    /// The axis of the finite `values` ([`Axis::new`] of their range); of [0, 1], unpadded,
    /// when none is finite.
    pub fn of(values: impl IntoIterator<Item = f64>, pad: f64, n: usize) -> Axis {
        match data_range(values) {
            Some((lo, hi)) => Axis::new(lo, hi, pad, n),
            None => Axis::new(0.0, 1.0, 0.0, n),
        }
    }

    /// The axis of categories named `names` at 0, 1, 2, ...: a tick per category labelled
    /// with its name, half a step of room either side.
    pub fn categories(names: &[String]) -> Axis {
        Axis {
            lo: -0.5,
            hi: names.len().max(1) as f64 - 0.5,
            step: 1.0,
            ticks: (0..names.len()).map(|k| k as f64).collect(),
            labels: names.to_vec(),
        }
    }

    /// Where `v` lies on the axis: 0 at `lo`, 1 at `hi`.
    pub fn fraction(&self, v: f64) -> f64 {
        // Halved so that neither difference overflows on an axis near +-f64::MAX.
        (0.5 * v - 0.5 * self.lo) / (0.5 * self.hi - 0.5 * self.lo)
    }

    /// The ticks with their labels.
    pub fn labelled(&self) -> impl Iterator<Item = (f64, &str)> {
        self.ticks
            .iter()
            .copied()
            .zip(self.labels.iter().map(String::as_str))
    }
}

/// Smallest and largest of the finite `values`; `None` when none is finite.
pub fn data_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |r, v| match r {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A range without width (up to 1e-12 of its magnitude, i.e. rounding noise) widened by 10 %
/// of its value each way, or by 1 each way at 0; any other range as it is.
pub fn widen(lo: f64, hi: f64) -> (f64, f64) {
    if hi - lo > 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        return (lo, hi);
    }
    let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
    (finite(lo - d), finite(hi + d))
}

/// Tick positions in `[lo, hi]` (up to rounding; either order) about `n` steps apart: the step is the least of
/// 1, 2, 5 or 10 times a power of ten that is at least `(hi - lo) / n`, and the ticks are its
/// multiples. Returns the ticks (increasing) and the step. A range without width gives one
/// tick at it and a step of its power of ten (1 at 0); a non-finite end gives no tick.
pub fn ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (Vec::new(), 1.0);
    }
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let n = n.max(1) as f64;
    // (hi - lo) / n without overflowing when the ends are near +-f64::MAX.
    let raw = hi / n - lo / n;
    let p = 10f64.powf(raw.log10().floor());
    if !(raw > 0.0 && p.is_normal()) {
        let step = if lo == 0.0 {
            1.0
        } else {
            10f64.powf(lo.abs().log10().floor())
        };
        return (vec![lo], step);
    }
    // Rounding (1e-9 of a step) neither picks a coarser step than the rule's nor drops a
    // tick at an end of the range.
    const EPS: f64 = 1e-9;
    let step = [1.0, 2.0, 5.0]
        .iter()
        .map(|m| m * p)
        .find(|&s| s >= raw * (1.0 - EPS))
        .unwrap_or(10.0 * p);
    let first = (lo / step - EPS).ceil() as i64;
    let last = (hi / step + EPS).floor() as i64;
    let t = (first..=last).map(|k| k as f64 * step).collect();
    (t, step)
}

/// Labels of `ticks` `step` apart, decided for the axis as a whole: fixed-point with as many
/// decimals as the step needs when the largest tick (or the step) is within [1e-3, 1e5),
/// else scientific (`2.5e-5`) on every tick, with as many mantissa decimals (at least one) as
/// tell neighbouring ticks apart. A tick at 0 reads `0`.
pub fn tick_labels(ticks: &[f64], step: f64) -> Vec<String> {
    let step = step.abs();
    let mag = ticks.iter().fold(step, |m, v| m.max(v.abs()));
    let exp10 = |v: f64| v.abs().log10().floor();
    let fixed = (1e-3..1e5).contains(&mag);
    ticks
        .iter()
        .map(|&v| {
            if v == 0.0 {
                "0".to_string()
            } else if fixed {
                let d = (-exp10(step)).max(0.0) as usize;
                format!("{v:.d$}")
            } else {
                let d = (exp10(v) - exp10(step)).clamp(1.0, 16.0) as usize;
                format!("{v:.d$e}")
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len()
            && a.iter().zip(b).all(|(x, y)| {
                let tol = 1e-12 * x.abs().max(y.abs()).max(1e-300);
                (x - y).abs() <= tol
            })
    }

    #[test]
    fn ticks_are_one_two_five_times_a_power_of_ten() {
        let (t, s) = ticks(0.0, 0.93, 5);
        assert!((s - 0.2).abs() < 1e-15, "{s}");
        assert!(close(&t, &[0.0, 0.2, 0.4, 0.6, 0.8]), "{t:?}");
        assert_eq!(tick_labels(&t, s), ["0", "0.2", "0.4", "0.6", "0.8"]);

        let (t, s) = ticks(0.0, 4.5, 6);
        assert_eq!((t.clone(), s), (vec![0.0, 1.0, 2.0, 3.0, 4.0], 1.0));
        assert_eq!(tick_labels(&t, s), ["0", "1", "2", "3", "4"]);

        let (t, s) = ticks(2.0, 13.0, 6);
        assert_eq!((t, s), (vec![2.0, 4.0, 6.0, 8.0, 10.0, 12.0], 2.0));

        // A span of exactly n steps: that step (not the next), with ticks at both ends, also
        // where the division rounds the wrong way (0.3 / 0.1 = 2.9999999999999996).
        let (t, s) = ticks(0.0, 5.0, 5);
        assert_eq!((t.len(), s), (6, 1.0));
        let (t, s) = ticks(0.0, 0.3, 3);
        assert!(
            close(&t, &[0.0, 0.1, 0.2, 0.3]) && (s - 0.1).abs() < 1e-17,
            "{t:?} {s}"
        );
        let (t, s) = ticks(0.0, 2.0e-5, 4);
        assert!((s - 5e-6).abs() < 1e-20 && t.len() == 5, "{t:?} {s}");

        // Reversed ends give the same ticks.
        assert_eq!(ticks(0.93, 0.0, 5), ticks(0.0, 0.93, 5));
    }

    #[test]
    fn negative_ranges_tick_through_zero_and_every_tick_lies_in_range() {
        let (t, s) = ticks(-0.013, 0.021, 5);
        assert!((s - 0.01).abs() < 1e-15, "{s}");
        assert!(close(&t, &[-0.01, 0.0, 0.01, 0.02]), "{t:?}");
        assert_eq!(tick_labels(&t, s), ["-0.01", "0", "0.01", "0.02"]);

        let (t, s) = ticks(-37.0, -3.0, 6);
        assert_eq!(s, 10.0);
        assert_eq!(t, [-30.0, -20.0, -10.0]);
        assert_eq!(tick_labels(&t, s), ["-30", "-20", "-10"]);

        for (lo, hi, n) in [
            (-1.0, 1.0, 5),
            (-0.0037, 0.0172, 6),
            (-1e9, 7e8, 7),
            (3.3, 3.4, 4),
        ] {
            let (t, s) = ticks(lo, hi, n);
            assert!(!t.is_empty(), "{lo}..{hi}");
            let slack = 1e-9 * s;
            assert!(
                t.iter().all(|v| (lo - slack..=hi + slack).contains(v)),
                "{lo}..{hi}: {t:?}"
            );
            assert!(t.windows(2).all(|w| w[1] > w[0]), "{t:?}");
            // About n steps: never more than n + 1 ticks, never fewer than n / 2.5.
            assert!(
                t.len() <= n + 1 && t.len() as f64 >= n as f64 / 2.5,
                "{lo}..{hi}: {t:?}"
            );
            let labels = tick_labels(&t, s);
            let distinct: std::collections::BTreeSet<&String> = labels.iter().collect();
            assert_eq!(distinct.len(), labels.len(), "{labels:?}");
        }
    }

    #[test]
    fn a_range_without_width_is_widened_and_ticked() {
        // Tick routine alone: one tick at the value.
        assert_eq!(ticks(2.5, 2.5, 5), (vec![2.5], 1.0));
        assert_eq!(ticks(0.0, 0.0, 5), (vec![0.0], 1.0));
        assert_eq!(ticks(-0.03, -0.03, 5).0, [-0.03]);
        // Axis: 10 % either way (1 at zero), then the padding.
        let a = Axis::new(2.0, 2.0, 0.0, 5);
        assert!(
            (a.lo - 1.8).abs() < 1e-12 && (a.hi - 2.2).abs() < 1e-12,
            "{a:?}"
        );
        assert_eq!(a.labels, ["1.8", "1.9", "2.0", "2.1", "2.2"]);
        let a = Axis::new(0.0, 0.0, 0.0, 5);
        assert_eq!((a.lo, a.hi), (-1.0, 1.0));
        assert_eq!(a.labels, ["-1.0", "-0.5", "0", "0.5", "1.0"]);
        let a = Axis::new(-4.0, -4.0, 0.06, 5);
        assert!(a.lo < -4.4 && a.hi > -3.6, "{a:?}");
        // Rounding noise counts as no width.
        assert_eq!(widen(0.3, 0.1 + 0.2), (0.3 - 0.03, 0.1 + 0.2 + 0.03));
        assert_eq!(widen(0.3, 0.31), (0.3, 0.31));
        // No finite value: [0, 1].
        let a = Axis::of([f64::NAN, f64::INFINITY], 0.06, 5);
        assert_eq!((a.lo, a.hi), (0.0, 1.0));
        assert_eq!(a.labels, ["0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
    }

    #[test]
    fn huge_and_tiny_magnitudes_read_in_scientific_notation() {
        let (t, s) = ticks(0.0, 2.0e-5, 4);
        assert_eq!(
            tick_labels(&t, s),
            ["0", "5.0e-6", "1.0e-5", "1.5e-5", "2.0e-5"]
        );
        let (t, s) = ticks(0.0, 2.0e5, 4);
        assert_eq!(
            tick_labels(&t, s),
            ["0", "5.0e4", "1.0e5", "1.5e5", "2.0e5"]
        );
        // One notation per axis: these ticks straddle 1e-3 but all read fixed-point.
        let (t, s) = ticks(0.0, 0.002, 4);
        assert_eq!(
            tick_labels(&t, s),
            ["0", "0.0005", "0.0010", "0.0015", "0.0020"]
        );
        // Enough mantissa decimals to tell close ticks apart.
        let (t, s) = ticks(1.2e6, 1.23e6, 3);
        assert_eq!(tick_labels(&t, s), ["1.20e6", "1.21e6", "1.22e6", "1.23e6"]);
        let (t, s) = ticks(-3e-9, 3e-9, 3);
        assert_eq!(tick_labels(&t, s), ["-2.0e-9", "0", "2.0e-9"]);
        // Near the ends of f64: finite ticks, no overflow.
        let a = Axis::new(-1e308, 1.7e308, 0.06, 5);
        assert!(a.lo.is_finite() && a.hi.is_finite(), "{a:?}");
        assert!(!a.ticks.is_empty() && a.ticks.iter().all(|v| v.is_finite()));
        assert_eq!(a.labels.first().map(String::as_str), Some("-1.0e308"));
        assert!((a.fraction(a.lo)).abs() < 1e-12 && (a.fraction(a.hi) - 1.0).abs() < 1e-12);
        let a = Axis::new(1e-200, 1e-200, 0.0, 5);
        assert!(
            a.ticks.len() >= 3 && a.ticks.iter().all(|v| *v > 0.0),
            "{a:?}"
        );
        assert!(a
            .labels
            .iter()
            .all(|l| l.ends_with("e-200") || l.ends_with("e-201")));
        // Non-finite ends: no tick from the routine, [0, 1] from the axis.
        assert!(ticks(f64::NAN, 1.0, 5).0.is_empty());
        assert_eq!(Axis::new(0.0, f64::INFINITY, 0.0, 5).hi, 1.0);
    }
}
