//! The RFT load on a body: element forces `dF = stress(beta, gamma) |z| dA` summed over the
//! elements of its outline that lie below a flat free surface and move into the medium
//! (their outward normal along their velocity), with their torque.

use crate::map::Map;
use crate::outline::Outline;

/// Where a body is and how it moves.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// Reference point (the outline's origin) [m].
    pub pos: [f64; 2],
    /// Angle, counter-clockwise [rad].
    pub angle: f64,
    /// Velocity of the reference point [m/s].
    pub vel: [f64; 2],
    /// Angular velocity, counter-clockwise [rad/s].
    pub omega: f64,
}

/// The medium: its maps, the height of its flat free surface and the out-of-plane depth
/// of the 2D scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Medium {
    /// Maps.
    pub map: Map,
    /// Free surface height [m].
    pub surface: f64,
    /// Out-of-plane thickness of the body [m] (an element's area is its length times this).
    pub thickness: f64,
}

/// The medium's load on a body.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Load {
    /// Force [N].
    pub force: [f64; 2],
    /// Torque about the reference point, counter-clockwise [N m].
    pub torque: f64,
    /// Sum of the positive x components of the element forces [N].
    pub gross_x: f64,
    /// The part of `gross_x` on elements of parts other than 0 (a wheel's lugs) [N].
    pub gross_x_parts: f64,
    /// Elements that carried force.
    pub loaded: usize,
}

impl Medium {
    /// The load on `outline` at `pose`. No allocation: one pass over the elements.
    pub fn load(&self, outline: &Outline, pose: &Pose) -> Load {
        let (s, c) = pose.angle.sin_cos();
        let (s2t, c2t) = (2.0 * s * c, c * c - s * s);
        let mut out = Load::default();
        for e in &outline.elements {
            let r = [
                c * e.local[0] - s * e.local[1],
                s * e.local[0] + c * e.local[1],
            ];
            let depth = self.surface - (pose.pos[1] + r[1]);
            if depth <= 0.0 {
                continue;
            }
            let v = [
                pose.vel[0] - pose.omega * r[1],
                pose.vel[1] + pose.omega * r[0],
            ];
            let n = [
                c * e.normal[0] - s * e.normal[1],
                s * e.normal[0] + c * e.normal[1],
            ];
            let vn = v[0] * n[0] + v[1] * n[1];
            if vn <= 0.0 {
                continue;
            }
            let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
            let dir = [v[0] / speed, v[1] / speed];
            let [cb, sb] = e.twice_beta;
            let c2 = cb * c2t - sb * s2t;
            let s2 = sb * c2t + cb * s2t;
            let f = self.map.stress(c2, s2, dir);
            let w = depth * e.length * self.thickness;
            let (fx, fy) = (f[0] * w, f[1] * w);
            out.force[0] += fx;
            out.force[1] += fy;
            out.torque += r[0] * fy - r[1] * fx;
            if fx > 0.0 {
                out.gross_x += fx;
                if e.part > 0 {
                    out.gross_x_parts += fx;
                }
            }
            out.loaded += 1;
        }
        out
    }
}

/// A free rigid body's inertia and the acceleration it gets besides RFT's (gravity), for
/// [`Medium::load_within_yield`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass [kg].
    pub mass: f64,
    /// Moment of inertia about the outline's origin [kg m^2].
    pub inertia: f64,
    /// Acceleration of the step besides RFT's [m/s^2].
    pub accel: [f64; 2],
}

