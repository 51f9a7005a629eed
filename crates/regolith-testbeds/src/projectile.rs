//! The projectile validation of seed section 2.4.1 (after Tanaka et al. 2002): a steel ball
//! shot vertically into a closely packed rectangular bed of 329 nylon spheres held between two
//! plates, filmed at 10 ms intervals (seed Figure 2.9: 0-30 ms).
//!
//! The seed gives the grain count, the materials and the arrangement, not the dimensions or the
//! speed; the choices here:
//! - 329 = 7 x 47: a square-packed ("closely packed rectangular") bed 47 grains wide and 7
//!   deep, centres 2r apart, filling a box exactly 47 diameters wide (282 mm x 42 mm). The
//!   alternative [`Packing::Hexagonal`] gives 329 = 14 rows alternating 24 and 23 grains in a
//!   box 24 diameters wide; that crystal is jammed between the side walls and the ball
//!   rebounds from it (measured: 3 m/s in, 2 m/s back out), so it is not the default;
//! - nylon spheres of 6 mm diameter (r = 3 mm), density 1140 kg/m^3, represented as disks of
//!   thickness 4r/3 = 4 mm so that a disk has the sphere's mass (1.29e-4 kg);
//! - a steel ball of 10 mm diameter (r = 5 mm, 7850 kg/m^3) with the mass of the sphere
//!   (4.11e-3 kg, 32 grain masses) and the sphere's moment of inertia 2/5 m r^2, starting
//!   half a millimetre above the middle of the surface;
//! - impact speed 3 m/s downwards (a small pneumatic gun; at that speed the ball crosses the
//!   bed's 74 mm in the seed's 30 ms frame sequence if unimpeded);
//! - nylon: E = 3 GPa, nu = 0.4, K_n = E t / (2 (1 - nu^2)) = 7.1e6 N/m with t = 4 mm, K_t =
//!   K_n 2 (1 - nu) / (2 - nu) = 0.75 K_n (Mindlin's ratio), restitution 0.8, friction
//!   nylon-nylon 0.25, nylon-wall (glass plates) 0.3, nylon-steel 0.3. The contact stiffness is
//!   shared by all pairs (one material for all contacts), so the steel ball's stiffer contact
//!   is not
//!   modelled;
//! - `material.model = "hertz_mindlin"` takes the nylon's E = 3 GPa and nu = 0.4 themselves
//!   (the engine's sphere law, apt for the 6 mm spheres): at an overlap of 1% of the
//!   effective radius its stiffness is 5.4e5 N/m, softer than the linear K_n;
//! - dt = 8e-7 s, 0.19 of the critical step sqrt(m/K_n) = 4.3e-6 s.
//!
//! The ball bounces off this bed (3 m/s in, 2.44 m/s out) and that is the lattice's physics,
//! not a model defect (README "Granular impact"): it still rebounds with contact restitution
//! 0.1 (1.96 m/s), a disk's mass instead of a sphere's, one row or twenty, 10x its mass or 20
//! m/s, while the same grains poured at random (`bed.packing = "random"`) take the ball in
//! (6-43 mm deep, no rebound). A defect-free crystal on a rigid floor carries the impulse
//! down straight columns and back within the contact time, long before any grain can move
//! aside.
//!
//! `bed.packing = "random"` pours the bed instead (random sequential addition in the box,
//! `rows` large diameters tall, settling for `settle_time`; `bed.bidisperse` for two sizes);
//! its surface is measured at the launch. The summary's `peak_force`/`peak_time` (the early
//! impact peak) and `drag_force`/`drag_speed` (means over the depths `drag_from`..`drag_to`)
//! are the quantities of the 2D impact literature (Clark et al. 2014, Krizou & Clark 2020).
//!
//! Entry points for the CLI: [`ProjectileParams`], [`projectile_world`], [`run_projectile`].

use crate::material::{IntegratorParams, MaterialParams};
use crate::params::{self, ContactModel, ParamError, Progress};
use crate::phased::{Finished, Next, PhasedRun, Phases, Plan};
use crate::shapes::Packing;
use regolith_engine::bodies::{Body, BodyCircle, BodyId};
use regolith_engine::contact::{Friction, LawParams};
use regolith_engine::grains::Grain;
use regolith_engine::state::{StateError, StateReader, StateWriter};
use regolith_engine::walls::open_box;
use regolith_engine::world::{SimError, World, WorldConfig};

