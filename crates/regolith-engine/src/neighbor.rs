//! Contact detection (neighbour stage): a uniform cell grid filled by counting sort (O(N)),
//! a half pair list with a skin, and the per-pair history (tangential spring, rolling angle)
//! carried across rebuilds. The lists are rebuilt only when the motion since the last build
//! could have brought a new pair or wall into contact (`Motion::needs_rebuild`).
//!
//! Every part of a rebuild gives the same result however it is split over threads: each
//! element finds its partners above it (sorted), carrying history from its own old list; the
//! rows are placed at offsets fixed by the counts; each element's pairs as j come from a
//! counting sort by j read in pair order. So nothing depends on thread count.

use crate::contact::pairs::pair_type;
use crate::gather::Packed;
use crate::grains::{ElementClass, Grains};
use crate::team;
use crate::walls::Wall;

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
    /// Pair type of each pair ([`crate::contact::pairs`]): 0 grain-grain, 1 grain-wall,
    /// 2 grain-body, 3 small-large, 4 large-large.
    pub kind: Vec<u8>,
    /// Tangential spring along the current tangent \[m\] (symmetric in i and j).
    pub spring_t: Vec<f64>,
    /// Rolling angle \[rad\] (antisymmetric in i and j).
    pub spring_r: Vec<f64>,
    /// Per pair, what it does to its elements, one pair's three together (an element's sums
    /// read one piece of memory per pair, not three): `[FX, FY, LEVER]`, the force on i \[N\]
    /// and the tangential force times the lever fraction \[N\] (pair k turns each of its
    /// elements by `-r * LEVER`, see [`crate::contact::ContactForce`]). Read them with
    /// [`PairList::fx`], [`PairList::fy`] and [`PairList::lever`].
    pub force: Vec<[f64; 3]>,
    /// Rolling moment on i \[N m\] (empty when rolling resistance is off).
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
    /// Tangential spring \[m\].
    pub spring_t: Vec<f64>,
    /// Rolling angle \[rad\].
    pub spring_r: Vec<f64>,
    /// Normal force magnitude of the last evaluation \[N\].
    pub normal: Vec<f64>,
    /// Force on the grain of the last evaluation, x \[N\].
    pub fx: Vec<f64>,
    /// Force on the grain of the last evaluation, y \[N\].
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
    /// Skin added to the contact distance \[m\].
    pub skin: f64,
    /// Reorder free grains by cell every this many rebuilds (0: never).
    pub reorder_every: usize,
    /// Number of rebuilds so far.
    pub rebuilds: usize,
    /// Grain pairs.
    pub pairs: PairList,
    /// Grain-wall contacts.
    pub walls: WallContacts,
    /// Grains of radius below this are small in the pair types, the others large (infinite:
    /// no size classes) \[m\].
    pub(crate) size_split: f64,
    /// Element positions at the last build (x) [m].
    pub(crate) x_ref: Vec<f64>,
    /// Element positions at the last build (y) [m].
    pub(crate) y_ref: Vec<f64>,
    grid: Grid,
    /// The rebuild tasks' rows (scratch).
    rows: Vec<Rows>,
    /// The pair kernel's packed copy of the grain state (scratch, refilled every step).
    pub(crate) packed: Packed,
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
    /// Each element's cell (scratch of the build).
    cell_of: Vec<u32>,
}

/// Below this many items a loop runs on the calling thread (same result, no scheduling cost).
const SERIAL_BELOW: usize = 4096;
/// Elements per parallel task in the rebuild.
const TASK: usize = 512;

impl Grid {
    /// Bins every element into cells of side `2 r_max + skin`; within a cell the elements are
    /// in increasing index. The buffers of the last build are reused.
    fn rebuild(&mut self, g: &Grains, skin: f64) {
        let n = g.len();
        // The bounding box and the largest radius in one parallel pass (the radius was a
        // serial pass of its own; maxima do not depend on the order they are taken in).
        let range_box = |r: std::ops::Range<usize>| {
            let mut b = [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                0.0f64,
            ];
            for k in r {
                b[0] = b[0].min(g.x[k]);
                b[1] = b[1].min(g.y[k]);
                b[2] = b[2].max(g.x[k]);
                b[3] = b[3].max(g.y[k]);
                b[4] = b[4].max(g.radius[k]);
            }
            b
        };
        let [xmin, ymin, xmax, ymax, rmax] = if n == 0 {
            [0.0; 5]
        } else {
            map_ranges(n, range_box)
                .into_iter()
                .reduce(|a, b| {
                    [
                        a[0].min(b[0]),
                        a[1].min(b[1]),
                        a[2].max(b[2]),
                        a[3].max(b[3]),
                        a[4].max(b[4]),
                    ]
                })
                .unwrap_or([0.0; 5])
        };
        let cell = (2.0 * rmax + skin).max(1e-12);
        let inv_cell = 1.0 / cell;
        let ncx = ((xmax - xmin) * inv_cell) as usize + 1;
        let ncy = ((ymax - ymin) * inv_cell) as usize + 1;
        (self.xmin, self.ymin, self.inv_cell, self.ncx, self.ncy) =
            (xmin, ymin, inv_cell, ncx, ncy);
        let mut cell_of = std::mem::take(&mut self.cell_of);
        cell_of.resize(n, 0);
        let runs = fill_keys(&mut cell_of, |k| self.cell(g.x[k], g.y[k]).2 as u32);
        self.cell_elems.resize(n, 0);
        counting_sort(
            &cell_of,
            &runs,
            ncx * ncy,
            &mut self.cell_elems,
            &mut self.cell_start,
        );
        self.cell_of = cell_of;
    }

