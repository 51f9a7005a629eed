//! Shared pieces of the scenario builders and drivers (pendulum, projectile, column, polygon
//! bodies): the bad-input error that names its key, and the progress report a driver hands to
//! its per-sample callback. The engine never prints: callers see runs through these.

use regolith_engine::world::{SimError, World};

pub use regolith_engine::error::ParamError;

/// Why a scenario run stopped: bad input (exit code 2) or a failed simulation (exit code 1).
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    /// Bad input.
    Param(ParamError),
    /// The simulation failed.
    Sim(SimError),
    /// Bad input found only during the run, as a full message (exit code 2).
    Input(String),
    /// An output could not be written, as a full message (exit code 1).
    Output(String),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Param(e) => e.fmt(f),
            RunError::Sim(e) => e.fmt(f),
            RunError::Input(m) | RunError::Output(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for RunError {}

impl From<ParamError> for RunError {
    fn from(e: ParamError) -> Self {
        RunError::Param(e)
    }
}

impl From<SimError> for RunError {
    fn from(e: SimError) -> Self {
        RunError::Sim(e)
    }
}

/// `value` must be finite and > 0.
pub fn positive(key: &str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(key, value, "allowed: a finite value > 0"))
    }
}

/// `value` must be finite and >= 0.
pub fn non_negative(key: &str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(key, value, "allowed: a finite value >= 0"))
    }
}

/// `dt` must not exceed the stable step of `world`'s damped contacts ([`World::stable_dt`]).
/// The message says why and what is allowed.
pub fn stable_dt(dt: f64, world: &World) -> Result<(), ParamError> {
    let stable = world.stable_dt();
    if dt <= stable {
        return Ok(());
    }
    let critical = world.critical_dt();
    let why = format!(
        "exceeds the stable time step {stable:.4e} s of damped contacts (lightest grain or body) \
         in a dense packing (seed Eq. 2.37, which ignores damping, gives sqrt(m/K_n) = \
         {critical:.4e} s); allowed dt <= {stable:.4e} s, recommended <= {:.4e} s",
        (0.2 * critical).min(stable)
    );
    Err(ParamError::new("dt", dt, why))
}

/// Most grains a generated bed may hold: more would take more memory than a machine has.
pub const MAX_GRAINS: f64 = 1e7;

/// How many grains `count` is, for a message: huge and infinite counts (a bed of 1e305 m)
/// are not printed as `inf`.
pub fn grains_text(count: f64) -> String {
    if count.is_finite() {
        format!("about {count:.1e} grains")
    } else {
        "more grains than can be counted".to_string()
    }
}

/// A generated bed of about `count` grains (counted in floating point, so that huge sizes
/// are not wrapped or skipped) must hold at most [`MAX_GRAINS`]; `key` and `value` name the
/// size that makes it so large, `what` describes the bed.
pub fn grain_budget(key: &str, value: f64, count: f64, what: &str) -> Result<(), ParamError> {
    if count <= MAX_GRAINS {
        return Ok(());
    }
    Err(ParamError::new(
        key,
        crate::params::number_text(value),
        format!(
            "{what} has {}; allowed: at most 1e7 grains",
            grains_text(count)
        ),
    ))
}

/// `value` must be finite.
pub fn finite(key: &str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(key, value, "allowed: a finite number"))
    }
}

/// Phase of a scenario run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Grains settle under gravity; the appendage waits.
    Settle,
    /// The measured phase (bar turning, projectile flying, column collapsing).
    Drive,
}

/// What a driver tells its callback at every sample (settle and drive phases).
pub struct Progress<'a> {
    /// The world after the step just taken.
    pub world: &'a World,
    /// Phase of the run.
    pub phase: Phase,
    /// Steps taken so far (settle and drive).
    pub step: u64,
    /// Steps the run plans to take in all (a run that stops early, like a column at rest,
    /// finishes before).
    pub total_steps: u64,
    /// The row just sampled in the drive phase (same order as the scenario's `COLUMNS`);
    /// `None` in the settle phase.
    pub row: Option<&'a [f64]>,
}

/// Steps of `time` at `dt` (rounded to the nearest step).
pub(crate) fn steps_of(time: f64, dt: f64) -> u64 {
    (time / dt).round().max(0.0) as u64
}

/// The settle phase of a scenario driver: steps `world` until its step count reaches `until`,
/// telling `on_sample` at every step that is a multiple of `every` (one progress report per
/// output interval of the whole run, `total_steps` planned), taking at most `budget` steps
/// (counted down): true once `until` is reached, false when the budget ran out first (a
/// resumable runner continues later).
pub(crate) fn settle_within(
    world: &mut World,
    until: u64,
    budget: &mut u64,
    every: u64,
    total_steps: u64,
    on_sample: &mut dyn FnMut(&Progress),
) -> Result<bool, SimError> {
    while world.steps < until {
        if *budget == 0 {
            return Ok(false);
        }
        *budget -= 1;
        world.step()?;
        if world.steps.is_multiple_of(every) {
            on_sample(&Progress {
                world,
                phase: Phase::Settle,
                step: world.steps,
                total_steps,
                row: None,
            });
        }
    }
    Ok(true)
}

