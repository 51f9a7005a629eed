//! CMA-ES, the (mu/mu_w, lambda) evolution strategy with covariance matrix adaptation, in
//! ask/tell form, written from the equations of N. Hansen, "The CMA Evolution Strategy: A
//! Tutorial" (arXiv:1604.00772), Table 1 and Eqs. (39)-(47) (default parameters, rank-one and
//! rank-mu updates, cumulative step-size adaptation).
//!
//! Deterministic: `ask` is a pure function of the state (its normal deviates come from a
//! stream seeded by the seed and the generation), the eigendecomposition is a fixed cyclic
//! Jacobi sweep and ties in `tell` are broken by candidate position. The state is plain data
//! (serde), so a calibration saved after a generation continues with the same bits.

// Index loops mirror the tutorial's component equations.
#![allow(clippy::needless_range_loop)]

use super::rng::{mix, Rng};
use serde::{Deserialize, Serialize};

/// The optimiser's whole state.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct CmaEs {
    /// Dimension.
    pub n: usize,
    /// Population size lambda.
    pub lambda: usize,
    /// Parents mu.
    pub mu: usize,
    /// Recombination weights (mu, positive, summing to 1).
    pub weights: Vec<f64>,
    /// Variance-effective selection mass.
    pub mu_eff: f64,
    /// Mean.
    pub mean: Vec<f64>,
    /// Step size.
    pub sigma: f64,
    /// Covariance matrix (row-major n x n).
    pub c: Vec<f64>,
    /// Evolution path of sigma.
    pub p_sigma: Vec<f64>,
    /// Evolution path of C.
    pub p_c: Vec<f64>,
    /// Generations told so far.
    pub generation: u64,
    /// Seed of the sampling streams.
    pub seed: u64,
}

/// Learning rates of Hansen's Table 1.
struct Rates {
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    chi_n: f64,
}

impl CmaEs {
    /// A fresh strategy at `mean` with step `sigma`; `lambda` 0 takes the default
    /// 4 + floor(3 ln n).
    pub fn new(mean: Vec<f64>, sigma: f64, lambda: usize, seed: u64) -> CmaEs {
        let n = mean.len();
        let lambda = if lambda == 0 {
            4 + (3.0 * (n as f64).ln()).floor() as usize
        } else {
            lambda.max(2)
        };
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let mut c = vec![0.0; n * n];
        for i in 0..n {
            c[i * n + i] = 1.0;
        }
        CmaEs {
            n,
            lambda,
            mu,
            weights,
            mu_eff,
            mean,
            sigma,
            c,
            p_sigma: vec![0.0; n],
            p_c: vec![0.0; n],
            generation: 0,
            seed,
        }
    }

    /// Whether a saved state (an edited or corrupt `state.json`) is one this code can go on
    /// from: dimension `n`, vectors and matrix of matching lengths, at most `max_lambda`
    /// candidates, finite numbers. `Err` says what is wrong.
    pub fn check(&self, n: usize, max_lambda: usize) -> Result<(), String> {
        if self.n != n {
            return Err(format!("cma.n = {}: the plan has {n} parameters", self.n));
        }
        let lengths = [
            ("mean", self.mean.len(), n),
            ("c", self.c.len(), n * n),
            ("p_sigma", self.p_sigma.len(), n),
            ("p_c", self.p_c.len(), n),
            ("weights", self.weights.len(), self.mu),
        ];
        for (name, len, want) in lengths {
            if len != want {
                return Err(format!("cma.{name} has {len} values; allowed {want}"));
            }
        }
        if !(2..=max_lambda.max(2)).contains(&self.lambda) || !(1..=self.lambda).contains(&self.mu)
        {
            return Err(format!(
                "cma.lambda = {}, cma.mu = {}: allowed 2 <= lambda <= {} (the budget) and 1 <= mu \
                 <= lambda",
                self.lambda,
                self.mu,
                max_lambda.max(2)
            ));
        }
        let numbers = [&self.mean, &self.c, &self.p_sigma, &self.p_c, &self.weights];
        let finite = numbers.iter().all(|v| v.iter().all(|x| x.is_finite()));
        if !(finite && self.mu_eff.is_finite() && self.sigma.is_finite() && self.sigma > 0.0) {
            return Err("cma holds a number that is not finite (or sigma <= 0)".into());
        }
        Ok(())
    }

