//! Integrators (the stages around the force evaluation). Each integrator has a `pre_force`
//! stage (before neighbour update and forces) and a `post_force` stage (after forces and
//! drives), so that nothing needs to compute forces inside an integrator. All act on the free
//! grains only; bodies are advanced by [`crate::bodies::Body::advance`].

use crate::grains::Grains;
use rayon::prelude::*;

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
        let n = g.n_free;
        match self {
            Integrator::SymplecticEuler | Integrator::ForwardEuler => {}
            Integrator::VelocityVerlet => {
                // Half kick with the forces of the last evaluation, then drift.
                let h = 0.5 * dt;
                (
                    &mut g.x[..n],
                    &mut g.y[..n],
                    &mut g.vx[..n],
                    &mut g.vy[..n],
                    &mut g.omega[..n],
                    (&g.fx[..n], &g.fy[..n], &g.torque[..n]),
                    (&g.inv_mass[..n], &g.inv_inertia[..n]),
                )
                    .into_par_iter()
                    .with_min_len(1024)
                    .for_each(|(x, y, vx, vy, w, (fx, fy, t), (im, ii))| {
                        *vx += h * (fx * im + gravity[0]);
                        *vy += h * (fy * im + gravity[1]);
                        *w += h * t * ii;
                        *x += dt * *vx;
                        *y += dt * *vy;
                    });
            }
            Integrator::Gear(s) => {
                s.ensure(g, gravity);
                let (dt2, dt3, dt4) = (dt * dt / 2.0, dt * dt * dt / 6.0, dt.powi(4) / 24.0);
                let [ax, ay, aw] = &mut s.a;
                let [bx, by, bw] = &mut s.b;
                let [cx, cy, cw] = &mut s.c;
                let predict =
                    |p: &mut f64, v: &mut f64, a: &mut f64, b: &mut f64, c: f64, with_pos: bool| {
                        if with_pos {
                            *p += *v * dt + *a * dt2 + *b * dt3 + c * dt4;
                        }
                        *v += *a * dt + *b * dt2 + c * dt3;
                        *a += *b * dt + c * dt2;
                        *b += c * dt;
                    };
                (
                    &mut g.x[..n],
                    &mut g.vx[..n],
                    &mut ax[..],
                    &mut bx[..],
                    &cx[..],
                )
                    .into_par_iter()
                    .with_min_len(1024)
                    .for_each(|(p, v, a, b, c)| predict(p, v, a, b, *c, true));
                (
                    &mut g.y[..n],
                    &mut g.vy[..n],
                    &mut ay[..],
                    &mut by[..],
                    &cy[..],
                )
                    .into_par_iter()
                    .with_min_len(1024)
                    .for_each(|(p, v, a, b, c)| predict(p, v, a, b, *c, true));
                (&mut g.omega[..n], &mut aw[..], &mut bw[..], &cw[..])
                    .into_par_iter()
                    .with_min_len(1024)
                    .for_each(|(v, a, b, c)| {
                        let mut p = 0.0;
                        predict(&mut p, v, a, b, *c, false)
                    });
            }
        }
    }

    /// Stage after the force evaluation.
    pub fn post_force(&mut self, g: &mut Grains, gravity: [f64; 2], dt: f64) {
        let n = g.n_free;
        let kinematics = (
            &mut g.x[..n],
            &mut g.y[..n],
            &mut g.vx[..n],
            &mut g.vy[..n],
            &mut g.omega[..n],
            (&g.fx[..n], &g.fy[..n], &g.torque[..n]),
            (&g.inv_mass[..n], &g.inv_inertia[..n]),
        );
        match self {
            Integrator::SymplecticEuler => kinematics.into_par_iter().with_min_len(1024).for_each(
                |(x, y, vx, vy, w, (fx, fy, t), (im, ii))| {
                    *vx += dt * (fx * im + gravity[0]);
                    *vy += dt * (fy * im + gravity[1]);
                    *w += dt * t * ii;
                    *x += dt * *vx;
                    *y += dt * *vy;
                },
            ),
            Integrator::ForwardEuler => kinematics.into_par_iter().with_min_len(1024).for_each(
                |(x, y, vx, vy, w, (fx, fy, t), (im, ii))| {
                    *x += dt * *vx;
                    *y += dt * *vy;
                    *vx += dt * (fx * im + gravity[0]);
                    *vy += dt * (fy * im + gravity[1]);
                    *w += dt * t * ii;
                },
            ),
            Integrator::VelocityVerlet => {
                let h = 0.5 * dt;
                kinematics.into_par_iter().with_min_len(1024).for_each(
                    |(_, _, vx, vy, w, (fx, fy, t), (im, ii))| {
                        *vx += h * (fx * im + gravity[0]);
                        *vy += h * (fy * im + gravity[1]);
                        *w += h * t * ii;
                    },
                )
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
                let [ax, ay, aw] = &mut s.a;
                let [bx, by, bw] = &mut s.b;
                let [cx, cy, cw] = &mut s.c;
                let correct = |p: &mut f64,
                               v: &mut f64,
                               a: &mut f64,
                               b: &mut f64,
                               c: &mut f64,
                               a_new: f64| {
                    let da = a_new - *a;
                    *p += c0 * da;
                    *v += c1 * da;
                    *a = a_new;
                    *b += c3 * da;
                    *c += c4 * da;
                };
                let (x, y, vx, vy, w, (fx, fy, t), (im, ii)) = kinematics;
                (x, vx, &mut ax[..], &mut bx[..], &mut cx[..], (fx, im))
                    .into_par_iter()
                    .with_min_len(1024)
                    .for_each(|(p, v, a, b, c, (f, im))| {
                        correct(p, v, a, b, c, f * im + gravity[0])
                    });
                (y, vy, &mut ay[..], &mut by[..], &mut cy[..], (fy, im))
                    .into_par_iter()
                    .with_min_len(1024)
                    .for_each(|(p, v, a, b, c, (f, im))| {
                        correct(p, v, a, b, c, f * im + gravity[1])
                    });
                (w, &mut aw[..], &mut bw[..], &mut cw[..], (t, ii))
                    .into_par_iter()
                    .with_min_len(1024)
                    .for_each(|(v, a, b, c, (t, ii))| {
                        let mut p = 0.0;
                        correct(&mut p, v, a, b, c, t * ii)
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
