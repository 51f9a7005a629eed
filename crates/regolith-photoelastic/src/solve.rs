//! Contact forces from a disk's fringes: the inverse of [`crate::stress`] for one disk.
//!
//! The unknowns are the normal and tangential force of each contact, restricted to the null
//! space of force and torque balance (2z - 3 unknowns). The stress is linear in them; only the
//! intensity `I = sin^2(pi N)` is not. Per-pixel residuals `O - (a + b I)` inside 0.96 R, away
//! from small discs around the contacts, are minimised by Levenberg-Marquardt with the
//! analytic Jacobian `dI/dy = sin(2 pi N) pi dN/dy`; the gain `b` and offset `a` are refitted
//! in closed form at each iteration. The fit starts from several force scales (fringe orders
//! give local minima) and keeps the best; normal forces stay compressive.
//!
//! Coordinates are pixels (x right, y down); the caller turns angles into the physical frame.

// Small dense linear algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

/// Shapes tried at each starting scale (the all-normal one and perturbations of it).
pub const SHAPES: usize = 6;

/// Fraction of the radius inside which pixels are fitted.
pub const FIT_MASK: f64 = 0.96;

/// Radius of the disc left out around each contact point, in disk radii (the point-load field
/// is singular there).
pub const CONTACT_EXCLUSION: f64 = 0.12;

/// A disk to solve: its pixels, its contacts and the optics.
#[derive(Clone, Debug)]
pub struct DiskProblem {
    /// Centre [px].
    pub centre: [f64; 2],
    /// Radius [px].
    pub radius: f64,
    /// Contact angles on the rim, pixel frame (atan2 of dy down, dx) [rad].
    pub betas: Vec<f64>,
    /// Fringe value [N/m per fringe].
    pub fsigma: f64,
    /// Pixels per metre.
    pub px_per_m: f64,
    /// Samples per pixel along each axis in the model (as the camera's supersampling).
    pub supersample: usize,
    /// Contacts whose angle the fit may refine (found on the rim, not between centres); empty:
    /// none.
    pub free: Vec<bool>,
    /// A guess of each contact's share of the normal force (the square root of its contact
    /// G^2 above the rim's floor: the gradient grows as the force), mean 1; empty: equal
    /// shares.
    pub shape: Vec<f64>,
    /// Direction (pixel frame, unit) of a body force the contacts balance besides each other:
    /// gravity in a vertical cell (`[0, 1]`: down the picture). `None`: the contacts balance
    /// alone.
    pub body: Option<[f64; 2]>,
}

/// The forces found for one disk.
#[derive(Clone, Debug, PartialEq)]
pub struct DiskSolution {
    /// Normal force of each contact, compression positive [N].
    pub normal: Vec<f64>,
    /// Tangential force of each contact, pixel frame (counter-clockwise on screen) [N].
    pub tangential: Vec<f64>,
    /// Root-mean-square residual over the fitted pixels (image units).
    pub residual: f64,
    /// Gain b and offset a of `a + b I`.
    pub gain: f64,
    /// Offset.
    pub offset: f64,
    /// Pixels fitted.
    pub pixels: usize,
    /// Standard deviation of the fitted pixels' observed values (what a fit that explains
    /// nothing leaves as its residual).
    pub spread: f64,
    /// Levenberg-Marquardt iterations of the kept start.
    pub iterations: usize,
    /// The body force along [`DiskProblem::body`] [N] (0 without one).
    pub body: f64,
}

impl DiskSolution {
    /// Normal and tangential force of each contact interleaved, then the body force: a start
    /// for [`solve_disk_warm`] that keeps the whole balance.
    pub fn forces(&self) -> Vec<f64> {
        self.normal
            .iter()
            .zip(&self.tangential)
            .flat_map(|(n, t)| [*n, *t])
            .chain([self.body])
            .collect()
    }
}

/// An orthonormal basis of the null space of the 3 x 2z balance matrix (columns), as rows of
/// length 2z: `x = sum_m y_m v_m`. Unknown 2k is the normal force of contact k, 2k + 1 its
/// tangential force.
pub fn balance_null_space(betas: &[f64]) -> Vec<Vec<f64>> {
    balance_null_space_with(betas, None)
}

