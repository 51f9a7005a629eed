//! The hot loops of the force stage, in two deterministic phases: (1) every pair's force is
//! computed into the pair arrays, in blocks gathered into small contiguous arrays so that the
//! arithmetic loop vectorises; (2) every element sums its pairs in the fixed order of its slot
//! list. Neither phase depends on how rayon splits the work, so results are bit-identical for
//! any thread count. Both run on the stepping thread's [`team`].

use crate::contact::pairs::{PairCoefficients, GRAIN_WALL};
use crate::contact::{contact_force, ContactKinematics, ContactLaw};
use crate::gather::{gather, Gathered, Packed, BLOCK};
use crate::grains::Grains;
use crate::neighbor::{split_at_bounds, Motion, PairList, WallContacts};
use crate::team;
use crate::walls::Wall;

const CHUNK: usize = 2048;

/// Mutable per-pair arrays of one chunk of pairs.
struct PairChunk<'a> {
    i: &'a [u32],
    j: &'a [u32],
    kind: &'a [u8],
    spring_t: &'a mut [f64],
    spring_r: &'a mut [f64],
    force: &'a mut [[f64; 3]],
    roll: &'a mut [f64],
}

impl<'a> PairChunk<'a> {
    fn whole(p: &'a mut PairList) -> Self {
        PairChunk {
            i: &p.i,
            j: &p.j,
            kind: &p.kind,
            spring_t: &mut p.spring_t,
            spring_r: &mut p.spring_r,
            force: &mut p.force,
            roll: &mut p.roll,
        }
    }

    /// Splits off the first `n` pairs (`roll` may be empty when rolling is off).
    #[inline(always)]
    fn split(self, n: usize) -> (Self, Self) {
        let (i0, i1) = self.i.split_at(n);
        let (j0, j1) = self.j.split_at(n);
        let (k0, k1) = self.kind.split_at(n);
        let (st0, st1) = self.spring_t.split_at_mut(n);
        let (sr0, sr1) = self.spring_r.split_at_mut(n);
        let (f0, f1) = self.force.split_at_mut(n);
        let (r0, r1) = self.roll.split_at_mut(n.min(self.roll.len()));
        (
            PairChunk {
                i: i0,
                j: j0,
                kind: k0,
                spring_t: st0,
                spring_r: sr0,
                force: f0,
                roll: r0,
            },
            PairChunk {
                i: i1,
                j: j1,
                kind: k1,
                spring_t: st1,
                spring_r: sr1,
                force: f1,
                roll: r1,
            },
        )
    }

    fn len(&self) -> usize {
        self.i.len()
    }

    /// Cuts the chunk into pieces of at most `size` pairs.
    fn pieces(self, size: usize) -> Vec<Self> {
        let mut out = Vec::with_capacity(self.len() / size + 1);
        let mut rest = self;
        while rest.len() > size {
            let (a, b) = rest.split(size);
            out.push(a);
            rest = b;
        }
        out.push(rest);
        out
    }
}

/// Phase 1: forces of all pairs into `p.force` (and `p.roll`), updating the springs. Pairs
/// that do not touch get zero force and their history is cleared. Each pair's law, friction
/// and rolling resistance are those of its type (`p.kind`) in `coef`.
pub fn pair_forces<L: ContactLaw, C: PairCoefficients<L>, const ROLL: bool, const REL: bool>(
    coef: &C,
    dt: f64,
    g: &Grains,
    packed: &mut Packed,
    p: &mut PairList,
) {
    packed.prepare(g);
    let packed = &*packed;
    let m = p.i.len();
    p.roll.resize(if ROLL { m } else { 0 }, 0.0);
    let run = |mut c: PairChunk| {
        SCRATCH.with_borrow_mut(|scratch| {
            while c.len() > 0 {
                let n = c.len().min(BLOCK);
                let (head, tail) = c.split(n);
                block::<L, C, ROLL, REL>(coef, dt, g, packed, head, scratch);
                c = tail;
            }
        })
    };
    team::map_items(
        PairChunk::whole(p).pieces(team::balanced_size(m, CHUNK)),
        run,
    );
}

