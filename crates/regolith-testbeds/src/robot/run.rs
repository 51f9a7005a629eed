//! The robot's phases ([`crate::phased`]): settle (bed and standing robot), then the drive,
//! the gait's set points written into the motors before every step, rows every
//! `output.interval`, a leg row at the end of every gait cycle.

use super::build::RobotSetup;
use super::metrics::{self, JointRow, LegRow, RobotRow, RobotSummary};
use crate::observe::wheel::surface_height;
use crate::phased::{Finished, Next, PhasedRun, Phases, Plan, Table};
use regolith_engine::bodies::Body;
use regolith_engine::state::{StateError, StateReader, StateWriter};
use regolith_engine::world::World;
use regolith_engine::JointKind;

/// A robot run in progress, advanced in pieces.
pub type RobotRunner = PhasedRun<RobotDrive>;

/// One leg: the child of a driven revolute joint.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Leg {
    /// Its joint (index in the file's and the world's joint lists).
    joint: usize,
    /// Its body (index of the link).
    link: usize,
    /// Largest distance of its circles' edge from the hip at the start [m].
    reach: f64,
    /// Joint angle and chassis x at the cycle's start.
    start_angle: f64,
    start_x: f64,
    /// Deepest penetration in the cycle so far [m].
    depth: f64,
}

/// The robot's part of a [`PhasedRun`].
pub struct RobotDrive {
    /// The world and its set-up.
    pub setup: RobotSetup,
    legs: Vec<Leg>,
    /// Surface at the drive's start [m] (NaN before).
    surface: f64,
    /// A surface given in advance instead of measured at the drive's start
    /// ([`RobotDrive::on_surface`]).
    given_surface: Option<f64>,
    /// Chassis x at the drive's start [m].
    start_x: f64,
    energy: f64,
    max_pitch: f64,
    max_sinkage: f64,
    /// Gait cycles completed.
    cycle: u64,
    joint_rows: Vec<JointRow>,
    leg_rows: Vec<LegRow>,
}

fn lowest_point(b: &Body) -> f64 {
    (0..b.circles.len())
        .map(|k| b.circle_world(k)[1] - b.circles[k].radius)
        .fold(f64::INFINITY, f64::min)
}

impl From<RobotSetup> for RobotDrive {
    fn from(setup: RobotSetup) -> Self {
        let p = &setup.params;
        let mut legs = Vec::new();
        for (k, j) in p.robot.joints.iter().enumerate() {
            if j.motor.is_none() || !matches!(j.kind, JointKind::Revolute) {
                continue;
            }
            let link = p.robot.link(&j.child).expect("validated");
            let b = &setup.world.bodies[setup.links[link].0];
            let hip = setup.world.joints()[k].anchor_child;
            let reach = b
                .circles
                .iter()
                .map(|c| {
                    let d = [c.local[0] - hip[0], c.local[1] - hip[1]];
                    (d[0] * d[0] + d[1] * d[1]).sqrt() + c.radius
                })
                .fold(0.0, f64::max);
            legs.push(Leg {
                joint: k,
                link,
                reach,
                start_angle: 0.0,
                start_x: 0.0,
                depth: f64::NEG_INFINITY,
            });
        }
        RobotDrive {
            setup,
            legs,
            surface: f64::NAN,
            given_surface: None,
            start_x: 0.0,
            energy: 0.0,
            max_pitch: 0.0,
            max_sinkage: f64::NEG_INFINITY,
            cycle: 0,
            joint_rows: Vec::new(),
            leg_rows: Vec::new(),
        }
    }
}

impl RobotDrive {
    /// A drive of `setup` whose heights are measured from a flat surface at `surface` [m]
    /// rather than from the grains' (a world whose bed is a surrogate, RFT, with no grains).
    pub fn on_surface(setup: RobotSetup, surface: f64) -> Self {
        RobotDrive {
            given_surface: Some(surface),
            ..Self::from(setup)
        }
    }

    fn chassis(&self) -> &Body {
        &self.setup.world.bodies[self.setup.links[0].0]
    }

    fn robot_bodies(&self) -> impl Iterator<Item = &Body> {
        self.setup
            .links
            .iter()
            .map(|id| &self.setup.world.bodies[id.0])
    }

    /// Grain-robot contacts carrying force.
    fn contacts(&self) -> usize {
        let p = &self.setup.world.neighbors.pairs;
        let mut n = 0;
        for b in self.robot_bodies() {
            for e in b.elements() {
                n += p
                    .pairs_of(e)
                    .filter(|(k, _)| p.fx(*k) != 0.0 || p.fy(*k) != 0.0)
                    .count();
            }
        }
        n
    }