/// Everything a projectile run needs; `Default` is the set-up described in the module notes.
#[derive(Clone, Debug, PartialEq)]
pub struct ProjectileParams {
    /// `bed.packing`: [`Packing::Square`] (default) or [`Packing::Hexagonal`].
    pub packing: Packing,
    /// Grains per row (`bed.columns`; 47); in hexagonal packing, per even row (odd rows hold
    /// one fewer).
    pub columns: usize,
    /// Rows (`bed.rows`; 7).
    pub rows: usize,
    /// `bed.play`: box width beyond the lattice's, half on each side \[m\] (0.006, one grain
    /// diameter: a lattice wedged between the walls cannot give way, and the ball rebounds).
    pub play: f64,
    /// `bed.radius` grain radius \[m\] (0.003), the largest; the lattice pitch is 2 `grain_radius`.
    pub grain_radius: f64,
    /// `bed.radius_min`: radii are uniform in [`radius_min`, `grain_radius`] (seeded by
    /// `bed.seed`) \[m\]; `None`: monodisperse.
    pub radius_min: Option<f64>,
    /// `bed.seed` of the radii (1).
    pub seed: u64,
    /// `bed.bidisperse`: with [`Packing::Random`], radii are `radius_min` or `grain_radius`,
    /// equally likely (false: uniform between them).
    pub bidisperse: bool,
    /// `thickness` of the grain disks \[m\] (0.004 = 4r/3: a disk has the sphere's mass).
    pub thickness: f64,
    /// `projectile.radius` \[m\] (0.005).
    pub projectile_radius: f64,
    /// `projectile.density` [kg/m^3] (7850, steel); the mass is that of a sphere of the
    /// radius, the inertia 2/5 m r^2.
    pub projectile_density: f64,
    /// `projectile.thickness` \[m\]: the ball is a disk of this thickness (mass rho pi r^2 t,
    /// inertia m r^2 / 2), as the intruders of 2D impact experiments are; `None`: a sphere.
    pub projectile_thickness: Option<f64>,
    /// `projectile.speed` at release, downwards [m/s] (3.0).
    pub speed: f64,
    /// `projectile.gap` between the ball and the surface at release \[m\] (5e-4).
    pub gap: f64,
    /// `projectile.x` of release, from the left wall \[m\]; `None`: the middle of the box.
    pub x: Option<f64>,
    /// Nylon grains (see the module notes): density 1140 kg/m^3, linear law with K_n =
    /// 7.1e6 N/m and K_t = 0.75 K_n, E = 3 GPa and nu = 0.4 for Hertz-Mindlin, restitution
    /// 0.8, friction grain-grain, grain-wall, grain-projectile 0.25, 0.3, 0.3.
    pub material: MaterialParams,
    /// `integrator` of the grains and the ball (symplectic Euler) and `dt` \[s\] (8e-7).
    pub integrator: IntegratorParams,
    /// `settle_time` before the release \[s\] (0.005: the lattice is built in contact).
    pub settle_time: f64,
    /// `duration` after the release \[s\] (0.04: the seed shows 0-30 ms).
    pub duration: f64,
    /// `output.interval` between rows \[s\] (2e-4).
    pub output_interval: f64,
    /// `projectile.drag_from`, `projectile.drag_to`: the depths of the ball's lowest point
    /// between which the summary's `drag_force` and `drag_speed` are averaged \[m\] (0.006 and
    /// 0.018: one to three grain diameters).
    pub drag_from: f64,
    /// See `drag_from`.
    pub drag_to: f64,
}

