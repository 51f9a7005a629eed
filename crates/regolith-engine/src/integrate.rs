//! Integrators (the stages around the force evaluation). Each integrator has a `pre_force`
//! stage (before neighbour update and forces) and a `post_force` stage (after forces and
//! drives), so that nothing needs to compute forces inside an integrator. All act on the free
//! grains only; bodies are advanced by [`crate::bodies::Body::advance`].

use crate::grains::Grains;
use crate::team;

/// Scenario keyword of each integrator.
pub const INTEGRATOR_NAMES: [&str; 4] = [
    "symplectic_euler",
    "velocity_verlet",
    "forward_euler",
    "gear",
];

/// Time integrator of the free grains.
#[derive(Clone, Debug)]
pub enum Integrator {
    /// Semi-implicit (symplectic) Euler: v += a dt, then x += v dt. First order, symplectic,
    /// one force evaluation; the default, as in most DEM codes.
    SymplecticEuler,
    /// Velocity Verlet (seed Eq. 2.22-2.23, kick-drift-kick): second order, symplectic.
    VelocityVerlet,
    /// Forward Euler (seed Eq. 2.20-2.21): x += v dt with the old velocity. First order and
    /// not symplectic: energy grows without damping. Kept for comparison with the seed.
    ForwardEuler,
    /// Gear's predictor-corrector with 5 values (seed Eq. 2.26-2.36, corrector divided by dt
    /// and dt^2 where the seed misprints t). Fourth-order predictor.
    Gear(Box<GearState>),
}

/// Higher derivatives carried by the Gear integrator per grain: acceleration, its first (b)
/// and second (c) time derivatives, for x, y and rotation.
#[derive(Clone, Debug, Default)]
pub struct GearState {
    a: [Vec<f64>; 3],
    b: [Vec<f64>; 3],
    c: [Vec<f64>; 3],
}

impl Integrator {
    /// Integrator by scenario keyword.
    pub fn from_name(name: &str) -> Option<Integrator> {
        Some(match name {
            "symplectic_euler" => Integrator::SymplecticEuler,
            "velocity_verlet" => Integrator::VelocityVerlet,
            "forward_euler" => Integrator::ForwardEuler,
            "gear" => Integrator::Gear(Box::default()),
            _ => return None,
        })
    }

