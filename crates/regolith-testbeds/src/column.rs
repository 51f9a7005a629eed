//! Granular column collapse (seed Appendix A, after Lube et al. 2005): polydisperse grains
//! (radius uniform in 3.2-4.8 mm) settle in a box of width L0 (`column.width`) against a fixed
//! left wall; the column is trimmed to the height a L0 (`column.aspect` = a); at
//! `column.remove_at` the right wall disappears and the column spreads along a long floor.
//! Records the free-surface profile h(x, t) and the front; summarises the runout.
//!
//! Phases of a run ([`run_column`]):
//! 1. fill: [`column_world`] places [`ColumnParams::generated_count`] grains without overlap
//!    (random sequential addition, seeded) in `[0, L0] x [0, H_gen]`, enough to settle to
//!    about 8% above a L0 at a packing fraction of 0.82;
//! 2. settle (`settle_time`): the grains fall and settle under gravity in the closed box; then
//!    every grain whose centre is above a L0 is removed (the world is rebuilt with the rest,
//!    at their settled positions and velocities; contact history restarts), so the column is
//!    a L0 tall with a flat top;
//! 3. rest until `column.remove_at`, then the right wall is removed;
//! 4. collapse: until the grains are at rest (kinetic energy below [`ColumnParams::rest_fraction`]
//!    of its peak since the removal for `rest_hold`) or `duration` has passed.
//!
//! Definitions (all lengths from the fixed left wall at x = 0):
//! - front: the 99th percentile of the grains' centre x (a few grains rolling ahead, under 1%,
//!   do not count); L_inf is the front at the end;
//! - profile h(x): in bins of width 2 r_max along the floor, the highest grain top (y + r) of
//!   the grains whose centre lies in the bin (0 for an empty bin); H_inf is the highest point
//!   of the final profile;
//! - `runout_normalized` = (L_inf - L0) / L0, `final_height_normalized` = H_inf / L0;
//! - `stop_time`: time since the wall's removal of the first sample after which the kinetic
//!   energy (translation and rotation) stays below `rest_fraction` (1%) of its peak since the
//!   removal, for the rest of the run (NaN when the run ends before that holds for
//!   `rest_hold`).
//!
//! Material (the seed does not give it): glass-like disks, density 2500 kg/m^3, thickness
//! 0.1 m (the default), K_n = 5e5 N/m (a grain under 100 grains of column overlaps by 0.3%
//! of its radius), K_t = K_n / 3 (equal normal and tangential contact periods for a disk),
//! restitution 0.5, friction 0.5 between grains and with the walls and floor, rolling
//! resistance mu_r = 0.2. Disks without rolling resistance roll on for ever: measured with
//! mu_r = 0, a column of a = 0.5 runs out 2.7 L0 and is still moving after its collapse time
//! (experiments give about 0.6 L0); with 0.1, 0.83 L0; with 0.2, 0.51 L0. mu_r = 0.2 stands in
//! for the shape resistance of real, angular grains (set `material.rolling_friction = 0` for
//! ideal disks); dt = 2e-5 s, 0.16 of sqrt(m/K_n) of the lightest grain.
//! `material.model = "hertz_mindlin"` takes E = 2.5 GPa and nu = 0.25: as soft as the linear
//! K_n (the engine's stiffness at an overlap of 1% of a mean 2 mm effective radius is 5.3e5
//! N/m), so that the default dt holds; real glass (E = 63 GPa) needs a dt about 5 times
//! smaller.
//!
//! Entry points for the CLI: [`ColumnParams`], [`column_world`], [`run_column`].

use crate::material::{IntegratorParams, MaterialParams};
use crate::params::{self, ContactModel, ParamError, Progress};
use crate::phased::{Finished, Next, PhasedRun, Phases, Plan};
use crate::shapes::SplitMix;
use regolith_engine::contact::{Friction, LawParams};
use regolith_engine::grains::Grain;
use regolith_engine::state::{StateError, StateReader, StateWriter};
use regolith_engine::walls::Wall;
use regolith_engine::world::{SimError, World, WorldConfig};

/// Packing fraction assumed for the settled column when choosing how many grains to fill.
pub const SETTLED_PACKING: f64 = 0.82;

/// Extra grains filled, as a fraction, so that the trim leaves a full column.
pub const FILL_MARGIN: f64 = 0.08;

