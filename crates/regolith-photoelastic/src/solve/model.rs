//! The model of one disk's pixels: per-sample linear responses of the stress to the
//! balanced unknowns, the intensity `sin^2(pi N)` and its Jacobian, in vectorised `f32` loops.

// Small dense linear algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

use super::*;

/// Pixels nearer a contact point than this many radii get the model's supersampling (the
/// fringes crowd there); the rest, where a fringe spans many pixels, one sample at the centre.
pub const SUPERSAMPLE_REACH: f64 = 0.5;

/// Per-sample linear responses of A = sxx - syy and B = 2 sxy to each null-space unknown, in
/// pixel units (the field of a 1 N force at pixel distances, without the factor 2/pi).
///
/// Stored unknown-major (`alpha[q * samples + s]`) in `f32`: the model's loops then run over
/// samples with no reduction, which the compiler turns into wide vector arithmetic; single
/// precision keeps the intensity to about 1e-6 at the fringe orders fitted (see the tests).
pub(super) struct Responses {
    pub(super) alpha: Vec<f32>,
    pub(super) beta: Vec<f32>,
    pub(super) params: usize,
    pub(super) samples: usize,
    /// Pixels `0..single` have one sample each (samples `0..single`); every later pixel has
    /// `group` samples (the supersampled pixels near contacts), sample `k` of grouped pixel
    /// `g` at `single + k * (pixels - single) + g`: a pixel's mean is then a sum of `group`
    /// contiguous runs, which vectorises.
    pub(super) single: usize,
    pub(super) group: usize,
    /// Observed values, in the same pixel order.
    pub(super) observed: Vec<f64>,
}

pub(super) fn responses(
    problem: &DiskProblem,
    basis: &[Vec<f64>],
    plane: &[f32],
    w: usize,
    h: usize,
    stride: usize,
    within: Option<([f64; 2], f64)>,
) -> Responses {
    let params = basis.len();
    let fine = problem.supersample.max(1);
    let r = problem.radius;
    let contacts = problem.contact_points();
    // Sample positions while scanning: the pixels of one sample, then the supersampled ones.
    let mut points: Vec<Vec<[f64; 2]>> = vec![Vec::new(); 1 + fine * fine];
    let mut observed: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let x0 = (problem.centre[0] - r).floor().max(0.0) as usize;
    let x1 = ((problem.centre[0] + r).ceil() as usize).min(w.saturating_sub(1));
    let y0 = (problem.centre[1] - r).floor().max(0.0) as usize;
    let y1 = ((problem.centre[1] + r).ceil() as usize).min(h.saturating_sub(1));
    let (mask2, exclude2, reach2) = (
        (FIT_MASK * r).powi(2),
        (CONTACT_EXCLUSION * r).powi(2),
        (SUPERSAMPLE_REACH * r).powi(2),
    );
    for y in (y0..=y1).step_by(stride.max(1)) {
        for x in (x0..=x1).step_by(stride.max(1)) {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let d2 = (px - problem.centre[0]).powi(2) + (py - problem.centre[1]).powi(2);
            if d2 > mask2 {
                continue;
            }
            let nearest2 = contacts
                .iter()
                .map(|c| (px - c[0]).powi(2) + (py - c[1]).powi(2))
                .fold(f64::INFINITY, f64::min);
            if nearest2 < exclude2
                || within.is_some_and(|(c, r)| (px - c[0]).powi(2) + (py - c[1]).powi(2) > r * r)
            {
                continue;
            }
            let ss = if nearest2 < reach2 { fine } else { 1 };
            let kind = usize::from(ss > 1);
            observed[kind].push(plane[y * w + x] as f64);
            for sy in 0..ss {
                for sx in 0..ss {
                    let qx = x as f64 + (sx as f64 + 0.5) / ss as f64;
                    let qy = y as f64 + (sy as f64 + 0.5) / ss as f64;
                    points[kind * (1 + sy * ss + sx)].push([qx, qy]);
                }
            }
        }
    }
    let single = observed[0].len();
    let points: Vec<[f64; 2]> = points.into_iter().flatten().collect();
    let samples = points.len();
    // Each contact's unit normal and tangential fields over all samples, then their balanced
    // combinations: loops over samples, which vectorise.
    let mut acc = vec![0f64; 2 * params * samples];
    let (mut ua, mut ub) = (vec![0f64; samples], vec![0f64; samples]);
    for (k, (c, b)) in contacts.iter().zip(&problem.betas).enumerate() {
        let (s, co) = b.sin_cos();
        for (slot, f) in [(2 * k, [-co, -s]), (2 * k + 1, [-s, co])] {
            for ((p, ua), ub) in points.iter().zip(ua.iter_mut()).zip(ub.iter_mut()) {
                let (rx, ry) = (p[0] - c[0], p[1] - c[1]);
                let r2 = rx * rx + ry * ry;
                let k0 = -(f[0] * rx + f[1] * ry) / (r2 * r2);
                *ua = k0 * (rx * rx - ry * ry);
                *ub = k0 * 2.0 * rx * ry;
            }
            for (q, v) in basis.iter().enumerate() {
                let vj = v[slot];
                let (ra, rb) = acc[2 * q * samples..2 * (q + 1) * samples].split_at_mut(samples);
                for (((ra, rb), ua), ub) in ra.iter_mut().zip(rb.iter_mut()).zip(&ua).zip(&ub) {
                    *ra += vj * ua;
                    *rb += vj * ub;
                }
            }
        }
    }
    let (mut alpha, mut beta) = (Vec::with_capacity(params * samples), Vec::new());
    beta.reserve(params * samples);
    for q in 0..params {
        let (ra, rb) = acc[2 * q * samples..2 * (q + 1) * samples].split_at(samples);
        alpha.extend(ra.iter().map(|&v| v as f32));
        beta.extend(rb.iter().map(|&v| v as f32));
    }
    let [mut obs, grouped] = observed;
    obs.extend(grouped);
    Responses {
        alpha,
        beta,
        params,
        samples,
        single,
        group: fine * fine,
        observed: obs,
    }
}

