//! The pendulum test bed (seed section 4.3, Figures 4.15-4.25): an aluminium bar turning at a
//! constant angular speed about a motor shaft above a bed of photoelastic (polyurethane rubber)
//! disks, sweeping through the top rows.
//!
//! Geometry (seed 4.3): the bar is 160 mm x 15 mm x 3 mm; the shaft is 132 mm above the bed
//! surface, so the bar reaches 28 mm deep when vertical (two 14 mm particles). The pivot sits at
//! one end of the bar, on its axis, above the middle of the bed. The bar's angle `theta` is
//! measured from the downward vertical, counter-clockwise positive: the bar points along
//! `(sin theta, -cos theta)` from the pivot, so with `omega > 0` it comes from the left
//! (`theta < 0`) and sweeps left to right. Its rotation is prescribed: `theta(t) = start_angle +
//! omega t` exactly (see [`regolith_engine::bodies::Body::pivoted`]).
//!
//! Bed (seed 4.3): the experiment holds 520 = 40 x 13 disks of 14 mm diameter in hexagonal
//! packing; the seed's DEM uses half that radius over the same area. The box is the experiment's
//! bed: [`EXPERIMENT_BED_LENGTH`] = 40 x 14 mm + 7 mm (so the shifted rows hold 40 as well) by
//! [`EXPERIMENT_BED_DEPTH`] = 14 mm + 12 sqrt(3) 7 mm (13 rows); the lattice fills it from the
//! bottom left corner. With r = 7 mm that is the experiment's 40 x 13 = 520 grains; with the
//! default r = 3.5 mm it is 26 rows alternating 81 and 80 grains: 2093 grains.
//!
//! Material ([`polyurethane`]): see its documentation for the derivation.
//!
//! Entry points for the CLI: [`PendulumParams`] (every `pendulum.*` key and the bed, material
//! and run keys, with defaults), [`pendulum_world`] (validate and build) and [`run_pendulum`]
//! (settle, drive, sample, summarise; a callback per sample).

use crate::material::{IntegratorParams, MaterialParams};
use crate::params::{self, ContactModel, ParamError, Progress};
use crate::phased::{Finished, PhasedRun, Phases, Plan};
use crate::polygon;
use regolith_engine::bodies::{Body, BodyId, Schedule};
use regolith_engine::contact::{Friction, LawParams};
use regolith_engine::grains::Grain;
use regolith_engine::state::{StateError, StateReader, StateWriter};
use regolith_engine::world::{SimError, World, WorldConfig};

/// Diameter of the experiment's photoelastic disks \[m\] (seed 4.3: punched with 14 mm dies).
pub const EXPERIMENT_GRAIN_DIAMETER: f64 = 0.014;

/// Length of the experiment's bed \[m\]: 40 disks of 14 mm plus half a disk, so that every row of
/// the hexagonal packing holds 40.
pub const EXPERIMENT_BED_LENGTH: f64 = 40.0 * 0.014 + 0.007;

/// Depth of the experiment's bed \[m\]: 13 hexagonal rows of 14 mm disks, 2 r + 12 sqrt(3) r.
pub const EXPERIMENT_BED_DEPTH: f64 = 0.014 + 12.0 * 1.732_050_807_568_877_2 * 0.007;

/// Young's modulus of 60A polyurethane rubber \[Pa\] (Gent's relation between Shore A hardness
/// and modulus, E = 0.0981 (56 + 7.62336 S) / (0.137505 (254 - 2.54 S)) MPa, at S = 60).
pub const POLYURETHANE_YOUNGS_MODULUS: f64 = 3.6e6;

/// Poisson's ratio of rubber (nearly incompressible).
pub const POLYURETHANE_POISSON: f64 = 0.5;

/// Thickness of the photoelastic disks \[m\] (seed 4.3: cut from 4.76 mm sheet).
pub const POLYURETHANE_THICKNESS: f64 = 0.00476;