/// Appends `v` in shortest round-trip form: plain for magnitudes in [1e-4, 1e15) and zero,
/// scientific otherwise (`3.49e-8`), so small energies stay short.
pub fn push_number(s: &mut String, v: f64) {
    use std::fmt::Write as _;
    let a = v.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) || !a.is_finite() {
        let _ = write!(s, "{v}");
    } else {
        let _ = write!(s, "{v:e}");
    }
}

/// `v` as [`push_number`] writes it, as a new string (messages: a size of 1e305 m is not
/// printed with 305 zeros).
pub fn number_text(v: f64) -> String {
    let mut s = String::new();
    push_number(&mut s, v);
    s
}

/// Table 3.2 soil contact material with the linear law.
pub fn table_3_2_material() -> regolith_engine::Material {
    regolith_engine::Material {
        pairs: None,
        model: regolith_engine::Model::Linear(regolith_engine::Linear {
            kn: 1.0e4,
            kt: 500.0,
            damping: regolith_engine::Damping::absolute(8.97, 2.01),
        }),
        friction: regolith_engine::Friction {
            grain: 0.75,
            wall: 0.75,
            body: 0.5,
        },
        rolling: regolith_engine::Rolling::NONE,
    }
}

/// A scenario keyword parsed into a value: the scenario layer turns the text of a key into
/// one of these once, refusing any other text with [`Keyword::NAMES`]; the test beds take the
/// value, so no code path maps an unknown text to a default.
pub trait Keyword: Sized + Copy + 'static {
    /// The keywords, in the order messages list them.
    const NAMES: &'static [&'static str];
    /// The keyword of the value.
    fn name(self) -> &'static str;
    /// The value of a keyword; `None` for any text not in [`Keyword::NAMES`].
    fn from_name(s: &str) -> Option<Self>;
    /// Every value, in [`Keyword::NAMES`] order.
    fn all() -> Vec<Self> {
        Self::NAMES
            .iter()
            .map(|n| Self::from_name(n).expect("every keyword names a value"))
            .collect()
    }
}

/// `integrator` of a scenario: one of the engine's registered integrators, by keyword (the
/// engine's [`Integrator`](regolith_engine::Integrator) carries Gear's per-grain state, so
/// parameter structs hold this and make a fresh integrator when they build a world).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntegratorKind(&'static str);

impl IntegratorKind {
    /// `symplectic_euler`, the default of every kind.
    pub const SYMPLECTIC_EULER: IntegratorKind =
        IntegratorKind(<regolith_engine::integrate::symplectic_euler::SymplecticEuler as regolith_engine::integrate::Stages>::NAME);

    /// A fresh engine integrator of this kind.
    pub fn integrator(self) -> regolith_engine::Integrator {
        regolith_engine::Integrator::from_name(self.0).expect("a registered integrator")
    }
}

impl Default for IntegratorKind {
    fn default() -> Self {
        Self::SYMPLECTIC_EULER
    }
}

impl Keyword for IntegratorKind {
    const NAMES: &'static [&'static str] = regolith_engine::integrate::INTEGRATOR_NAMES;
    fn name(self) -> &'static str {
        self.0
    }
    fn from_name(s: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .find(|n| **n == s)
            .map(|n| IntegratorKind(n))
    }
}

/// `material.model`: one of the engine's registered contact laws, by keyword.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ContactModel(&'static str);

impl ContactModel {
    /// `linear`: spring-dashpot of stiffnesses `material.kn`, `material.kt` (the default of
    /// every kind).
    pub const LINEAR: ContactModel =
        ContactModel(<regolith_engine::Linear as regolith_engine::contact::ContactLaw>::NAME);

    /// The engine's contact law built from the material values by key (each law reads its
    /// own keys, the damping from `restitution` or `cn`, `ct`; a key not given takes the law's
    /// default).
    pub fn law(self, params: &regolith_engine::contact::LawParams) -> regolith_engine::Model {
        regolith_engine::Model::from_name(self.0, params).expect("a registered contact law")
    }
}

impl Default for ContactModel {
    /// The registry's default law ([`regolith_engine::Model::DEFAULT`]).
    fn default() -> Self {
        ContactModel(regolith_engine::Model::DEFAULT)
    }
}

impl Keyword for ContactModel {
    const NAMES: &'static [&'static str] = regolith_engine::Model::NAMES;
    fn name(self) -> &'static str {
        self.0
    }
    fn from_name(s: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .find(|n| **n == s)
            .map(|n| ContactModel(n))
    }
}
