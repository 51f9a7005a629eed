//! Energy budget (opt-in, [`World::track_energy`]): where the work done on the grains goes.
//!
//! The system is the free grains, the free degrees of freedom of the bodies and the contact
//! springs, in the gravity field. Its energy changes by the work of prescribed body motion
//! (`work_drives`), of applied loads (`work_loads`) and of joint motors (`work_motors`: the
//! effort times the joint speed, integrated with the multibody step's own RK4 weights), and
//! is lost to the joints' viscous damping and limits (booked with the dashpots), to the
//! contact dashpots (seed Eq. 2.6-2.11), to Coulomb sliding and rolling slip (the work lost
//! when a spring is capped, Eq. 2.8 and 2.13) and to springs discarded when a contact opens.
//!
//! Why it can close: symplectic Euler changes a grain's kinetic energy over a step by exactly
//! F . (v_n + v_n+1)/2 dt, so every contact's power is taken with the mid-step velocities and
//! split into its elastic and dashpot parts. The elastic energy is a state function (normal
//! spring integral, 1/2 K_t xi^2, 1/2 K_r th^2); what remains is the integrator's own error,
//! which shrinks with dt. With the other integrators the mid-step rule is not exact, so their
//! residual also carries an O(dt) accounting error.
//!
//! Cost: nothing when off (two `Option` checks per step). When on, one serial pass per step
//! over the contacts, in index order (so the sums do not depend on the thread count); it only
//! reads the state, so positions and forces are bit-identical with tracking on or off.

use crate::bodies::{Body, Dof};
use crate::contact::pairs::{pair_type, PairCoefficients, PairMaterials, PairTable, GRAIN_WALL};
use crate::contact::{ContactKinematics, ContactLaw, LawVisitor, Rolling};
use crate::grains::{ElementClass, Grains};
use crate::neighbor::{PairList, WallContacts};
use crate::team;
use crate::walls::Wall;
use crate::world::World;

/// The energies of a world \[J\]. State terms are of the present state; the cumulative terms
/// count from the moment tracking was switched on (NaN when it is off).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyBudget {
    /// Translational kinetic energy of the free grains and free body degrees of freedom \[J\].
    pub kinetic: f64,
    /// Rotational kinetic energy of the free grains and free body rotations \[J\].
    pub rotational: f64,
    /// Potential energy in gravity, -m g . x (relative to the origin, y = 0) \[J\].
    pub gravitational: f64,
    /// Energy stored in the contacts' normal, tangential and rolling springs \[J\].
    pub elastic: f64,
    /// Lost to the normal, tangential and rolling dashpots since tracking started \[J\].
    pub dissipated_damping: f64,
    /// Lost to Coulomb sliding, rolling slip and springs discarded at separation, plus what
    /// Hertz-Mindlin's overlap-dependent K_t adds to or takes from a held spring \[J\].
    pub dissipated_friction: f64,
    /// Work done on the system by prescribed body motion (and by walls that vanish) \[J\].
    pub work_drives: f64,
    /// Work done by applied forces and torques on free body degrees of freedom \[J\].
    pub work_loads: f64,
    /// Work done by joint motors on their joint coordinates (torque x relative angular speed,
    /// force x sliding speed) \[J\].
    pub work_motors: f64,
}

impl EnergyBudget {
    /// Kinetic + rotational + gravitational + elastic \[J\].
    pub fn mechanical(&self) -> f64 {
        self.kinetic + self.rotational + self.gravitational + self.elastic
    }

    /// Dissipated by dashpots and friction \[J\].
    pub fn dissipated(&self) -> f64 {
        self.dissipated_damping + self.dissipated_friction
    }

    /// Work done on the system \[J\].
    pub fn input(&self) -> f64 {
        self.work_drives + self.work_loads + self.work_motors
    }
}

