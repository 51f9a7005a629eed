//! State files a scenario starts from (`start_from`, `output.save_state`, `regolith state
//! save`): the moment a state is saved at, the saved state's file, and the comparison of the
//! resolved scenario a state came from with the one that starts from it. The scenario layer
//! reads them when it builds a bed; the run loop (`checkpoint`, `run`) writes them.

use regolith_engine::state::{self, StateError, StateReader, StateWriter};

/// A moment of a run whose state can be saved (`output.save_state`, `regolith state save`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SavePoint {
    /// The end of the settle phase (a `bed`'s end).
    Settled,
    /// After the last step.
    End,
    /// The first safe point (between chunks of steps) at or after this simulated time \[s\].
    Time(f64),
}

impl SavePoint {
    /// `settled`, `end` or a time in seconds.
    pub fn parse(s: &str) -> Option<SavePoint> {
        match s {
            "settled" => Some(SavePoint::Settled),
            "end" => Some(SavePoint::End),
            t => t
                .parse::<f64>()
                .ok()
                .filter(|t| t.is_finite() && *t >= 0.0)
                .map(SavePoint::Time),
        }
    }

    /// The file a run writes for it: `settled.state`, `end.state`, `t0.5.state`.
    pub fn file_name(&self) -> String {
        match self {
            SavePoint::Settled => "settled.state".into(),
            SavePoint::End => "end.state".into(),
            SavePoint::Time(t) => format!("t{t}.state"),
        }
    }
}

/// A state saved at a moment of a run, to start other runs from (`start_from`).
#[derive(Clone, Debug, PartialEq)]
pub struct SavedState {
    /// The resolved scenario of the run it came from.
    pub scenario: String,
    /// `settled`, `end` or `time`.
    pub label: String,
    /// Simulated time of the state \[s\].
    pub time: f64,
    /// The test bed's state (as a checkpoint's).
    pub bed: Vec<u8>,
}

impl SavedState {
    /// The file's bytes.
    pub fn encode(&self) -> Vec<u8> {
        let mut w = StateWriter::new();
        w.tag("saved state");
        w.str(&self.scenario);
        w.str(&self.label);
        w.f64(self.time);
        w.bytes(&self.bed);
        state::seal(&w.into_bytes())
    }

    /// Reads a saved state's bytes.
    pub fn decode(file: &[u8]) -> Result<SavedState, StateError> {
        let mut r = StateReader::new(state::open(file)?);
        r.tag("saved state").map_err(|_| {
            StateError("not a saved state (a checkpoint? use regolith run --resume)".into())
        })?;
        let s = SavedState {
            scenario: r.str()?.to_string(),
            label: r.str()?.to_string(),
            time: r.f64()?,
            bed: r.bytes()?.to_vec(),
        };
        r.finish()?;
        if !s.time.is_finite() {
            return Err(StateError(format!(
                "the saved state's time is {} (not a finite number): the file is corrupt",
                s.time
            )));
        }
        Ok(s)
    }
}

/// The flat `key = value` lines of a resolved scenario's TOML (comments dropped).
pub(crate) fn flat_keys(t: &str) -> Vec<(String, String)> {
    let mut section = String::new();
    let mut out = Vec::new();
    for line in t.lines() {
        let l = line.split('#').next().unwrap_or("").trim();
        if l.starts_with('[') {
            section = l.trim_matches(|c| c == '[' || c == ']').to_string();
        } else if let Some((k, v)) = l.split_once('=') {
            let key = if section.is_empty() {
                k.trim().to_string()
            } else {
                format!("{section}.{}", k.trim())
            };
            out.push((key, v.trim().to_string()));
        }
    }
    out
}

/// Keys of `here` (this run's resolved scenario) that contradict `state` (the resolved
/// scenario of the run a state came from) for `start_from`: every key but those a run started
/// from a state may change (its duration, outputs, controller and filter, the start itself;
/// with grains only also the wheel and its settle phase). Each as `KEY = A here, B in the
/// state`.
pub fn contradicting_keys(here: &str, state: &str, bodies: bool) -> Vec<String> {
    let free = |k: &str| {
        let free_always = ["duration", "start_from", "start_from_bodies", "scenario"];
        let prefixes = ["output.", "control.", "filter.", "observe."];
        let free_grains_only = ["settle_time"];
        free_always.contains(&k)
            || prefixes.iter().any(|p| k.starts_with(p))
            || (!bodies && (free_grains_only.contains(&k) || k.starts_with("wheel.")))
    };
    let (a, b) = (flat_keys(here), flat_keys(state));
    let mut out = Vec::new();
    for (k, v) in &a {
        if free(k) {
            continue;
        }
        match b.iter().find(|(kb, _)| kb == k) {
            Some((_, vb)) if vb != v => out.push(format!("{k} = {v} here, {vb} in the state")),
            None => out.push(format!("{k} = {v} here, not in the state")),
            _ => {}
        }
    }
    for (k, v) in &b {
        if !free(k) && !a.iter().any(|(ka, _)| ka == k) {
            out.push(format!("{k} = {v} in the state, not here"));
        }
    }
    out
}

/// The first difference between two resolved scenarios, as `KEY: A (here) vs B (there)`
/// lines of their TOML (`None`: the same).
pub fn scenario_difference(a: &str, b: &str) -> Option<String> {
    if a == b {
        return None;
    }
    let table = flat_keys;
    let (ta, tb) = (table(a), table(b));
    for (k, v) in &ta {
        match tb.iter().find(|(kb, _)| kb == k) {
            Some((_, vb)) if vb != v => return Some(format!("{k} = {v} vs {k} = {vb}")),
            None => return Some(format!("{k} = {v} vs no {k}")),
            _ => {}
        }
    }
    for (k, v) in &tb {
        if !ta.iter().any(|(ka, _)| ka == k) {
            return Some(format!("no {k} vs {k} = {v}"));
        }
    }
    Some("the texts differ (comments or order)".into())
}
