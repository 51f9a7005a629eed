//! Candidate partners for the neighbour lists, so that a rebuild need not scan the grid for
//! every element. The candidates of a grain are its partners within a wider reach than the
//! lists' (the skin plus a margin) when they were found. An element that has since moved
//! less than half the margin is *slow*: every slow partner within the lists' reach now is
//! among its candidates. The others (*fast*: grains thrown by a leg, and every body circle,
//! which is never a candidate) are searched for in a grid of the current positions. Both
//! searches apply the same distance test to the same numbers as a scan of the grid, so the
//! lists, and every result, are the ones that scan would give; the cache only saves work.
//! The candidates are found anew when too many elements are fast, when the elements are
//! reordered, or when what they depend on (skin, radii, classes, walls) changed.

use super::{fill_ranges, task_range, task_size, Grid};
use crate::contact::pairs::pair_type;
use crate::grains::{ElementClass, Grains};
use crate::team;
use crate::walls::Wall;

/// Margin of the candidates, in skins.
const MARGIN: f64 = 1.0;
/// The share of half the margin that a slow element may move: the rest covers rounding.
const MARGIN_USE: f64 = 0.999;
/// Above one fast element in this many (body circles aside), the candidates are found anew.
const MOST_FAST: usize = 8;

/// One task's candidates: the partners above each of its elements (sorted, with their pair
/// type) and the walls each may touch (sorted).
#[derive(Clone, Debug, Default)]
pub(super) struct TaskRows {
    /// Per element of the task, the end of its row in `j` (its start is the one before's).
    pair_end: Vec<u32>,
    pub j: Vec<u32>,
    pub kind: Vec<u8>,
    /// Per element of the task, the end of its row in `wall`.
    wall_end: Vec<u32>,
    pub wall: Vec<u32>,
}

impl TaskRows {
    /// Element `local` of the task: its candidate pairs and its candidate walls.
    pub fn rows(&self, local: usize) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let end = |v: &[u32], k: usize| if k == 0 { 0 } else { v[k - 1] as usize };
        (
            end(&self.pair_end, local)..self.pair_end[local] as usize,
            end(&self.wall_end, local)..self.wall_end[local] as usize,
        )
    }
}

/// What the candidates were found for: if any of it changed they are found anew.
#[derive(Clone, Debug, Default, PartialEq)]
struct Basis {
    skin: f64,
    split: u64,
    n_free: usize,
    class: Vec<ElementClass>,
    radius: Vec<f64>,
    walls: Vec<[f64; 4]>,
}

impl Basis {
    fn of(g: &Grains, walls: &[Wall], skin: f64, split: f64) -> Self {
        Basis {
            skin,
            split: split.to_bits(),
            n_free: g.n_free,
            class: g.class.clone(),
            radius: g.radius.clone(),
            walls: walls
                .iter()
                .map(|w| [w.a[0], w.a[1], w.b[0], w.b[1]])
                .collect(),
        }
    }

    fn holds(&self, g: &Grains, walls: &[Wall], skin: f64, split: f64) -> bool {
        self.skin == skin
            && self.split == split.to_bits()
            && self.n_free == g.n_free
            && self.class == g.class
            && self.radius == g.radius
            && self.walls.len() == walls.len()
            && (self.walls.iter().zip(walls)).all(|(p, w)| *p == [w.a[0], w.a[1], w.b[0], w.b[1]])
    }
}

/// The candidates, by task of the element range, with the positions they were found at.
#[derive(Clone, Debug, Default)]
pub(super) struct Candidates {
    basis: Option<Basis>,
    /// Elements per task.
    pub size: usize,
    pub tasks: Vec<TaskRows>,
    x: Vec<f64>,
    y: Vec<f64>,
}

/// The reach added to the contact distance for candidates.
pub(super) fn candidate_skin(skin: f64) -> f64 {
    skin * (1.0 + MARGIN)
}

/// Whether elements `lo < hi` may touch: one is a grain, or one is a circle of a body that
/// moves under forces and the other a wall circle (a rigid floor of fixed circles, seed
/// section 3.1). Body and wall circles do not touch each other, nor themselves, otherwise.
#[inline]
pub(super) fn may_touch(g: &Grains, lo: usize, hi: usize) -> bool {
    let (ci, cj) = (g.class[lo], g.class[hi]);
    if ci == ElementClass::Grain || cj == ElementClass::Grain {
        return true;
    }
    let moving = |e: usize| g.class[e] == ElementClass::Body && g.inv_mass[e] > 0.0;
    (moving(lo) && cj == ElementClass::Wall) || (ci == ElementClass::Wall && moving(hi))
}

