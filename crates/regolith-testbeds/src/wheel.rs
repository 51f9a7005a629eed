//! The lugged-wheel test bed (seed chapter 3, issue 3): Table 3.2 grains in a walled box, a
//! Table 3.3 wheel above the surface near the left end, a settle phase, then a drive phase
//! under one of the control modes, sampled into [`WheelRow`]s and summarised.
//!
//! Entry points for the CLI: [`WheelParams`] (every `wheel.*`, `control.*`, `bed.*`,
//! `observe.high_force` key and the run keys, with defaults), [`WheelParams::validate`],
//! [`run_wheel`] (settle + drive, a callback per sample, returns the rows and the summary) and,
//! for finer control (frames, progress), [`WheelSim`] with [`WheelSim::settle`] and
//! [`WheelSim::drive_steps`].

use crate::control::{self, AngularVelocity, Control, ControlMode, Settle, Shared, Slip, Torque};
use crate::observe::wheel::{surface_height, WheelProbe, WheelRow, WheelSummary};
use crate::shapes::{self, BedSpec, Packing};
use regolith_engine::bodies::{Body, BodyId};
use regolith_engine::contact::{Damping, Friction, LawParams, Linear, Model, Rolling};
use regolith_engine::grains::Grain;
use regolith_engine::integrate::Integrator;
use regolith_engine::state::{StateError, StateReader, StateWriter};
use regolith_engine::walls;
use regolith_engine::world::{Material, SimError, World, WorldConfig};

/// `bed.*`: the soil bed in the box `[0, length] x [0, ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct BedParams {
    /// `bed.length` box length \[m\] (default 1.0).
    pub length: f64,
    /// `bed.depth` filled depth \[m\] (default 0.15: 43 hcp rows, 10,729 grains of 2 mm).
    pub depth: f64,
    /// `bed.radius` radius of a monodisperse bed \[m\] (Table 3.2: 0.002).
    pub radius: f64,
    /// `bed.radius_min` smallest radius of a polydisperse bed \[m\] (default: `radius`).
    pub radius_min: Option<f64>,
    /// `bed.radius_max` largest radius \[m\] (default: `radius`).
    pub radius_max: Option<f64>,
    /// `bed.packing`: [`Packing::Hexagonal`] (`hcp`, default), `square` or `random`.
    pub packing: Packing,
    /// `bed.seed` random seed (default 1).
    pub seed: u64,
}

impl Default for BedParams {
    fn default() -> Self {
        BedParams {
            length: 1.0,
            depth: 0.15,
            radius: 0.002,
            radius_min: None,
            radius_max: None,
            packing: Packing::Hexagonal,
            seed: 1,
        }
    }
}

impl BedParams {
    /// (smallest, largest) grain radius.
    pub fn radius_range(&self) -> (f64, f64) {
        (
            self.radius_min.unwrap_or(self.radius),
            self.radius_max.unwrap_or(self.radius),
        )
    }

    /// Adds the bed's grains (`shapes::bed`, 1 mm clear of the box) to `world`, a grain of
    /// radius r weighing `grain_mass(r)`; gives the bed's top (highest grain top) \[m\].
    pub fn pour(&self, world: &mut World, grain_mass: impl Fn(f64) -> f64) -> f64 {
        let (radius_min, radius_max) = self.radius_range();
        let spec = BedSpec {
            length: self.length,
            depth: self.depth,
            radius_min,
            radius_max,
            packing: self.packing,
            gap: 0.001,
            seed: self.seed,
        };
        let mut top = 0.0f64;
        for (pos, radius) in shapes::bed(&spec) {
            top = top.max(pos[1] + radius);
            world.add_grain(Grain {
                pos,
                vel: [0.0; 2],
                omega: 0.0,
                radius,
                mass: grain_mass(radius),
            });
        }
        top
    }
}

