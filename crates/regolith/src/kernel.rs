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

/// Phase 1: forces of all pairs into `p.fx`, `p.fy`, `p.ti`, `p.tj`, `p.normal`, updating the
/// springs. Pairs that do not touch get zero force and their history is cleared.
pub fn pair_forces<L: ContactLaw, const ROLL: bool>(
    law: &L,
    rolling: &Rolling,
    dt: f64,
    g: &Grains,
    p: &mut PairList,
) {
    let m = p.i.len();
    let work = (
        p.i.par_chunks(CHUNK),
        p.j.par_chunks(CHUNK),
        p.mu.par_chunks(CHUNK),
        p.spring_t.par_chunks_mut(CHUNK),
        p.spring_r.par_chunks_mut(CHUNK),
        p.fx.par_chunks_mut(CHUNK),
        p.fy.par_chunks_mut(CHUNK),
        (
            p.ti.par_chunks_mut(CHUNK),
            p.tj.par_chunks_mut(CHUNK),
            p.normal.par_chunks_mut(CHUNK),
        ),
    );
    let run = |(ii, jj, mu, st, sr, fx, fy, (ti, tj, fnm)): (
        &[u32],
        &[u32],
        &[f64],
        &mut [f64],
        &mut [f64],
        &mut [f64],
        &mut [f64],
        (&mut [f64], &mut [f64], &mut [f64]),
    )| {
        let n = ii.len();
        let mut s = 0;
        while s < n {
            let e = (s + BLOCK).min(n);
            block::<L, ROLL>(
                law,
                rolling,
                dt,
                g,
                &ii[s..e],
                &jj[s..e],
                &mu[s..e],
                &mut st[s..e],
                &mut sr[s..e],
                [
                    &mut fx[s..e],
                    &mut fy[s..e],
                    &mut ti[s..e],
                    &mut tj[s..e],
                    &mut fnm[s..e],
                ],
            );
            s = e;
        }
    };
    if m <= CHUNK {
        let (a, b, c, d, e, f, h, (k, l, o)) = (
            &p.i[..],
            &p.j[..],
            &p.mu[..],
            &mut p.spring_t[..],
            &mut p.spring_r[..],
            &mut p.fx[..],
            &mut p.fy[..],
            (&mut p.ti[..], &mut p.tj[..], &mut p.normal[..]),
        );
        run((a, b, c, d, e, f, h, (k, l, o)));
    } else {
        work.into_par_iter().for_each(run);
    }
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn block<L: ContactLaw, const ROLL: bool>(
    law: &L,
    rolling: &Rolling,
    dt: f64,
    g: &Grains,
    ii: &[u32],
    jj: &[u32],
    mu: &[f64],
    st: &mut [f64],
    sr: &mut [f64],
    out: [&mut [f64]; 5],
) {
    let n = ii.len();
    debug_assert!(n <= BLOCK);
    let mut dx = [0.0f64; BLOCK];
    let mut dy = [0.0f64; BLOCK];
    let mut dvx = [0.0f64; BLOCK];
    let mut dvy = [0.0f64; BLOCK];
    let mut ri = [0.0f64; BLOCK];
    let mut rj = [0.0f64; BLOCK];
    let mut wi = [0.0f64; BLOCK];
    let mut wj = [0.0f64; BLOCK];
    let mut ims = [0.0f64; BLOCK];
    // Gather. Indices come from the neighbour list, which only holds valid elements.
    for q in 0..n {
        let (i, j) = (ii[q] as usize, jj[q] as usize);
        assert!(i < g.x.len() && j < g.x.len());
        // SAFETY: both indices were checked against the element count just above.
        unsafe {
            dx[q] = g.x.get_unchecked(i) - g.x.get_unchecked(j);
            dy[q] = g.y.get_unchecked(i) - g.y.get_unchecked(j);
            dvx[q] = g.vx.get_unchecked(i) - g.vx.get_unchecked(j);
            dvy[q] = g.vy.get_unchecked(i) - g.vy.get_unchecked(j);
            ri[q] = *g.radius.get_unchecked(i);
            rj[q] = *g.radius.get_unchecked(j);
            wi[q] = *g.omega.get_unchecked(i);
            wj[q] = *g.omega.get_unchecked(j);
            ims[q] = g.inv_mass.get_unchecked(i) + g.inv_mass.get_unchecked(j);
        }
    }
    let [fx, fy, ti, tj, fnm] = out;
    let (fx, fy, ti, tj, fnm) = (
        &mut fx[..n],
        &mut fy[..n],
        &mut ti[..n],
        &mut tj[..n],
        &mut fnm[..n],
    );
    let (st, sr, mu) = (&mut st[..n], &mut sr[..n], &mu[..n]);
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
            meff: 1.0 / ims[q],
            reff: ri[q] * rj[q] / rsum,
            r_i: ri[q],
            r_j: rj[q],
            mu: mu[q],
        };
        let mut s_t = st[q];
        let mut s_r = sr[q];
        let f = contact_force::<L, ROLL>(law, rolling, &k, dt, &mut s_t, &mut s_r);
        st[q] = if touching { s_t } else { 0.0 };
        if ROLL {
            sr[q] = if touching { s_r } else { 0.0 };
        }
        fx[q] = if touching { f.force[0] } else { 0.0 };
        fy[q] = if touching { f.force[1] } else { 0.0 };
        ti[q] = if touching { f.torque_i } else { 0.0 };
        tj[q] = if touching { f.torque_j } else { 0.0 };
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
            let k = (slot >> 1) as usize;
            if slot & 1 == 0 {
                fx += p.fx[k];
                fy += p.fy[k];
                tq += p.ti[k];
            } else {
                fx -= p.fx[k];
                fy -= p.fy[k];
                tq += p.tj[k];
            }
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
