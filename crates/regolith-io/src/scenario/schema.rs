//! The serde structs of a scenario file (README.md, scenario keys). Values that have one default
//! for every kind are plain fields with a serde default; values whose default depends on the
//! kind, or that exclude each other (`restitution` vs `cn`/`ct`, `radius` vs
//! `radius_min`/`radius_max`), are options settled by [`super::Scenario::resolve`].

use serde::{Deserialize, Serialize};

/// Table 3.2 grain radius \[m\]: the default of every radius.
pub const DEFAULT_RADIUS: f64 = 0.002;

fn d_dt() -> f64 {
    1e-4
}
fn d_thickness() -> f64 {
    0.1
}
fn d_gravity() -> [f64; 2] {
    [0.0, -9.81]
}
fn d_integrator() -> String {
    "symplectic_euler".into()
}

/// A whole scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Kind of scenario (`bed`, `custom`, `wheel`).
    pub scenario: String,
    /// Time step \[s\].
    #[serde(default = "d_dt")]
    pub dt: f64,
    /// Simulated time after the settle phase \[s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Settle phase before the drive phase \[s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_time: Option<f64>,
    /// Out-of-plane depth of the grains \[m\].
    #[serde(default = "d_thickness")]
    pub thickness: f64,
    /// Gravity [m/s^2].
    #[serde(default = "d_gravity")]
    pub gravity: [f64; 2],
    /// Integrator keyword.
    #[serde(default = "d_integrator")]
    pub integrator: String,
    /// Neighbour skin \[m\] (default: half the smallest radius).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skin: Option<f64>,
    /// A state file (`regolith state save`, `output.save_state`) whose grains this run takes
    /// instead of building them (`bed`, `custom`, `wheel`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_from: Option<String>,
    /// With `start_from`: take the state's whole world (bodies, contact history) and go on
    /// after its settle phase (`wheel`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_from_bodies: Option<bool>,
    /// Sampling and frames.
    #[serde(default)]
    pub output: OutputSection,
    /// Contact material.
    #[serde(default)]
    pub material: MaterialSection,
    /// Generated bed (`bed` kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bed: Option<BedSection>,
    /// Box walls around a generated bed (the table form of `walls`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub walls: Option<BoxWalls>,
    /// Explicit wall segments (the array form `[[walls]]`, `custom` kind). Stored under this
    /// name internally because TOML gives `walls` either form.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wall_segments: Vec<WallSpec>,
    /// Explicit grains (`custom` kind).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub grains: Vec<GrainSpec>,
    /// Explicit rigid bodies (`custom` kind).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodySpec>,
    /// The lugged wheel (`wheel` kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel: Option<WheelSection>,
    /// The wheel's drive (`wheel` kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlSection>,
    /// Soil observation thresholds (`wheel` kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observe: Option<ObserveSection>,
    /// Savitzky-Golay smoothing of `timeseries_filtered.csv` (`wheel` kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub filter: Option<FilterSection>,
    /// Synthetic photoelastic pictures (every kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub photoelastic: Option<super::photoelastic::PhotoelasticSection>,
}

/// `[wheel]`: the lugged wheel of seed Table 3.3 (defaults from [`regolith_testbeds::wheel::WheelSpec`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelSection {
    /// Nominal (rim) radius R \[m\].
    #[serde(default = "WheelSection::d_radius")]
    pub radius: f64,
    /// Number of lugs L_n (0: smooth wheel).
    #[serde(default = "WheelSection::d_lugs")]
    pub lugs: i64,
    /// Lug length L_h, radial \[m\].
    #[serde(default = "WheelSection::d_lug_length")]
    pub lug_length: f64,
    /// Lug width L_w, tangential \[m\].
    #[serde(default = "WheelSection::d_lug_width")]
    pub lug_width: f64,
    /// Wheel mass M_w \[kg\].
    #[serde(default = "WheelSection::d_mass")]
    pub mass: f64,
    /// Moment of inertia I_w [kg m^2] (default M_w R^2 / 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<f64>,
    /// Vertical load W \[N\], acting instead of M_w g.
    #[serde(default = "WheelSection::d_load")]
    pub load: f64,
    /// Grain-wheel friction mu_w.
    #[serde(default = "WheelSection::d_friction")]
    pub friction: f64,
    /// Initial hub x \[m\].
    #[serde(default = "WheelSection::d_x0")]
    pub x0: f64,
}