/// Everything a column run needs; `Default` is a = 2, L0 = 0.15 m.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnParams {
    /// `column.aspect` a = H0 / L0 (2.0).
    pub aspect: f64,
    /// `column.width` L0 \[m\] (0.15).
    pub width: f64,
    /// `column.remove_at`: time of the right wall's removal \[s\]; `None`: `settle_time` + 0.1.
    pub remove_at: Option<f64>,
    /// `bed.radius_min` \[m\] (0.0032).
    pub radius_min: f64,
    /// `bed.radius_max` \[m\] (0.0048).
    pub radius_max: f64,
    /// `bed.seed` of the fill (1).
    pub seed: u64,
    /// `thickness` \[m\] (0.1).
    pub thickness: f64,
    /// Glass-like grains (see the module notes): density 2500 kg/m^3, linear law with K_n =
    /// 5e5 N/m and K_t = K_n / 3, E = 2.5 GPa and nu = 0.25 for Hertz-Mindlin, restitution
    /// 0.5, friction grain-grain and grain-wall 0.5, rolling friction mu_r 0.2.
    pub material: MaterialParams,
    /// `integrator` of the grains (symplectic Euler) and `dt` \[s\] (2e-5).
    pub integrator: IntegratorParams,
    /// `settle_time` \[s\]; `None`: [`ColumnParams::default_settle_time`].
    pub settle_time: Option<f64>,
    /// `duration` of the collapse, at most \[s\]; `None`: 0.5 + 8 sqrt(a L0 / g).
    pub duration: Option<f64>,
    /// `output.interval` between rows \[s\] (0.005).
    pub output_interval: f64,
    /// Time between profile snapshots \[s\] (0.05).
    pub profile_interval: f64,
    /// Rest criterion: kinetic energy below this fraction of its peak (0.01) ...
    pub rest_fraction: f64,
    /// ... for this long \[s\] (0.05).
    pub rest_hold: f64,
}

impl Default for ColumnParams {
    fn default() -> Self {
        ColumnParams {
            aspect: 2.0,
            width: 0.15,
            remove_at: None,
            radius_min: 0.0032,
            radius_max: 0.0048,
            seed: 1,
            thickness: 0.1,
            material: MaterialParams {
                density: 2500.0,
                model: ContactModel::LINEAR,
                law: LawParams::default()
                    .with("kn", 5e5)
                    .with("kt", 5e5 / 3.0)
                    .with("young", 2.5e9)
                    .with("poisson", 0.25),
                restitution: 0.5,
                friction: Friction {
                    grain: 0.5,
                    wall: 0.5,
                    body: 0.5,
                },
                rolling_friction: 0.2,
                pairs: Default::default(),
            },
            integrator: IntegratorParams::symplectic_euler(2e-5),
            settle_time: None,
            duration: None,
            output_interval: 0.005,
            profile_interval: 0.05,
            rest_fraction: 0.01,
            rest_hold: 0.05,
        }
    }
}

impl ColumnParams {
    /// Column height a L0 \[m\].
    pub fn height(&self) -> f64 {
        self.aspect * self.width
    }

    /// Mean grain area pi <r^2> of the uniform radius distribution [m^2].
    pub fn mean_grain_area(&self) -> f64 {
        let (a, b) = (self.radius_min, self.radius_max);
        std::f64::consts::PI * (a * a + a * b + b * b) / 3.0
    }

    /// Grains placed by the fill: (1 + [`FILL_MARGIN`]) [`SETTLED_PACKING`] a L0^2 / (pi <r^2>),
    /// rounded up.
    pub fn generated_count(&self) -> usize {
        let n = SETTLED_PACKING * self.width * self.height() / self.mean_grain_area();
        ((1.0 + FILL_MARGIN) * n).ceil() as usize
    }

    /// Height of the fill region \[m\]: room for the grains at a packing fraction of 0.5.
    pub fn fill_height(&self) -> f64 {
        (1.0 + FILL_MARGIN) * self.height() * SETTLED_PACKING / 0.5
    }

    /// Settle time when none is given \[s\]: 0.2 s plus four times the free-fall time over the
    /// 40% of the fill height the grains drop while compacting.
    pub fn default_settle_time(&self) -> f64 {
        0.2 + 4.0 * (2.0 * 0.4 * self.fill_height() / 9.81).sqrt()
    }

