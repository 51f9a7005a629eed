//! Observers of a run (sampling stage, after a step): each scenario kind has one, which names
//! the `timeseries.csv` columns, gives one row per sample and the figures of `summary.json`.

use crate::schema::{self, Column};
use regolith_engine::state::{StateError, StateReader, StateWriter};
use regolith_engine::world::World;

/// What a scenario kind records.
pub trait Probe: Send {
    /// Called once the world exists, before its first step: switch on what sampling needs
    /// (energy tracking) and remember the start.
    fn attach(&mut self, _world: &mut World) {}
    /// Its columns, starting with `t`: name, unit, label and meaning (ARCHITECTURE.md
    /// "Adding a column").
    fn schema(&self) -> &'static [Column];
    /// Column names of `timeseries.csv`, starting with `t`.
    fn columns(&self) -> Vec<&'static str> {
        schema::names(self.schema())
    }
    /// One row (same length as [`Probe::columns`]) of the world's present state.
    fn sample(&mut self, world: &World) -> Vec<f64>;
    /// Figures of the final state for `summary.json`.
    fn summary(&self, world: &World) -> Vec<(&'static str, f64)>;
    /// Writes what the probe remembers between samples (checkpoints); most remember nothing.
    fn save_state(&self, _w: &mut StateWriter) {}
    /// Reads what [`Probe::save_state`] wrote.
    fn load_state(&mut self, _r: &mut StateReader) -> Result<(), StateError> {
        Ok(())
    }
}

/// Columns of the soil observer, in [`SoilProbe`]'s row order.
pub const SOIL_SCHEMA: &[Column] = &[
    Column::new("t", "s", "time", "Simulated time."),
    Column::new(
        "kinetic_energy",
        "J",
        "kinetic energy",
        "Kinetic energy of translation of the free grains.",
    ),
    Column::new(
        "rotational_energy",
        "J",
        "rotational energy",
        "Rotational kinetic energy of the free grains.",
    ),
    Column::new(
        "contacts",
        "count",
        "contacts",
        "Contacts carrying force: grain pairs (grain-body circles included) and grain-wall.",
    ),
    Column::new(
        "max_contact_force",
        "N",
        "max contact force",
        "Largest single contact force in the world.",
    ),
];

/// The soil observer of `bed` and `custom` scenarios: energies, contacts, the largest force.
#[derive(Clone, Copy, Debug, Default)]
pub struct SoilProbe;

impl Probe for SoilProbe {
    fn schema(&self) -> &'static [Column] {
        SOIL_SCHEMA
    }

    fn sample(&mut self, w: &World) -> Vec<f64> {
        vec![
            w.time,
            w.grains.kinetic_energy(),
            w.grains.rotational_energy(),
            w.contact_count() as f64,
            w.max_contact_force(),
        ]
    }

    fn summary(&self, w: &World) -> Vec<(&'static str, f64)> {
        let g = &w.grains;
        let n = g.n_free;
        let ymax = g.y[..n].iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let ymean = g.y[..n].iter().sum::<f64>() / n.max(1) as f64;
        vec![
            ("kinetic_energy", g.kinetic_energy()),
            ("rotational_energy", g.rotational_energy()),
            ("contacts", w.contact_count() as f64),
            ("max_contact_force", w.max_contact_force()),
            ("ymax", if n > 0 { ymax } else { 0.0 }),
            ("ymean", ymean),
        ]
    }
}
