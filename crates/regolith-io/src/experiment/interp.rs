//! Linear interpolation of a sampled series (times strictly increasing).

/// The value of (t, y) at `at`, linear between samples; `None` outside [t_0, t_last].
pub fn at(t: &[f64], y: &[f64], at: f64) -> Option<f64> {
    let n = t.len().min(y.len());
    if n == 0 || !(at >= t[0] && at <= t[n - 1]) {
        return None;
    }
    // First sample at or after `at`.
    let k = t[..n].partition_point(|&x| x < at);
    if t[k] == at || k == 0 {
        return Some(y[k]);
    }
    let (t0, t1) = (t[k - 1], t[k]);
    let f = (at - t0) / (t1 - t0);
    Some(y[k - 1] + f * (y[k] - y[k - 1]))
}

/// The series resampled at every time of `base` (NaN outside its range).
pub fn onto(t: &[f64], y: &[f64], base: &[f64]) -> Vec<f64> {
    base.iter()
        .map(|&b| at(t, y, b).unwrap_or(f64::NAN))
        .collect()
}

/// The median time step of increasing times (0 for fewer than 2).
pub fn median_step(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_linearly_inside_only() {
        let t = [0.0, 1.0, 3.0];
        let y = [0.0, 2.0, 6.0];
        assert_eq!(at(&t, &y, 0.5), Some(1.0));
        assert_eq!(at(&t, &y, 2.0), Some(4.0));
        assert_eq!(at(&t, &y, 3.0), Some(6.0));
        assert_eq!(at(&t, &y, 0.0), Some(0.0));
        assert_eq!(at(&t, &y, 3.5), None);
        assert!(onto(&t, &y, &[-1.0])[0].is_nan());
        assert_eq!(median_step(&t), 2.0);
    }
}