    #[inline]
    fn cell(&self, x: f64, y: f64) -> (usize, usize, usize) {
        let cx = (((x - self.xmin) * self.inv_cell) as usize).min(self.ncx - 1);
        let cy = (((y - self.ymin) * self.inv_cell) as usize).min(self.ncy - 1);
        (cx, cy, cy * self.ncx + cx)
    }
}

/// Elements per task of a loop over `n` elements: all of them below `SERIAL_BELOW`, else
/// equal tasks of about `TASK`, as many for each thread.
fn task_size(n: usize) -> usize {
    if n < SERIAL_BELOW {
        n.max(1)
    } else {
        team::balanced_size(n, TASK)
    }
}

/// The range of elements of task `c` of a loop over `n` elements in tasks of `size`.
fn task_range(c: usize, size: usize, n: usize) -> std::ops::Range<usize> {
    c * size..((c + 1) * size).min(n)
}

/// The first free grain not strictly inside `domain` (`[x0, x1, y0, y1]`), if any. A
/// parallel scan without branches, run before every rebuild; only a range that holds such a
/// grain is searched for the first.
pub(crate) fn first_outside(g: &Grains, domain: [f64; 4]) -> Option<usize> {
    let [x0, x1, y0, y1] = domain;
    let (x, y) = (&g.x[..g.n_free], &g.y[..g.n_free]);
    let outside = |k: usize| !((x[k] > x0) & (x[k] < x1) & (y[k] > y0) & (y[k] < y1));
    let first = |r: std::ops::Range<usize>| {
        let any = r.clone().fold(false, |a, k| a | outside(k));
        if any {
            r.into_iter().find(|&k| outside(k))
        } else {
            None
        }
    };
    map_ranges(g.n_free, first).into_iter().flatten().next()
}

/// Runs `f` on consecutive ranges of `0..n`, in parallel for large `n`, and returns the
/// per-range results in order.
fn map_ranges<T: Send>(n: usize, f: impl Fn(std::ops::Range<usize>) -> T + Sync) -> Vec<T> {
    let size = task_size(n);
    team::map(n.div_ceil(size).max(1), |c| f(task_range(c, size, n)))
}

/// Sets `out[k] = f(k)`, in parallel for long `out`; returns each task's run of keys.
fn fill_keys(out: &mut [u32], f: impl Fn(usize) -> u32 + Sync) -> Vec<KeyRun> {
    let size = task_size(out.len());
    let run = |(c, part): (usize, &mut [u32])| {
        for (q, v) in part.iter_mut().enumerate() {
            *v = f(c * size + q);
        }
        KeyRun::of(c * size, part)
    };
    team::map_items(out.chunks_mut(size).enumerate().collect(), run)
}

/// A run of consecutive keys of a counting sort and the range their values lie in, so that
/// a thread counting some buckets skips the runs that hold none of its keys. Neighbours
/// have nearby indices and cells, so most runs concern one thread only.
#[derive(Clone, Copy, Debug, PartialEq)]
struct KeyRun {
    /// The run's keys are `keys[first..end]`.
    first: usize,
    end: usize,
    /// Smallest and largest key of the run (empty run: `lo > hi`).
    lo: u32,
    hi: u32,
}

impl KeyRun {
    /// The run of `keys`, which start at index `first`.
    fn of(first: usize, keys: &[u32]) -> KeyRun {
        let (mut lo, mut hi) = (u32::MAX, 0);
        for &k in keys {
            lo = lo.min(k);
            hi = hi.max(k);
        }
        KeyRun {
            first,
            end: first + keys.len(),
            lo,
            hi,
        }
    }

