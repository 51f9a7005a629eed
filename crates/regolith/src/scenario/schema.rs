//! The serde structs of a scenario file (DESIGN "Scenario keys"). Values that have one default
//! for every kind are plain fields with a serde default; values whose default depends on the
//! kind, or that exclude each other (`restitution` vs `cn`/`ct`, `radius` vs
//! `radius_min`/`radius_max`), are options settled by [`super::Scenario::resolve`].

use serde::{Deserialize, Serialize};

/// Table 3.2 grain radius [m]: the default of every radius.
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
    /// Kind of scenario (`bed`, `custom`).
    pub scenario: String,
    /// Time step [s].
    #[serde(default = "d_dt")]
    pub dt: f64,
    /// Simulated time after the settle phase [s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Settle phase before the drive phase [s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_time: Option<f64>,
    /// Out-of-plane depth of the grains [m].
    #[serde(default = "d_thickness")]
    pub thickness: f64,
    /// Gravity [m/s^2].
    #[serde(default = "d_gravity")]
    pub gravity: [f64; 2],
    /// Integrator keyword.
    #[serde(default = "d_integrator")]
    pub integrator: String,
    /// Neighbour skin [m] (default: half the smallest radius).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skin: Option<f64>,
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
}

/// `[output]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Time between time-series rows [s].
    #[serde(default = "OutputSection::d_interval")]
    pub interval: f64,
    /// Time between frames [s]; 0 writes no frames.
    #[serde(default = "OutputSection::d_frames")]
    pub frames: f64,
    /// Frame formats (`csv`).
    #[serde(default = "OutputSection::d_formats")]
    pub frame_formats: Vec<String>,
}

impl OutputSection {
    fn d_interval() -> f64 {
        0.01
    }
    fn d_frames() -> f64 {
        0.1
    }
    fn d_formats() -> Vec<String> {
        vec!["csv".into()]
    }
}

impl Default for OutputSection {
    fn default() -> Self {
        OutputSection {
            interval: Self::d_interval(),
            frames: Self::d_frames(),
            frame_formats: Self::d_formats(),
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
    /// Contact law keyword (`linear`, `hertz_mindlin`).
    #[serde(default = "MaterialSection::d_model")]
    pub model: String,
    /// Normal stiffness K_n [N/m] (linear law; also sets the rolling stiffness).
    #[serde(default = "MaterialSection::d_kn")]
    pub kn: f64,
    /// Tangential stiffness K_t [N/m] (linear law).
    #[serde(default = "MaterialSection::d_kt")]
    pub kt: f64,
    /// Normal damping C_n [N s/m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cn: Option<f64>,
    /// Tangential damping C_t [N s/m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ct: Option<f64>,
    /// Restitution coefficient (replaces cn, ct).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution: Option<f64>,
    /// Young's modulus [Pa] (Hertz-Mindlin).
    #[serde(default = "MaterialSection::d_young")]
    pub young: f64,
    /// Poisson ratio (Hertz-Mindlin).
    #[serde(default = "MaterialSection::d_poisson")]
    pub poisson: f64,
    /// Grain-grain friction mu_p.
    #[serde(default = "MaterialSection::d_friction")]
    pub friction: f64,
    /// Grain-wall friction mu_b (`custom` kind; a bed's box takes `walls.friction`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_friction: Option<f64>,
    /// Grain-body friction mu_w.
    #[serde(default = "MaterialSection::d_body_friction")]
    pub body_friction: f64,
    /// Rolling friction mu_r (0: none).
    #[serde(default)]
    pub rolling_friction: f64,
}

impl MaterialSection {
    fn d_density() -> f64 {
        3200.0
    }
    fn d_model() -> String {
        "linear".into()
    }
    fn d_kn() -> f64 {
        1e4
    }
    fn d_kt() -> f64 {
        500.0
    }
    fn d_young() -> f64 {
        1e7
    }
    fn d_poisson() -> f64 {
        0.3
    }
    fn d_friction() -> f64 {
        0.75
    }
    fn d_body_friction() -> f64 {
        0.5
    }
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
    /// Box length [m].
    #[serde(default = "BedSection::d_length")]
    pub length: f64,
    /// Filled depth [m].
    #[serde(default = "BedSection::d_depth")]
    pub depth: f64,
    /// Radius of a monodisperse bed [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Smallest radius [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_min: Option<f64>,
    /// Largest radius [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_max: Option<f64>,
    /// Packing keyword (`hcp`, `square`, `random`).
    #[serde(default = "BedSection::d_packing")]
    pub packing: String,
    /// Random seed (random packing, polydisperse radii).
    #[serde(default = "BedSection::d_seed")]
    pub seed: u64,
    /// Relative gap between lattice neighbours.
    #[serde(default = "BedSection::d_gap")]
    pub gap: f64,
}

impl BedSection {
    fn d_length() -> f64 {
        0.3
    }
    fn d_depth() -> f64 {
        0.05
    }
    fn d_packing() -> String {
        "hcp".into()
    }
    fn d_seed() -> u64 {
        1
    }
    fn d_gap() -> f64 {
        0.001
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
    /// Height of the side walls [m] (default: twice the bed depth).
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
    /// First end [m].
    pub from: [f64; 2],
    /// Second end [m].
    pub to: [f64; 2],
    /// Time at which the wall is removed [s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub remove_at: Option<f64>,
}

/// One `[[grains]]` entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrainSpec {
    /// Position x [m].
    pub x: f64,
    /// Position y [m].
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
    /// Radius [m].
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
    /// Prescribed velocity points (time [s], value [m/s or rad/s]).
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
    /// Circles `[x, y, r]` in world coordinates at t = 0 [m].
    pub circles: Vec<[f64; 3]>,
    /// Mass [kg] (default: density * area * thickness).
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
