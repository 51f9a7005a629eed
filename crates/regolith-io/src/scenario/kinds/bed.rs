//! The `bed` kind: a bed of grains settling in a walled box, read through the shared schema.

use super::{Builtin, BuiltinText, Furnish, Keys, KindSpec, SchemaKeys, TimeBase};
use crate::scenario::validate;
use crate::scenario::{Scenario, SoilProbe};
use regolith_testbeds::observe::probe::Probe;

pub(super) static KIND: KindSpec = KindSpec {
    name: "bed",
    about: "a bed of grains settling in a walled box",
    keys: Keys::Schema(SchemaKeys {
        timing: || (1.0, 0.0),
        own_tables: &[],
        table_defaults: |_| {},
        resolve: validate::resolve_bed,
        check_resolved: |_, _| {},
        furnish: Some(Furnish {
            grains: Scenario::bed_grains,
            rest: Scenario::add_box,
        }),
    }),
    columns: || SoilProbe.columns(),
    resumable: true,
    time: TimeBase::Simulated,
    own_summary: false,
    builtins: &[Builtin {
        name: "bed",
        about: "a bed of ~1000 grains (Table 3.2) settling for 1 s in a walled box",
        text: BuiltinText::Toml(BED),
    }],
    build: Scenario::stepped_bed,
};

const BED: &str = r#"# regolith built-in scenario `bed`: a bed of grains settling under gravity in an open box.
# Defaults are seed Table 3.2. Every key is given; run it with `regolith run FILE`.
scenario = "bed"            # kind: {kinds}
dt = 0.0001                 # time step [s]; must not exceed the damped stable step (README)
settle_time = 1.0           # settle phase [s]
duration = 0.0              # drive phase after settling [s] (a bed has nothing to drive)
thickness = 0.1             # out-of-plane depth [m]: grain mass = density * pi r^2 * thickness
gravity = [0.0, -9.81]      # [m/s^2]
integrator = "symplectic_euler"  # {integrators}
skin = 0.001                # neighbour-list skin [m] (default: half the smallest radius)

[output]
interval = 0.01             # time between rows of timeseries.csv [s]
frames = 0.1                # time between grain frames [s]; 0: none
frame_formats = ["csv", "vtp"]  # csv: frames/NNNNNN.csv grain tables; vtp: ParaView frames + frames.pvd; contacts: frames/NNNNNN_contacts.csv
render = false              # draw pictures (forces/, plots/, chains.csv) at the end, as `regolith render`
photoelastic = false        # photoelastic pictures of the frames at the end ([photoelastic]; needs vtp and contacts frames)
# observers = []            # observers added to the time series: {observers}

[material]
density = 3200.0            # grain density [kg/m^3] (lunar regolith grains)
model = "linear"            # contact law: {models}
kn = 10000.0                # normal stiffness K_n [N/m]
kt = 500.0                  # tangential stiffness K_t [N/m]
cn = 8.97                   # normal damping C_n [N s/m]; or give restitution = e instead
ct = 2.01                   # tangential damping C_t [N s/m]
young = 10000000.0          # Young's modulus [Pa] (hertz_mindlin only)
poisson = 0.3               # Poisson ratio (hertz_mindlin only)
friction = 0.75             # grain-grain friction mu_p
body_friction = 0.5         # grain-body friction mu_w
rolling_friction = 0.0      # rolling friction mu_r (0: none)

[bed]
length = 0.3                # box length [m]
depth = 0.05                # filled depth [m]
radius_min = 0.002          # smallest grain radius [m] (or radius = r for a monodisperse bed)
radius_max = 0.002          # largest grain radius [m]
packing = "hcp"             # {packings}
seed = 1                    # random seed (random packing, polydisperse radii)
gap = 0.001                 # relative gap between lattice neighbours

[walls]
friction = 0.5              # grain-wall friction mu_b
kind = "segments"           # segments (analytic lines) | circles (fixed circles, as in the seed)
height = 0.1                # side-wall height [m] (default: twice the bed depth)
"#;
