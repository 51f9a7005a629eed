//! The moment of impact in a log: from the encoder (the first sample whose angle reaches a
//! given value; the seed measures the angle from the impact point, so 0 by default), or from
//! the torque (the first sample above the baseline mean + k standard deviations).

use super::Result;

/// Default k of the torque criterion. With Gaussian noise a sample exceeds mean + 5 sigma
/// with probability 2.9e-7, so a 10^5-sample log at 1 kHz (100 s) triggers falsely with
/// odds of about 3 %; k = 3 (1.3e-3 per sample) would trigger on noise within a second.
pub const DEFAULT_K: f64 = 5.0;

/// Index of the first sample whose angle is at least `at` (a rising encoder).
pub fn from_angle(angle: &[f64], at: f64) -> Option<usize> {
    angle.iter().position(|&a| a >= at)
}

/// Mean and (sample) standard deviation.
pub fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (m, 0.0);
    }
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, var.sqrt())
}

/// Index of the first sample after the baseline (samples `0..baseline`) whose value exceeds
/// the baseline's mean + `k` sigma.
pub fn from_threshold(x: &[f64], baseline: usize, k: f64) -> Result<usize> {
    if baseline < 2 || baseline >= x.len() {
        return Err(format!(
            "the baseline has {baseline} samples of {}: it needs at least 2 and must end before \
             the log does (--baseline)",
            x.len()
        ));
    }
    let (m, s) = mean_std(&x[..baseline]);
    let level = m + k * s;
    (baseline..x.len()).find(|&i| x[i] > level).ok_or_else(|| {
        format!(
            "no sample rises above the baseline {m:.4e} + {k} sigma ({level:.4e}): no impact \
             found (lower --k, or give --impact-angle with an encoder column)"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use regolith_testbeds::shapes::SplitMix;

    /// A noisy motor log: 0.85 mN m +- 0.05 before the impact at sample `at`, a rise to 7.18
    /// over 5 samples (5 ms at the seed's 1 kHz), then a decay.
    fn log(seed: u64, at: usize) -> Vec<f64> {
        let mut rng = SplitMix::new(seed);
        (0..2000)
            .map(|i| {
                // Gaussian noise by Box-Muller.
                let (u1, u2) = (rng.uniform().max(1e-12), rng.uniform());
                let g = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                let clean = if i < at {
                    0.85
                } else {
                    let k = (i - at) as f64;
                    0.85 + 6.33 * (k / 5.0).min(1.0) * (-(k - 5.0).max(0.0) / 300.0).exp()
                };
                clean + 0.05 * g
            })
            .collect()
    }

    #[test]
    fn threshold_detection_lands_within_one_sample() {
        for (seed, at) in [(1, 700), (2, 913), (3, 1201), (4, 640)] {
            let x = log(seed, at);
            let got = from_threshold(&x, 500, DEFAULT_K).unwrap();
            assert!(
                got.abs_diff(at) <= 1,
                "seed {seed}: impact at {at}, found {got}"
            );
        }
    }

    #[test]
    fn encoder_detection_and_failures() {
        let angle: Vec<f64> = (0..100).map(|i| -0.5 + 0.01 * i as f64).collect();
        assert_eq!(from_angle(&angle, 0.0), Some(50));
        assert_eq!(from_angle(&angle, 5.0), None);
        let flat = vec![1.0; 100];
        assert!(from_threshold(&flat, 50, 5.0)
            .unwrap_err()
            .contains("no impact"));
        assert!(from_threshold(&flat, 100, 5.0).is_err());
    }
}