impl Medium {
    /// The load on a free rigid body over a step `dt` [s], as a plastic yield law gives it:
    /// RFT's load is the yield value, reached only while the body moves. The load is taken
    /// at the velocity the step would reach without it (so a body at rest that the step
    /// would push in sees the medium's yield load), and scaled down, when its impulse would
    /// do more than stop that motion, to the impulse that stops it (the one that takes the
    /// most kinetic energy): a body at rest then gets only the load that balances it. A body
    /// moving faster than the load can stop in one step, or a load that does no negative
    /// work on the motion, is left whole.
    pub fn load_within_yield(
        &self,
        outline: &Outline,
        pose: &Pose,
        body: &Inertia,
        dt: f64,
    ) -> Load {
        let ahead = Pose {
            vel: [
                pose.vel[0] + body.accel[0] * dt,
                pose.vel[1] + body.accel[1] * dt,
            ],
            ..*pose
        };
        let mut load = self.load(outline, &ahead);
        let [fx, fy] = load.force;
        let power = fx * ahead.vel[0] + fy * ahead.vel[1] + load.torque * ahead.omega;
        let weighed = (fx * fx + fy * fy) / body.mass + load.torque.powi(2) / body.inertia;
        // A load that does no negative work on the motion cannot overshoot stopping it.
        if power < 0.0 && weighed > 0.0 {
            let stop = -power / (dt * weighed);
            if stop < 1.0 {
                load.force = [fx * stop, fy * stop];
                load.torque *= stop;
                load.gross_x *= stop;
                load.gross_x_parts *= stop;
            }
        }
        load
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Map;

    fn medium() -> Medium {
        Medium {
            map: Map::generic(1.0e5),
            surface: 0.0,
            thickness: 0.1,
        }
    }

    /// A plate `w` wide and 1 mm thick, centred at the origin.
    fn plate(w: f64, vertical: bool) -> Outline {
        let (a, b) = if vertical {
            (0.0005, 0.5 * w)
        } else {
            (0.5 * w, 0.0005)
        };
        Outline::polygon(&[[-a, -b], [a, -b], [a, b], [-a, b]], 0.0005)
    }

    #[test]
    fn horizontal_plate_pushed_down() {
        let m = medium();
        let o = plate(0.02, false);
        let depth = 0.05;
        let l = m.load(
            &o,
            &Pose {
                pos: [0.0, -depth],
                vel: [0.0, -0.01],
                ..Default::default()
            },
        );
        // Only the bottom face leads (the ends move along themselves): zeta |z| A, with the
        // bottom face 0.5 mm below the centre.
        let expect = 1.0e5 * (depth + 0.0005) * 0.02 * 0.1;
        assert!((l.force[1] - expect).abs() < 1e-9 * expect, "{l:?}");
        assert!(l.force[0].abs() < 1e-9 * expect);
        assert!(l.torque.abs() < 1e-9 * expect);
    }

    /// Within the yield value, a plate at rest deep enough to carry more than its weight
    /// gets exactly its weight's worth over the step; one moving down fast gets the whole
    /// yield load; one too shallow to carry its weight gets all the medium has.
    #[test]
    fn load_within_yield_balances_a_body_at_rest_and_spares_a_moving_one() {
        let m = medium();
        let o = plate(0.02, false);
        let body = Inertia {
            mass: 0.1,
            inertia: 1e-5,
            accel: [0.0, -9.81],
        };
        let (dt, weight) = (1e-3, 0.1 * 9.81);
        let at = |depth: f64, vy: f64| Pose {
            pos: [0.0, -depth],
            vel: [0.0, vy],
            ..Default::default()
        };
        let full = |depth: f64| m.load(&o, &at(depth, -1.0)).force[1];
        // 5 cm deep the yield load is about 10 N, ten times the weight.
        assert!(full(0.05) > 5.0 * weight);
        let rest = m.load_within_yield(&o, &at(0.05, 0.0), &body, dt);
        assert!((rest.force[1] - weight).abs() < 1e-9 * weight, "{rest:?}");
        assert!(rest.force[0].abs() < 1e-12 && rest.torque.abs() < 1e-12);
        // Moving down at 1 m/s: the load cannot stop it in a step, and is left whole.
        let fast = m.load_within_yield(&o, &at(0.05, -1.0), &body, dt);
        assert_eq!(fast.force, m.load(&o, &at(0.05, -1.0)).force);
        // 0.1 mm deep the medium carries less than the weight: all of it.
        let shallow = m.load_within_yield(&o, &at(0.0001, 0.0), &body, dt);
        assert!(full(0.0001) < weight);
        assert!((shallow.force[1] - full(0.0001)).abs() < 1e-12);
        // Rising slowly, its top face leads: the load that would throw it back down is cut
        // to the one that stops it within the step.
        let up = m.load_within_yield(&o, &at(0.05, 0.01), &body, dt);
        let whole = m.load(&o, &at(0.05, 0.01)).force[1];
        assert!(
            0.01 + (whole / body.mass + body.accel[1]) * dt < -0.01,
            "{whole}"
        );
        let after = 0.01 + (up.force[1] / body.mass + body.accel[1]) * dt;
        assert!(after.abs() < 1e-12, "{after} m/s after the step");
    }

    #[test]
    fn force_is_linear_in_depth_for_a_vertical_plate() {
        let m = medium();
        let o = plate(0.02, true);
        let fx = |d: f64| {
            m.load(
                &o,
                &Pose {
                    pos: [0.0, -d],
                    vel: [0.01, 0.0],
                    ..Default::default()
                },
            )
            .force[0]
        };
        let (f1, f2, f3) = (fx(0.05), fx(0.10), fx(0.15));
        assert!(f1 < 0.0, "resists motion to the right");
        assert!(((f3 - f2) - (f2 - f1)).abs() < 1e-9 * f1.abs());
        // Slope: alpha_x(pi/2, 0) x area per metre of depth.
        let (ax, _) = m.map.alpha(std::f64::consts::FRAC_PI_2, 0.0);
        let slope = (f2 - f1) / 0.05;
        assert!(
            (slope + ax * 0.02 * 0.1).abs() < 1e-6 * slope.abs(),
            "{slope} {ax}"
        );
    }

    #[test]
    fn nothing_above_the_surface_or_when_pulled_out() {
        let m = medium();
        let o = plate(0.02, false);
        let above = m.load(
            &o,
            &Pose {
                pos: [0.0, 0.01],
                vel: [0.0, -1.0],
                ..Default::default()
            },
        );
        assert_eq!(above, Load::default());
        // Pulled straight up below the surface: only the top face leads.
        let up = m.load(
            &o,
            &Pose {
                pos: [0.0, -0.05],
                vel: [0.0, 1.0],
                ..Default::default()
            },
        );
        assert!(up.force[1] < 0.0);
    }

    #[test]
    fn a_turning_body_feels_the_torque_of_its_forces() {
        let m = medium();
        // A vertical bar hanging from a pivot at the surface, turning counter-clockwise: its
        // tip moves right, the grains push it left below the pivot: torque clockwise (< 0).
        let o = Outline::polygon(
            &[[-0.005, -0.1], [0.005, -0.1], [0.005, 0.0], [-0.005, 0.0]],
            0.001,
        );
        let l = m.load(
            &o,
            &Pose {
                omega: 1.0,
                ..Default::default()
            },
        );
        assert!(l.force[0] < 0.0 && l.torque < 0.0, "{l:?}");
    }
}