/// Polyurethane rubber of 60A hardness (seed 4.3: 4.76 mm sheet, 60A, 20.7 MPa tensile
/// strength). Derivation:
/// - density 1200 kg/m^3: cast polyurethane elastomers are 1100-1250 kg/m^3;
/// - Young's modulus E = 3.6 MPa ([`POLYURETHANE_YOUNGS_MODULUS`]), Poisson's ratio 0.5;
/// - K_n = E* t with the contact modulus of two equal disks E* = E / (2 (1 - nu^2)) = 2.4 MPa
///   and the disk thickness t = 4.76 mm: K_n = 1.14e4 N/m (a 2D line contact has no
///   unique linear stiffness; E* t is its stiffness at an overlap of the order of the
///   contact half-width, and lands next to Table 3.2's 1e4 N/m). A 3.5 mm disk under a
///   26-row column overlaps by about 3 micrometres; the bar at 10 rad/s (tip 1.6 m/s)
///   presses about 0.2 mm, at 40 rad/s about 0.9 mm (25% of r, the stiffness limit);
/// - K_t = K_n 2 (1 - nu) / (2 - nu) = (2/3) K_n, Mindlin's ratio of tangential to normal
///   stiffness for nu = 0.5;
/// - restitution 0.6: the rebound resilience of 60A polyurethane is about 40%, e =
///   sqrt(0.4) = 0.63;
/// - friction: rubber on rubber 0.7, rubber on the acrylic walls 0.5, rubber on the
///   aluminium bar 0.5;
/// - the linear law by default; `hertz_mindlin` takes E and nu themselves (the sphere law
///   of the engine: at the overlap of a disk under the 26-row column, 1.6% of r, its
///   stiffness is about 0.13 K_n, so the bar presses deeper).
pub fn polyurethane() -> MaterialParams {
    let e_star = POLYURETHANE_YOUNGS_MODULUS / (2.0 * (1.0 - POLYURETHANE_POISSON.powi(2)));
    let kn = e_star * POLYURETHANE_THICKNESS;
    let nu = POLYURETHANE_POISSON;
    MaterialParams {
        density: 1200.0,
        model: ContactModel::LINEAR,
        law: LawParams::default()
            .with("kn", kn)
            .with("kt", kn * 2.0 * (1.0 - nu) / (2.0 - nu))
            .with("young", POLYURETHANE_YOUNGS_MODULUS)
            .with("poisson", nu),
        restitution: 0.6,
        friction: Friction {
            grain: 0.7,
            wall: 0.5,
            body: 0.5,
        },
        rolling_friction: 0.0,
        pairs: Default::default(),
    }
}

/// Everything a pendulum run needs; `Default` is the seed's DEM set-up at 10 rad/s.
#[derive(Clone, Debug, PartialEq)]
pub struct PendulumParams {
    /// `pendulum.length` bar length from the pivot to its tip \[m\] (0.16).
    pub length: f64,
    /// `pendulum.width` bar width \[m\] (0.015).
    pub width: f64,
    /// Bar thickness \[m\] (0.003; for its mass only).
    pub bar_thickness: f64,
    /// Bar density [kg/m^3] (2700, aluminium): 0.16 x 0.015 x 0.003 m gives 19.4 g. The
    /// rotation is prescribed, so the mass enters only the bar's reported properties.
    pub bar_density: f64,
    /// `pendulum.pivot_height` of the pivot above the bed surface \[m\] (0.132).
    pub pivot_height: f64,
    /// `pendulum.omega` angular speed [rad/s] (10; the seed's DEM uses 8-40, its experiments
    /// 0.409-2.454). Positive: counter-clockwise, the bar sweeps left to right.
    pub omega: f64,
    /// `pendulum.start_angle` of the bar from the downward vertical at the start of the drive
    /// \[rad\] (-1.0, 57 degrees on the side it comes from); the bar must be clear of the
    /// surface there.
    pub start_angle: f64,
    /// `bed.length` of the box \[m\] ([`EXPERIMENT_BED_LENGTH`]).
    pub bed_length: f64,
    /// `bed.depth` filled by the lattice \[m\] ([`EXPERIMENT_BED_DEPTH`]).
    pub bed_depth: f64,
    /// `bed.radius` of the grains \[m\] (0.0035, half the experiment's 7 mm).
    pub grain_radius: f64,
    /// `thickness` of the grains \[m\] ([`POLYURETHANE_THICKNESS`]).
    pub thickness: f64,
    /// Contact material ([`polyurethane`]; friction with the bar: `material.body_friction`).
    pub material: MaterialParams,
    /// `integrator` (symplectic Euler) and `dt` time step \[s\] (2e-5: 0.15 of the critical
    /// step sqrt(m/K_n) = 1.4e-4 s of a 3.5 mm disk).
    pub integrator: IntegratorParams,
    /// `settle_time` before the drive \[s\] (0.05; the lattice is built in contact, so it only
    /// takes up its weight).
    pub settle_time: f64,
    /// `duration` of the drive phase \[s\]; `None`: [`PendulumParams::default_duration`].
    pub duration: Option<f64>,
    /// `output.interval` between rows \[s\] (5e-4).
    pub output_interval: f64,
    /// `observe.high_force` threshold of a grain's contact-force resultant \[N\] (0.05: about 20
    /// weights of a 3.5 mm disk, whose resultant at rest equals its weight, 2.2e-3 N).
    pub high_force: f64,
    /// Largest radius of the circles lining the bar \[m\]; `None`: the grain radius.
    pub bar_circle_radius: Option<f64>,
}

