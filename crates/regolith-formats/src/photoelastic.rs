//! The `[photoelastic]` table of a scenario: how `regolith photoelastic render` and
//! `output.photoelastic` picture a run as a circular polariscope and camera would. Plain data
//! and its checks, here so that regolith-photoelastic reads it without regolith-io (which
//! parses it from the scenario file and prints it).

use serde::{Deserialize, Serialize};

/// `photoelastic.field` keywords: crossed (dark) or parallel (bright) circular analyser.
pub const FIELD_NAMES: [&str; 2] = ["dark", "bright"];
/// `photoelastic.colour` keywords.
pub const COLOUR_NAMES: [&str; 3] = ["red_green", "mono", "white"];
/// `photoelastic.contact_width` keywords.
pub const CONTACT_WIDTH_NAMES: [&str; 2] = ["point", "overlap"];
/// `photoelastic.view` keywords.
pub const VIEW_NAMES: [&str; 2] = ["bed", "zoom"];

/// The fringe value of the default material [N/m per fringe]: PEGS's value for its
/// polyurethane disks (Daniels, Kollmer and Puckett, Rev. Sci. Instrum. 88, 051808, 2017, and
/// the PEGS code). The seed gives none for its 4.76 mm, 60A polyurethane sheet; measure yours
/// with a diametric load and `regolith photoelastic calibrate`.
pub const DEFAULT_FSIGMA: f64 = 140.0;

/// Wavelengths of the red, green and blue channels under white light \[m\] (the centres of a
/// camera's colour filters), used with `stress_optic`.
pub const RGB_WAVELENGTHS: [f64; 3] = [630e-9, 532e-9, 465e-9];

/// A number or one per colour channel (red, green, blue).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PerChannel {
    /// The same for every channel.
    One(f64),
    /// Red, green, blue.
    Three([f64; 3]),
}

impl PerChannel {
    /// Red, green and blue values.
    pub fn rgb(&self) -> [f64; 3] {
        match self {
            PerChannel::One(v) => [*v; 3],
            PerChannel::Three(v) => *v,
        }
    }
}

/// The `[photoelastic]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhotoelasticSection {
    /// Fringe value [N/m per fringe], one or per channel (red, green, blue).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fsigma: Option<PerChannel>,
    /// Stress-optic coefficient C [1/Pa]; with `wavelength` it gives `fsigma = wavelength / C`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stress_optic: Option<f64>,
    /// Wavelength \[m\], one or per channel (with `stress_optic`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wavelength: Option<PerChannel>,
    /// `dark` or `bright` field.
    #[serde(default = "d_field")]
    pub field: String,
    /// `red_green`, `mono` or `white`.
    #[serde(default = "d_colour")]
    pub colour: String,
    /// Pixels per metre (default: from `px_per_radius`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub px_per_m: Option<f64>,
    /// Pixels per mean grain radius, when `px_per_m` is not given.
    #[serde(default = "d_px_per_radius")]
    pub px_per_radius: f64,
    /// Samples per pixel along each axis.
    #[serde(default = "d_supersample")]
    pub supersample: u32,
    /// Gaussian blur \[px\] (standard deviation).
    #[serde(default)]
    pub blur: f64,
    /// Light lost in the corners (0..1).
    #[serde(default)]
    pub vignetting: f64,
    /// Gaussian noise, fraction of full scale.
    #[serde(default)]
    pub noise: f64,
    /// Seed of the noise.
    #[serde(default = "d_seed")]
    pub seed: u64,
    /// Level of a fully transmitting pixel (0..1].
    #[serde(default = "d_light")]
    pub light: f64,
    /// Level of the background in the red (transmitted-light) channel (0..1).
    #[serde(default = "d_background")]
    pub background: f64,
    /// `point` loads or spread over the `overlap` chord.
    #[serde(default = "d_contact_width")]
    pub contact_width: String,
    /// `bed`, `zoom`, or `[x0, x1, y0, y1]` \[m\].
    #[serde(default = "d_view")]
    pub view: toml::Value,
}

