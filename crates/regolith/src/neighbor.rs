//! Contact detection (neighbour stage): a uniform cell grid filled by counting sort (O(N)),
//! a half pair list with a skin, and the per-pair history (tangential spring, rolling angle)
//! carried across rebuilds by matching the old and new sorted lists. The list is rebuilt only
//! when some element moved more than half the skin since the last build.

use crate::grains::{ElementClass, Grains};
use crate::walls::Wall;
use rayon::prelude::*;

/// Pairs of elements within contact distance plus skin, sorted by (i, j) with i < j, with
/// their history and the per-pair force outputs of the last evaluation.
#[derive(Clone, Debug, Default)]
pub struct PairList {
    /// First element of each pair.
    pub i: Vec<u32>,
    /// Second element of each pair (j > i).
    pub j: Vec<u32>,
    /// Friction coefficient of each pair.
    pub mu: Vec<f64>,
    /// Tangential spring along the current tangent [m] (symmetric in i and j).
    pub spring_t: Vec<f64>,
    /// Rolling angle [rad] (antisymmetric in i and j).
    pub spring_r: Vec<f64>,
    /// Force on i, x [N].
    pub fx: Vec<f64>,
    /// Force on i, y [N].
    pub fy: Vec<f64>,
    /// Torques, interleaved: `torque[2k]` on i, `torque[2k + 1]` on j of pair k [N m], so a
    /// slot entry indexes its element's torque directly.
    pub torque: Vec<f64>,
    /// Normal force magnitude [N] (0 when not touching).
    pub normal: Vec<f64>,
    /// Per element, the start of its entries in `slots` (len = elements + 1).
    pub slot_start: Vec<u32>,
    /// Entries `pair << 1 | role` (role 0: element is i, 1: element is j), in pair order, so
    /// each element sums its pair forces in a fixed order whatever the thread count.
    pub slots: Vec<u32>,
}

/// Grain-wall contacts within reach, sorted by (grain, wall), with their history.
#[derive(Clone, Debug, Default)]
pub struct WallContacts {
    /// Grain index.
    pub grain: Vec<u32>,
    /// Wall index.
    pub wall: Vec<u32>,
    /// Tangential spring [m].
    pub spring_t: Vec<f64>,
    /// Rolling angle [rad].
    pub spring_r: Vec<f64>,
    /// Normal force magnitude of the last evaluation [N].
    pub normal: Vec<f64>,
}

/// Neighbour search state.
#[derive(Clone, Debug)]
pub struct Neighbors {
    /// Skin added to the contact distance [m].
    pub skin: f64,
    /// Reorder free grains by cell every this many rebuilds (0: never).
    pub reorder_every: usize,
    /// Number of rebuilds so far.
    pub rebuilds: usize,
    /// Grain pairs.
    pub pairs: PairList,
    /// Grain-wall contacts.
    pub walls: WallContacts,
    x_ref: Vec<f64>,
    y_ref: Vec<f64>,
    cell_of: Vec<u32>,
    cell_start: Vec<u32>,
    cell_elems: Vec<u32>,
}

const SERIAL_BELOW: usize = 4096;

impl Neighbors {
    /// Empty state with skin `skin` [m].
    pub fn new(skin: f64) -> Self {
        Neighbors {
            skin,
            reorder_every: 16,
            rebuilds: 0,
            pairs: PairList::default(),
            walls: WallContacts::default(),
            x_ref: Vec::new(),
            y_ref: Vec::new(),
            cell_of: Vec::new(),
            cell_start: Vec::new(),
            cell_elems: Vec::new(),
        }
    }

