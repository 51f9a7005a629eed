//! RFT along the pendulum's prescribed motion: the bar turning at `pendulum.omega` about its
//! pivot above the flat surface of the bed, the same rows and summary as the DEM run, at
//! RFT's own step ([`super::step`]).

use super::step::{self, Step};
use super::steps_of;
use super::Prediction;
use crate::body::{Medium, Pose};
use crate::map::Map;
use crate::outline::Outline;
use regolith_testbeds::pendulum::{PendulumParams, PendulumRow, PendulumSummary};

/// The bar's outline about its pivot at angle 0 (hanging straight down), elements no longer
/// than `h` [m].
pub fn bar_outline(p: &PendulumParams, h: f64) -> Outline {
    let (hw, l) = (0.5 * p.width, p.length);
    Outline::polygon(&[[-hw, 0.0], [-hw, -l], [hw, -l], [hw, 0.0]], h)
}

/// Predicts the pendulum run of `p` with `map`, elements no longer than `h` [m], at RFT's
/// own step ([`super::step`]).
pub fn predict(p: &PendulumParams, map: &Map, h: f64) -> Prediction {
    predict_at(p, map, h, None)
}

/// RFT's step for the pendulum of `p`: criterion (a) on the bar's tip speed (the motion is
/// prescribed: no free degree of freedom).
pub fn choose_step(p: &PendulumParams, outline: &Outline, h: f64) -> Step {
    let v_max = p.omega.abs() * step::reach(outline);
    Step::choose(h, v_max, &[], p.output_interval, p.integrator.dt)
}

/// [`predict`] at the step `dt` [s] when given, else at RFT's own step.
pub fn predict_at(p: &PendulumParams, map: &Map, h: f64, dt: Option<f64>) -> Prediction {
    let outline = bar_outline(p, h);
    let step = match dt {
        Some(dt) => Step::forced(dt, p.output_interval),
        None => choose_step(p, &outline, h),
    };
    let surface = p.surface_height();
    let medium = Medium {
        map: *map,
        surface,
        thickness: p.thickness,
    };
    let pivot = [0.5 * p.bed_length, surface + p.pivot_height];
    let dt = step.dt;
    let steps = steps_of(p.drive_duration(), dt);
    let every = step.every();
    let mut s = PendulumSummary {
        impact_time: f64::NAN,
        peak_torque: f64::NEG_INFINITY,
        peak_high_force_grains: f64::NAN,
        peak_high_force_time: f64::NAN,
        ..Default::default()
    };
    let mut window = Window::default();
    let mut rows = Vec::with_capacity((steps / every + 1).min(1 << 20) as usize);
    for k in 0..=steps {
        let t = k as f64 * dt;
        let pose = Pose {
            pos: pivot,
            angle: p.start_angle + p.omega * t,
            vel: [0.0; 2],
            omega: p.omega,
        };
        let load = medium.load(&outline, &pose);
        let torque = -load.torque;
        let f = load.force;
        if torque > s.peak_torque {
            s.peak_torque = torque;
            s.peak_torque_time = t;
        }
        let touching = load.loaded > 0;
        if touching && s.impact_time.is_nan() {
            s.impact_time = t;
        }
        if !s.impact_time.is_nan() {
            window.add(
                [torque, f[0].hypot(f[1]), torque * p.omega],
                touching,
                t,
                &mut s,
            );
        }
        if k % every == 0 {
            rows.push(
                PendulumRow {
                    t,
                    angle: pose.angle,
                    omega: p.omega,
                    torque,
                    reaction_fx: f[0],
                    reaction_fy: f[1],
                    power: torque * p.omega,
                    contacts: f64::NAN,
                    max_contact_force: f64::NAN,
                    high_force_grains: f64::NAN,
                }
                .to_vec(),
            );
        }
    }
    window.finish(&mut s);
    s.steps = steps + 1;
    Prediction {
        columns: PendulumRow::COLUMNS.to_vec(),
        rows,
        summary: s.entries(),
        tables: Vec::new(),
    }
}

/// The contact window's sums, as the DEM's summary keeps them: steps after the last contact
/// count only once contact resumes.
#[derive(Default)]
struct Window {
    sums: [f64; 3],
    n: u64,
    pend: [f64; 3],
    pend_n: u64,
}

impl Window {
    fn add(&mut self, v: [f64; 3], touching: bool, t: f64, s: &mut PendulumSummary) {
        for (p, x) in self.pend.iter_mut().zip(v) {
            *p += x;
        }
        self.pend_n += 1;
        if touching {
            for (a, p) in self.sums.iter_mut().zip(self.pend) {
                *a += p;
            }
            self.n += self.pend_n;
            (self.pend, self.pend_n) = ([0.0; 3], 0);
            s.last_contact_time = t;
        }
    }

    fn finish(&self, s: &mut PendulumSummary) {
        if self.n > 0 {
            let n = self.n as f64;
            s.mean_torque = self.sums[0] / n;
            s.mean_reaction_force = self.sums[1] / n;
            s.mean_power = self.sums[2] / n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pendulum at its own step agrees with the same prediction at the DEM's step to
    /// 1% in peak and mean torque at two speeds, its impact time within one step, at a
    /// step at least five times the DEM's; a faster bar gets a smaller step.
    #[test]
    fn own_step_agrees_with_the_dem_step() {
        let map = Map::generic(3.0e6);
        for omega in [2.0, 10.0] {
            let p = PendulumParams {
                omega,
                ..Default::default()
            };
            let h = p.grain_radius;
            let own = predict(&p, &map, h);
            let dem = predict_at(&p, &map, h, Some(p.integrator.dt));
            let dt = choose_step(&p, &bar_outline(&p, h), h).dt;
            assert!(dt >= 5.0 * p.integrator.dt, "{omega}: {dt}");
            for name in ["peak_torque", "mean_torque"] {
                let e = (own.figure(name) - dem.figure(name)).abs() / dem.figure(name);
                assert!(e < 0.01, "omega {omega}: {name} off by {e}");
            }
            let late = own.figure("impact_time") - dem.figure("impact_time");
            assert!((0.0..=dt).contains(&late), "{late}");
        }
        let step = |omega: f64| {
            let p = PendulumParams {
                omega,
                ..Default::default()
            };
            choose_step(&p, &bar_outline(&p, p.grain_radius), p.grain_radius).dt
        };
        assert!(step(100.0) < step(10.0), "{} {}", step(100.0), step(10.0));
    }

    #[test]
    fn torque_resists_and_scales_with_zeta() {
        let p = PendulumParams::default();
        let a = predict(&p, &Map::generic(1.0e5), 0.001);
        let b = predict(&p, &Map::generic(2.0e5), 0.001);
        let peak = |r: &Prediction| r.figure("peak_torque");
        assert!(peak(&a) > 0.0);
        assert!((peak(&b) - 2.0 * peak(&a)).abs() < 1e-9 * peak(&a));
        // The bar starts clear of the bed and leaves it: impact after the start, torque 0
        // in the first row.
        assert!(a.figure("impact_time") > 0.0);
        let torque = a.columns.iter().position(|c| *c == "torque").unwrap();
        assert_eq!(a.rows[0][torque], 0.0);
    }
}
