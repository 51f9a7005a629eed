//! Building what a resolved [`Scenario`] runs: [`Scenario::prepare`] (through the registry of
//! kinds, [`kinds`]), the worlds of the schema kinds, their contact material and the time-step
//! check.

use super::*;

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
    /// Critical time step of the world (seed Eq. 2.37) [s].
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
    /// Critical time step of the world (seed Eq. 2.37) [s].
    pub critical_dt: f64,
    /// Non-fatal remarks (dt close to the stable bound).
    pub warnings: Vec<String>,
}

/// The wheel engine's parameters of a scenario file whose keywords (`bed.packing`,
/// `control.mode`) are validated.
pub(crate) fn wheel_params_of(f: &File) -> WheelParams {
    let d = WheelParams::default();
    let m = &f.material;
    let b = f.bed.clone().unwrap_or_default();
    let w = f.wheel.clone().unwrap_or_default();
    let c = f.control.clone().unwrap_or_default();
    let rmin = b.radius_min.or(b.radius).unwrap_or(d.bed.radius);
    let rmax = b.radius_max.or(b.radius).unwrap_or(rmin);
    WheelParams {
        dt: f.dt,
        duration: f.duration.unwrap_or(d.duration),
        settle_time: f.settle_time.unwrap_or(d.settle_time),
        thickness: f.thickness,
        gravity: f.gravity,
        output_interval: f.output.interval,
        material: WheelMaterial {
            density: m.density,
            kn: m.kn,
            kt: m.kt,
            // Restitution damping replaces these in the world's material (Scenario::material).
            cn: m.cn.unwrap_or(0.0),
            ct: m.ct.unwrap_or(0.0),
            friction: m.friction,
            wall_friction: f
                .walls
                .as_ref()
                .map_or(d.material.wall_friction, |w| w.friction),
        },
        bed: BedParams {
            length: b.length.unwrap_or(d.bed.length),
            depth: b.depth.unwrap_or(d.bed.depth),
            radius: rmin,
            radius_min: Some(rmin),
            radius_max: Some(rmax),
            packing: Packing::from_name(&b.packing).expect("validated"),
            seed: b.seed,
        },
        wheel: WheelSpec {
            radius: w.radius,
            lugs: w.lugs,
            lug_length: w.lug_length,
            lug_width: w.lug_width,
            mass: w.mass,
            inertia: w.inertia,
            load: w.load,
            friction: w.friction,
            x0: w.x0,
        },
        control: ControlParams {
            mode: ControlMode::from_name(&c.mode).expect("validated"),
            omega: c.omega,
            slip: c.slip,
            traction_load: c.traction_load,
            gain: c.gain,
            torque: c.torque,
            hold_height: c.hold_height,
        },
        high_force: f.observe.as_ref().map_or(d.high_force, |o| o.high_force),
    }
}

impl Scenario {
    /// The wheel engine's parameters (`wheel` kind).
    pub fn wheel_params(&self) -> WheelParams {
        wheel_params_of(&self.spec)
    }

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
        let state = crate::checkpoint::SavedState::decode(&bytes).map_err(|e| bad(e.0))?;
        let bodies = self.spec.start_from_bodies.unwrap_or(false);
        let differ =
            crate::checkpoint::contradicting_keys(&self.to_toml(), &state.scenario, bodies);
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

    /// The wheel test bed ([`Scenario::build_wheel`]).
    pub(crate) fn wheel_bed(&self) -> Result<Box<dyn TestBed>, ScenarioErrors> {
        let w = self.build_wheel()?;
        Ok(Box::new(WheelBed::new(
            w.sim,
            w.filter,
            w.settle_steps,
            w.drive_steps,
            w.critical_dt,
            w.warnings,
        )))
    }

    /// Builds the wheel test bed (`wheel` kind): the engine's world with the scenario's
    /// contact material (so `material.restitution` and `hertz_mindlin` apply to the wheel
    /// too), integrator and skin.
    pub fn build_wheel(&self) -> Result<WheelBuilt, ScenarioErrors> {
        let s = &self.spec;
        let mut sim = WheelSim::new(self.wheel_params())
            .map_err(|e| ScenarioError::new(&e.key, e.message()))?;
        sim.world.material = self.material();
        sim.world.integrator = Integrator::from_name(&s.integrator).expect("resolved");
        if let Some(skin) = s.skin {
            sim.world.neighbors.skin = skin;
        }
        let (critical_dt, warnings) = self.check_dt(&sim.world)?;
        let f = s.filter.clone().unwrap_or_default();
        let filter = SavitzkyGolay::new(f.window, f.order)
            .map_err(|e| ScenarioError::new("filter.window", e.to_string()))?;
        let p = &sim.params;
        let settle_steps = (p.settle_time / p.dt).round() as u64;
        let drive_steps = (p.duration / p.dt).round() as u64;
        Ok(WheelBuilt {
            sim,
            filter,
            settle_steps,
            drive_steps,
            critical_dt,
            warnings: [warnings, self.interval_warnings()].concat(),
        })
    }

    /// The contact material.
    pub fn material(&self) -> Material {
        let m = &self.spec.material;
        let damping = match m.restitution {
            Some(e) => Damping::from_restitution(e),
            None => Damping::absolute(m.cn.unwrap_or(0.0), m.ct.unwrap_or(0.0)),
        };
        let model = ContactModel::from_name(&m.model)
            .expect("resolved")
            .law(m.kn, m.kt, m.young, m.poisson, damping);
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
        Material {
            model,
            friction: Friction {
                grain: m.friction,
                wall,
                body,
            },
            rolling: if m.rolling_friction > 0.0 {
                Rolling::with_default_stiffness(m.rolling_friction, m.kn)
            } else {
                Rolling::NONE
            },
        }
    }

