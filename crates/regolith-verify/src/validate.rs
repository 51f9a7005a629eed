//! Analytic verification suite shared by `cargo test` and `regolith validate`: each case runs a
//! small simulation and compares a measured figure with theory.
//!
//! Every case group returns one or more [`Check`]s; a check fails when its measured figure
//! departs from theory by more than its tolerance, so none of them can pass vacuously (cases
//! that test a property, e.g. conservation, also check that the effect they conserve through
//! actually happened).

use crate::bench::{peer_bed, table_3_2_material};
use regolith_engine::bodies::{Body, BodyCircle};
use regolith_engine::contact::{Damping, Friction, HertzMindlin, Linear, Model, Rolling};
use regolith_engine::grains::Grain;
use regolith_engine::integrate::Integrator;
use regolith_engine::walls::{open_box, Wall};
use regolith_engine::world::{Material, World, WorldConfig};
use regolith_testbeds::shapes::{bed, BedSpec, Packing, SplitMix};
use std::collections::HashMap;
use std::f64::consts::PI;

/// One verification result.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// Case name (e.g. `restitution_e0.3`).
    pub case: String,
    /// Theoretical value.
    pub expected: f64,
    /// Measured value.
    pub measured: f64,
    /// Error as defined by the case (relative unless the note says otherwise).
    pub error: f64,
    /// Allowed error.
    pub tolerance: f64,
    /// True when `error <= tolerance`.
    pub ok: bool,
    /// What is compared, with units.
    pub note: String,
}

type Case = fn() -> Vec<Check>;

const CASES: [(&str, Case); 12] = [
    ("restitution", restitution),
    ("momentum", momentum),
    ("incline", incline),
    ("incline_clump", incline_clump),
    ("energy", energy),
    ("integrator_order", integrator_order),
    ("rolling_resistance", rolling_resistance),
    ("hertz", hertz),
    ("settled_bed", settled_bed),
    ("stable_dt", stable_dt),
    ("thread_determinism", thread_determinism),
    ("neighbor_list", neighbor_list),
];

/// Names of the case groups `run` accepts.
pub fn case_names() -> Vec<&'static str> {
    CASES.iter().map(|c| c.0).collect()
}

/// Runs one case group (or all with `None`); unknown names give `None`.
pub fn run(case: Option<&str>) -> Option<Vec<Check>> {
    match case {
        None => Some(CASES.iter().flat_map(|c| (c.1)()).collect()),
        Some(name) => CASES.iter().find(|c| c.0 == name).map(|c| (c.1)()),
    }
}

// ---------------------------------------------------------------------------------------------
// Helpers.

/// Grain radius, mass and stiffnesses of Table 3.2 (ARCHITECTURE.md "Physics conventions").
const R: f64 = 0.002;
const M: f64 = 4.02e-3;
const KN: f64 = 1.0e4;
const KT: f64 = 500.0;
const G: f64 = 9.81;

fn check(
    case: &str,
    expected: f64,
    measured: f64,
    error: f64,
    tolerance: f64,
    note: &str,
) -> Check {
    Check {
        case: case.to_string(),
        expected,
        measured,
        error,
        tolerance,
        // NaN errors fail.
        ok: error <= tolerance,
        note: note.to_string(),
    }
}

fn rel(measured: f64, expected: f64) -> f64 {
    (measured - expected).abs() / expected.abs()
}

fn linear(damping: Damping) -> Model {
    Model::Linear(Linear {
        kn: KN,
        kt: KT,
        damping,
    })
}

fn material(model: Model, mu: f64, rolling: Rolling) -> Material {
    Material {
        pairs: None,
        model,
        friction: Friction {
            grain: mu,
            wall: mu,
            body: mu,
        },
        rolling,
    }
}

fn world(dt: f64, gravity: [f64; 2], material: Material, integrator: Integrator) -> World {
    World::new(WorldConfig {
        dt,
        gravity,
        material,
        integrator,
        skin: None,
    })
}

fn grain(pos: [f64; 2], vel: [f64; 2], omega: f64) -> Grain {
    Grain {
        pos,
        vel,
        omega,
        radius: R,
        mass: M,
    }
}

/// sqrt(M / K_n): the critical step of a Table 3.2 grain.
fn dt_cr() -> f64 {
    (M / KN).sqrt()
}

/// Least-squares fit s = c0 + c1 t + c2 t^2; returns (c0, c1, c2).
fn fit_quadratic(ts: &[f64], ss: &[f64]) -> (f64, f64, f64) {
    let n = ts.len() as f64;
    let tm = ts.iter().sum::<f64>() / n;
    // Fit in u = t - tm for conditioning, then expand.
    let mut a = [[0.0f64; 3]; 3];
    let mut b = [0.0f64; 3];
    for (&t, &s) in ts.iter().zip(ss) {
        let u = t - tm;
        let p = [1.0, u, u * u];
        for r in 0..3 {
            for c in 0..3 {
                a[r][c] += p[r] * p[c];
            }
            b[r] += p[r] * s;
        }
    }
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det3(&a);
    let mut x = [0.0f64; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][k] = b[r];
        }
        *xk = det3(&m) / d;
    }
    let (e0, e1, e2) = (x[0], x[1], x[2]);
    (e0 - e1 * tm + e2 * tm * tm, e1 - 2.0 * e2 * tm, e2)
}

