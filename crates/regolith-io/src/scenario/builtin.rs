//! Built-in scenarios, kept as complete, commented TOML: `regolith scenario print NAME` shows
//! exactly the text that `regolith run NAME` runs.

/// (name, one-line description, TOML text).
const BUILTINS: &[(&str, &str, &str)] = &[
    (
        "wheel",
        "the lugged wheel of Table 3.3 on ~10,700 grains of Table 3.2, omega = 2 rad/s (default)",
        WHEEL,
    ),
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
    (
        "pendulum_experiment",
        "the seed's pendulum rig (4.3): 520 14 mm disks in 40 x 13 hcp, omega = 0.818 rad/s",
        PENDULUM_EXPERIMENT,
    ),
    (
        "impact",
        "a steel disk shot at 3 m/s into ~2,260 poured bidisperse photoelastic disks (2D impact)",
        IMPACT,
    ),
    (
        "wheel_experiment",
        "the seed's wheel rig (4.2): 228 mm wheel, 18 lugs of 25 mm, 520 14 mm disks, 0.409 rad/s",
        WHEEL_EXPERIMENT,
    ),
];

/// Names of the built-in scenarios.
pub fn names() -> Vec<&'static str> {
    BUILTINS.iter().chain(GENERATED).map(|b| b.0).collect()
}

/// One-line description of each built-in.
pub fn descriptions() -> Vec<(&'static str, &'static str)> {
    BUILTINS
        .iter()
        .chain(GENERATED)
        .map(|b| (b.0, b.1))
        .collect()
}

/// Built-ins generated from an appendage kind's key table (every key with its comment).
const GENERATED: &[(&str, &str, &str)] = &[
    (
        "pendulum",
        "a bar turning at 10 rad/s about a pivot through 2093 rubber disks (seed 4.3)",
        "# regolith built-in scenario `pendulum`: the single-actuator leg of seed section 4.3.\n\
         # An aluminium bar 160 x 15 mm turns at a constant angular speed about a pivot 132 mm\n\
         # above a bed of polyurethane disks, sweeping 28 mm deep through it. Outputs:\n\
         # timeseries.csv (torque, reaction force, power, contacts, forces), summary.json.\n",
    ),
    (
        "projectile",
        "a steel ball shot at 3 m/s into a packed bed of 329 nylon grains (seed 2.4.1)",
        "# regolith built-in scenario `projectile`: the validation case of seed section 2.4.1.\n\
         # A steel ball falls at projectile.speed into a closely packed bed of 47 x 7 nylon\n\
         # disks. Outputs: timeseries.csv (ball position, speed, penetration, grain energy),\n\
         # summary.json (impact_speed, final_speed, penetration).\n",
    ),
    (
        "column",
        "granular column collapse, a = 2, L0 = 0.15 m, radii 3.2-4.8 mm (seed Appendix A)",
        "# regolith built-in scenario `column`: granular column collapse of seed Appendix A.\n\
         # Grains settle in a box of width L0 and height a L0; the right wall is removed at\n\
         # column.remove_at. Outputs: timeseries.csv (front, height, kinetic energy),\n\
         # profile.csv (free surface h(x, t)), summary.json (runout_normalized,\n\
         # final_height_normalized, stop_time).\n",
    ),
];

fn generated(name: &str) -> Option<&'static str> {
    use std::sync::OnceLock;
    static TEXTS: OnceLock<Vec<String>> = OnceLock::new();
    let texts = TEXTS.get_or_init(|| {
        GENERATED
            .iter()
            .map(|(name, _, header)| {
                let kind = super::Kind::from_name(name).expect("appendage kind");
                let a = super::Appendage::default_of(kind);
                format!(
                    "{header}{}",
                    a.to_toml(&super::FrameOutput::default_for(kind), false)
                )
            })
            .collect()
    });
    let k = GENERATED.iter().position(|g| g.0 == name)?;
    Some(texts[k].as_str())
}

/// The TOML text of a built-in, ending with the `[photoelastic]` table every kind takes.
pub fn text(name: &str) -> Option<&'static str> {
    use std::sync::OnceLock;
    static TEXTS: OnceLock<Vec<(String, String)>> = OnceLock::new();
    let texts = TEXTS.get_or_init(|| {
        names()
            .into_iter()
            .filter_map(|n| {
                let body = BUILTINS
                    .iter()
                    .find(|b| b.0 == n)
                    .map(|b| b.2)
                    .or_else(|| generated(n))?;
                let photo = super::photoelastic::PhotoelasticSection::default().to_toml();
                Some((n.to_string(), format!("{body}\n{photo}")))
            })
            .collect()
    });
    texts.iter().find(|t| t.0 == name).map(|t| t.1.as_str())
}