    fn rates(&self) -> Rates {
        let n = self.n as f64;
        let me = self.mu_eff;
        let c_sigma = (me + 2.0) / (n + me + 5.0);
        let d_sigma = 1.0 + 2.0 * (((me - 1.0) / (n + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + me / n) / (n + 4.0 + 2.0 * me / n);
        let c_1 = 2.0 / ((n + 1.3).powi(2) + me);
        let c_mu = (1.0 - c_1).min(2.0 * (me - 2.0 + 1.0 / me) / ((n + 2.0).powi(2) + me));
        let chi_n = n.sqrt() * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
        Rates {
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
        }
    }

    /// The candidates of this generation: lambda points m + sigma B D z, z ~ N(0, I).
    pub fn ask(&self) -> Vec<Vec<f64>> {
        let n = self.n;
        let (b, d) = eigen(&self.c, n);
        let mut rng = Rng::new(mix(self.seed, self.generation));
        (0..self.lambda)
            .map(|_| {
                let z: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
                (0..n)
                    .map(|i| {
                        let bdz: f64 = (0..n).map(|j| b[i * n + j] * d[j] * z[j]).sum();
                        self.mean[i] + self.sigma * bdz
                    })
                    .collect()
            })
            .collect()
    }

    /// Updates the state from the evaluated candidates (as `ask` gave them, or moved, e.g.
    /// into bounds) and their fitness (smaller is better).
    pub fn tell(&mut self, xs: &[Vec<f64>], fitness: &[f64]) {
        let mut order: Vec<usize> = (0..xs.len()).collect();
        order.sort_by(|&a, &b| fitness[a].total_cmp(&fitness[b]).then(a.cmp(&b)));
        self.tell_ranked(xs, &order);
    }

    /// As [`CmaEs::tell`] with the ranking given: `order[0]` is the best candidate. A
    /// ranking that is not a number (feasibility first, then objective) plugs in here.
    pub fn tell_ranked(&mut self, xs: &[Vec<f64>], order: &[usize]) {
        let n = self.n;
        let r = self.rates();
        let sel: Vec<Vec<f64>> = order[..self.mu]
            .iter()
            .map(|&k| {
                (0..n)
                    .map(|i| (xs[k][i] - self.mean[i]) / self.sigma)
                    .collect()
            })
            .collect();
        let y_w: Vec<f64> = (0..n)
            .map(|i| (0..self.mu).map(|k| self.weights[k] * sel[k][i]).sum())
            .collect();
        for i in 0..n {
            self.mean[i] += self.sigma * y_w[i];
        }
        // C^(-1/2) y_w = B D^-1 B^T y_w.
        let (b, d) = eigen(&self.c, n);
        let bt_y: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|i| b[i * n + j] * y_w[i]).sum::<f64>() / d[j])
            .collect();
        let c_inv_half_y: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| b[i * n + j] * bt_y[j]).sum())
            .collect();
        let ks = (r.c_sigma * (2.0 - r.c_sigma) * self.mu_eff).sqrt();
        for i in 0..n {
            self.p_sigma[i] = (1.0 - r.c_sigma) * self.p_sigma[i] + ks * c_inv_half_y[i];
        }
        let ps_norm = self.p_sigma.iter().map(|v| v * v).sum::<f64>().sqrt();
        let g1 = (self.generation + 1) as f64;
        let h_sigma = ps_norm / (1.0 - (1.0 - r.c_sigma).powf(2.0 * g1)).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * r.chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        let kc = (r.c_c * (2.0 - r.c_c) * self.mu_eff).sqrt();
        for i in 0..n {
            self.p_c[i] = (1.0 - r.c_c) * self.p_c[i] + h * kc * y_w[i];
        }
        let delta_h = (1.0 - h) * r.c_c * (2.0 - r.c_c);
        for i in 0..n {
            for j in 0..n {
                let rank_mu: f64 = (0..self.mu)
                    .map(|k| self.weights[k] * sel[k][i] * sel[k][j])
                    .sum();
                let cij = self.c[i * n + j];
                self.c[i * n + j] = (1.0 - r.c_1 - r.c_mu) * cij
                    + r.c_1 * (self.p_c[i] * self.p_c[j] + delta_h * cij)
                    + r.c_mu * rank_mu;
            }
        }
        self.sigma *= ((r.c_sigma / r.d_sigma) * (ps_norm / r.chi_n - 1.0)).exp();
        self.generation += 1;
    }

    /// The largest standard deviation of the sampling distribution along a coordinate,
    /// sigma * max sqrt(C_ii): the step-size stop rule's figure.
    pub fn spread(&self) -> f64 {
        let n = self.n;
        self.sigma
            * (0..n)
                .map(|i| self.c[i * n + i].max(0.0).sqrt())
                .fold(0.0, f64::max)
    }
}

