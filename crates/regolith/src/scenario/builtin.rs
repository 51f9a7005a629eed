//! Built-in scenarios, kept as complete, commented TOML: `regolith scenario print NAME` shows
//! exactly the text that `regolith run NAME` runs.

/// (name, one-line description, TOML text).
const BUILTINS: &[(&str, &str, &str)] = &[
    (
        "bed",
        "a bed of ~1000 grains (Table 3.2) settling for 1 s in a walled box",
        BED,
    ),
    (
        "custom",
        "an example of a custom scenario: grains, wall segments and a fixed bar",
        CUSTOM,
    ),
];

/// Names of the built-in scenarios.
pub fn names() -> Vec<&'static str> {
    BUILTINS.iter().map(|b| b.0).collect()
}

/// One-line description of each built-in.
pub fn descriptions() -> Vec<(&'static str, &'static str)> {
    BUILTINS.iter().map(|b| (b.0, b.1)).collect()
}

/// The TOML text of a built-in.
pub fn text(name: &str) -> Option<&'static str> {
    BUILTINS.iter().find(|b| b.0 == name).map(|b| b.2)
}

const BED: &str = r#"# regolith built-in scenario `bed`: a bed of grains settling under gravity in an open box.
# Defaults are seed Table 3.2. Every key is given; run it with `regolith run FILE`.
scenario = "bed"            # kind: bed | custom
dt = 0.0001                 # time step [s]; must not exceed sqrt(m/K_n) (seed Eq. 2.37)
settle_time = 1.0           # settle phase [s]
duration = 0.0              # drive phase after settling [s] (a bed has nothing to drive)
thickness = 0.1             # out-of-plane depth [m]: grain mass = density * pi r^2 * thickness
gravity = [0.0, -9.81]      # [m/s^2]
integrator = "symplectic_euler"  # symplectic_euler | velocity_verlet | forward_euler | gear
skin = 0.001                # neighbour-list skin [m] (default: half the smallest radius)

[output]
interval = 0.01             # time between rows of timeseries.csv [s]
frames = 0.1                # time between grain frames [s]; 0: none
frame_formats = ["csv"]     # frames/NNNNNN.csv: id,x,y,vx,vy,omega,radius,fx,fy,contact_force

[material]
density = 3200.0            # grain density [kg/m^3] (lunar regolith grains)
model = "linear"            # linear | hertz_mindlin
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
packing = "hcp"             # hcp | square | random
seed = 1                    # random seed (random packing, polydisperse radii)
gap = 0.001                 # relative gap between lattice neighbours

[walls]
friction = 0.5              # grain-wall friction mu_b
kind = "segments"           # segments (analytic lines) | circles (fixed circles, as in the seed)
height = 0.1                # side-wall height [m] (default: twice the bed depth)
"#;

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
frame_formats = ["csv"]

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