impl Candidates {
    /// Forgets the candidates (the next rebuild finds them anew).
    pub fn clear(&mut self) {
        self.basis = None;
    }

    /// Marks the fast elements in `fast` (see the module's comment). False when the
    /// candidates cannot serve: none, found for another basis, or too many fast elements.
    pub fn classify(
        &self,
        g: &Grains,
        walls: &[Wall],
        skin: f64,
        split: f64,
        fast: &mut Vec<bool>,
    ) -> bool {
        let Some(b) = &self.basis else { return false };
        if !b.holds(g, walls, skin, split) || self.x.len() != g.len() {
            return false;
        }
        let limit = MARGIN_USE * 0.5 * (candidate_skin(skin) - skin);
        let limit2 = limit * limit;
        fast.resize(g.len(), false);
        fill_ranges(fast, |k| {
            let (dx, dy) = (g.x[k] - self.x[k], g.y[k] - self.y[k]);
            // A position that is not finite fails the test: that element is fast too.
            let slow = dx * dx + dy * dy < limit2;
            g.class[k] == ElementClass::Body || !slow
        });
        // Body circles are fast by design; too many fast others make the candidates stale.
        let bodies = g.class.iter().filter(|&&c| c == ElementClass::Body).count();
        let n_fast = fast.iter().filter(|&&f| f).count() - bodies;
        n_fast * MOST_FAST <= g.len() - bodies
    }

    /// Finds the candidates of every element from `grid`, whose cells must be at least
    /// twice the largest radius plus [`candidate_skin`].
    pub fn build(&mut self, grid: &Grid, g: &Grains, walls: &[Wall], skin: f64, split: f64) {
        let n = g.len();
        let size = task_size(n);
        let mut tasks = std::mem::take(&mut self.tasks);
        tasks.resize_with(n.div_ceil(size).max(1), TaskRows::default);
        let reach = (candidate_skin(skin), split);
        let find = |(c, rows): (usize, &mut TaskRows)| {
            scan_task(grid, g, walls, reach, task_range(c, size, n), rows)
        };
        team::map_items(tasks.iter_mut().enumerate().collect(), find);
        self.tasks = tasks;
        self.size = size;
        self.x.clone_from(&g.x);
        self.y.clone_from(&g.y);
        self.basis = Some(Basis::of(g, walls, skin, split));
    }
}

/// One task's candidates from the grid: for each element that is not a body circle, the
/// partners above it that are not body circles, may touch it and lie within the contact
/// distance plus `skin`; for each free grain, the walls within its radius plus `skin`.
fn scan_task(
    grid: &Grid,
    g: &Grains,
    walls: &[Wall],
    (skin, split): (f64, f64),
    range: std::ops::Range<usize>,
    rows: &mut TaskRows,
) {
    rows.pair_end.clear();
    rows.j.clear();
    rows.kind.clear();
    rows.wall_end.clear();
    rows.wall.clear();
    for i in range {
        let start = rows.j.len();
        if g.class[i] != ElementClass::Body {
            grid.partners_above(g, i, skin, &mut rows.j, |j| {
                g.class[j] != ElementClass::Body && may_touch(g, i, j)
            });
        }
        for q in start..rows.j.len() {
            let j = rows.j[q] as usize;
            let kind = pair_type(g.class[i], g.radius[i], g.class[j], g.radius[j], split);
            rows.kind.push(kind);
        }
        rows.pair_end.push(rows.j.len() as u32);
        if i < g.n_free {
            let (p, r) = ([g.x[i], g.y[i]], g.radius[i]);
            let near = (0..walls.len()).filter(|&w| walls[w].distance(p) < r + skin);
            rows.wall.extend(near.map(|w| w as u32));
        }
        rows.wall_end.push(rows.wall.len() as u32);
    }
}

/// The pairs (slow element, fast element above it) within the contact distance plus `skin`,
/// sorted: they are in the slow element's row of the lists but not among its candidates.
pub(super) fn fast_partners_below(
    grid: &Grid,
    g: &Grains,
    fast: &[bool],
    skin: f64,
) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for f in (0..g.len()).filter(|&f| fast[f]) {
        grid.partners_below(g, f, skin, |i| {
            if !fast[i] && may_touch(g, i, f) {
                out.push((i as u32, f as u32));
            }
        });
    }
    out.sort_unstable();
    out
}