    /// Whether some key of the run may lie in `buckets`.
    fn meets(&self, buckets: &std::ops::Range<usize>) -> bool {
        self.lo <= self.hi
            && (self.hi as usize) >= buckets.start
            && (self.lo as usize) < buckets.end
    }
}

/// Stable counting sort: `out` gets the indices of `keys` grouped by key, in increasing
/// index within a key; `starts` gets where each key's group starts (len = `buckets + 1`). The
/// result is unique, so it is the same however the work is split. Above `SERIAL_BELOW` keys
/// each thread owns a range of buckets: it reads the keys and counts, then places, only
/// those in its range, so every thread writes its own part of `starts` and of `out` (no
/// shared cache lines, no locks). `runs` cut `keys` into consecutive runs, in order; a thread
/// reads only the runs that may hold keys of its range (one run of all keys reads them all).
fn counting_sort(
    keys: &[u32],
    runs: &[KeyRun],
    buckets: usize,
    out: &mut [u32],
    starts: &mut Vec<u32>,
) {
    let m = keys.len();
    assert_eq!(out.len(), m);
    starts.clear();
    starts.resize(buckets + 1, 0);
    let threads = if m < SERIAL_BELOW {
        1
    } else {
        team::threads().clamp(1, buckets.max(1))
    };
    let bounds = bucket_bounds(runs, buckets, threads);
    // Phase 1: each range's counts, and its total.
    debug_assert!(runs.windows(2).all(|w| w[0].end == w[1].first));
    debug_assert!(runs.first().map_or(0, |r| r.first) == 0);
    debug_assert!(runs.last().map_or(0, |r| r.end) == m);
    let mine = |t: usize| {
        let range = bounds[t]..bounds[t + 1];
        runs.iter().filter(move |r| r.meets(&range))
    };
    let count = |(t, counts): (usize, &mut [u32])| -> usize {
        let b0 = bounds[t];
        for run in mine(t) {
            for &key in &keys[run.first..run.end] {
                let local = (key as usize).wrapping_sub(b0);
                if local < counts.len() {
                    counts[local] += 1;
                }
            }
        }
        counts.iter().map(|&c| c as usize).sum()
    };
    let mut parts = split_at_bounds(&mut starts[..buckets], &bounds);
    let totals = team::map_items(
        parts.iter_mut().map(|c| &mut **c).enumerate().collect(),
        count,
    );
    let mut out_bounds = vec![0usize];
    for t in &totals {
        out_bounds.push(out_bounds[out_bounds.len() - 1] + t);
    }
    // Phase 2: counts to starts within each range, then its keys to its part of `out`.
    let place = |(t, (starts, out)): (usize, (&mut [u32], &mut [u32]))| {
        let (b0, base) = (bounds[t], out_bounds[t]);
        let mut acc = base as u32;
        for s in starts.iter_mut() {
            let c = *s;
            *s = acc;
            acc += c;
        }
        // Each start serves as its group's cursor, then is shifted back by one group.
        for run in mine(t) {
            for (q, &key) in keys[run.first..run.end].iter().enumerate() {
                let local = (key as usize).wrapping_sub(b0);
                if local < starts.len() {
                    out[(starts[local] - base as u32) as usize] = (run.first + q) as u32;
                    starts[local] += 1;
                }
            }
        }
        // A range of no buckets (no elements at all) has nothing to shift.
        if let Some(last) = starts.len().checked_sub(1) {
            starts.copy_within(..last, 1);
            starts[0] = base as u32;
        }
    };
    let outs = split_at_bounds(out, &out_bounds);
    team::map_items(parts.into_iter().zip(outs).enumerate().collect(), place);
    starts[buckets] = m as u32;
}

/// Where each thread's range of buckets starts (`threads + 1` bounds, the first 0, the last
/// `buckets`). With a few runs per thread, at the smallest key of the run that starts each
/// thread's share of the runs: runs in roughly increasing keys (elements in cell order)
/// then give each thread about as many keys, where equal ranges of cells would give one
/// thread the bed and the other the empty cells above it. Any bounds sort the same.
fn bucket_bounds(runs: &[KeyRun], buckets: usize, threads: usize) -> Vec<usize> {
    let even = |t: usize| t * buckets / threads;
    let by_runs = runs.len() >= 2 * threads;
    let mut bounds = vec![0; threads + 1];
    for t in 1..threads {
        let at = if by_runs {
            (runs[t * runs.len() / threads].lo as usize).min(buckets)
        } else {
            even(t)
        };
        bounds[t] = at.max(bounds[t - 1]);
    }
    bounds[threads] = buckets;
    bounds
}

/// The lists of the last build, read for the history of the next one. After a reorder they
/// are still in the old numbering, and `old_of_new` renames.
struct History<'a> {
    pairs: &'a PairList,
    walls: &'a WallContacts,
    /// Whether the lists were built for this many elements (false before the first build).
    valid: bool,
    /// Old index of each element, when the elements were reordered since the last build.
    old_of_new: Option<&'a [u32]>,
}