/// Per-step state of the energy accounting.
#[derive(Clone, Debug, Default)]
pub(crate) struct Tracker {
    // Element state before the force stage of the step.
    x: Vec<f64>,
    y: Vec<f64>,
    vx: Vec<f64>,
    vy: Vec<f64>,
    omega: Vec<f64>,
    // Contact history before the force stage.
    spring_t: Vec<f64>,
    spring_r: Vec<f64>,
    wall_spring_t: Vec<f64>,
    wall_spring_r: Vec<f64>,
    wall_active: Vec<bool>,
    // Bodies before they were advanced: position, velocity, angular velocity.
    bodies: Vec<([f64; 2], [f64; 2], f64)>,
    /// Elastic energy at the end of the last step; `None`: not stepped since tracking began.
    elastic: Option<f64>,
    damping: f64,
    friction: f64,
    drives: f64,
    loads: f64,
    motors: f64,
    /// Contacts whose recomputed force differed from the kernel's (must stay 0).
    pub(crate) mismatched: u64,
}

impl Tracker {
    /// Writes every field (state files): the cumulative terms and the snapshot of the step.
    pub(crate) fn save_state(&self, w: &mut crate::state::StateWriter) {
        for v in [
            &self.x,
            &self.y,
            &self.vx,
            &self.vy,
            &self.omega,
            &self.spring_t,
            &self.spring_r,
            &self.wall_spring_t,
            &self.wall_spring_r,
        ] {
            w.f64s(v);
        }
        w.bytes(
            &self
                .wall_active
                .iter()
                .map(|&a| a as u8)
                .collect::<Vec<u8>>(),
        );
        w.usize(self.bodies.len());
        for (p, v, o) in &self.bodies {
            w.f64n(p);
            w.f64n(v);
            w.f64(*o);
        }
        w.opt_f64(self.elastic);
        w.f64n(&[self.damping, self.friction, self.drives, self.loads]);
        w.u64(self.mismatched);
        w.tag(MOTOR_WORK);
        w.f64(self.motors);
    }

    /// Reads what [`Tracker::save_state`] wrote.
    pub(crate) fn load_state(
        &mut self,
        r: &mut crate::state::StateReader,
    ) -> Result<(), crate::state::StateError> {
        for v in [
            &mut self.x,
            &mut self.y,
            &mut self.vx,
            &mut self.vy,
            &mut self.omega,
            &mut self.spring_t,
            &mut self.spring_r,
            &mut self.wall_spring_t,
            &mut self.wall_spring_r,
        ] {
            *v = r.f64s()?;
        }
        self.wall_active = r.bytes()?.iter().map(|&a| a != 0).collect();
        let n = r.usize()?;
        self.bodies = (0..n)
            .map(|_| Ok((r.f64n()?, r.f64n()?, r.f64()?)))
            .collect::<Result<_, crate::state::StateError>>()?;
        self.elastic = r.opt_f64()?;
        [self.damping, self.friction, self.drives, self.loads] = r.f64n()?;
        self.mismatched = r.u64()?;
        // State format 3 has no motor work: its worlds had no motors doing work on the books.
        self.motors = 0.0;
        if r.clone().tag(MOTOR_WORK).is_ok() {
            r.tag(MOTOR_WORK)?;
            self.motors = r.f64()?;
        }
        Ok(())
    }
}

/// Tag of the tracker's motor work in state files (format 4 on).
const MOTOR_WORK: &str = "motor work";

/// One contact's force split the way the budget needs it, computed exactly as
/// [`crate::contact::contact_force`] does.
struct Split {
    /// Normal force and its elastic part [N].
    fn_: f64,
    f_el: f64,
    /// Tangential force on i along t_hat [N].
    ft: f64,
    kt: f64,
    xi_old: f64,
    xi_new: f64,
    sliding: bool,
    /// Rolling moment on i, stiffness, angles, slip.
    m_roll: f64,
    kr: f64,
    th_old: f64,
    th_new: f64,
    roll_sliding: bool,
    /// Lever fraction of the tangential force.
    arm: f64,
}

impl Split {
    fn force(&self, n: [f64; 2]) -> [f64; 2] {
        [
            self.fn_ * n[0] - self.ft * n[1],
            self.fn_ * n[1] + self.ft * n[0],
        ]
    }
}