    /// Largest squared displacement of any element since the last build; NaN if any position
    /// is not finite (returned with its index).
    pub fn max_displacement2(&self, g: &Grains) -> (f64, Option<usize>) {
        if self.x_ref.len() != g.len() {
            return (f64::INFINITY, None);
        }
        let n = g.len();
        let d2 = |k: usize| {
            let dx = g.x[k] - self.x_ref[k];
            let dy = g.y[k] - self.y_ref[k];
            dx * dx + dy * dy
        };
        let m = if n < SERIAL_BELOW {
            (0..n)
                .map(d2)
                .fold(0.0f64, |a, b| if b > a || b.is_nan() { b } else { a })
        } else {
            (0..n).into_par_iter().with_min_len(4096).map(d2).reduce(
                || 0.0f64,
                |a, b| {
                    if b > a || b.is_nan() || a.is_nan() {
                        if a.is_nan() {
                            a
                        } else {
                            b
                        }
                    } else {
                        a
                    }
                },
            )
        };
        if m.is_finite() {
            (m, None)
        } else {
            let bad =
                (0..n).find(|&k| !g.x[k].is_finite() || !g.y[k].is_finite() || !d2(k).is_finite());
            (m, bad)
        }
    }

    /// True when the list must be rebuilt.
    pub fn needs_rebuild(&self, g: &Grains) -> bool {
        let (d2, _) = self.max_displacement2(g);
        let half = 0.5 * self.skin;
        !(d2 < half * half)
    }

    /// Rebuilds the pair and wall lists, carrying history. May reorder free grains by cell; the
    /// returned order (`order[k]` = old index of new grain k) must then be applied to any
    /// per-grain state held elsewhere.
    pub fn rebuild(
        &mut self,
        g: &mut Grains,
        walls: &[Wall],
        mu: &crate::contact::Friction,
    ) -> Option<Vec<u32>> {
        let n = g.len();
        let rmax = g.radius.iter().cloned().fold(0.0f64, f64::max);
        let cell = (2.0 * rmax + self.skin).max(1e-12);
        let (mut xmin, mut ymin, mut xmax, mut ymax) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for k in 0..n {
            xmin = xmin.min(g.x[k]);
            xmax = xmax.max(g.x[k]);
            ymin = ymin.min(g.y[k]);
            ymax = ymax.max(g.y[k]);
        }
        if n == 0 {
            (xmin, ymin, xmax, ymax) = (0.0, 0.0, 0.0, 0.0);
        }
        let ncx = ((xmax - xmin) / cell) as usize + 1;
        let ncy = ((ymax - ymin) / cell) as usize + 1;
        let ncells = ncx * ncy;
        self.bin(g, xmin, ymin, cell, ncx, ncells);

        let mut order_out = None;
        let reorder =
            self.reorder_every > 0 && self.rebuilds % self.reorder_every == 0 && g.n_free > 1;
        if reorder {
            // Free grains in cell order; body circles stay where they are, at the end.
            let order: Vec<u32> = self
                .cell_elems
                .iter()
                .cloned()
                .filter(|&e| (e as usize) < g.n_free)
                .collect();
            let is_identity = order.iter().enumerate().all(|(k, &o)| k as u32 == o);
            if !is_identity {
                let mut new_of_old = vec![0u32; n];
                for (k, &o) in order.iter().enumerate() {
                    new_of_old[o as usize] = k as u32;
                }
                for k in g.n_free..n {
                    new_of_old[k] = k as u32;
                }
                g.permute_free(&order);
                self.remap_history(&new_of_old);
                self.bin(g, xmin, ymin, cell, ncx, ncells);
                order_out = Some(order);
            }
        }

        let new_pairs = self.find_pairs(g, cell, xmin, ymin, ncx, ncy, mu);
        self.pairs = carry_pairs(&self.pairs, new_pairs, n);
        self.walls = self.find_wall_contacts(g, walls);
        self.x_ref.clear();
        self.x_ref.extend_from_slice(&g.x);
        self.y_ref.clear();
        self.y_ref.extend_from_slice(&g.y);
        self.rebuilds += 1;
        order_out
    }