const WHEEL: &str = r#"# regolith built-in scenario `wheel`: the lugged-wheel test bed of seed chapter 3.
# A wheel of Table 3.3 settles onto a bed of Table 3.2 grains under its load W (no rotation, no
# horizontal motion) until it rests or settle_time passes, then drives for `duration` under
# `control.mode`. Every key is given; `regolith run FILE` on this text reproduces the default
# run. Outputs: timeseries.csv (raw), timeseries_filtered.csv (Savitzky-Golay), summary.json.
scenario = "wheel"          # kind: wheel | pendulum | projectile | column | bed | custom
dt = 0.0001                 # time step [s] (Table 3.2); must not exceed the damped stable step (README)
settle_time = 1.0           # longest settle phase [s]; it ends once the wheel rests
duration = 4.5              # drive phase [s]
thickness = 0.1             # out-of-plane depth [m]: grain mass = density * pi r^2 * thickness
gravity = [0.0, -9.81]      # [m/s^2]; acts on the grains; the wheel carries wheel.load instead
integrator = "symplectic_euler"  # symplectic_euler | velocity_verlet | forward_euler | gear
skin = 0.001                # neighbour-list skin [m] (default: half the smallest grain radius)

[output]
interval = 0.01             # time between rows of timeseries.csv [s]
frames = 0.5                # time between grain frames [s]; 0: none
frame_formats = ["csv", "vtp"]  # csv: frames/NNNNNN.csv grain tables; vtp: ParaView frames + frames.pvd; contacts: frames/NNNNNN_contacts.csv
render = false              # draw pictures (forces/, plots/, chains.csv) at the end, as `regolith render`
photoelastic = false        # photoelastic pictures of the frames at the end ([photoelastic]; needs vtp and contacts frames)
# observers = []            # observers added to the time series: soil | energy (energy budget)

[material]                  # Table 3.2; wall and wheel elements share stiffness and damping
density = 3200.0            # grain density [kg/m^3] (lunar regolith grains: m = 4.02e-3 kg)
model = "linear"            # linear | hertz_mindlin
kn = 10000.0                # normal stiffness K_n [N/m] (Table 3.2)
kt = 500.0                  # tangential stiffness K_t [N/m] (Table 3.2)
cn = 8.97                   # normal damping C_n [N s/m] (Table 3.2); or restitution = e instead
ct = 2.01                   # tangential damping C_t [N s/m] (Table 3.2)
young = 10000000.0          # Young's modulus [Pa] (hertz_mindlin only)
poisson = 0.3               # Poisson ratio (hertz_mindlin only)
friction = 0.75             # grain-grain friction mu_p (Table 3.2)
rolling_friction = 0.0      # rolling friction mu_r (0: none)

[bed]
length = 1.0                # box length [m]
depth = 0.15                # filled depth [m] (43 hcp rows of 2 mm grains: 10,729 grains)
radius_min = 0.002          # smallest grain radius [m] (Table 3.2; or radius = r)
radius_max = 0.002          # largest grain radius [m]; also the wheel's circle radius
packing = "hcp"             # hcp | square | random
seed = 1                    # random seed (random packing, polydisperse radii)

[walls]
friction = 0.5              # grain-wall friction mu_b (Table 3.2)
kind = "segments"           # analytic walls at x = 0, x = bed.length and y = 0

[wheel]                     # Table 3.3, wheel 1
radius = 0.1                # rim radius R [m]
lugs = 18                   # number of lugs L_n (0: smooth wheel)
lug_length = 0.01           # lug length L_h, radial [m]
lug_width = 0.005           # lug width L_w, tangential [m]
mass = 0.5                  # wheel mass M_w [kg]
inertia = 0.0025            # moment of inertia I_w [kg m^2] (default M_w R^2 / 2; not in the seed)
load = 19.6                 # vertical load W [N], acting instead of M_w g (Eq. 3.2)
friction = 0.5              # grain-wheel friction mu_w (Table 3.2)
x0 = 0.15                   # initial hub x [m]

[control]                   # seed section 3.3
mode = "angular_velocity"   # angular_velocity | slip | torque
omega = 2.0                 # target angular velocity omega* [rad/s] (angular_velocity, slip)
slip = 0.2                  # set slip s* in [0, 1) (slip mode)
traction_load = 4.9         # traction load T_l opposing travel [N] (angular_velocity, torque)
gain = 100.0                # torque = gain (omega* - omega) [N m s/rad] (angular_velocity)
torque = 2.0                # constant input torque [N m] (torque mode)
hold_height = false         # hold the hub at its settled height while driving (angular_velocity; the seed's rail cart, 4.2)

