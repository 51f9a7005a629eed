//! Contact detection (neighbour stage): a uniform cell grid filled by counting sort (O(N)),
//! a half pair list with a skin, and the per-pair history (tangential spring, rolling angle)
//! carried across rebuilds. The list is rebuilt only when some element moved more than half
//! the skin since the last build.
//!
//! Every part of a rebuild runs per element in parallel: each element finds its full sorted
//! neighbour list; the half list (i < j) is the upper part of those lists; an element's slot
//! list (the pairs it sums in the reduction) is its full list mapped to pair indices; history
//! is looked up in the old list of the same element. So nothing depends on thread count.

use crate::contact::Friction;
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
    /// Per element e, the first pair whose `i` is e (len = elements + 1).
    pub pair_start: Vec<u32>,
    /// Friction class of each pair: 0 grain-grain, 1 grain-wall, 2 grain-body.
    pub kind: Vec<u8>,
    /// Tangential spring along the current tangent [m] (symmetric in i and j).
    pub spring_t: Vec<f64>,
    /// Rolling angle [rad] (antisymmetric in i and j).
    pub spring_r: Vec<f64>,
    /// Force on i, x [N].
    pub fx: Vec<f64>,
    /// Force on i, y [N].
    pub fy: Vec<f64>,
    /// Tangential force times the lever fraction [N]: pair k turns each of its elements by
    /// `-r * lever[k]` (see [`crate::contact::ContactForce`]).
    pub lever: Vec<f64>,
    /// Rolling moment on i [N m] (empty when rolling resistance is off).
    pub roll: Vec<f64>,
    /// Per element, the start of its entries in `slots` (len = elements + 1).
    pub slot_start: Vec<u32>,
    /// Entries `pair << 1 | role` (role 0: element is i, 1: element is j), ordered by partner
    /// index, so each element sums its pair forces in a fixed order.
    pub slots: Vec<u32>,
}

/// Grain-wall contacts within reach, sorted by (grain, wall), with their history. Each grain
/// owns the range `start[g]..start[g + 1]`, so grains can process their wall contacts in
/// parallel.
#[derive(Clone, Debug, Default)]
pub struct WallContacts {
    /// Per element, the first of its contacts (len = elements + 1). Free grains and circles
    /// of free bodies have wall contacts.
    pub start: Vec<u32>,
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
    /// Force on the grain of the last evaluation, x [N].
    pub fx: Vec<f64>,
    /// Force on the grain of the last evaluation, y [N].
    pub fy: Vec<f64>,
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
    /// Element positions at the last build (x) [m].
    pub(crate) x_ref: Vec<f64>,
    /// Element positions at the last build (y) [m].
    pub(crate) y_ref: Vec<f64>,
    grid: Grid,
}

/// Elements binned into square cells by counting sort.
#[derive(Clone, Debug, Default)]
struct Grid {
    xmin: f64,
    ymin: f64,
    inv_cell: f64,
    ncx: usize,
    ncy: usize,
    cell_start: Vec<u32>,
    cell_elems: Vec<u32>,
}

/// Below this many items a loop runs on the calling thread (same result, no scheduling cost).
const SERIAL_BELOW: usize = 4096;
/// Elements per parallel task in the rebuild.
const TASK: usize = 512;

