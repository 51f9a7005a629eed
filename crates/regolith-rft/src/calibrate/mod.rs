//! `regolith rft calibrate PLAN`: the maps of a scenario's medium measured with the DEM
//! ([`plate::run_case`] over the plan's grid of angles and packings), their spread over the
//! packings, and the generic form fitted to them ([`crate::fit`]). Each case's result is kept
//! in `cases/NAME.json` as it finishes, so a calibration that was stopped resumes where it
//! was; cases run in parallel, `jobs` at a time.

pub mod plan;
pub mod plate;

use crate::fit::{self, Fit, Sample};
use crate::map::{Map, GENERIC};
use plan::{Case, Plan};
use plate::{Measured, MediumSpec};
use rayon::prelude::*;
use regolith_io::output::atomic_write;
use regolith_io::scenario::Scenario;
use regolith_testbeds::pendulum::PendulumParams;
use std::fmt::Write as _;
use std::path::Path;

/// The medium of `scenario` (kinds `wheel` and `pendulum`).
pub fn medium_of(scenario: &Scenario) -> Result<MediumSpec, String> {
    match scenario.kind.name() {
        "wheel" => {
            let p = scenario.wheel_params();
            Ok(MediumSpec {
                material: p.contact_material(),
                integrator: regolith_engine::Integrator::SymplecticEuler,
                dt: p.dt,
                gravity: p.gravity,
                radius: p.bed.radius_range(),
                density: p.material.density,
                thickness: p.thickness,
            })
        }
        "pendulum" => {
            let p = scenario
                .appendage
                .as_ref()
                .and_then(|a| a.params::<PendulumParams>())
                .ok_or("the pendulum's keys are missing")?;
            Ok(MediumSpec {
                material: p.material.material(),
                integrator: p.integrator.kind.integrator(),
                dt: p.integrator.dt,
                gravity: [0.0, -9.81],
                radius: (p.grain_radius, p.grain_radius),
                density: p.material.density,
                thickness: p.thickness,
            })
        }
        other => Err(format!(
            "scenario kind `{other}`: a calibration takes the material of a wheel or pendulum \
             scenario"
        )),
    }
}

/// One finished case.
#[derive(Clone, Debug, PartialEq)]
pub struct Done {
    /// The case.
    pub case: Case,
    /// What it measured.
    pub measured: Measured,
}

/// One grid point over the packings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Attack angle [degrees].
    pub beta_deg: f64,
    /// Direction [degrees].
    pub gamma_deg: f64,
    /// Mean and sample standard deviation of alpha_x over the packings [N/m^3].
    pub alpha_x: (f64, f64),
    /// The same of alpha_z.
    pub alpha_z: (f64, f64),
    /// Packings.
    pub packings: usize,
}

/// A finished calibration.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// Every grid point.
    pub points: Vec<Point>,
    /// The generic form with its scale factor fitted.
    pub scale: Fit,
    /// All coefficients fitted (`None` when the grid cannot determine them).
    pub all: Option<Fit>,
    /// Cases run now (the rest were read back from an earlier run).
    pub ran: usize,
}

fn case_file(dir: &Path, c: &Case) -> std::path::PathBuf {
    dir.join("cases").join(format!("{}.json", c.name))
}

/// A case's earlier result, if its file is there and readable.
fn read_case(dir: &Path, c: &Case) -> Option<Measured> {
    let text = std::fs::read_to_string(case_file(dir, c)).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let f = |k: &str| v.get(k).and_then(|x| x.as_f64());
    let same = f("beta_deg")? == c.beta_deg && f("gamma_deg")? == c.gamma_deg;
    let seed = v.get("seed").and_then(|x| x.as_u64())?;
    (same && seed == c.seed).then_some(Measured {
        alpha_x: f("alpha_x")?,
        alpha_z: f("alpha_z")?,
        surface: f("surface")?,
        depth: f("depth")?,
        grains: f("grains")? as usize,
        steps: f("steps")? as u64,
    })
}

fn write_case(dir: &Path, c: &Case, m: &Measured) -> std::io::Result<()> {
    let v = serde_json::json!({
        "beta_deg": c.beta_deg,
        "gamma_deg": c.gamma_deg,
        "seed": c.seed,
        "alpha_x": m.alpha_x,
        "alpha_z": m.alpha_z,
        "surface": m.surface,
        "depth": m.depth,
        "grains": m.grains,
        "steps": m.steps,
    });
    regolith_io::output::write_json(&case_file(dir, c), &v)
}

/// A seed's settled bed, or why it could not be settled.
type SettledBed = Result<(plate::Grains, f64), String>;