/// `sin(2 pi t)` and `cos(2 pi t)` in single precision, by reduction to the nearest whole turn
/// and Taylor series of the half angle (|x| <= pi / 2; series error below 1e-7), then the
/// double-angle formulas: branch-free, so the model's loop over samples vectorises.
#[inline]
pub(super) fn sin_cos_turns(t: f32) -> (f32, f32) {
    let r = t - (t + 0.5).floor();
    let x = std::f32::consts::PI * r;
    let x2 = x * x;
    let s = x
        * (1.0
            + x2 * (-1.0 / 6.0
                + x2 * (1.0 / 120.0
                    + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362_880.0 + x2 * (-1.0 / 39_916_800.0))))));
    let c = 1.0
        + x2 * (-0.5
            + x2 * (1.0 / 24.0
                + x2 * (-1.0 / 720.0
                    + x2 * (1.0 / 40_320.0
                        + x2 * (-1.0 / 3_628_800.0 + x2 * (1.0 / 479_001_600.0))))));
    (2.0 * s * c, c * c - s * s)
}

/// Per-sample slopes of the intensity along A and B (`dI/dA`, `dI/dB`, the pixel's averaging
/// included), kept by [`model`] so that [`jacobian`] needs no second pass over the field.
#[derive(Default)]
pub(super) struct Slopes {
    pub(super) ga: Vec<f32>,
    pub(super) gb: Vec<f32>,
}