impl Default for PendulumParams {
    fn default() -> Self {
        PendulumParams {
            length: 0.16,
            width: 0.015,
            bar_thickness: 0.003,
            bar_density: 2700.0,
            pivot_height: 0.132,
            omega: 10.0,
            start_angle: -1.0,
            bed_length: EXPERIMENT_BED_LENGTH,
            bed_depth: EXPERIMENT_BED_DEPTH,
            grain_radius: 0.5 * 0.5 * EXPERIMENT_GRAIN_DIAMETER,
            thickness: POLYURETHANE_THICKNESS,
            material: polyurethane(),
            integrator: IntegratorParams::symplectic_euler(2e-5),
            settle_time: 0.05,
            duration: None,
            output_interval: 5e-4,
            high_force: 0.05,
            bar_circle_radius: None,
        }
    }
}

impl PendulumParams {
    /// The experiment's bed: 40 x 13 disks of 14 mm (otherwise the defaults).
    pub fn experiment() -> Self {
        PendulumParams {
            grain_radius: 0.5 * EXPERIMENT_GRAIN_DIAMETER,
            ..Default::default()
        }
    }

    /// Angle from the downward vertical at which the bar's lowest corner touches the surface
    /// \[rad\]: the smallest `theta >= 0` with `length cos(theta) + width/2 sin(theta) =
    /// pivot_height` (0 when the bar cannot reach the bed).
    pub fn contact_angle(&self) -> f64 {
        let h = self.pivot_height;
        let rr = (self.length.powi(2) + 0.25 * self.width.powi(2)).sqrt();
        if h >= rr {
            return 0.0;
        }
        let phi = (0.5 * self.width).atan2(self.length);
        phi + (h / rr).acos()
    }

    /// Drive time when `duration` is not given \[s\]: from the start angle through the bed to
    /// the mirrored contact angle, plus 20% of the time in the bed.
    pub fn default_duration(&self) -> f64 {
        let c = self.contact_angle();
        (self.start_angle.abs() + c + 0.4 * c) / self.omega.abs()
    }

    /// Drive duration in effect \[s\].
    pub fn drive_duration(&self) -> f64 {
        self.duration.unwrap_or_else(|| self.default_duration())
    }

    /// Mass of a grain of radius `r` \[kg\].
    pub fn grain_mass(&self, r: f64) -> f64 {
        self.material.grain_mass(r, self.thickness)
    }