    /// Mass of a grain of radius `r`: density * pi r^2 * thickness [kg].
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

    /// The grains of a generated bed, at rest.
    pub(crate) fn bed_grains(&self) -> Vec<kinds::GrainStart> {
        shapes::bed(&self.bed_spec())
            .into_iter()
            .map(|(p, r)| (p, r, [0.0; 2], 0.0))
            .collect()
    }

    /// The grains listed one by one (`[[grains]]`).
    pub(crate) fn listed_grains(&self) -> Vec<kinds::GrainStart> {
        self.spec
            .grains
            .iter()
            .map(|g| ([g.x, g.y], g.radius, [g.vx, g.vy], g.omega))
            .collect()
    }

    /// The walls (`[[walls]]`) and bodies (`[[bodies]]`) listed one by one.
    pub(crate) fn add_listed(&self, world: &mut World) {
        for w in &self.spec.wall_segments {
            let mut wall = Wall::new(w.from, w.to);
            wall.remove_at = w.remove_at;
            world.add_wall(wall);
        }
        for (k, b) in self.spec.bodies.iter().enumerate() {
            world.add_body(self.custom_body(k, b));
        }
    }

    fn bed_spec(&self) -> BedSpec {
        let b = self.spec.bed.as_ref().expect("resolved bed");
        BedSpec {
            length: b.length.expect("resolved"),
            depth: b.depth.expect("resolved"),
            radius_min: b.radius_min.expect("resolved"),
            radius_max: b.radius_max.expect("resolved"),
            packing: Packing::from_name(&b.packing).expect("resolved"),
            gap: b.gap.unwrap_or(schema::BedSection::DEFAULT_GAP),
            seed: b.seed,
        }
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
    fn check_dt(&self, world: &World) -> Result<(f64, Vec<String>), ScenarioErrors> {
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

    /// The open box around a bed: analytic segments or fixed circles of the largest grain
    /// radius, overlapping by half a radius so that no grain slips between them.
    pub(crate) fn add_box(&self, world: &mut World) {
        let b = self.spec.bed.as_ref().expect("resolved bed");
        let w = self.spec.walls.as_ref().expect("resolved walls");
        let height = w.height.expect("resolved");
        let length = b.length.expect("resolved");
        if WallKind::from_name(&w.kind).expect("resolved") == WallKind::Segments {
            for wall in walls::open_box(0.0, length, 0.0, height) {
                world.add_wall(wall);
            }
            return;
        }
        let r = b.radius_max.expect("resolved");
        let step = r;
        let line = |a: [f64; 2], c: [f64; 2]| -> Vec<[f64; 2]> {
            let len = ((c[0] - a[0]).powi(2) + (c[1] - a[1]).powi(2)).sqrt();
            let n = (len / step).ceil() as usize;
            (0..=n)
                .map(|k| {
                    let s = k as f64 / n.max(1) as f64;
                    [a[0] + s * (c[0] - a[0]), a[1] + s * (c[1] - a[1])]
                })
                .collect()
        };
        let sides = [
            ("floor", line([-r, -r], [length + r, -r])),
            ("left_wall", line([-r, 0.0], [-r, height])),
            ("right_wall", line([length + r, 0.0], [length + r, height])),
        ];
        for (name, pts) in sides {
            let n = pts.len() as f64;
            let c = [
                pts.iter().map(|p| p[0]).sum::<f64>() / n,
                pts.iter().map(|p| p[1]).sum::<f64>() / n,
            ];
            let circles = pts
                .iter()
                .map(|p| BodyCircle {
                    local: [p[0] - c[0], p[1] - c[1]],
                    radius: r,
                })
                .collect();
            let mass = self.grain_mass(r) * n;
            let mut body = Body::new(name, c, mass, mass * r * r, circles).fixed();
            body.class = ElementClass::Wall;
            body.gravity = false;
            world.add_body(body);
        }
    }

    fn custom_body(&self, k: usize, b: &schema::BodySpec) -> Body {
        let (com, mass, inertia) =
            body_mass_properties(self.spec.material.density, self.spec.thickness, b);
        let circles = b
            .circles
            .iter()
            .map(|c| BodyCircle {
                local: [c[0] - com[0], c[1] - com[1]],
                radius: c[2],
            })
            .collect();
        let name = b.name.clone().unwrap_or_else(|| format!("body{k}"));
        let mut body = Body::new(&name, com, mass, inertia, circles);
        let named = |n: &str| dof_of(n).expect("resolved");
        let dof = |d: &DofSpec| match d {
            DofSpec::Name(n) => named(n),
            DofSpec::Table(p) => Dof::Prescribed(Schedule {
                points: p.iter().map(|q| (q[0], q[1])).collect(),
            }),
        };
        body.motion = match &b.motion {
            MotionSpec::Name(n) => [named(n), named(n), named(n)],
            MotionSpec::Table(t) => [dof(&t.vx), dof(&t.vy), dof(&t.omega)],
        };
        body.vel = b.velocity;
        body.omega = b.omega;
        body.gravity = b.gravity;
        body.class = body_class_of(&b.class).expect("resolved");
        body
    }
}