    /// Writes the gait's set points for the step that ends at drive time `t`.
    fn drive_motors(&mut self, t: f64) {
        let p = &self.setup.params;
        let targets: Vec<(usize, f64)> = p
            .robot
            .joints
            .iter()
            .enumerate()
            .filter_map(|(k, j)| {
                let m = j.motor?;
                let v = p.controller.set_point(t, m.mode, m.group, m.phase)?;
                Some((k, v))
            })
            .collect();
        for (k, v) in targets {
            let id = self.setup.joints[k];
            self.setup.world.set_motor_target(id, v);
        }
    }

    /// Closes the gait cycle that ends at `t`: one leg row per leg.
    fn close_cycle(&mut self, t: f64) {
        let x = self.chassis().pos[0];
        for leg in &mut self.legs {
            let angle = self
                .setup
                .world
                .joint_state(self.setup.joints[leg.joint])
                .position;
            let advance = x - leg.start_x;
            self.leg_rows.push(LegRow {
                cycle: self.cycle as f64,
                leg: leg.joint as f64,
                t,
                penetration: leg.depth,
                slip: metrics::leg_slip(advance, leg.reach, leg.start_angle - angle),
                advance,
            });
            leg.start_angle = angle;
            leg.start_x = x;
            leg.depth = f64::NEG_INFINITY;
        }
        self.cycle += 1;
    }

    fn row(&self, t: f64) -> RobotRow {
        let c = self.chassis();
        let w = &self.setup.world;
        let power: f64 = self
            .setup
            .joints
            .iter()
            .map(|id| w.joint_state(*id).power)
            .sum();
        RobotRow {
            t,
            x: c.pos[0],
            y: c.pos[1],
            vx: c.vel[0],
            vy: c.vel[1],
            pitch: c.angle,
            pitch_rate: c.omega,
            height: c.pos[1] - self.surface,
            sinkage: self.sinkage(),
            power,
            energy: self.energy,
            contacts: self.contacts() as f64,
            max_contact_force: w.max_contact_force(),
        }
    }

    fn sinkage(&self) -> f64 {
        let low = self
            .robot_bodies()
            .map(lowest_point)
            .fold(f64::INFINITY, f64::min);
        self.surface - low
    }
}

impl Phases for RobotDrive {
    type Row = RobotRow;
    type Run = RobotRun;
    const TAG: &'static str = "robot";

    fn world(&self) -> &World {
        &self.setup.world
    }

    fn world_mut(&mut self) -> &mut World {
        &mut self.setup.world
    }

    fn plan(&self) -> Plan {
        let (settle, drive, every) = self.setup.steps;
        Plan::settle_then_drive(settle, drive, every, self.setup.params.integrator.dt)
    }

    fn settled(&mut self) -> Next {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for b in self.robot_bodies() {
            for k in 0..b.circles.len() {
                let x = b.circle_world(k)[0];
                (lo, hi) = (lo.min(x), hi.max(x));
            }
        }
        let r = self.setup.params.bed.radius_range().1;
        let half = 0.5 * (hi - lo) + 8.0 * r;
        self.surface = self
            .given_surface
            .unwrap_or_else(|| surface_height(&self.setup.world, Some((0.5 * (lo + hi), half))));
        let x = self.chassis().pos[0];
        self.start_x = x;
        for k in 0..self.legs.len() {
            let id = self.setup.joints[self.legs[k].joint];
            self.legs[k].start_angle = self.setup.world.joint_state(id).position;
            self.legs[k].start_x = x;
        }
        Next::Drive
    }

    fn measure(&mut self, k: u64, t: f64, sampled: bool) -> Option<RobotRow> {
        let dt = self.setup.params.integrator.dt;
        if k > 0 {
            let w = &self.setup.world;
            let p: f64 = self
                .setup
                .joints
                .iter()
                .map(|id| w.joint_state(*id).power.abs())
                .sum();
            self.energy += p * dt;
        }
        for leg in &mut self.legs {
            let b = &self.setup.world.bodies[self.setup.links[leg.link].0];
            leg.depth = leg.depth.max(self.surface - lowest_point(b));
        }
        self.max_pitch = self.max_pitch.max(self.chassis().angle.abs());
        self.max_sinkage = self.max_sinkage.max(self.sinkage());
        let period = self.setup.params.controller.period();
        if k > 0 && t >= (self.cycle + 1) as f64 * period - 0.5 * dt {
            self.close_cycle(t);
        }
        self.drive_motors(t + dt);
        if !sampled {
            return None;
        }
        let w = &self.setup.world;
        for (j, id) in self.setup.joints.iter().enumerate() {
            let s = w.joint_state(*id);
            self.joint_rows.push(JointRow {
                t,
                joint: j as f64,
                position: s.position,
                velocity: s.velocity,
                effort: s.effort,
                power: s.power,
            });
        }
        Some(self.row(t))
    }

