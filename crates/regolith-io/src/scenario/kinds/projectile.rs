//! The `projectile` kind: a ball shot into a packed or poured bed (seed 2.4.1), read from one
//! key table over [`ProjectileParams`].

use super::shared;
use super::{Builtin, BuiltinText, KindSpec, TimeBase};
use crate::scenario::appendage::{boolean, num, table_keys, Field, FrameOutput, Key, TableKind};
use crate::scenario::keyspec::{Range, DIMENSIONLESS, NO_UNIT};
use crate::scenario::Scenario;
use regolith_engine::World;
use regolith_testbeds::params::{ParamError, RunError};
use regolith_testbeds::phased;
use regolith_testbeds::projectile::{self, ProjectileParams, ProjectileRow, ProjectileRunner};
use regolith_testbeds::shapes::{Packing, PACKING_NAMES};
use toml::Value;

pub(super) static KIND: KindSpec = KindSpec {
    name: "projectile",
    about: "a ball shot into a packed or poured bed (seed 2.4.1)",
    keys: super::Keys::Table(table_keys::<ProjectileParams>()),
    columns: || ProjectileRow::COLUMNS.to_vec(),
    resumable: true,
    keeps_world: false,
    time: TimeBase::Drive("t since drive start (release) [s]"),
    own_summary: true,
    builtins: &[
        Builtin {
            name: "projectile",
            about: "a steel ball shot at 3 m/s into a packed bed of 329 nylon grains (seed 2.4.1)",
            text: BuiltinText::Defaults(
                "# regolith built-in scenario `projectile`: the validation case of seed section 2.4.1.\n\
         # A steel ball falls at projectile.speed into a closely packed bed of 47 x 7 nylon\n\
         # disks. Outputs: timeseries.csv (ball position, speed, penetration, grain energy),\n\
         # summary.json (impact_speed, final_speed, penetration).\n",
            ),
        },
        Builtin {
            name: "impact",
            about: "a steel disk shot at 3 m/s into ~2,260 poured bidisperse photoelastic disks (2D impact)",
            text: BuiltinText::Toml(IMPACT),
        },
    ],
    build: Scenario::table_bed,
};

impl TableKind for ProjectileParams {
    const NAME: &'static str = "projectile";
    fn pairs_mut(&mut self) -> Option<&mut regolith_testbeds::pair_materials::PairOverrides> {
        Some(&mut self.material.pairs)
    }

    fn keys() -> Vec<Key<Self>> {
        let mut keys = shared::time_step("");
        keys.extend([
            real!("settle_time", "bed settles before the release", settle_time)
                .unit("s")
                .range(Range::NON_NEGATIVE),
            real!("duration", "time after the release", duration)
                .unit("s")
                .range(Range::POSITIVE)
                .source("the seed shows 0-30 ms"),
            real!("thickness", "disk thickness", thickness)
                .unit("m")
                .range(Range::POSITIVE)
                .source("4r/3: a disk has the sphere's mass"),
            real!("output.interval", "time between rows", output_interval)
                .like(&shared::spec("output.interval")),
            Field::<Self> {
                key: "bed.packing",
                doc: "{packings} (random: poured, settles for settle_time)",
                get: |p, _| Value::String(p.packing.name().into()),
                set: |p, _, v| match v.as_str().and_then(Packing::from_name) {
                    Some(packing) => {
                        p.packing = packing;
                        Ok(())
                    }
                    None => Err(format!(
                        "= {v}: allowed one of {}",
                        PACKING_NAMES.join(", ")
                    )),
                },
                computed: false,
            }
            .keywords(|| PACKING_NAMES.to_vec()),
            Field::<Self> {
                key: "bed.bidisperse",
                doc:
                    "random packing: radii are radius_min or radius, equally likely (else uniform)",
                get: |p, _| Value::Boolean(p.bidisperse),
                set: |p, _, v| {
                    p.bidisperse = boolean(v)?;
                    Ok(())
                },
                computed: false,
            }
            .unit(NO_UNIT)
            .range(Range::NotApplicable),
            integer!("bed.columns", "grains per row", columns)
                .unit(DIMENSIONLESS)
                .range(Range::at_least(2.0)),
            integer!("bed.rows", "rows", rows)
                .unit(DIMENSIONLESS)
                .range(Range::at_least(1.0))
                .source("47 x 7 = 329 grains, seed 2.4.1"),
            real!(
                "bed.play",
                "box width beyond the lattice's, half on each side",
                play
            )
            .unit("m")
            .range(Range::NON_NEGATIVE),
            real!("bed.radius", "grain radius (the largest)", grain_radius)
                .unit("m")
                .range(Range::POSITIVE),
            optional_real!(
                "bed.radius_min",
                "smallest radius: uniform in [radius_min, radius] (default: monodisperse)",
                radius_min => |p: &ProjectileParams| p.radius_min.unwrap_or(p.grain_radius)
            )
            .unit("m")
            .range(Range::POSITIVE),
            integer!("bed.seed", "random seed of the radii", seed)
                .unit(DIMENSIONLESS)
                .range(Range::NON_NEGATIVE),
        ]);
        keys.extend(shared::material(
            &["material.body_friction"],
            &[
                ("material.density", "nylon"),
                ("material.kn", "see the projectile module"),
                ("material.young", "nylon"),
                ("material.poisson", "nylon"),
                ("material.body_friction", "grain on the projectile"),
            ],
        ));
        keys.extend([
            real!("projectile.radius", "ball radius", projectile_radius)
                .unit("m")
                .range(Range::POSITIVE)
                .source("steel ball"),
            real!(
                "projectile.density",
                "ball density (mass of a sphere)",
                projectile_density
            )
            .unit("kg/m^3")
            .range(Range::POSITIVE),
            Field::<Self> {
                key: "projectile.thickness",
                doc: "ball thickness: a disk of it (2D intruders); 0 or unset: a sphere's mass",
                get: |p, _| Value::Float(p.projectile_thickness.unwrap_or(0.0)),
                set: |p, _, v| {
                    let t = num(v)?;
                    p.projectile_thickness = (t != 0.0).then_some(t);
                    Ok(())
                },
                computed: false,
            }
            .unit("m")
            .range(Range::NON_NEGATIVE),
            real!("projectile.speed", "speed at release, downwards", speed)
                .unit("m/s")
                .range(Range::NON_NEGATIVE),
            real!(
                "projectile.gap",
                "gap between the ball and the surface at release",
                gap
            )
            .unit("m")
            .range(Range::NON_NEGATIVE),
            optional_real!(
                "projectile.x",
                "release x from the left wall (default: the box's middle)",
                x => |p: &ProjectileParams| p.x.unwrap_or(0.5 * p.box_width())
            )
            .unit("m")
            .range(Range::FINITE),
            real!(
                "projectile.drag_from",
                "drag window: from this depth of the ball's lowest point (summary drag_force)",
                drag_from
            )
            .unit("m")
            .range(Range::NON_NEGATIVE),
            real!(
                "projectile.drag_to",
                "drag window: to this depth (> drag_from)",
                drag_to
            )
            .unit("m")
            .range(Range::FINITE),
        ]);
        keys
    }