/// As [`balance_null_space`], with one more unknown where `body` is given: a force along the
/// unit vector `body` (pixel frame) on the disk that no contact carries, the disk's weight (and
/// inertia) in a vertical cell; its coordinate is the last of each row.
pub fn balance_null_space_with(betas: &[f64], body: Option<[f64; 2]>) -> Vec<Vec<f64>> {
    let n = 2 * betas.len() + usize::from(body.is_some());
    let mut rows: Vec<Vec<f64>> = vec![vec![0.0; n]; 3];
    if let Some(g) = body {
        rows[0][n - 1] = g[0];
        rows[1][n - 1] = g[1];
    }
    for (k, b) in betas.iter().enumerate() {
        let (s, c) = b.sin_cos();
        // Force on the disk: n (-e) + t (e rotated +90 deg), e = (cos b, sin b).
        rows[0][2 * k] = -c;
        rows[0][2 * k + 1] = -s;
        rows[1][2 * k] = -s;
        rows[1][2 * k + 1] = c;
        rows[2][2 * k + 1] = 1.0;
    }
    // Gram-Schmidt over the constraint rows, then over unit vectors: the unit vectors' parts
    // orthogonal to every earlier vector span the null space.
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let push = |v: &[f64], basis: &mut Vec<Vec<f64>>| -> bool {
        let mut w = v.to_vec();
        for _ in 0..2 {
            for b in basis.iter() {
                let d: f64 = w.iter().zip(b).map(|(x, y)| x * y).sum();
                w.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
            }
        }
        let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > 1e-8 {
            basis.push(w.iter().map(|x| x / norm).collect());
            true
        } else {
            false
        }
    };
    for r in &rows {
        push(r, &mut basis);
    }
    let mut null = Vec::new();
    for i in 0..n {
        let mut e = vec![0.0; n];
        e[i] = 1.0;
        if push(&e, &mut basis) {
            null.push(basis.last().cloned().unwrap_or_default());
        }
    }
    null
}

/// Pixels nearer a contact point than this many radii get the model's supersampling (the
/// fringes crowd there); the rest, where a fringe spans many pixels, one sample at the centre.
pub const SUPERSAMPLE_REACH: f64 = 0.5;

/// Per-sample linear responses of A = sxx - syy and B = 2 sxy to each null-space unknown, in
/// pixel units (the field of a 1 N force at pixel distances, without the factor 2/pi).
///
/// Stored unknown-major (`alpha[q * samples + s]`) in `f32`: the model's loops then run over
/// samples with no reduction, which the compiler turns into wide vector arithmetic; single
/// precision keeps the intensity to about 1e-6 at the fringe orders fitted (see the tests).
struct Responses {
    alpha: Vec<f32>,
    beta: Vec<f32>,
    params: usize,
    samples: usize,
    /// Pixels `0..single` have one sample each (samples `0..single`); every later pixel has
    /// `group` samples (the supersampled pixels near contacts), sample `k` of grouped pixel
    /// `g` at `single + k * (pixels - single) + g`: a pixel's mean is then a sum of `group`
    /// contiguous runs, which vectorises.
    single: usize,
    group: usize,
    /// Observed values, in the same pixel order.
    observed: Vec<f64>,
}