impl Grid {
    fn build(g: &Grains, cell: f64) -> Grid {
        let n = g.len();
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
        let inv_cell = 1.0 / cell;
        let ncx = ((xmax - xmin) * inv_cell) as usize + 1;
        let ncy = ((ymax - ymin) * inv_cell) as usize + 1;
        let mut grid = Grid {
            xmin,
            ymin,
            inv_cell,
            ncx,
            ncy,
            cell_start: vec![0; ncx * ncy + 1],
            cell_elems: vec![0; n],
        };
        let cell_of: Vec<u32> = (0..n).map(|k| grid.cell(g.x[k], g.y[k]).2 as u32).collect();
        for &c in &cell_of {
            grid.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncx * ncy {
            grid.cell_start[c + 1] += grid.cell_start[c];
        }
        let mut fill = grid.cell_start.clone();
        for (k, &c) in cell_of.iter().enumerate() {
            let slot = &mut fill[c as usize];
            grid.cell_elems[*slot as usize] = k as u32;
            *slot += 1;
        }
        grid
    }

    #[inline]
    fn cell(&self, x: f64, y: f64) -> (usize, usize, usize) {
        let cx = (((x - self.xmin) * self.inv_cell) as usize).min(self.ncx - 1);
        let cy = (((y - self.ymin) * self.inv_cell) as usize).min(self.ncy - 1);
        (cx, cy, cy * self.ncx + cx)
    }
}

/// Runs `f` on consecutive ranges of `0..n`, in parallel for large `n`, and returns the
/// per-range results in order.
fn map_ranges<T: Send>(n: usize, f: impl Fn(std::ops::Range<usize>) -> T + Sync) -> Vec<T> {
    if n < SERIAL_BELOW {
        vec![f(0..n)]
    } else {
        (0..n.div_ceil(TASK))
            .into_par_iter()
            .map(|c| f(c * TASK..((c + 1) * TASK).min(n)))
            .collect()
    }
}

/// The pairs and slots one rebuild task writes: those of its range of elements.
struct FillTask<'a> {
    elements: std::ops::Range<usize>,
    i: &'a mut [u32],
    j: &'a mut [u32],
    kind: &'a mut [u8],
    spring_t: &'a mut [f64],
    spring_r: &'a mut [f64],
    slots: &'a mut [u32],
}

/// Boundaries of the element ranges `map_ranges` would use (first 0, last `n`).
fn task_bounds(n: usize) -> Vec<usize> {
    if n < SERIAL_BELOW {
        vec![0, n]
    } else {
        (0..n.div_ceil(TASK)).map(|c| c * TASK).chain([n]).collect()
    }
}

/// Splits `v` at the given increasing boundaries (first 0, last `v.len()`).
pub(crate) fn split_at_bounds<'a, T>(mut v: &'a mut [T], bounds: &[usize]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(bounds.len());
    for w in bounds.windows(2) {
        let (a, b) = std::mem::take(&mut v).split_at_mut(w[1] - w[0]);
        out.push(a);
        v = b;
    }
    out
}

