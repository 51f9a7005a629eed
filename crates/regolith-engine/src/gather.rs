//! The pair kernel's gather: each pair's relative state read from its two elements into small
//! contiguous arrays, so that the arithmetic loop after it vectorises.
//!
//! With AVX the grain state is first packed into one cache line per element
//! (`[x, y, vx, vy]` and `[radius, omega, 1/mass, 0]`). Four pairs then need sixteen vector
//! loads and a few in-register transposes instead of some fifty scalar loads, which made the
//! gather the largest part of the pair stage. The values are the same either way: the
//! differences and sums are the same IEEE operations on the same numbers.

use crate::grains::Grains;
use crate::team;

/// Pairs per block of the pair kernel.
pub(crate) const BLOCK: usize = 64;

/// One block's gathered grain state, in small contiguous arrays the arithmetic loop reads.
pub(crate) struct Gathered {
    pub dx: [f64; BLOCK],
    pub dy: [f64; BLOCK],
    pub dvx: [f64; BLOCK],
    pub dvy: [f64; BLOCK],
    pub ri: [f64; BLOCK],
    pub rj: [f64; BLOCK],
    pub wi: [f64; BLOCK],
    pub wj: [f64; BLOCK],
    /// 1/m_i + 1/m_j (filled only for relative damping).
    pub ims: [f64; BLOCK],
    /// The block's results, one array per quantity (the arithmetic loop's stores stay
    /// vector stores), interleaved into the pair list after it.
    pub fx: [f64; BLOCK],
    pub fy: [f64; BLOCK],
    pub lever: [f64; BLOCK],
}

impl Default for Gathered {
    fn default() -> Self {
        let z = [0.0; BLOCK];
        Gathered {
            dx: z,
            dy: z,
            dvx: z,
            dvy: z,
            ri: z,
            rj: z,
            wi: z,
            wj: z,
            ims: z,
            fx: z,
            fy: z,
            lever: z,
        }
    }
}

/// One element's state in one cache line: `[x, y, vx, vy]` and `[radius, omega, 1/mass, 0]`,
/// two aligned vector loads.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
pub(crate) struct Line {
    kin: [f64; 4],
    shape: [f64; 4],
}

/// The grain state packed for the vector gather (empty where it is not used).
#[derive(Clone, Debug, Default)]
pub(crate) struct Packed {
    lines: Vec<Line>,
    /// Whether `lines` holds the current state and the gather reads it.
    active: bool,
}

/// Whether this build gathers from [`Packed`] with vector loads.
const VECTOR: bool = cfg!(all(target_arch = "x86_64", target_feature = "avx"));

/// Elements per task of the pack pass.
const PACK_TASK: usize = 4096;

/// The most elements packed: their lines (16 MiB) stay in a server's last-level cache. Above
/// it the pack pass is memory traffic that costs more than the vector gather saves (measured
/// on a bed of 10^6 grains), so larger worlds gather from the grain arrays.
const PACK_MAX: usize = 1 << 18;

impl Packed {
    /// Copies the grain state into the packed lines, if the gather is to read them.
    pub(crate) fn prepare(&mut self, g: &Grains) {
        self.active = VECTOR && g.x.len() <= PACK_MAX;
        if self.active {
            self.pack(g);
        } else {
            self.lines = Vec::new();
        }
    }

    fn pack(&mut self, g: &Grains) {
        let n = g.x.len();
        self.lines.resize(n, Line::default());
        let size = team::balanced_size(n, PACK_TASK).max(1);
        let parts: Vec<_> = self.lines.chunks_mut(size).enumerate().collect();
        team::map_items(parts, |(c, lines)| {
            let base = c * size;
            let m = lines.len();
            let (x, y) = (&g.x[base..base + m], &g.y[base..base + m]);
            let (vx, vy) = (&g.vx[base..base + m], &g.vy[base..base + m]);
            let (r, w) = (&g.radius[base..base + m], &g.omega[base..base + m]);
            let im = &g.inv_mass[base..base + m];
            for (e, line) in lines.iter_mut().enumerate() {
                line.kin = [x[e], y[e], vx[e], vy[e]];
                line.shape = [r[e], w[e], im[e], 0.0];
            }
        });
    }
}

/// Fills `out`'s first `ci.len()` entries with the state of the pairs `(ci[q], cj[q])`.
/// `packed` must have been prepared from `g` since `g` last changed.
#[inline(always)]
pub(crate) fn gather<const REL: bool>(
    g: &Grains,
    packed: &Packed,
    ci: &[u32],
    cj: &[u32],
    out: &mut Gathered,
) {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
    if packed.active {
        return gather_packed::<REL>(packed, ci, cj, out);
    }
    let _ = packed;
    gather_soa::<REL>(g, ci, cj, out);
}

