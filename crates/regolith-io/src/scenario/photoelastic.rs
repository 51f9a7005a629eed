//! `[photoelastic]`: how `regolith photoelastic render` and `output.photoelastic` picture a
//! run as a circular polariscope and camera would (regolith-photoelastic). Every scenario kind
//! takes the table; its keys are checked when the scenario loads. The table's data type and
//! checks live in regolith-formats (re-exported here); this module parses and prints it.

use super::ScenarioError;
pub use regolith_formats::photoelastic::*;

/// Every problem with the values of `section`, each naming its key.
pub fn errors(section: &PhotoelasticSection) -> Vec<ScenarioError> {
    section
        .check()
        .into_iter()
        .map(|p| ScenarioError::new(&p.key, p.message))
        .collect()
}

/// `section` resolved, as TOML with a comment on each key.
pub fn to_toml(section: &PhotoelasticSection) -> String {
    let s = section;
    let f = s.fsigma_rgb();
    let fsigma = if f[0] == f[1] && f[1] == f[2] {
        number(f[0])
    } else {
        format!("[{}, {}, {}]", number(f[0]), number(f[1]), number(f[2]))
    };
    let source = if f == [DEFAULT_FSIGMA; 3] {
        "fringe value [N/m per fringe]: PEGS's polyurethane disks (Daniels, Kollmer & \
         Puckett 2017); the seed gives none for its 60A sheet"
    } else if s.fsigma.is_none() {
        "fringe value [N/m per fringe] = wavelength / stress_optic"
    } else {
        "fringe value [N/m per fringe]"
    };
    let view = match &s.view {
        toml::Value::String(s) => format!("\"{s}\""),
        other => other.to_string(),
    };
    let mut lines = vec![
        "[photoelastic]".to_string(),
        format!("{:<32} # {source}", format!("fsigma = {fsigma}")),
        format!(
            "{:<32} # {} field circular polariscope",
            format!("field = \"{}\"", s.field),
            FIELD_NAMES.join(" or ")
        ),
        format!(
            "{:<32} # {} (red_green: red disks in transmitted light, green fringes)",
            format!("colour = \"{}\"", s.colour),
            COLOUR_NAMES.join(" | ")
        ),
    ];
    match s.px_per_m {
        Some(p) => lines.push(format!(
            "{:<32} # pixels per metre",
            format!("px_per_m = {}", number(p))
        )),
        None => lines.push(format!(
            "{:<32} # pixels per mean grain radius (px_per_m not given)",
            format!("px_per_radius = {}", number(s.px_per_radius))
        )),
    }
    let rest: [(String, &str); 9] = [
        (
            format!("supersample = {}", s.supersample),
            "samples per pixel along each axis",
        ),
        (
            format!("blur = {}", number(s.blur)),
            "Gaussian blur, standard deviation [px]",
        ),
        (
            format!("vignetting = {}", number(s.vignetting)),
            "light lost in the corners (fraction)",
        ),
        (
            format!("noise = {}", number(s.noise)),
            "Gaussian noise, fraction of full scale",
        ),
        (format!("seed = {}", s.seed), "seed of the noise"),
        (
            format!("light = {}", number(s.light)),
            "level of a fully transmitting pixel (fraction of full scale)",
        ),
        (
            format!("background = {}", number(s.background)),
            "red level between the disks, a disk being 1 (PEGS's test image: about 0.25)",
        ),
        (
            format!("contact_width = \"{}\"", s.contact_width),
            "point loads, or spread over the overlap chord",
        ),
        (
            format!("view = {view}"),
            "bed, zoom or [x0, x1, y0, y1] [m]",
        ),
    ];
    for (line, doc) in rest {
        lines.push(format!("{line:<32} # {doc}"));
    }
    lines.join("\n") + "\n"
}

fn number(v: f64) -> String {
    let s = regolith_testbeds::params::number_text(v);
    if s.contains(['.', 'e', 'E', 'n', 'i']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// Parses and checks a `[photoelastic]` table.
pub fn parse(value: &toml::Value) -> Result<PhotoelasticSection, Vec<ScenarioError>> {
    let section: PhotoelasticSection =
        serde_path_to_error::deserialize(value.clone()).map_err(|e| {
            let path = e.path().to_string();
            let key = if path == "." {
                "photoelastic".to_string()
            } else {
                format!("photoelastic.{path}")
            };
            vec![ScenarioError::new(
                &key,
                super::structure::user_message(e.inner().message()),
            )]
        })?;
    let errs = errors(&section);
    if errs.is_empty() {
        Ok(section)
    } else {
        Err(errs)
    }
}

/// `output.photoelastic = true` pictures the run's frames: it needs frames with their grains
/// (`vtp`) and their contacts (`contacts`).
pub fn check_output(enabled: bool, frames: f64, formats: &[String]) -> Option<ScenarioError> {
    if !enabled {
        return None;
    }
    let missing: Vec<&str> = ["vtp", "contacts"]
        .into_iter()
        .filter(|f| !formats.iter().any(|g| g == f))
        .collect();
    if frames <= 0.0 || !missing.is_empty() {
        return Some(ScenarioError::new(
            "output.photoelastic",
            format!(
                "= true needs frames with grains and contacts: output.frames > 0 (now {frames}) \
                 and \"vtp\" and \"contacts\" in output.frame_formats (now [{}])",
                formats
                    .iter()
                    .map(|f| format!("\"{f}\""))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    None
}