[observe]
high_force = 0.1            # a grain whose contact-force resultant exceeds this [N] is "high force"

[filter]                    # Savitzky-Golay smoothing of timeseries_filtered.csv, same for all runs
window = 21                 # window [samples of output.interval], odd, >= 3
order = 3                   # polynomial order, < window
"#;

const BED: &str = r#"# regolith built-in scenario `bed`: a bed of grains settling under gravity in an open box.
# Defaults are seed Table 3.2. Every key is given; run it with `regolith run FILE`.
scenario = "bed"            # kind: wheel | pendulum | projectile | column | bed | custom
dt = 0.0001                 # time step [s]; must not exceed the damped stable step (README)
settle_time = 1.0           # settle phase [s]
duration = 0.0              # drive phase after settling [s] (a bed has nothing to drive)
thickness = 0.1             # out-of-plane depth [m]: grain mass = density * pi r^2 * thickness
gravity = [0.0, -9.81]      # [m/s^2]
integrator = "symplectic_euler"  # symplectic_euler | velocity_verlet | forward_euler | gear
skin = 0.001                # neighbour-list skin [m] (default: half the smallest radius)

[output]
interval = 0.01             # time between rows of timeseries.csv [s]
frames = 0.1                # time between grain frames [s]; 0: none
frame_formats = ["csv", "vtp"]  # csv: frames/NNNNNN.csv grain tables; vtp: ParaView frames + frames.pvd; contacts: frames/NNNNNN_contacts.csv
render = false              # draw pictures (forces/, plots/, chains.csv) at the end, as `regolith render`
photoelastic = false        # photoelastic pictures of the frames at the end ([photoelastic]; needs vtp and contacts frames)
# observers = []            # observers added to the time series: soil | energy (energy budget)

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
frame_formats = ["csv", "vtp"]  # csv | vtp | contacts
render = false
photoelastic = false        # photoelastic pictures of the frames at the end ([photoelastic])
# observers = []            # observers added to the time series: soil | energy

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
integrator = "symplectic_euler"  # symplectic_euler | velocity_verlet | forward_euler | gear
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
model = "hertz_mindlin"          # contact law: hertz_mindlin (young, poisson) | linear (kn, kt)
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

const WHEEL_EXPERIMENT: &str = r#"# regolith built-in scenario `wheel_experiment`: the photoelastic lugged-wheel rig of seed
# section 4.2. An aluminium wheel of 228 mm inner diameter with 18 lugs of 25 mm sinks under its
# weight into 520 polyurethane disks of 14 mm (40 x 13, hexagonal packing) cut from a 4.76 mm
# sheet (section 4.1); then a motor turns it at a constant speed (0.409-2.454 rad/s after the
# 128:1 gearhead) while a rail cart holds its height and lets it travel freely. The series are
# the torque needed to hold the speed and the travel speed, at the camera's 1000 fps.
scenario = "wheel"          # kind: wheel | pendulum | projectile | column | bed | custom
dt = 0.00004               # time step [s] (0.15 of the critical step sqrt(m/K) of a 7 mm disk)
settle_time = 0.5           # longest settle phase [s]: the static sinkage under wheel.load (seed 4.2)
duration = 5.0              # drive phase [s] (the seed films 0-4 s at 0.409 rad/s, Fig. 4.6)
thickness = 0.00476         # disk thickness [m] (4.76 mm polyurethane sheet, seed 4.1)
gravity = [0.0, -9.81]      # [m/s^2]; acts on the grains; the wheel carries wheel.load instead
integrator = "symplectic_euler"  # symplectic_euler | velocity_verlet | forward_euler | gear
skin = 0.0035               # neighbour-list skin [m] (half a disk radius)

[output]
interval = 0.001            # time between rows of timeseries.csv [s] (the camera's 1000 fps, seed 4.1)
frames = 0.0                # time between grain frames [s]; 0: none (0.001: the camera's rate, with frame_formats vtp + contacts)
frame_formats = ["vtp", "contacts"]  # what photoelastic pictures need
render = false              # draw pictures (forces/, plots/, chains.csv) at the end, as `regolith render`
photoelastic = false        # photoelastic pictures of the frames at the end ([photoelastic]; needs vtp and contacts frames)

