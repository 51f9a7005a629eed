//! RFT's own time step. RFT resolves no grain contacts, so the DEM's step (a fraction of a
//! contact's period) is far finer than its load needs. A prediction steps at the largest
//! step that
//!
//! - (a) moves no element more than [`CFL`] of its length per step (the load is resolved
//!   element by element; a faster body takes a smaller step),
//! - (b) resolves the oscillation of each free degree of freedom on the RFT load: at most
//!   [`PERIOD_FRACTION`] of `sqrt(m / k)`, the fraction the DEM recommends for its contacts,
//!   with `k` the load's derivative with respect to that coordinate for the outline fully
//!   submerged (the stiffest it gets: the load is linear in depth),
//! - (c) divides the output interval (rows fall where the DEM's do), and
//! - (d) is never smaller than the scenario's `dt`.
//!
//! Speeds of free motion are not known before the run: [`Step::speed_ok`] checks the fastest
//! element speed the run reached, and the prediction is run again at a smaller step when it
//! broke (a).

use crate::body::{Medium, Pose};
use crate::outline::Outline;

/// The largest fraction of its length an element moves in one step.
pub const CFL: f64 = 0.5;

/// The largest step as a fraction of `sqrt(m / k)` (the DEM's recommended bound: 0.2 of the
/// critical step of seed Eq. 2.37).
pub const PERIOD_FRACTION: f64 = 0.2;

/// Angles at which the stiffness of an outline is sampled (its largest value is taken).
const ANGLES: usize = 72;

/// A chosen step and the criteria it was chosen by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// The step [s].
    pub dt: f64,
    /// Element length [m] of criterion (a).
    pub h: f64,
    /// Output interval [s] of criterion (c).
    pub interval: f64,
    /// The scenario's step [s] of criterion (d).
    pub floor: f64,
    /// Whether the step was forced (no criterion applied).
    pub forced: bool,
}

impl Step {
    /// The step for elements `h` long, a fastest element speed `v_max` [m/s] (0 when not
    /// known), free degrees of freedom of (mass or inertia, stiffness) `modes`, rows every
    /// `interval` and the scenario's step `floor` [s].
    pub fn choose(h: f64, v_max: f64, modes: &[(f64, f64)], interval: f64, floor: f64) -> Self {
        let mut limit = cfl_limit(h, v_max);
        for &(m, k) in modes {
            if k > 0.0 {
                limit = limit.min(PERIOD_FRACTION * (m / k).sqrt());
            }
        }
        Step {
            dt: divide(limit, interval, floor),
            h,
            interval,
            floor,
            forced: false,
        }
    }

    /// A step given by the user, `dt` [s], used as it is.
    pub fn forced(dt: f64, interval: f64) -> Self {
        Step {
            dt,
            h: f64::NAN,
            interval,
            floor: dt,
            forced: true,
        }
    }

    /// This step's criteria with the step `dt` [s] (a step that some other rule fixes).
    pub fn with_dt(&self, dt: f64) -> Self {
        Step { dt, ..*self }
    }

    /// Whether an element speed of `v` [m/s] keeps criterion (a) at this step.
    pub fn speed_ok(&self, v: f64) -> bool {
        self.forced || self.dt == self.floor || v * self.dt <= CFL * self.h * (1.0 + 1e-12)
    }

    /// This step made smaller to keep criterion (a) at element speed `v` [m/s].
    pub fn for_speed(&self, v: f64) -> Self {
        Step {
            dt: divide(self.dt.min(cfl_limit(self.h, v)), self.interval, self.floor),
            ..*self
        }
    }

    /// Steps between rows.
    pub fn every(&self) -> u64 {
        ((self.interval / self.dt).round() as u64).max(1)
    }
}

/// Criterion (a): the step that moves an element `h` long at `v` [m/s] by [`CFL`] of its
/// length (unbounded when `v` is 0).
fn cfl_limit(h: f64, v: f64) -> f64 {
    if v > 0.0 {
        CFL * h / v
    } else {
        f64::INFINITY
    }
}

/// Criteria (c) and (d): the largest `interval / n` (n = 1, 2, ...) not above `limit`, or
/// `floor` if that is larger.
pub fn divide(limit: f64, interval: f64, floor: f64) -> f64 {
    let n = (interval / limit).ceil().max(1.0);
    (interval / n).max(floor)
}

/// Stiffness of the vertical degree of freedom [N/m]: the derivative with depth of the
/// vertical load on `outline` fully submerged in `medium` and moving straight down, the
/// largest over the body's angles.
pub fn vertical_stiffness(medium: &Medium, outline: &Outline) -> f64 {
    let reach = reach(outline);
    let below = |angle: f64, depth: f64| {
        let pose = Pose {
            pos: [0.0, medium.surface - reach - depth],
            angle,
            vel: [0.0, -1.0],
            omega: 0.0,
        };
        medium.load(outline, &pose).force[1]
    };
    sampled_angles()
        .map(|a| below(a, 1.0) - below(a, 0.0))
        .fold(0.0, f64::max)
}

