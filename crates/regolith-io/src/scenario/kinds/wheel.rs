//! The `wheel` kind: the lugged wheel test bed (seed chapter 3), read through the shared
//! schema (its own tables: `[wheel]`, `[control]`, `[observe]`, `[filter]`).

use super::{shared, Builtin, BuiltinText, Keys, Kind, KindSpec, SchemaKeys, TimeBase};
use crate::scenario::keyspec::{KeySpec, Range, DIMENSIONLESS};
use crate::scenario::Scenario;
use regolith_testbeds::wheel::WheelParams;

/// The built-in `regolith run` takes when it is given no scenario.
pub(super) const DEFAULT_BUILTIN: &str = "wheel";

/// Time between frames of the wheel kind when a file does not give one [s]: its built-in's
/// value (frames of 10,700 grains every 0.1 s, the other kinds' default, are large).
const WHEEL_FRAMES: f64 = 0.5;
use crate::scenario::schema::{
    BoxWalls, ControlSection, FilterSection, ObserveSection, ScenarioFile as File, ScenarioFile,
    WheelSection,
};
use crate::scenario::validate::{bed_box, Checker};
use crate::scenario::{ScenarioError, ScenarioErrors, WheelBuilt};
use regolith_engine::integrate::Integrator;
use regolith_testbeds::beds::wheel::WheelBed;
use regolith_testbeds::control::{ControlMode, CONTROL_MODES};
use regolith_testbeds::filter::SavitzkyGolay;
use regolith_testbeds::params::Keyword;
use regolith_testbeds::shapes::Packing;
use regolith_testbeds::testbed::TestBed;
use regolith_testbeds::wheel::{BedParams, ControlParams, WheelMaterial, WheelSim, WheelSpec};

pub(super) static KIND: KindSpec = KindSpec {
    name: "wheel",
    about: "the lugged wheel test bed (seed chapter 3)",
    keys: Keys::Schema(SchemaKeys {
        timing: || {
            let p = WheelParams::default();
            (p.settle_time, p.duration)
        },
        own_tables: &["wheel", "control", "observe", "filter"],
        table_defaults,
        resolve: resolve_wheel,
        check_resolved: |_, _| {},
        furnish: None,
        specs: wheel_specs,
    }),
    columns: || regolith_testbeds::observe::wheel::COLUMNS.to_vec(),
    resumable: true,
    keeps_world: true,
    time: TimeBase::Drive("t since drive start [s]"),
    own_summary: true,
    builtins: &[
        Builtin {
            name: "wheel",
            about: "the lugged wheel of Table 3.3 on ~10,700 grains of Table 3.2, omega = 2 rad/s (default)",
            text: BuiltinText::Toml(WHEEL),
        },
        Builtin {
            name: "wheel_experiment",
            about: "the seed's wheel rig (4.2): 228 mm wheel, 18 lugs of 25 mm, 520 14 mm disks, 0.409 rad/s",
            text: BuiltinText::Toml(WHEEL_EXPERIMENT),
        },
    ],
    build: Scenario::wheel_bed,
};

fn modes() -> Vec<&'static str> {
    CONTROL_MODES.to_vec()
}