#[inline]
fn split<L: ContactLaw, const ROLL: bool, const REL: bool>(
    law: &L,
    rolling: &Rolling,
    k: &ContactKinematics,
    dt: f64,
    xi_old: f64,
    th_old: f64,
) -> Split {
    let [nx, ny] = k.n_hat;
    let vn = k.dv[0] * nx + k.dv[1] * ny;
    let arm = 1.0 - k.overlap / (k.r_i + k.r_j);
    let vt = -k.dv[0] * ny + k.dv[1] * nx - k.spin * arm;
    let nr = law.normal::<REL>(k.overlap, vn, k.meff, k.reff);
    let f_el = law.normal::<REL>(k.overlap, 0.0, k.meff, k.reff).force;
    let fn_ = nr.force;
    let xi = xi_old + vt * dt;
    let trial = -(nr.kt * xi + nr.ct * vt);
    let cap = k.mu * fn_;
    let sliding = trial.abs() > cap;
    let capped = if trial >= 0.0 { cap } else { -cap };
    let ft = if sliding { capped } else { trial };
    let inv_kt = if nr.kt > 0.0 { 1.0 / nr.kt } else { 0.0 };
    let xi_new = if sliding {
        -(ft + nr.ct * vt) * inv_kt
    } else {
        xi
    };
    let (mut m_roll, mut kr, mut th_new, mut roll_sliding) = (0.0, 0.0, 0.0, false);
    if ROLL {
        kr = rolling.kr_coef * k.reff * k.reff;
        let th = th_old + k.roll_rate * dt;
        let trial = -(kr * th + rolling.cr * k.roll_rate);
        let cap = rolling.mu_r * k.reff * fn_;
        roll_sliding = trial.abs() > cap;
        let mut th_check = th_old;
        m_roll = rolling.moment(k.roll_rate, k.reff, fn_, dt, &mut th_check);
        th_new = th_check;
    }
    Split {
        fn_,
        f_el,
        ft,
        kt: nr.kt,
        xi_old,
        xi_new,
        sliding,
        m_roll,
        kr,
        th_old,
        th_new,
        roll_sliding,
        arm,
    }
}

/// Where one contact's energy went over a step.
#[derive(Default)]
struct Flow {
    damping: f64,
    friction: f64,
}

/// Energy flows of a contact over the step, given the mid-step normal, sliding and rolling
/// velocities: the power of each force part times dt.
fn flow(s: &Split, rolling: &Rolling, vn_mid: f64, vt_mid: f64, vr_mid: f64, dt: f64) -> Flow {
    // Normal dashpot: the applied force minus its elastic part (the no-tension clamp included).
    let mut damping = -(s.fn_ - s.f_el) * vn_mid * dt;
    let mut friction = 0.0;
    // Tangential, sticking: ft = -K_t xi - C_t vt, the dashpot part dissipates. Sliding: the
    // force is the Coulomb cap and all the element takes in but does not store in its (reset)
    // spring is lost to sliding.
    if s.sliding {
        let stored = 0.5 * s.kt * (s.xi_new * s.xi_new - s.xi_old * s.xi_old);
        friction += -s.ft * vt_mid * dt - stored;
    } else {
        damping -= (s.ft + s.kt * s.xi_new) * vt_mid * dt;
    }
    if rolling.enabled() {
        if s.roll_sliding {
            let stored = 0.5 * s.kr * (s.th_new * s.th_new - s.th_old * s.th_old);
            friction += -s.m_roll * vr_mid * dt - stored;
        } else {
            damping -= (s.m_roll + s.kr * s.th_new) * vr_mid * dt;
        }
    }
    Flow { damping, friction }
}

impl World {
    /// Switches the energy budget on (from now: the cumulative terms start at zero) or off.
    /// Off costs nothing; on adds one serial pass over the contacts per step.
    pub fn track_energy(&mut self, on: bool) {
        self.energy = if on { Some(Box::default()) } else { None };
    }

    /// Whether the energy budget is tracked.
    pub fn tracking_energy(&self) -> bool {
        self.energy.is_some()
    }