fn d_field() -> String {
    "dark".into()
}
fn d_colour() -> String {
    "red_green".into()
}
fn d_px_per_radius() -> f64 {
    24.0
}
fn d_supersample() -> u32 {
    2
}
fn d_seed() -> u64 {
    1
}
fn d_light() -> f64 {
    1.0
}
/// PEGS's test image `Step09-0001.jpg`: between the disks the red channel reads about 0.1,
/// on a disk about 0.4. It also keeps dark walls and bodies apart from the background.
fn d_background() -> f64 {
    0.25
}
fn d_contact_width() -> String {
    "point".into()
}
fn d_view() -> toml::Value {
    toml::Value::String("bed".into())
}

impl Default for PhotoelasticSection {
    fn default() -> Self {
        toml::from_str("").expect("empty photoelastic table")
    }
}

/// Keys of the table (for the unknown-key check).
pub const KEYS: [&str; 16] = [
    "fsigma",
    "stress_optic",
    "wavelength",
    "field",
    "colour",
    "px_per_m",
    "px_per_radius",
    "supersample",
    "blur",
    "vignetting",
    "noise",
    "seed",
    "light",
    "background",
    "contact_width",
    "view",
];

impl PhotoelasticSection {
    /// Fringe values of the red, green and blue channels [N/m per fringe].
    pub fn fsigma_rgb(&self) -> [f64; 3] {
        match (&self.fsigma, self.stress_optic) {
            (Some(f), _) => f.rgb(),
            (None, Some(c)) => {
                let w = self
                    .wavelength
                    .as_ref()
                    .map_or(RGB_WAVELENGTHS, PerChannel::rgb);
                w.map(|l| l / c)
            }
            (None, None) => [DEFAULT_FSIGMA; 3],
        }
    }

