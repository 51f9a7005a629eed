//! Building what a resolved [`Scenario`] runs: [`Scenario::prepare`] (through the registry of
//! kinds, [`kinds`]), the worlds of the schema kinds, their contact material and the time-step
//! check.

use super::*;
use regolith_testbeds::pair_materials::rolling_of;

/// A world ready to run, with what the run loop needs to sample it.
pub struct Built {
    /// The world at t = 0.
    pub world: World,
    /// The observer whose rows go to `timeseries.csv`.
    pub probe: Box<dyn Probe>,
    /// Steps to take (settle phase and drive phase).
    pub total_steps: u64,
    /// Steps between time-series rows.
    pub sample_every: u64,
    /// Critical time step of the world (seed Eq. 2.37) \[s\].
    pub critical_dt: f64,
    /// Non-fatal remarks (dt close to the stable bound).
    pub warnings: Vec<String>,
}

/// A wheel run ready to go: the settle and drive phases are driven by [`WheelSim`].
pub struct WheelBuilt {
    /// The wheel test bed at t = 0 (material, integrator and skin of the scenario).
    pub sim: WheelSim,
    /// The filter of `timeseries_filtered.csv`.
    pub filter: SavitzkyGolay,
    /// Longest settle phase, in steps (it ends earlier once the wheel rests).
    pub settle_steps: u64,
    /// Steps of the drive phase.
    pub drive_steps: u64,
    /// Critical time step of the world (seed Eq. 2.37) \[s\].
    pub critical_dt: f64,
    /// Non-fatal remarks (dt close to the stable bound).
    pub warnings: Vec<String>,
}

impl Scenario {
    /// The kind's test bed, ready to run (its registry entry's `build`).
    pub fn prepare(&self) -> Result<Box<dyn TestBed>, ScenarioErrors> {
        let mut bed = self.prepare_built()?;
        if let Some(path) = &self.spec.start_from {
            self.start_from(bed.as_mut(), path)?;
        }
        Ok(bed)
    }

    /// `start_from = "FILE"`: the bed takes its grains (with `start_from_bodies`, its whole
    /// world) from the saved state, after checking that no key of this scenario contradicts
    /// the state's.
    fn start_from(&self, bed: &mut dyn TestBed, path: &str) -> Result<(), ScenarioError> {
        let bad = |m: String| ScenarioError::new("start_from", format!("= \"{path}\": {m}"));
        let bytes = std::fs::read(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
        let state = super::saved::SavedState::decode(&bytes).map_err(|e| bad(e.0))?;
        let bodies = self.spec.start_from_bodies.unwrap_or(false);
        let differ = super::saved::contradicting_keys(&self.to_toml(), &state.scenario, bodies);
        if !differ.is_empty() {
            return Err(bad(format!(
                "its state contradicts this scenario: {}",
                differ.join("; ")
            )));
        }
        bed.start_from(&state.bed, bodies).map_err(|e| bad(e.0))
    }

    fn prepare_built(&self) -> Result<Box<dyn TestBed>, ScenarioErrors> {
        (self.kind.spec().build)(self)
    }

    /// The test bed of a kind built by [`Scenario::build`] (`bed`, `custom`): its world
    /// stepped and sampled, with no phases.
    pub(crate) fn stepped_bed(&self) -> Result<Box<dyn TestBed>, ScenarioErrors> {
        let b = self.build()?;
        Ok(Box::new(SteppedBed {
            kind: self.kind.name(),
            world: b.world,
            probe: b.probe,
            total_steps: b.total_steps,
            sample_every: b.sample_every,
            dt: self.spec.dt,
            critical_dt: b.critical_dt,
            warnings: b.warnings,
            resumed: false,
        }))
    }

    /// The test bed of a key-table kind ([`appendage`]).
    pub(crate) fn table_bed(&self) -> Result<Box<dyn TestBed>, ScenarioErrors> {
        Ok(Box::new(AppendageBed::new(
            self.appendage
                .clone()
                .expect("key-table kinds carry their parameters"),
            self.interval_warnings(),
        )))
    }

    /// The contact material.
    pub fn material(&self) -> Material {
        let m = &self.spec.material;
        let model = ContactModel::from_name(&m.model)
            .expect("resolved")
            .law(&m.law_params());
        let wall = match (&self.spec.walls, m.wall_friction) {
            (Some(w), _) => w.friction,
            (None, Some(f)) => f,
            (None, None) => schema::MaterialSection::DEFAULT_WALL_FRICTION,
        };
        // Only the kind that reads `[wheel]` keeps it (the others refuse it).
        let body = match &self.spec.wheel {
            Some(w) => w.friction,
            None => m
                .body_friction
                .unwrap_or(schema::MaterialSection::DEFAULT_BODY_FRICTION),
        };
        let friction = Friction {
            grain: m.friction,
            wall,
            body,
        };
        let law = ContactModel::from_name(&m.model).expect("resolved");
        let rolling = rolling_of(m.rolling_friction, &m.law_params());
        Material {
            pairs: m.pairs.resolve(law, &m.law_params(), friction, rolling),
            model,
            friction,
            rolling,
        }
    }

    /// Mass of a grain of radius `r`: density * pi r^2 * thickness \[kg\].
    pub fn grain_mass(&self, r: f64) -> f64 {
        self.spec.material.density * std::f64::consts::PI * r * r * self.spec.thickness
    }

    /// Centres and radii of the grains the scenario starts with, in id order (none for the
    /// kinds that build their own worlds).
    pub fn grain_list(&self) -> Vec<([f64; 2], f64, [f64; 2], f64)> {
        match self.furnish() {
            Some(f) => (f.grains)(self),
            None => Vec::new(),
        }
    }

    /// How [`Scenario::build`] makes the kind's world, if it does.
    fn furnish(&self) -> Option<&'static kinds::Furnish> {
        self.kind.schema_keys().and_then(|s| s.furnish.as_ref())
    }