    /// The energy budget of the present state. The cumulative terms are NaN unless tracking
    /// is on ([`World::track_energy`]).
    pub fn energy(&self) -> EnergyBudget {
        let g = &self.grains;
        let grav = self.gravity;
        let (mut kinetic, mut rotational, mut gravitational) = (0.0, 0.0, 0.0);
        for i in 0..g.n_free {
            kinetic += 0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]);
            rotational += 0.5 * g.omega[i] * g.omega[i] / g.inv_inertia[i];
            gravitational -= g.mass[i] * (grav[0] * g.x[i] + grav[1] * g.y[i]);
        }
        for b in &self.bodies {
            let (k, r, p) = body_energy(b, grav);
            kinetic += k;
            rotational += r;
            gravitational += p;
        }
        let nan = f64::NAN;
        let t = self.energy.as_deref();
        EnergyBudget {
            kinetic,
            rotational,
            gravitational,
            elastic: t
                .and_then(|t| t.elastic)
                .unwrap_or_else(|| self.elastic_now()),
            dissipated_damping: t.map_or(nan, |t| t.damping),
            dissipated_friction: t.map_or(nan, |t| t.friction),
            work_drives: t.map_or(nan, |t| t.drives),
            work_loads: t.map_or(nan, |t| t.loads),
            work_motors: t.map_or(nan, |t| t.motors),
        }
    }

    /// Books a change of state made by hand between steps (a launch: a velocity set, gravity
    /// switched on for a body) as work done by drives, so that the budget still closes.
    /// `before` is [`World::energy`] taken just before the change. Does nothing when
    /// tracking is off.
    pub fn book_work_done_by_hand(&mut self, before: &EnergyBudget) {
        if self.energy.is_none() {
            return;
        }
        let after = self.energy();
        let moved = |b: &EnergyBudget| b.kinetic + b.rotational + b.gravitational;
        if let Some(t) = self.energy.as_deref_mut() {
            t.drives += moved(&after) - moved(before);
        }
    }

    /// Contacts whose force the energy pass recomputed differently from the kernel (a check
    /// that the split describes the forces actually applied; 0 unless something is wrong).
    pub fn energy_mismatches(&self) -> u64 {
        self.energy.as_ref().map_or(0, |t| t.mismatched)
    }

    /// Elastic energy of the present contacts, from their overlaps and springs.
    fn elastic_now(&self) -> f64 {
        self.material.model.visit(ElasticNow(self))
    }

    /// The law, friction and rolling resistance of each pair type, with the world's law as
    /// the type `L` (the single law for every type when the material has no per-pair table).
    fn pair_table<L: ContactLaw>(&self, law: L) -> PairTable<L> {
        let m = &self.material;
        let pairs = m
            .pairs
            .unwrap_or_else(|| PairMaterials::uniform(m.model, m.friction, m.rolling));
        PairTable::new(law, &pairs)
    }

    fn elastic_now_with<L: ContactLaw>(&self, table: &PairTable<L>) -> f64 {
        let g = &self.grains;
        let p = &self.neighbors.pairs;
        if p.slot_start.len() != g.len() + 1 {
            return self.elastic_unlisted(table);
        }
        let mut e = 0.0;
        for k in 0..p.i.len().min(p.spring_t.len()) {
            let (i, j) = (p.i[k] as usize, p.j[k] as usize);
            let (dx, dy) = (g.x[i] - g.x[j], g.y[i] - g.y[j]);
            let rsum = g.radius[i] + g.radius[j];
            let d = rsum - (dx * dx + dy * dy).sqrt();
            if d > 0.0 {
                let reff = g.radius[i] * g.radius[j] / rsum;
                let th = p.spring_r.get(k).copied().unwrap_or(0.0);
                let (law, roll) = (table.law(p.kind[k]), table.rolling(p.kind[k]));
                e += spring_energy(&law, &roll, d, reff, p.spring_t[k], th);
            }
        }
        let wc = &self.neighbors.walls;
        let (law, roll) = (table.law(GRAIN_WALL), table.rolling(GRAIN_WALL));
        for k in 0..wc.grain.len() {
            let (e_i, w) = (wc.grain[k] as usize, &self.walls[wc.wall[k] as usize]);
            let r = g.radius[e_i];
            let d = r - w.distance([g.x[e_i], g.y[e_i]]);
            if w.active && d > 0.0 {
                e += spring_energy(&law, &roll, d, r, wc.spring_t[k], wc.spring_r[k]);
            }
        }
        e
    }

    /// Before the first step there are no neighbour lists (nor springs): the normal energy of
    /// every overlap, element by element (once, O(n^2)), so that a budget started on
    /// overlapping grains starts from their energy.
    fn elastic_unlisted<L: ContactLaw>(&self, table: &PairTable<L>) -> f64 {
        let g = &self.grains;
        let split = self.size_split();
        let wall_law = table.law(GRAIN_WALL);
        let mut e = 0.0;
        // The pairs the neighbour search lists (neighbor.rs): anything with a grain, and a
        // moving body's circles with wall circles; walls touch grains and moving bodies.
        let moving = |k: usize| g.class[k] == ElementClass::Body && g.inv_mass[k] > 0.0;
        let wall = |k: usize| g.class[k] == ElementClass::Wall;
        for i in 0..g.len() {
            for j in i + 1..g.len() {
                let grain = g.class[i] == ElementClass::Grain || g.class[j] == ElementClass::Grain;
                if !(grain || (moving(i) && wall(j)) || (wall(i) && moving(j))) {
                    continue;
                }
                let (dx, dy) = (g.x[i] - g.x[j], g.y[i] - g.y[j]);
                let rsum = g.radius[i] + g.radius[j];
                let d = rsum - (dx * dx + dy * dy).sqrt();
                let kind = pair_type(g.class[i], g.radius[i], g.class[j], g.radius[j], split);
                e += table
                    .law(kind)
                    .elastic_energy(d, g.radius[i] * g.radius[j] / rsum);
            }
            if i < g.n_free || moving(i) {
                for w in self.walls.iter().filter(|w| w.active) {
                    let d = g.radius[i] - w.distance([g.x[i], g.y[i]]);
                    e += wall_law.elastic_energy(d, g.radius[i]);
                }
            }
        }
        e
    }

    /// Keeps the state the force stage starts from (called by `step` before the forces).
    pub(crate) fn energy_before_forces(&mut self) {
        let Some(mut t) = self.energy.take() else {
            return;
        };
        let g = &self.grains;
        let copy = |dst: &mut Vec<f64>, src: &[f64]| {
            dst.clear();
            dst.extend_from_slice(src);
        };
        copy(&mut t.x, &g.x);
        copy(&mut t.y, &g.y);
        copy(&mut t.vx, &g.vx);
        copy(&mut t.vy, &g.vy);
        copy(&mut t.omega, &g.omega);
        let p = &self.neighbors.pairs;
        copy(&mut t.spring_t, &p.spring_t);
        copy(&mut t.spring_r, &p.spring_r);
        let wc = &self.neighbors.walls;
        copy(&mut t.wall_spring_t, &wc.spring_t);
        copy(&mut t.wall_spring_r, &wc.spring_r);
        t.wall_active.clear();
        t.wall_active.extend(self.walls.iter().map(|w| w.active));
        t.bodies.clear();
        t.bodies
            .extend(self.bodies.iter().map(|b| (b.pos, b.vel, b.omega)));
        if t.elastic.is_none() {
            t.elastic = Some(self.elastic_now());
        }
        self.energy = Some(t);
    }

    /// Books the step just taken (called by `step` at its end).
    pub(crate) fn energy_after_step(&mut self) {
        let Some(mut t) = self.energy.take() else {
            return;
        };
        self.material.model.visit(Account(self, &mut t));
        self.energy = Some(t);
    }

    /// Books the step with the kernel's specialisation (rolling on/off, damping kind).
    fn account_law<L: ContactLaw>(&self, t: &mut Tracker, law: L) {
        let table = self.pair_table(law);
        let roll = self.material.rolling_enabled();
        match (roll, self.material.relative_damping()) {
            (false, false) => self.account::<L, false, false>(t, &table),
            (false, true) => self.account::<L, false, true>(t, &table),
            (true, false) => self.account::<L, true, false>(t, &table),
            (true, true) => self.account::<L, true, true>(t, &table),
        }
    }

    fn account<L: ContactLaw, const ROLL: bool, const REL: bool>(
        &self,
        t: &mut Tracker,
        table: &PairTable<L>,
    ) {
        let pass = Pass {
            g: &self.grains,
            t,
            dt: self.dt,
        };
        let (pairs, wc, walls) = (
            &self.neighbors.pairs,
            &self.neighbors.walls,
            &self.walls[..],
        );
        // Fixed chunks, their sums added in chunk order: the same bits for any thread count.
        let chunks = |n: usize| -> Vec<std::ops::Range<usize>> {
            (0..n.div_ceil(PASS_CHUNK))
                .map(|c| c * PASS_CHUNK..((c + 1) * PASS_CHUNK).min(n))
                .collect()
        };
        let total = |parts: Vec<Part>| parts.into_iter().fold(Part::default(), Part::add);
        let a = total(team::map_items(chunks(pairs.i.len()), |r| {
            pass.pairs::<L, ROLL, REL>(table, pairs, r)
        }));
        let b = total(team::map_items(chunks(wc.grain.len()), |r| {
            pass.walls::<L, ROLL, REL>(table, wc, walls, r)
        }));
        let (drives, loads) = self.account_bodies(t);
        let [motors, passive] = self.joint_work();
        let sum = a.add(b);
        t.damping += sum.damping - passive;
        t.motors += motors;
        t.friction += sum.lost;
        t.drives += sum.drives + drives;
        t.loads += loads;
        t.elastic = Some(sum.elastic);
        t.mismatched += sum.mismatched;
    }

    /// Work of applied loads on free degrees of freedom and of prescribed motion through the
    /// contacts: (drives, loads) [J].
    fn account_bodies(&self, t: &Tracker) -> (f64, f64) {
        let dt = self.dt;
        let mid = |a: f64, b: f64| 0.5 * (a + b);
        let mut drives = 0.0;
        let mut loads = 0.0;
        for (b, &(pos0, vel0, omega0)) in self.bodies.iter().zip(&t.bodies) {
            let v = [mid(vel0[0], b.vel[0]), mid(vel0[1], b.vel[1])];
            let w = mid(omega0, b.omega);
            if let Some(pv) = &b.pivot {
                let free = matches!(b.motion[2], Dof::Free);
                if free {
                    let r = [pos0[0] - pv.point[0], pos0[1] - pv.point[1]];
                    let f = b.applied_force;
                    loads += (b.applied_torque + r[0] * f[1] - r[1] * f[0]) * w * dt;
                } else {
                    drives -= b.contact_torque_about(pv.point) * w * dt;
                }
                continue;
            }
            for (a, dof) in b.motion[..2].iter().enumerate() {
                match dof {
                    Dof::Free => loads += b.applied_force[a] * v[a] * dt,
                    Dof::Prescribed(_) => drives -= b.contact_force[a] * v[a] * dt,
                }
            }
            match b.motion[2] {
                Dof::Free => loads += b.applied_torque * w * dt,
                Dof::Prescribed(_) => drives -= b.contact_torque * w * dt,
            }
        }

        (drives, loads)
    }
}