/// The gather straight from the grain arrays, one scalar load per quantity: the gather of
/// builds without AVX and of large worlds.
#[inline(always)]
pub(crate) fn gather_soa<const REL: bool>(g: &Grains, ci: &[u32], cj: &[u32], out: &mut Gathered) {
    let n = ci.len();
    assert!(n <= BLOCK && cj.len() == n);
    let len = g.x.len();
    assert!(g.y.len() == len && g.vx.len() == len && g.vy.len() == len);
    assert!(g.radius.len() == len && g.omega.len() == len && g.inv_mass.len() == len);
    // Local slices: their pointers stay in registers instead of being reloaded from `g`.
    let (gx, gy, gvx, gvy) = (&g.x[..len], &g.y[..len], &g.vx[..len], &g.vy[..len]);
    let (gr, gw, gim) = (&g.radius[..len], &g.omega[..len], &g.inv_mass[..len]);
    for q in 0..n {
        let (i, j) = (ci[q] as usize, cj[q] as usize);
        assert!(i < len && j < len);
        // SAFETY: i and j were checked against `len`, the length of every slice above.
        unsafe {
            out.dx[q] = gx.get_unchecked(i) - gx.get_unchecked(j);
            out.dy[q] = gy.get_unchecked(i) - gy.get_unchecked(j);
            out.dvx[q] = gvx.get_unchecked(i) - gvx.get_unchecked(j);
            out.dvy[q] = gvy.get_unchecked(i) - gvy.get_unchecked(j);
            out.ri[q] = *gr.get_unchecked(i);
            out.rj[q] = *gr.get_unchecked(j);
            out.wi[q] = *gw.get_unchecked(i);
            out.wj[q] = *gw.get_unchecked(j);
            if REL {
                out.ims[q] = gim.get_unchecked(i) + gim.get_unchecked(j);
            }
        }
    }
}

/// The gather from the packed lanes: four pairs at a time with vector loads and 4x4
/// transposes, the last `n % 4` pairs one by one.
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
#[inline(always)]
pub(crate) fn gather_packed<const REL: bool>(
    p: &Packed,
    ci: &[u32],
    cj: &[u32],
    out: &mut Gathered,
) {
    let n = ci.len();
    assert!(n <= BLOCK && cj.len() == n);
    let len = p.lines.len();
    // One vectorised check of every index (a short-circuiting test per index cost 6% of
    // the pair stage).
    let top = |v: &[u32]| v.iter().fold(0, |a, &b| a.max(b)) as usize;
    assert!(n == 0 || (top(ci) < len && top(cj) < len));
    let whole = n / 4 * 4;
    for q in (0..whole).step_by(4) {
        // SAFETY: AVX is enabled for this build; every index was checked against `len`, and
        // q + 3 < n <= BLOCK, the length of every array written.
        unsafe { four_pairs::<REL>(p, &ci[q..q + 4], &cj[q..q + 4], out, q) };
    }
    for q in whole..n {
        let (i, j) = (ci[q] as usize, cj[q] as usize);
        let (a, b) = (&p.lines[i].kin, &p.lines[j].kin);
        let (s, t) = (&p.lines[i].shape, &p.lines[j].shape);
        out.dx[q] = a[0] - b[0];
        out.dy[q] = a[1] - b[1];
        out.dvx[q] = a[2] - b[2];
        out.dvy[q] = a[3] - b[3];
        out.ri[q] = s[0];
        out.rj[q] = t[0];
        out.wi[q] = s[1];
        out.wj[q] = t[1];
        if REL {
            out.ims[q] = s[2] + t[2];
        }
    }
}

/// Pairs q..q+4 of the block.
///
/// # Safety
/// AVX must be available, every index in `ci` and `cj` below `p.lines.len()`, and
/// `q + 4 <= BLOCK`.
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
#[inline(always)]
unsafe fn four_pairs<const REL: bool>(
    p: &Packed,
    ci: &[u32],
    cj: &[u32],
    out: &mut Gathered,
    q: usize,
) {
    use std::arch::x86_64::*;
    let kin = p.lines.as_ptr() as *const f64;
    let shape = kin.add(4);
    let at = |base: *const f64, e: u32| _mm256_load_pd(base.add(8 * e as usize));
    let (i0, i1, i2, i3) = (ci[0], ci[1], ci[2], ci[3]);
    let (j0, j1, j2, j3) = (cj[0], cj[1], cj[2], cj[3]);
    // [dx, dy, dvx, dvy] of each pair, transposed into one vector per quantity.
    let d0 = _mm256_sub_pd(at(kin, i0), at(kin, j0));
    let d1 = _mm256_sub_pd(at(kin, i1), at(kin, j1));
    let d2 = _mm256_sub_pd(at(kin, i2), at(kin, j2));
    let d3 = _mm256_sub_pd(at(kin, i3), at(kin, j3));
    let [x, y, vx, vy] = transpose(d0, d1, d2, d3);
    _mm256_storeu_pd(out.dx.as_mut_ptr().add(q), x);
    _mm256_storeu_pd(out.dy.as_mut_ptr().add(q), y);
    _mm256_storeu_pd(out.dvx.as_mut_ptr().add(q), vx);
    _mm256_storeu_pd(out.dvy.as_mut_ptr().add(q), vy);
    let [ri, wi, imi, _] = transpose(at(shape, i0), at(shape, i1), at(shape, i2), at(shape, i3));
    let [rj, wj, imj, _] = transpose(at(shape, j0), at(shape, j1), at(shape, j2), at(shape, j3));
    _mm256_storeu_pd(out.ri.as_mut_ptr().add(q), ri);
    _mm256_storeu_pd(out.rj.as_mut_ptr().add(q), rj);
    _mm256_storeu_pd(out.wi.as_mut_ptr().add(q), wi);
    _mm256_storeu_pd(out.wj.as_mut_ptr().add(q), wj);
    if REL {
        _mm256_storeu_pd(out.ims.as_mut_ptr().add(q), _mm256_add_pd(imi, imj));
    }
}

