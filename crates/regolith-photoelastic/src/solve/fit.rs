//! One disk's Levenberg-Marquardt fit on a grid of its pixels (`Fit`), gain and offset in
//! closed form, and warm starts from given forces.

// Small dense linear algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

use super::model::{model, normal_equations, responses, Responses, Slopes};
use super::*;

/// `a` and `b` of `O ~ a + b I` by least squares, and the sum of squared residuals.
pub(super) fn gain_offset(observed: &[f64], i: &[f64]) -> (f64, f64, f64) {
    let n = observed.len() as f64;
    let (mi, mo) = (
        sum_by(i, i, |v, _| v) / n,
        sum_by(observed, i, |o, _| o) / n,
    );
    let sii = sum_by(i, i, |v, _| (v - mi) * (v - mi));
    let sio = sum_by(i, observed, |v, o| (v - mi) * (o - mo));
    let b = if sii > 1e-300 { sio / sii } else { 0.0 };
    let a = mo - b * mi;
    let ss = sum_by(observed, i, |o, v| (o - a - b * v).powi(2));
    (a, b, ss)
}

/// `sum f(x_i, y_i)` in eight running sums (a reduction the compiler can vectorise; the order
/// is fixed, so the result is too).
#[inline]
pub(super) fn sum_by(x: &[f64], y: &[f64], f: impl Fn(f64, f64) -> f64) -> f64 {
    let mut acc = [0f64; 8];
    let (xc, yc) = (x.chunks_exact(8), y.chunks_exact(8));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        for k in 0..8 {
            acc[k] += f(a[k], b[k]);
        }
    }
    let tail: f64 = xr.iter().zip(yr).map(|(a, b)| f(*a, *b)).sum();
    acc.iter().sum::<f64>() + tail
}

pub(super) fn solve_linear(mut m: Vec<Vec<f64>>, mut v: Vec<f64>) -> Option<Vec<f64>> {
    let n = v.len();
    for c in 0..n {
        let p = (c..n).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if m[p][c].abs() < 1e-300 {
            return None;
        }
        m.swap(c, p);
        v.swap(c, p);
        for r in c + 1..n {
            let f = m[r][c] / m[c][c];
            for k in c..n {
                m[r][k] -= f * m[c][k];
            }
            v[r] -= f * v[c];
        }
    }
    let mut x = vec![0.0; n];
    for c in (0..n).rev() {
        let s: f64 = (c + 1..n).map(|k| m[c][k] * x[k]).sum();
        x[c] = (v[c] - s) / m[c][c];
    }
    Some(x)
}

/// One disk's fit, prepared: its balanced basis, its pixels' responses and the optics.
pub(super) struct Fit {
    /// Most iterations of a descent (fewer on the coarse pixels, whose minima only seed the
    /// fine fit).
    pub(super) iterations: usize,
    pub(super) basis: Vec<Vec<f64>>,
    pub(super) resp: Responses,
    pub(super) kappa: f64,
    pub(super) z: usize,
    /// The gain `b` held fixed (the image's, for a disk too dim to fix its own: see
    /// [`solve_disk_at_gain`]); `None`: each disk's own, in closed form.
    pub(super) gain: Option<f64>,
}

impl Fit {
    pub(super) fn new(
        problem: &DiskProblem,
        plane: &[f32],
        w: usize,
        h: usize,
        stride: usize,
    ) -> Option<Fit> {
        Fit::within(problem, plane, w, h, stride, None)
    }

    /// [`Fit::new`] on the pixels within a circle (centre, radius [px]) only: one contact's
    /// neighbourhood, in the same unknowns as the whole disk's fit.
    pub(super) fn within(
        problem: &DiskProblem,
        plane: &[f32],
        w: usize,
        h: usize,
        stride: usize,
        within: Option<([f64; 2], f64)>,
    ) -> Option<Fit> {
        let z = problem.betas.len();
        if z < 2 {
            return None;
        }
        let basis = balance_null_space_with(&problem.betas, problem.body);
        if basis.is_empty() {
            return None;
        }
        let resp = responses(problem, &basis, plane, w, h, stride, within);
        if resp.observed.len() < 4 * basis.len() + 8 {
            return None;
        }
        // N = kappa sqrt(A^2 + B^2) with A, B in pixel units of a 1 N force.
        let kappa = (2.0 / std::f64::consts::PI) * problem.px_per_m / problem.fsigma;
        let coarse = stride > 1;
        Some(Fit {
            iterations: if coarse { 30 } else { MAX_ITERATIONS },
            basis,
            resp,
            kappa,
            z,
            gain: None,
        })
    }