    /// Checks every key; the first problem names its key, value and allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        params::positive("pendulum.length", self.length)?;
        params::positive("pendulum.width", self.width)?;
        if self.width >= self.length {
            return Err(ParamError::new(
                "pendulum.width",
                self.width,
                format!("must be less than pendulum.length = {}", self.length),
            ));
        }
        params::positive("pendulum.bar_thickness", self.bar_thickness)?;
        params::positive("pendulum.bar_density", self.bar_density)?;
        if !(self.pivot_height.is_finite() && self.pivot_height > 0.0) {
            return Err(ParamError::new(
                "pendulum.pivot_height",
                self.pivot_height,
                "the pivot must be above the bed surface: allowed > 0 (height above the surface)",
            ));
        }
        if self.length <= self.pivot_height {
            return Err(ParamError::new(
                "pendulum.length",
                self.length,
                format!(
                    "the bar cannot reach the bed: its length must exceed pendulum.pivot_height \
                     = {} (it reaches length - pivot_height deep when vertical)",
                    self.pivot_height
                ),
            ));
        }
        params::positive("bed.length", self.bed_length)?;
        params::positive("bed.depth", self.bed_depth)?;
        params::positive("bed.radius", self.grain_radius)?;
        if 2.0 * self.grain_radius > self.bed_depth.min(self.bed_length) {
            return Err(ParamError::new(
                "bed.radius",
                self.grain_radius,
                format!(
                    "a grain must fit the bed: allowed <= {}",
                    0.5 * self.bed_depth.min(self.bed_length)
                ),
            ));
        }
        // Counted in floating point: the lattice's integer counts would wrap for huge beds.
        let r = self.grain_radius;
        let count =
            (self.bed_length / (2.0 * r) + 1.0) * (self.bed_depth / (3f64.sqrt() * r) + 1.0);
        let key = if self.bed_depth > self.bed_length {
            ("bed.depth", self.bed_depth)
        } else {
            ("bed.length", self.bed_length)
        };
        let what = format!(
            "a {} m x {} m bed of radius {r} m",
            crate::params::number_text(self.bed_length),
            crate::params::number_text(self.bed_depth)
        );
        params::grain_budget(key.0, key.1, count, &what)?;
        let surface = self.surface_height();
        if self.length - self.pivot_height >= surface {
            return Err(ParamError::new(
                "pendulum.length",
                self.length,
                format!(
                    "the bar would reach the floor: length - pivot_height must be less than the \
                     bed depth {surface:.4} m"
                ),
            ));
        }
        let half_box = 0.5 * self.bed_length;
        if self.length * self.contact_angle().sin() >= half_box {
            return Err(ParamError::new(
                "pendulum.length",
                self.length,
                format!(
                    "the bar's sweep through the bed must fit the box: allowed length with \
                     length sin(contact angle) < bed.length / 2 = {half_box}"
                ),
            ));
        }
        if !(self.omega.is_finite() && self.omega != 0.0) {
            return Err(ParamError::new(
                "pendulum.omega",
                self.omega,
                "allowed: a finite non-zero angular speed (sign: direction of the sweep)",
            ));
        }
        let a = self.start_angle;
        let clear = a.abs() > self.contact_angle() && a.abs() <= std::f64::consts::PI;
        if !a.is_finite() || !clear || a * self.omega >= 0.0 {
            return Err(ParamError::new(
                "pendulum.start_angle",
                a,
                format!(
                    "the bar must start above the surface on the side it comes from: allowed \
                     {} < |start_angle| <= pi with the sign opposite to pendulum.omega",
                    self.contact_angle()
                ),
            ));
        }
        params::positive("thickness", self.thickness)?;
        params::positive("material.density", self.material.density)?;
        self.material.validate(Some("pendulum.friction"))?;
        self.integrator.validate()?;
        params::non_negative("settle_time", self.settle_time)?;
        if let Some(d) = self.duration {
            params::positive("duration", d)?;
        }
        params::positive("output.interval", self.output_interval)?;
        params::non_negative("observe.high_force", self.high_force)?;
        if let Some(r) = self.bar_circle_radius {
            params::positive("pendulum.circle_radius", r)?;
        }
        Ok(())
    }

    /// Rows and grains per row of the hexagonal bed: rows `sqrt(3) r` apart from y = r, even
    /// rows from x = r, odd rows from x = 2r, centres `2r` apart, every grain inside the box.
    pub fn lattice(&self) -> (usize, usize, usize) {
        let r = self.grain_radius;
        let eps = 1e-9 * self.bed_length.max(self.bed_depth);
        let dy = 3f64.sqrt() * r;
        let rows = ((self.bed_depth - 2.0 * r + eps) / dy).floor() as usize + 1;
        let even = ((self.bed_length - 2.0 * r + eps) / (2.0 * r)).floor() as usize + 1;
        let odd = ((self.bed_length - 3.0 * r + eps) / (2.0 * r)).floor() as usize + 1;
        (rows, even, odd)
    }

    /// Number of grains of the bed (520 for the experiment, 2093 by default).
    pub fn grain_count(&self) -> usize {
        let (rows, even, odd) = self.lattice();
        rows.div_ceil(2) * even + (rows / 2) * odd
    }

    /// Height of the bed surface, the top of the lattice's top row \[m\].
    pub fn surface_height(&self) -> f64 {
        let r = self.grain_radius;
        let (rows, _, _) = self.lattice();
        2.0 * r + (rows - 1) as f64 * 3f64.sqrt() * r
    }
}