/// Pairs or wall contacts per task of the accounting pass.
const PASS_CHUNK: usize = 4096;

/// One chunk's sums.
#[derive(Clone, Copy, Default)]
struct Part {
    damping: f64,
    lost: f64,
    drives: f64,
    elastic: f64,
    mismatched: u64,
}

impl Part {
    fn add(self, o: Part) -> Part {
        Part {
            damping: self.damping + o.damping,
            lost: self.lost + o.lost,
            drives: self.drives + o.drives,
            elastic: self.elastic + o.elastic,
            mismatched: self.mismatched + o.mismatched,
        }
    }
}

/// What the accounting pass reads: the state after the step and the tracker's copy of the
/// state before it.
struct Pass<'a> {
    g: &'a Grains,
    t: &'a Tracker,
    dt: f64,
}

impl Pass<'_> {
    /// Element pairs `range`, with the same kinematics as the kernel (kernel::block).
    fn pairs<L: ContactLaw, const ROLL: bool, const REL: bool>(
        &self,
        table: &PairTable<L>,
        p: &PairList,
        range: std::ops::Range<usize>,
    ) -> Part {
        let Pass { g, t, dt } = *self;
        let mid = |a: f64, b: f64| 0.5 * (a + b);
        let (mut damping, mut lost, mut elastic, mut mismatched) = (0.0, 0.0, 0.0, 0u64);
        for k in range {
            let (i, j) = (p.i[k] as usize, p.j[k] as usize);
            let (law, mu) = (&table.law(p.kind[k]), table.mu(p.kind[k]));
            let rolling = table.rolling(p.kind[k]);
            let (ri, rj) = (g.radius[i], g.radius[j]);
            let rsum = ri + rj;
            let reff = ri * rj / rsum;
            let (nx1, ny1) = (g.x[i] - g.x[j], g.y[i] - g.y[j]);
            let d_new = rsum - (nx1 * nx1 + ny1 * ny1).sqrt();
            let (dx, dy) = (t.x[i] - t.x[j], t.y[i] - t.y[j]);
            let dist = (dx * dx + dy * dy).sqrt();
            if dist >= rsum {
                // Not touching before the step: the kernel cleared its springs.
                elastic += law.elastic_energy(d_new, reff);
                continue;
            }
            let inv = 1.0 / if dist > 1e-300 { dist } else { 1e-300 };
            let ims = g.inv_mass[i] + g.inv_mass[j];
            let kin = ContactKinematics {
                n_hat: [dx * inv, dy * inv],
                overlap: rsum - dist,
                dv: [t.vx[i] - t.vx[j], t.vy[i] - t.vy[j]],
                spin: t.omega[i] * ri + t.omega[j] * rj,
                roll_rate: t.omega[i] - t.omega[j],
                meff: if REL { 1.0 / ims } else { 0.0 },
                reff,
                r_i: ri,
                r_j: rj,
                mu,
            };
            let th_old = if ROLL { t.spring_r[k] } else { 0.0 };
            let s = split::<L, ROLL, REL>(law, &rolling, &kin, dt, t.spring_t[k], th_old);
            let f = s.force(kin.n_hat);
            if f[0] != p.fx(k) || f[1] != p.fy(k) {
                mismatched += 1;
            }
            let [nx, ny] = kin.n_hat;
            let dvx = mid(t.vx[i], g.vx[i]) - mid(t.vx[j], g.vx[j]);
            let dvy = mid(t.vy[i], g.vy[i]) - mid(t.vy[j], g.vy[j]);
            let (wi, wj) = (mid(t.omega[i], g.omega[i]), mid(t.omega[j], g.omega[j]));
            let vn = dvx * nx + dvy * ny;
            let vt = -dvx * ny + dvy * nx - (wi * ri + wj * rj) * s.arm;
            let fl = flow(&s, &rolling, vn, vt, wi - wj, dt);
            damping += fl.damping;
            lost += fl.friction;
            let (kept, dropped) = springs_after(law, &s, d_new, reff);
            elastic += law.elastic_energy(d_new, reff) + kept;
            lost += dropped;
        }

        Part {
            damping,
            lost,
            drives: 0.0,
            elastic,
            mismatched,
        }
    }

    /// Grain-wall contacts `range`, as in kernel::reduce_and_advance.
    fn walls<L: ContactLaw, const ROLL: bool, const REL: bool>(
        &self,
        table: &PairTable<L>,
        wc: &WallContacts,
        walls: &[Wall],
        range: std::ops::Range<usize>,
    ) -> Part {
        let Pass { g, t, dt } = *self;
        let mid = |a: f64, b: f64| 0.5 * (a + b);
        let (mut damping, mut lost, mut drives, mut elastic, mut mismatched) =
            (0.0, 0.0, 0.0, 0.0, 0u64);
        let (law, wall_mu) = (&table.law(GRAIN_WALL), table.mu(GRAIN_WALL));
        let rolling = table.rolling(GRAIN_WALL);
        for k in range {
            let e = wc.grain[k] as usize;
            let wi = wc.wall[k] as usize;
            let wall = &walls[wi];
            let r = g.radius[e];
            let d_new = r - wall.distance([g.x[e], g.y[e]]);
            let was_active = t.wall_active[wi];
            let (pos, vel) = ([t.x[e], t.y[e]], [t.vx[e], t.vy[e]]);
            let touching = if was_active {
                wall.grain_contact(pos, vel, t.omega[e], r, g.mass[e], wall_mu)
            } else {
                None
            };
            let Some(kin) = touching else {
                if wall.active {
                    elastic += law.elastic_energy(d_new, r);
                }
                continue;
            };
            let th_old = if ROLL { t.wall_spring_r[k] } else { 0.0 };
            let s = split::<L, ROLL, REL>(law, &rolling, &kin, dt, t.wall_spring_t[k], th_old);
            let f = s.force(kin.n_hat);
            if f[0] != wc.fx[k] || f[1] != wc.fy[k] {
                mismatched += 1;
            }
            let [nx, ny] = kin.n_hat;
            let (vx, vy, w) = (
                mid(t.vx[e], g.vx[e]),
                mid(t.vy[e], g.vy[e]),
                mid(t.omega[e], g.omega[e]),
            );
            let vn = vx * nx + vy * ny;
            let vt = -vx * ny + vy * nx - w * r * s.arm;
            let fl = flow(&s, &rolling, vn, vt, w, dt);
            damping += fl.damping;
            lost += fl.friction;
            if wall.active {
                let (kept, dropped) = springs_after(law, &s, d_new, r);
                elastic += law.elastic_energy(d_new, r) + kept;
                lost += dropped;
            } else {
                // The wall vanished (an event): its contacts' energy leaves with it.
                let springs = 0.5 * s.kt * s.xi_new * s.xi_new + 0.5 * s.kr * s.th_new * s.th_new;
                drives -= springs + law.elastic_energy(d_new, r);
            }
        }

        Part {
            damping,
            lost,
            drives,
            elastic,
            mismatched,
        }
    }
}

