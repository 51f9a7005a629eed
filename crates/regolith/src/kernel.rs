//! The hot loops of the force stage, in two deterministic phases: (1) every pair's force is
//! computed into the pair arrays, in blocks gathered into small contiguous arrays so that the
//! arithmetic loop vectorises; (2) every element sums its pairs in the fixed order of its slot
//! list. Neither phase depends on how rayon splits the work, so results are bit-identical for
//! any thread count.

use crate::contact::{contact_force, ContactKinematics, ContactLaw, Rolling};
use crate::grains::Grains;
use crate::neighbor::PairList;
use rayon::prelude::*;

const BLOCK: usize = 64;
const CHUNK: usize = 4096;

/// Mutable per-pair arrays of one chunk of pairs.
struct PairChunk<'a> {
    i: &'a [u32],
    j: &'a [u32],
    mu: &'a [f64],
    spring_t: &'a mut [f64],
    spring_r: &'a mut [f64],
    fx: &'a mut [f64],
    fy: &'a mut [f64],
    torque: &'a mut [f64],
    normal: &'a mut [f64],
}

impl<'a> PairChunk<'a> {
    fn whole(p: &'a mut PairList) -> Self {
        PairChunk {
            i: &p.i,
            j: &p.j,
            mu: &p.mu,
            spring_t: &mut p.spring_t,
            spring_r: &mut p.spring_r,
            fx: &mut p.fx,
            fy: &mut p.fy,
            torque: &mut p.torque,
            normal: &mut p.normal,
        }
    }

