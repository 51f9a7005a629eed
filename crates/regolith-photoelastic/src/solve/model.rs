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

/// Samples per tile of [`responses`]: every contact's unit fields over a tile stay in the
/// second-level cache.
const FIELD_TILE: usize = 128;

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
    // Each contact's unit normal and tangential fields, then their balanced combinations, a
    // tile of samples at a time (the fields of a tile stay in cache; the loops over a tile's
    // samples vectorise).
    let fields: Vec<([f64; 2], [[f64; 2]; 2])> = contacts
        .iter()
        .zip(&problem.betas)
        .map(|(c, b)| {
            let (s, co) = b.sin_cos();
            (*c, [[-co, -s], [-s, co]])
        })
        .collect();
    let slots = 2 * fields.len();
    let (mut alpha, mut beta) = (vec![0f32; params * samples], vec![0f32; params * samples]);
    let mut unit = vec![0f64; 2 * slots * FIELD_TILE];
    let (mut ra, mut rb) = ([0f64; FIELD_TILE], [0f64; FIELD_TILE]);
    for t0 in (0..samples).step_by(FIELD_TILE) {
        let tile = &points[t0..(t0 + FIELD_TILE).min(samples)];
        let len = tile.len();
        for (k, (c, f)) in fields.iter().enumerate() {
            for (slot, f) in [(2 * k, f[0]), (2 * k + 1, f[1])] {
                let (ua, ub) = unit[2 * slot * FIELD_TILE..2 * (slot + 1) * FIELD_TILE]
                    .split_at_mut(FIELD_TILE);
                for ((p, ua), ub) in tile.iter().zip(ua.iter_mut()).zip(ub.iter_mut()) {
                    let (rx, ry) = (p[0] - c[0], p[1] - c[1]);
                    let r2 = rx * rx + ry * ry;
                    let k0 = -(f[0] * rx + f[1] * ry) / (r2 * r2);
                    *ua = k0 * (rx * rx - ry * ry);
                    *ub = k0 * 2.0 * rx * ry;
                }
            }
        }
        for (q, v) in basis.iter().enumerate() {
            ra[..len].fill(0.0);
            rb[..len].fill(0.0);
            for slot in 0..slots {
                let vj = v[slot];
                let (ua, ub) =
                    unit[2 * slot * FIELD_TILE..2 * (slot + 1) * FIELD_TILE].split_at(FIELD_TILE);
                for (((ra, rb), ua), ub) in ra[..len]
                    .iter_mut()
                    .zip(rb[..len].iter_mut())
                    .zip(ua)
                    .zip(ub)
                {
                    *ra += vj * ua;
                    *rb += vj * ub;
                }
            }
            let at = q * samples + t0;
            for (out, v) in alpha[at..at + len].iter_mut().zip(&ra[..len]) {
                *out = *v as f32;
            }
            for (out, v) in beta[at..at + len].iter_mut().zip(&rb[..len]) {
                *out = *v as f32;
            }
        }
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
/// included), kept by [`model`] so that [`normal_equations`] needs no second pass over the field.
#[derive(Default)]
pub(super) struct Slopes {
    pub(super) ga: Vec<f32>,
    pub(super) gb: Vec<f32>,
}

/// Samples per tile of [`model`].
const MODEL_TILE: usize = 512;

/// Model intensities per pixel; where asked, the per-sample slopes for [`normal_equations`].
pub(super) fn model(
    resp: &Responses,
    y: &[f64],
    kappa: f64,
    mut slopes: Option<&mut Slopes>,
) -> Vec<f64> {
    let (m, n) = (resp.params, resp.samples);
    let yq: Vec<f32> = y.iter().take(m).map(|v| (kappa * v) as f32).collect();
    let pk = (std::f64::consts::PI * kappa) as f32;
    let mut i = vec![0f32; n];
    if let Some(sl) = slopes.as_deref_mut() {
        sl.ga.resize(n, 0.0);
        sl.gb.resize(n, 0.0);
    }
    // A tile of samples at a time, A and B in fringe orders (N = sqrt(A^2 + B^2)) kept in cache.
    let (mut a, mut b) = ([0f32; MODEL_TILE], [0f32; MODEL_TILE]);
    for t0 in (0..n).step_by(MODEL_TILE) {
        let span = t0..(t0 + MODEL_TILE).min(n);
        let len = span.len();
        let (a, b) = (&mut a[..len], &mut b[..len]);
        a.fill(0.0);
        b.fill(0.0);
        // Four unknowns a pass (the sums in the same order as one at a time: the same bits),
        // then the rest one at a time.
        let rows = |q: usize| {
            let at = q * n + t0;
            (&resp.alpha[at..at + len], &resp.beta[at..at + len])
        };
        let mut q = 0;
        while q + 4 <= m {
            let ((a0, b0), (a1, b1), (a2, b2), (a3, b3)) =
                (rows(q), rows(q + 1), rows(q + 2), rows(q + 3));
            let y = [yq[q], yq[q + 1], yq[q + 2], yq[q + 3]];
            for s in 0..len {
                a[s] = a[s] + a0[s] * y[0] + a1[s] * y[1] + a2[s] * y[2] + a3[s] * y[3];
                b[s] = b[s] + b0[s] * y[0] + b1[s] * y[1] + b2[s] * y[2] + b3[s] * y[3];
            }
            q += 4;
        }
        for q in q..m {
            let (al, be) = rows(q);
            for (((a, b), al), be) in a.iter_mut().zip(b.iter_mut()).zip(al).zip(be) {
                *a += al * yq[q];
                *b += be * yq[q];
            }
        }
        let i = &mut i[span.clone()];
        match slopes.as_deref_mut() {
            None => {
                for ((i, a), b) in i.iter_mut().zip(&*a).zip(&*b) {
                    let t = (a * a + b * b).sqrt();
                    // sin^2(pi N) = (1 - cos(2 pi N)) / 2.
                    *i = 0.5 * (1.0 - sin_cos_turns(t).1);
                }
            }
            Some(sl) => {
                let (ga, gb) = (&mut sl.ga[span.clone()], &mut sl.gb[span]);
                for s in 0..len {
                    let t = (a[s] * a[s] + b[s] * b[s]).sqrt();
                    let (s2, c2) = sin_cos_turns(t);
                    i[s] = 0.5 * (1.0 - c2);
                    // d sin^2(pi N) = sin(2 pi N) pi dN, dN = kappa (A dA + B dB) / N.
                    let f = if t > 0.0 { s2 * pk / t } else { 0.0 };
                    ga[s] = f * a[s];
                    gb[s] = f * b[s];
                }
            }
        }
    }
    if let Some(sl) = slopes {
        let inv = 1.0 / resp.group as f32;
        sl.ga[resp.single..].iter_mut().for_each(|v| *v *= inv);
        sl.gb[resp.single..].iter_mut().for_each(|v| *v *= inv);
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

/// Pixels per tile of [`normal_equations`]: the tile's Jacobian rows (up to a dozen unknowns)
/// stay in the first-level cache.
const TILE: usize = 256;

/// Gauss-Newton's normal equations of the residuals `r = O - a - b I`: `J^T J` and `J^T r`
/// (with the gain `b` in), from [`model`]'s slopes at the intensities `i` (per pixel).
///
/// The Jacobian `dI_p / dy_q` is built a tile of pixels at a time and its products summed in
/// single precision within the tile, in double across tiles: no whole Jacobian is stored or
/// read back, and the sums run over sixteen lanes. The step only needs a direction; every
/// step's cost is judged in double precision.
pub(super) fn normal_equations(
    resp: &Responses,
    sl: &Slopes,
    i: &[f64],
    a: f64,
    b: f64,
) -> (Vec<Vec<f64>>, Vec<f64>) {
    let (m, n) = (resp.params, resp.samples);
    let pixels = resp.observed.len();
    let (single, grouped) = (resp.single, pixels - resp.single);
    let mut jtj = vec![vec![0.0; m]; m];
    let mut jtr = vec![0.0; m];
    let mut jt = vec![0f32; m * TILE];
    let mut rt = [0f32; TILE];
    let mut p0 = 0;
    while p0 < pixels {
        // Tiles do not straddle the single and the supersampled pixels.
        let p1 = (p0 + TILE).min(if p0 < single { single } else { pixels });
        let len = p1 - p0;
        // The tile's samples: one run in the single part, `group` runs in the other.
        let runs = if p0 < single { 1 } else { resp.group };
        let run_start = |k: usize| {
            if p0 < single {
                p0
            } else {
                single + k * grouped + (p0 - single)
            }
        };
        for q in 0..m {
            let row = &mut jt[q * TILE..q * TILE + len];
            let (al, be) = (
                &resp.alpha[q * n..(q + 1) * n],
                &resp.beta[q * n..(q + 1) * n],
            );
            row.fill(0.0);
            for s0 in (0..runs).map(run_start) {
                let span = s0..s0 + len;
                for ((((r, ga), gb), al), be) in row
                    .iter_mut()
                    .zip(&sl.ga[span.clone()])
                    .zip(&sl.gb[span.clone()])
                    .zip(&al[span.clone()])
                    .zip(&be[span])
                {
                    *r += ga * al + gb * be;
                }
            }
        }
        for ((r, o), v) in rt.iter_mut().zip(&resp.observed[p0..p1]).zip(&i[p0..p1]) {
            *r = (o - a - b * v) as f32;
        }
        for q in 0..m {
            let jq = &jt[q * TILE..q * TILE + len];
            jtr[q] += dot32(jq, &rt[..len]);
            for s in 0..=q {
                jtj[q][s] += dot32(jq, &jt[s * TILE..s * TILE + len]);
            }
        }
        p0 = p1;
    }
    for q in 0..m {
        jtr[q] *= b;
        for s in 0..=q {
            let v = b * b * jtj[q][s];
            jtj[q][s] = v;
            jtj[s][q] = v;
        }
    }
    (jtj, jtr)
}

/// `sum x_i y_i` over sixteen single-precision running sums (a reduction the compiler can
/// vectorise; the order is fixed, so the result is too), returned in double.
fn dot32(x: &[f32], y: &[f32]) -> f64 {
    let mut acc = [0f32; 16];
    let (xc, yc) = (x.chunks_exact(16), y.chunks_exact(16));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        for k in 0..16 {
            acc[k] += a[k] * b[k];
        }
    }
    let tail: f64 = xr.iter().zip(yr).map(|(a, b)| (a * b) as f64).sum();
    acc.iter().map(|&v| v as f64).sum::<f64>() + tail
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