/// A pendulum world ready to run, with what the driver needs.
pub struct PendulumSetup {
    /// The world at t = 0 (bar at `start_angle`, at rest until the settle phase ends).
    pub world: World,
    /// The bar.
    pub bar: BodyId,
    /// Pivot position \[m\].
    pub pivot: [f64; 2],
    /// Bed surface height \[m\] (top of the lattice).
    pub surface: f64,
    /// Steps of the settle phase.
    pub settle_steps: u64,
    /// Steps of the drive phase.
    pub drive_steps: u64,
    /// Steps between rows.
    pub sample_every: u64,
    /// The parameters.
    pub params: PendulumParams,
}

/// Validates `p` and builds the world: the hexagonal bed in an open box of analytic walls
/// (floor, left and right walls up to the pivot height plus the bar length), the bar as a
/// [`polygon`] body turning about the pivot above the bed's middle, at rest at `start_angle`
/// until the settle phase ends, then at `omega`.
pub fn pendulum_world(p: &PendulumParams) -> Result<PendulumSetup, ParamError> {
    p.validate()?;
    let mut world = World::new(WorldConfig {
        dt: p.integrator.dt,
        gravity: [0.0, -9.81],
        material: p.material.material(),
        integrator: p.integrator.kind.integrator(),
        skin: None,
    });
    let r = p.grain_radius;
    let (rows, even, odd) = p.lattice();
    let mass = p.grain_mass(r);
    for row in 0..rows {
        let (x0, n) = if row % 2 == 0 {
            (r, even)
        } else {
            (2.0 * r, odd)
        };
        let y = r + row as f64 * 3f64.sqrt() * r;
        for k in 0..n {
            world.add_grain(Grain {
                pos: [x0 + 2.0 * r * k as f64, y],
                vel: [0.0; 2],
                omega: 0.0,
                radius: r,
                mass,
            });
        }
    }
    let surface = p.surface_height();
    let pivot = [0.5 * p.bed_length, surface + p.pivot_height];
    let top = pivot[1] + p.length;
    for w in regolith_engine::walls::open_box(0.0, p.bed_length, 0.0, top) {
        world.add_wall(w);
    }
    crate::params::stable_dt(p.integrator.dt, &world)?;
    // The bar hanging straight down (angle 0), pivot at the middle of its top edge.
    let (hw, l) = (0.5 * p.width, p.length);
    let outline = [
        [pivot[0] - hw, pivot[1]],
        [pivot[0] - hw, pivot[1] - l],
        [pivot[0] + hw, pivot[1] - l],
        [pivot[0] + hw, pivot[1]],
    ];
    let rc = p.bar_circle_radius.unwrap_or(r);
    let shape = polygon::polygon_body(
        "pendulum",
        "pendulum",
        &outline,
        rc,
        polygon::DEFAULT_TOLERANCE.min(0.25 * rc),
        p.bar_density,
        p.bar_thickness,
    )?;
    let settle_steps = params::steps_of(p.settle_time, p.integrator.dt);
    let ts = settle_steps as f64 * p.integrator.dt;
    let omega = Schedule::from_table("pendulum.omega", &[(0.0, 0.0), (ts, 0.0), (ts, p.omega)])?;
    let c = shape.area.centroid;
    let bar = Body::pivoted(
        "pendulum",
        pivot,
        [c[0] - pivot[0], c[1] - pivot[1]],
        p.start_angle,
        shape.body.mass,
        shape.body.inertia,
        shape.body.circles,
        omega,
    );
    let bar = world.add_body(bar);
    Ok(PendulumSetup {
        world,
        bar,
        pivot,
        surface,
        settle_steps,
        drive_steps: params::steps_of(p.drive_duration(), p.integrator.dt),
        sample_every: params::steps_of(p.output_interval, p.integrator.dt).max(1),
        params: p.clone(),
    })
}

crate::row! {
    /// One row of the pendulum's `timeseries.csv` (the documented columns).
    pub struct PendulumRow("pendulum") {
        t: "s", "time", "Time since the drive started.";
        angle: "rad", "angle", "Bar angle from the downward vertical, counter-clockwise.";
        omega: "rad/s", "angular velocity", "Bar angular velocity.";
        torque: "N m", "driving torque",
            "Driving torque: minus the grains' contact torque about the pivot (positive along \
             omega when the grains resist; the bar's weight and inertia are not included).";
        reaction_fx: "N", "reaction force x",
            "x of the reaction force, the sum of the grains' contact forces on the bar.";
        reaction_fy: "N", "reaction force y", "y of the reaction force.";
        power: "W", "power", "Power the drive spends on the grains, torque x omega.";
        contacts: "count", "contacts",
            "Grain-bar contacts carrying force (a grain touching two of the bar's circles \
             counts twice).";
        max_contact_force: "N", "max contact force", "Largest single contact force in the world.";
        high_force_grains: "count", "high-force grains",
            "Grains whose contact-force resultant exceeds `observe.high_force`.";
    }
}