    /// Splits off the first `n` pairs.
    fn split(self, n: usize) -> (Self, Self) {
        let (i0, i1) = self.i.split_at(n);
        let (j0, j1) = self.j.split_at(n);
        let (m0, m1) = self.mu.split_at(n);
        let (st0, st1) = self.spring_t.split_at_mut(n);
        let (sr0, sr1) = self.spring_r.split_at_mut(n);
        let (fx0, fx1) = self.fx.split_at_mut(n);
        let (fy0, fy1) = self.fy.split_at_mut(n);
        let (t0, t1) = self.torque.split_at_mut(2 * n);
        let (n0, n1) = self.normal.split_at_mut(n);
        (
            PairChunk {
                i: i0,
                j: j0,
                mu: m0,
                spring_t: st0,
                spring_r: sr0,
                fx: fx0,
                fy: fy0,
                torque: t0,
                normal: n0,
            },
            PairChunk {
                i: i1,
                j: j1,
                mu: m1,
                spring_t: st1,
                spring_r: sr1,
                fx: fx1,
                fy: fy1,
                torque: t1,
                normal: n1,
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

/// Phase 1: forces of all pairs into `p.fx`, `p.fy`, `p.torque`, `p.normal`, updating the
/// springs. Pairs that do not touch get zero force and their history is cleared.
pub fn pair_forces<L: ContactLaw, const ROLL: bool, const REL: bool>(
    law: &L,
    rolling: &Rolling,
    dt: f64,
    g: &Grains,
    p: &mut PairList,
) {
    let run = |mut c: PairChunk| {
        while c.len() > 0 {
            let n = c.len().min(BLOCK);
            let (head, tail) = c.split(n);
            block::<L, ROLL, REL>(law, rolling, dt, g, head);
            c = tail;
        }
    };
    let all = PairChunk::whole(p);
    if all.len() <= CHUNK {
        run(all);
    } else {
        all.pieces(CHUNK).into_par_iter().for_each(run);
    }
}

#[inline(always)]
fn block<L: ContactLaw, const ROLL: bool, const REL: bool>(
    law: &L,
    rolling: &Rolling,
    dt: f64,
    g: &Grains,
    c: PairChunk,
) {
    let n = c.len();
    assert!(n <= BLOCK);
    let mut dx = [0.0f64; BLOCK];
    let mut dy = [0.0f64; BLOCK];
    let mut dvx = [0.0f64; BLOCK];
    let mut dvy = [0.0f64; BLOCK];
    let mut ri = [0.0f64; BLOCK];
    let mut rj = [0.0f64; BLOCK];
    let mut wi = [0.0f64; BLOCK];
    let mut wj = [0.0f64; BLOCK];
    let mut ims = [0.0f64; BLOCK];
    let len = g.x.len();
    assert!(g.y.len() == len && g.vx.len() == len && g.vy.len() == len);
    assert!(g.radius.len() == len && g.omega.len() == len && g.inv_mass.len() == len);
    for q in 0..n {
        let (i, j) = (c.i[q] as usize, c.j[q] as usize);
        assert!(i < len && j < len);
        // SAFETY: i and j were checked against the element count, which every array above has.
        unsafe {
            dx[q] = g.x.get_unchecked(i) - g.x.get_unchecked(j);
            dy[q] = g.y.get_unchecked(i) - g.y.get_unchecked(j);
            dvx[q] = g.vx.get_unchecked(i) - g.vx.get_unchecked(j);
            dvy[q] = g.vy.get_unchecked(i) - g.vy.get_unchecked(j);
            ri[q] = *g.radius.get_unchecked(i);
            rj[q] = *g.radius.get_unchecked(j);
            wi[q] = *g.omega.get_unchecked(i);
            wj[q] = *g.omega.get_unchecked(j);
            if REL {
                ims[q] = g.inv_mass.get_unchecked(i) + g.inv_mass.get_unchecked(j);
            }
        }
    }
    let (st, sr, mu) = (&mut c.spring_t[..n], &mut c.spring_r[..n], &c.mu[..n]);
    let (fx, fy, tq, fnm) = (
        &mut c.fx[..n],
        &mut c.fy[..n],
        &mut c.torque[..2 * n],
        &mut c.normal[..n],
    );
    for q in 0..n {
        let r2 = dx[q] * dx[q] + dy[q] * dy[q];
        let dist = r2.sqrt();
        let rsum = ri[q] + rj[q];
        let touching = dist < rsum;
        let inv = 1.0 / if dist > 1e-300 { dist } else { 1e-300 };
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
            mu: mu[q],
        };
        let mut s_t = st[q];
        let mut s_r = sr[q];
        let f = contact_force::<L, ROLL, REL>(law, rolling, &k, dt, &mut s_t, &mut s_r);
        st[q] = if touching { s_t } else { 0.0 };
        if ROLL {
            sr[q] = if touching { s_r } else { 0.0 };
        }
        fx[q] = if touching { f.force[0] } else { 0.0 };
        fy[q] = if touching { f.force[1] } else { 0.0 };
        tq[2 * q] = if touching { f.torque_i } else { 0.0 };
        tq[2 * q + 1] = if touching { f.torque_j } else { 0.0 };
        fnm[q] = if touching { f.normal } else { 0.0 };
    }
}

/// Phase 2: each element's contact force and torque, summed over its slot list in order.
pub fn reduce_pair_forces(g: &mut Grains, p: &PairList) {
    let n = g.len();
    let sum = |e: usize| {
        let (s, t) = (p.slot_start[e] as usize, p.slot_start[e + 1] as usize);
        let (mut fx, mut fy, mut tq) = (0.0, 0.0, 0.0);
        for &slot in &p.slots[s..t] {
            // Role bit 0: the element is i of the pair (force +f); 1: it is j (force -f).
            let k = (slot >> 1) as usize;
            let sign = 1.0 - 2.0 * (slot & 1) as f64;
            fx += sign * p.fx[k];
            fy += sign * p.fy[k];
            tq += p.torque[slot as usize];
        }
        (fx, fy, tq)
    };
    (&mut g.fx[..n], &mut g.fy[..n], &mut g.torque[..n])
        .into_par_iter()
        .with_min_len(4096)
        .enumerate()
        .for_each(|(e, (fx, fy, tq))| {
            let (a, b, c) = sum(e);
            *fx = a;
            *fy = b;
            *tq = c;
        });
}