/// Elastic energy K_n d^2 / 2 of every grain-grain and grain-wall overlap (linear law), from
/// positions alone (brute force).
fn elastic_energy(w: &World, kn: f64) -> f64 {
    let g = &w.grains;
    let n = g.n_free;
    let mut e = 0.0;
    for i in 0..n {
        for j in i + 1..n {
            let d = ((g.x[i] - g.x[j]).powi(2) + (g.y[i] - g.y[j]).powi(2)).sqrt();
            let ov = g.radius[i] + g.radius[j] - d;
            if ov > 0.0 {
                e += 0.5 * kn * ov * ov;
            }
        }
        for wall in w.walls.iter().filter(|w| w.active) {
            let ov = g.radius[i] - wall.distance([g.x[i], g.y[i]]);
            if ov > 0.0 {
                e += 0.5 * kn * ov * ov;
            }
        }
    }
    e
}

fn total_energy(w: &World, kn: f64) -> f64 {
    w.grains.kinetic_energy() + w.grains.rotational_energy() + elastic_energy(w, kn)
}

// ---------------------------------------------------------------------------------------------
// Restitution and contact duration.

/// Outcome of one head-on collision.
struct Collision {
    /// Separation speed / approach speed.
    restitution: f64,
    /// Time with a non-zero normal force [s].
    duration: f64,
}

/// Two equal grains approaching head-on at `v0` each (or one grain hitting a floor wall when
/// `wall`), no gravity, run until the contact has ended.
fn head_on(model: Model, v0: f64, dt: f64, wall: bool) -> Collision {
    let mut w = world(
        dt,
        [0.0; 2],
        material(model, 0.5, Rolling::NONE),
        Integrator::SymplecticEuler,
    );
    let gap = 0.05 * R;
    if wall {
        w.add_grain(grain([0.0, R + gap], [0.0, -v0], 0.0));
        w.add_wall(Wall::new([-0.05, 0.0], [0.05, 0.0]));
    } else {
        w.add_grain(grain([-R - gap, 0.0], [v0, 0.0], 0.0));
        w.add_grain(grain([R + gap, 0.0], [-v0, 0.0], 0.0));
    }
    let approach = if wall { v0 } else { 2.0 * v0 };
    let separation = |w: &World| {
        let g = &w.grains;
        if wall {
            g.vy[0]
        } else {
            let ix = g.index_by_id();
            g.vx[ix[1]] - g.vx[ix[0]]
        }
    };
    let gap_now = |w: &World| {
        let g = &w.grains;
        if wall {
            g.y[0] - R
        } else {
            (g.x[1] - g.x[0]).abs() - 2.0 * R
        }
    };
    let (mut in_contact_steps, mut touched) = (0u64, false);
    for _ in 0..2_000_000 {
        w.step().expect("collision run");
        let c = w.contact_count() > 0;
        if c {
            in_contact_steps += 1;
            touched = true;
        }
        if touched && !c && gap_now(&w) > 0.0 {
            break;
        }
    }
    Collision {
        restitution: separation(&w) / approach,
        duration: in_contact_steps as f64 * dt,
    }
}

fn restitution() -> Vec<Check> {
    let mut out = Vec::new();
    let dt = dt_cr() / 200.0;
    for &e in &[0.3, 0.6, 0.9] {
        let c = head_on(linear(Damping::from_restitution(e)), 0.1, dt, false);
        out.push(check(
            &format!("restitution_e{e}"),
            e,
            c.restitution,
            rel(c.restitution, e),
            0.02,
            "head-on grain-grain restitution (separation / approach speed), linear law, \
             Damping::from_restitution",
        ));
    }
    let e = 0.6;
    let c = head_on(linear(Damping::from_restitution(e)), 0.1, dt, true);
    out.push(check(
        "restitution_wall_e0.6",
        e,
        c.restitution,
        rel(c.restitution, e),
        0.02,
        "grain bouncing on an analytic floor wall: rebound / impact speed",
    ));
    let c = head_on(linear(Damping::absolute(0.0, 0.0)), 0.1, dt, false);
    let t = PI * (0.5 * M / KN).sqrt();
    out.push(check(
        "contact_duration_grain",
        t,
        c.duration,
        rel(c.duration, t),
        0.01,
        "undamped grain-grain contact duration pi sqrt(m_eff/K_n) [s], dt = dt_cr/200",
    ));
    out.push(check(
        "restitution_undamped",
        1.0,
        c.restitution,
        rel(c.restitution, 1.0),
        0.002,
        "undamped grain-grain restitution",
    ));
    let c = head_on(linear(Damping::absolute(0.0, 0.0)), 0.1, dt, true);
    let t = PI * (M / KN).sqrt();
    out.push(check(
        "contact_duration_wall",
        t,
        c.duration,
        rel(c.duration, t),
        0.01,
        "undamped grain-wall contact duration pi sqrt(m/K_n) [s]",
    ));
    out
}

// ---------------------------------------------------------------------------------------------
// Momentum.

fn momenta(w: &World) -> ([f64; 2], f64, Vec<f64>) {
    let g = &w.grains;
    let (mut p, mut l) = ([0.0f64; 2], 0.0f64);
    let mut spin = Vec::new();
    for i in 0..g.n_free {
        let m = g.mass[i];
        p[0] += m * g.vx[i];
        p[1] += m * g.vy[i];
        let s = g.omega[i] / g.inv_inertia[i];
        spin.push(s);
        l += s + m * (g.x[i] * g.vy[i] - g.y[i] * g.vx[i]);
    }
    (p, l, spin)
}

