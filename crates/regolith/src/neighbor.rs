//! Contact detection (neighbour stage): a uniform cell grid filled by counting sort (O(N)),
//! a half pair list with a skin, and the per-pair history (tangential spring, rolling angle)
//! carried across rebuilds. The lists are rebuilt only when the motion since the last build
//! could have brought a new pair or wall into contact (`Motion::needs_rebuild`).
//!
//! Every part of a rebuild gives the same result however it is split over threads: each
//! element finds its partners above it (sorted), carrying history from its own old list; the
//! rows are placed at offsets fixed by the counts; each element's pairs as j come from a
//! counting sort by j read in pair order. So nothing depends on thread count.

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
    /// The pairs in which each element is j, ordered by partner (i), so each element sums its
    /// pair forces in a fixed order: these first, then its own pairs `pair_start[e]..`.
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

/// How far elements moved since the last neighbour build: the largest displacement and the
/// bounding box of all displacement vectors. That decides whether the lists are still
/// complete, and lets a bed that moves as a whole (settling, carried) keep its lists longer
/// than the usual half-skin rule allows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Motion {
    /// Largest squared displacement [m^2] (NaN once a position is not finite).
    pub max_d2: f64,
    /// Displacement bounding box [min dx, max dx, min dy, max dy] [m] (empty: min > max).
    pub bounds: [f64; 4],
}