/// Exclusive prefix sum of `counts`, as u32 offsets of length `counts.len() + 1`.
fn offsets(counts: impl Iterator<Item = usize>) -> Vec<u32> {
    let mut out = vec![0u32];
    let mut acc = 0usize;
    for c in counts {
        acc += c;
        out.push(acc as u32);
    }
    out
}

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
            grid: Grid::default(),
        }
    }

    /// Largest squared displacement of any element since the last build (infinite before the
    /// first build), and the index of an element whose position is not finite, if any.
    pub fn max_displacement2(&self, g: &Grains) -> (f64, Option<usize>) {
        let n = g.len();
        if self.x_ref.len() != n {
            return (f64::INFINITY, None);
        }
        let d2 = |k: usize| {
            let dx = g.x[k] - self.x_ref[k];
            let dy = g.y[k] - self.y_ref[k];
            dx * dx + dy * dy
        };
        // `max` of a NaN would drop it: track non-finite values through the sum as well.
        let range_max = |r: std::ops::Range<usize>| {
            let (mut m, mut s) = (0.0f64, 0.0f64);
            for k in r {
                let v = d2(k);
                m = m.max(v);
                s += v;
            }
            (m, s)
        };
        let parts = map_ranges(n, range_max);
        let m = parts.iter().map(|p| p.0).fold(0.0, f64::max);
        let finite = parts.iter().all(|p| p.1.is_finite());
        if finite {
            (m, None)
        } else {
            let bad = (0..n).find(|&k| !d2(k).is_finite());
            (f64::NAN, bad)
        }
    }

    /// Rebuilds the pair and wall lists, carrying history. May reorder free grains by cell; the
    /// returned order (`order[k]` = old index of new grain k) must then be applied to any
    /// per-grain state held elsewhere.
    pub fn rebuild(&mut self, g: &mut Grains, walls: &[Wall]) -> Option<Vec<u32>> {
        let n = g.len();
        let rmax = g.radius.iter().cloned().fold(0.0f64, f64::max);
        let cell = (2.0 * rmax + self.skin).max(1e-12);
        self.grid = Grid::build(g, cell);

        let mut order_out = None;
        let due = self.reorder_every > 0 && self.rebuilds.is_multiple_of(self.reorder_every);
        if due && g.n_free > 1 {
            // Free grains in cell order; body circles stay where they are, at the end.
            let order: Vec<u32> = self
                .grid
                .cell_elems
                .iter()
                .cloned()
                .filter(|&e| (e as usize) < g.n_free)
                .collect();
            if order.iter().enumerate().any(|(k, &o)| k as u32 != o) {
                let mut new_of_old: Vec<u32> = (0..n as u32).collect();
                for (k, &o) in order.iter().enumerate() {
                    new_of_old[o as usize] = k as u32;
                }
                g.permute_free(&order);
                self.remap_history(&new_of_old, n);
                self.grid = Grid::build(g, cell);
                order_out = Some(order);
            }
        }

        self.pairs = self.build_pairs(g);
        self.walls = self.find_wall_contacts(g, walls);
        self.x_ref.clear();
        self.x_ref.extend_from_slice(&g.x);
        self.y_ref.clear();
        self.y_ref.extend_from_slice(&g.y);
        self.rebuilds += 1;
        order_out
    }

    /// Full sorted neighbour list of every element, as CSR (start offsets, partners).
    fn neighbor_lists(&self, g: &Grains) -> (Vec<u32>, Vec<u32>) {
        let grid = &self.grid;
        let skin = self.skin;
        let scan = |range: std::ops::Range<usize>| {
            let mut partners: Vec<u32> = Vec::with_capacity(range.len() * 8);
            let mut counts: Vec<u32> = Vec::with_capacity(range.len());
            for i in range {
                let (cx, cy, _) = grid.cell(g.x[i], g.y[i]);
                let grain_i = g.class[i] == ElementClass::Grain;
                // A circle of a body that moves under forces (wheel) touches wall circles
                // (a rigid floor made of fixed circles, seed section 3.1).
                let moving_body_i = g.class[i] == ElementClass::Body && g.inv_mass[i] > 0.0;
                let wall_i = g.class[i] == ElementClass::Wall;
                let start = partners.len();
                for yy in cy.saturating_sub(1)..(cy + 2).min(grid.ncy) {
                    let row = yy * grid.ncx;
                    let (c0, c1) = (row + cx.saturating_sub(1), row + (cx + 2).min(grid.ncx));
                    let (s, e) = (grid.cell_start[c0] as usize, grid.cell_start[c1] as usize);
                    for &j in &grid.cell_elems[s..e] {
                        let ju = j as usize;
                        // Body and wall circles do not touch each other, nor themselves,
                        // except a moving body's circles and wall circles.
                        let cj = g.class[ju];
                        let body_wall = (moving_body_i && cj == ElementClass::Wall)
                            || (wall_i && cj == ElementClass::Body && g.inv_mass[ju] > 0.0);
                        if ju == i || (!grain_i && cj != ElementClass::Grain && !body_wall) {
                            continue;
                        }
                        let dx = g.x[i] - g.x[ju];
                        let dy = g.y[i] - g.y[ju];
                        let reach = g.radius[i] + g.radius[ju] + skin;
                        if dx * dx + dy * dy < reach * reach {
                            partners.push(j);
                        }
                    }
                }
                partners[start..].sort_unstable();
                counts.push((partners.len() - start) as u32);
            }
            (counts, partners)
        };
        let parts = map_ranges(g.len(), scan);
        let start = offsets(parts.iter().flat_map(|p| p.0.iter().map(|&c| c as usize)));
        let mut all = Vec::with_capacity(*start.last().unwrap_or(&0) as usize);
        for p in parts {
            all.extend_from_slice(&p.1);
        }
        (start, all)
    }

    /// Half pair list, slot lists and carried history from the full neighbour lists.
    fn build_pairs(&self, g: &Grains) -> PairList {
        let n = g.len();
        let (nbr_start, nbr) = self.neighbor_lists(g);
        let list = |e: usize| &nbr[nbr_start[e] as usize..nbr_start[e + 1] as usize];
        // Partners above e form the suffix of e's sorted list: those are e's pairs as i.
        let below = |e: usize| list(e).partition_point(|&b| (b as usize) < e);
        let pair_start = offsets((0..n).map(|e| list(e).len() - below(e)));
        let m = pair_start[n] as usize;
        let old = &self.pairs;
        let old_has = old.pair_start.len() == n + 1;

        let mut p = PairList {
            i: vec![0; m],
            j: vec![0; m],
            kind: vec![0; m],
            spring_t: vec![0.0; m],
            spring_r: vec![0.0; m],
            fx: vec![0.0; m],
            fy: vec![0.0; m],
            lever: vec![0.0; m],
            roll: Vec::new(),
            slots: vec![0; nbr.len()],
            pair_start: Vec::new(),
            slot_start: Vec::new(),
        };
        // Each task fills the pairs and slots of its own elements, in place.
        let bounds = task_bounds(n);
        let pair_bounds: Vec<usize> = bounds.iter().map(|&e| pair_start[e] as usize).collect();
        let slot_bounds: Vec<usize> = bounds.iter().map(|&e| nbr_start[e] as usize).collect();
        let mut is = split_at_bounds(&mut p.i, &pair_bounds).into_iter();
        let mut js = split_at_bounds(&mut p.j, &pair_bounds).into_iter();
        let mut ks = split_at_bounds(&mut p.kind, &pair_bounds).into_iter();
        let mut sts = split_at_bounds(&mut p.spring_t, &pair_bounds).into_iter();
        let mut srs = split_at_bounds(&mut p.spring_r, &pair_bounds).into_iter();
        let mut sls = split_at_bounds(&mut p.slots, &slot_bounds).into_iter();
        let tasks: Vec<FillTask> = bounds
            .windows(2)
            .map(|w| FillTask {
                elements: w[0]..w[1],
                i: is.next().unwrap_or_default(),
                j: js.next().unwrap_or_default(),
                kind: ks.next().unwrap_or_default(),
                spring_t: sts.next().unwrap_or_default(),
                spring_r: srs.next().unwrap_or_default(),
                slots: sls.next().unwrap_or_default(),
            })
            .collect();
        let fill = |t: FillTask| {
            let FillTask {
                elements: range,
                i: pi,
                j: pj,
                kind: pk,
                spring_t: pst,
                spring_r: psr,
                slots,
            } = t;
            let (mut q, mut sl) = (0usize, 0usize);
            for e in range {
                let lo = below(e);
                for (k, &b) in list(e).iter().enumerate() {
                    let bu = b as usize;
                    if k >= lo {
                        let pair = pair_start[e] as usize + (k - lo);
                        slots[sl] = (pair as u32) << 1;
                        let (st, sr) = if old_has {
                            old.history(e, bu)
                        } else {
                            (0.0, 0.0)
                        };
                        pi[q] = e as u32;
                        pj[q] = b;
                        pk[q] = Friction::kind(g.class[e], g.class[bu]);
                        pst[q] = st;
                        psr[q] = sr;
                        q += 1;
                    } else {
                        let rank = list(bu)[below(bu)..].partition_point(|&x| (x as usize) < e);
                        let pair = pair_start[bu] as usize + rank;
                        slots[sl] = ((pair as u32) << 1) | 1;
                    }
                    sl += 1;
                }
            }
        };
        if tasks.len() == 1 {
            tasks.into_iter().for_each(fill);
        } else {
            tasks.into_par_iter().for_each(fill);
        }
        p.pair_start = pair_start;
        p.slot_start = nbr_start;
        p
    }

    /// Renames the elements of the stored history after a reorder and re-sorts it.
    fn remap_history(&mut self, new_of_old: &[u32], n: usize) {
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
        let mut q = PairList {
            pair_start: vec![0; n + 1],
            ..PairList::default()
        };
        for r in rows {
            q.pair_start[r.0 as usize + 1] += 1;
            q.i.push(r.0);
            q.j.push(r.1);
            q.spring_t.push(r.2);
            q.spring_r.push(r.3);
        }
        for e in 0..n {
            q.pair_start[e + 1] += q.pair_start[e];
        }
        self.pairs = q;
        let w = &self.walls;
        let mut rows: Vec<(u32, u32, f64, f64)> = (0..w.grain.len())
            .map(|k| {
                let grain = new_of_old[w.grain[k] as usize];
                (grain, w.wall[k], w.spring_t[k], w.spring_r[k])
            })
            .collect();
        rows.sort_unstable_by_key(|r| (r.0, r.1));
        self.walls = WallContacts {
            grain: rows.iter().map(|r| r.0).collect(),
            wall: rows.iter().map(|r| r.1).collect(),
            spring_t: rows.iter().map(|r| r.2).collect(),
            spring_r: rows.iter().map(|r| r.3).collect(),
            ..WallContacts::default()
        };
    }

    fn find_wall_contacts(&self, g: &Grains, walls: &[Wall]) -> WallContacts {
        let old = &self.walls;
        let skin = self.skin;
        let scan = |range: std::ops::Range<usize>| {
            let mut rows: Vec<(u32, u32, f64, f64)> = Vec::new();
            for i in range {
                // Free grains and the circles of bodies that move under forces touch walls.
                let free_body = g.class[i] == ElementClass::Body && g.inv_mass[i] > 0.0;
                if i >= g.n_free && !free_body {
                    continue;
                }
                for (w, wall) in walls.iter().enumerate() {
                    if wall.active && wall.distance([g.x[i], g.y[i]]) < g.radius[i] + skin {
                        let key = (i as u32, w as u32);
                        let (mut at, mut hi) = (0usize, old.grain.len());
                        while at < hi {
                            let mid = (at + hi) / 2;
                            if (old.grain[mid], old.wall[mid]) < key {
                                at = mid + 1;
                            } else {
                                hi = mid;
                            }
                        }
                        let hit = at < old.grain.len() && (old.grain[at], old.wall[at]) == key;
                        let (st, sr) = if hit {
                            (old.spring_t[at], old.spring_r[at])
                        } else {
                            (0.0, 0.0)
                        };
                        rows.push((key.0, key.1, st, sr));
                    }
                }
            }
            rows
        };
        let rows: Vec<(u32, u32, f64, f64)> =
            map_ranges(g.len(), scan).into_iter().flatten().collect();
        let mut start = vec![0u32; g.len() + 1];
        for r in &rows {
            start[r.0 as usize + 1] += 1;
        }
        for e in 0..g.len() {
            start[e + 1] += start[e];
        }
        WallContacts {
            start,
            fx: vec![0.0; rows.len()],
            fy: vec![0.0; rows.len()],
            grain: rows.iter().map(|r| r.0).collect(),
            wall: rows.iter().map(|r| r.1).collect(),
            spring_t: rows.iter().map(|r| r.2).collect(),
            spring_r: rows.iter().map(|r| r.3).collect(),
            normal: vec![0.0; rows.len()],
        }
    }
}

impl PairList {
    /// History of pair (a, b), a < b, or zeros when it was not in the list.
    fn history(&self, a: usize, b: usize) -> (f64, f64) {
        let (s, e) = (self.pair_start[a] as usize, self.pair_start[a + 1] as usize);
        let js = &self.j[s..e];
        match js.binary_search(&(b as u32)) {
            Ok(k) => (self.spring_t[s + k], self.spring_r[s + k]),
            Err(_) => (0.0, 0.0),
        }
    }
}