/// A contact's spring energy after the step, at the overlap `d_new` the next step starts
/// from: (kept, dropped). The step's books hold 1/2 K_t xi^2 at this step's stiffness; an
/// opened contact drops it (the model discards its springs), and Hertz-Mindlin's K_t changes
/// with the overlap, which changes the energy of an unchanged spring: the incremental Mindlin
/// spring is not conservative, and the difference is booked with friction. (Reset springs at
/// the Coulomb cap hold xi = -(F_t + C_t v_t) / K_t, large where K_t is small, so leaving this
/// to the residual made it grow as dt shrank.)
fn springs_after<L: ContactLaw>(law: &L, s: &Split, d_new: f64, reff: f64) -> (f64, f64) {
    let booked = 0.5 * s.kt * s.xi_new * s.xi_new + 0.5 * s.kr * s.th_new * s.th_new;
    if d_new <= 0.0 {
        return (0.0, booked);
    }
    let kt = law.normal::<false>(d_new, 0.0, 0.0, reff).kt;
    let kept = 0.5 * kt * s.xi_new * s.xi_new + 0.5 * s.kr * s.th_new * s.th_new;
    (kept, booked - kept)
}

/// Energy in one contact's springs at overlap `d` [J].
fn spring_energy<L: ContactLaw>(
    law: &L,
    roll: &Rolling,
    d: f64,
    reff: f64,
    xi: f64,
    th: f64,
) -> f64 {
    let kt = law.normal::<false>(d, 0.0, 0.0, reff).kt;
    let kr = roll.kr_coef * reff * reff;
    law.elastic_energy(d, reff) + 0.5 * kt * xi * xi + 0.5 * kr * th * th
}