/// `wheel.*` (Table 3.3).
#[derive(Clone, Debug, PartialEq)]
pub struct WheelSpec {
    /// `wheel.radius` nominal radius R, the rim's outer radius \[m\] (0.1).
    pub radius: f64,
    /// `wheel.lugs` number of lugs L_n (18; 0: smooth wheel).
    pub lugs: i64,
    /// `wheel.lug_length` L_h, radial \[m\] (0.010).
    pub lug_length: f64,
    /// `wheel.lug_width` L_w, tangential \[m\] (0.005).
    pub lug_width: f64,
    /// `wheel.mass` M_w \[kg\] (0.5).
    pub mass: f64,
    /// `wheel.inertia` I_w [kg m^2] (default M_w R^2 / 2 = 2.5e-3, a uniform disk of radius R:
    /// the seed gives no value; with the backward-Euler controller the results hardly depend
    /// on it).
    pub inertia: Option<f64>,
    /// `wheel.load` W, the share of the robot's weight the wheel carries \[N\] (19.6); it acts
    /// instead of M_w g.
    pub load: f64,
    /// `wheel.friction` grain-wheel mu_w (Table 3.2: 0.5).
    pub friction: f64,
    /// `wheel.x0` initial hub x \[m\] (0.15: 4 cm of soil between the lug tips and the left wall).
    pub x0: f64,
}

impl Default for WheelSpec {
    fn default() -> Self {
        WheelSpec {
            radius: 0.1,
            lugs: 18,
            lug_length: 0.010,
            lug_width: 0.005,
            mass: 0.5,
            inertia: None,
            load: 19.6,
            friction: 0.5,
            x0: 0.15,
        }
    }
}

/// The default I_w of a wheel of `mass` \[kg\] and rim `radius` \[m\]: a uniform disk,
/// M_w R^2 / 2, rounded to 15 significant digits. The product of decimal inputs carries a
/// rounding error in its last bit (0.5 kg and 0.1 m give 0.0025000000000000005); rounded, it
/// is the decimal a person writes (0.0025, as the built-in wheel states), so that a file
/// without `wheel.inertia` runs bit for bit like one that gives the printed value.
pub fn default_inertia(mass: f64, radius: f64) -> f64 {
    let exact = 0.5 * mass * radius * radius;
    format!("{exact:.14e}").parse().unwrap_or(exact)
}

impl WheelSpec {
    /// I_w [kg m^2] ([`default_inertia`] when not given).
    pub fn inertia(&self) -> f64 {
        self.inertia
            .unwrap_or_else(|| default_inertia(self.mass, self.radius))
    }

    /// Outer reach of the wheel, R + L_h (R for a smooth wheel) \[m\].
    pub fn reach(&self) -> f64 {
        self.radius + if self.lugs > 0 { self.lug_length } else { 0.0 }
    }
}

/// `control.*`.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlParams {
    /// `control.mode` ([`ControlMode::AngularVelocity`] by default).
    pub mode: ControlMode,
    /// `control.omega` omega* [rad/s] (2.0, seed section 3.3).
    pub omega: f64,
    /// `control.slip` set slip s* of `slip` mode, in [0, 1) (0.2).
    pub slip: f64,
    /// `control.traction_load` T_l \[N\] of `angular_velocity` and `torque` modes (4.9 = W / 4,
    /// one of the seed's loads 2.5, 4.9, 9.8, 12.25 N).
    pub traction_load: f64,
    /// `control.gain` [N m s/rad] ([`control::DEFAULT_GAIN`] = 100).
    pub gain: f64,
    /// `control.torque` input torque of `torque` mode [N m] (2.0).
    pub torque: f64,
    /// `control.hold_height`: `angular_velocity` mode holds the hub at its settled height
    /// (the seed's rail cart, section 4.2) instead of loading it with W (false).
    pub hold_height: bool,
}

impl Default for ControlParams {
    fn default() -> Self {
        ControlParams {
            mode: ControlMode::AngularVelocity,
            omega: 2.0,
            slip: 0.2,
            traction_load: 4.9,
            gain: control::DEFAULT_GAIN,
            torque: 2.0,
            hold_height: false,
        }
    }
}

/// Contact material of the test bed (Table 3.2; wheel and wall elements share stiffness and
/// damping with the grains).
#[derive(Clone, Debug, PartialEq)]
pub struct WheelMaterial {
    /// `material.density` [kg/m^3] (3200).
    pub density: f64,
    /// `material.kn` [N/m] (1e4).
    pub kn: f64,
    /// `material.kt` [N/m] (500).
    pub kt: f64,
    /// `material.cn` [N s/m] (8.97).
    pub cn: f64,
    /// `material.ct` [N s/m] (2.01).
    pub ct: f64,
    /// `material.friction` mu_p (0.75).
    pub friction: f64,
    /// `walls.friction` mu_b (0.5).
    pub wall_friction: f64,
}