impl WheelSection {
    fn spec() -> regolith_testbeds::wheel::WheelSpec {
        regolith_testbeds::wheel::WheelSpec::default()
    }
    fn d_radius() -> f64 {
        Self::spec().radius
    }
    fn d_lugs() -> i64 {
        Self::spec().lugs
    }
    fn d_lug_length() -> f64 {
        Self::spec().lug_length
    }
    fn d_lug_width() -> f64 {
        Self::spec().lug_width
    }
    fn d_mass() -> f64 {
        Self::spec().mass
    }
    fn d_load() -> f64 {
        Self::spec().load
    }
    fn d_friction() -> f64 {
        Self::spec().friction
    }
    fn d_x0() -> f64 {
        Self::spec().x0
    }
}

impl Default for WheelSection {
    fn default() -> Self {
        toml::from_str("").expect("empty wheel table")
    }
}

/// `[control]`: the wheel's drive (defaults from [`regolith_testbeds::wheel::ControlParams`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSection {
    /// `angular_velocity`, `slip` or `torque`.
    #[serde(default = "ControlSection::d_mode")]
    pub mode: String,
    /// Target angular velocity omega* [rad/s] (`angular_velocity`, `slip`).
    #[serde(default = "ControlSection::d_omega")]
    pub omega: f64,
    /// Set slip s* in [0, 1) (`slip`).
    #[serde(default = "ControlSection::d_slip")]
    pub slip: f64,
    /// Traction load T_l opposing x \[N\] (`angular_velocity`, `torque`).
    #[serde(default = "ControlSection::d_traction_load")]
    pub traction_load: f64,
    /// Gain of the angular-velocity controller [N m s/rad].
    #[serde(default = "ControlSection::d_gain")]
    pub gain: f64,
    /// Input torque [N m] (`torque`).
    #[serde(default = "ControlSection::d_torque")]
    pub torque: f64,
    /// Hold the hub at its settled height during the drive (`angular_velocity`).
    #[serde(default = "ControlSection::d_hold_height")]
    pub hold_height: bool,
}

impl ControlSection {
    fn c() -> regolith_testbeds::wheel::ControlParams {
        regolith_testbeds::wheel::ControlParams::default()
    }
    fn d_mode() -> String {
        use regolith_testbeds::params::Keyword;
        Self::c().mode.name().into()
    }
    fn d_omega() -> f64 {
        Self::c().omega
    }
    fn d_slip() -> f64 {
        Self::c().slip
    }
    fn d_traction_load() -> f64 {
        Self::c().traction_load
    }
    fn d_gain() -> f64 {
        Self::c().gain
    }
    fn d_torque() -> f64 {
        Self::c().torque
    }
    fn d_hold_height() -> bool {
        Self::c().hold_height
    }
}

impl Default for ControlSection {
    fn default() -> Self {
        toml::from_str("").expect("empty control table")
    }
}

/// `[observe]`: soil metrics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserveSection {
    /// Contact-force resultant above which a grain counts as highly loaded \[N\].
    #[serde(default = "ObserveSection::d_high_force")]
    pub high_force: f64,
}

impl ObserveSection {
    fn d_high_force() -> f64 {
        regolith_testbeds::wheel::WheelParams::default().high_force
    }
}

impl Default for ObserveSection {
    fn default() -> Self {
        toml::from_str("").expect("empty observe table")
    }
}