/// Every key of the `wheel` kind.
fn wheel_specs() -> Vec<KeySpec> {
    let mut k = shared::schema_common();
    k.retain(|s| s.key != "material.wall_friction" && s.key != "material.body_friction");
    k.extend(
        super::bed::bed_specs()
            .into_iter()
            .filter(|s| s.key != "bed.gap"),
    );
    k.extend(
        super::bed::box_specs()
            .into_iter()
            .filter(|s| s.key != "walls.height"),
    );
    k.extend([
        KeySpec::real("wheel.radius", "m", Range::POSITIVE, "rim radius R (more than two grain radii)")
            .source("Table 3.3: 0.1"),
        KeySpec::integer("wheel.lugs", Range::closed(0.0, 1000.0), "number of lugs L_n (0: smooth wheel)")
            .source("Table 3.3: 18"),
        KeySpec::real("wheel.lug_length", "m", Range::POSITIVE, "lug length L_h, radial")
            .source("Table 3.3: 10 mm for wheel 1"),
        KeySpec::real("wheel.lug_width", "m", Range::POSITIVE, "lug width L_w, tangential")
            .source("Table 3.3: 5 mm for wheel 1"),
        KeySpec::real("wheel.mass", "kg", Range::POSITIVE, "wheel mass M_w").source("Table 3.3: 0.5"),
        KeySpec::real("wheel.inertia", "kg m^2", Range::POSITIVE, "moment of inertia I_w")
            .default("M_w R^2 / 2"),
        KeySpec::real("wheel.load", "N", Range::NON_NEGATIVE, "vertical load W, acting instead of M_w g")
            .source("Table 3.3: 19.6; Eq. 3.2"),
        KeySpec::real("wheel.friction", DIMENSIONLESS, Range::NON_NEGATIVE, "grain-wheel friction mu_w")
            .source("Table 3.2: 0.5"),
        KeySpec::real("wheel.x0", "m", Range::FINITE, "initial hub x (the wheel inside the box)"),
        KeySpec::keyword("control.mode", modes, "{modes}").source("seed section 3.3"),
        KeySpec::real(
            "control.omega",
            "rad/s",
            Range::NON_NEGATIVE,
            "target angular velocity omega* (angular_velocity, slip)",
        ),
        KeySpec::real("control.slip", DIMENSIONLESS, Range::from_below(0.0, 1.0), "set slip s* (slip mode)"),
        KeySpec::real(
            "control.traction_load",
            "N",
            Range::NON_NEGATIVE,
            "traction load T_l opposing travel (angular_velocity, torque; Eq. 3.1)",
        ),
        KeySpec::real(
            "control.gain",
            "N m s/rad",
            Range::POSITIVE,
            "torque = gain (omega* - omega) (angular_velocity)",
        ),
        KeySpec::real("control.torque", "N m", Range::FINITE, "constant input torque (torque mode; Eq. 3.3)"),
        KeySpec::boolean(
            "control.hold_height",
            "hold the hub at its settled height while driving (angular_velocity; the seed's rail cart, 4.2)",
        ),
        KeySpec::real(
            "observe.high_force",
            "N",
            Range::NON_NEGATIVE,
            "a grain whose contact-force resultant exceeds this is high-force",
        ),
        KeySpec::integer(
            "filter.window",
            Range::at_least(3.0),
            "Savitzky-Golay window of timeseries_filtered.csv [samples of output.interval], odd",
        ),
        KeySpec::integer("filter.order", Range::NON_NEGATIVE, "polynomial order, < window"),
    ]);
    k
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
            kn: m.law_value("kn"),
            kt: m.law_value("kt"),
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

/// The `wheel` kind's checks; returns the smallest radius.
pub(crate) fn resolve_wheel(c: &mut Checker, f: &mut ScenarioFile) -> f64 {
    let k = Kind::from_name(&f.scenario).expect("a known kind");
    for (key, present) in [
        ("grains", !f.grains.is_empty()),
        ("bodies", !f.bodies.is_empty()),
    ] {
        c.not_for_kind(
            key,
            present,
            k,
            "the wheel test bed generates its grains and its wheel; use scenario = \"custom\"",
        );
    }
    c.not_for_kind(
        "walls",
        !f.wall_segments.is_empty(),
        k,
        "the wheel bed's box is the table [walls] (friction); [[walls]] segments are for \
         scenario = \"custom\"",
    );
    c.not_for_kind(
        "material.wall_friction",
        f.material.wall_friction.is_some(),
        k,
        "the box takes walls.friction",
    );
    c.not_for_kind(
        "material.body_friction",
        f.material.body_friction.is_some(),
        k,
        "the grain-wheel friction is wheel.friction",
    );
    let defaults = regolith_testbeds::wheel::BedParams::default();
    let (rmin, _) = bed_box(c, f, k, true, defaults.length, defaults.depth);
    let w = f.walls.get_or_insert_with(BoxWalls::default);
    c.in_range("walls.friction", w.friction);
    if w.kind != "segments" {
        c.err(
            "walls.kind",
            format!(
                "= \"{}\": the wheel bed's box is made of analytic segments; allowed: segments",
                w.kind
            ),
        );
    }
    c.not_for_kind(
        "walls.height",
        w.height.is_some(),
        k,
        "the box is 2 max(bed.depth, wheel.radius + wheel.lug_length) tall",
    );
    let wheel = f.wheel.get_or_insert_with(WheelSection::default);
    if wheel.inertia.is_none() && wheel.mass.is_finite() && wheel.radius.is_finite() {
        wheel.inertia = Some(regolith_testbeds::wheel::default_inertia(
            wheel.mass,
            wheel.radius,
        ));
    }
    let control = f.control.get_or_insert_with(ControlSection::default);
    let mode = &control.mode;
    if ControlMode::from_name(mode).is_none() {
        // The wording of the wheel's own checks (`= "x": allowed one of ...`).
        c.err(
            "control.mode",
            format!("= \"{mode}\": allowed one of {}", CONTROL_MODES.join(", ")),
        );
    } else if control.hold_height && mode != "angular_velocity" {
        c.err(
            "control.hold_height",
            format!(
                "= true: only with control.mode = \"angular_velocity\" (here \"{mode}\"); slip \
                 mode leaves the height free under the load, torque mode has no rail"
            ),
        );
    }
    f.observe.get_or_insert_with(ObserveSection::default);
    let filter = f.filter.get_or_insert_with(FilterSection::default);
    if let Err(e) = regolith_testbeds::filter::SavitzkyGolay::new(filter.window, filter.order) {
        let key = if filter.window < 3 || filter.window.is_multiple_of(2) {
            "filter.window"
        } else {
            "filter.order"
        };
        c.err(key, format!("{e}"));
    }
    if c.errs.is_empty() {
        if let Err(e) = wheel_params_of(f).validate() {
            c.err(&e.key, e.message());
        }
    }
    rmin
}

impl Scenario {
    /// The wheel engine's parameters (`wheel` kind).
    pub fn wheel_params(&self) -> WheelParams {
        wheel_params_of(&self.spec)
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
}

/// Fills the frame interval, which differs from the schema's default, so that a minimal
/// `scenario = "wheel"` resolves like the built-in.
fn table_defaults(table: &mut toml::Table) {
    let output = table
        .entry("output")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let toml::Value::Table(o) = output {
        o.entry("frames")
            .or_insert(toml::Value::Float(WHEEL_FRAMES));
    }
}

const WHEEL: &str = r#"# regolith built-in scenario `wheel`: the lugged-wheel test bed of seed chapter 3.
# A wheel of Table 3.3 settles onto a bed of Table 3.2 grains under its load W (no rotation, no
# horizontal motion) until it rests or settle_time passes, then drives for `duration` under
# `control.mode`. Every key is given; `regolith run FILE` on this text reproduces the default
# run. Outputs: timeseries.csv (raw), timeseries_filtered.csv (Savitzky-Golay), summary.json.
scenario = "wheel"          # kind: {kinds}
dt = 0.0001                 # time step [s] (Table 3.2); must not exceed the damped stable step (README)
settle_time = 1.0           # longest settle phase [s]; it ends once the wheel rests
duration = 4.5              # drive phase [s]
thickness = 0.1             # out-of-plane depth [m]: grain mass = density * pi r^2 * thickness
gravity = [0.0, -9.81]      # [m/s^2]; acts on the grains; the wheel carries wheel.load instead
integrator = "symplectic_euler"  # {integrators}
skin = 0.001                # neighbour-list skin [m] (default: half the smallest grain radius)

[output]
interval = 0.01             # time between rows of timeseries.csv [s]
frames = 0.5                # time between grain frames [s]; 0: none
frame_formats = ["csv", "vtp"]  # csv: frames/NNNNNN.csv grain tables; vtp: ParaView frames + frames.pvd; contacts: frames/NNNNNN_contacts.csv
render = false              # draw pictures (forces/, plots/, chains.csv) at the end, as `regolith render`
photoelastic = false        # photoelastic pictures of the frames at the end ([photoelastic]; needs vtp and contacts frames)
# observers = []            # observers added to the time series: {observers}

[material]                  # Table 3.2; wall and wheel elements share stiffness and damping
density = 3200.0            # grain density [kg/m^3] (lunar regolith grains: m = 4.02e-3 kg)
model = "linear"            # contact law: {models}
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
packing = "hcp"             # {packings}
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
mode = "angular_velocity"   # {modes}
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

const WHEEL_EXPERIMENT: &str = r#"# regolith built-in scenario `wheel_experiment`: the photoelastic lugged-wheel rig of seed
# section 4.2. An aluminium wheel of 228 mm inner diameter with 18 lugs of 25 mm sinks under its
# weight into 520 polyurethane disks of 14 mm (40 x 13, hexagonal packing) cut from a 4.76 mm
# sheet (section 4.1); then a motor turns it at a constant speed (0.409-2.454 rad/s after the
# 128:1 gearhead) while a rail cart holds its height and lets it travel freely. The series are
# the torque needed to hold the speed and the travel speed, at the camera's 1000 fps.
scenario = "wheel"          # kind: {kinds}
dt = 0.00004               # time step [s] (0.15 of the critical step sqrt(m/K) of a 7 mm disk)
settle_time = 0.5           # longest settle phase [s]: the static sinkage under wheel.load (seed 4.2)
duration = 5.0              # drive phase [s] (the seed films 0-4 s at 0.409 rad/s, Fig. 4.6)
thickness = 0.00476         # disk thickness [m] (4.76 mm polyurethane sheet, seed 4.1)
gravity = [0.0, -9.81]      # [m/s^2]; acts on the grains; the wheel carries wheel.load instead
integrator = "symplectic_euler"  # {integrators}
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
mode = "angular_velocity"   # {modes}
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