impl WheelMaterial {
    /// The engine's material: the linear law with Table 3.2's absolute damping, and
    /// `body_friction` (mu_w) between grains and bodies (a wheel, a robot's links).
    pub fn contact_material(&self, body_friction: f64) -> Material {
        Material {
            pairs: None,
            model: Model::Linear(Linear {
                kn: self.kn,
                kt: self.kt,
                damping: Damping::absolute(self.cn, self.ct),
            }),
            friction: Friction {
                grain: self.friction,
                wall: self.wall_friction,
                body: body_friction,
            },
            rolling: Rolling::NONE,
        }
    }

    /// [`WheelMaterial::contact_material`] with the per-pair tables `pairs` of the linear law
    /// (none given: the same material).
    pub fn contact_material_with(
        &self,
        body_friction: f64,
        pairs: &crate::pair_materials::PairOverrides,
    ) -> Material {
        let m = self.contact_material(body_friction);
        let base = LawParams::default()
            .with("kn", self.kn)
            .with("kt", self.kt)
            .with("cn", self.cn)
            .with("ct", self.ct);
        let law = crate::params::ContactModel::LINEAR;
        Material {
            pairs: pairs.resolve(law, &base, m.friction, m.rolling),
            ..m
        }
    }
}

impl Default for WheelMaterial {
    fn default() -> Self {
        WheelMaterial {
            density: 3200.0,
            kn: 1.0e4,
            kt: 500.0,
            cn: 8.97,
            ct: 2.01,
            friction: 0.75,
            wall_friction: 0.5,
        }
    }
}

/// Every parameter of a wheel run, with the defaults of Tables 3.2-3.3 (ARCHITECTURE.md
/// "Physics conventions").
#[derive(Clone, Debug, PartialEq)]
pub struct WheelParams {
    /// `dt` \[s\] (1e-4).
    pub dt: f64,
    /// `duration` of the drive phase \[s\] (4.5).
    pub duration: f64,
    /// `settle_time`: longest settle phase \[s\] (1.0); it ends earlier once the wheel rests.
    pub settle_time: f64,
    /// `thickness` out-of-plane depth \[m\] (0.1).
    pub thickness: f64,
    /// `gravity` [m/s^2] ([0, -9.81]); acts on the grains, not on the wheel (W does).
    pub gravity: [f64; 2],
    /// `output.interval` between samples \[s\] (0.01).
    pub output_interval: f64,
    /// `material.*` and `walls.friction`.
    pub material: WheelMaterial,
    /// `bed.*`.
    pub bed: BedParams,
    /// `wheel.*`.
    pub wheel: WheelSpec,
    /// `control.*`.
    pub control: ControlParams,
    /// `observe.high_force` \[N\] (0.1, about 2.5 grain weights: a grain at rest carries a
    /// contact-force resultant equal to its weight, 0.039 N, so this counts grains loaded
    /// by the wheel).
    pub high_force: f64,
}

impl Default for WheelParams {
    fn default() -> Self {
        WheelParams {
            dt: 1e-4,
            duration: 4.5,
            settle_time: 1.0,
            thickness: 0.1,
            gravity: [0.0, -9.81],
            output_interval: 0.01,
            material: WheelMaterial::default(),
            bed: BedParams::default(),
            wheel: WheelSpec::default(),
            control: ControlParams::default(),
            high_force: 0.1,
        }
    }
}

/// Why a wheel run stopped (bad input: exit code 2; failed simulation: exit code 1).
pub type WheelError = crate::params::RunError;

pub use crate::params::ParamError;

fn bad(key: &str, value: impl std::fmt::Display, allowed: impl Into<String>) -> ParamError {
    ParamError::new(key, value, allowed)
}