/// Drive-phase summary (the documented pendulum keys). Computed from every step of the drive phase,
/// not only the sampled rows, so that the short impact peak is never missed. The contact
/// window runs from the first to the last step at which the bar touches a grain; the means are
/// over its steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PendulumSummary {
    /// Time from the start of the drive to the first step at which a grain touches the bar
    /// \[s\] (NaN when it never does).
    pub impact_time: f64,
    /// Largest driving torque over the drive phase [N m].
    pub peak_torque: f64,
    /// When it occurred, since the drive started \[s\].
    pub peak_torque_time: f64,
    /// Mean driving torque over the contact window [N m].
    pub mean_torque: f64,
    /// Mean magnitude of the reaction force over the contact window \[N\].
    pub mean_reaction_force: f64,
    /// Mean power (torque x omega) over the contact window \[W\].
    pub mean_power: f64,
    /// End of the contact window, since the drive started \[s\].
    pub last_contact_time: f64,
    /// Largest number of high-force grains in a step [-].
    pub peak_high_force_grains: f64,
    /// When it occurred, since the drive started \[s\].
    pub peak_high_force_time: f64,
    /// Free grains.
    pub grains: usize,
    /// Steps taken (settle and drive).
    pub steps: u64,
    /// Wall-clock time of the run \[s\].
    pub wall_seconds: f64,
}

impl PendulumSummary {
    /// `summary.json` figures, the documented keys first.
    pub fn entries(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("impact_time", self.impact_time),
            ("peak_torque", self.peak_torque),
            ("mean_torque", self.mean_torque),
            ("mean_reaction_force", self.mean_reaction_force),
            ("mean_power", self.mean_power),
            ("peak_torque_time", self.peak_torque_time),
            ("last_contact_time", self.last_contact_time),
            ("peak_high_force_grains", self.peak_high_force_grains),
            ("peak_high_force_time", self.peak_high_force_time),
            ("grains", self.grains as f64),
            ("steps", self.steps as f64),
            ("wall_seconds", self.wall_seconds),
        ]
    }
}

/// A finished pendulum run.
#[derive(Clone, Debug, PartialEq)]
pub struct PendulumRun {
    /// Rows every `output.interval` of the drive phase, the first at t = 0.
    pub rows: Vec<PendulumRow>,
    /// Summary of the drive phase.
    pub summary: PendulumSummary,
}

/// Grain-bar contacts carrying force.
fn bar_contacts(world: &World, bar: &Body) -> usize {
    let p = &world.neighbors.pairs;
    let mut n = 0;
    for e in bar.elements() {
        for (k, _) in p.pairs_of(e) {
            if p.fx(k) != 0.0 || p.fy(k) != 0.0 {
                n += 1;
            }
        }
    }
    n
}

/// The row of the present state.
pub fn sample(setup: &PendulumSetup, t: f64) -> PendulumRow {
    let w = &setup.world;
    let b = &w.bodies[setup.bar.0];
    let torque = -b.contact_torque_about(setup.pivot);
    let hf = setup.params.high_force;
    PendulumRow {
        t,
        angle: b.angle,
        omega: b.omega,
        torque,
        reaction_fx: b.contact_force[0],
        reaction_fy: b.contact_force[1],
        power: torque * b.omega,
        contacts: bar_contacts(w, b) as f64,
        max_contact_force: w.max_contact_force(),
        high_force_grains: w
            .contact_force_magnitudes()
            .iter()
            .filter(|&&f| f > hf)
            .count() as f64,
    }
}

/// Runs a pendulum set-up: the settle phase (bar at rest above the bed), then the drive phase
/// for its duration, a row every `output.interval` (the first at the drive's start),
/// `on_sample` called at every sample of both phases. Never prints.
pub fn run_pendulum(
    setup: PendulumSetup,
    on_sample: impl FnMut(&Progress),
) -> Result<PendulumRun, SimError> {
    PendulumRunner::run_whole(setup, on_sample)
}