impl Default for ProjectileParams {
    fn default() -> Self {
        let kn = 3.0e9 / (2.0 * (1.0 - 0.4f64.powi(2))) * 0.004;
        ProjectileParams {
            packing: Packing::Square,
            columns: 47,
            rows: 7,
            play: 0.006,
            grain_radius: 0.003,
            radius_min: None,
            seed: 1,
            bidisperse: false,
            thickness: 0.004,
            projectile_radius: 0.005,
            projectile_density: 7850.0,
            projectile_thickness: None,
            speed: 3.0,
            gap: 5e-4,
            x: None,
            material: MaterialParams {
                density: 1140.0,
                model: ContactModel::LINEAR,
                law: LawParams::default()
                    .with("kn", kn)
                    .with("kt", kn * 2.0 * (1.0 - 0.4) / (2.0 - 0.4))
                    .with("young", 3.0e9)
                    .with("poisson", 0.4),
                restitution: 0.8,
                friction: Friction {
                    grain: 0.25,
                    wall: 0.3,
                    body: 0.3,
                },
                rolling_friction: 0.0,
                pairs: Default::default(),
            },
            integrator: IntegratorParams::symplectic_euler(8e-7),
            settle_time: 0.005,
            duration: 0.04,
            output_interval: 2e-4,
            drag_from: 0.006,
            drag_to: 0.018,
        }
    }
}

impl ProjectileParams {
    /// Number of grains: 329 by default (7 rows of 47; hexagonal: 14 rows of 24 and 23).
    pub fn grain_count(&self) -> usize {
        match self.packing {
            Packing::Hexagonal => {
                self.rows.div_ceil(2) * self.columns
                    + (self.rows / 2) * self.columns.saturating_sub(1)
            }
            Packing::Square | Packing::Random => self.rows * self.columns,
        }
    }

    /// The hexagonal variant of 329 grains: 14 rows alternating 24 and 23.
    pub fn hexagonal() -> Self {
        ProjectileParams {
            packing: Packing::Hexagonal,
            columns: 24,
            rows: 14,
            ..Default::default()
        }
    }

    /// Vertical distance between rows \[m\].
    pub fn row_pitch(&self) -> f64 {
        match self.packing {
            Packing::Hexagonal => 3f64.sqrt() * self.grain_radius,
            Packing::Square | Packing::Random => 2.0 * self.grain_radius,
        }
    }

    /// Box width \[m\]: `columns` grain diameters plus the play.
    pub fn box_width(&self) -> f64 {
        2.0 * self.grain_radius * self.columns as f64 + self.play
    }

    /// Initial surface height, the top of the top row \[m\].
    pub fn surface_height(&self) -> f64 {
        let r = self.grain_radius;
        2.0 * r + (self.rows.max(1) - 1) as f64 * self.row_pitch()
    }