/// Model intensities per pixel; where asked, the per-sample slopes for [`jacobian`].
pub(super) fn model(
    resp: &Responses,
    y: &[f64],
    kappa: f64,
    slopes: Option<&mut Slopes>,
) -> Vec<f64> {
    let (m, n) = (resp.params, resp.samples);
    // A and B in fringe orders: N = sqrt(A^2 + B^2).
    let (mut a, mut b) = (vec![0f32; n], vec![0f32; n]);
    for q in 0..m {
        let yq = (kappa * y[q]) as f32;
        let (al, be) = (
            &resp.alpha[q * n..(q + 1) * n],
            &resp.beta[q * n..(q + 1) * n],
        );
        for (((a, b), al), be) in a.iter_mut().zip(b.iter_mut()).zip(al).zip(be) {
            *a += al * yq;
            *b += be * yq;
        }
    }
    let mut i = vec![0f32; n];
    match slopes {
        None => {
            for ((i, a), b) in i.iter_mut().zip(&a).zip(&b) {
                let t = (a * a + b * b).sqrt();
                // sin^2(pi N) = (1 - cos(2 pi N)) / 2.
                *i = 0.5 * (1.0 - sin_cos_turns(t).1);
            }
        }
        Some(sl) => {
            sl.ga.resize(n, 0.0);
            sl.gb.resize(n, 0.0);
            let pk = (std::f64::consts::PI * kappa) as f32;
            for s in 0..n {
                let t = (a[s] * a[s] + b[s] * b[s]).sqrt();
                let (s2, c2) = sin_cos_turns(t);
                i[s] = 0.5 * (1.0 - c2);
                // d sin^2(pi N) = sin(2 pi N) pi dN, dN = kappa (A dA + B dB) / N.
                let f = if t > 0.0 { s2 * pk / t } else { 0.0 };
                sl.ga[s] = f * a[s];
                sl.gb[s] = f * b[s];
            }
            let inv = 1.0 / resp.group as f32;
            sl.ga[resp.single..].iter_mut().for_each(|v| *v *= inv);
            sl.gb[resp.single..].iter_mut().for_each(|v| *v *= inv);
        }
    }
    let mut out: Vec<f64> = i[..resp.single].iter().map(|&v| v as f64).collect();
    let grouped = resp.observed.len() - resp.single;
    let mut sum = vec![0f64; grouped];
    for run in i[resp.single..].chunks_exact(grouped.max(1)) {
        sum.iter_mut().zip(run).for_each(|(s, &v)| *s += v as f64);
    }
    let inv = 1.0 / resp.group as f64;
    out.extend(sum.iter().map(|s| s * inv));
    out
}

/// The Jacobian `dI_p / dy_q` from [`model`]'s slopes, unknown-major (`jac[q * pixels + p]`).
pub(super) fn jacobian(resp: &Responses, sl: &Slopes, jac: &mut Vec<f32>) {
    let (m, n) = (resp.params, resp.samples);
    let pixels = resp.observed.len();
    jac.clear();
    jac.resize(m * pixels, 0.0);
    let mut per = vec![0f32; n];
    for q in 0..m {
        let (al, be) = (
            &resp.alpha[q * n..(q + 1) * n],
            &resp.beta[q * n..(q + 1) * n],
        );
        for ((((p, ga), gb), al), be) in per.iter_mut().zip(&sl.ga).zip(&sl.gb).zip(al).zip(be) {
            *p = ga * al + gb * be;
        }
        let row = &mut jac[q * pixels..(q + 1) * pixels];
        row[..resp.single].copy_from_slice(&per[..resp.single]);
        let grouped = pixels - resp.single;
        for run in per[resp.single..].chunks_exact(grouped.max(1)) {
            row[resp.single..]
                .iter_mut()
                .zip(run)
                .for_each(|(r, &v)| *r += v);
        }
    }
}

/// `sum x_i y_i` in double precision, in eight running sums (a reduction the compiler can
/// vectorise; the order is fixed, so the result is too).
pub(super) fn dot<T: Copy + Into<f64>>(x: &[f32], y: &[T]) -> f64 {
    let mut acc = [0f64; 8];
    let (xc, yc) = (x.chunks_exact(8), y.chunks_exact(8));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        for k in 0..8 {
            acc[k] += a[k] as f64 * b[k].into();
        }
    }
    let tail: f64 = xr
        .iter()
        .zip(yr)
        .map(|(a, b)| *a as f64 * (*b).into())
        .sum();
    acc.iter().sum::<f64>() + tail
}

#[cfg(test)]
mod model_tests {
    use super::*;

    #[test]
    fn the_model_at_the_true_forces_is_the_rendered_picture() {
        let (plane, problem) = rendered_pair(0.0);
        let ppm = problem.px_per_m;
        let fs = problem.fsigma;
        let basis = balance_null_space(&problem.betas);
        let resp = responses(&problem, &basis, &plane, 112, 112, 1, None);
        let x = [1.0, 0.0, 1.0, 0.0];
        let y: Vec<f64> = basis
            .iter()
            .map(|v| v.iter().zip(&x).map(|(a, b)| a * b).sum())
            .collect();
        let kappa = (2.0 / std::f64::consts::PI) * ppm / fs;
        let i = model(&resp, &y, kappa, None);
        let worst = i
            .iter()
            .zip(&resp.observed)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-5, "largest pixel difference {worst}");
    }
}