/// `[filter]`: the Savitzky-Golay filter of `timeseries_filtered.csv`, the same for every run
/// (seed section 3.3 keeps its filter parameters constant across runs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterSection {
    /// Window [samples of `output.interval`], odd, >= 3.
    #[serde(default = "FilterSection::d_window")]
    pub window: usize,
    /// Polynomial order, < window.
    #[serde(default = "FilterSection::d_order")]
    pub order: usize,
}

impl FilterSection {
    /// Default window: 21 samples (0.21 s at the default 0.01 s interval).
    pub const DEFAULT_WINDOW: usize = 21;
    /// Default polynomial order.
    pub const DEFAULT_ORDER: usize = 3;
    fn d_window() -> usize {
        Self::DEFAULT_WINDOW
    }
    fn d_order() -> usize {
        Self::DEFAULT_ORDER
    }
}

impl Default for FilterSection {
    fn default() -> Self {
        toml::from_str("").expect("empty filter table")
    }
}

/// `[output]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Time between time-series rows \[s\].
    #[serde(default = "OutputSection::d_interval")]
    pub interval: f64,
    /// Time between frames \[s\]; 0 writes no frames.
    #[serde(default = "OutputSection::d_frames")]
    pub frames: f64,
    /// Frame formats (`csv`, `vtp`).
    #[serde(default = "OutputSection::d_formats")]
    pub frame_formats: Vec<String>,
    /// Render pictures of the run at its end (`regolith render`).
    #[serde(default)]
    pub render: bool,
    /// Render photoelastic pictures of the frames at the end (`regolith photoelastic render`).
    #[serde(default)]
    pub photoelastic: bool,
    /// Write the run's browser page `report.html` at the end (`regolith report`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub report: bool,
    /// Observers added to the time series (`soil`, `energy`): their columns follow the
    /// kind's, named `OBSERVER.COLUMN`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub observers: Vec<String>,
    /// Wall-clock seconds between checkpoints (`regolith run --resume`); 0: none; unset:
    /// every minute for long runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint: Option<f64>,
    /// Moments whose state the run writes beside its outputs as `LABEL.state`: `settled`,
    /// `end` or a simulated time in seconds (as text, `"0.5"`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub save_state: Vec<String>,
    /// Share the settled bed with other runs of the same bed through the bed cache (unset:
    /// yes, where the kind can); false settles anew and stores nothing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bed_cache: Option<bool>,
}

impl OutputSection {
    fn d_interval() -> f64 {
        0.01
    }
    fn d_frames() -> f64 {
        0.1
    }
    /// The default `output.frame_formats` of every kind.
    pub(crate) fn d_formats() -> Vec<String> {
        vec!["csv".into(), "vtp".into()]
    }
}

impl Default for OutputSection {
    fn default() -> Self {
        OutputSection {
            interval: Self::d_interval(),
            frames: Self::d_frames(),
            frame_formats: Self::d_formats(),
            render: false,
            photoelastic: false,
            report: false,
            observers: Vec::new(),
            checkpoint: None,
            save_state: Vec::new(),
            bed_cache: None,
        }
    }
}

/// `[material]`: Table 3.2 defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSection {
    /// Grain density [kg/m^3].
    #[serde(default = "MaterialSection::d_density")]
    pub density: f64,
    /// Contact law keyword (one of the engine's registry, `Model::NAMES`).
    #[serde(default = "MaterialSection::d_model")]
    pub model: String,
    /// Normal damping C_n [N s/m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cn: Option<f64>,
    /// Tangential damping C_t [N s/m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ct: Option<f64>,
    /// Restitution coefficient (replaces cn, ct).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution: Option<f64>,
    /// Grain-grain friction mu_p.
    #[serde(default = "MaterialSection::d_friction")]
    pub friction: f64,
    /// Grain-wall friction mu_b (`custom` kind; a bed's box takes `walls.friction`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_friction: Option<f64>,
    /// Grain-body friction mu_w (`bed`, `custom`; a wheel takes `wheel.friction`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_friction: Option<f64>,
    /// Rolling friction mu_r (0: none).
    #[serde(default)]
    pub rolling_friction: f64,
    /// The contact laws' own keys (`kn`, `young`: every key of the engine's law registry),
    /// read from the file before the rest ([`super::law_keys`]) and written with it; resolved,
    /// it holds every registered key.
    #[serde(skip)]
    pub law: regolith_engine::contact::LawParams,
    /// `[material.pair.<pair>]` tables, read before the rest ([`super::pairs`]) and written
    /// after it.
    #[serde(skip)]
    pub pairs: regolith_testbeds::pair_materials::PairOverrides,
}