    /// Counting sort of elements into cells.
    fn bin(&mut self, g: &Grains, xmin: f64, ymin: f64, cell: f64, ncx: usize, ncells: usize) {
        let n = g.len();
        let inv = 1.0 / cell;
        self.cell_of.clear();
        self.cell_of.extend((0..n).map(|k| {
            let cx = ((g.x[k] - xmin) * inv) as usize;
            let cy = ((g.y[k] - ymin) * inv) as usize;
            (cy * ncx + cx) as u32
        }));
        self.cell_start.clear();
        self.cell_start.resize(ncells + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        let mut fill = self.cell_start.clone();
        self.cell_elems.clear();
        self.cell_elems.resize(n, 0);
        for (k, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut fill[c as usize];
            self.cell_elems[*slot as usize] = k as u32;
            *slot += 1;
        }
    }

    /// Renames the elements of the stored history after a reorder and re-sorts it.
    fn remap_history(&mut self, new_of_old: &[u32]) {
        let p = &self.pairs;
        let mut rows: Vec<(u32, u32, f64, f64)> = (0..p.i.len())
            .map(|k| {
                let (a, b) = (new_of_old[p.i[k] as usize], new_of_old[p.j[k] as usize]);
                // The rolling angle is antisymmetric: it changes sign when i and j swap.
                if a < b {
                    (a, b, p.spring_t[k], p.spring_r[k])
                } else {
                    (b, a, p.spring_t[k], -p.spring_r[k])
                }
            })
            .collect();
        rows.sort_unstable_by_key(|r| (r.0, r.1));
        let mut q = PairList::default();
        for r in rows {
            q.i.push(r.0);
            q.j.push(r.1);
            q.spring_t.push(r.2);
            q.spring_r.push(r.3);
        }
        self.pairs = q;
        let w = &self.walls;
        let mut rows: Vec<(u32, u32, f64, f64)> = (0..w.grain.len())
            .map(|k| {
                (
                    new_of_old[w.grain[k] as usize],
                    w.wall[k],
                    w.spring_t[k],
                    w.spring_r[k],
                )
            })
            .collect();
        rows.sort_unstable_by_key(|r| (r.0, r.1));
        let mut q = WallContacts::default();
        for r in rows {
            q.grain.push(r.0);
            q.wall.push(r.1);
            q.spring_t.push(r.2);
            q.spring_r.push(r.3);
        }
        self.walls = q;
    }

    #[allow(clippy::too_many_arguments)]
    fn find_pairs(
        &self,
        g: &Grains,
        cell: f64,
        xmin: f64,
        ymin: f64,
        ncx: usize,
        ncy: usize,
        mu: &crate::contact::Friction,
    ) -> Vec<(u32, u32, f64)> {
        let n = g.len();
        let inv = 1.0 / cell;
        let skin = self.skin;
        let scan = |range: std::ops::Range<usize>| {
            let mut out: Vec<(u32, u32, f64)> = Vec::with_capacity(range.len() * 4);
            let mut mine: Vec<u32> = Vec::with_capacity(32);
            for i in range {
                let cx = ((g.x[i] - xmin) * inv) as usize;
                let cy = ((g.y[i] - ymin) * inv) as usize;
                let ci = g.class[i];
                mine.clear();
                for yy in cy.saturating_sub(1)..(cy + 2).min(ncy) {
                    let row = yy * ncx;
                    for xx in cx.saturating_sub(1)..(cx + 2).min(ncx) {
                        let c = row + xx;
                        let (s, e) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
                        for &j in &self.cell_elems[s..e] {
                            let ju = j as usize;
                            if ju <= i {
                                continue;
                            }
                            if ci != ElementClass::Grain && g.class[ju] != ElementClass::Grain {
                                continue;
                            }
                            let dx = g.x[i] - g.x[ju];
                            let dy = g.y[i] - g.y[ju];
                            let reach = g.radius[i] + g.radius[ju] + skin;
                            if dx * dx + dy * dy < reach * reach {
                                mine.push(j);
                            }
                        }
                    }
                }
                mine.sort_unstable();
                for &j in &mine {
                    out.push((i as u32, j, mu.between(ci, g.class[j as usize])));
                }
            }
            out
        };
        if n < SERIAL_BELOW {
            scan(0..n)
        } else {
            let chunk = 2048;
            let parts: Vec<Vec<(u32, u32, f64)>> = (0..n.div_ceil(chunk))
                .into_par_iter()
                .map(|c| scan(c * chunk..((c + 1) * chunk).min(n)))
                .collect();
            let mut all = Vec::with_capacity(parts.iter().map(|p| p.len()).sum());
            for p in parts {
                all.extend(p);
            }
            all
        }
    }

    fn find_wall_contacts(&self, g: &Grains, walls: &[Wall]) -> WallContacts {
        let old = &self.walls;
        let mut out = WallContacts::default();
        let mut cursor = 0usize;
        for i in 0..g.n_free {
            for (w, wall) in walls.iter().enumerate() {
                if !wall.active {
                    continue;
                }
                let d = wall.distance([g.x[i], g.y[i]]);
                if d < g.radius[i] + self.skin {
                    let key = (i as u32, w as u32);
                    while cursor < old.grain.len() && (old.grain[cursor], old.wall[cursor]) < key {
                        cursor += 1;
                    }
                    let (st, sr) = if cursor < old.grain.len()
                        && (old.grain[cursor], old.wall[cursor]) == key
                    {
                        (old.spring_t[cursor], old.spring_r[cursor])
                    } else {
                        (0.0, 0.0)
                    };
                    out.grain.push(key.0);
                    out.wall.push(key.1);
                    out.spring_t.push(st);
                    out.spring_r.push(sr);
                }
            }
        }
        out.normal = vec![0.0; out.grain.len()];
        out
    }
}

/// Builds the new pair list, taking the history of pairs present in the old (sorted) list by a
/// linear merge, and the per-element slot lists.
fn carry_pairs(old: &PairList, new: Vec<(u32, u32, f64)>, n_elements: usize) -> PairList {
    let m = new.len();
    let mut p = PairList {
        i: Vec::with_capacity(m),
        j: Vec::with_capacity(m),
        mu: Vec::with_capacity(m),
        spring_t: Vec::with_capacity(m),
        spring_r: Vec::with_capacity(m),
        fx: vec![0.0; m],
        fy: vec![0.0; m],
        torque: vec![0.0; 2 * m],
        normal: vec![0.0; m],
        slot_start: vec![0; n_elements + 1],
        slots: vec![0; 2 * m],
    };
    let mut cursor = 0usize;
    for &(i, j, mu) in &new {
        while cursor < old.i.len() && (old.i[cursor], old.j[cursor]) < (i, j) {
            cursor += 1;
        }
        let hit = cursor < old.i.len() && old.i[cursor] == i && old.j[cursor] == j;
        p.i.push(i);
        p.j.push(j);
        p.mu.push(mu);
        p.spring_t
            .push(if hit { old.spring_t[cursor] } else { 0.0 });
        p.spring_r
            .push(if hit { old.spring_r[cursor] } else { 0.0 });
    }
    for k in 0..m {
        p.slot_start[p.i[k] as usize + 1] += 1;
        p.slot_start[p.j[k] as usize + 1] += 1;
    }
    for e in 0..n_elements {
        p.slot_start[e + 1] += p.slot_start[e];
    }
    let mut fill: Vec<u32> = p.slot_start[..n_elements].to_vec();
    for k in 0..m {
        let (i, j) = (p.i[k] as usize, p.j[k] as usize);
        p.slots[fill[i] as usize] = (k as u32) << 1;
        fill[i] += 1;
        p.slots[fill[j] as usize] = ((k as u32) << 1) | 1;
        fill[j] += 1;
    }
    p
}
