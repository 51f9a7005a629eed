//! Sobol screening: the Sobol low-discrepancy sequence (direction numbers of S. Joe and
//! F. Y. Kuo, "Constructing Sobol sequences with better two-dimensional projections", SIAM
//! J. Sci. Comput. 30 (2008), their table `new-joe-kuo-6.21201`, first 16 dimensions), the
//! Saltelli design and the first-order and total sensitivity indices (Saltelli et al.,
//! "Variance based sensitivity analysis of model output", Comput. Phys. Commun. 181 (2010),
//! Table 2: Saltelli's estimator of S_i and Jansen's of S_Ti).

/// Dimensions of the sequence this module has direction numbers for.
pub const MAX_DIMS: usize = 16;

/// Most parameters a Saltelli design takes (two blocks of dimensions).
pub const MAX_PARAMETERS: usize = MAX_DIMS / 2;

/// (s, a, m_1..m_s) of dimensions 2..=16 (dimension 1 is the van der Corput sequence).
const JOE_KUO: [(u32, u32, &[u32]); MAX_DIMS - 1] = [
    (1, 0, &[1]),
    (2, 1, &[1, 3]),
    (3, 1, &[1, 3, 1]),
    (3, 2, &[1, 1, 1]),
    (4, 1, &[1, 1, 3, 3]),
    (4, 4, &[1, 3, 5, 13]),
    (5, 2, &[1, 1, 5, 5, 17]),
    (5, 4, &[1, 1, 5, 5, 5]),
    (5, 7, &[1, 1, 7, 11, 19]),
    (5, 11, &[1, 1, 5, 1, 1]),
    (5, 13, &[1, 1, 1, 3, 11]),
    (5, 14, &[1, 3, 5, 5, 31]),
    (6, 1, &[1, 3, 3, 9, 7, 49]),
    (6, 13, &[1, 1, 1, 15, 21, 21]),
    (6, 16, &[1, 3, 1, 13, 27, 49]),
];

const BITS: usize = 32;

/// Direction numbers v_1..v_32 of dimension `d` (0-based), scaled by 2^32.
fn directions(d: usize) -> [u64; BITS] {
    let mut v = [0u64; BITS];
    if d == 0 {
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = 1u64 << (BITS - 1 - i);
        }
        return v;
    }
    let (s, a, m) = JOE_KUO[d - 1];
    let s = s as usize;
    for i in 0..s.min(BITS) {
        v[i] = (m[i] as u64) << (BITS - 1 - i);
    }
    for i in s..BITS {
        let mut x = v[i - s] ^ (v[i - s] >> s);
        for k in 1..s {
            if (a >> (s - 1 - k)) & 1 == 1 {
                x ^= v[i - k];
            }
        }
        v[i] = x;
    }
    v
}

/// The first `count` points of the `dims`-dimensional Sobol sequence in [0, 1)^dims
/// (Gray-code order, the point at the origin included first).
pub fn sequence(count: usize, dims: usize) -> Vec<Vec<f64>> {
    assert!(
        dims <= MAX_DIMS,
        "Sobol sequence: at most {MAX_DIMS} dimensions"
    );
    let dirs: Vec<[u64; BITS]> = (0..dims).map(directions).collect();
    let mut x = vec![0u64; dims];
    let scale = (1u64 << BITS) as f64;
    let mut out = Vec::with_capacity(count);
    for k in 0..count {
        out.push(x.iter().map(|&xi| xi as f64 / scale).collect());
        // The next point flips the direction number of the lowest zero bit of k.
        let c = (!k).trailing_zeros() as usize;
        for (xi, v) in x.iter_mut().zip(&dirs) {
            *xi ^= v[c.min(BITS - 1)];
        }
    }
    out
}