    /// Settle time in effect \[s\].
    pub fn settle(&self) -> f64 {
        self.settle_time
            .unwrap_or_else(|| self.default_settle_time())
    }

    /// Time of the wall's removal in effect \[s\].
    pub fn removal_time(&self) -> f64 {
        self.remove_at.unwrap_or(self.settle() + 0.1)
    }

    /// Longest collapse in effect \[s\].
    pub fn collapse_duration(&self) -> f64 {
        self.duration
            .unwrap_or_else(|| 0.5 + 8.0 * (self.height() / 9.81).sqrt())
    }

    /// Length of the floor from the left wall \[m\]: L0 (2 + 4a), beyond any runout of Lube et
    /// al.'s fits; a low wall closes its far end.
    pub fn floor_length(&self) -> f64 {
        self.width * (2.0 + 4.0 * self.aspect)
    }

    /// Width of a profile bin \[m\]: 2 r_max.
    pub fn bin_width(&self) -> f64 {
        2.0 * self.radius_max
    }

    /// Checks every key; the first problem names its key, value and allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(self.aspect.is_finite() && self.aspect > 0.0) {
            return Err(ParamError::new(
                "column.aspect",
                self.aspect,
                "allowed: a finite aspect ratio H0 / L0 > 0",
            ));
        }
        params::positive("column.width", self.width)?;
        params::positive("bed.radius_min", self.radius_min)?;
        params::positive("bed.radius_max", self.radius_max)?;
        if self.radius_max < self.radius_min {
            return Err(ParamError::new(
                "bed.radius_max",
                self.radius_max,
                format!("allowed: >= bed.radius_min = {}", self.radius_min),
            ));
        }
        if self.width < 4.0 * self.radius_max || self.height() < 2.0 * self.radius_max {
            return Err(ParamError::new(
                "column.width",
                self.width,
                format!(
                    "the column must hold grains: allowed width >= 4 radius_max = {} and \
                     aspect x width >= 2 radius_max",
                    4.0 * self.radius_max
                ),
            ));
        }
        let n = SETTLED_PACKING * self.width * self.height() / self.mean_grain_area();
        let what = format!(
            "a column {} m wide and {} times as tall of radii {} to {} m",
            crate::params::number_text(self.width),
            crate::params::number_text(self.aspect),
            self.radius_min,
            self.radius_max
        );
        // Blame the factor that makes the count large: the aspect, or the width in radii.
        let key = if self.aspect > self.width / self.radius_max {
            ("column.aspect", self.aspect)
        } else {
            ("column.width", self.width)
        };
        params::grain_budget(key.0, key.1, (1.0 + FILL_MARGIN) * n, &what)?;
        params::positive("material.density", self.material.density)?;
        params::positive("thickness", self.thickness)?;
        self.material.validate(None)?;
        self.integrator.validate()?;
        if let Some(s) = self.settle_time {
            params::non_negative("settle_time", s)?;
        }
        if let Some(t) = self.remove_at {
            params::non_negative("column.remove_at", t)?;
            if t < self.settle() {
                return Err(ParamError::new(
                    "column.remove_at",
                    t,
                    format!(
                        "the wall can only go once the column has settled: allowed >= \
                         settle_time = {}",
                        self.settle()
                    ),
                ));
            }
        }
        if let Some(d) = self.duration {
            params::positive("duration", d)?;
        }
        params::positive("output.interval", self.output_interval)?;
        params::positive("output.profile_interval", self.profile_interval)?;
        if !(self.rest_fraction > 0.0 && self.rest_fraction < 1.0) {
            return Err(ParamError::new(
                "column.rest_fraction",
                self.rest_fraction,
                "allowed: 0 < fraction < 1",
            ));
        }
        params::non_negative("column.rest_hold", self.rest_hold)?;
        Ok(())
    }
}

/// A column world ready to run.
pub struct ColumnSetup {
    /// The world at t = 0: the fill, in the closed box.
    pub world: World,
    /// Steps of the settle phase (to the trim).
    pub settle_steps: u64,
    /// Step at which the right wall goes.
    pub remove_step: u64,
    /// Most steps of the collapse.
    pub collapse_steps: u64,
    /// Steps between rows.
    pub sample_every: u64,
    /// Steps between profile snapshots.
    pub profile_every: u64,
    /// The parameters.
    pub params: ColumnParams,
}

