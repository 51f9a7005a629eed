//! Checkpoint files (ARCHITECTURE.md "State files"): `checkpoint.state` in a run's temporary
//! directory holds everything a killed run needs to continue bit for bit: the resolved
//! scenario it belongs to, the run's name, the test bed's state (its world, phase, controller,
//! rows so far) and the outputs' state (bytes of `timeseries.csv` written, observers, frames).
//! The envelope (magic bytes, format version, checksum) is the engine's
//! ([`regolith_engine::state::seal`]).

use regolith_engine::state::{self, StateError, StateReader, StateWriter};
// The saved states a scenario starts from belong to the scenario layer; re-exported here
// under their old paths.
pub(crate) use crate::scenario::saved::flat_keys;
pub use crate::scenario::saved::{contradicting_keys, scenario_difference, SavePoint, SavedState};

/// The checkpoint's file name in the run directory.
pub use regolith_formats::layout::CHECKPOINT_FILE;

/// What a checkpoint holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// The resolved scenario (`scenario.toml` of the run) it belongs to.
    pub scenario: String,
    /// The run's name (summary `name`).
    pub name: String,
    /// The test bed's state ([`regolith_testbeds::testbed::TestBed::resume`]).
    pub bed: Vec<u8>,
    /// The run loop's outputs' state.
    pub outputs: Vec<u8>,
}

impl Checkpoint {
    /// The file's bytes.
    pub fn encode(&self) -> Vec<u8> {
        let mut w = StateWriter::new();
        w.tag("checkpoint");
        w.str(&self.scenario);
        w.str(&self.name);
        w.bytes(&self.bed);
        w.bytes(&self.outputs);
        state::seal(&w.into_bytes())
    }

    /// Reads a checkpoint file's bytes (refusing a truncated, corrupt or foreign file, or
    /// one of another format version).
    pub fn decode(file: &[u8]) -> Result<Checkpoint, StateError> {
        let mut r = StateReader::new(state::open(file)?);
        r.tag("checkpoint")
            .map_err(|_| StateError("not a checkpoint (another kind of state file)".into()))?;
        let c = Checkpoint {
            scenario: r.str()?.to_string(),
            name: r.str()?.to_string(),
            bed: r.bytes()?.to_vec(),
            outputs: r.bytes()?.to_vec(),
        };
        r.finish()?;
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checkpoint_round_trip_and_scenario_difference() {
        let c = Checkpoint {
            scenario: "dt = 1e-4\n[bed]\nlength = 0.5\n".into(),
            name: "bed".into(),
            bed: vec![1, 2, 3],
            outputs: vec![4],
        };
        assert_eq!(Checkpoint::decode(&c.encode()).unwrap(), c);
        let d = scenario_difference(&c.scenario, "dt = 1e-4\n[bed]\nlength = 0.4\n").unwrap();
        assert_eq!(d, "bed.length = 0.5 vs bed.length = 0.4");
        assert!(scenario_difference(&c.scenario, &c.scenario).is_none());
    }
}
