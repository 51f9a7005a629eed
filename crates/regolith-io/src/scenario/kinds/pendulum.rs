//! The `pendulum` kind: a bar turning about a pivot through a bed (seed 4.3), read from one
//! key table over [`PendulumParams`].

use super::shared;
use super::{Builtin, BuiltinText, KindSpec, TimeBase};
use crate::scenario::appendage::{table_keys, Key, TableKind};
use crate::scenario::keyspec::Range;
use crate::scenario::Scenario;
use regolith_engine::World;
use regolith_testbeds::params::{ParamError, RunError};
use regolith_testbeds::pendulum::{self, PendulumParams, PendulumRow, PendulumRunner};
use regolith_testbeds::phased;

pub(super) static KIND: KindSpec = KindSpec {
    name: "pendulum",
    about: "a bar turning about a pivot through a bed (seed 4.3)",
    keys: super::Keys::Table(table_keys::<PendulumParams>()),
    columns: || PendulumRow::COLUMNS.to_vec(),
    resumable: true,
    keeps_world: false,
    time: TimeBase::Drive("t since drive start [s]"),
    own_summary: true,
    builtins: &[
        Builtin {
            name: "pendulum",
            about: "a bar turning at 10 rad/s about a pivot through 2093 rubber disks (seed 4.3)",
            text: BuiltinText::Defaults(
                "# regolith built-in scenario `pendulum`: the single-actuator leg of seed section 4.3.\n\
                 # An aluminium bar 160 x 15 mm turns at a constant angular speed about a pivot 132 mm\n\
                 # above a bed of polyurethane disks, sweeping 28 mm deep through it. Outputs:\n\
                 # timeseries.csv (torque, reaction force, power, contacts, forces), summary.json.\n",
            ),
        },
        Builtin {
            name: "pendulum_experiment",
            about: "the seed's pendulum rig (4.3): 520 14 mm disks in 40 x 13 hcp, omega = 0.818 rad/s",
            text: BuiltinText::Toml(PENDULUM_EXPERIMENT),
        },
    ],
    build: Scenario::table_bed,
};

impl TableKind for PendulumParams {
    const NAME: &'static str = "pendulum";
    fn pairs_mut(&mut self) -> Option<&mut regolith_testbeds::pair_materials::PairOverrides> {
        Some(&mut self.material.pairs)
    }