impl MaterialSection {
    /// The value of the law key `key`: the file's, or the registry's default.
    pub fn law_value(&self, key: &str) -> f64 {
        super::law_keys::value(&self.law, key)
    }

    /// The laws' values by key (each law reads its own; a key not given is at its registry
    /// default) and the damping keys given.
    pub fn law_params(&self) -> regolith_engine::contact::LawParams {
        let mut p = super::law_keys::with_defaults(&self.law);
        let damping = [
            ("restitution", self.restitution),
            ("cn", self.cn),
            ("ct", self.ct),
        ];
        for (key, v) in damping {
            if let Some(v) = v {
                p.set(key, v);
            }
        }
        p
    }

    fn d_density() -> f64 {
        3200.0
    }
    fn d_model() -> String {
        regolith_engine::Model::DEFAULT.into()
    }
    fn d_friction() -> f64 {
        0.75
    }
    /// Table 3.2 mu_w.
    pub const DEFAULT_BODY_FRICTION: f64 = 0.5;
    /// Table 3.2 C_n [N s/m].
    pub const DEFAULT_CN: f64 = 8.97;
    /// Table 3.2 C_t [N s/m].
    pub const DEFAULT_CT: f64 = 2.01;
    /// Table 3.2 mu_b.
    pub const DEFAULT_WALL_FRICTION: f64 = 0.5;
}

impl Default for MaterialSection {
    fn default() -> Self {
        toml::from_str("").expect("empty material table")
    }
}

/// `[bed]`: a generated bed in the box `[0, length] x [0, depth]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BedSection {
    /// Box length \[m\] (default: 0.3, a wheel's 1.0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// Filled depth \[m\] (default: 0.05, a wheel's 0.15).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
    /// Radius of a monodisperse bed \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Smallest radius \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_min: Option<f64>,
    /// Largest radius \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_max: Option<f64>,
    /// Packing keyword (`hcp`, `square`, `random`).
    #[serde(default = "BedSection::d_packing")]
    pub packing: String,
    /// Random seed (random packing, polydisperse radii).
    #[serde(default = "BedSection::d_seed")]
    pub seed: u64,
    /// Relative gap between lattice neighbours (`bed` kind; a wheel bed's is fixed at 0.001).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gap: Option<f64>,
}

impl BedSection {
    /// Default length of a `bed` \[m\].
    pub const DEFAULT_LENGTH: f64 = 0.3;
    /// Default depth of a `bed` \[m\].
    pub const DEFAULT_DEPTH: f64 = 0.05;
    /// Default relative lattice gap.
    pub const DEFAULT_GAP: f64 = 0.001;
    fn d_packing() -> String {
        "hcp".into()
    }
    fn d_seed() -> u64 {
        1
    }
}

impl Default for BedSection {
    fn default() -> Self {
        toml::from_str("").expect("empty bed table")
    }
}

/// `[walls]`: the box around a generated bed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxWalls {
    /// Grain-wall friction mu_b.
    #[serde(default = "BoxWalls::d_friction")]
    pub friction: f64,
    /// `segments` (analytic lines) or `circles` (fixed circles of the grain radius).
    #[serde(default = "BoxWalls::d_kind")]
    pub kind: String,
    /// Height of the side walls \[m\] (default: twice the bed depth).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
}

