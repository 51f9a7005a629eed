//! The robot kind's built-in scenarios, written out (a test checks each against its builder
//! in regolith-testbeds `robot`).

/// The bed, soil and run keys every built-in shares (Table 3.2 soil, 3 cm deep).
macro_rules! common {
    ($length:literal, $depth:literal, $x:literal) => {
        concat!(
            r#"scenario = "robot"
dt = 0.0001                      # time step [s] (Table 3.2)
integrator = "symplectic_euler"  # {integrators}
settle_time = 0.2                # the bed and the standing robot settle [s]
duration = 2.0                   # drive phase [s]
thickness = 0.1                  # out-of-plane depth of grains and links [m]

[output]
interval = 0.01                  # time between rows of timeseries.csv and joints.csv [s]

[bed]
length = "#,
            $length,
            r#"                   # box length [m]
depth = "#,
            $depth,
            r#"                    # filled depth [m]
radius = 0.002                   # grain radius [m] (Table 3.2)
packing = "hcp"                  # hcp | square | random (poured: settles during settle_time)
seed = 1                         # random seed of a poured bed

[material]                       # Table 3.2
density = 3200.0
kn = 10000.0
kt = 500.0
cn = 8.97
ct = 2.01
friction = 0.75

[walls]
friction = 0.5

[robot]
friction = 0.5                   # grain-link friction mu_w (Table 3.2)
x = "#,
            $x,
            r#"                        # where the robot frame's origin starts along the bed [m]
clearance = 0.001                # gap between the robot's lowest point and the bed's top [m]
density = 1000.0                 # density of links that give neither density nor mass [kg/m^3]
"#
        )
    };
}

/// `hexapod`.
pub const HEXAPOD: &str = concat!(
    r#"# regolith built-in scenario `hexapod`: a sagittal-plane RHex-like robot in the manner of the
# 2D models of SandBot (Li, Umbanhowar, Komsuoglu, Koditschek and Goldman 2009): a chassis of
# 1 kg and two C-legs, one standing for each tripod, driven by the alternating-tripod clock
# (Saranli, Buehler and Koditschek 2001) at 1 Hz on PD motors, on 3,800 grains of the seed's
# soil 8 cm deep. The hips sit on outriggers beyond the chassis ends, so that a turning leg
# stays clear of the chassis: in the one grain layer of a 2D model, a leg that sweeps through
# its body traps grains between the two and stalls.
# Outputs: timeseries.csv (chassis pose, speed, sinkage, power), joints.csv, legs.csv,
# summary.json (distance, mean speed, cost of transport, ...).
"#,
    common!("0.7", "0.08", "0.23"),
    r#"
[controller]
kind = "tripod"                  # none | constant | sinusoid | square | tripod
frequency = 1.0                  # gait cycles per second [Hz]
speed = 6.283185307179586        # constant: joint speed [rad/s]
amplitude = 0.5                  # sinusoid, square: amplitude of the set point
offset = 0.0                     # sinusoid, square: offset of the set point
stance_angle = 0.6               # tripod: angle swept in stance [rad]
stance_fraction = 0.5            # tripod: fraction of a cycle in stance
phase = 0.5                      # lag of tripod 1 behind tripod 0 [cycles]: alternating
direction = -1.0                 # clockwise: legs below their hips walk towards +x

[[links]]                        # the first link is the chassis
name = "chassis"                 # unique name, used by joints and in joints.csv
shape = "rect"                   # rect | c_leg | wheel | polygon | svg
length = 0.2                     # along the link's x axis [m]
width = 0.03                     # across it [m]
mass = 1.0                       # [kg] (default: area x thickness x density)
position = [0.0, 0.0]            # centre (rect, wheel) or hip (c_leg) in the robot frame [m]

[[links]]                        # a C-leg: half a ring hanging from its hip, bulging forward
name = "front_leg"
shape = "c_leg"
radius = 0.03                    # mid-line radius [m]
width = 0.008                    # thickness [m]
sweep = 3.141592653589793        # half a turn: the tip straight below the hip
position = [0.17, 0.0]           # the hip, 7 cm beyond the chassis end

[[links]]
name = "rear_leg"
shape = "c_leg"
radius = 0.03
width = 0.008
sweep = 3.141592653589793
position = [-0.17, 0.0]
angle = -3.141592653589793       # half a turn: tripod 1 starts up, half a cycle behind

[[joints]]
name = "front_hip"               # unique name, used by joints and in joints.csv
kind = "revolute"                # revolute | prismatic | weld
parent = "chassis"               # a link, or "world"
child = "front_leg"              # a link
at = [0.17, 0.0]                 # the joint point in the robot frame [m]
motor = { mode = "position", kp = 20.0, kd = 0.2, max_effort = 10.0, group = 0 } # mode (position | velocity | torque), gains, max_effort [N m or N], gait group

[[joints]]
name = "rear_hip"
kind = "revolute"
parent = "chassis"
child = "rear_leg"
at = [-0.17, 0.0]
motor = { mode = "position", kp = 20.0, kd = 0.2, max_effort = 10.0, group = 1 }
"#
);