    /// Scenario keyword.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::SymplecticEuler => INTEGRATOR_NAMES[0],
            Integrator::VelocityVerlet => INTEGRATOR_NAMES[1],
            Integrator::ForwardEuler => INTEGRATOR_NAMES[2],
            Integrator::Gear(_) => INTEGRATOR_NAMES[3],
        }
    }

    /// Stage before the force evaluation.
    pub fn pre_force(&mut self, g: &mut Grains, gravity: [f64; 2], dt: f64) {
        match self {
            Integrator::SymplecticEuler | Integrator::ForwardEuler => {}
            // Half kick with the forces of the last evaluation, then drift.
            Integrator::VelocityVerlet => kick_and_drift(g, gravity, 0.5 * dt, dt),
            Integrator::Gear(s) => {
                s.ensure(g, gravity);
                let (dt2, dt3, dt4) = (dt * dt / 2.0, dt * dt * dt / 6.0, dt.powi(4) / 24.0);
                team::map_items(gear_axes(g, s, gravity), |c| {
                    let with_pos = !c.p.is_empty();
                    for k in 0..c.v.len() {
                        let (a, b, cc) = (c.a[k], c.b[k], c.c[k]);
                        if with_pos {
                            c.p[k] += c.v[k] * dt + a * dt2 + b * dt3 + cc * dt4;
                        }
                        c.v[k] += a * dt + b * dt2 + cc * dt3;
                        c.a[k] += b * dt + cc * dt2;
                        c.b[k] += cc * dt;
                    }
                });
            }
        }
    }

    /// Stage after the force evaluation.
    pub fn post_force(&mut self, g: &mut Grains, gravity: [f64; 2], dt: f64) {
        match self {
            Integrator::SymplecticEuler => kick_and_drift(g, gravity, dt, dt),
            Integrator::ForwardEuler => {
                team::map_items(kinematics(g), |c| {
                    for k in 0..c.x.len() {
                        c.x[k] += dt * c.vx[k];
                        c.y[k] += dt * c.vy[k];
                        c.vx[k] += dt * (c.fx[k] * c.im[k] + gravity[0]);
                        c.vy[k] += dt * (c.fy[k] * c.im[k] + gravity[1]);
                        c.w[k] += dt * c.t[k] * c.ii[k];
                    }
                });
            }
            Integrator::VelocityVerlet => {
                let h = 0.5 * dt;
                team::map_items(kinematics(g), |c| {
                    for k in 0..c.x.len() {
                        c.vx[k] += h * (c.fx[k] * c.im[k] + gravity[0]);
                        c.vy[k] += h * (c.fy[k] * c.im[k] + gravity[1]);
                        c.w[k] += h * c.t[k] * c.ii[k];
                    }
                });
            }
            Integrator::Gear(s) => {
                // Corrector coefficients for a second-order equation, 5 values (Gear 1971):
                // (19/120, 3/4, 1, 1/2, 1/12) on the scaled derivatives, i.e. the seed's
                // 19/240 dt^2, 3/8 dt, 1, 3/(2 dt), 1/dt^2 on the acceleration error.
                let (c0, c1, c3, c4) = (
                    19.0 / 240.0 * dt * dt,
                    3.0 / 8.0 * dt,
                    1.5 / dt,
                    1.0 / (dt * dt),
                );
                team::map_items(gear_axes(g, s, gravity), |c| {
                    let with_pos = !c.p.is_empty();
                    for k in 0..c.v.len() {
                        let a_new = c.f[k] * c.inv[k] + c.g0;
                        let da = a_new - c.a[k];
                        if with_pos {
                            c.p[k] += c0 * da;
                        }
                        c.v[k] += c1 * da;
                        c.a[k] = a_new;
                        c.b[k] += c3 * da;
                        c.c[k] += c4 * da;
                    }
                });
            }
        }
    }

    /// Called when the free grains were reordered (`order[k]` = old index of new grain k).
    pub fn permute(&mut self, order: &[u32]) {
        if let Integrator::Gear(s) = self {
            for v in s.a.iter_mut().chain(s.b.iter_mut()).chain(s.c.iter_mut()) {
                if v.len() == order.len() {
                    let moved: Vec<f64> = order.iter().map(|&o| v[o as usize]).collect();
                    *v = moved;
                }
            }
        }
    }
}

impl GearState {
    fn ensure(&mut self, g: &Grains, gravity: [f64; 2]) {
        let n = g.n_free;
        if self.a[0].len() != n {
            // Start from the accelerations of the last force evaluation (the world evaluates
            // the initial state before the first step) and zero higher derivatives.
            let acc = |f: &[f64], inv: &[f64], g0: f64| -> Vec<f64> {
                f[..n]
                    .iter()
                    .zip(&inv[..n])
                    .map(|(f, i)| f * i + g0)
                    .collect()
            };
            self.a = [
                acc(&g.fx, &g.inv_mass, gravity[0]),
                acc(&g.fy, &g.inv_mass, gravity[1]),
                acc(&g.torque, &g.inv_inertia, 0.0),
            ];
            self.b = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
            self.c = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        }
    }
}

/// Free grains per task of the integrator loops.
const CHUNK: usize = 1024;

/// One chunk of the free grains' kinematics and the forces acting on them.
struct Kinematics<'a> {
    x: &'a mut [f64],
    y: &'a mut [f64],
    vx: &'a mut [f64],
    vy: &'a mut [f64],
    w: &'a mut [f64],
    fx: &'a [f64],
    fy: &'a [f64],
    t: &'a [f64],
    im: &'a [f64],
    ii: &'a [f64],
}