    /// Mass of the projectile \[kg\] (a sphere).
    pub fn projectile_mass(&self) -> f64 {
        let r = self.projectile_radius;
        match self.projectile_thickness {
            Some(t) => self.projectile_density * std::f64::consts::PI * r * r * t,
            None => self.projectile_density * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3),
        }
    }

    /// Moment of inertia of the projectile [kg m^2]: a sphere's 2/5 m r^2 or a disk's 1/2.
    pub fn projectile_inertia(&self) -> f64 {
        let shape = if self.projectile_thickness.is_some() {
            0.5
        } else {
            0.4
        };
        shape * self.projectile_mass() * self.projectile_radius.powi(2)
    }

    /// Mass of a grain \[kg\].
    pub fn grain_mass(&self) -> f64 {
        self.material.density * std::f64::consts::PI * self.grain_radius.powi(2) * self.thickness
    }

    /// Checks every key; the first problem names its key, value and allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.bidisperse && self.packing != Packing::Random {
            return Err(ParamError::new(
                "bed.bidisperse",
                true,
                "allowed only with bed.packing = \"random\" (a lattice's sites fit one size)",
            ));
        }
        if self.columns < 2 {
            return Err(ParamError::new(
                "bed.columns",
                self.columns,
                "allowed: >= 2",
            ));
        }
        if self.rows < 1 {
            return Err(ParamError::new("bed.rows", self.rows, "allowed: >= 1"));
        }
        let (rows, columns) = (self.rows as f64, self.columns as f64);
        let key = if rows > columns {
            ("bed.rows", rows)
        } else {
            ("bed.columns", columns)
        };
        let what = format!("a bed of {rows} rows of {columns} grains");
        params::grain_budget(key.0, key.1, rows * columns, &what)?;
        params::positive("bed.radius", self.grain_radius)?;
        params::non_negative("bed.play", self.play)?;
        if let Some(rm) = self.radius_min {
            if !(rm.is_finite() && rm > 0.0 && rm <= self.grain_radius) {
                return Err(ParamError::new(
                    "bed.radius_min",
                    rm,
                    format!(
                        "allowed: 0 < radius_min <= bed.radius = {}",
                        self.grain_radius
                    ),
                ));
            }
        }
        params::positive("material.density", self.material.density)?;
        params::positive("thickness", self.thickness)?;
        params::positive("projectile.radius", self.projectile_radius)?;
        if self.projectile_radius >= 0.5 * self.box_width() {
            return Err(ParamError::new(
                "projectile.radius",
                self.projectile_radius,
                format!(
                    "the projectile must fit the box: allowed < {}",
                    0.5 * self.box_width()
                ),
            ));
        }
        params::positive("projectile.density", self.projectile_density)?;
        if let Some(t) = self.projectile_thickness {
            params::positive("projectile.thickness", t)?;
        }
        params::non_negative("projectile.speed", self.speed)?;
        params::non_negative("projectile.gap", self.gap)?;
        if let Some(x) = self.x {
            let r = self.projectile_radius;
            if !(x.is_finite() && x >= r && x <= self.box_width() - r) {
                return Err(ParamError::new(
                    "projectile.x",
                    x,
                    format!("allowed: {r} <= x <= {}", self.box_width() - r),
                ));
            }
        }
        self.material.validate(Some("projectile.friction"))?;
        self.integrator.validate()?;
        params::non_negative("settle_time", self.settle_time)?;
        params::positive("duration", self.duration)?;
        params::positive("output.interval", self.output_interval)?;
        params::non_negative("projectile.drag_from", self.drag_from)?;
        if !(self.drag_to.is_finite() && self.drag_to > self.drag_from) {
            return Err(ParamError::new(
                "projectile.drag_to",
                self.drag_to,
                format!("allowed: > projectile.drag_from = {}", self.drag_from),
            ));
        }
        Ok(())
    }
}

/// A projectile world ready to run.
pub struct ProjectileSetup {
    /// The world at t = 0: bed built, ball held above it (no gravity, at rest) until release.
    pub world: World,
    /// The projectile.
    pub projectile: BodyId,
    /// Initial surface height \[m\].
    pub surface: f64,
    /// Steps of the settle phase.
    pub settle_steps: u64,
    /// Steps after the release.
    pub drive_steps: u64,
    /// Steps between rows.
    pub sample_every: u64,
    /// The parameters.
    pub params: ProjectileParams,
}

/// Grains of the lattice bed (square or hexagonal rows from the floor, `play` shared by the two
/// sides), radii drawn from `bed.seed` where `radius_min` is set.
fn lattice_bed(p: &ProjectileParams) -> Vec<([f64; 2], f64)> {
    let r = p.grain_radius;
    let rmin = p.radius_min.unwrap_or(r);
    let mut rng = crate::shapes::SplitMix::new(p.seed);
    let mut out = Vec::with_capacity(p.grain_count());
    for row in 0..p.rows {
        let (x0, n) = if row % 2 == 1 && p.packing == Packing::Hexagonal {
            (2.0 * r, p.columns - 1)
        } else {
            (r, p.columns)
        };
        let y = r + row as f64 * p.row_pitch();
        let x0 = x0 + 0.5 * p.play;
        for k in 0..n {
            let ri = if rmin < r {
                rmin + (r - rmin) * rng.uniform()
            } else {
                r
            };
            out.push(([x0 + 2.0 * r * k as f64, y], ri));
        }
    }
    out
}

/// Grains of a random (poured) bed: random sequential addition of disks into the box, `rows`
/// grain diameters tall (about half the area filled; the bed settles to a disordered packing
/// in the settle phase). Bidisperse beds are placed at the large radius and half of them,
/// chosen by `bed.seed`, shrunk to `radius_min`, so no two overlap.
fn poured_bed(p: &ProjectileParams) -> Vec<([f64; 2], f64)> {
    let r = p.grain_radius;
    let rmin = p.radius_min.unwrap_or(r);
    let spec = crate::shapes::BedSpec {
        length: p.box_width(),
        depth: 2.0 * r * p.rows as f64,
        radius_min: if p.bidisperse { r } else { rmin },
        radius_max: r,
        packing: Packing::Random,
        gap: 0.0,
        seed: p.seed,
    };
    let mut grains = crate::shapes::bed(&spec);
    if p.bidisperse {
        let mut rng = crate::shapes::SplitMix::new(p.seed ^ 0x9e37_79b9_7f4a_7c15);
        for g in grains.iter_mut() {
            if rng.uniform() < 0.5 {
                g.1 = rmin;
            }
        }
    }
    grains
}