/// `wheel_leg`.
pub const WHEEL_LEG: &str = concat!(
    r#"# regolith built-in scenario `wheel_leg`: the seed's lugged wheel (Table 3.3: R = 0.1 m,
# 18 lugs 10 x 5 mm, 0.5 kg) driven at 2 rad/s on the front of a 0.3 m chassis of 1 kg, a
# second, idle lugged wheel at its rear: a two-wheeled rover of 2 kg under its own weight
# (the seed's W = 19.6 N), on 2,200 grains of the seed's soil.
"#,
    common!("0.8", "0.04", "0.3 "),
    r#"
[controller]
kind = "constant"                # the front axle holds its speed
frequency = 2.0
speed = 2.0                      # [rad/s] (seed section 3.3)
amplitude = 0.5
offset = 0.0
stance_angle = 1.0
stance_fraction = 0.5
phase = 0.5
direction = -1.0                 # clockwise: rolls towards +x

[[links]]
name = "chassis"                 # unique name, used by joints and in joints.csv
shape = "rect"                   # rect | c_leg | wheel | polygon | svg
length = 0.3                     # along the link's x axis [m]
width = 0.03                     # across it [m]
mass = 1.0                       # [kg] (default: area x thickness x density)
position = [0.0, 0.0]            # centre (rect, wheel) or hip (c_leg) in the robot frame [m]

[[links]]
name = "front_wheel"
shape = "wheel"
radius = 0.1
lugs = 18
lug_length = 0.01
lug_width = 0.005
mass = 0.5
inertia = 0.0025
position = [0.15, 0.0]

[[links]]
name = "rear_wheel"
shape = "wheel"
radius = 0.1
lugs = 18
lug_length = 0.01
lug_width = 0.005
mass = 0.5
inertia = 0.0025
position = [-0.15, 0.0]

[[joints]]
name = "front_axle"              # unique name, used by joints and in joints.csv
parent = "chassis"               # a link, or "world"
child = "front_wheel"            # a link
at = [0.15, 0.0]                 # the joint point in the robot frame [m]
motor = { mode = "velocity", max_effort = 5.0 } # mode (position | velocity | torque), gains, max_effort [N m or N], gait group

[[joints]]
name = "rear_axle"
parent = "chassis"
child = "rear_wheel"
at = [-0.15, 0.0]
"#
);

/// `two_link_leg`.
pub const TWO_LINK_LEG: &str = concat!(
    r#"# regolith built-in scenario `two_link_leg`: a single leg for studies of one appendage: a
# body of 1 kg on a vertical rail (a prismatic joint to the world), a thigh and a shin of
# 8 cm below it on PD motors at the hip and the knee, both swinging 0.5 rad at 2 Hz, the
# knee a quarter cycle behind; the leg stamps and scrapes a bed of 1,300 grains.
"#,
    common!("0.3", "0.06", "0.15"),
    r#"
[controller]
kind = "sinusoid"
frequency = 2.0
speed = 6.283185307179586
amplitude = 0.5                  # [rad]
offset = 0.0
stance_angle = 1.0
stance_fraction = 0.5
phase = 0.5
direction = 1.0

[[links]]
name = "body"                    # unique name, used by joints and in joints.csv
shape = "rect"                   # rect | c_leg | wheel | polygon | svg
length = 0.1                     # along the link's x axis [m]
width = 0.03                     # across it [m]
mass = 1.0                       # [kg] (default: area x thickness x density)
position = [0.0, 0.0]            # centre (rect, wheel) or hip (c_leg) in the robot frame [m]

[[links]]
name = "thigh"
shape = "rect"
length = 0.01
width = 0.08
position = [0.0, -0.04]

[[links]]
name = "shin"
shape = "rect"
length = 0.01
width = 0.08
position = [0.0, -0.12]

[[joints]]
name = "rail"                    # unique name, used by joints and in joints.csv
kind = "prismatic"               # revolute | prismatic | weld
parent = "world"                 # a link, or "world"
child = "body"                   # a link
at = [0.0, 0.0]                  # the joint point in the robot frame [m]
axis = [0.0, 1.0]                # prismatic: direction of travel

[[joints]]
name = "hip"
parent = "body"
child = "thigh"
at = [0.0, 0.0]
motor = { mode = "position", kp = 20.0, kd = 0.2, max_effort = 5.0 }

[[joints]]
name = "knee"
parent = "thigh"
child = "shin"
at = [0.0, -0.08]
motor = { mode = "position", kp = 20.0, kd = 0.2, max_effort = 5.0, phase = 0.25 }
"#
);