[material]                  # 60A polyurethane disks (seed 4.1); wall and wheel elements share the law
density = 1200.0            # polyurethane rubber [kg/m^3] (not in the seed; typical of 60A polyurethane)
model = "hertz_mindlin"     # line contacts of rubber disks: see the pendulum_experiment built-in for why Hertz
kn = 11424.0                # normal stiffness [N/m] (linear only): E* t
kt = 7616.0                 # tangential stiffness [N/m] (linear only)
restitution = 0.6           # head-on restitution (60A rebound resilience ~40%)
young = 3600000.0           # Young's modulus [Pa]: 60A polyurethane (the seed gives hardness 60A only)
poisson = 0.49              # rubber, nearly incompressible (the wheel kind takes poisson < 0.5)
friction = 0.7              # rubber on rubber (not in the seed)
rolling_friction = 0.0      # rolling friction mu_r (0: none)

[bed]
length = 0.574              # box length [m]: 40 disks of 14 mm in every row (rows offset by half a disk)
depth = 0.16                # filled depth [m]: 13 hcp rows of 14 mm disks, 520 disks, as the pendulum rig
radius_min = 0.007          # disk radius [m] (14 mm dies, seed 4.1)
radius_max = 0.007          # largest disk radius [m]; also the wheel's circle radius
packing = "hcp"             # hexagonal packing (seed 4.2)
seed = 1                    # random seed (random packing, polydisperse radii)

[walls]
friction = 0.5              # rubber on the acrylic walls (not in the seed)
kind = "segments"           # analytic walls at x = 0, x = bed.length and y = 0

[wheel]                     # the rig's aluminium wheel (seed 4.2)
radius = 0.114              # rim radius R [m] (inner diameter 228 mm)
lugs = 18                   # number of lugs L_n (0: smooth wheel)
lug_length = 0.025          # lug length [m] (25 mm)
lug_width = 0.006           # lug width [m] (not in the seed)
mass = 0.35                 # wheel mass [kg] (not in the seed: a 3 mm aluminium disk of 228 mm)
inertia = 0.0022743          # moment of inertia [kg m^2]: M R^2 / 2 (not in the seed)
load = 3.43                 # vertical load W while settling [N] (the wheel's weight); then the rail holds the hub
friction = 0.5              # rubber on aluminium (not in the seed)
x0 = 0.15                   # initial hub x [m]

[control]                   # seed 4.2: constant motor speed, the cart free along the rails
mode = "angular_velocity"   # angular_velocity | slip | torque
omega = 0.409               # motor speed after the 128:1 gearhead [rad/s] (seed: 0.409-2.454)
slip = 0.2                  # set slip s* in [0, 1) (slip mode)
traction_load = 0.0         # traction load [N]: the cart runs free on its rails
gain = 100.0                # torque = gain (omega* - omega) [N m s/rad] (angular_velocity)
torque = 2.0                # constant input torque [N m] (torque mode)
hold_height = true          # the rail cart holds the hub at its height after the static sinkage

[observe]
high_force = 0.05           # a disk whose contact-force resultant exceeds this [N] is "high force"

[filter]                    # Savitzky-Golay smoothing of timeseries_filtered.csv, same for all runs
window = 21                 # window [samples of output.interval], odd, >= 3
order = 3                   # polynomial order, < window
"#;

const IMPACT: &str = r#"# regolith built-in scenario `impact`: granular impact on a disordered 2D bed, the set-up of
# the photoelastic impact experiments (Clark, Petersen & Behringer 2014; Krizou & Clark 2020):
# a steel disk of the disks' thickness falls at projectile.speed into a poured, settled bed of
# bidisperse polyurethane disks (radii 2.5 and 3.5 mm, the seed's 60A sheet of section 4.1).
# The `projectile` built-in is the seed's ordered (lattice) bed, which the ball bounces off.
# Outputs: timeseries.csv (ball position, speed, penetration, contact force), summary.json
# (peak_force, peak_time, drag_force and drag_speed over the drag window, penetration).
scenario = "projectile"
dt = 0.000015                    # time step [s] (0.15 of sqrt(m/K_n) = 1.0e-4 s of a small disk)
integrator = "symplectic_euler"  # symplectic_euler | velocity_verlet | forward_euler | gear
settle_time = 0.8                # the poured disks fall and come to rest before the release [s]
duration = 0.08                  # time after the release [s]
thickness = 0.00476              # disk thickness [m] (4.76 mm sheet, seed 4.1)

[output]
interval = 0.0002                # time between rows [s]
frames = 0.0                     # time between grain frames [s]; 0: none
frame_formats = ["csv", "vtp"]   # csv | vtp | contacts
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
model = "linear"                 # contact law: linear (kn, kt) | hertz_mindlin (young, poisson)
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