/// Validates `p` and builds the world: the lattice bed in an open box of analytic walls
/// (floor and side walls four bed depths tall), the ball as a free one-circle body.
pub fn projectile_world(p: &ProjectileParams) -> Result<ProjectileSetup, ParamError> {
    p.validate()?;
    let mut world = World::new(WorldConfig {
        dt: p.integrator.dt,
        gravity: [0.0, -9.81],
        material: p.material.material(),
        integrator: p.integrator.kind.integrator(),
        skin: None,
    });
    let grains = if p.packing == Packing::Random {
        poured_bed(p)
    } else {
        lattice_bed(p)
    };
    for (pos, radius) in grains {
        world.add_grain(Grain {
            pos,
            vel: [0.0; 2],
            omega: 0.0,
            radius,
            mass: p.material.grain_mass(radius, p.thickness),
        });
    }
    let width = p.box_width();
    let surface = p.surface_height();
    for w in open_box(0.0, width, 0.0, 4.0 * surface) {
        world.add_wall(w);
    }
    crate::params::stable_dt(p.integrator.dt, &world)?;
    let rp = p.projectile_radius;
    let mp = p.projectile_mass();
    let mut ball = Body::new(
        "projectile",
        [p.x.unwrap_or(0.5 * width), surface + p.gap + rp],
        mp,
        p.projectile_inertia(),
        vec![BodyCircle {
            local: [0.0, 0.0],
            radius: rp,
        }],
    );
    ball.gravity = false;
    let projectile = world.add_body(ball);
    Ok(ProjectileSetup {
        world,
        projectile,
        surface,
        settle_steps: params::steps_of(p.settle_time, p.integrator.dt),
        drive_steps: params::steps_of(p.duration, p.integrator.dt),
        sample_every: params::steps_of(p.output_interval, p.integrator.dt).max(1),
        params: p.clone(),
    })
}

crate::row! {
    /// One row of the projectile's `timeseries.csv`.
    pub struct ProjectileRow("projectile") {
        t: "s", "time", "Time since the release.";
        x: "m", "x", "Projectile centre x.";
        y: "m", "y", "Projectile centre y.";
        vx: "m/s", "velocity x", "Projectile velocity x.";
        vy: "m/s", "velocity y", "Projectile velocity y.";
        speed: "m/s", "speed", "Projectile speed.";
        penetration: "m", "penetration",
            "Depth of the projectile's lowest point below the initial surface (negative above).";
        contact_force: "N", "contact force", "Magnitude of the contact force on the projectile.";
        grain_kinetic_energy: "J", "grain kinetic energy",
            "Kinetic energy of the grains, translation and rotation.";
    }
}

/// Summary of a projectile run (the documented keys first).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProjectileSummary {
    /// Speed at the first step the ball touches a grain [m/s] (NaN when it never does).
    pub impact_speed: f64,
    /// Speed at the end of the run [m/s].
    pub final_speed: f64,
    /// Depth of the ball's lowest point below the initial surface at the end of the run \[m\].
    pub penetration: f64,
    /// The deepest it went \[m\].
    pub max_penetration: f64,
    /// Time of the first contact since the release \[s\].
    pub impact_time: f64,
    /// Largest contact force on the ball over the run \[N\] (the early peak of an impact).
    pub peak_force: f64,
    /// When it came, after the first contact \[s\].
    pub peak_time: f64,
    /// Mean contact force on the ball while its lowest point was between `drag_from` and
    /// `drag_to` below the surface, moving down \[N\] (NaN if it never was).
    pub drag_force: f64,
    /// Root-mean-square speed of the ball over the same steps [m/s].
    pub drag_speed: f64,
    /// Steps averaged into `drag_force`.
    pub drag_steps: f64,
    /// Initial surface height \[m\] (a poured bed's after it settled).
    pub surface: f64,
    /// Free grains.
    pub grains: usize,
    /// Steps taken (settle and drive).
    pub steps: u64,
    /// Wall-clock time of the run \[s\].
    pub wall_seconds: f64,
}