impl WheelParams {
    /// Checks every key; the first problem found names its key, value and allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        // Infinite and NaN values (TOML's inf, nan) are told to be finite.
        let check = |key: &str, v: f64, ok: bool, range: &str| -> Result<(), ParamError> {
            match (v.is_finite(), ok) {
                (true, true) => Ok(()),
                (true, false) => Err(bad(key, v, range)),
                (false, _) => Err(bad(key, v, format!("a finite value {range}"))),
            }
        };
        let positive = |key: &str, v: f64| check(key, v, v > 0.0, "> 0");
        let non_negative = |key: &str, v: f64| check(key, v, v >= 0.0, ">= 0");
        positive("dt", self.dt)?;
        non_negative("duration", self.duration)?;
        non_negative("settle_time", self.settle_time)?;
        positive("thickness", self.thickness)?;
        positive("output.interval", self.output_interval)?;
        let m = &self.material;
        positive("material.density", m.density)?;
        positive("material.kn", m.kn)?;
        positive("material.kt", m.kt)?;
        non_negative("material.cn", m.cn)?;
        non_negative("material.ct", m.ct)?;
        non_negative("material.friction", m.friction)?;
        non_negative("walls.friction", m.wall_friction)?;
        let b = &self.bed;
        positive("bed.length", b.length)?;
        positive("bed.depth", b.depth)?;
        positive("bed.radius", b.radius)?;
        let (rmin, rmax) = b.radius_range();
        positive("bed.radius_min", rmin)?;
        positive("bed.radius_max", rmax)?;
        if rmin > rmax {
            return Err(bad(
                "bed.radius_min",
                rmin,
                format!("<= bed.radius_max ({rmax})"),
            ));
        }
        // Counted in floating point, so that huge beds are refused, not skipped.
        let what = format!(
            "a {} m x {} m bed of radius {rmax} m",
            crate::params::number_text(b.length),
            crate::params::number_text(b.depth)
        );
        let count = (b.length / rmax) * (b.depth / rmax) / 4.0;
        crate::params::grain_budget("bed.length", b.length, count, &what)?;
        if b.depth < 2.0 * rmax {
            return Err(bad(
                "bed.depth",
                b.depth,
                format!(">= one grain diameter ({})", 2.0 * rmax),
            ));
        }
        let w = &self.wheel;
        if !(w.radius.is_finite() && w.radius > 2.0 * rmax) {
            return Err(bad(
                "wheel.radius",
                w.radius,
                format!("> two grain radii ({})", 2.0 * rmax),
            ));
        }
        if w.lugs < 0 {
            return Err(bad("wheel.lugs", w.lugs, ">= 0 (0: smooth wheel)"));
        }
        if w.lugs > 1000 {
            return Err(bad("wheel.lugs", w.lugs, "<= 1000"));
        }
        positive("wheel.lug_length", w.lug_length)?;
        positive("wheel.lug_width", w.lug_width)?;
        positive("wheel.mass", w.mass)?;
        if let Some(i) = w.inertia {
            positive("wheel.inertia", i)?;
        }
        non_negative("wheel.load", w.load)?;
        non_negative("wheel.friction", w.friction)?;
        let reach = w.reach();
        if 2.0 * reach >= b.length {
            return Err(bad(
                "wheel.radius",
                w.radius,
                format!(
                    "a wheel narrower than the bed: 2 (wheel.radius + wheel.lug_length) < \
                     bed.length ({}), here {}",
                    b.length,
                    2.0 * reach
                ),
            ));
        }
        if !(w.x0 >= reach && w.x0 <= b.length - reach) {
            return Err(bad(
                "wheel.x0",
                w.x0,
                format!(
                    "[{}, {}] (the wheel, radius + lug length = {reach} m, inside the box)",
                    reach,
                    b.length - reach
                ),
            ));
        }
        let c = &self.control;
        non_negative("control.omega", c.omega)?;
        if !(c.slip >= 0.0 && c.slip < 1.0) {
            let allowed = if c.slip.is_nan() {
                "a finite value in [0, 1)"
            } else {
                "[0, 1)"
            };
            return Err(bad("control.slip", c.slip, allowed));
        }
        non_negative("control.traction_load", c.traction_load)?;
        positive("control.gain", c.gain)?;
        if !c.torque.is_finite() {
            return Err(bad("control.torque", c.torque, "a finite number"));
        }
        non_negative("observe.high_force", self.high_force)?;
        Ok(())
    }

    /// The contact material (linear law, absolute damping of Table 3.2).
    pub fn contact_material(&self) -> Material {
        self.material.contact_material(self.wheel.friction)
    }

    /// Mass of a grain of radius `r` \[kg\].
    pub fn grain_mass(&self, r: f64) -> f64 {
        self.material.density * std::f64::consts::PI * r * r * self.thickness
    }

    /// Radius of the wheel's rim circles: the grain radius (Table 3.2; the largest radius of
    /// a polydisperse bed).
    pub fn circle_radius(&self) -> f64 {
        self.bed.radius_range().1
    }
}