thread_local! {
    /// Each thread's [`Gathered`], made once (zeroing one per block measured 8% of the pair
    /// phase, one per chunk 2% of the step's instructions).
    static SCRATCH: std::cell::RefCell<Gathered> = std::cell::RefCell::new(Gathered::default());
}

#[inline(always)]
fn block<L: ContactLaw, C: PairCoefficients<L>, const ROLL: bool, const REL: bool>(
    coef: &C,
    dt: f64,
    g: &Grains,
    packed: &Packed,
    c: PairChunk,
    scratch: &mut Gathered,
) {
    let n = c.len();
    assert!(n <= BLOCK);
    gather::<REL>(g, packed, &c.i[..n], &c.j[..n], scratch);
    let Gathered {
        dx,
        dy,
        dvx,
        dvy,
        ri,
        rj,
        wi,
        wj,
        ims,
        fx,
        fy,
        lever,
    } = scratch;
    let (st, sr, kind) = (&mut c.spring_t[..n], &mut c.spring_r[..n], &c.kind[..n]);
    let (fx, fy, lever) = (&mut fx[..n], &mut fy[..n], &mut lever[..n]);
    let roll = &mut c.roll[..if ROLL { n } else { 0 }];
    for q in 0..n {
        let r2 = dx[q] * dx[q] + dy[q] * dy[q];
        let dist = r2.sqrt();
        let rsum = ri[q] + rj[q];
        let touching = dist < rsum;
        let inv = 1.0 / if dist > 1e-300 { dist } else { 1e-300 };
        let law = coef.law(kind[q]);
        let mu = coef.mu(kind[q]);
        let rolling = coef.rolling(kind[q]);
        let k = ContactKinematics {
            n_hat: [dx[q] * inv, dy[q] * inv],
            overlap: rsum - dist,
            dv: [dvx[q], dvy[q]],
            spin: wi[q] * ri[q] + wj[q] * rj[q],
            roll_rate: wi[q] - wj[q],
            meff: if REL { 1.0 / ims[q] } else { 0.0 },
            reff: ri[q] * rj[q] / rsum,
            r_i: ri[q],
            r_j: rj[q],
            mu,
        };
        let mut s_t = st[q];
        let mut s_r = sr[q];
        let f = contact_force::<L, ROLL, REL>(&law, &rolling, &k, dt, &mut s_t, &mut s_r);
        st[q] = if touching { s_t } else { 0.0 };
        fx[q] = if touching { f.force[0] } else { 0.0 };
        fy[q] = if touching { f.force[1] } else { 0.0 };
        lever[q] = if touching { f.lever } else { 0.0 };
        if ROLL {
            sr[q] = if touching { s_r } else { 0.0 };
            roll[q] = if touching { f.roll } else { 0.0 };
        }
    }
    for (q, out) in c.force[..n].iter_mut().enumerate() {
        *out = [fx[q], fy[q], lever[q]];
    }
}

/// What the element phase does after summing forces.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Advance {
    /// Integrate free grains with symplectic Euler right after their forces are known.
    pub integrate: bool,
    /// Gravity [m/s^2].
    pub gravity: [f64; 2],
}

/// Per-element arrays of one range of elements, with the wall contacts those grains own.
struct ElementChunk<'a> {
    first: usize,
    x: &'a mut [f64],
    y: &'a mut [f64],
    vx: &'a mut [f64],
    vy: &'a mut [f64],
    omega: &'a mut [f64],
    fx: &'a mut [f64],
    fy: &'a mut [f64],
    torque: &'a mut [f64],
    first_wall: usize,
    w_spring_t: &'a mut [f64],
    w_spring_r: &'a mut [f64],
    w_normal: &'a mut [f64],
    w_fx: &'a mut [f64],
    w_fy: &'a mut [f64],
}

/// Elements per task of the element phase.
const ELEMENT_CHUNK: usize = 512;

/// Phase 2, fused with the wall contacts and (optionally) the integration of the free grains:
/// each element sums its pair forces over its slot list in order, then each free grain adds
/// its own wall contacts and, if asked, takes its symplectic Euler step. Returns how far the
/// free grains moved since the last neighbour build. One parallel region per step instead of
/// four.
#[allow(clippy::too_many_arguments)]
pub(crate) fn reduce_and_advance<
    L: ContactLaw,
    C: PairCoefficients<L>,
    const ROLL: bool,
    const REL: bool,