/// Kinetic (translation, rotation) and potential energy of a body's free degrees of freedom.
fn body_energy(b: &Body, g: [f64; 2]) -> (f64, f64, f64) {
    let gs = if b.gravity { 1.0 } else { 0.0 };
    if let Some(p) = &b.pivot {
        if !matches!(b.motion[2], Dof::Free) {
            return (0.0, 0.0, 0.0);
        }
        let i_pivot = b.inertia + b.mass * (p.arm[0] * p.arm[0] + p.arm[1] * p.arm[1]);
        let pe = -gs * b.mass * (g[0] * b.pos[0] + g[1] * b.pos[1]);
        return (0.0, 0.5 * i_pivot * b.omega * b.omega, pe);
    }
    let (mut k, mut pe) = (0.0, 0.0);
    for (a, dof) in b.motion[..2].iter().enumerate() {
        if matches!(dof, Dof::Free) {
            k += 0.5 * b.mass * b.vel[a] * b.vel[a];
            pe -= gs * b.mass * g[a] * b.pos[a];
        }
    }
    let r = if matches!(b.motion[2], Dof::Free) {
        0.5 * b.inertia * b.omega * b.omega
    } else {
        0.0
    };
    (k, r, pe)
}

/// [`World::elastic_now`] with the world's law as a type.
struct ElasticNow<'w>(&'w World);

impl LawVisitor for ElasticNow<'_> {
    type Output = f64;
    fn visit<L: ContactLaw>(self, law: L) -> f64 {
        self.0.elastic_now_with(&self.0.pair_table(law))
    }
}

/// [`World::account_law`] with the world's law as a type.
struct Account<'w, 't>(&'w World, &'t mut Tracker);

impl LawVisitor for Account<'_, '_> {
    type Output = ();
    fn visit<L: ContactLaw>(self, law: L) {
        self.0.account_law(self.1, law)
    }
}