/// What [`wheel_world`] built besides the world.
#[derive(Clone, Debug)]
pub struct WheelHandles {
    /// The wheel body.
    pub wheel: BodyId,
    /// The wheel's drive, registered in the world (switch it to change phase).
    pub control: Shared<Control>,
    /// Top of the bed as built (highest grain top) \[m\].
    pub bed_top: f64,
}

/// Builds the test bed: grains in an open box of analytic walls (floor at y = 0, side walls
/// at x = 0 and x = length, twice the bed depth tall, friction `walls.friction`), the wheel
/// with its lowest point 1 mm above the bed's top at x = `wheel.x0`, and its drive in the
/// settle phase. Validates the parameters first.
pub fn wheel_world(p: &WheelParams) -> Result<(World, WheelHandles), ParamError> {
    p.validate()?;
    let mut world = World::new(WorldConfig {
        dt: p.dt,
        gravity: p.gravity,
        material: p.contact_material(),
        integrator: Integrator::SymplecticEuler,
        skin: None,
    });
    let bed_top = p.bed.pour(&mut world, |r| p.grain_mass(r));
    for w in walls::open_box(
        0.0,
        p.bed.length,
        0.0,
        2.0 * p.bed.depth.max(p.wheel.reach()),
    ) {
        world.add_wall(w);
    }
    let w = &p.wheel;
    let circles = shapes::lugged_wheel(
        w.radius,
        w.lugs as usize,
        w.lug_length,
        w.lug_width,
        p.circle_radius(),
    );
    let lowest = circles
        .iter()
        .map(|c| c.local[1] - c.radius)
        .fold(f64::INFINITY, f64::min);
    let mut body = Body::new(
        "wheel",
        [w.x0, bed_top - lowest + 1e-3],
        w.mass,
        w.inertia(),
        circles,
    );
    body.gravity = false;
    let id = world.add_body(body);
    let control = Shared::new(Control::Settle(Settle {
        body: id,
        load: w.load,
    }));
    world.add_drive(Box::new(control.clone()));
    Ok((
        world,
        WheelHandles {
            wheel: id,
            control,
            bed_top,
        },
    ))
}

/// How the settle phase ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SettleReport {
    /// Settle time used \[s\].
    pub time: f64,
    /// Whether the wheel came to rest before `settle_time`.
    pub rested: bool,
    /// Initial surface height for the sinkage \[m\] ([`surface_height`] of the settled bed away
    /// from the wheel: columns farther than 1.5 (R + L_h) from the hub).
    pub surface: f64,
    /// Vertical contact force on the wheel at the end \[N\] (W at rest).
    pub wheel_force_y: f64,
}

/// A finished run: every sample and the summary of the drive phase.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelRun {
    /// How the settle phase ended.
    pub settle: SettleReport,
    /// Samples of the drive phase, every `output.interval`, the first at t = interval.
    pub rows: Vec<WheelRow>,
    /// Summary computed from `rows`.
    pub summary: WheelSummary,
}

/// A wheel run in progress (phases driven step by step).
pub struct WheelSim {
    /// The world.
    pub world: World,
    /// Parameters.
    pub params: WheelParams,
    /// Handles.
    pub handles: WheelHandles,
    settle: Option<SettleReport>,
    drive_start: Option<(u64, f64)>,
    /// Wheel centre y when the drive started [m] (the drive sinkage's zero).
    start_y: f64,
    rows: Vec<WheelRow>,
    sample_every: u64,
    drive_steps: u64,
    /// Settle steps taken and, of them, the last steps in a row at rest.
    settle_k: u64,
    settle_calm: u64,
}