impl History<'_> {
    /// Springs (tangential, rolling) of pair (a, b) in the old numbering, from the short row
    /// of the smaller index; the rolling angle changes sign when i and j swap.
    fn renamed_pair(&self, a: u32, b: u32) -> (f64, f64) {
        let (lo, hi, sign) = if a < b { (a, b, 1.0) } else { (b, a, -1.0) };
        let p = self.pairs;
        let row = p.pair_start[lo as usize] as usize..p.pair_start[lo as usize + 1] as usize;
        match row.into_iter().find(|&k| p.j[k] == hi) {
            Some(k) => (p.spring_t[k], sign * p.spring_r[k]),
            None => (0.0, 0.0),
        }
    }
}

/// One rebuild task's rows: the half pair list and the wall contacts of its elements. Kept
/// between rebuilds so that their buffers are reused (fresh ones cost page faults, and
/// freeing on one thread what another allocated is slow).
#[derive(Clone, Debug, Default)]
struct Rows {
    /// Pairs of each element as i.
    pair_count: Vec<u32>,
    j: Vec<u32>,
    kind: Vec<u8>,
    spring_t: Vec<f64>,
    spring_r: Vec<f64>,
    /// Wall contacts of each element.
    wall_count: Vec<u32>,
    wall: Vec<u32>,
    wall_spring_t: Vec<f64>,
    wall_spring_r: Vec<f64>,
}

impl Rows {
    fn clear(&mut self) {
        self.pair_count.clear();
        self.j.clear();
        self.kind.clear();
        self.spring_t.clear();
        self.spring_r.clear();
        self.wall_count.clear();
        self.wall.clear();
        self.wall_spring_t.clear();
        self.wall_spring_r.clear();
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

/// Running sums of `counts` from `base`: the start of each row.
fn row_starts(base: usize, counts: &[u32], out: &mut [u32]) {
    let mut acc = base as u32;
    for (o, &c) in out.iter_mut().zip(counts) {
        *o = acc;
        acc += c;
    }
}

/// Each row's entries get the index of the element owning the row (`first` + row).
fn fill_owners(first: usize, counts: &[u32], out: &mut [u32]) {
    let mut q = 0;
    for (row, &c) in counts.iter().enumerate() {
        out[q..q + c as usize].fill((first + row) as u32);
        q += c as usize;
    }
}

/// Where one task's rows go in the new lists: its ranges of every array.
struct Placement<'a> {
    rows: &'a Rows,
    /// The task's first element, first pair and first wall contact.
    first: usize,
    pair_base: usize,
    wall_base: usize,
    pair_start: &'a mut [u32],
    i: &'a mut [u32],
    j: &'a mut [u32],
    kind: &'a mut [u8],
    spring_t: &'a mut [f64],
    spring_r: &'a mut [f64],
    wall_start: &'a mut [u32],
    grain: &'a mut [u32],
    wall: &'a mut [u32],
    wall_spring_t: &'a mut [f64],
    wall_spring_r: &'a mut [f64],
    x_ref: &'a mut [f64],
    y_ref: &'a mut [f64],
}

impl Placement<'_> {
    /// Copies the rows into place; returns the run of their partners (`j`).
    fn copy(self, g: &Grains) -> KeyRun {
        let rows = self.rows;
        row_starts(self.pair_base, &rows.pair_count, self.pair_start);
        self.j.copy_from_slice(&rows.j);
        self.kind.copy_from_slice(&rows.kind);
        self.spring_t.copy_from_slice(&rows.spring_t);
        self.spring_r.copy_from_slice(&rows.spring_r);
        fill_owners(self.first, &rows.pair_count, self.i);
        row_starts(self.wall_base, &rows.wall_count, self.wall_start);
        self.wall.copy_from_slice(&rows.wall);
        self.wall_spring_t.copy_from_slice(&rows.wall_spring_t);
        self.wall_spring_r.copy_from_slice(&rows.wall_spring_r);
        fill_owners(self.first, &rows.wall_count, self.grain);
        let last = self.first + rows.pair_count.len();
        self.x_ref.copy_from_slice(&g.x[self.first..last]);
        self.y_ref.copy_from_slice(&g.y[self.first..last]);
        KeyRun::of(self.pair_base, &rows.j)
    }
}

/// `v` with length `m`, reusing its buffer: entries that stay are not cleared, because every
/// entry is written before it is read.
fn reuse<T: Copy>(mut v: Vec<T>, m: usize, zero: T) -> Vec<T> {
    v.truncate(m);
    v.resize(m, zero);
    v
}

