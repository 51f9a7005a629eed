//! The world and its step pipeline (seed section 2, ARCHITECTURE.md "Data flow of one step"):
//! pre-force integration -> neighbour update -> contact forces -> sum onto grains and bodies ->
//! drives -> post-force integration -> bodies and their circles -> time and events.
//! State lives in the sets (`grains`, `bodies`, `walls`, `neighbors`); `step` is a list of
//! stage calls.

use crate::bodies::{Body, BodyId};
use crate::contact::pairs::{OneLaw, PairCoefficients, PairMaterials, PairTable};
use crate::contact::{ContactLaw, Friction, LawVisitor, Model, Rolling};
use crate::grains::{ElementClass, Grain, Grains};
use crate::integrate::Integrator;
use crate::kernel;
use crate::neighbor::{Motion, Neighbors};
use crate::walls::Wall;

/// Contact material shared by all elements (Table 3.2: wall and wheel elements share the
/// grains' stiffness and damping; only friction differs per pair of classes), or, with
/// `pairs`, a law and friction per pair type ([`crate::contact::pairs`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Contact law.
    pub model: Model,
    /// Friction per pair of classes.
    pub friction: Friction,
    /// Rolling resistance.
    pub rolling: Rolling,
    /// Law, friction and rolling resistance per pair type, replacing `model`, `friction` and
    /// `rolling` where set (`None`: every pair takes `model` and `rolling`, friction by
    /// class). Set it before the first step: pair types are fixed when the neighbour list is
    /// built.
    pub pairs: Option<PairMaterials>,
}

impl Material {
    /// The material with one law and friction by class.
    pub fn single(model: Model, friction: Friction, rolling: Rolling) -> Self {
        Material {
            model,
            friction,
            rolling,
            pairs: None,
        }
    }

    /// Whether some contact has rolling resistance.
    pub fn rolling_enabled(&self) -> bool {
        self.rolling.enabled() || self.pairs.as_ref().is_some_and(|p| p.rolling_enabled())
    }

    /// Whether some contact's damping has a restitution-derived part.
    pub fn relative_damping(&self) -> bool {
        self.model.damping().is_relative()
            || self.pairs.as_ref().is_some_and(|p| p.relative_damping())
    }
}

/// Something that sets body inputs once per step, after forces and before integration
/// (wheel controllers, torque drives).
pub trait Drive: Send {
    /// Sets `applied_force`/`applied_torque` or motion of the bodies for the step ending at
    /// `t + dt`.
    fn apply(&mut self, t: f64, dt: f64, bodies: &mut [Body]);
    /// The set points this drive takes while it runs (a controller's target speed), for
    /// [`World::set_point`].
    fn set_points(&self) -> Vec<&'static str> {
        Vec::new()
    }
    /// Changes set point `name` (one of [`Drive::set_points`]) to `value`; `Err` names the
    /// allowed range.
    fn set_point(&mut self, name: &str, _value: f64) -> Result<(), String> {
        Err(format!("this drive has no set point `{name}`"))
    }
    /// The value of set point `name` now (`None`: not one of [`Drive::set_points`]).
    fn set_point_value(&self, _name: &str) -> Option<f64> {
        None
    }
    /// Writes what the drive changes as it runs (a controller's state), for a state file
    /// ([`World::save_state`]); stateless drives write nothing.
    fn save_state(&self, _w: &mut crate::state::StateWriter) {}
    /// Reads what [`Drive::save_state`] wrote.
    fn load_state(
        &mut self,
        _r: &mut crate::state::StateReader,
    ) -> Result<(), crate::state::StateError> {
        Ok(())
    }
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct SimError {
    /// Step at which it was detected.
    pub step: u64,
    /// Simulated time \[s\].
    pub time: f64,
    /// Original id of the grain at fault, if one is.
    pub grain: Option<u32>,
    /// What happened.
    pub what: String,
    /// The time step of the run \[s\].
    pub dt: f64,
    /// Largest stable time step of the damped contacts ([`World::stable_dt`]) \[s\].
    pub stable_dt: f64,
    /// A time step this integrator is expected to run stably with \[s\].
    pub suggested_dt: f64,
    /// The likely cause read from the state (a load too large for the stiffness, a huge
    /// velocity), when dt is within the stable step; `None`: dt is the suspect.
    pub cause: Option<String>,
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "simulation failed at step {} (t = {:.6} s)",
            self.step, self.time
        )?;
        if let Some(g) = self.grain {
            write!(f, ", grain {g}")?;
        }
        write!(f, ": {}; ", self.what)?;
        if let Some(cause) = &self.cause {
            write!(f, "likely cause: {cause}")
        } else if self.dt > self.suggested_dt {
            write!(
                f,
                "the stable time step is {:.3e} s, try dt <= {:.3e} s",
                self.stable_dt, self.suggested_dt
            )
        } else {
            // A smaller step would not help: say so rather than send the user chasing dt.
            write!(
                f,
                "dt = {:.3e} s is already well below the stable time step {:.3e} s, so the \
                 time step is unlikely to be the cause: check the initial positions (grains \
                 outside the walls), velocities and forces",
                self.dt, self.stable_dt
            )
        }
    }
}