/// The free grains cut into chunks (the team runs one per task).
fn kinematics(g: &mut Grains) -> Vec<Kinematics<'_>> {
    let n = g.n_free;
    let mut x = g.x[..n].chunks_mut(CHUNK);
    let mut y = g.y[..n].chunks_mut(CHUNK);
    let mut vx = g.vx[..n].chunks_mut(CHUNK);
    let mut vy = g.vy[..n].chunks_mut(CHUNK);
    let mut w = g.omega[..n].chunks_mut(CHUNK);
    let mut fx = g.fx[..n].chunks(CHUNK);
    let mut fy = g.fy[..n].chunks(CHUNK);
    let mut t = g.torque[..n].chunks(CHUNK);
    let mut im = g.inv_mass[..n].chunks(CHUNK);
    let mut ii = g.inv_inertia[..n].chunks(CHUNK);
    (0..n.div_ceil(CHUNK))
        .map(|_| Kinematics {
            x: x.next().unwrap_or_default(),
            y: y.next().unwrap_or_default(),
            vx: vx.next().unwrap_or_default(),
            vy: vy.next().unwrap_or_default(),
            w: w.next().unwrap_or_default(),
            fx: fx.next().unwrap_or_default(),
            fy: fy.next().unwrap_or_default(),
            t: t.next().unwrap_or_default(),
            im: im.next().unwrap_or_default(),
            ii: ii.next().unwrap_or_default(),
        })
        .collect()
}

/// Kicks the velocities by `kick` [s] of the current forces, then drifts the positions by
/// `drift` [s] with the new velocities (symplectic Euler: both dt; Verlet's first half: dt/2
/// and dt).
fn kick_and_drift(g: &mut Grains, gravity: [f64; 2], kick: f64, drift: f64) {
    team::map_items(kinematics(g), |c| {
        for k in 0..c.x.len() {
            c.vx[k] += kick * (c.fx[k] * c.im[k] + gravity[0]);
            c.vy[k] += kick * (c.fy[k] * c.im[k] + gravity[1]);
            c.w[k] += kick * c.t[k] * c.ii[k];
            c.x[k] += drift * c.vx[k];
            c.y[k] += drift * c.vy[k];
        }
    });
}

/// One chunk of one axis of Gear's state: position (empty for the spin), velocity, the
/// scaled higher derivatives, and the force and inverse inertia that give the acceleration.
struct GearAxis<'a> {
    p: &'a mut [f64],
    v: &'a mut [f64],
    a: &'a mut [f64],
    b: &'a mut [f64],
    c: &'a mut [f64],
    f: &'a [f64],
    inv: &'a [f64],
    /// Gravity along this axis [m/s^2].
    g0: f64,
}

/// The three axes (x, y, spin) of Gear's state cut into chunks, all in one list so that one
/// team loop covers them.
fn gear_axes<'a>(g: &'a mut Grains, s: &'a mut GearState, gravity: [f64; 2]) -> Vec<GearAxis<'a>> {
    let n = g.n_free;
    let [ax, ay, aw] = &mut s.a;
    let [bx, by, bw] = &mut s.b;
    let [cx, cy, cw] = &mut s.c;
    [
        GearAxis {
            p: &mut g.x[..n],
            v: &mut g.vx[..n],
            a: ax,
            b: bx,
            c: cx,
            f: &g.fx[..n],
            inv: &g.inv_mass[..n],
            g0: gravity[0],
        },
        GearAxis {
            p: &mut g.y[..n],
            v: &mut g.vy[..n],
            a: ay,
            b: by,
            c: cy,
            f: &g.fy[..n],
            inv: &g.inv_mass[..n],
            g0: gravity[1],
        },
        GearAxis {
            p: &mut [],
            v: &mut g.omega[..n],
            a: aw,
            b: bw,
            c: cw,
            f: &g.torque[..n],
            inv: &g.inv_inertia[..n],
            g0: 0.0,
        },
    ]
    .into_iter()
    .flat_map(GearAxis::chunks)
    .collect()
}

impl<'a> GearAxis<'a> {
    /// This axis cut into chunks of `CHUNK` grains.
    fn chunks(self) -> Vec<GearAxis<'a>> {
        let mut p = self.p.chunks_mut(CHUNK);
        let mut a = self.a.chunks_mut(CHUNK);
        let mut b = self.b.chunks_mut(CHUNK);
        let mut c = self.c.chunks_mut(CHUNK);
        let mut f = self.f.chunks(CHUNK);
        let mut inv = self.inv.chunks(CHUNK);
        self.v
            .chunks_mut(CHUNK)
            .map(|v| GearAxis {
                p: p.next().unwrap_or_default(),
                v,
                a: a.next().unwrap_or_default(),
                b: b.next().unwrap_or_default(),
                c: c.next().unwrap_or_default(),
                f: f.next().unwrap_or_default(),
                inv: inv.next().unwrap_or_default(),
                g0: self.g0,
            })
            .collect()
    }
}
