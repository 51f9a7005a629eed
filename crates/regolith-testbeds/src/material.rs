//! The grain material and the time integration shared by the appendage beds (pendulum,
//! projectile, column): the `material.*`, `walls.friction`, `integrator` and `dt` keys, their
//! checks and the engine material they give. Each bed embeds these structs with its own
//! defaults (rubber disks, nylon, glass: derived in the beds' modules).

use crate::pair_materials::PairOverrides;
use crate::params::{self, ContactModel, IntegratorKind, ParamError};
use regolith_engine::contact::{Friction, LawParams, LawRange, Model};
use regolith_engine::world::Material;

/// Contact material of a bed's grains (keys `material.{density, model, restitution, friction,
/// body_friction, rolling_friction}`, `walls.friction` and every registered law's own keys,
/// `material.kn`, `material.young`, ...).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialParams {
    /// `material.density` of the grains [kg/m^3].
    pub density: f64,
    /// `material.model`: the contact law.
    pub model: ContactModel,
    /// The laws' own keys by name (`kn`, `kt` of the linear law, `young`, `poisson` of the
    /// Hertz-Mindlin law, any key a new law registers): the bed's values; a key not set is at
    /// its registry default ([`MaterialParams::law_value`]).
    pub law: LawParams,
    /// `material.restitution` of a head-on grain collision (damping derived for the law as
    /// implemented, [`regolith_engine::contact::ContactLaw::damping_for_restitution`]).
    pub restitution: f64,
    /// Friction grain-grain (`material.friction`), grain-wall (`walls.friction`) and
    /// grain-body (`material.body_friction`).
    pub friction: Friction,
    /// `material.rolling_friction` mu_r (0: none, the pendulum's and projectile's).
    pub rolling_friction: f64,
    /// `[material.pair.<pair>]` tables (none: one law for every pair).
    pub pairs: PairOverrides,
}

impl MaterialParams {
    /// The engine's contact material: the law with damping for the restitution; rolling
    /// resistance of the default stiffness when `rolling_friction` > 0.
    pub fn material(&self) -> Material {
        let friction = self.friction;
        let rolling = crate::pair_materials::rolling_of(self.rolling_friction, &self.law_params());
        Material {
            pairs: self
                .pairs
                .resolve(self.model, &self.law_params(), friction, rolling),
            model: self.model.law(&self.law_params()),
            friction: self.friction,
            rolling,
        }
    }

    /// The law's values by key: the stiffnesses and moduli (each law reads its own) and the
    /// damping from the restitution.
    pub fn law_params(&self) -> LawParams {
        self.law.with("restitution", self.restitution)
    }

    /// The value of the law key `key` (`kn`): the bed's, or the registry's default (NaN: no
    /// registered law has it).
    pub fn law_value(&self, key: &str) -> f64 {
        self.law.value_or_default(key)
    }

    /// Mass of a grain disk of radius `r` and `thickness` \[kg\].
    pub fn grain_mass(&self, r: f64, thickness: f64) -> f64 {
        self.density * std::f64::consts::PI * r * r * thickness
    }

    /// Checks the contact keys (not the density, which each bed checks where its messages
    /// list it); `body_friction` names the key of the grain-body friction when the bed has a
    /// body. The first problem names its key, value and allowed range.
    pub fn validate(&self, body_friction: Option<&str>) -> Result<(), ParamError> {
        for key in Model::all_keys() {
            let v = self.law_value(key.name);
            if !key.range.contains(v) {
                let name = format!("material.{}", key.name);
                return Err(ParamError::new(&name, v, allowed(key.name, &key.range)));
            }
        }
        if !(self.restitution > 0.0 && self.restitution <= 1.0) {
            return Err(ParamError::new(
                "material.restitution",
                self.restitution,
                "allowed: 0 < restitution <= 1",
            ));
        }
        params::non_negative("material.friction", self.friction.grain)?;
        params::non_negative("walls.friction", self.friction.wall)?;
        if let Some(key) = body_friction {
            params::non_negative(key, self.friction.body)?;
        }
        params::non_negative("material.rolling_friction", self.rolling_friction)
    }
}

/// What `range` allows of the law key `name`, as the other material checks word it.
fn allowed(name: &str, range: &LawRange) -> String {
    match (range.min_open, range.max.is_finite()) {
        (true, false) => format!("allowed: a finite value > {}", range.min),
        (false, false) => format!("allowed: a finite value >= {}", range.min),
        _ => {
            let op = |open| if open { "<" } else { "<=" };
            format!(
                "allowed: {} {} {name} {} {}",
                range.min,
                op(range.min_open),
                op(range.max_open),
                range.max
            )
        }
    }
}

/// Time integration of a bed (keys `integrator` and `dt`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegratorParams {
    /// `integrator` of the grains (and free bodies).
    pub kind: IntegratorKind,
    /// `dt` time step \[s\].
    pub dt: f64,
}

impl IntegratorParams {
    /// Symplectic Euler at `dt`, every bed's default.
    pub fn symplectic_euler(dt: f64) -> Self {
        IntegratorParams {
            kind: IntegratorKind::SYMPLECTIC_EULER,
            dt,
        }
    }

    /// Checks `dt` (the stable step is checked once the world exists).
    pub fn validate(&self) -> Result<(), ParamError> {
        params::positive("dt", self.dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every registered law key is checked against the registry's range, by its key path;
    /// a key the bed does not set is at its default and passes.
    #[test]
    fn law_keys_are_checked_against_the_registry() {
        let m = crate::pendulum::polyurethane();
        assert_eq!(m.validate(None), Ok(()));
        let with = |key, v| {
            let mut bad = m;
            bad.law.set(key, v);
            bad.validate(None).unwrap_err().to_string()
        };
        assert_eq!(
            with("kn", -1.0),
            "material.kn = -1: allowed: a finite value > 0"
        );
        assert_eq!(
            with("kt", f64::NAN),
            "material.kt = NaN: allowed: a finite value >= 0"
        );
        assert_eq!(
            with("poisson", 0.6),
            "material.poisson = 0.6: allowed: -1 < poisson <= 0.5"
        );
        let mut unset = m;
        unset.law = LawParams::default();
        assert_eq!(unset.validate(None), Ok(()));
        assert_eq!(unset.law_value("kn"), 1e4);
    }
}
