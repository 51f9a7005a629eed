//! Loss profiles and identifiability. The profile of a parameter is the lower envelope of the
//! evaluated losses over its range (the best loss found in each of [`BINS`] equal slices of
//! its unit interval, the other parameters free): a profile likelihood read off the history.
//! A parameter whose profile rises less than [`NOISE_FACTOR`] times the seed-to-seed noise of
//! a candidate's loss is not identifiable: the data cannot tell its values apart.

use super::plan::Plan;
use super::{Eval, State};

/// Slices of a parameter's range.
pub const BINS: usize = 8;

/// A profile is flat when its rise is at most this many standard errors of a mean loss
/// (about two standard deviations of the difference of two such means).
pub const NOISE_FACTOR: f64 = 3.0;

/// Verdict on one parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// The profile rises above the noise.
    Identified,
    /// Flat within the noise.
    NotIdentifiable,
    /// Cannot tell (too few slices evaluated, or one seed: no noise estimate).
    Undetermined(String),
}

/// The profile of one parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// Scenario key.
    pub key: String,
    /// Slice centres (parameter values) and the best loss there (NaN: none evaluated).
    pub points: Vec<(f64, f64)>,
    /// Rise of the profile: its largest minus its smallest value.
    pub rise: f64,
    /// Standard error of a candidate's mean loss (pooled over the history).
    pub noise: f64,
    /// Verdict.
    pub verdict: Verdict,
}

/// Pooled standard error of a candidate's mean loss: sqrt(mean seed variance / seeds).
pub fn pooled_noise(history: &[Eval]) -> f64 {
    let vars: Vec<f64> = history
        .iter()
        .filter(|e| e.seed_losses.len() > 1 && e.loss.is_finite())
        .map(|e| {
            let n = e.seed_losses.len() as f64;
            e.seed_losses
                .iter()
                .map(|l| (l - e.loss).powi(2))
                .sum::<f64>()
                / (n - 1.0)
                / n
        })
        .collect();
    if vars.is_empty() {
        return f64::NAN;
    }
    (vars.iter().sum::<f64>() / vars.len() as f64).sqrt()
}

/// Profiles of every parameter.
pub fn profiles(plan: &Plan, state: &State) -> Vec<Profile> {
    let noise = pooled_noise(&state.history);
    plan.parameters
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let mut best = [f64::NAN; BINS];
            for e in &state.history {
                // Slices of the unit interval of the value evaluated (integers rounded).
                let u = p.unit(e.values[i]).clamp(0.0, 1.0);
                let b = ((u * BINS as f64) as usize).min(BINS - 1);
                if e.violation == 0.0
                    && e.loss.is_finite()
                    && (best[b].is_nan() || e.loss < best[b])
                {
                    best[b] = e.loss;
                }
            }
            let points: Vec<(f64, f64)> = (0..BINS)
                .map(|b| (p.value((b as f64 + 0.5) / BINS as f64), best[b]))
                .collect();
            let found: Vec<f64> = best.iter().copied().filter(|l| l.is_finite()).collect();
            let lo = found.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = found.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let rise = if found.is_empty() { f64::NAN } else { hi - lo };
            let verdict = if found.len() < 3 {
                Verdict::Undetermined(format!(
                    "{} of {BINS} slices of its range evaluated (screening fills them)",
                    found.len()
                ))
            } else if !noise.is_finite() {
                Verdict::Undetermined("one seed per candidate: no noise estimate".into())
            } else if rise <= NOISE_FACTOR * noise {
                Verdict::NotIdentifiable
            } else {
                Verdict::Identified
            };
            Profile {
                key: p.key.clone(),
                points,
                rise,
                noise,
                verdict,
            }
        })
        .collect()
}