/// Runs (or reads back) every case of `plan` into `dir`, `jobs` at a time, calling
/// `progress(done, total)` as cases finish; then fits the maps.
pub fn run(
    plan: &Plan,
    medium: &MediumSpec,
    dir: &Path,
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Calibration, String> {
    std::fs::create_dir_all(dir.join("cases"))
        .map_err(|e| format!("cannot create {}: {e}", dir.join("cases").display()))?;
    let cases = plan.cases();
    let total = cases.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let ran = std::sync::atomic::AtomicUsize::new(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| format!("cannot start the thread pool: {e}"))?;
    // Each seed's bed is settled once, by the first case that needs it, and shared by the
    // others (a case read back from disk needs none).
    let beds: std::collections::HashMap<u64, std::sync::OnceLock<SettledBed>> =
        cases.iter().map(|c| (c.seed, Default::default())).collect();
    let results: Vec<Result<Done, String>> = pool.install(|| {
        cases
            .par_iter()
            .map(|c| {
                let measured = match read_case(dir, c) {
                    Some(m) => m,
                    None => {
                        let bed = beds[&c.seed]
                            .get_or_init(|| plate::settled_bed(medium, plan, c.seed))
                            .as_ref()
                            .map_err(|e| format!("case {}: {e}", c.name))?;
                        let m = plate::run_case_in(medium, plan, c.beta_deg, c.gamma_deg, bed)
                            .map_err(|e| format!("case {}: {e}", c.name))?;
                        write_case(dir, c, &m)
                            .map_err(|e| format!("cannot write case {}: {e}", c.name))?;
                        ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        m
                    }
                };
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n, total);
                Ok(Done {
                    case: c.clone(),
                    measured,
                })
            })
            .collect()
    });
    let done: Vec<Done> = results.into_iter().collect::<Result<_, _>>()?;
    let points = aggregate(plan, &done);
    let samples: Vec<Sample> = points
        .iter()
        .map(|p| Sample {
            beta: p.beta_deg.to_radians(),
            gamma: p.gamma_deg.to_radians(),
            alpha_x: p.alpha_x.0,
            alpha_z: p.alpha_z.0,
        })
        .collect();
    Ok(Calibration {
        points,
        scale: fit::fit_scale(&samples),
        all: fit::fit_all(&samples),
        ran: ran.into_inner(),
    })
}

/// Mean and sample standard deviation of each grid point over the packings.
pub fn aggregate(plan: &Plan, done: &[Done]) -> Vec<Point> {
    let mut out = Vec::new();
    for &b in &plan.beta {
        for &g in &plan.gamma {
            let here: Vec<&Measured> = done
                .iter()
                .filter(|d| d.case.beta_deg == b && d.case.gamma_deg == g)
                .map(|d| &d.measured)
                .collect();
            let stats = |f: fn(&Measured) -> f64| {
                let n = here.len().max(1) as f64;
                let mean = here.iter().map(|m| f(m)).sum::<f64>() / n;
                let var = if here.len() > 1 {
                    here.iter().map(|m| (f(m) - mean).powi(2)).sum::<f64>() / (n - 1.0)
                } else {
                    0.0
                };
                (mean, var.sqrt())
            };
            out.push(Point {
                beta_deg: b,
                gamma_deg: g,
                alpha_x: stats(|m| m.alpha_x),
                alpha_z: stats(|m| m.alpha_z),
                packings: here.len(),
            });
        }
    }
    out
}

/// `maps.csv`: every grid point, measured (mean, spread), the generic form at the fitted
/// scale factor and the all-coefficient fit.
pub fn maps_csv(c: &Calibration) -> String {
    let mut s = String::from(
        "beta_deg,gamma_deg,alpha_x,alpha_x_std,alpha_z,alpha_z_std,packings,\
         generic_x,generic_z,fit_x,fit_z\n",
    );
    for p in &c.points {
        let (b, g) = (p.beta_deg.to_radians(), p.gamma_deg.to_radians());
        let (gx, gz) = c.scale.map.alpha(b, g);
        let (fx, fz) = c.all.map_or((f64::NAN, f64::NAN), |f| f.map.alpha(b, g));
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            p.beta_deg,
            p.gamma_deg,
            p.alpha_x.0,
            p.alpha_x.1,
            p.alpha_z.0,
            p.alpha_z.1,
            p.packings,
            gx,
            gz,
            fx,
            fz
        );
    }
    s
}

fn coefficients_toml(s: &mut String, c: &crate::map::Coefficients) {
    for (k, v) in [
        ("a00", c.a00),
        ("a10", c.a10),
        ("b11", c.b11),
        ("b01", c.b01),
        ("bm11", c.bm11),
        ("c11", c.c11),
        ("c01", c.c01),
        ("cm11", c.cm11),
        ("d10", c.d10),
    ] {
        let _ = writeln!(s, "{k} = {v:?}");
    }
}

fn fit_toml(s: &mut String, f: &Fit) {
    for (k, v) in [
        ("r2", f.r2),
        ("r2_x", f.r2_x),
        ("r2_z", f.r2_z),
        ("rms", f.rms),
    ] {
        // TOML has nan but not every reader takes it; a fit without a spread writes 0.
        let v = if v.is_finite() { v } else { 0.0 };
        let _ = writeln!(s, "{k} = {v:?}");
    }
}