/// A pendulum run in progress, advanced in pieces ([`run_pendulum`] runs it whole).
pub type PendulumRunner = PhasedRun<PendulumDrive>;

/// The pendulum's part of a [`PhasedRun`]: its set-up and what its summary accumulates over
/// every step of the drive (a checkpoint saves it).
pub struct PendulumDrive {
    /// The world and its set-up.
    pub setup: PendulumSetup,
    s: PendulumSummary,
    /// Window sums (torque, force, power) and steps.
    sums: [f64; 3],
    n_win: u64,
    /// Window sums up to the latest contact (steps after it are added once contact resumes).
    pend: [f64; 3],
    pend_n: u64,
}

impl From<PendulumSetup> for PendulumDrive {
    fn from(setup: PendulumSetup) -> Self {
        PendulumDrive {
            setup,
            s: PendulumSummary {
                impact_time: f64::NAN,
                peak_torque: f64::NEG_INFINITY,
                ..Default::default()
            },
            sums: [0.0; 3],
            n_win: 0,
            pend: [0.0; 3],
            pend_n: 0,
        }
    }
}

impl Phases for PendulumDrive {
    type Row = PendulumRow;
    type Run = PendulumRun;
    const TAG: &'static str = "pendulum";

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

    fn measure(&mut self, _k: u64, t: f64, sampled: bool) -> Option<PendulumRow> {
        let (setup, s) = (&self.setup, &mut self.s);
        let b = &setup.world.bodies[setup.bar.0];
        let torque = -b.contact_torque_about(setup.pivot);
        let f = b.contact_force;
        let touching = f[0] != 0.0 || f[1] != 0.0;
        if torque > s.peak_torque {
            s.peak_torque = torque;
            s.peak_torque_time = t;
        }
        if touching && s.impact_time.is_nan() {
            s.impact_time = t;
        }
        if !s.impact_time.is_nan() {
            self.pend[0] += torque;
            self.pend[1] += (f[0] * f[0] + f[1] * f[1]).sqrt();
            self.pend[2] += torque * b.omega;
            self.pend_n += 1;
            if touching {
                for (a, p) in self.sums.iter_mut().zip(self.pend) {
                    *a += p;
                }
                self.n_win += self.pend_n;
                (self.pend, self.pend_n) = ([0.0; 3], 0);
                s.last_contact_time = t;
            }
        }
        if !(touching || sampled) {
            return None;
        }
        let row = sample(setup, t);
        if row.high_force_grains > s.peak_high_force_grains {
            s.peak_high_force_grains = row.high_force_grains;
            s.peak_high_force_time = t;
        }
        sampled.then_some(row)
    }

    fn finish(self, rows: Vec<PendulumRow>, _start: Option<u64>, wall: f64) -> PendulumRun {
        let mut s = self.s;
        if self.n_win > 0 {
            let n = self.n_win as f64;
            s.mean_torque = self.sums[0] / n;
            s.mean_reaction_force = self.sums[1] / n;
            s.mean_power = self.sums[2] / n;
        }
        s.grains = self.setup.world.grain_count();
        s.steps = self.setup.world.steps;
        s.wall_seconds = wall;
        PendulumRun { rows, summary: s }
    }

    fn save_state(&self, w: &mut StateWriter) {
        let s = &self.s;
        w.f64n(&[
            s.impact_time,
            s.peak_torque,
            s.peak_torque_time,
            s.last_contact_time,
            s.peak_high_force_grains,
            s.peak_high_force_time,
        ]);
        w.f64n(&self.sums);
        w.u64(self.n_win);
        w.f64n(&self.pend);
        w.u64(self.pend_n);
    }

    fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        let s = &mut self.s;
        [
            s.impact_time,
            s.peak_torque,
            s.peak_torque_time,
            s.last_contact_time,
            s.peak_high_force_grains,
            s.peak_high_force_time,
        ] = r.f64n()?;
        self.sums = r.f64n()?;
        self.n_win = r.u64()?;
        self.pend = r.f64n()?;
        self.pend_n = r.u64()?;
        Ok(())
    }
}

impl Finished for PendulumRun {
    fn rows(&self) -> Vec<Vec<f64>> {
        self.rows.iter().map(|r| r.to_vec()).collect()
    }
    fn summary(&self) -> Vec<(&'static str, f64)> {
        self.summary.entries()
    }
}