fn momentum() -> Vec<Check> {
    let mut out = Vec::new();
    for integ in [Integrator::SymplecticEuler, Integrator::VelocityVerlet] {
        let name = integ.name();
        let mut w = world(
            dt_cr() / 100.0,
            [0.0; 2],
            material(linear(Damping::from_restitution(0.5)), 0.4, Rolling::NONE),
            integ,
        );
        let r2 = 1.5 * R;
        w.add_grain(grain([-0.004, 0.001], [0.3, 0.05], 40.0));
        w.add_grain(Grain {
            pos: [0.0035, 0.002],
            vel: [-0.1, -0.02],
            omega: -25.0,
            radius: r2,
            mass: M * 2.25,
        });
        let (p0, l0, s0) = momenta(&w);
        let mut touched = false;
        for _ in 0..200_000 {
            w.step().unwrap();
            let c = w.contact_count() > 0;
            touched |= c;
            if touched && !c {
                break;
            }
        }
        w.run(100).unwrap();
        let (p1, l1, s1) = momenta(&w);
        let pn = (p0[0].hypot(p0[1])).max(1e-300);
        let dp = (p1[0] - p0[0]).hypot(p1[1] - p0[1]) / pn;
        out.push(check(
            &format!("momentum_linear_{name}"),
            0.0,
            dp,
            dp,
            1e-12,
            "oblique frictional collision with spin: |P_after - P_before| / |P| (absolute)",
        ));
        let dl = (l1 - l0).abs() / l0.abs();
        out.push(check(
            &format!("momentum_angular_{name}"),
            0.0,
            dl,
            dl,
            1e-12,
            "|L_after - L_before| / |L|, L = sum I w + x m v about the origin (absolute)",
        ));
        // Non-vacuous: friction must have exchanged spin between the grains.
        let ds = (s1[0] - s0[0]).abs() / l0.abs();
        out.push(check(
            &format!("momentum_spin_exchanged_{name}"),
            0.0,
            ds,
            if ds > 1e-3 { 0.0 } else { 1.0 },
            0.0,
            "friction changed grain 0's spin by this fraction of |L| (must exceed 1e-3)",
        ));
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Incline.

/// What slides down the incline.
#[derive(Clone, Copy)]
enum Slider {
    Disk,
    Clump,
}

/// Acceleration along an incline of angle `theta` with friction `mu` [m/s^2], measured from
/// positions between t = 0.03 s and 0.15 s by a quadratic fit; also the final rolling ratio
/// omega R / v of a disk.
fn incline_accel(theta: f64, mu: f64, slider: Slider) -> (f64, f64) {
    let dt = 1e-5;
    let mut w = world(
        dt,
        [0.0, -G],
        material(linear(Damping::from_restitution(0.5)), mu, Rolling::NONE),
        Integrator::SymplecticEuler,
    );
    let len = 0.3;
    let u = [theta.cos(), -theta.sin()];
    let n = [theta.sin(), theta.cos()];
    let a = [0.0, 0.0];
    let b = [len * u[0], len * u[1]];
    // Start resting on the slope with the static overlap of the normal load.
    let d0 = M * G * theta.cos() / KN;
    let at = |s: f64, h: f64| [a[0] + s * u[0] + h * n[0], a[1] + s * u[1] + h * n[1]];
    match slider {
        Slider::Disk => {
            w.add_grain(grain(at(0.03, R - d0), [0.0; 2], 0.0));
        }
        Slider::Clump => {
            // Two overlapping circles along the slope: the clump cannot roll.
            let off = 0.6 * R;
            let mass = 2.0 * M;
            let inertia = mass * (0.5 * R * R + off * off);
            let circles = vec![
                BodyCircle {
                    local: [-off, 0.0],
                    radius: R,
                },
                BodyCircle {
                    local: [off, 0.0],
                    radius: R,
                },
            ];
            let mut body = Body::new("clump", at(0.03, R - d0), mass, inertia, circles);
            body.angle = -theta;
            w.add_body(body);
        }
    }
    w.add_wall(Wall::new(a, b));
    let pos = |w: &World| match slider {
        Slider::Disk => [w.grains.x[0], w.grains.y[0]],
        Slider::Clump => w.bodies[0].pos,
    };
    let (mut ts, mut ss) = (Vec::new(), Vec::new());
    let steps = (0.15 / dt) as u64;
    for k in 1..=steps {
        w.step().expect("incline run");
        if k % 20 == 0 && w.time >= 0.03 {
            let p = pos(&w);
            ts.push(w.time);
            ss.push((p[0] - a[0]) * u[0] + (p[1] - a[1]) * u[1]);
        }
    }
    let (_, _, c2) = fit_quadratic(&ts, &ss);
    let roll = match slider {
        Slider::Disk => {
            let g = &w.grains;
            let v = g.vx[0] * u[0] + g.vy[0] * u[1];
            -g.omega[0] * R / v
        }
        Slider::Clump => 0.0,
    };
    (2.0 * c2, roll)
}

fn incline() -> Vec<Check> {
    let mut out = Vec::new();
    let deg = PI / 180.0;
    // Disk, 30 degrees: rolls without slip when mu >= tan/3 = 0.192.
    let th = 30.0 * deg;
    let (a, roll) = incline_accel(th, 0.5, Slider::Disk);
    let ex = 2.0 / 3.0 * G * th.sin();
    out.push(check(
        "incline_disk_rolls",
        ex,
        a,
        rel(a, ex),
        0.02,
        "disk on a 30 deg wall, mu = 0.5 >= tan/3: a = 2/3 g sin(theta) [m/s^2]",
    ));
    out.push(check(
        "incline_disk_no_slip",
        1.0,
        roll,
        rel(roll, 1.0),
        0.01,
        "rolling disk: omega R / v at t = 0.15 s",
    ));
    let mu = 0.1;
    let (a, roll) = incline_accel(th, mu, Slider::Disk);
    let ex = G * (th.sin() - mu * th.cos());
    out.push(check(
        "incline_disk_slides",
        ex,
        a,
        rel(a, ex),
        0.02,
        "disk on a 30 deg wall, mu = 0.1 < tan/3: a = g (sin - mu cos) [m/s^2]",
    ));
    out.push(check(
        "incline_disk_slips",
        0.0,
        roll,
        if roll < 0.9 { 0.0 } else { 1.0 },
        0.0,
        "sliding disk: omega R / v at t = 0.15 s (must stay below 0.9; theory 3 mu/(tan - mu) = 0.63)",
    ));
    out
}

/// A free two-circle clump (a `Body`) on the incline: it needs body circles to touch analytic
/// walls.
fn incline_clump() -> Vec<Check> {
    let mut out = Vec::new();
    let deg = PI / 180.0;
    // Clump, 20 degrees with mu = 0.5 > tan = 0.364: stays put.
    let th = 20.0 * deg;
    let (a, _) = incline_accel(th, 0.5, Slider::Clump);
    out.push(check(
        "incline_clump_sticks",
        0.0,
        a,
        a.abs() / (G * th.sin()),
        0.01,
        "two-circle clump on a 20 deg wall, mu = 0.5 > tan: a [m/s^2] (error relative to g sin)",
    ));
    let th = 30.0 * deg;
    let mu = 0.3;
    let (a, _) = incline_accel(th, mu, Slider::Clump);
    let ex = G * (th.sin() - mu * th.cos());
    out.push(check(
        "incline_clump_slides",
        ex,
        a,
        rel(a, ex),
        0.02,
        "two-circle clump on a 30 deg wall, mu = 0.3 < tan: a = g (sin - mu cos) [m/s^2]",
    ));
    out
}

// ---------------------------------------------------------------------------------------------
// Energy and order of accuracy.

/// Energy of an undamped, frictionless gas of 16 grains in a closed box over 1e5 steps at
/// dt = dt_cr/100, sampled every 10 steps: (drift, largest deviation), both relative to E0.
/// The drift is the change of the mean energy between the first and the last tenth of the run
/// (the energy a first-order scheme shows during a contact fluctuates by O(dt) without
/// drifting; the drift is what accumulates).
fn energy_drift(integ: Integrator) -> (f64, f64) {
    let dt = dt_cr() / 100.0;
    let mut w = world(
        dt,
        [0.0; 2],
        material(linear(Damping::absolute(0.0, 0.0)), 0.0, Rolling::NONE),
        integ,
    );
    let side = 16.0 * R;
    let mut rng = SplitMix::new(7);
    for row in 0..4 {
        for col in 0..4 {
            let pos = [(2.0 + 4.0 * col as f64) * R, (2.0 + 4.0 * row as f64) * R];
            let vel = [0.4 * (rng.uniform() - 0.5), 0.4 * (rng.uniform() - 0.5)];
            w.add_grain(grain(pos, vel, 0.0));
        }
    }
    w.add_wall(Wall::new([0.0, 0.0], [side, 0.0]));
    w.add_wall(Wall::new([side, 0.0], [side, side]));
    w.add_wall(Wall::new([side, side], [0.0, side]));
    w.add_wall(Wall::new([0.0, side], [0.0, 0.0]));
    let e0 = total_energy(&w, KN);
    let mut worst = 0.0f64;
    let mut es = Vec::with_capacity(10_000);
    for _ in 0..10_000 {
        if w.run(10).is_err() {
            return (f64::INFINITY, f64::INFINITY);
        }
        let e = total_energy(&w, KN);
        es.push(e);
        worst = worst.max((e - e0).abs() / e0);
    }
    let first = es[..1000].iter().sum::<f64>() / 1000.0;
    let last = es[9000..].iter().sum::<f64>() / 1000.0;
    ((last - first).abs() / e0, worst)
}

fn energy() -> Vec<Check> {
    let mut out = Vec::new();
    for integ in [Integrator::SymplecticEuler, Integrator::VelocityVerlet] {
        let name = integ.name();
        let (drift, worst) = energy_drift(integ);
        out.push(check(
            &format!("energy_drift_{name}"),
            0.0,
            drift,
            drift,
            1e-4,
            &format!(
                "16 grains in a closed box, no damping/friction/gravity, dt = dt_cr/100, 1e5 \
                 steps: |mean E (last tenth) - mean E (first tenth)| / E0, E = kinetic + \
                 rotational + K_n d^2/2 from positions (largest deviation {worst:.2e})"
            ),
        ));
        if name == "velocity_verlet" {
            out.push(check(
                "energy_deviation_velocity_verlet",
                0.0,
                worst,
                worst,
                1e-4,
                "same box: largest |E(t) - E0| / E0 at any sample",
            ));
        }
    }
    // Control: the measure catches a non-symplectic scheme's drift.
    let (drift, _) = energy_drift(Integrator::ForwardEuler);
    out.push(check(
        "energy_drift_forward_euler_control",
        0.0,
        drift,
        if drift > 1e-2 { 0.0 } else { 1.0 },
        0.0,
        "same box with forward Euler: its drift must exceed 1e-2 (energy grows in contacts)",
    ));
    out
}

/// Max position error / amplitude over 4 periods of a grain oscillating between two walls
/// that both press it (permanent contacts, K = 2 K_n), released from rest at x_c + A.
fn oscillator_error(integ: Integrator, steps_per_period: usize) -> f64 {
    let omega = (2.0 * KN / M).sqrt();
    let period = 2.0 * PI / omega;
    let dt = period / steps_per_period as f64;
    let mut w = world(
        dt,
        [0.0; 2],
        material(linear(Damping::absolute(0.0, 0.0)), 0.0, Rolling::NONE),
        integ,
    );
    let pre = 0.1 * R;
    let width = 2.0 * R - 2.0 * pre;
    let xc = 0.5 * width;
    let amp = 0.5 * pre;
    w.add_grain(grain([xc + amp, 0.0], [0.0; 2], 0.0));
    w.add_wall(Wall::new([0.0, -0.01], [0.0, 0.01]));
    w.add_wall(Wall::new([width, -0.01], [width, 0.01]));
    let mut worst = 0.0f64;
    for _ in 0..4 * steps_per_period {
        w.step().expect("oscillator run");
        let exact = xc + amp * (omega * w.time).cos();
        worst = worst.max((w.grains.x[0] - exact).abs() / amp);
    }
    worst
}

fn integrator_order() -> Vec<Check> {
    let mut out = Vec::new();
    let cases: [(&str, f64, f64); 3] = [
        ("symplectic_euler", 1.0, 0.2),
        ("velocity_verlet", 2.0, 0.2),
        ("gear", 3.0, 0.0),
    ];
    for (name, order, tol) in cases {
        let ns = [50usize, 100, 200];
        let errs: Vec<f64> = ns
            .iter()
            .map(|&n| oscillator_error(Integrator::from_name(name).unwrap(), n))
            .collect();
        let measured = (errs[1] / errs[2]).log2();
        let (error, note) = if tol > 0.0 {
            (
                (measured - order).abs(),
                format!(
                    "harmonic contact (grain between two pressing walls): log2 of the max \
                     position error ratio when halving dt (50 -> 100 -> 200 steps/period; errors \
                     {:.2e}, {:.2e}, {:.2e}); absolute error on the order",
                    errs[0], errs[1], errs[2]
                ),
            )
        } else {
            (
                (order - measured).max(0.0),
                format!(
                    "harmonic contact: observed order must be at least {order} (errors {:.2e}, \
                     {:.2e}, {:.2e} at 50, 100, 200 steps/period)",
                    errs[0], errs[1], errs[2]
                ),
            )
        };
        out.push(check(
            &format!("order_{name}"),
            order,
            measured,
            error,
            tol,
            &note,
        ));
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Rolling resistance and Hertz.

/// A disk rolling on a flat floor at v0 = 0.1 m/s with rolling friction `mu_r`: returns
/// (deceleration fitted over 0.01-0.1 s [m/s^2], mean speed over 0.2-0.3 s [m/s], distance
/// travelled by t = 0.3 s [m], peak-to-peak excursion of x over 0.2-0.3 s [m]).
fn rolling_disk(mu_r: f64) -> (f64, f64, f64, f64) {
    let dt = 1e-5;
    let rolling = if mu_r > 0.0 {
        Rolling::with_default_stiffness(mu_r, KN)
    } else {
        Rolling::NONE
    };
    let mut w = world(
        dt,
        [0.0, -G],
        material(linear(Damping::from_restitution(0.5)), 0.5, rolling),
        Integrator::SymplecticEuler,
    );
    let v0 = 0.1;
    let d0 = M * G / KN;
    w.add_grain(grain([0.0, R - d0], [v0, 0.0], -v0 / (R - d0)));
    w.add_wall(Wall::new([-0.5, 0.0], [0.5, 0.0]));
    let (mut ts, mut xs) = (Vec::new(), Vec::new());
    let mut x_02 = 0.0;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 1..=30_000u64 {
        w.step().expect("rolling run");
        if k % 20 == 0 && w.time >= 0.01 && w.time <= 0.1 {
            ts.push(w.time);
            xs.push(w.grains.x[0]);
        }
        if k == 20_000 {
            x_02 = w.grains.x[0];
        }
        if k >= 20_000 {
            lo = lo.min(w.grains.x[0]);
            hi = hi.max(w.grains.x[0]);
        }
    }
    let (_, _, c2) = fit_quadratic(&ts, &xs);
    let x_03 = w.grains.x[0];
    (-2.0 * c2, (x_03 - x_02) / 0.1, x_03, hi - lo)
}

fn rolling_resistance() -> Vec<Check> {
    let mut out = Vec::new();
    let (mu_r, v0) = (0.1, 0.1);
    let (decel, _, dist, excursion) = rolling_disk(mu_r);
    let ex = 2.0 / 3.0 * mu_r * G;
    out.push(check(
        "rolling_resistance_deceleration",
        ex,
        decel,
        rel(decel, ex),
        0.03,
        "disk rolling on a floor, mu_r = 0.1: the moment capped at mu_r R F_n gives \
         a = 2/3 mu_r g [m/s^2] (angular deceleration a/R)",
    ));
    let stop = v0 * v0 / (2.0 * ex);
    out.push(check(
        "rolling_resistance_stop_distance",
        stop,
        dist,
        rel(dist, stop),
        0.02,
        "distance rolled until it stops, v0^2 / (2 a) [m] (position at t = 0.3 s; stops at 0.153 s)",
    ));
    out.push(check(
        "rolling_resistance_stopped",
        0.0,
        excursion,
        excursion / stop,
        0.01,
        "peak-to-peak x over 0.2-0.3 s once stopped [m] (the undamped rolling spring, C_r = 0, \
         only rocks it by about its windup mu_r R F_n / K_r * R), error relative to the stop \
         distance",
    ));
    let (decel, v_mean, _, _) = rolling_disk(0.0);
    out.push(check(
        "rolling_free_keeps_rolling",
        v0,
        v_mean,
        rel(v_mean, v0),
        0.01,
        "mu_r = 0: mean speed over 0.2-0.3 s [m/s] stays v0",
    ));
    out.push(check(
        "rolling_free_no_deceleration",
        0.0,
        decel,
        decel.abs() / ex,
        0.01,
        "mu_r = 0: fitted deceleration [m/s^2], error relative to 2/3 mu_r g of mu_r = 0.1",
    ));
    out
}

fn hertz() -> Vec<Check> {
    let mut out = Vec::new();
    let young = 2.0e7;
    let hm = HertzMindlin::from_material(young, 0.3, Damping::absolute(0.0, 0.0));
    let meff = 0.5 * M;
    let reff = 0.5 * R;
    for &v in &[0.2, 1.0] {
        // Hertz (3D) duration for F = 4/3 E* sqrt(R*) d^1.5: 2.868 (m*^2/(R* E*^2 v))^(1/5).
        let t = 2.868 * (meff * meff / (reff * hm.e_eff * hm.e_eff * v)).powf(0.2);
        let c = head_on(Model::HertzMindlin(hm), 0.5 * v, t / 1733.0, false);
        out.push(check(
            &format!("hertz_duration_v{v}"),
            t,
            c.duration,
            rel(c.duration, t),
            0.02,
            "Hertz-Mindlin head-on elastic collision (E = 2e7 Pa, nu = 0.3) at relative speed v: \
             duration 2.868 (m*^2 / (R* E*^2 v))^(1/5) [s], resolution dt = t/1733",
        ));
        out.push(check(
            &format!("hertz_restitution_v{v}"),
            1.0,
            c.restitution,
            rel(c.restitution, 1.0),
            0.002,
            "Hertz-Mindlin undamped restitution",
        ));
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Settled bed.

/// Whether a 30 x 30 peer bed with contact law `law` settles for 0.3 s at `dt` without
/// diverging (a diverging bed fails the run, or flies apart: kinetic energy above 0.01 J or
/// grains above three bed heights).
fn bed_stays_stable(law: Linear, dt: f64) -> bool {
    let mut w = peer_bed(30, 30, Integrator::SymplecticEuler);
    w.material.model = Model::Linear(law);
    w.dt = dt;
    if w.run((0.3 / dt) as u64).is_err() {
        return false;
    }
    let s = crate::bench::bed_state(&w);
    s.kinetic_energy < 1e-2 && s.ymax < 0.3
}

/// The stable step estimate (`World::stable_dt`) against the step at which a hexagonal bed
/// really diverges, found by bisection.
fn stable_dt() -> Vec<Check> {
    let laws = [
        (
            "undamped",
            Linear {
                kn: KN,
                kt: KT,
                damping: Damping::absolute(0.0, 0.0),
            },
        ),
        (
            "table_3_2",
            Linear {
                kn: KN,
                kt: KT,
                damping: Damping::absolute(8.97, 2.01),
            },
        ),
    ];
    let mut out = Vec::new();
    for (name, law) in laws {
        let mut w = peer_bed(30, 30, Integrator::SymplecticEuler);
        w.material.model = Model::Linear(law);
        let estimate = w.stable_dt();
        // The limit lies between 0.5 and 3 estimates (both ends checked); 10 halvings of the
        // log interval give it to 0.2%.
        let (mut lo, mut hi) = (0.5 * estimate, 3.0 * estimate);
        let bracketed = bed_stays_stable(law, lo) && !bed_stays_stable(law, hi);
        for _ in 0..10 {
            let mid = (lo * hi).sqrt();
            if bed_stays_stable(law, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let ratio = if bracketed { lo / estimate } else { f64::NAN };
        out.push(check(
            &format!("stable_dt_safe_{name}"),
            1.0,
            ratio,
            (1.0 - ratio).max(0.0),
            0.0,
            "measured divergence step / estimate, 30 x 30 hexagonal bed settling 0.3 s: at \
             least 1 (the estimate never allows an unstable step)",
        ));
        if name.starts_with("undamped") {
            out.push(check(
                &format!("stable_dt_tight_{name}"),
                1.0,
                ratio,
                ratio - 1.0,
                0.05,
                "measured divergence step / estimate without damping: within 5% (the \
                 estimate is the fastest mode of the packing)",
            ));
        }
    }
    out
}

fn settled_bed() -> Vec<Check> {
    let mut out = Vec::new();
    let mut w = peer_bed(20, 20, Integrator::SymplecticEuler);
    w.run(10_000).expect("bed run");
    let n = w.grain_count();
    let weight: f64 = w.grains.mass[..n].iter().sum::<f64>() * G;
    let ke = w.grains.kinetic_energy() + w.grains.rotational_energy();
    // Bound: kinetic energy per grain below 1e-6 of m g r (speeds below ~0.1 mm/s).
    let bound = 1e-6 * n as f64 * M * G * R;
    out.push(check(
        "settled_bed_at_rest",
        0.0,
        ke,
        ke / bound,
        1.0,
        "20 x 20 peer bed after 1 s: kinetic energy [J], error relative to the bound \
         1e-6 N m g r",
    ));
    let floor = -w.walls[0].load[1];
    out.push(check(
        "settled_bed_floor_load",
        weight,
        floor,
        rel(floor, weight),
        0.01,
        "vertical force of the settled bed on its floor wall [N] vs its weight (side-wall \
         friction carries the rest)",
    ));
    let all: f64 = -w.walls.iter().map(|w| w.load[1]).sum::<f64>();
    out.push(check(
        "settled_bed_wall_loads",
        weight,
        all,
        rel(all, weight),
        1e-6,
        "vertical force on floor and side walls together [N] vs the weight",
    ));
    out
}

// ---------------------------------------------------------------------------------------------
// Determinism and neighbour list.

/// Positions, velocities and spins of the free grains in id order, as bits.
fn state_bits(w: &World) -> Vec<u64> {
    let g = &w.grains;
    let mut out = Vec::with_capacity(5 * g.n_free);
    for i in g.index_by_id() {
        for v in [g.x[i], g.y[i], g.vx[i], g.vy[i], g.omega[i]] {
            out.push(v.to_bits());
        }
    }
    out
}

fn mismatches(a: &[u64], b: &[u64]) -> usize {
    if a.len() != b.len() {
        return a.len().max(b.len());
    }
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

fn thread_determinism() -> Vec<Check> {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        pool.install(|| {
            // 4,900 grains: above the size at which the neighbour rebuild runs in parallel.
            let mut w = peer_bed(70, 70, Integrator::SymplecticEuler);
            w.run(2000).expect("bed run");
            state_bits(&w)
        })
    };
    let one = run(1);
    let mut out = Vec::new();
    for t in [2usize, 3] {
        let other = run(t);
        let m = mismatches(&one, &other) as f64;
        out.push(check(
            &format!("threads_1_vs_{t}"),
            0.0,
            m,
            m,
            0.0,
            "70 x 70 peer bed, 2000 steps: number of position/velocity/spin values (id order) \
             that differ in any bit between 1 thread and this many",
        ));
    }
    // Building the lists before the first step (as `regolith bench` does, to time the steps
    // alone) changes nothing.
    let mut plain = peer_bed(30, 30, Integrator::SymplecticEuler);
    plain.run(300).expect("bed run");
    let mut prebuilt = peer_bed(30, 30, Integrator::SymplecticEuler);
    prebuilt.build_neighbors().expect("a first build");
    prebuilt.run(300).expect("bed run");
    let m = mismatches(&state_bits(&plain), &state_bits(&prebuilt)) as f64;
    out.push(check(
        "lists_built_before_first_step",
        0.0,
        m,
        m,
        0.0,
        "30 x 30 peer bed, 300 steps: values that differ in any bit when the neighbour lists \
         are built before the first step",
    ));
    out
}

/// A random polydisperse bed falling into an open box (grains move: many rebuilds).
fn falling_bed() -> World {
    let spec = BedSpec {
        length: 0.06,
        depth: 0.05,
        radius_min: 0.0015,
        radius_max: 0.0025,
        packing: Packing::Random,
        gap: 0.0,
        seed: 11,
    };
    let mut w = World::new(WorldConfig {
        dt: 1e-4,
        gravity: [0.0, -G],
        material: table_3_2_material(),
        integrator: Integrator::SymplecticEuler,
        skin: None,
    });
    let mut rng = SplitMix::new(3);
    let grains = bed(&spec);
    // Insert in a scrambled order so that a cell reorder really permutes.
    let mut order: Vec<usize> = (0..grains.len()).collect();
    for k in (1..order.len()).rev() {
        let j = (rng.next_u64() % (k as u64 + 1)) as usize;
        order.swap(k, j);
    }
    for k in order {
        let (p, r) = grains[k];
        w.add_grain(Grain {
            pos: [p[0], p[1] + 0.005],
            vel: [0.2 * (rng.uniform() - 0.5), 0.0],
            omega: 0.0,
            radius: r,
            mass: 3200.0 * PI * r * r * 0.1,
        });
    }
    for wall in open_box(0.0, spec.length, 0.0, 0.1) {
        w.add_wall(wall);
    }
    w
}

/// Centre and radius of every element by id.
fn positions_by_id(w: &World) -> Vec<[f64; 3]> {
    let g = &w.grains;
    let mut out = vec![[0.0; 3]; g.len()];
    for k in 0..g.len() {
        out[g.id[k] as usize] = [g.x[k], g.y[k], g.radius[k]];
    }
    out
}

/// Grain pairs and grain-wall contacts that touch at the positions `at` (by id) but are
/// missing from the current neighbour lists (brute force).
fn missing_contacts(w: &World, at: &[[f64; 3]]) -> usize {
    let g = &w.grains;
    let (n, nf) = (g.len(), g.n_free);
    let p = &w.neighbors.pairs;
    let id = |k: u32| g.id[k as usize];
    let listed: std::collections::HashSet<(u32, u32)> =
        p.i.iter()
            .zip(&p.j)
            .map(|(&a, &b)| (id(a).min(id(b)), id(a).max(id(b))))
            .collect();
    let wl = &w.neighbors.walls;
    let listed_w: std::collections::HashSet<(u32, u32)> = wl
        .grain
        .iter()
        .zip(&wl.wall)
        .map(|(&a, &b)| (id(a), b))
        .collect();
    let mut missing = 0;
    for i in 0..n {
        for j in i + 1..n {
            if i >= nf && j >= nf {
                continue;
            }
            let (a, b) = (at[i], at[j]);
            let d2 = (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
            let rs = a[2] + b[2];
            if d2 < rs * rs && !listed.contains(&(i as u32, j as u32)) {
                missing += 1;
            }
        }
        if i < nf {
            for (k, wall) in w.walls.iter().enumerate() {
                if wall.active
                    && wall.distance([at[i][0], at[i][1]]) < at[i][2]
                    && !listed_w.contains(&(i as u32, k as u32))
                {
                    missing += 1;
                }
            }
        }
    }
    missing
}

/// Contact history keyed by grain ids: (pair or wall key) -> (spring_t, spring_r).
fn history(w: &World) -> HashMap<(u32, u32, bool), (f64, f64)> {
    let g = &w.grains;
    let p = &w.neighbors.pairs;
    let mut h = HashMap::new();
    for k in 0..p.i.len() {
        let (a, b) = (g.id[p.i[k] as usize], g.id[p.j[k] as usize]);
        // The rolling angle is antisymmetric in the pair.
        let (key, sr) = if a < b {
            ((a, b, false), p.spring_r[k])
        } else {
            ((b, a, false), -p.spring_r[k])
        };
        h.insert(key, (p.spring_t[k], sr));
    }
    let wl = &w.neighbors.walls;
    for k in 0..wl.grain.len() {
        h.insert(
            (g.id[wl.grain[k] as usize], wl.wall[k], true),
            (wl.spring_t[k], wl.spring_r[k]),
        );
    }
    h
}

fn neighbor_list() -> Vec<Check> {
    let mut out = Vec::new();
    // Brute-force completeness at every force evaluation that uses a list not rebuilt.
    let mut a = falling_bed();
    a.neighbors.reorder_every = 0;
    let mut b = falling_bed();
    b.neighbors.reorder_every = 0;
    let (mut missing, mut checked) = (0usize, 0usize);
    for k in 0..3000 {
        // Symplectic Euler evaluates the forces of a step at the positions it starts from.
        let at = (k % 3 == 0).then(|| positions_by_id(&a));
        a.step().expect("bed run");
        if let Some(at) = at {
            missing += missing_contacts(&a, &at);
            checked += 1;
        }
        b.step().expect("bed run");
        if k % 50 == 0 {
            let (g, walls) = (&mut b.grains, &b.walls);
            b.neighbors.rebuild(g, walls);
        }
    }
    out.push(check(
        "neighbors_complete",
        0.0,
        missing as f64,
        missing as f64,
        0.0,
        &format!(
            "random polydisperse bed falling into a box: touching pairs/wall contacts missing \
             from the list each force evaluation used, brute force O(N^2) at {checked} of them ({} \
             rebuilds)",
            a.neighbors.rebuilds
        ),
    ));
    let m = mismatches(&state_bits(&a), &state_bits(&b)) as f64;
    out.push(check(
        "neighbors_forced_rebuilds_bitwise",
        0.0,
        m,
        m,
        0.0,
        "same bed with an extra list rebuild every 50 steps: values differing in any bit \
         after 3000 steps (history carried, zero-force pairs harmless)",
    ));
    // History across a rebuild that reorders the grains.
    let before = history(&a);
    let loaded = before.values().filter(|v| v.0 != 0.0).count();
    a.neighbors.reorder_every = 1;
    a.neighbors.rebuilds = 0;
    let (g, walls) = (&mut a.grains, &a.walls);
    let reordered = a.neighbors.rebuild(g, walls).is_some();
    let after = history(&a);
    let mut worst = 0.0f64;
    let mut lost = 0usize;
    for (key, v) in &before {
        if v.0 == 0.0 && v.1 == 0.0 {
            continue;
        }
        match after.get(key) {
            Some(w) => worst = worst.max((w.0 - v.0).abs()).max((w.1 - v.1).abs()),
            None => lost += 1,
        }
    }
    let ok = reordered && loaded > 100;
    out.push(check(
        "neighbors_history_across_reorder",
        0.0,
        worst + lost as f64,
        worst + lost as f64 + if ok { 0.0 } else { 1.0 },
        0.0,
        &format!(
            "springs of {loaded} loaded contacts before vs after a rebuild that reordered the \
             grains (reordered: {reordered}): largest change [m] plus contacts lost"
        ),
    ));
    out
}