>(
    coef: &C,
    dt: f64,
    g: &mut Grains,
    p: &PairList,
    wc: &mut WallContacts,
    walls: &[Wall],
    reference: (&[f64], &[f64]),
    adv: Advance,
) -> Motion {
    let n = g.len();
    let n_free = g.n_free;
    let chunk = if n < 2 * ELEMENT_CHUNK {
        n.max(1)
    } else {
        team::balanced_size(n, ELEMENT_CHUNK)
    };
    let bounds: Vec<usize> = (0..n.div_ceil(chunk))
        .map(|c| c * chunk)
        .chain([n])
        .collect();
    let wall_of = |e: usize| wc.start[e] as usize;
    let wbounds: Vec<usize> = bounds.iter().map(|&e| wall_of(e)).collect();
    let (radius, inv_mass, inv_inertia, mass) = (&g.radius, &g.inv_mass, &g.inv_inertia, &g.mass);
    let (w_grain, w_wall) = (&wc.grain, &wc.wall);
    let pieces: Vec<ElementChunk> = {
        let mut xs = split_at_bounds(&mut g.x, &bounds).into_iter();
        let mut ys = split_at_bounds(&mut g.y, &bounds).into_iter();
        let mut vxs = split_at_bounds(&mut g.vx, &bounds).into_iter();
        let mut vys = split_at_bounds(&mut g.vy, &bounds).into_iter();
        let mut ws = split_at_bounds(&mut g.omega, &bounds).into_iter();
        let mut fxs = split_at_bounds(&mut g.fx, &bounds).into_iter();
        let mut fys = split_at_bounds(&mut g.fy, &bounds).into_iter();
        let mut tqs = split_at_bounds(&mut g.torque, &bounds).into_iter();
        let mut sts = split_at_bounds(&mut wc.spring_t, &wbounds).into_iter();
        let mut srs = split_at_bounds(&mut wc.spring_r, &wbounds).into_iter();
        let mut nms = split_at_bounds(&mut wc.normal, &wbounds).into_iter();
        let mut wfx = split_at_bounds(&mut wc.fx, &wbounds).into_iter();
        let mut wfy = split_at_bounds(&mut wc.fy, &wbounds).into_iter();
        (0..bounds.len() - 1)
            .map(|c| ElementChunk {
                first: bounds[c],
                x: xs.next().unwrap_or_default(),
                y: ys.next().unwrap_or_default(),
                vx: vxs.next().unwrap_or_default(),
                vy: vys.next().unwrap_or_default(),
                omega: ws.next().unwrap_or_default(),
                fx: fxs.next().unwrap_or_default(),
                fy: fys.next().unwrap_or_default(),
                torque: tqs.next().unwrap_or_default(),
                first_wall: wbounds[c],
                w_spring_t: sts.next().unwrap_or_default(),
                w_spring_r: srs.next().unwrap_or_default(),
                w_normal: nms.next().unwrap_or_default(),
                w_fx: wfx.next().unwrap_or_default(),
                w_fy: wfy.next().unwrap_or_default(),
            })
            .collect()
    };
    let (x_ref, y_ref) = reference;
    let (wall_law, wall_mu) = (coef.law(GRAIN_WALL), coef.mu(GRAIN_WALL));
    let wall_rolling = coef.rolling(GRAIN_WALL);
    let sums = PairSums {
        pair_start: &p.pair_start,
        slot_start: &p.slot_start,
        slots: &p.slots,
        force: &p.force,
        roll: &p.roll,
    };
    let process = |c: &mut ElementChunk| -> Motion {
        let r = c.first..c.first + c.x.len();
        sums.sum_into::<ROLL>(r.clone(), &radius[r], c.fx, c.fy, c.torque);
        let walls_end = c.first_wall + c.w_fx.len();
        for wk in c.first_wall..walls_end {
            let e = w_grain[wk] as usize;
            let local = e - c.first;
            let lk = wk - c.first_wall;
            let wall = &walls[w_wall[wk] as usize];
            let pos = [c.x[local], c.y[local]];
            let (vel, omega) = ([c.vx[local], c.vy[local]], c.omega[local]);
            let r = radius[e];
            let touching = if wall.active {
                wall.grain_contact(pos, vel, omega, r, mass[e], wall_mu)
            } else {
                None
            };
            let Some(kin) = touching else {
                c.w_spring_t[lk] = 0.0;
                c.w_spring_r[lk] = 0.0;
                c.w_normal[lk] = 0.0;
                c.w_fx[lk] = 0.0;
                c.w_fy[lk] = 0.0;
                continue;
            };
            let f = contact_force::<L, ROLL, REL>(
                &wall_law,
                &wall_rolling,
                &kin,
                dt,
                &mut c.w_spring_t[lk],
                &mut c.w_spring_r[lk],
            );
            c.fx[local] += f.force[0];
            c.fy[local] += f.force[1];
            c.torque[local] += f.torque_i(r);
            c.w_normal[lk] = f.normal;
            c.w_fx[lk] = f.force[0];
            c.w_fy[lk] = f.force[1];
        }
        // Integration and the displacement check in their own loops over the chunk's free
        // grains: a few streams each instead of twenty, so they run at memory speed (the
        // arithmetic per grain is unchanged, so are the bits; measured +10% on the peer bed).
        let (lo, hi) = (c.first, n_free.clamp(c.first, c.first + c.x.len()));
        let m = hi - lo;
        let (x, y) = (&mut c.x[..m], &mut c.y[..m]);
        if adv.integrate {
            let (vx, vy, w) = (&mut c.vx[..m], &mut c.vy[..m], &mut c.omega[..m]);
            let (fx, fy, tq) = (&c.fx[..m], &c.fy[..m], &c.torque[..m]);
            let (im, ii) = (&inv_mass[lo..hi], &inv_inertia[lo..hi]);
            for k in 0..m {
                vx[k] += dt * (fx[k] * im[k] + adv.gravity[0]);
                vy[k] += dt * (fy[k] * im[k] + adv.gravity[1]);
                w[k] += dt * tq[k] * ii[k];
                x[k] += dt * vx[k];
                y[k] += dt * vy[k];
            }
        }
        motion_since(x, y, &x_ref[lo..hi], &y_ref[lo..hi])
    };
    team::map_items(pieces, |mut c| process(&mut c))
        .into_iter()
        .fold(Motion::NONE, Motion::merge)
}