impl BoxWalls {
    fn d_friction() -> f64 {
        MaterialSection::DEFAULT_WALL_FRICTION
    }
    fn d_kind() -> String {
        "segments".into()
    }
}

impl Default for BoxWalls {
    fn default() -> Self {
        toml::from_str("").expect("empty walls table")
    }
}

/// One `[[walls]]` segment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// First end \[m\].
    pub from: [f64; 2],
    /// Second end \[m\].
    pub to: [f64; 2],
    /// Time at which the wall is removed \[s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub remove_at: Option<f64>,
}

/// One `[[grains]]` entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrainSpec {
    /// Position x \[m\].
    pub x: f64,
    /// Position y \[m\].
    pub y: f64,
    /// Velocity x [m/s].
    #[serde(default)]
    pub vx: f64,
    /// Velocity y [m/s].
    #[serde(default)]
    pub vy: f64,
    /// Angular velocity [rad/s].
    #[serde(default)]
    pub omega: f64,
    /// Radius \[m\].
    #[serde(default = "d_radius")]
    pub radius: f64,
}

fn d_radius() -> f64 {
    DEFAULT_RADIUS
}

/// How one degree of freedom of a custom body moves: `"free"`, `"fixed"`, or a velocity table
/// `[[t, v], ...]` (linear interpolation, held outside its range).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum DofSpec {
    /// `free` or `fixed`.
    Name(String),
    /// Prescribed velocity points (time \[s\], value [m/s or rad/s]).
    Table(Vec<[f64; 2]>),
}

/// Motion of each degree of freedom.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionTable {
    /// x velocity.
    #[serde(default = "d_fixed")]
    pub vx: DofSpec,
    /// y velocity.
    #[serde(default = "d_fixed")]
    pub vy: DofSpec,
    /// Angular velocity.
    #[serde(default = "d_fixed")]
    pub omega: DofSpec,
}

fn d_fixed() -> DofSpec {
    DofSpec::Name("fixed".into())
}

/// `motion` of a body: one word for all degrees of freedom or a table per degree of freedom.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum MotionSpec {
    /// `fixed` or `free`.
    Name(String),
    /// Per degree of freedom.
    Table(MotionTable),
}

/// One `[[bodies]]` entry: a rigid clump of circles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Name used in outputs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Circles `[x, y, r]` in world coordinates at t = 0 \[m\].
    #[serde(default)]
    pub circles: Vec<[f64; 3]>,
    /// A polygon outline `[[x, y], ...]` instead of circles: it is lined with circles along
    /// its boundary and takes the polygon's area, centroid and inertia. The resolved scenario
    /// lists the lining's circles, mass, inertia and centroid instead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<Vec<[f64; 2]>>,
    /// Largest circle lining a `polygon` \[m\] (default: the smallest grain radius).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub circle_radius: Option<f64>,
    /// Centre of mass at t = 0 \[m\] (default: the area-weighted centre of the circles).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centroid: Option<[f64; 2]>,
    /// Mass \[kg\] (default: density * area * thickness).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Moment of inertia about the centre of mass [kg m^2] (default: from the circles).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<f64>,
    /// Motion (default `fixed`).
    #[serde(default = "BodySpec::d_motion")]
    pub motion: MotionSpec,
    /// Initial velocity of the centre of mass [m/s].
    #[serde(default)]
    pub velocity: [f64; 2],
    /// Initial angular velocity [rad/s].
    #[serde(default)]
    pub omega: f64,
    /// Whether gravity acts on the body.
    #[serde(default = "BodySpec::d_gravity")]
    pub gravity: bool,
    /// `body` (friction mu_w) or `wall` (friction mu_b).
    #[serde(default = "BodySpec::d_class")]
    pub class: String,
}

impl BodySpec {
    fn d_motion() -> MotionSpec {
        MotionSpec::Name("fixed".into())
    }
    fn d_gravity() -> bool {
        true
    }
    fn d_class() -> String {
        "body".into()
    }
}