/// Rows `a..d` of a 4x4 matrix into its columns.
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
#[inline(always)]
unsafe fn transpose(
    a: std::arch::x86_64::__m256d,
    b: std::arch::x86_64::__m256d,
    c: std::arch::x86_64::__m256d,
    d: std::arch::x86_64::__m256d,
) -> [std::arch::x86_64::__m256d; 4] {
    use std::arch::x86_64::*;
    let ab_lo = _mm256_unpacklo_pd(a, b); // a0 b0 a2 b2
    let ab_hi = _mm256_unpackhi_pd(a, b); // a1 b1 a3 b3
    let cd_lo = _mm256_unpacklo_pd(c, d); // c0 d0 c2 d2
    let cd_hi = _mm256_unpackhi_pd(c, d); // c1 d1 c3 d3
    [
        _mm256_permute2f128_pd(ab_lo, cd_lo, 0x20), // a0 b0 c0 d0
        _mm256_permute2f128_pd(ab_hi, cd_hi, 0x20), // a1 b1 c1 d1
        _mm256_permute2f128_pd(ab_lo, cd_lo, 0x31), // a2 b2 c2 d2
        _mm256_permute2f128_pd(ab_hi, cd_hi, 0x31), // a3 b3 c3 d3
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Grains with distinct, irrational-looking state (every bit of the gather shows).
    fn grains(n: usize) -> Grains {
        let mut g = Grains::default();
        for e in 0..n {
            let f = e as f64;
            g.x.push((f * 0.37).sin());
            g.y.push((f * 0.91).cos() * 3.0);
            g.vx.push(f.sqrt() * 1e-3);
            g.vy.push(-(f * 1.3).ln_1p());
            g.radius.push(1e-3 * (1.0 + (f * 0.7).sin().abs()));
            g.omega.push((f * 2.1).sin() * 40.0);
            g.inv_mass.push(1.0 / (1.0 + f));
        }
        g
    }

    fn columns(o: &Gathered, n: usize, rel: bool) -> Vec<Vec<u64>> {
        let mut cols = vec![&o.dx, &o.dy, &o.dvx, &o.dvy, &o.ri, &o.rj, &o.wi, &o.wj];
        if rel {
            cols.push(&o.ims);
        }
        cols.iter()
            .map(|c| c[..n].iter().map(|v| v.to_bits()).collect())
            .collect()
    }

    /// The build's gather gives the scalar gather's bits for any block length and pairs.
    #[test]
    fn gather_gives_the_bits_of_the_scalar_gather() {
        let g = grains(301);
        let mut packed = Packed::default();
        packed.prepare(&g);
        assert_eq!(
            packed.active, VECTOR,
            "small worlds use the vector gather where built"
        );
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) % 301) as u32
        };
        for n in 0..=BLOCK {
            let ci: Vec<u32> = (0..n).map(|_| next()).collect();
            let cj: Vec<u32> = (0..n).map(|_| next()).collect();
            let (mut a, mut b) = (Gathered::default(), Gathered::default());
            gather::<true>(&g, &packed, &ci, &cj, &mut a);
            gather_soa::<true>(&g, &ci, &cj, &mut b);
            assert_eq!(columns(&a, n, true), columns(&b, n, true), "block of {n}");
            // A wrong pair must show: the comparison is not vacuous.
            if n > 0 {
                let mut other = cj.clone();
                other[n - 1] = (other[n - 1] + 1) % 301;
                gather_soa::<true>(&g, &ci, &other, &mut b);
                assert_ne!(columns(&a, n, true), columns(&b, n, true));
            }
        }
    }

    /// Above the cache budget nothing is packed, and the gather still gives the same bits.
    #[test]
    fn large_worlds_gather_from_the_grain_arrays() {
        let g = grains(PACK_MAX + 1);
        let mut packed = Packed::default();
        packed.prepare(&grains(8));
        packed.prepare(&g);
        assert!(!packed.active && packed.lines.is_empty());
        let (ci, cj) = ([0, PACK_MAX as u32, 7, 3, 9], [PACK_MAX as u32, 1, 2, 5, 4]);
        let (mut a, mut b) = (Gathered::default(), Gathered::default());
        gather::<false>(&g, &packed, &ci, &cj, &mut a);
        gather_soa::<false>(&g, &ci, &cj, &mut b);
        assert_eq!(columns(&a, 5, false), columns(&b, 5, false));
    }
}