/// Stiffness of the rotation [N m/rad], bounded: turning by `d theta` moves an element at
/// `r` from the reference point by `|r| d theta` in depth at most, which changes its force by
/// its stress times `|r| d theta` and the torque by `|r|` times that. Summed over the
/// elements that lead in a forward (clockwise) turn, the largest over the body's angles.
pub fn rotational_stiffness(medium: &Medium, outline: &Outline) -> f64 {
    sampled_angles()
        .map(|angle| {
            let (s, c) = angle.sin_cos();
            let (s2t, c2t) = (2.0 * s * c, c * c - s * s);
            outline
                .elements
                .iter()
                .map(|e| {
                    let r = [
                        c * e.local[0] - s * e.local[1],
                        s * e.local[0] + c * e.local[1],
                    ];
                    let n = [
                        c * e.normal[0] - s * e.normal[1],
                        s * e.normal[0] + c * e.normal[1],
                    ];
                    // Velocity of a clockwise turn at unit rate: (r_y, -r_x).
                    let v = [r[1], -r[0]];
                    let r2 = r[0] * r[0] + r[1] * r[1];
                    let speed = r2.sqrt();
                    // Leading by more than rounding (a rim's elements move along themselves).
                    if v[0] * n[0] + v[1] * n[1] <= 1e-9 * speed {
                        return 0.0;
                    }
                    let [cb, sb] = e.twice_beta;
                    let f = medium.map.stress(
                        cb * c2t - sb * s2t,
                        sb * c2t + cb * s2t,
                        [v[0] / speed, v[1] / speed],
                    );
                    (f[0] * f[0] + f[1] * f[1]).sqrt() * e.length * medium.thickness * r2
                })
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

/// Fastest sinking speed [m/s] of `outline` (at angle 0, its reference point free in y,
/// `mass` [kg]) let go on the surface under `load` [N]: below the depth `d` where the medium
/// carries `load` ([`carrying_depth`]) it has gained at most the load's work `load d` (the
/// medium only takes energy), beyond it the medium slows it down, so the speed is at most
/// `sqrt(2 load d / mass)`.
pub fn settle_speed(medium: &Medium, outline: &Outline, load: f64, mass: f64) -> f64 {
    (2.0 * load.max(0.0) * carrying_depth(medium, outline, load) / mass).sqrt()
}

/// Depth [m] of the lowest element of `outline` (at angle 0) at which the medium carries
/// `load` [N] against motion into it: where a quasi-static settle under `load` comes to
/// rest (0 for no load).
pub fn carrying_depth(medium: &Medium, outline: &Outline, load: f64) -> f64 {
    let lowest = outline
        .elements
        .iter()
        .map(|e| e.local[1])
        .fold(f64::INFINITY, f64::min);
    let carried = |depth: f64| {
        let pose = Pose {
            pos: [0.0, medium.surface - lowest - depth],
            vel: [0.0, -1.0],
            ..Default::default()
        };
        medium.load(outline, &pose).force[1]
    };
    if load.is_nan() || load <= 0.0 {
        return 0.0;
    }
    let mut hi = reach(outline).max(f64::MIN_POSITIVE);
    for _ in 0..64 {
        if carried(hi) >= load {
            break;
        }
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if carried(mid) >= load {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Fastest speed of an element of `outline` [m/s] for a reference point moving at `vel`
/// [m/s] and turning at `omega` [rad/s] (a bound: `|vel| + |omega| reach`).
pub fn element_speed(outline_reach: f64, vel: [f64; 2], omega: f64) -> f64 {
    (vel[0] * vel[0] + vel[1] * vel[1]).sqrt() + omega.abs() * outline_reach
}

/// Farthest element midpoint from the reference point [m].
pub fn reach(outline: &Outline) -> f64 {
    outline
        .elements
        .iter()
        .map(|e| (e.local[0] * e.local[0] + e.local[1] * e.local[1]).sqrt())
        .fold(0.0, f64::max)
}

fn sampled_angles() -> impl Iterator<Item = f64> {
    (0..ANGLES).map(|k| std::f64::consts::TAU * k as f64 / ANGLES as f64)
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

    #[test]
    fn the_step_divides_the_interval_and_keeps_to_the_floor() {
        let s = Step::choose(0.002, 1.0, &[], 0.01, 1e-4);
        // CFL: 0.5 * 0.002 / 1 = 1e-3, which divides 0.01.
        assert!((s.dt - 1e-3).abs() < 1e-15, "{}", s.dt);
        let s = Step::choose(0.002, 0.25, &[], 0.01, 1e-4);
        // 4e-3 does not divide 0.01: 0.01 / 3.
        assert!((s.dt - 0.01 / 3.0).abs() < 1e-15, "{}", s.dt);
        assert_eq!(s.every(), 3);
        // Slow: the interval itself; very fast: the scenario's step.
        assert_eq!(Step::choose(0.002, 1e-6, &[], 0.01, 1e-4).dt, 0.01);
        assert_eq!(Step::choose(0.002, 1e3, &[], 0.01, 1e-4).dt, 1e-4);
    }

    #[test]
    fn a_faster_body_or_a_stiffer_mode_gets_a_smaller_step() {
        let slow = Step::choose(0.002, 0.5, &[], 0.01, 1e-5);
        let fast = Step::choose(0.002, 2.0, &[], 0.01, 1e-5);
        assert!(fast.dt < slow.dt, "{} {}", fast.dt, slow.dt);
        let soft = Step::choose(0.002, 0.0, &[(0.5, 1e3)], 0.01, 1e-5);
        let stiff = Step::choose(0.002, 0.0, &[(0.5, 1e5)], 0.01, 1e-5);
        assert!(stiff.dt < soft.dt);
        assert!(stiff.dt <= PERIOD_FRACTION * (0.5f64 / 1e5).sqrt());
        // The speed check: a run that went faster than the step allows asks for a smaller
        // one that keeps to (a).
        assert!(slow.speed_ok(0.5) && !slow.speed_ok(2.0));
        let again = slow.for_speed(2.0);
        assert!(again.speed_ok(2.0) && again.dt < slow.dt);
    }

    #[test]
    fn vertical_stiffness_of_a_plate_is_zeta_times_its_area() {
        // A horizontal plate 2 cm wide: only its bottom face leads moving down; turned, its
        // top face does: zeta * width * thickness at every angle that keeps it horizontal.
        let o = Outline::polygon(
            &[
                [-0.01, -0.0005],
                [0.01, -0.0005],
                [0.01, 0.0005],
                [-0.01, 0.0005],
            ],
            0.001,
        );
        let k = vertical_stiffness(&medium(), &o);
        let expect = 1.0e5 * 0.02 * 0.1;
        // Largest over angles: at least the horizontal plate's (tilted it presents its
        // ends too, which are no wider than the plate is thick).
        assert!(
            k >= expect * (1.0 - 1e-9) && k < 1.2 * expect,
            "{k} {expect}"
        );
    }

    #[test]
    fn settle_speed_is_free_fall_to_the_depth_that_carries_the_load() {
        // A plate 2 cm wide carries zeta * d * area at depth d of its bottom face.
        let o = Outline::polygon(
            &[
                [-0.01, -0.0005],
                [0.01, -0.0005],
                [0.01, 0.0005],
                [-0.01, 0.0005],
            ],
            0.001,
        );
        let (load, mass) = (20.0, 0.5);
        let d = load / (1.0e5 * 0.02 * 0.1);
        let v = settle_speed(&medium(), &o, load, mass);
        let expect = (2.0 * load * d / mass).sqrt();
        assert!((v - expect).abs() < 1e-6 * expect, "{v} {expect}");
        assert_eq!(settle_speed(&medium(), &o, 0.0, mass), 0.0);
    }

    #[test]
    fn carrying_depth_is_where_a_plate_carries_the_load() {
        // A plate 2 cm wide carries zeta * d * area at depth d of its bottom face.
        let o = Outline::polygon(
            &[
                [-0.01, -0.0005],
                [0.01, -0.0005],
                [0.01, 0.0005],
                [-0.01, 0.0005],
            ],
            0.001,
        );
        let load = 20.0;
        let expect = load / (1.0e5 * 0.02 * 0.1);
        let d = carrying_depth(&medium(), &o, load);
        assert!((d - expect).abs() < 1e-6 * expect, "{d} {expect}");
        assert_eq!(carrying_depth(&medium(), &o, 0.0), 0.0);
    }

    #[test]
    fn a_circle_has_no_rotational_stiffness_but_a_lug_does() {
        let m = medium();
        let rim = Outline::lugged_wheel(0.1, 0, 0.0, 0.0, 0.002);
        let lugged = Outline::lugged_wheel(0.1, 18, 0.01, 0.005, 0.002);
        let k_rim = rotational_stiffness(&m, &rim);
        let k_lug = rotational_stiffness(&m, &lugged);
        assert!(k_lug > 0.0);
        assert!(k_rim < 1e-6 * k_lug, "{k_rim} {k_lug}");
    }
}