impl Neighbors {
    /// Empty state with skin `skin` \[m\].
    pub fn new(skin: f64) -> Self {
        Neighbors {
            skin,
            reorder_every: 16,
            rebuilds: 0,
            pairs: PairList::default(),
            walls: WallContacts::default(),
            size_split: f64::INFINITY,
            x_ref: Vec::new(),
            y_ref: Vec::new(),
            grid: Grid::default(),
            rows: Vec::new(),
            packed: Packed::default(),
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
        self.grid.rebuild(g, self.skin);
        let mut order_out = None;
        let mut old_of_new: Option<Vec<u32>> = None;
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
                // Positions are unchanged, so are the cells; renamed, each cell is still in
                // increasing index (its free grains were numbered in cell order, and body
                // circles keep the highest indices).
                for e in self.grid.cell_elems.iter_mut() {
                    *e = new_of_old[*e as usize];
                }
                old_of_new = Some(
                    order
                        .iter()
                        .cloned()
                        .chain(g.n_free as u32..n as u32)
                        .collect(),
                );
                order_out = Some(order);
            }
        }

        self.build_lists(g, walls, old_of_new.as_deref());
        self.rebuilds += 1;
        order_out
    }

    /// One task's rows: the pairs (i, j > i) of its elements sorted by j, and their wall
    /// contacts sorted by wall, with the history carried from the last build.
    fn scan(
        &self,
        g: &Grains,
        walls: &[Wall],
        history: &History,
        range: std::ops::Range<usize>,
        rows: &mut Rows,
    ) {
        let grid = &self.grid;
        let (skin, split) = (self.skin, self.size_split);
        rows.clear();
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
            let old = history.pairs;
            match (history.valid, history.old_of_new) {
                (false, _) => {
                    let m = rows.j.len() - start;
                    rows.spring_t.extend(std::iter::repeat_n(0.0, m));
                    rows.spring_r.extend(std::iter::repeat_n(0.0, m));
                }
                (true, None) => {
                    // A merge walk of the new row and the old row of i, both sorted by j.
                    let (mut at, end) =
                        (old.pair_start[i] as usize, old.pair_start[i + 1] as usize);
                    for q in start..rows.j.len() {
                        let j = rows.j[q];
                        while at < end && old.j[at] < j {
                            at += 1;
                        }
                        let hit = at < end && old.j[at] == j;
                        rows.spring_t.push(if hit { old.spring_t[at] } else { 0.0 });
                        rows.spring_r.push(if hit { old.spring_r[at] } else { 0.0 });
                    }
                }
                (true, Some(o)) => {
                    for q in start..rows.j.len() {
                        let (st, sr) = history.renamed_pair(o[i], o[rows.j[q] as usize]);
                        rows.spring_t.push(st);
                        rows.spring_r.push(sr);
                    }
                }
            }
            for q in start..rows.j.len() {
                let j = rows.j[q] as usize;
                rows.kind
                    .push(pair_type(class_i, ri, g.class[j], g.radius[j], split));
            }
            rows.pair_count.push((rows.j.len() - start) as u32);

            // Free grains and the circles of bodies that move under forces touch walls.
            let wall_start = rows.wall.len();
            if i < g.n_free || moving_body_i {
                let old = history.walls;
                let (mut at, end) = match (history.valid, history.old_of_new) {
                    (false, _) => (0, 0),
                    (true, o) => {
                        let a = o.map_or(i, |o| o[i] as usize);
                        (old.start[a] as usize, old.start[a + 1] as usize)
                    }
                };
                for (w, wall) in walls.iter().enumerate() {
                    if !(wall.active && wall.distance([xi, yi]) < ri + skin) {
                        continue;
                    }
                    let w = w as u32;
                    while at < end && old.wall[at] < w {
                        at += 1;
                    }
                    let hit = at < end && old.wall[at] == w;
                    rows.wall.push(w);
                    rows.wall_spring_t
                        .push(if hit { old.spring_t[at] } else { 0.0 });
                    rows.wall_spring_r
                        .push(if hit { old.spring_r[at] } else { 0.0 });
                }
            }
            rows.wall_count.push((rows.wall.len() - wall_start) as u32);
        }
    }

    /// The half pair list and the wall contacts with carried history, each element's pairs
    /// as j (the transpose), and the reference positions. Each task scans its elements, then
    /// copies its rows into place; only the per-task offsets are computed serially.
    fn build_lists(&mut self, g: &Grains, walls: &[Wall], old_of_new: Option<&[u32]>) {
        let n = g.len();
        let history = History {
            pairs: &self.pairs,
            walls: &self.walls,
            valid: self.pairs.pair_start.len() == n + 1 && self.walls.start.len() == n + 1,
            old_of_new,
        };
        let mut parts = std::mem::take(&mut self.rows);
        let size = task_size(n);
        parts.resize_with(n.div_ceil(size).max(1), Rows::default);
        let scan = |(c, rows): (usize, &mut Rows)| {
            self.scan(g, walls, &history, task_range(c, size, n), rows)
        };
        team::map_items(parts.iter_mut().enumerate().collect(), scan);
        let (mut elem_bounds, mut pair_bounds, mut wall_bounds) = (vec![0], vec![0], vec![0]);
        for part in &parts {
            elem_bounds.push(elem_bounds[elem_bounds.len() - 1] + part.pair_count.len());
            pair_bounds.push(pair_bounds[pair_bounds.len() - 1] + part.j.len());
            wall_bounds.push(wall_bounds[wall_bounds.len() - 1] + part.wall.len());
        }
        let (m, mw) = (pair_bounds[parts.len()], wall_bounds[parts.len()]);
        // The buffers of the old lists are reused (their history was read by the scan): no
        // fresh pages, and no serial zeroing, every rebuild.
        let old = std::mem::take(&mut self.pairs);
        let mut p = PairList {
            i: reuse(old.i, m, 0),
            j: reuse(old.j, m, 0),
            kind: reuse(old.kind, m, 0),
            spring_t: reuse(old.spring_t, m, 0.0),
            spring_r: reuse(old.spring_r, m, 0.0),
            force: reuse(old.force, m, [0.0; 3]),
            roll: old.roll,
            pair_start: reuse(old.pair_start, n + 1, 0),
            slot_start: old.slot_start,
            slots: reuse(old.slots, m, 0),
        };
        let old = std::mem::take(&mut self.walls);
        // Forces and normals of wall contacts are written by the force stage before use.
        let mut wc = WallContacts {
            start: reuse(old.start, n + 1, 0),
            grain: reuse(old.grain, mw, 0),
            wall: reuse(old.wall, mw, 0),
            spring_t: reuse(old.spring_t, mw, 0.0),
            spring_r: reuse(old.spring_r, mw, 0.0),
            normal: reuse(old.normal, mw, 0.0),
            fx: reuse(old.fx, mw, 0.0),
            fy: reuse(old.fy, mw, 0.0),
        };
        p.pair_start[n] = m as u32;
        wc.start[n] = mw as u32;
        self.x_ref.resize(n, 0.0);
        self.y_ref.resize(n, 0.0);
        let j_runs = {
            let mut ps = split_at_bounds(&mut p.pair_start[..n], &elem_bounds).into_iter();
            let mut is = split_at_bounds(&mut p.i, &pair_bounds).into_iter();
            let mut js = split_at_bounds(&mut p.j, &pair_bounds).into_iter();
            let mut ks = split_at_bounds(&mut p.kind, &pair_bounds).into_iter();
            let mut sts = split_at_bounds(&mut p.spring_t, &pair_bounds).into_iter();
            let mut srs = split_at_bounds(&mut p.spring_r, &pair_bounds).into_iter();
            let mut ws = split_at_bounds(&mut wc.start[..n], &elem_bounds).into_iter();
            let mut gs = split_at_bounds(&mut wc.grain, &wall_bounds).into_iter();
            let mut wls = split_at_bounds(&mut wc.wall, &wall_bounds).into_iter();
            let mut wsts = split_at_bounds(&mut wc.spring_t, &wall_bounds).into_iter();
            let mut wsrs = split_at_bounds(&mut wc.spring_r, &wall_bounds).into_iter();
            let mut xs = split_at_bounds(&mut self.x_ref, &elem_bounds).into_iter();
            let mut ys = split_at_bounds(&mut self.y_ref, &elem_bounds).into_iter();
            let copies: Vec<Placement> = parts
                .iter()
                .enumerate()
                .map(|(t, rows)| Placement {
                    rows,
                    first: elem_bounds[t],
                    pair_base: pair_bounds[t],
                    wall_base: wall_bounds[t],
                    pair_start: ps.next().unwrap_or_default(),
                    i: is.next().unwrap_or_default(),
                    j: js.next().unwrap_or_default(),
                    kind: ks.next().unwrap_or_default(),
                    spring_t: sts.next().unwrap_or_default(),
                    spring_r: srs.next().unwrap_or_default(),
                    wall_start: ws.next().unwrap_or_default(),
                    grain: gs.next().unwrap_or_default(),
                    wall: wls.next().unwrap_or_default(),
                    wall_spring_t: wsts.next().unwrap_or_default(),
                    wall_spring_r: wsrs.next().unwrap_or_default(),
                    x_ref: xs.next().unwrap_or_default(),
                    y_ref: ys.next().unwrap_or_default(),
                })
                .collect();
            team::map_items(copies, |c| c.copy(g))
        };
        // Each element's pairs as j, ordered by i: the pair indices sorted by j (stable, so in
        // increasing i within an element).
        counting_sort(&p.j, &j_runs, n, &mut p.slots, &mut p.slot_start);
        self.pairs = p;
        self.walls = wc;
        self.rows = parts;
    }
}