/// Random sequential addition of `n` grains in `[0, width] x [0, height)`, the height growing
/// by 10% whenever a grain finds no room in 500 tries.
fn fill(p: &ColumnParams, n: usize) -> Vec<([f64; 2], f64)> {
    let mut rng = SplitMix::new(p.seed);
    let (w, rmax) = (p.width, p.radius_max);
    let mut h = p.fill_height();
    let cell = 2.0 * rmax;
    let ncx = ((w / cell).ceil() as usize).max(1);
    let mut grid: Vec<Vec<usize>> = Vec::new();
    let mut out: Vec<([f64; 2], f64)> = Vec::with_capacity(n);
    while out.len() < n {
        let r = p.radius_min + (p.radius_max - p.radius_min) * rng.uniform();
        let mut placed = false;
        for _ in 0..500 {
            let x = r + (w - 2.0 * r) * rng.uniform();
            let y = r + (h - 2.0 * r) * rng.uniform();
            let (cx, cy) = (((x / cell) as usize).min(ncx - 1), (y / cell) as usize);
            let free = (cy.saturating_sub(1)..cy + 2).all(|yy| {
                (cx.saturating_sub(1)..(cx + 2).min(ncx)).all(|xx| {
                    grid.get(yy * ncx + xx).is_none_or(|c| {
                        c.iter().all(|&o| {
                            let ([ox, oy], or) = out[o];
                            (x - ox).powi(2) + (y - oy).powi(2) >= (r + or).powi(2)
                        })
                    })
                })
            });
            if free {
                let idx = cy * ncx + cx;
                if grid.len() <= idx {
                    grid.resize(idx + 1, Vec::new());
                }
                grid[idx].push(out.len());
                out.push(([x, y], r));
                placed = true;
                break;
            }
        }
        if !placed {
            h *= 1.1;
        }
    }
    out
}

fn walls(p: &ColumnParams, wall_height: f64, remove_at: Option<f64>) -> Vec<Wall> {
    let floor = p.floor_length();
    let mut right = Wall::new([p.width, 0.0], [p.width, wall_height]);
    right.remove_at = remove_at;
    vec![
        Wall::new([0.0, 0.0], [floor, 0.0]),
        Wall::new([0.0, 0.0], [0.0, wall_height]),
        right,
        Wall::new([floor, 0.0], [floor, 4.0 * p.radius_max]),
    ]
}

fn new_world(p: &ColumnParams) -> World {
    World::new(WorldConfig {
        dt: p.integrator.dt,
        gravity: [0.0, -9.81],
        material: p.material.material(),
        integrator: p.integrator.kind.integrator(),
        skin: None,
    })
}

/// Validates `p` and builds the world of the fill phase: [`ColumnParams::generated_count`]
/// grains in the box `[0, L0]` with walls as tall as the fill, the floor L0 (2 + 4a) long.
pub fn column_world(p: &ColumnParams) -> Result<ColumnSetup, ParamError> {
    p.validate()?;
    let mut world = new_world(p);
    let grains = fill(p, p.generated_count());
    let top = grains
        .iter()
        .map(|g| g.0[1] + g.1)
        .fold(p.height(), f64::max);
    for (pos, r) in grains {
        world.add_grain(Grain {
            pos,
            vel: [0.0; 2],
            omega: 0.0,
            radius: r,
            mass: p.material.grain_mass(r, p.thickness),
        });
    }
    for w in walls(p, 1.1 * top, None) {
        world.add_wall(w);
    }
    crate::params::stable_dt(p.integrator.dt, &world)?;
    let settle_steps = params::steps_of(p.settle(), p.integrator.dt);
    Ok(ColumnSetup {
        world,
        settle_steps,
        remove_step: params::steps_of(p.removal_time(), p.integrator.dt).max(settle_steps),
        collapse_steps: params::steps_of(p.collapse_duration(), p.integrator.dt),
        sample_every: params::steps_of(p.output_interval, p.integrator.dt).max(1),
        profile_every: params::steps_of(p.profile_interval, p.integrator.dt).max(1),
        params: p.clone(),
    })
}

crate::row! {
    /// One row of the column's `timeseries.csv`.
    pub struct ColumnRow("column") {
        t: "s", "time", "Time since the wall's removal.";
        front: "m", "front", "Front: the 99th percentile of the grains' centre x.";
        height: "m", "height", "Highest point of the free-surface profile.";
        kinetic_energy: "J", "kinetic energy", "Kinetic energy of the grains, translation and rotation.";
    }
}