/// The wheel rests when its vertical speed stays below this [m/s] ...
pub const REST_SPEED: f64 = 1e-3;
/// ... and its vertical contact force within this fraction of W ...
pub const REST_FORCE: f64 = 0.01;
/// ... for this long \[s\] (the settle phase lasts at least this long).
pub const REST_HOLD: f64 = 0.05;

impl WheelSim {
    /// Validates the parameters and builds the world.
    pub fn new(params: WheelParams) -> Result<Self, ParamError> {
        let (world, handles) = wheel_world(&params)?;
        let sample_every = ((params.output_interval / params.dt).round() as u64).max(1);
        let drive_steps = (params.duration / params.dt).round() as u64;
        Ok(WheelSim {
            world,
            params,
            handles,
            settle: None,
            drive_start: None,
            start_y: 0.0,
            rows: Vec::new(),
            sample_every,
            drive_steps,
            settle_k: 0,
            settle_calm: 0,
        })
    }

    /// The wheel body.
    pub fn wheel(&self) -> &Body {
        &self.world.bodies[self.handles.wheel.0]
    }

    /// Settle phase: the wheel lowers under W (x and rotation held) until it rests (see
    /// [`REST_SPEED`], [`REST_FORCE`], [`REST_HOLD`]) or `settle_time` passes; the grains
    /// settle meanwhile. Measures the surface height, then switches the drive to the control
    /// mode. `on_step` sees the world after every step.
    pub fn settle(&mut self, mut on_step: impl FnMut(&World)) -> Result<SettleReport, SimError> {
        loop {
            if let Some(r) = self.settle_steps(u64::MAX, &mut on_step)? {
                return Ok(r);
            }
        }
    }

    /// Up to `n` steps of the settle phase ([`WheelSim::settle`] in pieces, with the same
    /// steps): the report once the phase has ended, `None` while it goes on.
    pub fn settle_steps(
        &mut self,
        n: u64,
        mut on_step: impl FnMut(&World),
    ) -> Result<Option<SettleReport>, SimError> {
        if let Some(s) = self.settle {
            return Ok(Some(s));
        }
        let p = &self.params;
        let max_steps = (p.settle_time / p.dt).round() as u64;
        let hold = ((REST_HOLD / p.dt).round() as u64).max(1);
        let load = p.wheel.load;
        let (mut rested, mut done) = (false, 0u64);
        while self.settle_k < max_steps && done < n {
            self.world.step()?;
            self.settle_k += 1;
            done += 1;
            on_step(&self.world);
            let b = self.wheel();
            let ok = b.vel[1].abs() < REST_SPEED
                && (b.contact_force[1] - load).abs() <= REST_FORCE * load.max(1e-12);
            self.settle_calm = if ok { self.settle_calm + 1 } else { 0 };
            if self.settle_calm >= hold {
                rested = true;
                break;
            }
        }
        if !rested && self.settle_k < max_steps {
            return Ok(None);
        }
        let p = &self.params;
        let b = self.wheel();
        let exclude = (b.pos[0], 1.5 * p.wheel.reach());
        let fy = b.contact_force[1];
        let report = SettleReport {
            time: self.settle_k as f64 * p.dt,
            rested,
            surface: surface_height(&self.world, Some(exclude)),
            wheel_force_y: fy,
        };
        self.settle = Some(report);
        self.start_drive();
        Ok(Some(report))
    }

    /// Writes the run so far (checkpoints): the world, the phase and the rows.
    pub fn save_state(&self, w: &mut StateWriter) {
        w.tag("wheel");
        self.world.save_state(w);
        w.u64(self.settle_k);
        w.u64(self.settle_calm);
        w.bool(self.settle.is_some());
        if let Some(s) = &self.settle {
            w.f64(s.time);
            w.bool(s.rested);
            w.f64(s.surface);
            w.f64(s.wheel_force_y);
        }
        w.bool(self.drive_start.is_some());
        if let Some((step, x)) = self.drive_start {
            w.u64(step);
            w.f64(x);
            w.f64(self.start_y);
        }
        w.usize(self.rows.len());
        for r in &self.rows {
            w.f64n(&r.values());
        }
    }