/// The Saltelli design of `n` base samples for `d` parameters in [0, 1]^d: the rows of A,
/// then of B, then of each A_B^(i) (A with column i from B), n (d + 2) points in all. A and B
/// are the two halves of a 2d-dimensional Sobol sequence (its origin skipped).
pub fn saltelli(n: usize, d: usize) -> Vec<Vec<f64>> {
    assert!(
        d <= MAX_PARAMETERS,
        "Saltelli design: at most {MAX_PARAMETERS} parameters"
    );
    let s = sequence(n + 1, 2 * d);
    let a: Vec<Vec<f64>> = s[1..].iter().map(|p| p[..d].to_vec()).collect();
    let b: Vec<Vec<f64>> = s[1..].iter().map(|p| p[d..].to_vec()).collect();
    let mut out = a.clone();
    out.extend(b.iter().cloned());
    for i in 0..d {
        for (ra, rb) in a.iter().zip(&b) {
            let mut p = ra.clone();
            p[i] = rb[i];
            out.push(p);
        }
    }
    out
}

/// First-order and total indices (S_i, S_Ti) of each parameter from the outputs of a
/// [`saltelli`] design of `n` base samples (in its order). NaN where the output does not vary.
pub fn indices(f: &[f64], n: usize, d: usize) -> Vec<(f64, f64)> {
    let fa = &f[..n];
    let fb = &f[n..2 * n];
    let all = &f[..2 * n];
    let mean = all.iter().sum::<f64>() / (2 * n) as f64;
    let var = all.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (2 * n) as f64;
    (0..d)
        .map(|i| {
            let fab = &f[(2 + i) * n..(3 + i) * n];
            let s1 = (0..n).map(|j| fb[j] * (fab[j] - fa[j])).sum::<f64>() / n as f64 / var;
            let st = (0..n).map(|j| (fa[j] - fab[j]).powi(2)).sum::<f64>() / (2 * n) as f64 / var;
            if var > 0.0 {
                (s1, st)
            } else {
                (f64::NAN, f64::NAN)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_dimension_fills_each_dyadic_interval_once() {
        // A (0, 1)-sequence in each coordinate: the first 2^k points put exactly one point
        // in each interval [j / 2^k, (j + 1) / 2^k).
        let pts = sequence(1024, MAX_DIMS);
        for d in 0..MAX_DIMS {
            for k in [1u32, 4, 10] {
                let m = 1usize << k;
                let mut hits = vec![0; m];
                for p in &pts[..m] {
                    hits[(p[d] * m as f64) as usize] += 1;
                }
                assert!(hits.iter().all(|&h| h == 1), "dimension {d}, 2^{k}");
            }
        }
    }

    #[test]
    fn two_dimensional_projections_are_nets() {
        // Dimensions 1 and 2 form a (0, 2)-sequence: 2^k points, one per elementary box of
        // area 2^-k (2^a x 2^b with a + b = k).
        let pts = sequence(256, 2);
        for a in 0..=8u32 {
            let (nx, ny) = (1usize << a, 1usize << (8 - a));
            let mut hits = vec![0; nx * ny];
            for p in &pts {
                hits[(p[0] * nx as f64) as usize * ny + (p[1] * ny as f64) as usize] += 1;
            }
            assert!(hits.iter().all(|&h| h == 1), "boxes {nx} x {ny}");
        }
    }

    #[test]
    fn indices_of_a_linear_model_are_its_variance_shares() {
        // f = 3 x1 + 1 x2 + 0 x3 with uniform inputs: S_i = S_Ti = a_i^2 / sum a^2.
        let (n, d) = (1024, 3);
        let design = saltelli(n, d);
        assert_eq!(design.len(), n * (d + 2));
        let f: Vec<f64> = design.iter().map(|x| 3.0 * x[0] + x[1]).collect();
        let s = indices(&f, n, d);
        for (i, want) in [0.9, 0.1, 0.0].into_iter().enumerate() {
            assert!((s[i].0 - want).abs() < 0.03, "S_{i} = {}", s[i].0);
            assert!((s[i].1 - want).abs() < 0.03, "S_T{i} = {}", s[i].1);
        }
    }
}