crate::row! {
    /// One row of `profile.csv`: the free surface h at bin centre x and time t.
    pub struct ProfileRow("profile") {
        t: "s", "time", "Time since the wall's removal.";
        x: "m", "x", "Centre of the profile bin (bins 2 r_max wide from the fixed wall).";
        h: "m", "surface height", "Highest grain top of the grains whose centre lies in the bin.";
    }
}

/// Summary of a column run (the documented keys first).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ColumnSummary {
    /// a, as asked.
    pub aspect: f64,
    /// (L_inf - L0) / L0.
    pub runout_normalized: f64,
    /// H_inf / L0.
    pub final_height_normalized: f64,
    /// Time from the removal to rest \[s\] (see the module notes; NaN if not at rest).
    pub stop_time: f64,
    /// Whether the grains came to rest before the collapse duration ran out.
    pub at_rest: bool,
    /// Column height after the trim, the highest point of the profile at the removal \[m\].
    pub initial_height: f64,
    /// L_inf \[m\].
    pub final_front: f64,
    /// H_inf \[m\].
    pub final_height: f64,
    /// Grains after the trim.
    pub grains: usize,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock time \[s\].
    pub wall_seconds: f64,
}

impl ColumnSummary {
    /// `summary.json` figures, the documented keys first.
    pub fn entries(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("aspect", self.aspect),
            ("runout_normalized", self.runout_normalized),
            ("final_height_normalized", self.final_height_normalized),
            ("stop_time", self.stop_time),
            ("at_rest", if self.at_rest { 1.0 } else { 0.0 }),
            ("initial_height", self.initial_height),
            ("final_front", self.final_front),
            ("final_height", self.final_height),
            ("grains", self.grains as f64),
            ("steps", self.steps as f64),
            ("wall_seconds", self.wall_seconds),
        ]
    }
}

/// A finished column run.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnRun {
    /// Rows every `output.interval` from the removal, the first at t = 0.
    pub rows: Vec<ColumnRow>,
    /// Profile snapshots every `profile_interval` from the removal, and the final one.
    pub profile: Vec<ProfileRow>,
    /// Summary.
    pub summary: ColumnSummary,
}

/// Front: the 99th percentile of the free grains' centre x \[m\].
pub fn front(world: &World) -> f64 {
    let g = &world.grains;
    let mut xs: Vec<f64> = g.x[..g.n_free].to_vec();
    if xs.is_empty() {
        return 0.0;
    }
    xs.sort_by(f64::total_cmp);
    let k = ((0.99 * (xs.len() - 1) as f64).round() as usize).min(xs.len() - 1);
    xs[k]
}

/// Free-surface profile: for bins of width `bin` from x = 0, the highest grain top of the
/// grains whose centre lies in the bin, up to the last non-empty bin: (bin centre, h) \[m\].
pub fn profile(world: &World, bin: f64) -> Vec<(f64, f64)> {
    let g = &world.grains;
    let mut h: Vec<f64> = Vec::new();
    for i in 0..g.n_free {
        if g.x[i] < 0.0 {
            continue;
        }
        let k = (g.x[i] / bin) as usize;
        if h.len() <= k {
            h.resize(k + 1, 0.0);
        }
        h[k] = h[k].max(g.y[i] + g.radius[i]);
    }
    h.iter()
        .enumerate()
        .map(|(k, &v)| ((k as f64 + 0.5) * bin, v))
        .collect()
}

fn kinetic(world: &World) -> f64 {
    world.grains.kinetic_energy() + world.grains.rotational_energy()
}

/// The world rebuilt with the grains whose centre is at most `height`, at their positions and
/// velocities, time and step count carried on, the right wall going at `remove_at`.
fn trimmed(old: &World, p: &ColumnParams, remove_at: f64) -> World {
    let mut w = new_world(p);
    let g = &old.grains;
    // Original order, so the rebuilt world does not depend on the reordering.
    let mut idx: Vec<usize> = (0..g.n_free).collect();
    idx.sort_by_key(|&i| g.id[i]);
    let mut top = 0.0f64;
    for i in idx {
        if g.y[i] > p.height() {
            continue;
        }
        top = top.max(g.y[i] + g.radius[i]);
        w.add_grain(Grain {
            pos: [g.x[i], g.y[i]],
            vel: [g.vx[i], g.vy[i]],
            omega: g.omega[i],
            radius: g.radius[i],
            mass: g.mass[i],
        });
    }
    for wall in walls(p, 1.5 * top.max(p.height()), Some(remove_at)) {
        w.add_wall(wall);
    }
    w.steps = old.steps;
    w.time = old.time;
    w
}