    fn finish(self, rows: Vec<RobotRow>, _start: Option<u64>, _wall: f64) -> RobotRun {
        let p = &self.setup.params;
        let time = p.duration;
        let c = self.chassis();
        let distance = c.pos[0] - self.start_x;
        let mass: f64 = self.robot_bodies().map(|b| b.mass).sum();
        let mean_power = self.energy / time;
        let mean_speed = distance / time;
        let mean = |f: fn(&LegRow) -> f64| {
            let n = self.leg_rows.len();
            if n == 0 {
                f64::NAN
            } else {
                self.leg_rows.iter().map(f).sum::<f64>() / n as f64
            }
        };
        let summary = RobotSummary {
            distance,
            mean_speed,
            max_pitch: self.max_pitch,
            final_height: c.pos[1] - self.surface,
            max_sinkage: self.max_sinkage,
            energy: self.energy,
            mean_power,
            cost_of_transport: metrics::cost_of_transport(self.energy, mass, distance),
            speed_per_power: if mean_power > 0.0 {
                mean_speed / mean_power
            } else {
                0.0
            },
            mean_penetration: mean(|r| r.penetration),
            mean_slip: mean(|r| r.slip),
            cycles: self.cycle as f64,
            mass,
        };
        RobotRun {
            rows,
            joint_rows: self.joint_rows,
            leg_rows: self.leg_rows,
            summary,
        }
    }

    fn save_state(&self, w: &mut StateWriter) {
        w.f64n(&[
            self.surface,
            self.start_x,
            self.energy,
            self.max_pitch,
            self.max_sinkage,
        ]);
        w.u64(self.cycle);
        w.usize(self.legs.len());
        for l in &self.legs {
            w.f64n(&[l.start_angle, l.start_x, l.depth]);
        }
        w.usize(self.joint_rows.len());
        for r in &self.joint_rows {
            w.f64s(&r.to_vec());
        }
        w.usize(self.leg_rows.len());
        for r in &self.leg_rows {
            w.f64s(&r.to_vec());
        }
    }

    fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        [
            self.surface,
            self.start_x,
            self.energy,
            self.max_pitch,
            self.max_sinkage,
        ] = r.f64n()?;
        self.cycle = r.u64()?;
        if r.usize()? != self.legs.len() {
            return Err(StateError(
                "the state's robot has another number of legs".into(),
            ));
        }
        for l in &mut self.legs {
            [l.start_angle, l.start_x, l.depth] = r.f64n()?;
        }
        let n = r.usize()?;
        self.joint_rows = (0..n)
            .map(|_| JointRow::from_vec(&r.f64s()?))
            .collect::<Result<_, _>>()?;
        let n = r.usize()?;
        self.leg_rows = (0..n)
            .map(|_| LegRow::from_vec(&r.f64s()?))
            .collect::<Result<_, _>>()?;
        Ok(())
    }
}

/// A finished robot run.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotRun {
    /// Rows of `timeseries.csv`.
    pub rows: Vec<RobotRow>,
    /// Rows of `joints.csv`.
    pub joint_rows: Vec<JointRow>,
    /// Rows of `legs.csv`.
    pub leg_rows: Vec<LegRow>,
    /// The summary.
    pub summary: RobotSummary,
}

impl Finished for RobotRun {
    fn rows(&self) -> Vec<Vec<f64>> {
        self.rows.iter().map(|r| r.to_vec()).collect()
    }
    fn summary(&self) -> Vec<(&'static str, f64)> {
        self.summary.entries()
    }
    fn tables(&self) -> Vec<Table> {
        vec![
            (
                "joints.csv",
                JointRow::COLUMNS.to_vec(),
                self.joint_rows.iter().map(|r| r.to_vec()).collect(),
            ),
            (
                "legs.csv",
                LegRow::COLUMNS.to_vec(),
                self.leg_rows.iter().map(|r| r.to_vec()).collect(),
            ),
        ]
    }
}