    fn check(&self) -> Result<(), ParamError> {
        self.validate()
    }

    fn timing(&self) -> (f64, f64) {
        (self.integrator.dt, self.output_interval)
    }

    fn default_summary(&self) -> Vec<(&'static str, f64)> {
        projectile::ProjectileSummary::default().entries()
    }

    /// The ball's fall into the grains is the point: frames every 5 ms (the seed shows it at
    /// 10 ms intervals, Figure 2.9).
    fn frames() -> FrameOutput {
        FrameOutput {
            frames: 0.005,
            ..Default::default()
        }
    }

    fn pieces(
        &self,
        prepare: &mut dyn FnMut(&mut World),
    ) -> Result<Option<Box<dyn phased::Runner>>, RunError> {
        let mut setup = projectile::projectile_world(self)?;
        prepare(&mut setup.world);
        Ok(Some(Box::new(ProjectileRunner::new(setup))))
    }
}

shared_params!(ProjectileParams);

const IMPACT: &str = r#"# regolith built-in scenario `impact`: granular impact on a disordered 2D bed, the set-up of
# the photoelastic impact experiments (Clark, Petersen & Behringer 2014; Krizou & Clark 2020):
# a steel disk of the disks' thickness falls at projectile.speed into a poured, settled bed of
# bidisperse polyurethane disks (radii 2.5 and 3.5 mm, the seed's 60A sheet of section 4.1).
# The `projectile` built-in is the seed's ordered (lattice) bed, which the ball bounces off.
# Outputs: timeseries.csv (ball position, speed, penetration, contact force), summary.json
# (peak_force, peak_time, drag_force and drag_speed over the drag window, penetration).
scenario = "projectile"
dt = 0.000015                    # time step [s] (0.15 of sqrt(m/K_n) = 1.0e-4 s of a small disk)
integrator = "symplectic_euler"  # {integrators}
settle_time = 0.8                # the poured disks fall and come to rest before the release [s]
duration = 0.08                  # time after the release [s]
thickness = 0.00476              # disk thickness [m] (4.76 mm sheet, seed 4.1)

[output]
interval = 0.0002                # time between rows [s]
frames = 0.0                     # time between grain frames [s]; 0: none
frame_formats = ["csv", "vtp"]   # {frame_formats}
render = false                   # pictures of the run at its end (regolith render)
photoelastic = false             # photoelastic pictures at its end (regolith photoelastic render)

[bed]
packing = "random"               # poured: random placement in a box 60 disks wide, 60 tall, then settling
bidisperse = true                # radii radius_min and radius, equally likely (size ratio 1.4: no crystals)
columns = 60                     # box width in large-disk diameters
rows = 60                        # height of the pour in large-disk diameters (settles to ~28)
play = 0.0                       # no play: the box is the bed's
radius = 0.0035                  # large disks [m]
radius_min = 0.0025              # small disks [m]
seed = 1                         # seed of the placement and the sizes

[material]                       # 60A polyurethane disks (as the pendulum_experiment built-in)
density = 1200.0                 # polyurethane rubber [kg/m^3] (typical of 60A; not in the seed)
model = "linear"                 # contact law: {models}
kn = 11424.0                     # normal stiffness [N/m]: E* t, E = 3.6 MPa (60A), nu = 0.5
kt = 7616.0                      # tangential stiffness [N/m]: Mindlin's 2(1-nu)/(2-nu) K_n
young = 3600000.0                # Young's modulus [Pa] (hertz_mindlin): 60A polyurethane
poisson = 0.5                    # Poisson's ratio (hertz_mindlin): rubber
restitution = 0.6                # head-on restitution (60A rebound resilience ~40%)
friction = 0.7                   # rubber on rubber (not in the seed)
body_friction = 0.5              # rubber on steel (not in the seed)

[walls]
friction = 0.5                   # rubber on the acrylic walls (not in the seed)

[projectile]
radius = 0.01                    # intruder radius [m] (20 mm: about three large disks)
density = 7850.0                 # steel [kg/m^3]
thickness = 0.00476              # a disk as thick as the grains (mass 11.7 g)
speed = 3.0                      # speed at release, downwards [m/s]
gap = 0.0005                     # gap between the intruder and the settled surface at release [m]
drag_from = 0.007                # drag window: from one large-disk diameter deep [m]
drag_to = 0.021                  # ... to three [m]
"#;