    /// Reads what [`WheelSim::save_state`] wrote into a sim freshly built from the same
    /// parameters.
    pub fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.tag("wheel")?;
        self.world.load_state(r)?;
        self.settle_k = r.u64()?;
        self.settle_calm = r.u64()?;
        self.settle = if r.bool()? {
            Some(SettleReport {
                time: r.f64()?,
                rested: r.bool()?,
                surface: r.f64()?,
                wheel_force_y: r.f64()?,
            })
        } else {
            None
        };
        self.drive_start = if r.bool()? {
            let start = (r.u64()?, r.f64()?);
            self.start_y = r.f64()?;
            Some(start)
        } else {
            None
        };
        let n = r.usize()?;
        self.rows = (0..n)
            .map(|_| Ok(WheelRow::from_values(r.f64n()?)))
            .collect::<Result<_, StateError>>()?;
        Ok(())
    }

    /// After loading a settled state of another run ([`WheelSim::load_state`]): the drive
    /// phase starts now, under this sim's control parameters, with no rows yet.
    pub fn restart_drive(&mut self) {
        if self.settle.is_some() {
            self.rows.clear();
            self.start_drive();
        }
    }

    /// Where the drive phase started: world step and wheel x, once it has.
    pub fn drive_start(&self) -> Option<(u64, f64)> {
        self.drive_start
    }

    fn start_drive(&mut self) {
        let (p, id) = (&self.params, self.handles.wheel);
        let c = &p.control;
        let w = &p.wheel;
        let control = match c.mode {
            ControlMode::Slip => Control::Slip(Slip::new(id, c.omega, c.slip, w.radius, w.load)),
            ControlMode::Torque => Control::Torque(Torque {
                body: id,
                torque: c.torque,
                traction_load: c.traction_load,
                load: w.load,
            }),
            ControlMode::AngularVelocity => Control::AngularVelocity(
                AngularVelocity::new(id, c.omega, c.gain, c.traction_load, w.load)
                    .held(c.hold_height),
            ),
        };
        *self.handles.control.lock() = control;
        self.drive_start = Some((self.world.steps, self.wheel().pos[0]));
        self.start_y = self.wheel().pos[1];
    }

    /// The probe of the drive phase (after [`WheelSim::settle`]).
    pub fn probe(&self) -> WheelProbe {
        WheelProbe {
            radius: self.params.wheel.radius,
            surface: self.settle.map_or(self.handles.bed_top, |s| s.surface),
            high_force: self.params.high_force,
            start: [
                self.drive_start.map_or(self.params.wheel.x0, |s| s.1),
                self.start_y,
            ],
            reach: self.params.wheel.reach(),
            rim_circle: self.params.circle_radius(),
        }
    }

    /// Samples the present state (t since the drive started).
    pub fn sample(&self) -> WheelRow {
        let start = self.drive_start.map_or(0, |s| s.0);
        let t = (self.world.steps - start) as f64 * self.params.dt;
        let tau = self.handles.control.lock().torque_input();
        self.probe().sample(&self.world, self.wheel(), t, tau)
    }

    /// Whether the drive phase has run its `duration`, or stopped early at the end of the bed
    /// ([`WheelSim::reached_bed_end`]).
    pub fn finished(&self) -> bool {
        self.drive_start
            .is_some_and(|(s, _)| self.world.steps - s >= self.drive_steps)
            || self.reached_bed_end()
    }

    /// Whether, in the drive phase, the lug tips have come within ten grain radii of the far
    /// wall. There the wheel runs into the wall and stalls (measured on the default bed: slip
    /// near 0 up to x = 0.86 m, then 1 from x = 0.89 m, where the tips touch the wall), which
    /// would pollute the drive-phase means; the drive stops instead.
    pub fn reached_bed_end(&self) -> bool {
        let p = &self.params;
        let margin = 10.0 * p.bed.radius_range().1;
        self.drive_start.is_some() && self.wheel().pos[0] + p.wheel.reach() + margin >= p.bed.length
    }

    /// Runs up to `n` drive steps (settling first if that has not happened), sampling every
    /// `output.interval`; returns the rows sampled in these steps (also kept for
    /// [`WheelSim::finish`]). `on_step` sees the world after every step.
    pub fn drive_steps(
        &mut self,
        n: u64,
        mut on_step: impl FnMut(&World),
    ) -> Result<Vec<WheelRow>, SimError> {
        if self.settle.is_none() {
            self.settle(|_| {})?;
        }
        let start = self.drive_start.expect("drive started").0;
        let mut out = Vec::new();
        for _ in 0..n {
            if self.finished() {
                break;
            }
            self.world.step()?;
            on_step(&self.world);
            if (self.world.steps - start).is_multiple_of(self.sample_every) {
                let row = self.sample();
                self.rows.push(row);
                out.push(row);
            }
        }
        Ok(out)
    }

    /// Drive steps between two samples.
    pub fn sample_every(&self) -> u64 {
        self.sample_every
    }

    /// Rows sampled so far.
    pub fn rows(&self) -> &[WheelRow] {
        &self.rows
    }

    /// The run so far: settle report, rows and their summary.
    pub fn finish(&self) -> WheelRun {
        let x_start = self.drive_start.map_or(self.params.wheel.x0, |s| s.1);
        let mut summary = WheelSummary::from_rows(&self.rows, x_start);
        summary.grains = self.world.grain_count();
        summary.steps = self.world.steps;
        summary.sim_time = self.world.time;
        WheelRun {
            settle: self.settle.unwrap_or(SettleReport {
                time: 0.0,
                rested: false,
                surface: self.handles.bed_top,
                wheel_force_y: 0.0,
            }),
            rows: self.rows.clone(),
            summary,
        }
    }
}