impl ProjectileSummary {
    /// `summary.json` figures, the documented keys first.
    pub fn entries(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("impact_speed", self.impact_speed),
            ("final_speed", self.final_speed),
            ("penetration", self.penetration),
            ("max_penetration", self.max_penetration),
            ("impact_time", self.impact_time),
            ("peak_force", self.peak_force),
            ("peak_time", self.peak_time),
            ("drag_force", self.drag_force),
            ("drag_speed", self.drag_speed),
            ("drag_steps", self.drag_steps),
            ("surface", self.surface),
            ("grains", self.grains as f64),
            ("steps", self.steps as f64),
            ("wall_seconds", self.wall_seconds),
        ]
    }
}

/// A finished projectile run.
#[derive(Clone, Debug, PartialEq)]
pub struct ProjectileRun {
    /// Rows every `output.interval` after the release, the first at t = 0.
    pub rows: Vec<ProjectileRow>,
    /// Summary.
    pub summary: ProjectileSummary,
}

fn sample(setup: &ProjectileSetup, t: f64) -> ProjectileRow {
    let w = &setup.world;
    let b = &w.bodies[setup.projectile.0];
    let f = b.contact_force;
    ProjectileRow {
        t,
        x: b.pos[0],
        y: b.pos[1],
        vx: b.vel[0],
        vy: b.vel[1],
        speed: (b.vel[0].powi(2) + b.vel[1].powi(2)).sqrt(),
        penetration: setup.surface - (b.pos[1] - setup.params.projectile_radius),
        contact_force: (f[0] * f[0] + f[1] * f[1]).sqrt(),
        grain_kinetic_energy: w.grains.kinetic_energy() + w.grains.rotational_energy(),
    }
}

/// Runs a projectile set-up: the settle phase with the ball held, then the release (velocity
/// `speed` downwards, gravity on) and `duration` of flight, a row every `output.interval`,
/// `on_sample` called at every sample of both phases. Never prints.
pub fn run_projectile(
    setup: ProjectileSetup,
    on_sample: impl FnMut(&Progress),
) -> Result<ProjectileRun, SimError> {
    ProjectileRunner::run_whole(setup, on_sample)
}

/// A projectile run in progress, advanced in pieces ([`run_projectile`] runs it whole).
pub type ProjectileRunner = PhasedRun<ProjectileFlight>;

/// The projectile's part of a [`PhasedRun`]: its set-up and what its summary accumulates
/// over every step of the flight (a checkpoint saves it).
pub struct ProjectileFlight {
    /// The world and its set-up.
    pub setup: ProjectileSetup,
    s: ProjectileSummary,
}

impl From<ProjectileSetup> for ProjectileFlight {
    fn from(setup: ProjectileSetup) -> Self {
        ProjectileFlight {
            setup,
            s: ProjectileSummary {
                impact_speed: f64::NAN,
                impact_time: f64::NAN,
                max_penetration: f64::NEG_INFINITY,
                peak_time: f64::NAN,
                ..Default::default()
            },
        }
    }
}

impl Phases for ProjectileFlight {
    type Row = ProjectileRow;
    type Run = ProjectileRun;
    const TAG: &'static str = "projectile";

    fn world(&self) -> &World {
        &self.setup.world
    }

    fn world_mut(&mut self) -> &mut World {
        &mut self.setup.world
    }

    fn plan(&self) -> Plan {
        let s = &self.setup;
        let dt = s.params.integrator.dt;
        Plan::settle_then_drive(s.settle_steps, s.drive_steps, s.sample_every, dt)
    }