/// Lanes of [`motion_since`]: independent running extremes, so the loop is vector compares and
/// blends with no chain between neighbouring grains.
const LANES: usize = 4;

/// The [`Motion`] of the displacements `(x - x_ref, y - y_ref)`. Each lane takes every
/// `LANES`-th grain and the lanes merge at the end: extremes do not depend on the order they
/// are taken in, so this equals the one-by-one [`Motion::add`] loop.
fn motion_since(x: &[f64], y: &[f64], x_ref: &[f64], y_ref: &[f64]) -> Motion {
    let m = x.len();
    assert!(y.len() == m && x_ref.len() == m && y_ref.len() == m);
    let body = m - m % LANES;
    // One array per quantity, a lane each (what `Motion::add` does, unrolled by hand so the
    // compiler keeps each quantity in one vector register).
    let mut d2_max = [0.0f64; LANES];
    let (mut x_lo, mut x_hi) = ([f64::INFINITY; LANES], [f64::NEG_INFINITY; LANES]);
    let (mut y_lo, mut y_hi) = ([f64::INFINITY; LANES], [f64::NEG_INFINITY; LANES]);
    for k in (0..body).step_by(LANES) {
        for l in 0..LANES {
            let (dx, dy) = (x[k + l] - x_ref[k + l], y[k + l] - y_ref[k + l]);
            let d2 = dx * dx + dy * dy;
            let largest = if d2 > d2_max[l] { d2 } else { d2_max[l] };
            d2_max[l] = largest + 0.0 * d2;
            x_lo[l] = if dx < x_lo[l] { dx } else { x_lo[l] };
            x_hi[l] = if dx > x_hi[l] { dx } else { x_hi[l] };
            y_lo[l] = if dy < y_lo[l] { dy } else { y_lo[l] };
            y_hi[l] = if dy > y_hi[l] { dy } else { y_hi[l] };
        }
    }
    let mut tail = Motion::NONE;
    for k in body..m {
        tail.add(x[k] - x_ref[k], y[k] - y_ref[k]);
    }
    (0..LANES)
        .map(|l| Motion {
            max_d2: d2_max[l],
            bounds: [x_lo[l], x_hi[l], y_lo[l], y_hi[l]],
        })
        .fold(tail, Motion::merge)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_by_one(x: &[f64], y: &[f64], xr: &[f64], yr: &[f64]) -> Motion {
        let mut m = Motion::NONE;
        for k in 0..x.len() {
            m.add(x[k] - xr[k], y[k] - yr[k]);
        }
        m
    }

    #[test]
    fn lanes_give_the_motion_of_the_one_by_one_loop() {
        let mut s = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [0, 1, 3, 4, 5, 17, 64, 1001] {
            let v: Vec<[f64; 4]> = (0..n).map(|_| [next(), next(), next(), next()]).collect();
            let col = |c: usize| v.iter().map(|r| r[c]).collect::<Vec<_>>();
            let (x, y, xr, yr) = (col(0), col(1), col(2), col(3));
            assert_eq!(
                motion_since(&x, &y, &xr, &yr),
                one_by_one(&x, &y, &xr, &yr),
                "n = {n}"
            );
            if n > 2 {
                // A position that is not finite is seen, wherever it falls among the lanes.
                for bad in [n - 1, n / 2] {
                    let mut xb = x.clone();
                    xb[bad] = f64::NAN;
                    assert!(!motion_since(&xb, &y, &xr, &yr).is_finite(), "n = {n}");
                }
            }
        }
    }
}