    fn keys() -> Vec<Key<Self>> {
        let mut keys = shared::time_step("0.15 of the critical step of a 3.5 mm disk");
        keys.extend([
            real!("settle_time", "bed settles, bar at rest above it", settle_time)
                .unit("s")
                .range(Range::NON_NEGATIVE),
            optional_real!(
                "duration",
                "drive phase (default: the bar sweeps through the bed and 20% more)",
                duration => |p: &PendulumParams| p.drive_duration()
            )
            .unit("s")
            .range(Range::POSITIVE),
            real!("thickness", "disk thickness", thickness)
                .unit("m")
                .range(Range::POSITIVE)
                .source("4.76 mm sheet, seed 4.1"),
            real!("output.interval", "time between rows of timeseries.csv", output_interval)
                .like(&shared::spec("output.interval")),
            real!(
                "observe.high_force",
                "a grain whose contact-force resultant exceeds this is high-force",
                high_force
            )
            .unit("N")
            .range(Range::NON_NEGATIVE),
            real!("pendulum.length", "bar length from the pivot to its tip", length)
                .unit("m")
                .range(Range::POSITIVE)
                .source("seed 4.3: L_p = 0.16 m"),
            real!("pendulum.width", "bar width (less than its length)", width)
                .unit("m")
                .range(Range::POSITIVE)
                .source("seed 4.3: 15 mm"),
            real!(
                "pendulum.pivot_height",
                "pivot above the bed surface (reaches length - pivot_height deep when vertical)",
                pivot_height
            )
            .unit("m")
            .range(Range::POSITIVE)
            .source("seed 4.3: 28 mm deepest reach"),
            real!(
                "pendulum.omega",
                "constant angular speed (non-zero; its sign: the sweep's direction)",
                omega
            )
                .unit("rad/s")
                .range(Range::FINITE)
                .source("seed 4.3: 8-40 in DEM, 0.409-2.454 in experiments"),
            real!(
                "pendulum.start_angle",
                "bar angle from the downward vertical at the drive's start; must clear the bed",
                start_angle
            )
            .unit("rad")
            .range(Range::FINITE),
            real!("pendulum.bar_thickness", "bar thickness (mass only)", bar_thickness)
                .unit("m")
                .range(Range::POSITIVE),
            real!("pendulum.bar_density", "bar density", bar_density)
                .unit("kg/m^3")
                .range(Range::POSITIVE)
                .source("aluminium"),
            optional_real!(
                "pendulum.circle_radius",
                "largest circle lining the bar (default: bed.radius)",
                bar_circle_radius => |p: &PendulumParams| p.bar_circle_radius.unwrap_or(p.grain_radius)
            )
            .unit("m")
            .range(Range::POSITIVE),
            real!("bed.length", "box length", bed_length)
                .unit("m")
                .range(Range::POSITIVE)
                .source("the experiment's 40 disks of 14 mm"),
            real!("bed.depth", "filled depth", bed_depth)
                .unit("m")
                .range(Range::POSITIVE)
                .source("13 rows of 14 mm disks"),
            real!("bed.radius", "grain radius", grain_radius)
                .unit("m")
                .range(Range::POSITIVE)
                .source("the seed's DEM, half the experiment's 7 mm"),
        ]);
        keys.extend(shared::material(
            &["material.body_friction"],
            &[
                ("material.density", "polyurethane rubber"),
                ("material.kn", "E* t, E = 3.6 MPa (60A), nu = 0.5"),
                ("material.kt", "Mindlin's 2(1-nu)/(2-nu) K_n"),
                ("material.young", "60A polyurethane"),
                ("material.poisson", "rubber"),
                ("material.restitution", "60A rebound resilience ~40%"),
                ("material.friction", "rubber on rubber"),
                ("material.body_friction", "rubber on the aluminium bar"),
                ("walls.friction", "rubber on the acrylic walls"),
            ],
        ));
        keys
    }

    fn check(&self) -> Result<(), ParamError> {
        self.validate()
    }

    fn timing(&self) -> (f64, f64) {
        (self.integrator.dt, self.output_interval)
    }

    fn default_summary(&self) -> Vec<(&'static str, f64)> {
        pendulum::PendulumSummary::default().entries()
    }

    fn pieces(
        &self,
        prepare: &mut dyn FnMut(&mut World),
    ) -> Result<Option<Box<dyn phased::Runner>>, RunError> {
        let mut setup = pendulum::pendulum_world(self)?;
        prepare(&mut setup.world);
        Ok(Some(Box::new(PendulumRunner::new(setup))))
    }
}

shared_params!(PendulumParams);

const PENDULUM_EXPERIMENT: &str = r#"# regolith built-in scenario `pendulum_experiment`: the photoelastic pendulum rig of seed
# section 4.3, at the rig's own sizes and speeds (the `pendulum` built-in is the seed's DEM,
# with disks of half the size and faster). An aluminium bar 160 x 15 x 3 mm turns about the
# motor shaft 132 mm above the surface (reaching 28 mm deep) through 520 polyurethane disks of
# 14 mm (40 x 13, hexagonal packing) cut from a 4.76 mm sheet (section 4.1). The motor speeds
# of the experiments are 0.409, 0.818, 1.636 and 2.454 rad/s after the 128:1 gearhead; the
# seed reports its torque (Eq. 4.1) at 0.818 rad/s. Rows come at the camera's 1000 fps; for
# photoelastic frames at the same rate set output.frames = 0.001 with
# output.frame_formats = ["vtp", "contacts"] (about 2,400 frames for the whole sweep).
# Outputs: timeseries.csv (torque, reaction force, power, contacts, forces), summary.json.
scenario = "pendulum"
dt = 0.00004                     # time step [s] (0.15 of the critical step sqrt(m/K_n) = 2.8e-4 s of a 7 mm disk)
integrator = "symplectic_euler"  # {integrators}
settle_time = 0.1                # bed settles, bar at rest above it [s]
thickness = 0.00476              # disk thickness [m] (4.76 mm sheet, seed 4.1)