/// Runs a wheel scenario: validate, build, settle, drive for `duration`, calling `on_sample`
/// with every row (and the world at that moment). Returns the rows and the summary (with
/// `wall_seconds` measured); never prints. Run it inside a rayon pool to choose the threads.
pub fn run_wheel(
    params: &WheelParams,
    mut on_sample: impl FnMut(&WheelRow, &World),
) -> Result<WheelRun, WheelError> {
    let clock = std::time::Instant::now();
    let mut sim = WheelSim::new(params.clone())?;
    sim.settle(|_| {})?;
    while !sim.finished() {
        let rows = sim.drive_steps(sim.sample_every, |_| {})?;
        for r in &rows {
            on_sample(r, &sim.world);
        }
    }
    let mut run = sim.finish();
    run.summary.wall_seconds = clock.elapsed().as_secs_f64();
    Ok(run)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_match_the_tables() {
        let p = WheelParams::default();
        p.validate().unwrap();
        assert_eq!(p.wheel.radius, 0.1);
        assert_eq!(p.wheel.lugs, 18);
        assert_eq!(p.wheel.load, 19.6);
        assert!((p.grain_mass(0.002) - 4.02e-3).abs() < 1e-5);
        let n = shapes::bed(&BedSpec {
            length: 1.0,
            depth: 0.15,
            radius_min: 0.002,
            radius_max: 0.002,
            packing: Packing::Hexagonal,
            gap: 0.001,
            seed: 1,
        })
        .len();
        assert!((10_500..=11_000).contains(&n), "{n}");
    }

    #[test]
    fn bad_input_names_the_key() {
        let check = |f: &dyn Fn(&mut WheelParams), key: &str, needle: &str| {
            let mut p = WheelParams::default();
            f(&mut p);
            let e = p.validate().unwrap_err();
            assert_eq!(e.key, key, "{e}");
            assert!(e.to_string().contains(needle), "{e}");
        };
        check(&|p| p.wheel.lug_length = 0.0, "wheel.lug_length", "> 0");
        check(&|p| p.wheel.lug_width = -0.001, "wheel.lug_width", "> 0");
        check(&|p| p.wheel.lugs = -1, "wheel.lugs", ">= 0");
        check(
            &|p| p.wheel.radius = 0.6,
            "wheel.radius",
            "narrower than the bed",
        );
        check(&|p| p.control.slip = 1.0, "control.slip", "[0, 1)");
        check(&|p| p.control.slip = -0.1, "control.slip", "[0, 1)");
        check(&|p| p.wheel.x0 = 0.05, "wheel.x0", "inside the box");
    }
}