fn responses(
    problem: &DiskProblem,
    basis: &[Vec<f64>],
    plane: &[f32],
    w: usize,
    h: usize,
    stride: usize,
) -> Responses {
    let params = basis.len();
    let fine = problem.supersample.max(1);
    let r = problem.radius;
    let contacts: Vec<[f64; 2]> = problem
        .betas
        .iter()
        .map(|b| {
            [
                problem.centre[0] + r * b.cos(),
                problem.centre[1] + r * b.sin(),
            ]
        })
        .collect();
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
            if nearest2 < exclude2 {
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
fn sin_cos_turns(t: f32) -> (f32, f32) {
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
struct Slopes {
    ga: Vec<f32>,
    gb: Vec<f32>,
}

/// Model intensities per pixel; where asked, the per-sample slopes for [`jacobian`].
fn model(resp: &Responses, y: &[f64], kappa: f64, slopes: Option<&mut Slopes>) -> Vec<f64> {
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
fn jacobian(resp: &Responses, sl: &Slopes, jac: &mut Vec<f32>) {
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
fn dot<T: Copy + Into<f64>>(x: &[f32], y: &[T]) -> f64 {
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

/// `a` and `b` of `O ~ a + b I` by least squares, and the sum of squared residuals.
fn gain_offset(observed: &[f64], i: &[f64]) -> (f64, f64, f64) {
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
fn sum_by(x: &[f64], y: &[f64], f: impl Fn(f64, f64) -> f64) -> f64 {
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

fn solve_linear(mut m: Vec<Vec<f64>>, mut v: Vec<f64>) -> Option<Vec<f64>> {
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
struct Fit {
    /// Relative decrease of the cost below which a descent stops, and its most iterations
    /// (looser on the coarse pixels, whose minima only seed the fine fit).
    tolerance: f64,
    iterations: usize,
    basis: Vec<Vec<f64>>,
    resp: Responses,
    kappa: f64,
    z: usize,
}

impl Fit {
    fn new(problem: &DiskProblem, plane: &[f32], w: usize, h: usize, stride: usize) -> Option<Fit> {
        let z = problem.betas.len();
        if z < 2 {
            return None;
        }
        let basis = balance_null_space_with(&problem.betas, problem.body);
        if basis.is_empty() {
            return None;
        }
        let resp = responses(problem, &basis, plane, w, h, stride);
        if resp.observed.len() < 4 * basis.len() + 8 {
            return None;
        }
        // N = kappa sqrt(A^2 + B^2) with A, B in pixel units of a 1 N force.
        let kappa = (2.0 / std::f64::consts::PI) * problem.px_per_m / problem.fsigma;
        let coarse = stride > 1;
        Some(Fit {
            tolerance: if coarse { 1e-6 } else { 1e-9 },
            iterations: if coarse { 30 } else { MAX_ITERATIONS },
            basis,
            resp,
            kappa,
            z,
        })
    }

    /// Forces (normal, tangential interleaved) of null-space coordinates.
    fn to_forces(&self, y: &[f64]) -> Vec<f64> {
        (0..2 * self.z)
            .map(|j| self.basis.iter().zip(y).map(|(v, c)| v[j] * c).sum())
            .collect()
    }

    /// Null-space coordinates of forces (their balanced part).
    fn of_forces(&self, x: &[f64]) -> Vec<f64> {
        self.basis
            .iter()
            .map(|v| v.iter().zip(x).map(|(a, b)| a * b).sum())
            .collect()
    }

    /// The body force of null-space coordinates (0 without one).
    fn body_force(&self, y: &[f64]) -> f64 {
        let n = 2 * self.z;
        self.basis
            .iter()
            .zip(y)
            .map(|(v, c)| v.get(n).map_or(0.0, |b| b * c))
            .sum()
    }

    /// Normal forces push (the body force, weight and inertia together, may take either sign).
    fn compressive(&self, y: &[f64]) -> bool {
        self.to_forces(y).chunks(2).all(|p| p[0] >= -1e-9)
    }

    fn cost(&self, y: &[f64]) -> f64 {
        gain_offset(&self.resp.observed, &model(&self.resp, y, self.kappa, None)).2
    }

    /// Levenberg-Marquardt from `y`: the cost, the coordinates and the iterations taken.
    fn descend(&self, start: Vec<f64>) -> (f64, Vec<f64>, usize) {
        let (resp, kappa, m) = (&self.resp, self.kappa, self.basis.len());
        let pixels = resp.observed.len();
        let (mut slopes, mut trial_slopes) = (Slopes::default(), Slopes::default());
        let mut jac = Vec::new();
        let mut y = start;
        let mut i_model = model(resp, &y, kappa, Some(&mut slopes));
        let (mut a, mut b, mut cost) = gain_offset(&resp.observed, &i_model);
        let mut lambda = 1e-3;
        let mut iterations = 0;
        let mut residual = vec![0.0; pixels];
        for it in 0..self.iterations {
            iterations = it + 1;
            // Normal equations of the Gauss-Newton step with b fixed.
            jacobian(resp, &slopes, &mut jac);
            for ((r, o), i) in residual.iter_mut().zip(&resp.observed).zip(&i_model) {
                *r = o - a - b * i;
            }
            let mut jtj = vec![vec![0.0; m]; m];
            let mut jtr = vec![0.0; m];
            for q in 0..m {
                let jq = &jac[q * pixels..(q + 1) * pixels];
                jtr[q] = b * dot(jq, &residual);
                for s in 0..=q {
                    let v = b * b * dot(jq, &jac[s * pixels..(s + 1) * pixels]);
                    jtj[q][s] = v;
                    jtj[s][q] = v;
                }
            }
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
                let (ta, tb, tc) = gain_offset(&resp.observed, &ti);
                if tc < cost {
                    let rel = (cost - tc) / cost.max(1e-300);
                    y = trial;
                    (a, b, cost) = (ta, tb, tc);
                    i_model = ti;
                    std::mem::swap(&mut slopes, &mut trial_slopes);
                    lambda = (lambda * 0.3).max(1e-9);
                    improved = rel > self.tolerance;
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

    fn solution(&self, cost: f64, y: &[f64], iterations: usize) -> DiskSolution {
        let resp = &self.resp;
        let i_model = model(resp, y, self.kappa, None);
        let (a, b, _) = gain_offset(&resp.observed, &i_model);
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

/// Most Levenberg-Marquardt iterations of one descent.
const MAX_ITERATIONS: usize = 60;

/// Solves one disk of `plane` (`w` x `h`, the fringe channel, values 0..1) from the starting
/// force scales `scales` [N per contact, all normal], descending from the `descents` best starts.
pub fn solve_disk_from(
    problem: &DiskProblem,
    plane: &[f32],
    w: usize,
    h: usize,
    scales: &[f64],
    descents: usize,
) -> Option<DiskSolution> {
    let fit = Fit::new(problem, plane, w, h, 1)?;
    let (cost, y, iterations) = search(&fit, problem, scales, descents)?;
    Some(fit.solution(cost, &y, iterations))
}

/// The global search of [`solve_disk_from`] on a prepared fit: cost, coordinates, iterations.
fn search(
    fit: &Fit,
    problem: &DiskProblem,
    scales: &[f64],
    descents: usize,
) -> Option<(f64, Vec<f64>, usize)> {
    search_all(fit, ladder(fit, problem, scales), descents)
        .into_iter()
        .next()
}

/// Starts at each of `scales`: all-normal, shaped by the contacts' G^2, and random balanced
/// shapes; with their costs.
fn ladder(fit: &Fit, problem: &DiskProblem, scales: &[f64]) -> Vec<(f64, Vec<f64>)> {
    let z = fit.z;
    // The cost is wavy in the force scale (each fringe order is a valley): try a ladder of
    // all-normal starts, projected onto the balanced forces, and descend from the best few.
    let start_of = |scale: f64, shaped: bool| -> Vec<f64> {
        let guess: Vec<f64> = (0..2 * z)
            .map(|j| match (j % 2, shaped) {
                (0, true) => scale * problem.shape[j / 2],
                (0, false) => scale,
                _ => 0.0,
            })
            .collect();
        fit.of_forces(&guess)
    };
    let shaped = problem.shape.len() == z;
    // Each scale also in a few other balanced shapes: the all-normal shape turned by a seeded
    // random direction of the null space (fixed seed: the same disk gives the same answer).
    let mut rng = regolith_testbeds::shapes::SplitMix::new(0x5EED ^ z as u64);
    let mut ladder: Vec<(f64, Vec<f64>)> = Vec::new();
    for &s in scales {
        if shaped {
            let y = start_of(s, true);
            ladder.push((fit.cost(&y), y));
        }
        let y0 = start_of(s, false);
        let norm = y0.iter().map(|v| v * v).sum::<f64>().sqrt();
        for shape in 0..SHAPES {
            let y: Vec<f64> = y0
                .iter()
                .map(|v| {
                    if shape == 0 {
                        *v
                    } else {
                        v + 0.5 * norm * (rng.uniform() - 0.5)
                    }
                })
                .collect();
            if shape > 0 && !fit.compressive(&y) {
                continue;
            }
            ladder.push((fit.cost(&y), y));
        }
    }
    ladder
}

/// Descents from the `descents` cheapest `ladder` starts, best first.
fn search_all(
    fit: &Fit,
    mut ladder: Vec<(f64, Vec<f64>)>,
    descents: usize,
) -> Vec<(f64, Vec<f64>, usize)> {
    ladder.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, Vec<f64>, usize)> = ladder
        .into_iter()
        .take(descents)
        .map(|(_, start)| fit.descend(start))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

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
fn solve_disk_warm_at(
    problem: &DiskProblem,
    plane: &[f32],
    w: usize,
    h: usize,
    forces: &[f64],
    stride: usize,
) -> Option<DiskSolution> {
    warm_on(&Fit::new(problem, plane, w, h, stride)?, forces)
}

/// One descent of a prepared fit from given forces (as [`solve_disk_warm`]).
fn warm_on(fit: &Fit, forces: &[f64]) -> Option<DiskSolution> {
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

/// Refines the angles of the contacts marked `free` (found on the rim, not between two disk
/// centres): a pattern search on each angle in turn, steps of 4 down to 1/4 degree, each trial
/// a warm fit; keeps any trial that lowers the residual.
pub fn refine_angles(
    problem: &DiskProblem,
    plane: &[f32],
    w: usize,
    h: usize,
    first: DiskSolution,
    stride: usize,
) -> (DiskProblem, DiskSolution) {
    let mut p = problem.clone();
    let mut best = first;
    let free: Vec<usize> = (0..p.betas.len())
        .filter(|&k| p.free.get(k) == Some(&true))
        .collect();
    if free.is_empty() {
        return (p, best);
    }
    let mut step = 4f64.to_radians();
    while step >= 0.25f64.to_radians() - 1e-12 {
        for &k in &free {
            for dir in [1.0, -1.0] {
                loop {
                    let mut trial = p.clone();
                    trial.betas[k] += dir * step;
                    match solve_disk_warm_at(&trial, plane, w, h, &best.forces(), stride) {
                        Some(s) if s.residual < best.residual => {
                            p = trial;
                            best = s;
                        }
                        _ => break,
                    }
                }
            }
        }
        step *= 0.5;
    }
    (p, best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fast_sine_and_cosine_are_the_library_ones() {
        for k in -2000..2000 {
            // Single precision: compare at the argument as stored.
            let t = (k as f64 * 0.00731 + 0.1234) as f32;
            let (s, c) = sin_cos_turns(t);
            let (es, ec) = (std::f64::consts::TAU * t as f64).sin_cos();
            assert!(
                (s as f64 - es).abs() < 1e-6 && (c as f64 - ec).abs() < 1e-6,
                "{t}: {s} {es} {c} {ec}"
            );
        }
    }

    #[test]
    fn null_space_vectors_balance_force_and_torque() {
        let betas = [0.3, 1.9, 3.5, 5.0];
        let basis = balance_null_space(&betas);
        assert_eq!(basis.len(), 2 * betas.len() - 3);
        for v in &basis {
            let (mut fx, mut fy, mut t) = (0.0, 0.0, 0.0);
            for (k, b) in betas.iter().enumerate() {
                let (s, c) = b.sin_cos();
                let (n, tt) = (v[2 * k], v[2 * k + 1]);
                fx += -n * c - tt * s;
                fy += -n * s + tt * c;
                t += tt;
            }
            assert!(fx.abs() < 1e-12 && fy.abs() < 1e-12 && t.abs() < 1e-12);
        }
    }
}

/// Starting force scales per contact [N]: 0.1 to 8 times the diametric force that gives one
/// fringe at the centre of a disk of radius `radius_m` (`pi R f_sigma / 4`), 40 steps of 12%
/// (fringe orders make the cost wavy in the force scale).
pub fn fringe_scales(fsigma: f64, radius_m: f64) -> Vec<f64> {
    let one = std::f64::consts::PI * radius_m * fsigma / 4.0;
    (0..40).map(|k| 0.1 * one * 1.1166f64.powi(k)).collect()
}

/// A test disk: a pair of forces of 1 N at `alpha` from the normals, at 0.5 rad and opposite
/// on a 7 mm disk of 50 px, rendered dark-field with one sample a pixel (fsigma 140) in a
/// 112 px square; the plane and the matching problem (pixel frame, no body force).
#[cfg(test)]
pub(crate) fn rendered_pair(alpha: f64) -> (Vec<f32>, DiskProblem) {
    use crate::render::{render, Camera, Colour, Disk, Optics, Scene, View};
    use crate::stress::{Field, RimContact};
    let (r, fs, rp) = (0.007, 140.0, 50.0);
    let ppm = rp / r;
    let c = [0.5, 0.5 + std::f64::consts::PI].map(|beta| RimContact {
        beta,
        force: 1.0,
        alpha,
    });
    let disk = Disk {
        centre: [0.0, 0.0],
        radius: r,
        loads: c.iter().map(|k| k.load([0.0, 0.0], r)).collect(),
    };
    let half = 56.0 / ppm;
    let view = View {
        top_left: [-half, half],
        px_per_m: ppm,
        width: 112,
        height: 112,
    };
    let pic = render(
        &Scene {
            disks: vec![disk],
            ..Scene::default()
        },
        &view,
        &Optics {
            fsigma: [fs; 3],
            field: Field::Dark,
            colour: Colour::Mono,
        },
        &Camera {
            supersample: 1,
            ..Camera::default()
        },
    );
    let problem = DiskProblem {
        centre: [56.0, 56.0],
        radius: rp,
        betas: c.iter().map(|k| -k.beta).collect(),
        fsigma: fs,
        px_per_m: ppm,
        supersample: 1,
        free: Vec::new(),
        shape: Vec::new(),
        body: None,
    };
    (crate::images::channel(&pic, 0), problem)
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
        let resp = responses(&problem, &basis, &plane, 112, 112, 1);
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

/// The G^2 force scale of a disk: the force sum whose diametric load gives the disk's G^2
/// (per radius), from a calibration rendered at its radius in pixels, divided over its
/// contacts; `None` where the G^2 is off the calibration's rising part.
pub fn g2_scale(problem: &DiskProblem, plane: &[f32], w: usize, h: usize) -> Option<f64> {
    use crate::centres::Centre;
    let c = Centre {
        x: problem.centre[0],
        y: problem.centre[1],
        r: problem.radius,
        edge: false,
        id: None,
    };
    let g = crate::gradient::disk_g2(plane, w, h, &c).g2_per_radius;
    let radius_m = problem.radius / problem.px_per_m;
    let one = std::f64::consts::PI * radius_m * problem.fsigma / 4.0;
    // G^2 per radius depends on the force only through F / (R f_sigma): one calibration in
    // units of `one` serves every disk of the same size in pixels (rounded to whole pixels, so
    // the answer does not depend on which disk asked first).
    let units = calibration(problem.radius.round().max(5.0), problem.supersample);
    let points: Vec<(f64, f64)> = units.iter().map(|&(k, g)| (k * one, g)).collect();
    // Interpolate on the rising part; a diametric pair's force sum is twice its force.
    let mut prev = (0.0, 0.0);
    for &(force, g2) in &points {
        if g2 < prev.1 {
            break;
        }
        if g <= g2 {
            let t = (g - prev.1) / (g2 - prev.1).max(1e-300);
            let sum = 2.0 * (prev.0 + t * (force - prev.0));
            return Some(sum / problem.betas.len().max(1) as f64);
        }
        prev = (force, g2);
    }
    None
}

/// G^2 per radius of a diametric load of 0.4 to 6.4 times `one` (the force of one fringe at the
/// centre) on a disk of `radius_px` pixels, `supersample` samples per pixel: rendered once per
/// size and kept.
fn calibration(radius_px: f64, supersample: usize) -> Vec<(f64, f64)> {
    use crate::calibrate::diametric;
    use crate::render::{Camera, Colour, Optics};
    use crate::stress::Field;
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    type Table = HashMap<(u64, usize), Vec<(f64, f64)>>;
    static CACHE: OnceLock<Mutex<Table>> = OnceLock::new();
    let key = (radius_px.to_bits(), supersample);
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(v) = cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
        return v;
    }
    // Any radius and fringe value will do: the curve depends on F / (R f_sigma) only.
    let (radius_m, fsigma) = (0.007, 140.0);
    let one = std::f64::consts::PI * radius_m * fsigma / 4.0;
    let ks: Vec<f64> = (1..=16).map(|k| 0.4 * k as f64).collect();
    let forces: Vec<f64> = ks.iter().map(|k| k * one).collect();
    let optics = Optics {
        fsigma: [fsigma; 3],
        field: Field::Dark,
        colour: Colour::Mono,
    };
    let camera = Camera {
        supersample: supersample as u32,
        ..Camera::default()
    };
    let points = diametric(radius_m, radius_px, &optics, &camera, &forces);
    let table: Vec<(f64, f64)> = ks
        .iter()
        .zip(&points)
        .map(|(&k, p)| (k, p.g2_per_radius))
        .collect();
    if let Ok(mut c) = cache.lock() {
        c.insert(key, table.clone());
    }
    table
}

/// Solves a disk the way a user would ([`solve_disk`]), returning the fit only.
pub fn solve_disk_auto(
    problem: &DiskProblem,
    plane: &[f32],
    w: usize,
    h: usize,
) -> Option<DiskSolution> {
    solve_disk(problem, plane, w, h).map(|(_, s)| s)
}

/// A contact whose G^2 shape (see [`DiskProblem::shape`], mean 1) is below this is weak: perhaps
/// a neighbour that touches without force.
pub const WEAK_SHAPE: f64 = 0.6;

/// Minima of `fit` (the whole problem `p`) found without its weak contacts: over-detected
/// contacts (neighbours touching without force, as the issue asks to keep) give the fit minima
/// that spread force onto them, away from the one that gives them none. The problem without
/// them is searched (its own G^2 scale, or the whole ladder), and its best answers, with zero
/// force on the weak contacts, descended in the whole problem. Empty where no contact is weak
/// or fewer than two are not.
fn sparse_minima(
    fit: &Fit,
    p: &DiskProblem,
    plane: &[f32],
    w: usize,
    h: usize,
    stride: usize,
    whole_ladder: bool,
) -> Vec<(f64, Vec<f64>, usize)> {
    if p.shape.len() != p.betas.len() {
        return Vec::new();
    }
    let strong: Vec<usize> = (0..p.betas.len())
        .filter(|&k| p.shape[k] >= WEAK_SHAPE)
        .collect();
    if strong.len() == p.betas.len() || strong.len() < 2 {
        return Vec::new();
    }
    let pick = |v: &[f64]| -> Vec<f64> { strong.iter().map(|&k| v[k]).collect() };
    let mean = strong.iter().map(|&k| p.shape[k]).sum::<f64>() / strong.len() as f64;
    let sub = DiskProblem {
        betas: pick(&p.betas),
        free: if p.free.is_empty() {
            Vec::new()
        } else {
            strong.iter().map(|&k| p.free[k]).collect()
        },
        shape: strong.iter().map(|&k| p.shape[k] / mean).collect(),
        ..p.clone()
    };
    let Some(sub_fit) = Fit::new(&sub, plane, w, h, stride) else {
        return Vec::new();
    };
    let scales: Vec<f64> = match g2_scale(&sub, plane, w, h) {
        Some(s) if !whole_ladder => [0.5, 0.7, 1.0, 1.4, 2.0].iter().map(|k| k * s).collect(),
        _ => fringe_scales(sub.fsigma, sub.radius / sub.px_per_m),
    };
    search_all(&sub_fit, ladder(&sub_fit, &sub, &scales), 2)
        .into_iter()
        .map(|(_, y, _)| {
            let forces = sub_fit.to_forces(&y);
            let mut whole = vec![0.0; 2 * p.betas.len()];
            for (slot, &k) in strong.iter().enumerate() {
                whole[2 * k] = forces[2 * slot];
                whole[2 * k + 1] = forces[2 * slot + 1];
            }
            // The body force is the last coordinate where there is one.
            whole.push(sub_fit.body_force(&y));
            fit.descend(fit.of_forces(&whole))
        })
        .collect()
}

/// Coarse minima worth polishing on every pixel: those within [`POLISH_REACH`] of `best` (the
/// best coarse residual), each differing from every one kept before it by more than 2% of its
/// forces (starts that fell into the same minimum are polished once). In the order given.
fn distinct(minima: &[DiskSolution], best: f64) -> Vec<&DiskSolution> {
    let mut kept: Vec<&DiskSolution> = Vec::new();
    for m in minima.iter().filter(|m| m.residual <= POLISH_REACH * best) {
        let f = m.forces();
        let norm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
        let new = kept.iter().all(|k| {
            let d = k
                .forces()
                .iter()
                .zip(&f)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>();
            d.sqrt() > 0.02 * norm
        });
        if new {
            kept.push(m);
        }
    }
    kept
}

/// How much worse than the best coarse residual a coarse minimum may fit and still be polished
/// on every pixel: the coarse pixels rank minima well, if not perfectly.
pub const POLISH_REACH: f64 = 1.25;

/// Pixels of the coarse fits: every `COARSE`-th of each row and column of a disk of up to
/// [`COARSE_RADIUS`] pixels.
pub const COARSE: usize = 3;

/// Radius [px] up to which the coarse fits take every [`COARSE`]-th pixel; larger disks a
/// sparser grid of about as many pixels (their fringes are as many pixels wider).
pub const COARSE_RADIUS: f64 = 50.0;

/// The coarse stride of a disk of `radius` pixels, and the whole ladder's (one finer).
fn coarse_stride(radius: f64, whole_ladder: bool) -> usize {
    let s = ((radius / COARSE_RADIUS) * COARSE as f64)
        .round()
        .max(COARSE as f64) as usize;
    if whole_ladder {
        s - 1
    } else {
        s
    }
}

/// Solves a disk the way a user would, coarse to fine. On every [`COARSE`]-th pixel:
/// Levenberg-Marquardt from 0.5 to 2 times the G^2 force scale, also without the weak contacts
/// ([`sparse_minima`]); where that leaves a residual above half the spread of the observed
/// pixels (a fringe order missed), again from the whole ladder of [`fringe_scales`]; then the
/// angles of the contacts found on the rim refined ([`refine_angles`]) and, where they moved,
/// the other minima descended again at the new angles. Last, descents on every pixel from the
/// coarse answer and the next few distinct minima ([`distinct`]); the whole ladder where none
/// fits. Returns the problem with its refined angles and the fit.
pub fn solve_disk(
    problem: &DiskProblem,
    plane: &[f32],
    w: usize,
    h: usize,
) -> Option<(DiskProblem, DiskSolution)> {
    // Every minimum the coarse search found, best first.
    let coarse = |p: &DiskProblem, whole_ladder: bool| -> Vec<DiskSolution> {
        // The whole ladder on a finer grid: the coarse one can alias a fringe order away.
        let stride = coarse_stride(p.radius, whole_ladder);
        let Some(fit) = Fit::new(p, plane, w, h, stride) else {
            return Vec::new();
        };
        let radius_m = p.radius / p.px_per_m;
        let mut found = g2_scale(p, plane, w, h).map_or(Vec::new(), |s| {
            let scales: Vec<f64> = [0.5, 0.7, 1.0, 1.4, 2.0].iter().map(|k| k * s).collect();
            search_all(&fit, ladder(&fit, p, &scales), 4)
        });
        let spread = fit.solution(0.0, &vec![0.0; fit.basis.len()], 0).spread;
        let n = fit.resp.observed.len() as f64;
        if whole_ladder
            || found
                .first()
                .is_none_or(|f| (f.0 / n).sqrt() > 0.5 * spread)
        {
            let scales = fringe_scales(p.fsigma, radius_m);
            found.extend(search_all(&fit, ladder(&fit, p, &scales), 4));
            found.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        found.extend(sparse_minima(&fit, p, plane, w, h, stride, whole_ladder));
        found.sort_by(|a, b| a.0.total_cmp(&b.0));
        found.iter().map(|f| fit.solution(f.0, &f.1, f.2)).collect()
    };
    let minima = coarse(problem, false);
    let first = minima.first()?.clone();
    let stride = coarse_stride(problem.radius, false);
    let (mut p, mut s) = refine_angles(problem, plane, w, h, first, stride);
    if p.betas != problem.betas {
        // Angles found on the rim were rough: with the refined ones, the other minima again.
        if let Some(fit) = Fit::new(&p, plane, w, h, stride) {
            for other in distinct(&minima, minima[0].residual)
                .into_iter()
                .skip(1)
                .take(3)
            {
                if let Some(t) = warm_on(&fit, &other.forces()) {
                    if t.residual < s.residual {
                        s = t;
                    }
                }
            }
        }
        (p, s) = refine_angles(&p, plane, w, h, s, stride);
    }
    // Every pixel's fit, prepared once for all the polishing descents.
    let fine_fit = Fit::new(&p, plane, w, h, 1);
    let mut fine = fine_fit.as_ref().and_then(|f| warm_on(f, &s.forces()));
    // Where the best coarse minimum is not the best fine one, the next few distinct ones
    // that fit the coarse pixels nearly as well.
    let best_coarse = minima[0].residual;
    for other in distinct(&minima, best_coarse).into_iter().skip(1).take(3) {
        if fine.as_ref().is_some_and(|f| f.residual <= 0.5 * f.spread) {
            break;
        }
        if let Some(t) = fine_fit.as_ref().and_then(|f| warm_on(f, &other.forces())) {
            if fine.as_ref().is_none_or(|f| t.residual < f.residual) {
                fine = Some(t);
            }
        }
    }

    let good = |f: &Option<DiskSolution>| f.as_ref().is_some_and(|f| f.residual <= 0.5 * f.spread);
    if !good(&fine) {
        // The coarse pixels' best minima are not the fine one: the whole ladder, coarse, and
        // its best few polished on every pixel.
        let more = coarse(&p, true);
        for other in distinct(&more, best_coarse).into_iter().take(2) {
            if let Some(t) = fine_fit.as_ref().and_then(|f| warm_on(f, &other.forces())) {
                if fine.as_ref().is_none_or(|f| t.residual < f.residual) {
                    fine = Some(t);
                }
            }
            if good(&fine) {
                break;
            }
        }
    }
    fine.map(|f| (p, f))
}