[output]
interval = 0.001                 # time between rows of timeseries.csv [s] (the camera's 1000 fps, seed 4.1)
frames = 0.0                     # time between grain frames [s]; 0: none (0.001: the camera's rate)
frame_formats = ["vtp", "contacts"]  # what photoelastic pictures need
render = false                   # pictures of the run at its end (regolith render)
photoelastic = false             # photoelastic pictures at its end (needs frames)

[observe]
high_force = 0.05                # a grain whose contact-force resultant exceeds this is high-force [N]

[pendulum]
length = 0.16                    # bar length from the shaft to its tip [m] (seed 4.3: L_p = 0.16 m)
width = 0.015                    # bar width [m] (160 x 15 x 3 mm aluminium bar, seed 4.3)
pivot_height = 0.132             # shaft above the bed surface [m] (28 mm deepest reach)
omega = 0.818                    # motor speed after the gearhead [rad/s] (seed: 0.409, 0.818, 1.636, 2.454)
start_angle = -1.0               # bar angle from the downward vertical at the drive's start [rad]; must clear the bed
bar_thickness = 0.003            # bar thickness [m] (mass only)
bar_density = 2700.0             # bar density [kg/m^3] (aluminium)
circle_radius = 0.0035           # circles lining the bar [m]: half a disk radius, for the bar's flat faces (7 mm circles on a 15 mm bar leave notches a disk wedges into)

[bed]
length = 0.567                   # box length [m]: 40 disks of 14 mm in every row, rows offset by half a disk
depth = 0.1594922678357857       # filled depth [m]: 13 hcp rows of 14 mm disks (14 mm + 12 x 12.12 mm)
radius = 0.007                   # disk radius [m] (14 mm dies, seed 4.1)

[material]
density = 1200.0                 # polyurethane rubber [kg/m^3] (not in the seed; typical of 60A polyurethane)
# Contact law: two rubber disks pressed together are a line contact, whose compliance grows
# with ln(4R/a) (Johnson 1985, Contact Mechanics, sec. 5.6; the approach of a disk between two
# contacts, Puttock & Thwaite 1969): its secant stiffness at these sizes is 4.1e3 N/m at 1 N and
# 5.0e3 N/m at 3.5 N, and it softens towards small loads. The Hertz law below gives 3.3e3 and
# 5.0e3 N/m at the same loads and softens the same way; the linear K_n = E* t = 11,424 N/m is
# 2.3-2.8x stiffer at every load of the experiment.
model = "hertz_mindlin"          # contact law: {models}
kn = 11424.0                     # normal stiffness [N/m] (linear only): E* t, E = 3.6 MPa (60A), nu = 0.5
kt = 7616.0                      # tangential stiffness [N/m] (linear only): Mindlin's 2(1-nu)/(2-nu) K_n
young = 3600000.0                # Young's modulus [Pa]: 60A polyurethane (the seed gives hardness 60A only)
poisson = 0.5                    # Poisson's ratio: rubber
restitution = 0.6                # head-on restitution (60A rebound resilience ~40%)
friction = 0.7                   # rubber on rubber (not in the seed)
body_friction = 0.5              # rubber on the aluminium bar (not in the seed)

[walls]
friction = 0.5                   # rubber on the acrylic walls (not in the seed)
"#;
