//! The energy observer: the world's energy budget ([`regolith_engine::EnergyBudget`]) as
//! timeseries columns, and whether it closes. Columns (all \[J\]):
//! `energy_kinetic`, `energy_rotational` (free grains and free body degrees of freedom; the
//! prefix keeps them apart from the soil probe's grain-only `kinetic_energy`),
//! `energy_gravitational` (-m g . x, zero at y = 0), `energy_elastic` (contact springs),
//! `energy_dissipated_damping`, `energy_dissipated_friction`, `energy_work_drives`,
//! `energy_work_loads` (cumulative since the observer started), `energy_residual`
//! (input - (change of mechanical energy + dissipated), see [`EnergyObserver::residual`]) and
//! `energy_work_motors` (joint motors, cumulative; last, so that the columns before it keep
//! their places).

use super::probe::Probe;
use crate::schema::Column;
use regolith_engine::energy::EnergyBudget;
use regolith_engine::world::World;

/// Samples the energy budget against the state when it started.
#[derive(Clone, Copy, Debug)]
pub struct EnergyObserver {
    start: EnergyBudget,
}

/// The closure of a budget between two samples \[J\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closure {
    /// Work done on the system: drives + loads + motors.
    pub input: f64,
    /// Change of kinetic + rotational + gravitational + elastic energy.
    pub stored: f64,
    /// Energy dissipated (damping + friction).
    pub dissipated: f64,
    /// input - (stored + dissipated): the energy the books do not explain.
    pub residual: f64,
    /// The largest of |input|, |stored|, |each term's change| and |dissipated|: the input when
    /// work drives the system, the energy released when nothing does (a settling bed).
    pub scale: f64,
}

impl Closure {
    /// |residual| / scale (0 when nothing happened).
    pub fn relative(&self) -> f64 {
        if self.scale > 0.0 {
            self.residual.abs() / self.scale
        } else {
            0.0
        }
    }
}

impl EnergyObserver {
    /// Switches energy tracking on in `world` and takes its present state as the start.
    pub fn start(world: &mut World) -> Self {
        world.track_energy(true);
        EnergyObserver {
            start: world.energy(),
        }
    }

    /// An observer that starts when it is attached to its world ([`Probe::attach`]): how a
    /// run's `output.observers = ["energy"]` makes it.
    pub fn unattached() -> Self {
        EnergyObserver {
            start: EnergyBudget::default(),
        }
    }

    /// The budget when the observer started.
    pub fn start_budget(&self) -> EnergyBudget {
        self.start
    }

    /// The budget's closure from the start to the present state of `world`.
    pub fn closure(&self, world: &World) -> Closure {
        let (a, b) = (self.start, world.energy());
        let input = b.input() - a.input();
        let terms = [
            b.kinetic - a.kinetic,
            b.rotational - a.rotational,
            b.gravitational - a.gravitational,
            b.elastic - a.elastic,
        ];
        let stored: f64 = terms.iter().sum();
        let dissipated = b.dissipated() - a.dissipated();
        let scale = terms
            .iter()
            .chain(&[input, stored, dissipated])
            .fold(0.0f64, |m, x| m.max(x.abs()));
        Closure {
            input,
            stored,
            dissipated,
            residual: input - (stored + dissipated),
            scale,
        }
    }

    /// Relative budget residual: |input - (change + dissipated)| / scale ([`Closure`]).
    pub fn residual(&self, world: &World) -> f64 {
        self.closure(world).relative()
    }

    /// One row of the energy columns (without `t`).
    pub fn values(&self, world: &World) -> Vec<f64> {
        let b = world.energy();
        vec![
            b.kinetic,
            b.rotational,
            b.gravitational,
            b.elastic,
            b.dissipated_damping,
            b.dissipated_friction,
            b.work_drives,
            b.work_loads,
            self.closure(world).residual,
            b.work_motors,
        ]
    }
}

/// Columns of the energy observer: `t`, then [`EnergyObserver::values`] in order.
pub const SCHEMA: &[Column] = &[
    Column::new("t", "s", "time", "Simulated time."),
    energy(
        "energy_kinetic",
        "kinetic energy",
        "Kinetic energy of translation of the free grains and free body degrees of freedom.",
    ),
    energy(
        "energy_rotational",
        "rotational energy",
        "Rotational kinetic energy of the free grains and free body degrees of freedom.",
    ),
    energy(
        "energy_gravitational",
        "gravitational energy",
        "Gravitational potential energy -m g . x, zero at y = 0.",
    ),
    energy(
        "energy_elastic",
        "elastic energy",
        "Elastic energy of the contact springs.",
    ),
    energy(
        "energy_dissipated_damping",
        "dissipated by damping",
        "Energy dissipated by contact damping since the observer started.",
    ),
    energy(
        "energy_dissipated_friction",
        "dissipated by friction",
        "Energy dissipated by friction since the observer started.",
    ),
    energy(
        "energy_work_drives",
        "work of drives",
        "Work done by the drives since the observer started.",
    ),
    energy(
        "energy_work_loads",
        "work of loads",
        "Work done by applied loads since the observer started.",
    ),
    energy(
        "energy_residual",
        "energy residual",
        "Input - (change of mechanical energy + dissipated) since the observer started.",
    ),
    energy(
        "energy_work_motors",
        "work of motors",
        "Work done by the joint motors since the observer started.",
    ),
];

const fn energy(name: &'static str, label: &'static str, meaning: &'static str) -> Column {
    Column::new(name, "J", label, meaning)
}

impl Probe for EnergyObserver {
    fn save_state(&self, w: &mut regolith_engine::state::StateWriter) {
        let a = &self.start;
        w.f64n(&[
            a.kinetic,
            a.rotational,
            a.gravitational,
            a.elastic,
            a.dissipated_damping,
            a.dissipated_friction,
            a.work_drives,
            a.work_loads,
        ]);
    }

    fn load_state(
        &mut self,
        r: &mut regolith_engine::state::StateReader,
    ) -> Result<(), regolith_engine::state::StateError> {
        let [kinetic, rotational, gravitational, elastic, dissipated_damping, dissipated_friction, work_drives, work_loads] =
            r.f64n()?;
        self.start = EnergyBudget {
            kinetic,
            rotational,
            gravitational,
            elastic,
            dissipated_damping,
            dissipated_friction,
            work_drives,
            work_loads,
            // The observer switches tracking on when it starts, so its motor work starts at 0.
            work_motors: 0.0,
        };
        Ok(())
    }

    fn attach(&mut self, world: &mut World) {
        *self = EnergyObserver::start(world);
    }

    fn schema(&self) -> &'static [Column] {
        SCHEMA
    }

    fn sample(&mut self, world: &World) -> Vec<f64> {
        std::iter::once(world.time)
            .chain(self.values(world))
            .collect()
    }

    fn summary(&self, world: &World) -> Vec<(&'static str, f64)> {
        let c = self.closure(world);
        SCHEMA[1..]
            .iter()
            .map(|c| c.name)
            .zip(self.values(world))
            .chain([("energy_residual_relative", c.relative())])
            .collect()
    }
}