/// Runs a column set-up: settle, trim to a L0, rest, remove the right wall, collapse until at
/// rest or the collapse duration; rows every `output.interval` and profiles every
/// `profile_interval` from the removal; `on_sample` called at every sample of all phases.
/// Never prints.
pub fn run_column(
    setup: ColumnSetup,
    on_sample: impl FnMut(&Progress),
) -> Result<ColumnRun, SimError> {
    PhasedRun::<ColumnCollapse>::run_whole(setup, on_sample)
}

/// The column's part of a [`PhasedRun`]: its set-up, and what the collapse records (profiles,
/// the rest criterion). Its settle phase has two parts: to the trim, then at rest until the
/// wall goes. The trim rebuilds the world, so a state saved after it does not load into a
/// freshly built column: the column does not checkpoint.
pub struct ColumnCollapse {
    /// The world and its set-up.
    pub setup: ColumnSetup,
    trimmed: bool,
    initial_height: f64,
    /// Peak kinetic energy since the removal [J], and since when it has stayed below
    /// `rest_fraction` of it [s].
    peak: f64,
    calm_since: Option<f64>,
    at_rest: bool,
    profile: Vec<ProfileRow>,
}

impl From<ColumnSetup> for ColumnCollapse {
    fn from(setup: ColumnSetup) -> Self {
        ColumnCollapse {
            setup,
            trimmed: false,
            initial_height: 0.0,
            peak: 0.0,
            calm_since: None,
            at_rest: false,
            profile: Vec::new(),
        }
    }
}

impl ColumnCollapse {
    fn snapshot(&mut self, t: f64) {
        let bin = self.setup.params.bin_width();
        for (x, h) in profile(&self.setup.world, bin) {
            self.profile.push(ProfileRow { t, x, h });
        }
    }

    fn highest(&self) -> f64 {
        let bin = self.setup.params.bin_width();
        let prof = profile(&self.setup.world, bin);
        prof.iter().map(|q| q.1).fold(0.0, f64::max)
    }
}

impl Phases for ColumnCollapse {
    type Row = ColumnRow;
    type Run = ColumnRun;
    const TAG: &'static str = "column";

    fn world(&self) -> &World {
        &self.setup.world
    }

    fn world_mut(&mut self) -> &mut World {
        &mut self.setup.world
    }

    fn plan(&self) -> Plan {
        let s = &self.setup;
        Plan {
            settle_steps: s.settle_steps,
            drive_steps: s.collapse_steps,
            total_steps: s.remove_step + s.collapse_steps,
            sample_every: s.sample_every,
            dt: s.params.integrator.dt,
        }
    }

    /// The trim, then the rest until the wall goes at the end of the step that reaches
    /// `remove_at` (the world's events).
    fn settled(&mut self) -> Next {
        if self.trimmed {
            self.initial_height = self.highest();
            return Next::Drive;
        }
        let s = &mut self.setup;
        let remove_at = s.remove_step as f64 * s.params.integrator.dt;
        s.world = trimmed(&s.world, &s.params, remove_at);
        self.trimmed = true;
        Next::SettleUntil(s.remove_step)
    }

    fn measure(&mut self, k: u64, t: f64, sampled: bool) -> Option<ColumnRow> {
        if k.is_multiple_of(self.setup.profile_every) {
            self.snapshot(t);
        }
        if !sampled {
            return None;
        }
        let world = &self.setup.world;
        let ke = kinetic(world);
        self.peak = self.peak.max(ke);
        if ke < self.setup.params.rest_fraction * self.peak {
            self.calm_since.get_or_insert(t);
        } else {
            self.calm_since = None;
        }
        let row = ColumnRow {
            t,
            front: front(world),
            height: self.highest(),
            kinetic_energy: ke,
        };
        let hold = self.setup.params.rest_hold;
        self.at_rest = self.calm_since.is_some_and(|c| t - c >= hold);
        Some(row)
    }

    fn stopped(&self) -> bool {
        self.at_rest
    }