/// Eigendecomposition of the symmetric `a` (n x n) by cyclic Jacobi rotations: `(B, D)` with
/// the eigenvectors in the columns of B and D the square roots of the eigenvalues (clamped
/// at a tiny positive value, so rounding never makes them imaginary).
fn eigen(a: &[f64], n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut m = a.to_vec();
    // Symmetrise: the update keeps C symmetric only up to rounding.
    for i in 0..n {
        for j in 0..i {
            let s = 0.5 * (m[i * n + j] + m[j * n + i]);
            m[i * n + j] = s;
            m[j * n + i] = s;
        }
    }
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i * n + j].powi(2))
            .sum();
        let diag: f64 = (0..n).map(|i| m[i * n + i].powi(2)).sum();
        if off <= 1e-30 * diag || off == 0.0 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = m[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (m[q * n + q] - m[p * n + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (mkp, mkq) = (m[k * n + p], m[k * n + q]);
                    m[k * n + p] = c * mkp - s * mkq;
                    m[k * n + q] = s * mkp + c * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[p * n + k], m[q * n + k]);
                    m[p * n + k] = c * mpk - s * mqk;
                    m[q * n + k] = s * mpk + c * mqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let d = (0..n).map(|i| m[i * n + i].max(1e-300).sqrt()).collect();
    (v, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum()
    }

    /// Evaluations until f < 1e-8 on `f` from `start`, or None within `limit`.
    fn minimise(f: fn(&[f64]) -> f64, start: Vec<f64>, seed: u64, limit: usize) -> Option<usize> {
        let mut es = CmaEs::new(start, 1.0, 0, seed);
        let mut evals = 0;
        while evals < limit {
            let xs = es.ask();
            let fit: Vec<f64> = xs.iter().map(|x| f(x)).collect();
            evals += xs.len();
            if fit.iter().any(|&v| v < 1e-8) {
                return Some(evals);
            }
            es.tell(&xs, &fit);
        }
        None
    }

    #[test]
    fn sphere_in_4_dimensions_reaches_1e_minus_8_within_2000_evaluations() {
        for seed in 1..=5 {
            let evals = minimise(sphere, vec![3.0, -2.0, 1.0, 2.5], seed, 2000);
            eprintln!("seed {seed}: f < 1e-8 after {evals:?} evaluations");
            assert!(
                evals.is_some(),
                "seed {seed}: no f < 1e-8 in 2000 evaluations"
            );
        }
    }

    #[test]
    fn an_ill_conditioned_ellipsoid_is_solved_too() {
        // Axis scales 1 .. 1e3: the covariance must learn the shape.
        fn ellipsoid(x: &[f64]) -> f64 {
            x.iter()
                .enumerate()
                .map(|(i, v)| 1e6f64.powf(i as f64 / 3.0) * v * v)
                .sum()
        }
        let evals = minimise(ellipsoid, vec![1.0; 4], 3, 6000);
        assert!(evals.is_some(), "ellipsoid not solved");
    }

    #[test]
    fn a_saved_state_continues_with_the_same_bits() {
        let mut a = CmaEs::new(vec![1.0, 2.0, 3.0], 0.5, 0, 11);
        for _ in 0..5 {
            let xs = a.ask();
            let f: Vec<f64> = xs.iter().map(|x| sphere(x)).collect();
            a.tell(&xs, &f);
        }
        let text = serde_json::to_string(&a).unwrap();
        let mut b: CmaEs = serde_json::from_str(&text).unwrap();
        assert_eq!(a, b);
        for _ in 0..5 {
            for es in [&mut a, &mut b] {
                let xs = es.ask();
                let f: Vec<f64> = xs.iter().map(|x| sphere(x)).collect();
                es.tell(&xs, &f);
            }
        }
        assert_eq!(a, b);
        assert_eq!(a.ask(), b.ask());
    }

    #[test]
    fn jacobi_reconstructs_a_symmetric_matrix() {
        let a = [4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0];
        let (b, d) = eigen(&a, 3);
        for i in 0..3 {
            for j in 0..3 {
                let r: f64 = (0..3)
                    .map(|k| b[i * 3 + k] * d[k] * d[k] * b[j * 3 + k])
                    .sum();
                assert!((r - a[i * 3 + j]).abs() < 1e-12, "{i},{j}: {r}");
            }
        }
    }
}
