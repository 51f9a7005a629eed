//! A small seeded generator for the optimiser: SplitMix64 (the bed fills' generator, see
//! regolith-testbeds `shapes.rs`) with normal deviates by Box-Muller. Its whole state is one
//! `u64`, so a saved calibration restarts the same stream.

use regolith_testbeds::shapes::SplitMix;

/// SplitMix64 stream: the bed fills' generator, started at the raw `seed`.
#[derive(Clone, Debug)]
pub struct Rng(SplitMix);

impl Rng {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Rng {
        // SplitMix::new mixes its seed with the golden-ratio increment; undo it so the stream
        // starts at `seed` itself (the streams of saved calibrations stay the same).
        Rng(SplitMix::new(seed ^ 0x9E37_79B9_7F4A_7C15))
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in (0, 1): 53 bits, never 0 (the logarithm of Box-Muller).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal deviate (Box-Muller, one of the pair).
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// A stream seed made of a seed and a counter (the generation), mixed so that neighbouring
/// counters give unrelated streams.
pub fn mix(seed: u64, counter: u64) -> u64 {
    let mut r = Rng::new(seed ^ counter.wrapping_mul(0xD6E8_FEB8_6659_FD93));
    r.next_u64()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_deviates_have_zero_mean_and_unit_variance() {
        let mut r = Rng::new(7);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard errors: 1/sqrt(n) = 0.0022 for the mean, sqrt(2/n) = 0.0032 for the variance.
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
    }
}
