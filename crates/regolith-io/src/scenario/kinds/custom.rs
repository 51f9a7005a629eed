//! The `custom` kind: grains, walls and bodies listed one by one, read through the shared
//! schema.

use super::{Builtin, BuiltinText, Furnish, Keys, KindSpec, SchemaKeys, TimeBase};
use crate::scenario::validate;
use crate::scenario::{Scenario, SoilProbe};
use regolith_testbeds::observe::probe::Probe;

pub(super) static KIND: KindSpec = KindSpec {
    name: "custom",
    about: "grains, walls and bodies listed one by one",
    keys: Keys::Schema(SchemaKeys {
        timing: || (0.0, 1.0),
        own_tables: &[],
        table_defaults: |_| {},
        resolve: validate::resolve_custom,
        check_resolved: validate::check_listed,
        furnish: Some(Furnish {
            grains: Scenario::listed_grains,
            rest: Scenario::add_listed,
        }),
    }),
    columns: || SoilProbe.columns(),
    resumable: true,
    time: TimeBase::Simulated,
    own_summary: false,
    builtins: &[Builtin {
        name: "custom",
        about: "an example of a custom scenario: grains, wall segments and a fixed bar",
        text: BuiltinText::Toml(CUSTOM),
    }],
    build: Scenario::stepped_bed,
};

const CUSTOM: &str = r#"# regolith built-in scenario `custom`: parts listed one by one. Grains fall onto a floor;
# a fixed bar of circles stands in their way; the right wall is removed at t = 0.3 s.
scenario = "custom"
dt = 0.0001                 # time step [s]
settle_time = 0.0           # settle phase [s]
duration = 0.5              # drive phase [s]
thickness = 0.1             # out-of-plane depth [m]
gravity = [0.0, -9.81]      # [m/s^2]
integrator = "symplectic_euler"
skin = 0.001                # neighbour-list skin [m]

[output]
interval = 0.01             # time-series interval [s]
frames = 0.1                # frame interval [s]; 0: none
frame_formats = ["csv", "vtp"]  # {frame_formats}
render = false
photoelastic = false        # photoelastic pictures of the frames at the end ([photoelastic])
# observers = []            # observers added to the time series: {observers}

[material]
density = 3200.0            # [kg/m^3]
model = "linear"
kn = 10000.0                # [N/m]
kt = 500.0                  # [N/m]
cn = 8.97                   # [N s/m]
ct = 2.01                   # [N s/m]
young = 10000000.0          # [Pa] (hertz_mindlin only)
poisson = 0.3
friction = 0.75             # grain-grain mu_p
wall_friction = 0.5         # grain-wall mu_b
body_friction = 0.5         # grain-body mu_w
rolling_friction = 0.0

[[walls]]                   # floor
from = [0.0, 0.0]
to = [0.1, 0.0]

[[walls]]                   # left wall
from = [0.0, 0.0]
to = [0.0, 0.1]

[[walls]]                   # right wall, removed at t = 0.3 s
from = [0.1, 0.0]
to = [0.1, 0.1]
remove_at = 0.3

[[grains]]                  # position [m], velocity [m/s], spin [rad/s], radius [m]
x = 0.02
y = 0.03
vx = 0.0
vy = 0.0
omega = 0.0
radius = 0.002

[[grains]]
x = 0.025
y = 0.04
vx = 0.1
vy = 0.0
omega = 0.0
radius = 0.002

[[grains]]
x = 0.03
y = 0.05
vx = 0.0
vy = -0.5
omega = 5.0
radius = 0.003

[[grains]]
x = 0.06
y = 0.02
vx = -0.2
vy = 0.0
omega = 0.0
radius = 0.002

[[bodies]]
name = "bar"
circles = [[0.045, 0.004, 0.004], [0.05, 0.004, 0.004], [0.055, 0.004, 0.004]]  # [x, y, r] [m]
mass = 0.05                 # [kg] (default: density * area * thickness)
inertia = 0.0001            # [kg m^2] (default: from the circles)
motion = "fixed"            # fixed | free | { vx = [[t, v], ...], vy = "free", omega = "fixed" }
velocity = [0.0, 0.0]       # initial velocity [m/s]
omega = 0.0                 # initial angular velocity [rad/s]
gravity = true              # whether gravity acts on it
class = "body"              # body (friction mu_w) | wall (friction mu_b)
"#;