    /// Builds the world; refuses a dt above the critical step (seed Eq. 2.37).
    pub fn build(&self) -> Result<Built, ScenarioErrors> {
        let s = &self.spec;
        let Some(furnish) = self.furnish() else {
            return Err(ScenarioError::new(
                "scenario",
                "this kind has its own phases: use Scenario::prepare".into(),
            )
            .into());
        };
        let mut world = World::new(WorldConfig {
            dt: s.dt,
            gravity: s.gravity,
            material: self.material(),
            integrator: Integrator::from_name(&s.integrator).expect("resolved"),
            skin: s.skin,
        });
        for (pos, radius, vel, omega) in self.grain_list() {
            world.add_grain(Grain {
                pos,
                vel,
                omega,
                radius,
                mass: self.grain_mass(radius),
            });
        }
        (furnish.rest)(self, &mut world);
        let (critical_dt, warnings) = self.check_dt(&world)?;
        let total = s.settle_time.unwrap_or(0.0) + s.duration.unwrap_or(0.0);
        let total_steps = (total / s.dt).round() as u64;
        let sample_every = ((s.output.interval / s.dt).round() as u64).max(1);
        Ok(Built {
            world,
            probe: Box::new(SoilProbe),
            total_steps,
            sample_every,
            critical_dt,
            warnings: [warnings, self.interval_warnings()].concat(),
        })
    }

    /// Refuses a dt above the critical step of `world`; returns the critical step and the
    /// warnings for a dt close to it.
    pub(crate) fn check_dt(&self, world: &World) -> Result<(f64, Vec<String>), ScenarioErrors> {
        let s = &self.spec;
        let critical_dt = world.critical_dt();
        let mut warnings = Vec::new();
        regolith_testbeds::params::stable_dt(s.dt, world).map_err(ScenarioError::from)?;
        if s.dt > 0.2 * critical_dt {
            warnings.push(format!(
                "dt = {} s is more than 0.2 of the critical time step {:.4e} s; results may be \
                 inaccurate (recommended dt <= {:.4e} s)",
                s.dt,
                critical_dt,
                0.2 * critical_dt
            ));
        }
        // Gear's predictor-corrector has a much smaller stability region than the one-step
        // schemes when contacts are damped: measured on the peer bed (critically damped
        // Table 3.2 contacts) it diverges at 0.16 and 0.08 dt_cr and agrees with Verlet at
        // 0.016 dt_cr.
        if matches!(world.integrator, regolith_engine::Integrator::Gear(_))
            && s.dt > 0.02 * critical_dt
        {
            warnings.push(format!(
                "integrator = \"gear\" with dt = {} s: Gear's predictor-corrector is unstable \
                 with damped contacts well below the critical step; use dt <= {:.4e} s \
                 (0.02 of the critical step {:.4e} s) or another integrator",
                s.dt,
                0.02 * critical_dt,
                critical_dt
            ));
        }
        Ok((critical_dt, warnings))
    }
}
