//! The grain material and the time integration shared by the appendage beds (pendulum,
//! projectile, column): the `material.*`, `walls.friction`, `integrator` and `dt` keys, their
//! checks and the engine material they give. Each bed embeds these structs with its own
//! defaults (rubber disks, nylon, glass: derived in the beds' modules).

use crate::pair_materials::PairOverrides;
use crate::params::{self, ContactModel, IntegratorKind, ParamError};
use regolith_engine::contact::{Friction, LawParams};
use regolith_engine::world::Material;

/// Contact material of a bed's grains (keys `material.{density, model, kn, kt, young,
/// poisson, restitution, friction, body_friction, rolling_friction}` and `walls.friction`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialParams {
    /// `material.density` of the grains [kg/m^3].
    pub density: f64,
    /// `material.model`: the contact law.
    pub model: ContactModel,
    /// `material.kn` normal stiffness K_n of the linear law [N/m].
    pub kn: f64,
    /// `material.kt` tangential stiffness K_t of the linear law [N/m].
    pub kt: f64,
    /// `material.young` Young's modulus of the Hertz-Mindlin law \[Pa\].
    pub young: f64,
    /// `material.poisson` Poisson's ratio of the Hertz-Mindlin law.
    pub poisson: f64,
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
        LawParams::default()
            .with("kn", self.kn)
            .with("kt", self.kt)
            .with("young", self.young)
            .with("poisson", self.poisson)
            .with("restitution", self.restitution)
    }

    /// Mass of a grain disk of radius `r` and `thickness` \[kg\].
    pub fn grain_mass(&self, r: f64, thickness: f64) -> f64 {
        self.density * std::f64::consts::PI * r * r * thickness
    }

    /// Checks the contact keys (not the density, which each bed checks where its messages
    /// list it); `body_friction` names the key of the grain-body friction when the bed has a
    /// body. The first problem names its key, value and allowed range.
    pub fn validate(&self, body_friction: Option<&str>) -> Result<(), ParamError> {
        params::positive("material.kn", self.kn)?;
        params::non_negative("material.kt", self.kt)?;
        params::hertz_material(self.young, self.poisson)?;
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