    /// `a` and `b` of `O ~ a + b I` (b fixed where [`Fit::gain`] is given) and the sum of
    /// squared residuals.
    pub(super) fn gain_offset(&self, i: &[f64]) -> (f64, f64, f64) {
        let observed = &self.resp.observed;
        match self.gain {
            None => gain_offset(observed, i),
            Some(b) => {
                let n = observed.len() as f64;
                let a = sum_by(observed, i, |o, v| o - b * v) / n;
                let ss = sum_by(observed, i, |o, v| (o - a - b * v).powi(2));
                (a, b, ss)
            }
        }
    }

    /// Forces (normal, tangential interleaved) of null-space coordinates.
    pub(super) fn to_forces(&self, y: &[f64]) -> Vec<f64> {
        (0..2 * self.z)
            .map(|j| self.basis.iter().zip(y).map(|(v, c)| v[j] * c).sum())
            .collect()
    }

    /// Null-space coordinates of forces (their balanced part).
    pub(super) fn of_forces(&self, x: &[f64]) -> Vec<f64> {
        self.basis
            .iter()
            .map(|v| v.iter().zip(x).map(|(a, b)| a * b).sum())
            .collect()
    }

    /// The body force of null-space coordinates (0 without one).
    pub(super) fn body_force(&self, y: &[f64]) -> f64 {
        let n = 2 * self.z;
        self.basis
            .iter()
            .zip(y)
            .map(|(v, c)| v.get(n).map_or(0.0, |b| b * c))
            .sum()
    }

    /// Normal forces push (the body force, weight and inertia together, may take either sign).
    pub(super) fn compressive(&self, y: &[f64]) -> bool {
        self.to_forces(y).chunks(2).all(|p| p[0] >= -1e-9)
    }

    pub(super) fn cost(&self, y: &[f64]) -> f64 {
        self.gain_offset(&model(&self.resp, y, self.kappa, None)).2
    }