/// `rft.toml`: the map `regolith rft predict --model` reads (the generic form at the fitted
/// scale factor), the all-coefficient fit in `[all]`, and each fit's R^2 and residual.
pub fn rft_toml(c: &Calibration, scenario: &str, plan: &Plan) -> String {
    let mut s = format!(
        "# regolith rft calibrate: RFT maps of the medium of `{scenario}` measured with a plate \
         {} m wide\n# pushed at {} m/s, {} m deep, over {} x {} angles and {} packing(s).\n\
         # The map below is Li et al.'s generic form with its scale factor fitted; [all] fits \
         every coefficient.\n",
        plan.width,
        plan.speed,
        plan.depth,
        plan.beta.len(),
        plan.gamma.len(),
        plan.seeds.len()
    );
    let _ = writeln!(s, "model = \"rft\"\nscenario = {scenario:?}");
    let _ = writeln!(s, "zeta = {:?}  # scale factor [N/m^3]", c.scale.map.zeta);
    fit_toml(&mut s, &c.scale);
    s.push_str("\n[coefficients]  # the generic form's (Li et al. 2013)\n");
    coefficients_toml(&mut s, &GENERIC);
    if let Some(a) = &c.all {
        s.push_str(
            "\n[all]  # every coefficient fitted (written with zeta = alpha_z(0, 90 deg))\n",
        );
        let _ = writeln!(s, "zeta = {:?}", a.map.zeta);
        fit_toml(&mut s, a);
        s.push_str("\n[all.coefficients]\n");
        coefficients_toml(&mut s, &a.map.coefficients);
    }
    s
}

/// Reads the map of the `rft.toml` at `path` ([`read_map`]); `Err` says why, for the caller to
/// prefix with the key or flag that named the file.
pub fn read_map_file(path: &std::path::Path, all: bool) -> Result<Map, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read it: {e}"))?;
    read_map(&text, all)
}

/// Reads a map from an `rft.toml`: the top-level map, or the `[all]` fit when `all`.
pub fn read_map(text: &str, all: bool) -> Result<Map, String> {
    let t: toml::Table = toml::from_str(text).map_err(|e| e.message().to_string())?;
    let t = if all {
        t.get("all")
            .and_then(|v| v.as_table())
            .cloned()
            .ok_or("no [all] table (the calibration could not fit every coefficient)")?
    } else {
        t
    };
    let num = |tab: &toml::Table, k: &str| -> Result<f64, String> {
        match tab.get(k) {
            Some(toml::Value::Float(f)) => Ok(*f),
            Some(toml::Value::Integer(i)) => Ok(*i as f64),
            _ => Err(format!("{k}: missing or not a number")),
        }
    };
    let zeta = num(&t, "zeta")?;
    let c = t
        .get("coefficients")
        .and_then(|v| v.as_table())
        .ok_or("coefficients: missing table")?;
    let k = |n: &str| num(c, n).map_err(|e| format!("coefficients.{e}"));
    Ok(Map {
        zeta,
        coefficients: crate::map::Coefficients {
            a00: k("a00")?,
            a10: k("a10")?,
            b11: k("b11")?,
            b01: k("b01")?,
            bm11: k("bm11")?,
            c11: k("c11")?,
            c01: k("c01")?,
            cm11: k("cm11")?,
            d10: k("d10")?,
        },
    })
}

/// Writes `rft.toml` and `maps.csv` into `dir`.
pub fn write(dir: &Path, c: &Calibration, scenario: &str, plan: &Plan) -> std::io::Result<()> {
    atomic_write(
        &dir.join("rft.toml"),
        rft_toml(c, scenario, plan).as_bytes(),
    )?;
    atomic_write(&dir.join("maps.csv"), maps_csv(c).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rft_toml_round_trips_both_maps() {
        let plan = Plan::default();
        let map = Map::generic(3.0e5);
        let samples: Vec<Sample> = plan
            .beta
            .iter()
            .flat_map(|&b| plan.gamma.iter().map(move |&g| (b, g)))
            .map(|(b, g)| {
                let (ax, az) = map.alpha(b.to_radians(), g.to_radians());
                Sample {
                    beta: b.to_radians(),
                    gamma: g.to_radians(),
                    alpha_x: ax,
                    alpha_z: az,
                }
            })
            .collect();
        let c = Calibration {
            points: vec![],
            scale: fit::fit_scale(&samples),
            all: fit::fit_all(&samples),
            ran: 0,
        };
        let text = rft_toml(&c, "wheel", &plan);
        let m = read_map(&text, false).unwrap();
        assert!((m.zeta - 3.0e5).abs() < 1e-6);
        let a = read_map(&text, true).unwrap();
        assert!((a.coefficients.a10 - GENERIC.a10).abs() < 1e-9, "{a:?}");
    }
}