impl Motion {
    /// Nothing moved (the empty set of displacements).
    pub const NONE: Motion = Motion {
        max_d2: 0.0,
        bounds: [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
    };
    /// Unknown motion: the lists must be built.
    pub const UNKNOWN: Motion = Motion {
        max_d2: f64::INFINITY,
        bounds: [
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
        ],
    };

    /// Adds one element's displacement. Selects, not `f64::min`/`max`, so that a loop of these
    /// vectorises (the element pass calls it for every free grain).
    #[inline(always)]
    pub fn add(&mut self, dx: f64, dy: f64) {
        let d2 = dx * dx + dy * dy;
        let largest = if d2 > self.max_d2 { d2 } else { self.max_d2 };
        // A NaN must survive (`max` would drop it): `0 * d2` is 0, or NaN for NaN or inf.
        self.max_d2 = largest + 0.0 * d2;
        let b = &mut self.bounds;
        b[0] = if dx < b[0] { dx } else { b[0] };
        b[1] = if dx > b[1] { dx } else { b[1] };
        b[2] = if dy < b[2] { dy } else { b[2] };
        b[3] = if dy > b[3] { dy } else { b[3] };
    }

    /// Motion of the union of two sets of elements.
    pub fn merge(self, o: Motion) -> Motion {
        let max_d2 = if self.max_d2.is_nan() || o.max_d2.is_nan() {
            f64::NAN
        } else {
            self.max_d2.max(o.max_d2)
        };
        let b = (self.bounds, o.bounds);
        Motion {
            max_d2,
            bounds: [
                b.0[0].min(b.1[0]),
                b.0[1].max(b.1[1]),
                b.0[2].min(b.1[2]),
                b.0[3].max(b.1[3]),
            ],
        }
    }

    /// False once a position is not finite.
    pub fn is_finite(&self) -> bool {
        !self.max_d2.is_nan()
    }

    /// Whether the lists built with `skin` may now miss a contact. A pair's distance changes
    /// by |d_i - d_j| <= |d_i - c| + |d_j - c| for any point c; with c the centre of the
    /// displacements' bounding box each term is at most its half-diagonal h, so pair lists
    /// stay complete while 2h < skin. Walls do not move: wall contacts stay complete while
    /// every displacement is below the skin.
    pub fn needs_rebuild(&self, skin: f64) -> bool {
        let b = self.bounds;
        let (wx, wy) = ((b[1] - b[0]).max(0.0), (b[3] - b[2]).max(0.0));
        let pairs_ok = wx * wx + wy * wy < skin * skin;
        let walls_ok = self.max_d2 < skin * skin;
        !(pairs_ok && walls_ok)
    }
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

/// One rebuild task's rows of the half pair list (see `Neighbors::scan_half`).
struct HalfRows {
    count: Vec<u32>,
    j: Vec<u32>,
    kind: Vec<u8>,
    spring_t: Vec<f64>,
    spring_r: Vec<f64>,
}

impl HalfRows {
    fn with_capacity(m: usize) -> Self {
        HalfRows {
            count: Vec::new(),
            j: Vec::with_capacity(m),
            kind: Vec::with_capacity(m),
            spring_t: Vec::with_capacity(m),
            spring_r: Vec::with_capacity(m),
        }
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

/// Where one task's rows go in the pair list.
struct Placement<'a> {
    rows: &'a HalfRows,
    /// The task's first element.
    first: usize,
    i: &'a mut [u32],
    j: &'a mut [u32],
    kind: &'a mut [u8],
    spring_t: &'a mut [f64],
    spring_r: &'a mut [f64],
}

impl Placement<'_> {
    fn copy(self) {
        let rows = self.rows;
        self.j.copy_from_slice(&rows.j);
        self.kind.copy_from_slice(&rows.kind);
        self.spring_t.copy_from_slice(&rows.spring_t);
        self.spring_r.copy_from_slice(&rows.spring_r);
        let mut q = 0;
        for (off, &c) in rows.count.iter().enumerate() {
            self.i[q..q + c as usize].fill((self.first + off) as u32);
            q += c as usize;
        }
    }
}

/// Each element's pairs as j, ordered by i: a counting sort of the pair indices by `j` into
/// `slots`; returns the start of each element's entries (len = `n + 1`). The pairs are read
/// in increasing i, so the order (a fixed summation order) is the same however the work is
/// split; above `SERIAL_BELOW` pairs each thread counts and places one slice of the pairs.
fn pairs_by_j(j: &[u32], n: usize, slots: &mut [u32]) -> Vec<u32> {
    let m = j.len();
    let threads = if m < SERIAL_BELOW {
        1
    } else {
        rayon::current_num_threads().max(1)
    };
    let per = m.div_ceil(threads).max(1);
    let slices: Vec<&[u32]> = j.chunks(per).collect();
    let count = |part: &&[u32]| {
        let mut c = vec![0u32; n];
        for &b in part.iter() {
            c[b as usize] += 1;
        }
        c
    };
    let mut counts: Vec<Vec<u32>> = if slices.len() > 1 {
        slices.par_iter().map(count).collect()
    } else {
        slices.iter().map(count).collect()
    };
    // Turn the counts into each slice's first position per element.
    let mut start = vec![0u32; n + 1];
    let mut acc = 0u32;
    for e in 0..n {
        start[e] = acc;
        for c in counts.iter_mut() {
            let here = c[e];
            c[e] = acc;
            acc += here;
        }
    }
    start[n] = acc;
    /// Where the slices write: disjoint positions of one array.
    struct Target(*mut u32);
    // SAFETY: the slices write disjoint positions (each position is handed out once by the
    // offsets above), and `slots` outlives the parallel loop.
    unsafe impl Sync for Target {}
    impl Target {
        /// SAFETY: `at` is in bounds and written by no other thread.
        unsafe fn write(&self, at: usize, v: u32) {
            unsafe { *self.0.add(at) = v };
        }
    }
    let target = Target(slots.as_mut_ptr());
    assert_eq!(slots.len(), m);
    let place = |(s, (part, at)): (usize, (&&[u32], &mut Vec<u32>))| {
        let base = s * per;
        for (q, &b) in part.iter().enumerate() {
            let slot = &mut at[b as usize];
            // SAFETY: `*slot` < m = slots.len(), and no other slice writes this position.
            unsafe { target.write(*slot as usize, (base + q) as u32) };
            *slot += 1;
        }
    };
    if slices.len() > 1 {
        slices
            .par_iter()
            .zip(counts.par_iter_mut())
            .enumerate()
            .for_each(place);
    } else {
        slices
            .iter()
            .zip(counts.iter_mut())
            .enumerate()
            .for_each(place);
    }
    start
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

    /// How far the elements moved since the last build ([`Motion::UNKNOWN`] before the first
    /// build), and the index of an element whose position is not finite, if any.
    pub(crate) fn motion(&self, g: &Grains) -> (Motion, Option<usize>) {
        let n = g.len();
        if self.x_ref.len() != n {
            return (Motion::UNKNOWN, None);
        }
        let range_motion = |r: std::ops::Range<usize>| {
            let mut m = Motion::NONE;
            for k in r {
                m.add(g.x[k] - self.x_ref[k], g.y[k] - self.y_ref[k]);
            }
            m
        };
        let m = map_ranges(n, range_motion)
            .into_iter()
            .fold(Motion::NONE, Motion::merge);
        if m.is_finite() {
            (m, None)
        } else {
            let bad = (0..n).find(|&k| !(g.x[k].is_finite() && g.y[k].is_finite()));
            (m, bad)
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

        self.build_pairs(g);
        self.walls = self.find_wall_contacts(g, walls);
        self.x_ref.clear();
        self.x_ref.extend_from_slice(&g.x);
        self.y_ref.clear();
        self.y_ref.extend_from_slice(&g.y);
        self.rebuilds += 1;
        order_out
    }

    /// One task's share of the half pair list: the pairs (i, j > i) of its elements, sorted by
    /// j, with the history carried from the old list (a merge walk of two sorted lists).
    fn scan_half(&self, g: &Grains, range: std::ops::Range<usize>) -> HalfRows {
        let grid = &self.grid;
        let skin = self.skin;
        let old = &self.pairs;
        let old_has = old.pair_start.len() == g.len() + 1;
        let mut rows = HalfRows::with_capacity(range.len() * 4);
        for i in range {
            let (cx, cy, _) = grid.cell(g.x[i], g.y[i]);
            let (xi, yi, ri) = (g.x[i], g.y[i], g.radius[i]);
            let class_i = g.class[i];
            let grain_i = class_i == ElementClass::Grain;
            // A circle of a body that moves under forces (wheel) touches wall circles
            // (a rigid floor made of fixed circles, seed section 3.1).
            let moving_body_i = class_i == ElementClass::Body && g.inv_mass[i] > 0.0;
            let wall_i = class_i == ElementClass::Wall;
            let start = rows.j.len();
            for yy in cy.saturating_sub(1)..(cy + 2).min(grid.ncy) {
                let row = yy * grid.ncx;
                let (c0, c1) = (row + cx.saturating_sub(1), row + (cx + 2).min(grid.ncx));
                let (s, e) = (grid.cell_start[c0] as usize, grid.cell_start[c1] as usize);
                for &j in &grid.cell_elems[s..e] {
                    let ju = j as usize;
                    if ju <= i {
                        continue;
                    }
                    // Body and wall circles do not touch each other, nor themselves, except
                    // a moving body's circles and wall circles (a symmetric rule).
                    let cj = g.class[ju];
                    if !grain_i && cj != ElementClass::Grain {
                        let body_wall = (moving_body_i && cj == ElementClass::Wall)
                            || (wall_i && cj == ElementClass::Body && g.inv_mass[ju] > 0.0);
                        if !body_wall {
                            continue;
                        }
                    }
                    let (dx, dy) = (xi - g.x[ju], yi - g.y[ju]);
                    let reach = ri + g.radius[ju] + skin;
                    if dx * dx + dy * dy < reach * reach {
                        rows.j.push(j);
                    }
                }
            }
            rows.j[start..].sort_unstable();
            let (mut at, end) = if old_has {
                (old.pair_start[i] as usize, old.pair_start[i + 1] as usize)
            } else {
                (0, 0)
            };
            for q in start..rows.j.len() {
                let j = rows.j[q];
                while at < end && old.j[at] < j {
                    at += 1;
                }
                let hit = at < end && old.j[at] == j;
                rows.spring_t.push(if hit { old.spring_t[at] } else { 0.0 });
                rows.spring_r.push(if hit { old.spring_r[at] } else { 0.0 });
                rows.kind.push(Friction::kind(class_i, g.class[j as usize]));
            }
            rows.count.push((rows.j.len() - start) as u32);
        }
        rows
    }

    /// Half pair list with carried history, and each element's pairs as j (the transpose).
    fn build_pairs(&mut self, g: &Grains) {
        let n = g.len();
        let parts = map_ranges(n, |r| self.scan_half(g, r));
        let pair_start = offsets(
            parts
                .iter()
                .flat_map(|p| p.count.iter().map(|&c| c as usize)),
        );
        let m = pair_start[n] as usize;
        // The buffers of the old list are reused (its history was read by the scan above):
        // no fresh pages, and no serial zeroing, every rebuild. Only a grown tail is
        // initialised: every entry is written below (pairs and slots) or by the force stage
        // (forces) before anything reads it.
        let old = std::mem::take(&mut self.pairs);
        fn reuse<T: Copy>(mut v: Vec<T>, m: usize, zero: T) -> Vec<T> {
            v.truncate(m);
            v.resize(m, zero);
            v
        }
        let mut p = PairList {
            i: reuse(old.i, m, 0),
            j: reuse(old.j, m, 0),
            kind: reuse(old.kind, m, 0),
            spring_t: reuse(old.spring_t, m, 0.0),
            spring_r: reuse(old.spring_r, m, 0.0),
            fx: reuse(old.fx, m, 0.0),
            fy: reuse(old.fy, m, 0.0),
            lever: reuse(old.lever, m, 0.0),
            roll: old.roll,
            pair_start,
            slot_start: Vec::new(),
            slots: reuse(old.slots, m, 0),
        };
        // Each task's rows go to their place in the list, in parallel.
        let (mut pair_bounds, mut first) = (vec![0usize], vec![0usize]);
        for part in &parts {
            pair_bounds.push(pair_bounds[pair_bounds.len() - 1] + part.j.len());
            first.push(first[first.len() - 1] + part.count.len());
        }
        let mut is = split_at_bounds(&mut p.i, &pair_bounds).into_iter();
        let mut js = split_at_bounds(&mut p.j, &pair_bounds).into_iter();
        let mut ks = split_at_bounds(&mut p.kind, &pair_bounds).into_iter();
        let mut sts = split_at_bounds(&mut p.spring_t, &pair_bounds).into_iter();
        let mut srs = split_at_bounds(&mut p.spring_r, &pair_bounds).into_iter();
        let copies: Vec<Placement> = parts
            .iter()
            .zip(&first)
            .map(|(rows, &first)| Placement {
                rows,
                first,
                i: is.next().unwrap_or_default(),
                j: js.next().unwrap_or_default(),
                kind: ks.next().unwrap_or_default(),
                spring_t: sts.next().unwrap_or_default(),
                spring_r: srs.next().unwrap_or_default(),
            })
            .collect();
        if copies.len() == 1 {
            copies.into_iter().for_each(Placement::copy);
        } else {
            copies.into_par_iter().for_each(Placement::copy);
        }
        p.slot_start = pairs_by_j(&p.j, n, &mut p.slots);
        self.pairs = p;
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
    /// The pairs of element `e` in order of partner index, each with whether `e` is its `i`
    /// (the force in the pair arrays acts on i; j gets the opposite).
    pub fn pairs_of(&self, e: usize) -> impl Iterator<Item = (usize, bool)> + '_ {
        let as_j = &self.slots[self.slot_start[e] as usize..self.slot_start[e + 1] as usize];
        let own = self.pair_start[e] as usize..self.pair_start[e + 1] as usize;
        as_j.iter()
            .map(|&k| (k as usize, false))
            .chain(own.map(|k| (k, true)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A uniform number in [0, 1) from a 64-bit LCG (a fixed, dependency-free sequence).
    fn uniform(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A polydisperse, shuffled cloud of grains plus a few wall and body circles.
    fn cloud() -> Grains {
        let mut g = Grains::default();
        let mut state = 12345u64;
        let mut rnd = || uniform(&mut state);
        for _ in 0..3000 {
            let (x, y, r) = (0.3 * rnd(), 0.2 * rnd(), 0.001 + 0.002 * rnd());
            g.push([x, y], [0.0; 2], 0.0, r, 1.0, 1.0, 1.0, ElementClass::Grain);
        }
        for k in 0..40 {
            let x = 0.0075 * k as f64;
            g.push(
                [x, 0.1],
                [0.0; 2],
                0.0,
                0.003,
                1.0,
                0.0,
                0.0,
                ElementClass::Wall,
            );
        }
        for k in 0..20 {
            let x = 0.1 + 0.004 * k as f64;
            g.push(
                [x, 0.102],
                [0.0; 2],
                0.0,
                0.002,
                1.0,
                1.0,
                1.0,
                ElementClass::Body,
            );
        }
        g
    }

    /// Every pair within reach, by testing all of them, with the same class rule.
    fn brute_force(g: &Grains, skin: f64) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        for i in 0..g.len() {
            for j in i + 1..g.len() {
                let (ci, cj) = (g.class[i], g.class[j]);
                let moving = |e: usize| g.class[e] == ElementClass::Body && g.inv_mass[e] > 0.0;
                let body_wall = (moving(i) && cj == ElementClass::Wall)
                    || (ci == ElementClass::Wall && moving(j));
                if ci != ElementClass::Grain && cj != ElementClass::Grain && !body_wall {
                    continue;
                }
                let reach = g.radius[i] + g.radius[j] + skin;
                let (dx, dy) = (g.x[i] - g.x[j], g.y[i] - g.y[j]);
                if dx * dx + dy * dy < reach * reach {
                    out.push((i as u32, j as u32));
                }
            }
        }
        out
    }

    #[test]
    fn pair_list_matches_brute_force_and_its_transpose() {
        let mut g = cloud();
        let mut nb = Neighbors::new(0.0005);
        nb.reorder_every = 0;
        nb.rebuild(&mut g, &[]);
        let p = &nb.pairs;
        let listed: Vec<(u32, u32)> = p.i.iter().cloned().zip(p.j.iter().cloned()).collect();
        let expected = brute_force(&g, 0.0005);
        assert!(
            expected.len() > 3000,
            "too few pairs to test: {}",
            expected.len()
        );
        assert_eq!(listed, expected);
        for e in 0..g.len() {
            let own = p.pair_start[e] as usize..p.pair_start[e + 1] as usize;
            assert!(own.clone().all(|k| p.i[k] as usize == e));
            let partners: Vec<usize> = p
                .pairs_of(e)
                .map(|(k, is_i)| {
                    let (a, b) = (p.i[k] as usize, p.j[k] as usize);
                    assert_eq!(if is_i { a } else { b }, e);
                    if is_i {
                        b
                    } else {
                        a
                    }
                })
                .collect();
            let mut want: Vec<usize> = expected
                .iter()
                .filter_map(|&(a, b)| match (a as usize, b as usize) {
                    (a, b) if a == e => Some(b),
                    (a, b) if b == e => Some(a),
                    _ => None,
                })
                .collect();
            want.sort_unstable();
            assert_eq!(partners, want, "partners of element {e}");
        }
    }

    #[test]
    fn history_follows_pairs_across_rebuilds_and_reorders() {
        let mut g = cloud();
        let mut nb = Neighbors::new(0.0005);
        nb.reorder_every = 1;
        nb.rebuild(&mut g, &[]);
        // Tag every pair's history with its grains' stable ids.
        let tag = |g: &Grains, a: u32, b: u32| {
            let (ia, ib) = (g.id[a as usize] as f64, g.id[b as usize] as f64);
            (
                ia.min(ib) * 1e4 + ia.max(ib),
                if ia < ib { 1.0 } else { -1.0 },
            )
        };
        let mut want = BTreeMap::new();
        for k in 0..nb.pairs.i.len() {
            let (t, sign) = tag(&g, nb.pairs.i[k], nb.pairs.j[k]);
            nb.pairs.spring_t[k] = t;
            nb.pairs.spring_r[k] = sign * t;
            want.insert(t.to_bits(), ());
        }
        // Mirror every element so the cell order changes, then rebuild (reorders grains).
        for x in g.x.iter_mut() {
            *x = 0.3 - *x;
        }
        let order = nb.rebuild(&mut g, &[]);
        assert!(order.is_some(), "the mirrored cloud should be reordered");
        let p = &nb.pairs;
        assert_eq!(p.i.len(), want.len(), "a mirror keeps every pair");
        for k in 0..p.i.len() {
            let (t, sign) = tag(&g, p.i[k], p.j[k]);
            assert_eq!(p.spring_t[k], t, "tangential spring of pair {k}");
            assert_eq!(
                p.spring_r[k],
                sign * t,
                "rolling angle of pair {k} (antisymmetric)"
            );
        }
    }

    #[test]
    fn motion_rule_keeps_every_contact_listed() {
        let skin = 0.0005;
        let mut g = cloud();
        let mut nb = Neighbors::new(skin);
        nb.reorder_every = 0;
        nb.rebuild(&mut g, &[]);
        let listed: std::collections::BTreeSet<(u32, u32)> = nb
            .pairs
            .i
            .iter()
            .cloned()
            .zip(nb.pairs.j.iter().cloned())
            .collect();
        // The whole cloud moves by 0.7 skin (more than the half-skin rule allows) while each
        // element also moves on its own by up to 0.1 skin in each axis.
        let mut state = 99u64;
        let mut rnd = || uniform(&mut state) - 0.5;
        for k in 0..g.len() {
            g.x[k] += 0.7 * skin * 0.6 + 0.2 * skin * rnd();
            g.y[k] -= 0.7 * skin * 0.8 + 0.2 * skin * rnd();
        }
        let (m, bad) = nb.motion(&g);
        assert_eq!(bad, None);
        assert!(
            m.max_d2 > (0.5 * skin).powi(2),
            "the test must exceed the half-skin rule"
        );
        assert!(!m.needs_rebuild(skin), "{m:?}");
        for pair in brute_force(&g, 0.0) {
            assert!(
                listed.contains(&pair),
                "touching pair {pair:?} missing from the list"
            );
        }
        // Relative motion beyond the skin, or any motion beyond it, asks for a rebuild.
        let mut spread = Motion::NONE;
        spread.add(0.0, 0.0);
        spread.add(0.75 * skin, 0.75 * skin);
        assert!(spread.needs_rebuild(skin));
        let mut far = Motion::NONE;
        far.add(1.01 * skin, 0.0);
        assert!(far.needs_rebuild(skin));
        let mut nan = Motion::NONE;
        nan.add(f64::NAN, 0.0);
        assert!(!nan.is_finite());
        assert!(Motion::UNKNOWN.needs_rebuild(skin) && !Motion::NONE.needs_rebuild(skin));
    }
}