    /// Levenberg-Marquardt from `y`: the cost, the coordinates and the iterations taken.
    pub(super) fn descend(&self, start: Vec<f64>) -> (f64, Vec<f64>, usize) {
        let (resp, kappa, m) = (&self.resp, self.kappa, self.basis.len());
        let (mut slopes, mut trial_slopes) = (Slopes::default(), Slopes::default());
        let mut y = start;
        let mut i_model = model(resp, &y, kappa, Some(&mut slopes));
        let (mut a, mut b, mut cost) = self.gain_offset(&i_model);
        let mut lambda = 1e-3;
        let mut iterations = 0;
        for it in 0..self.iterations {
            iterations = it + 1;
            // Normal equations of the Gauss-Newton step with b fixed.
            let (jtj, jtr) = normal_equations(resp, &slopes, &i_model, a, b);
            let mut improved = false;
            for _ in 0..12 {
                let mut damped = jtj.clone();
                for q in 0..m {
                    damped[q][q] += lambda * jtj[q][q].max(1e-12);
                }
                let Some(step) = solve_linear(damped, jtr.clone()) else {
                    lambda *= 10.0;
                    continue;
                };
                let trial: Vec<f64> = y.iter().zip(&step).map(|(u, d)| u + d).collect();
                if !self.compressive(&trial) {
                    lambda *= 10.0;
                    continue;
                }
                let ti = model(resp, &trial, kappa, Some(&mut trial_slopes));
                let (ta, tb, tc) = self.gain_offset(&ti);
                if tc < cost {
                    let rel = (cost - tc) / cost.max(1e-300);
                    y = trial;
                    (a, b, cost) = (ta, tb, tc);
                    i_model = ti;
                    std::mem::swap(&mut slopes, &mut trial_slopes);
                    lambda = (lambda * 0.3).max(1e-9);
                    improved = rel > DESCENT_TOLERANCE;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        (cost, y, iterations)
    }

    pub(super) fn solution(&self, cost: f64, y: &[f64], iterations: usize) -> DiskSolution {
        let resp = &self.resp;
        let i_model = model(resp, y, self.kappa, None);
        let (a, b, _) = self.gain_offset(&i_model);
        let x = self.to_forces(y);
        let n = resp.observed.len() as f64;
        let mean = resp.observed.iter().sum::<f64>() / n;
        let spread = (resp
            .observed
            .iter()
            .map(|v| (v - mean).powi(2))
            .sum::<f64>()
            / n)
            .sqrt();
        DiskSolution {
            normal: x.iter().step_by(2).copied().collect(),
            tangential: x.iter().skip(1).step_by(2).copied().collect(),
            residual: (cost / n).sqrt(),
            gain: b,
            offset: a,
            pixels: resp.observed.len(),
            spread,
            iterations,
            body: self.body_force(y),
        }
    }
}

/// Relative decrease of the cost below which a descent stops. Under camera noise a descent
/// that has found its valley crawls along it, each step a few parts in a million: on the
/// poured bed at 75 px (SNR 3), 13% of the fine descents ran to their last iteration, the
/// residual changing in its sixth digit. Stopping there (10^-5 rather than 10^-9 on every
/// pixel and 10^-6 on the coarse grid) left every error table within a disk of before and took
/// that set from 74 to 53 ms per disk on one core.
pub(super) const DESCENT_TOLERANCE: f64 = 1e-5;

/// Most Levenberg-Marquardt iterations of one descent.
pub(super) const MAX_ITERATIONS: usize = 60;

/// Solves one disk from given forces (normal, tangential interleaved, pixel frame, and
/// optionally the body force last, as [`DiskSolution::forces`]: a previous frame's or a nearby
/// answer), one descent.
pub fn solve_disk_warm(
    problem: &DiskProblem,
    plane: &[f32],
    w: usize,
    h: usize,
    forces: &[f64],
) -> Option<DiskSolution> {
    solve_disk_warm_at(problem, plane, w, h, forces, 1)
}

/// [`solve_disk_warm`] on every `stride`-th pixel of each row and column.
pub(super) fn solve_disk_warm_at(
    problem: &DiskProblem,
    plane: &[f32],
    w: usize,
    h: usize,
    forces: &[f64],
    stride: usize,
) -> Option<DiskSolution> {
    warm_on(&Fit::new(problem, plane, w, h, stride)?, forces)
}

/// [`solve_disk_warm`] with the gain `b` of `a + b I` held at `gain` (the offset still free): for
/// a disk too dim to fix its own. Below a fringe the intensity grows as `b F^2`, so a disk's
/// own gain trades against its forces; the image's gain, from its bright disks, does not.
pub fn solve_disk_at_gain(
    problem: &DiskProblem,
    plane: &[f32],
    w: usize,
    h: usize,
    forces: &[f64],
    gain: f64,
) -> Option<DiskSolution> {
    let mut fit = Fit::new(problem, plane, w, h, 1)?;
    fit.gain = Some(gain);
    warm_on(&fit, forces)
}

/// One descent of a prepared fit from given forces (as [`solve_disk_warm`]).
pub(super) fn warm_on(fit: &Fit, forces: &[f64]) -> Option<DiskSolution> {
    // With or without the body force last.
    if forces.len() != 2 * fit.z && forces.len() != 2 * fit.z + 1 {
        return None;
    }
    let mut y0 = fit.of_forces(forces);
    if !fit.compressive(&y0) {
        // Balanced anew (moved angles, a body force) a small force may pull: add uniform
        // compression until none does.
        let mean = forces.iter().take(2 * fit.z).step_by(2).sum::<f64>() / fit.z as f64;
        let even: Vec<f64> = (0..2 * fit.z)
            .map(|j| if j % 2 == 0 { mean } else { 0.0 })
            .collect();
        let push = fit.of_forces(&even);
        let y = [0.05, 0.1, 0.2, 0.5, 1.0].iter().find_map(|t| {
            let y: Vec<f64> = y0.iter().zip(&push).map(|(a, b)| a + t * b).collect();
            fit.compressive(&y).then_some(y)
        })?;
        y0 = y;
    }
    let (cost, y, iterations) = fit.descend(y0);
    Some(fit.solution(cost, &y, iterations))
}