    /// The launch: the ball gets its speed and its weight (work done on it).
    fn settled(&mut self) -> Next {
        let setup = &mut self.setup;
        if setup.params.packing == Packing::Random {
            // A poured bed's surface is where it settled (the mean of its columns); the ball
            // starts `gap` above the highest grain under it, so it touches none at release.
            setup.surface = crate::observe::wheel::surface_height(&setup.world, None);
            let (rb, gap) = (setup.params.projectile_radius, setup.params.gap);
            let xb = setup.world.bodies[setup.projectile.0].pos[0];
            let g = &setup.world.grains;
            let clear = (0..g.n_free)
                .filter_map(|i| {
                    let reach = rb + g.radius[i];
                    let dx = g.x[i] - xb;
                    (dx.abs() < reach).then(|| g.y[i] + (reach * reach - dx * dx).sqrt())
                })
                .fold(setup.surface + rb, f64::max);
            setup.world.bodies[setup.projectile.0].pos[1] = clear + gap;
        }
        let before = setup.world.tracking_energy().then(|| setup.world.energy());
        {
            let b = &mut setup.world.bodies[setup.projectile.0];
            b.gravity = true;
            b.vel = [0.0, -setup.params.speed];
            b.omega = 0.0;
        }
        if let Some(before) = before {
            setup.world.book_work_done_by_hand(&before);
        }
        Next::Drive
    }

    fn measure(&mut self, _k: u64, t: f64, sampled: bool) -> Option<ProjectileRow> {
        let (setup, s) = (&self.setup, &mut self.s);
        let b = &setup.world.bodies[setup.projectile.0];
        let depth = setup.surface - (b.pos[1] - setup.params.projectile_radius);
        s.max_penetration = s.max_penetration.max(depth);
        let touching = b.contact_force != [0.0, 0.0];
        if touching && s.impact_speed.is_nan() {
            s.impact_speed = (b.vel[0].powi(2) + b.vel[1].powi(2)).sqrt();
            s.impact_time = t;
        }
        let [fx, fy] = b.contact_force;
        let force = (fx * fx + fy * fy).sqrt();
        if force > s.peak_force {
            s.peak_force = force;
            s.peak_time = t;
        }
        let p = &setup.params;
        if (p.drag_from..=p.drag_to).contains(&depth) && b.vel[1] < 0.0 {
            s.drag_force += force;
            s.drag_speed += b.vel[0].powi(2) + b.vel[1].powi(2);
            s.drag_steps += 1.0;
        }
        sampled.then(|| sample(setup, t))
    }

    fn finish(self, rows: Vec<ProjectileRow>, start: Option<u64>, wall: f64) -> ProjectileRun {
        let setup = &self.setup;
        let start = start.unwrap_or(setup.world.steps);
        let dt = setup.params.integrator.dt;
        let mut s = self.s;
        let last = sample(setup, (setup.world.steps - start) as f64 * dt);
        s.final_speed = last.speed;
        s.penetration = last.penetration;
        s.peak_time -= s.impact_time;
        s.surface = setup.surface;
        if s.drag_steps > 0.0 {
            s.drag_force /= s.drag_steps;
            s.drag_speed = (s.drag_speed / s.drag_steps).sqrt();
        } else {
            s.drag_force = f64::NAN;
            s.drag_speed = f64::NAN;
        }
        s.grains = setup.world.grain_count();
        s.steps = setup.world.steps;
        s.wall_seconds = wall;
        ProjectileRun { rows, summary: s }
    }

    fn save_state(&self, w: &mut StateWriter) {
        let s = &self.s;
        w.f64n(&[
            s.impact_speed,
            s.impact_time,
            s.max_penetration,
            s.peak_force,
            s.peak_time,
            s.drag_force,
            s.drag_speed,
            s.drag_steps,
            self.setup.surface,
        ]);
    }

    fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        let s = &mut self.s;
        [
            s.impact_speed,
            s.impact_time,
            s.max_penetration,
            s.peak_force,
            s.peak_time,
            s.drag_force,
            s.drag_speed,
            s.drag_steps,
            self.setup.surface,
        ] = r.f64n()?;
        Ok(())
    }
}

impl Finished for ProjectileRun {
    fn rows(&self) -> Vec<Vec<f64>> {
        self.rows.iter().map(|r| r.to_vec()).collect()
    }
    fn summary(&self) -> Vec<(&'static str, f64)> {
        self.summary.entries()
    }
}