    /// The view: a keyword or bounds `[x0, x1, y0, y1]` \[m\].
    pub fn view_choice(&self) -> Result<View, String> {
        match &self.view {
            toml::Value::String(s) if VIEW_NAMES.contains(&s.as_str()) => {
                Ok(if s == "bed" { View::Bed } else { View::Zoom })
            }
            toml::Value::Array(a) if a.len() == 4 => {
                let v: Vec<f64> = a
                    .iter()
                    .filter_map(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
                    .collect();
                if v.len() == 4 && v.iter().all(|x| x.is_finite()) && v[1] > v[0] && v[3] > v[2] {
                    Ok(View::Window([v[0], v[1], v[2], v[3]]))
                } else {
                    Err(format!(
                        "= {}: a window is [x0, x1, y0, y1] in metres with x1 > x0 and y1 > y0",
                        self.view
                    ))
                }
            }
            other => Err(format!(
                "= {other}: allowed {} or [x0, x1, y0, y1] in metres",
                VIEW_NAMES.join(", ")
            )),
        }
    }

    /// The table with every value explicit: the fringe value as a number (or three), the
    /// stress-optic form resolved into it.
    pub fn resolved(mut self) -> Self {
        let f = self.fsigma_rgb();
        self.fsigma = Some(if f[0] == f[1] && f[1] == f[2] {
            PerChannel::One(f[0])
        } else {
            PerChannel::Three(f)
        });
        self.stress_optic = None;
        self.wavelength = None;
        self
    }

    /// Every problem with the values, each naming its key.
    pub fn check(&self) -> Vec<Problem> {
        let mut errs = Vec::new();
        let mut bad = |key: &str, msg: String| {
            errs.push(Problem {
                key: format!("photoelastic.{key}"),
                message: msg,
            })
        };
        if self.fsigma.is_some() && self.stress_optic.is_some() {
            bad(
                "stress_optic",
                "is given with fsigma: give the fringe value or the stress-optic coefficient \
                 (with wavelength), not both"
                    .into(),
            );
        }
        if let Some(f) = &self.fsigma {
            for v in f.rgb() {
                if !(v.is_finite() && v > 0.0) {
                    bad("fsigma", format!("= {v}: allowed > 0 N/m per fringe"));
                    break;
                }
            }
        }
        if let Some(c) = self.stress_optic {
            if !(c.is_finite() && c > 0.0) {
                bad("stress_optic", format!("= {c}: allowed > 0 1/Pa"));
            }
        }
        if let Some(w) = &self.wavelength {
            if self.stress_optic.is_none() {
                bad(
                    "wavelength",
                    "is used only with stress_optic (fsigma = wavelength / stress_optic)".into(),
                );
            }
            for v in w.rgb() {
                if !(v.is_finite() && v > 1e-7 && v < 2e-6) {
                    bad("wavelength", format!("= {v}: allowed 1e-7 .. 2e-6 m"));
                    break;
                }
            }
        }
        let keyword = |v: &str, names: &[&str]| names.contains(&v);
        if !keyword(&self.field, &FIELD_NAMES) {
            bad(
                "field",
                format!("= \"{}\": allowed {}", self.field, FIELD_NAMES.join(", ")),
            );
        }
        if !keyword(&self.colour, &COLOUR_NAMES) {
            bad(
                "colour",
                format!("= \"{}\": allowed {}", self.colour, COLOUR_NAMES.join(", ")),
            );
        }
        if !keyword(&self.contact_width, &CONTACT_WIDTH_NAMES) {
            bad(
                "contact_width",
                format!(
                    "= \"{}\": allowed {}",
                    self.contact_width,
                    CONTACT_WIDTH_NAMES.join(", ")
                ),
            );
        }
        if let Some(p) = self.px_per_m {
            if !(p.is_finite() && p > 0.0) {
                bad("px_per_m", format!("= {p}: allowed > 0"));
            }
        }
        if !(self.px_per_radius.is_finite() && self.px_per_radius >= 2.0) {
            bad(
                "px_per_radius",
                format!("= {}: allowed >= 2 px", self.px_per_radius),
            );
        }
        if !(1..=8).contains(&self.supersample) {
            bad(
                "supersample",
                format!("= {}: allowed 1 .. 8", self.supersample),
            );
        }
        let fraction = |v: f64| v.is_finite() && (0.0..=1.0).contains(&v);
        if !(self.blur.is_finite() && (0.0..=50.0).contains(&self.blur)) {
            bad("blur", format!("= {}: allowed 0 .. 50 px", self.blur));
        }
        if !fraction(self.vignetting) {
            bad(
                "vignetting",
                format!("= {}: allowed 0 .. 1", self.vignetting),
            );
        }
        if !fraction(self.noise) {
            bad("noise", format!("= {}: allowed 0 .. 1", self.noise));
        }
        if !(self.light.is_finite() && self.light > 0.0 && self.light <= 1.0) {
            bad("light", format!("= {}: allowed > 0 .. 1", self.light));
        }
        if !fraction(self.background) {
            bad(
                "background",
                format!("= {}: allowed 0 .. 1", self.background),
            );
        }
        if let Err(m) = self.view_choice() {
            bad("view", m);
        }
        errs
    }
}

/// What the picture shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum View {
    /// The whole bed.
    Bed,
    /// Zoomed on the appendage where it meets the grains.
    Zoom,
    /// Bounds `[x0, x1, y0, y1]` \[m\].
    Window([f64; 4]),
}

/// One problem with a value of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The key, `photoelastic.<name>`.
    pub key: String,
    /// What is wrong and what is allowed (starting with `= value` where it quotes it).
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.message.starts_with("= ") {
            write!(f, "{} {}", self.key, self.message)
        } else {
            write!(f, "{}: {}", self.key, self.message)
        }
    }
}