/// The pair arrays an element's force sum reads.
#[derive(Clone, Copy)]
struct PairSums<'a> {
    pair_start: &'a [u32],
    slot_start: &'a [u32],
    slots: &'a [u32],
    force: &'a [[f64; 3]],
    roll: &'a [f64],
}

impl PairSums<'_> {
    /// Writes each element of `elements` its summed pair force and torque. As i, the element's
    /// pairs are contiguous (`pair_start`); as j, they are listed in its slots. Two
    /// independent sums in a fixed order: deterministic, and shorter dependency chains. Each
    /// quantity is summed in the order its own scalar sum would take (a lane each), so the
    /// bits are those of separate sums. A function of its own, so the compiler knows the
    /// outputs alias none of the inputs.
    #[inline(never)]
    fn sum_into<const ROLL: bool>(
        self,
        elements: std::ops::Range<usize>,
        radius: &[f64],
        fx: &mut [f64],
        fy: &mut [f64],
        torque: &mut [f64],
    ) {
        let n_pairs = self.force.len();
        assert!(!ROLL || self.roll.len() == n_pairs);
        let m = elements.len();
        assert!(radius.len() == m && fx.len() == m && fy.len() == m && torque.len() == m);
        let first = elements.start;
        let (pair_start, slot_start) = (
            &self.pair_start[first..elements.end + 1],
            &self.slot_start[first..elements.end + 1],
        );
        for local in 0..m {
            let (ps, pe) = (pair_start[local] as usize, pair_start[local + 1] as usize);
            let as_j = &self.slots[slot_start[local] as usize..slot_start[local + 1] as usize];
            let (mut own, mut roll_i) = ([0.0f64; 3], 0.0);
            for f in &self.force[ps..pe] {
                for l in 0..3 {
                    own[l] += f[l];
                }
            }
            if ROLL {
                for r in &self.roll[ps..pe] {
                    roll_i += r;
                }
            }
            let (mut other, mut roll_j) = ([0.0f64; 3], 0.0);
            for &slot in as_j {
                let k = slot as usize;
                assert!(k < n_pairs);
                // SAFETY: k < n_pairs, the length of every pair array here.
                let f = unsafe { self.force.get_unchecked(k) };
                for l in 0..3 {
                    other[l] += f[l];
                }
                if ROLL {
                    roll_j += unsafe { self.roll.get_unchecked(k) };
                }
            }
            fx[local] = own[0] - other[0];
            fy[local] = own[1] - other[1];
            let (lever, roll) = (own[2] + other[2], roll_i - roll_j);
            torque[local] = -radius[local] * lever + roll;
        }
    }
}