impl std::error::Error for SimError {}

/// Everything needed to build a world.
#[derive(Clone, Debug)]
pub struct WorldConfig {
    /// Time step \[s\].
    pub dt: f64,
    /// Gravity [m/s^2].
    pub gravity: [f64; 2],
    /// Contact material.
    pub material: Material,
    /// Integrator.
    pub integrator: Integrator,
    /// Neighbour skin \[m\]; `None`: half the smallest grain radius.
    pub skin: Option<f64>,
}

/// A simulated 2D granular system.
pub struct World {
    /// Elements: free grains then body circles.
    pub grains: Grains,
    /// Rigid bodies.
    pub bodies: Vec<Body>,
    /// Analytic walls.
    pub walls: Vec<Wall>,
    /// Contact material.
    pub material: Material,
    /// Gravity [m/s^2].
    pub gravity: [f64; 2],
    /// Time step \[s\].
    pub dt: f64,
    /// Simulated time \[s\].
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Integrator of the free grains.
    pub integrator: Integrator,
    /// Neighbour search and contact history.
    pub neighbors: Neighbors,
    pub(crate) drives: Vec<Box<dyn Drive>>,
    /// How far elements moved since the last neighbour build, measured by the last step
    /// ([`Motion::UNKNOWN`]: rebuild now).
    pub(crate) pending_motion: Motion,
    pub(crate) domain: [f64; 4],
    pub(crate) built: bool,
    /// The fastest element at the first step, with its name (for a blow-up's cause).
    pub(crate) start_speed: Option<(f64, String)>,
    /// Energy accounting, when switched on ([`World::track_energy`]).
    pub(crate) energy: Option<Box<crate::energy::Tracker>>,
    /// Called around every step ([`crate::hook::StepHook`]).
    pub(crate) hook: Option<Box<dyn crate::hook::StepHook>>,
    /// Joints and the multibody trees they make ([`crate::joints`]).
    pub(crate) multibody: crate::joints::Multibody,
}

impl World {
    /// An empty world.
    pub fn new(config: WorldConfig) -> Self {
        World {
            grains: Grains::default(),
            bodies: Vec::new(),
            walls: Vec::new(),
            material: config.material,
            gravity: config.gravity,
            dt: config.dt,
            time: 0.0,
            steps: 0,
            integrator: config.integrator,
            neighbors: Neighbors::new(config.skin.unwrap_or(-1.0)),
            drives: Vec::new(),
            pending_motion: Motion::UNKNOWN,
            domain: [0.0; 4],
            built: false,
            start_speed: None,
            energy: None,
            hook: None,
            multibody: Default::default(),
        }
    }

    /// Adds a free grain of mass `mass` (inertia m r^2 / 2 of a disk). Grains must be added
    /// before bodies.
    pub fn add_grain(&mut self, g: Grain) {
        assert!(self.bodies.is_empty(), "grains must be added before bodies");
        let inertia = 0.5 * g.mass * g.radius * g.radius;
        self.grains.push(
            g.pos,
            g.vel,
            g.omega,
            g.radius,
            g.mass,
            1.0 / g.mass,
            1.0 / inertia,
            ElementClass::Grain,
        );
    }

    /// Adds an analytic wall.
    pub fn add_wall(&mut self, w: Wall) {
        self.walls.push(w);
    }

    /// Adds a rigid body; its circles become elements.
    pub fn add_body(&mut self, mut b: Body) -> BodyId {
        b.first_element = self.grains.len();
        let kinematic = b.is_kinematic();
        let im = if kinematic { 0.0 } else { 1.0 / b.mass };
        for k in 0..b.circles.len() {
            let p = b.circle_world(k);
            self.grains.push(
                p,
                [0.0; 2],
                0.0,
                b.circles[k].radius,
                b.mass,
                im,
                0.0,
                b.class,
            );
        }
        self.bodies.push(b);
        self.place_body_circles();
        BodyId(self.bodies.len() - 1)
    }