impl PairList {
    /// Force on i of pair `k`, x [N].
    #[inline]
    pub fn fx(&self, k: usize) -> f64 {
        self.force[k][0]
    }

    /// Force on i of pair `k`, y [N].
    #[inline]
    pub fn fy(&self, k: usize) -> f64 {
        self.force[k][1]
    }

    /// Tangential force of pair `k` times its lever fraction [N].
    #[inline]
    pub fn lever(&self, k: usize) -> f64 {
        self.force[k][2]
    }

    /// Rolling moment on i of pair `k` [N m] (0 without rolling resistance).
    #[inline]
    pub fn roll(&self, k: usize) -> f64 {
        self.roll.get(k).copied().unwrap_or(0.0)
    }

    /// The pairs of element `e` in order of partner index, each with whether `e` is its `i`
    /// (the force in the pair arrays acts on i; j gets the opposite). An element the list has
    /// not indexed (a world not stepped yet, as a run with no settling samples) has none.
    pub fn pairs_of(&self, e: usize) -> impl Iterator<Item = (usize, bool)> + '_ {
        let range = |start: &[u32]| match (start.get(e), start.get(e + 1)) {
            (Some(&a), Some(&b)) => a as usize..b as usize,
            _ => 0..0,
        };
        let as_j = &self.slots[range(&self.slot_start)];
        let own = range(&self.pair_start);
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
    fn counting_sort_of_nothing_into_no_buckets() {
        // A world of walls alone has no elements: its pair slots sort into zero buckets.
        let (mut out, mut starts) = (Vec::new(), vec![5; 3]);
        counting_sort(&[], &[KeyRun::of(0, &[])], 0, &mut out, &mut starts);
        assert_eq!(starts, vec![0]);
    }