    fn finish(mut self, rows: Vec<ColumnRow>, start: Option<u64>, wall: f64) -> ColumnRun {
        let world = &self.setup.world;
        let start = start.unwrap_or(world.steps);
        let t_end = (world.steps - start) as f64 * self.setup.params.integrator.dt;
        if self.profile.last().is_none_or(|r| r.t < t_end) {
            self.snapshot(t_end);
        }
        let (p, world) = (&self.setup.params, &self.setup.world);
        let l_inf = front(world);
        let h_inf = self.highest();
        let summary = ColumnSummary {
            aspect: p.aspect,
            runout_normalized: (l_inf - p.width) / p.width,
            final_height_normalized: h_inf / p.width,
            stop_time: if self.at_rest {
                self.calm_since.unwrap_or(f64::NAN)
            } else {
                f64::NAN
            },
            at_rest: self.at_rest,
            initial_height: self.initial_height,
            final_front: l_inf,
            final_height: h_inf,
            grains: world.grain_count(),
            steps: world.steps,
            wall_seconds: wall,
        };
        ColumnRun {
            rows,
            profile: self.profile,
            summary,
        }
    }

    fn save_state(&self, w: &mut StateWriter) {
        w.bool(self.trimmed);
        w.bool(self.at_rest);
        w.bool(self.calm_since.is_some());
        w.f64n(&[
            self.initial_height,
            self.peak,
            self.calm_since.unwrap_or(0.0),
        ]);
        w.usize(self.profile.len());
        for r in &self.profile {
            w.f64s(&r.to_vec());
        }
    }

    fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        self.trimmed = r.bool()?;
        self.at_rest = r.bool()?;
        let calm = r.bool()?;
        let since;
        [self.initial_height, self.peak, since] = r.f64n()?;
        self.calm_since = calm.then_some(since);
        let n = r.usize()?;
        self.profile = (0..n)
            .map(|_| ProfileRow::from_vec(&r.f64s()?))
            .collect::<Result<_, StateError>>()?;
        Ok(())
    }
}

impl Finished for ColumnRun {
    fn rows(&self) -> Vec<Vec<f64>> {
        self.rows.iter().map(|r| r.to_vec()).collect()
    }
    fn summary(&self) -> Vec<(&'static str, f64)> {
        self.summary.entries()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A column of a dozen grains, settled, rested and collapsed in a few thousand steps.
    fn small() -> ColumnParams {
        ColumnParams {
            aspect: 0.5,
            width: 0.04,
            settle_time: Some(0.05),
            remove_at: Some(0.06),
            duration: Some(0.05),
            ..Default::default()
        }
    }

    fn without_clock(mut run: ColumnRun) -> ColumnRun {
        run.summary.wall_seconds = 0.0;
        run
    }

    /// The phased run in pieces, its state written and read back into a fresh run between
    /// pieces while it may (before the trim), gives the whole run's rows, profile, summary
    /// and samples; the state read back writes the same bytes.
    #[test]
    fn a_run_in_pieces_with_state_round_trips_equals_a_whole_run() {
        let p = small();
        let mut whole_samples = 0;
        let whole = run_column(column_world(&p).unwrap(), |_| whole_samples += 1).unwrap();
        let mut run = PhasedRun::<ColumnCollapse>::new(column_world(&p).unwrap());
        let (mut samples, mut round_trips) = (0, 0);
        while !run.advance(97, &mut |_| samples += 1).unwrap() {
            if run.bed.trimmed {
                continue;
            }
            let mut w = StateWriter::new();
            run.save_state(&mut w);
            let bytes = w.into_bytes();
            let mut fresh = PhasedRun::<ColumnCollapse>::new(column_world(&p).unwrap());
            let mut r = StateReader::new(&bytes);
            fresh.load_state(&mut r).unwrap();
            r.finish().unwrap();
            let mut again = StateWriter::new();
            fresh.save_state(&mut again);
            assert_eq!(again.into_bytes(), bytes);
            run = fresh;
            round_trips += 1;
        }
        assert!(round_trips > 3, "{round_trips}");
        assert_eq!(samples, whole_samples);
        assert!(!whole.rows.is_empty() && !whole.profile.is_empty());
        // Compared as text: NaN figures (a stop time not reached) are equal there.
        let text = |r: ColumnRun| format!("{:?}", without_clock(r));
        assert_eq!(text(run.finish()), text(whole));
    }
}