    /// The set points of every drive, in registration order ([`Drive::set_points`]).
    /// Then the names of the motorised joints ([`World::set_motor_target`]).
    pub fn set_points(&self) -> Vec<&'static str> {
        let drives = self.drives.iter().flat_map(|d| d.set_points());
        drives.chain(self.joint_set_points()).collect()
    }

    /// Each set point of [`World::set_points`] with its value now (NaN where its drive does
    /// not tell).
    pub fn set_point_values(&self) -> Vec<(&'static str, f64)> {
        let mut seen = Vec::new();
        for d in &self.drives {
            for name in d.set_points() {
                if !seen.iter().any(|(n, _)| *n == name) {
                    seen.push((name, d.set_point_value(name).unwrap_or(f64::NAN)));
                }
            }
        }
        for name in self.joint_set_points() {
            if !seen.iter().any(|(n, _)| *n == name) {
                seen.push((name, self.joint_point_value(name).unwrap_or(f64::NAN)));
            }
        }
        seen
    }

    /// Changes set point `name` of the first drive that has it (else the motor target of the
    /// motorised joint of that name), from the next step on.
    pub fn set_point(&mut self, name: &str, value: f64) -> Result<(), String> {
        if !self.drives.iter().any(|d| d.set_points().contains(&name)) {
            if let Some(done) = self.set_joint_point(name, value) {
                return done;
            }
        }
        match self
            .drives
            .iter_mut()
            .find(|d| d.set_points().contains(&name))
        {
            Some(d) => d.set_point(name, value),
            None => {
                let all = self.set_points();
                Err(if all.is_empty() {
                    format!("set point `{name}`: no drive of this run takes set points now")
                } else {
                    format!("set point `{name}`: not one of {}", all.join(", "))
                })
            }
        }
    }

    /// Registers a drive, applied every step in registration order.
    pub fn add_drive(&mut self, d: Box<dyn Drive>) {
        self.drives.push(d);
    }

    /// Mass and (smallest) radius of every element that moves under forces: the free grains
    /// and the bodies that are not kinematic. They bound the time step.
    fn moving_masses(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let g = &self.grains;
        let grains = (0..g.n_free).map(|i| (g.mass[i], g.radius[i]));
        let bodies = self.bodies.iter().filter(|b| !b.is_kinematic()).map(|b| {
            let rmin = b
                .circles
                .iter()
                .map(|c| c.radius)
                .fold(f64::INFINITY, f64::min);
            (b.mass, rmin)
        });
        grains.chain(bodies)
    }

    /// Critical time step of seed Eq. 2.37: min over grains, and over bodies that move under
    /// forces, of sqrt(m_i / K_n) \[s\]. It ignores damping and the number of contacts; the
    /// stability limit is [`World::stable_dt`].
    pub fn critical_dt(&self) -> f64 {
        let model = &self.material.model;
        self.moving_masses()
            .map(|(m, r)| (m / model.stiffness_for_dt(0.5 * r)).sqrt())
            .fold(f64::INFINITY, f64::min)
    }

    /// Largest stable time step: min over grains, and over bodies that move under forces, of
    /// the damped dense-packing estimate of [`crate::contact::stability`] \[s\].
    pub fn stable_dt(&self) -> f64 {
        let model = &self.material.model;
        self.moving_masses()
            .map(|(m, r)| model.stable_dt(m, r))
            .fold(f64::INFINITY, f64::min)
    }

    /// The radius splitting small from large grains in the pair types (infinite: no size
    /// classes), from the material's per-pair table and the free grains' radii \[m\].
    pub(crate) fn size_split(&self) -> f64 {
        let radii = &self.grains.radius[..self.grains.n_free];
        self.material
            .pairs
            .map_or(f64::INFINITY, |p| p.split_radius(radii))
    }

    /// Number of free grains.
    pub fn grain_count(&self) -> usize {
        self.grains.n_free
    }

    fn prepare(&mut self) {
        if self.built {
            return;
        }
        if self.neighbors.skin < 0.0 {
            let rmin = self
                .grains
                .radius
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min);
            self.neighbors.skin = if rmin.is_finite() { 0.5 * rmin } else { 1e-3 };
        }
        let (mut x0, mut y0, mut x1, mut y1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        let g = &self.grains;
        let pts = (0..g.len()).map(|k| [g.x[k], g.y[k]]);
        let wall_pts = self.walls.iter().flat_map(|w| [w.a, w.b]);
        for p in pts.chain(wall_pts) {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(p[1]);
            y1 = y1.max(p[1]);
        }
        self.neighbors.size_split = self.size_split();
        let span = (x1 - x0).max(y1 - y0).max(0.1);
        self.domain = [
            x0 - 2.0 * span,
            x1 + 2.0 * span,
            y0 - 2.0 * span,
            y1 + 2.0 * span,
        ];
        self.built = true;
        self.start_speed = crate::diagnose::fastest(self, 0..self.grains.len())
            .map(|(v, k)| (v, crate::diagnose::element_name(self, k)));
        // Forces of the initial state (Verlet's first half kick, Gear's first acceleration) at dt = 0, so contact history does not advance.
        let dt = std::mem::replace(&mut self.dt, 0.0);
        self.compute_forces();
        self.dt = dt;
    }

    fn fail(&self, grain_index: Option<usize>, what: String) -> SimError {
        let stable_dt = self.stable_dt();
        // Above the stable step dt is the suspect; within it, the state may name the cause.
        let cause = if self.dt <= stable_dt {
            crate::diagnose::likely_cause(self)
        } else {
            None
        };
        SimError {
            step: self.steps,
            time: self.time,
            grain: grain_index.map(|k| self.grains.id.get(k).copied().unwrap_or(k as u32)),
            what,
            dt: self.dt,
            stable_dt,
            // Gear's predictor-corrector needs far smaller steps with damped contacts.
            suggested_dt: match self.integrator {
                Integrator::Gear(_) => 0.02 * self.critical_dt(),
                _ => 0.5 * stable_dt,
            }
            .min(stable_dt),
            cause,
        }
    }

    /// Advances the world by one time step.
    pub fn step(&mut self) -> Result<(), SimError> {
        if self.hook.is_some() {
            self.call_hook(true)?;
        }
        self.prepare();
        let dt = self.dt;
        // Symplectic Euler moves grains only after the forces: it is fused into the force
        // stage, which then also measures how far grains moved for the next neighbour check.
        let fused = self.integrator.fused();
        self.integrator
            .pre_force(&mut self.grains, self.gravity, dt);
        if !fused {
            let grains = self.neighbors.motion(&self.grains).0;
            self.pending_motion = self.pending_motion.merge(grains);
        }
        self.update_neighbors()?;
        if self.energy.is_some() {
            self.energy_before_forces();
        }
        let moved = self.forces(fused);
        for d in self.drives.iter_mut() {
            d.apply(self.time, dt, &mut self.bodies);
        }
        if let Some(h) = self.hook.as_mut() {
            h.after_drives(&mut self.bodies);
        }
        if !fused {
            self.integrator
                .post_force(&mut self.grains, self.gravity, dt);
        }
        let t_end = self.time + dt;
        for (k, b) in self.bodies.iter_mut().enumerate() {
            if !self.multibody.moves(k) {
                b.advance(t_end, dt, self.gravity);
            }
        }
        if let Err(what) = self.multibody.step(&mut self.bodies, self.gravity, dt) {
            return Err(self.fail(None, what));
        }
        let body_moved = self.place_body_circles();
        // Without fusion the grains' displacement is measured at the start of the next step.
        self.pending_motion = if fused {
            moved.merge(body_moved)
        } else {
            body_moved
        };
        self.steps += 1;
        self.time = self.steps as f64 * dt;
        self.apply_events();
        if self.energy.is_some() {
            self.energy_after_step();
        }
        if self.hook.is_some() {
            self.call_hook(false)?;
        }
        Ok(())
    }

    /// Builds the neighbour lists now if they are due (the next step would build them
    /// otherwise), so that a benchmark times the steps alone, as LAMMPS's loop time leaves
    /// out its setup.
    pub fn build_neighbors(&mut self) -> Result<(), SimError> {
        self.prepare();
        self.update_neighbors()
    }

    /// Runs `n` steps.
    pub fn run(&mut self, n: u64) -> Result<(), SimError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// Rebuilds the neighbour lists when the motion since the last build could have made a
    /// contact they miss (`Motion::needs_rebuild`); stops the run when a position is not
    /// finite or a grain left the domain.
    fn update_neighbors(&mut self) -> Result<(), SimError> {
        let motion = self.pending_motion;
        if !motion.is_finite() {
            let (_, bad) = self.neighbors.motion(&self.grains);
            return Err(self.fail(
                bad,
                "a grain position became NaN (the system is unstable)".into(),
            ));
        }
        if !motion.needs_rebuild(self.neighbors.skin) {
            return Ok(());
        }
        let g = &self.grains;
        if let Some(k) = crate::neighbor::first_outside(g, self.domain) {
            let what = format!(
                "grain left the domain far beyond its walls (at x = {:.4e}, y = {:.4e} m, {})",
                g.x[k],
                g.y[k],
                self.side_left([g.x[k], g.y[k]])
            );
            return Err(self.fail(Some(k), what));
        }
        if let Some(order) = self.neighbors.rebuild(&mut self.grains, &self.walls) {
            self.integrator.permute(&order);
        }
        self.pending_motion = Motion::NONE;
        Ok(())
    }

    /// Where `p`, outside the domain, left it: below, above, left or right of the extent of
    /// the initial elements and walls (the farthest side).
    fn side_left(&self, p: [f64; 2]) -> &'static str {
        let [x0, x1, y0, y1] = self.domain;
        [
            (y0 - p[1], "below the walls and grains"),
            (p[1] - y1, "above the walls and grains"),
            (x0 - p[0], "left of the walls and grains"),
            (p[0] - x1, "right of the walls and grains"),
        ]
        .into_iter()
        .filter(|(d, _)| !d.is_nan())
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map_or("", |s| s.1)
    }

    /// Contact forces on every element and body (the force stage), without moving anything.
    pub fn compute_forces(&mut self) {
        self.prepare();
        if self.neighbors.pairs.slot_start.len() != self.grains.len() + 1 {
            if let Some(order) = self.neighbors.rebuild(&mut self.grains, &self.walls) {
                self.integrator.permute(&order);
            }
        }
        self.forces(false);
    }

    /// The force stage; with `integrate` the free grains also take their symplectic Euler
    /// step. Returns how far the free grains moved since the last build.
    fn forces(&mut self, integrate: bool) -> Motion {
        let roll = self.material.rolling_enabled();
        let model = self.material.model;
        model.visit(Forces {
            world: self,
            roll,
            integrate,
        })
    }

    /// Picks the kernel specialised for the per-pair table, rolling on/off and damping kind,
    /// so that unused terms cost nothing in the hot loop.
    fn forces_for_law<L: ContactLaw>(&mut self, law: L, roll: bool, integrate: bool) -> Motion {
        let rel = self.material.relative_damping();
        match self.material.pairs {
            None => {
                let one = OneLaw {
                    law,
                    friction: self.material.friction,
                    rolling: self.material.rolling,
                };
                self.forces_flags(&one, roll, rel, integrate)
            }
            Some(pairs) => self.forces_flags(&PairTable::new(law, &pairs), roll, rel, integrate),
        }
    }

    fn forces_flags<L: ContactLaw, C: PairCoefficients<L>>(
        &mut self,
        coef: &C,
        roll: bool,
        rel: bool,
        integrate: bool,
    ) -> Motion {
        match (roll, rel) {
            (false, false) => self.forces_with::<L, C, false, false>(coef, integrate),
            (false, true) => self.forces_with::<L, C, false, true>(coef, integrate),
            (true, false) => self.forces_with::<L, C, true, false>(coef, integrate),
            (true, true) => self.forces_with::<L, C, true, true>(coef, integrate),
        }
    }

    fn forces_with<L: ContactLaw, C: PairCoefficients<L>, const ROLL: bool, const REL: bool>(
        &mut self,
        coef: &C,
        integrate: bool,
    ) -> Motion {
        let dt = self.dt;
        let nb = &mut self.neighbors;
        kernel::pair_forces::<L, C, ROLL, REL>(
            coef,
            dt,
            &self.grains,
            &mut nb.packed,
            &mut nb.pairs,
        );
        let adv = kernel::Advance {
            integrate,
            gravity: self.gravity,
        };
        let moved = kernel::reduce_and_advance::<L, C, ROLL, REL>(
            coef,
            dt,
            &mut self.grains,
            &nb.pairs,
            &mut nb.walls,
            &self.walls,
            (&nb.x_ref, &nb.y_ref),
            adv,
        );
        // Wall loads: a short serial sum in contact order (deterministic).
        for w in self.walls.iter_mut() {
            w.load = [0.0; 2];
        }
        let wc = &nb.walls;
        for k in 0..wc.grain.len() {
            let w = &mut self.walls[wc.wall[k] as usize];
            w.load[0] -= wc.fx[k];
            w.load[1] -= wc.fy[k];
        }
        self.sum_body_forces();
        moved
    }

    /// Sums circle forces onto their bodies (Eq. 3.1-3.3), torques about the centre of mass.
    fn sum_body_forces(&mut self) {
        let g = &self.grains;
        for b in self.bodies.iter_mut() {
            let (mut fx, mut fy, mut tq) = (0.0, 0.0, 0.0);
            for e in b.elements() {
                let (rx, ry) = (g.x[e] - b.pos[0], g.y[e] - b.pos[1]);
                fx += g.fx[e];
                fy += g.fy[e];
                tq += rx * g.fy[e] - ry * g.fx[e] + g.torque[e];
            }
            b.contact_force = [fx, fy];
            b.contact_torque = tq;
        }
    }

    /// Places every body's circles from its pose and gives them the body's rigid velocity;
    /// returns how far the circles moved since the last neighbour build.
    pub(crate) fn place_body_circles(&mut self) -> Motion {
        let g = &mut self.grains;
        let nb = &self.neighbors;
        let mut moved = Motion::NONE;
        for b in &self.bodies {
            for (p, e) in b.circles_world().zip(b.elements()) {
                let (rx, ry) = (p[0] - b.pos[0], p[1] - b.pos[1]);
                g.x[e] = p[0];
                g.y[e] = p[1];
                g.vx[e] = b.vel[0] - b.omega * ry;
                g.vy[e] = b.vel[1] + b.omega * rx;
                g.omega[e] = b.omega;
                if let (Some(xr), Some(yr)) = (nb.x_ref.get(e), nb.y_ref.get(e)) {
                    moved.add(p[0] - xr, p[1] - yr);
                } else {
                    moved = Motion::UNKNOWN;
                }
            }
        }
        moved
    }

    fn apply_events(&mut self) {
        let t = self.time + 1e-12;
        for w in self.walls.iter_mut() {
            if w.active && w.remove_at.is_some_and(|r| t >= r) {
                w.active = false;
                // Its contacts must leave the list: force a rebuild.
                self.pending_motion = Motion::UNKNOWN;
            }
        }
    }

    /// Contacts currently carrying force: grain pairs (including grain-body circle pairs)
    /// plus grain-wall contacts.
    pub fn contact_count(&self) -> usize {
        self.pair_contact_count() + self.wall_contact_count()
    }

    /// Element pairs carrying force (grain-grain, grain-wall circle, grain-body circle).
    pub fn pair_contact_count(&self) -> usize {
        let p = &self.neighbors.pairs;
        p.force
            .iter()
            .filter(|f| f[0] != 0.0 || f[1] != 0.0)
            .count()
    }

    /// Contacts with analytic walls carrying force.
    pub fn wall_contact_count(&self) -> usize {
        self.neighbors
            .walls
            .normal
            .iter()
            .filter(|&&f| f > 0.0)
            .count()
    }

    /// Largest magnitude of a single contact force (normal and tangential) \[N\].
    pub fn max_contact_force(&self) -> f64 {
        let p = &self.neighbors.pairs;
        let pair_max = p
            .force
            .iter()
            .map(|f| f[0] * f[0] + f[1] * f[1])
            .fold(0.0f64, f64::max)
            .sqrt();
        let wall_max = self
            .neighbors
            .walls
            .normal
            .iter()
            .cloned()
            .fold(0.0f64, f64::max);
        pair_max.max(wall_max)
    }

    /// Per free grain, the magnitude of the resultant of its contact forces \[N\], by index.
    pub fn contact_force_magnitudes(&self) -> Vec<f64> {
        let g = &self.grains;
        (0..g.n_free)
            .map(|i| (g.fx[i] * g.fx[i] + g.fy[i] * g.fy[i]).sqrt())
            .collect()
    }
}

/// The force stage with the world's law as a type (the kernel is compiled once per law).
struct Forces<'w> {
    world: &'w mut World,
    roll: bool,
    integrate: bool,
}

impl LawVisitor for Forces<'_> {
    type Output = Motion;
    fn visit<L: ContactLaw>(self, law: L) -> Motion {
        self.world.forces_for_law(law, self.roll, self.integrate)
    }
}