    #[test]
    fn counting_sort_reading_only_its_runs_sorts_every_key() {
        let mut state = 11u64;
        // Keys near their index, as neighbours' are, and now and then one far above (the
        // partners that are body circles): most runs concern one thread's buckets only.
        let n = 9_000usize;
        let keys: Vec<u32> = (0..30_000)
            .map(|k| {
                let far = uniform(&mut state) < 0.01;
                let near = k / 4 + (uniform(&mut state) * 40.0) as usize;
                (if far { n - 1 } else { near.min(n - 1) }) as u32
            })
            .collect();
        // Runs in increasing keys split the buckets by runs; reversed, the bounds pile up.
        let reversed: Vec<u32> = keys.iter().rev().cloned().collect();
        for keys in [keys, reversed] {
            let mut want: Vec<u32> = (0..keys.len() as u32).collect();
            want.sort_by_key(|&k| keys[k as usize]);
            let runs: Vec<KeyRun> = keys
                .chunks(37)
                .enumerate()
                .map(|(c, part)| KeyRun::of(37 * c, part))
                .collect();
            for threads in [1, 2, 3, 8] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let (mut out, mut starts) = (vec![0; keys.len()], Vec::new());
                pool.install(|| counting_sort(&keys, &runs, n, &mut out, &mut starts));
                assert_eq!(out, want, "{threads} threads");
                assert_eq!(starts[n] as usize, keys.len());
            }
        }
    }

    #[test]
    fn bucket_bounds_follow_the_runs_and_stay_in_order() {
        let run = |first: usize, lo: u32, hi: u32| KeyRun {
            first,
            end: first + 10,
            lo,
            hi,
        };
        // Keys in the lower tenth of the buckets (a bed below empty cells): split at the
        // middle run, not at the middle bucket.
        let runs: Vec<KeyRun> = (0..8)
            .map(|k| run(10 * k, 10 * k as u32, 10 * k as u32 + 9))
            .collect();
        assert_eq!(bucket_bounds(&runs, 800, 2), vec![0, 40, 800]);
        // Few runs: equal ranges of buckets.
        assert_eq!(bucket_bounds(&runs[..3], 800, 2), vec![0, 400, 800]);
        // Runs in decreasing keys, and an empty run: bounds never decrease nor pass the end.
        let mut down: Vec<KeyRun> = runs.iter().rev().cloned().collect();
        down[5] = KeyRun::of(50, &[]);
        let b = bucket_bounds(&down, 800, 4);
        assert!(
            b.windows(2).all(|w| w[0] <= w[1]) && b[0] == 0 && b[4] == 800,
            "{b:?}"
        );
    }

    #[test]
    fn first_outside_finds_the_first_grain_out_of_the_domain() {
        // More grains than SERIAL_BELOW, so that the scan runs in parallel tasks.
        let mut g = Grains::default();
        let mut state = 5u64;
        for _ in 0..10_000 {
            let p = [
                0.1 + 0.8 * uniform(&mut state),
                0.1 + 0.8 * uniform(&mut state),
            ];
            g.push(p, [0.0; 2], 0.0, 0.001, 1.0, 1.0, 1.0, ElementClass::Grain);
        }
        let domain = [0.0, 1.0, 0.0, 1.0];
        let serial = |g: &Grains| {
            (0..g.n_free).find(|&k| {
                !(g.x[k] > domain[0]
                    && g.x[k] < domain[1]
                    && g.y[k] > domain[2]
                    && g.y[k] < domain[3])
            })
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        assert_eq!(pool.install(|| first_outside(&g, domain)), serial(&g));
        let n = g.n_free;
        for (k, x, y) in [(n - 1, 2.0, 0.5), (n / 2, 0.5, -1.0), (7, f64::NAN, 0.5)] {
            g.x[k] = x;
            g.y[k] = y;
            let found = pool.install(|| first_outside(&g, domain));
            assert_eq!(found, Some(k));
            assert_eq!(found, serial(&g));
        }
    }

    #[test]
    fn counting_sort_is_a_stable_sort_for_any_thread_count() {
        let mut state = 7u64;
        // Long enough for the parallel path; some buckets empty, some crowded.
        let keys: Vec<u32> = (0..20_000)
            .map(|_| (uniform(&mut state).powi(2) * 700.0) as u32)
            .collect();
        let mut want: Vec<u32> = (0..keys.len() as u32).collect();
        want.sort_by_key(|&k| keys[k as usize]);
        for threads in [1, 2, 3, 8] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            // Buffers left over from another sort are reused.
            let (mut out, mut starts) = (vec![9; keys.len()], vec![5; 3]);
            let whole = [KeyRun::of(0, &keys)];
            pool.install(|| counting_sort(&keys, &whole, 701, &mut out, &mut starts));
            assert_eq!(starts.len(), 702);
            assert_eq!(out, want, "{threads} threads");
            for b in 0..701 {
                let group = &out[starts[b] as usize..starts[b + 1] as usize];
                assert!(group.iter().all(|&k| keys[k as usize] == b as u32));
            }
            assert_eq!(starts[701] as usize, keys.len());
        }
    }

    #[test]
    fn history_follows_pairs_across_rebuilds_and_reorders() {
        let mut g = cloud();
        let mut nb = Neighbors::new(0.0005);
        nb.reorder_every = 1;
        // A floor and a ceiling: a mirror in x keeps every grain's distance to them.
        let walls = [
            Wall::new([-1.0, 0.0], [1.0, 0.0]),
            Wall::new([-1.0, 0.2], [1.0, 0.2]),
        ];
        nb.rebuild(&mut g, &walls);
        // Tag every pair's and wall contact's history with stable ids.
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
        let wall_tag =
            |g: &Grains, grain: u32, wall: u32| g.id[grain as usize] as f64 * 10.0 + wall as f64;
        let wc = &mut nb.walls;
        for k in 0..wc.grain.len() {
            wc.spring_t[k] = wall_tag(&g, wc.grain[k], wc.wall[k]);
            wc.spring_r[k] = -wall_tag(&g, wc.grain[k], wc.wall[k]);
        }
        let wall_contacts = wc.grain.len();
        assert!(
            wall_contacts > 20,
            "too few wall contacts to test: {wall_contacts}"
        );
        // Mirror every element so the cell order changes, then rebuild (reorders grains).
        for x in g.x.iter_mut() {
            *x = 0.3 - *x;
        }
        let order = nb.rebuild(&mut g, &walls);
        assert!(order.is_some(), "the mirrored cloud should be reordered");
        let wc = &nb.walls;
        assert_eq!(
            wc.grain.len(),
            wall_contacts,
            "a mirror keeps every wall contact"
        );
        for k in 0..wc.grain.len() {
            let t = wall_tag(&g, wc.grain[k], wc.wall[k]);
            assert_eq!(
                (wc.spring_t[k], wc.spring_r[k]),
                (t, -t),
                "wall contact {k}"
            );
            let own = wc.start[wc.grain[k] as usize] as usize
                ..wc.start[wc.grain[k] as usize + 1] as usize;
            assert!(own.contains(&k), "wall contact {k} outside its grain's row");
        }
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
