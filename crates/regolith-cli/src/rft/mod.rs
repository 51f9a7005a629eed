//! `regolith rft`: granular resistive force theory (regolith-rft). `predict` runs a
//! scenario under RFT into a run directory with the DEM's files; `calibrate` measures the
//! maps of a scenario's medium with the DEM and fits them.

mod plot;

use crate::run::load;
use crate::CliError;
use regolith_io::output::{atomic_write, RunDir};
use regolith_io::scenario::Scenario;
use regolith_io::sweep::SweepModel;
use regolith_rft::calibrate::{self, plan::Plan};
use regolith_rft::map::Map;
use regolith_rft::predict;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `regolith rft` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum RftAction {
    /// Predict a scenario's run with RFT: timeseries.csv and summary.json as the DEM writes.
    Predict(PredictArgs),
    /// Measure a medium's RFT maps with the DEM and fit them: rft.toml, maps.csv, maps.png.
    Calibrate(CalibrateArgs),
}

/// `regolith rft predict` arguments.
#[derive(clap::Args, Debug)]
pub struct PredictArgs {
    /// Scenario file or built-in name (kinds: pendulum, wheel, robot).
    pub scenario: String,
    /// The medium's maps: an rft.toml written by `regolith rft calibrate`.
    #[arg(long, conflicts_with = "zeta")]
    pub model: Option<PathBuf>,
    /// Use the all-coefficient fit of --model (its [all] table) instead of the scale fit.
    #[arg(long, requires = "model")]
    pub all: bool,
    /// The generic form of Li et al. (2013) with this scale factor [N/m^3].
    #[arg(long, allow_hyphen_values = true)]
    pub zeta: Option<f64>,
    /// Longest outline element [m] (default: the scenario's grain radius).
    #[arg(long, allow_hyphen_values = true)]
    pub element: Option<f64>,
    /// Time step [s] (default: RFT's own step, from the element speeds, the free motion's
    /// stiffness and output.interval; see the guide's RFT page).
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Override a scenario key, e.g. --set control.slip=0.4 (value read as TOML).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Run directory (default: runs/<scenario name>_rft).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No summary output.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `regolith rft calibrate` arguments.
#[derive(clap::Args, Debug)]
pub struct CalibrateArgs {
    /// Calibration plan (TOML; see the guide's RFT page).
    pub plan: PathBuf,
    /// Output directory (default: runs/<plan name>). A stopped calibration there resumes.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Cases run at once (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// No progress output.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `regolith rft ACTION`.
pub fn cmd_rft(action: &RftAction) -> Result<(), CliError> {
    match action {
        RftAction::Predict(a) => cmd_predict(a),
        RftAction::Calibrate(a) => cmd_calibrate(a),
    }
}

/// The map of `--model` or `--zeta`.
fn map_of(a: &PredictArgs) -> Result<Map, CliError> {
    match (&a.model, a.zeta) {
        (Some(path), _) => calibrate::read_map_file(path, a.all)
            .map_err(|e| CliError::Input(format!("--model = {}: {e}", path.display()))),
        (None, Some(z)) if z.is_finite() && z > 0.0 => Ok(Map::generic(z)),
        (None, Some(z)) => Err(CliError::Input(format!(
            "--zeta = {z}: allowed a finite scale factor > 0 [N/m^3]"
        ))),
        (None, None) => Err(CliError::Input(
            "--zeta or --model: RFT needs the medium's maps: --model rft.toml (regolith rft \
             calibrate) or --zeta N_PER_M3 (the generic form)"
                .into(),
        )),
    }
}

fn cmd_predict(a: &PredictArgs) -> Result<(), CliError> {
    let map = map_of(a)?;
    let (scenario, name) = load(&a.scenario, &a.sets)?;
    let h = match a.element {
        Some(h) if !(h.is_finite() && h > 0.0) => {
            return Err(CliError::Input(format!(
                "--element = {h}: allowed a finite length > 0 [m]"
            )))
        }
        h => h,
    };
    if let Some(dt) = a.dt.filter(|dt| !(dt.is_finite() && *dt > 0.0)) {
        return Err(CliError::Input(format!(
            "--dt = {dt}: allowed a finite time step > 0 [s]"
        )));
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("{name}_rft")));
    crate::outdir::check_run_out(&out)?;
    let started = Instant::now();
    let (p, dir) = predict_into_at(&scenario, &name, &out, &map, h, a.dt)?;
    let seconds = started.elapsed().as_secs_f64();
    if !a.quiet {
        outln!(
            "rft predict {name}: {} rows in {seconds:.4} s into {}",
            p.rows.len(),
            dir.display()
        );
        for (k, v) in &p.summary {
            if v.is_finite() && !matches!(*k, "grains" | "wall_seconds") {
                outln!("  {k:<24} {v:.6}");
            }
        }
    }
    Ok(())
}

/// Predicts `scenario` with `map` into the run directory `out` (written in a temporary
/// sibling, then moved into place): `scenario.toml`, `timeseries.csv`, `summary.json`.
/// `h`: element length (default: the grain radius).
pub fn predict_into(
    scenario: &Scenario,
    name: &str,
    out: &Path,
    map: &Map,
    h: Option<f64>,
) -> Result<(predict::Prediction, PathBuf), CliError> {
    predict_into_at(scenario, name, out, map, h, None)
}

/// [`predict_into`] at the time step `dt` when given (default: RFT's own step).
fn predict_into_at(
    scenario: &Scenario,
    name: &str,
    out: &Path,
    map: &Map,
    h: Option<f64>,
    dt: Option<f64>,
) -> Result<(predict::Prediction, PathBuf), CliError> {
    let h = h
        .or_else(|| predict::element_length(scenario))
        .unwrap_or(1e-3);
    let p = predict::predict_at(scenario, map, h, dt).map_err(CliError::Input)?;
    let io = |e: std::io::Error| CliError::Runtime(format!("{}: {e}", out.display()));
    let rd = RunDir::create(out).map_err(io)?;
    atomic_write(
        &rd.path().join("scenario.toml"),
        scenario.to_toml().as_bytes(),
    )
    .map_err(io)?;
    p.write(rd.path(), name, map).map_err(io)?;
    let dir = rd.commit().map_err(io)?;
    Ok((p, dir))
}

/// The map of a sweep's `model = "rft"` (`None` for the DEM); `dir` is the sweep file's
/// folder, which `rft.maps` is relative to.
pub fn sweep_map(model: &SweepModel, dir: &Path) -> Result<Option<Map>, CliError> {
    match model {
        SweepModel::Dem => Ok(None),
        SweepModel::Rft { zeta: Some(z), .. } => Ok(Some(Map::generic(*z))),
        SweepModel::Rft { maps, all, .. } => {
            let rel = maps.as_deref().unwrap_or_default();
            let path = dir.join(rel);
            let text = std::fs::read_to_string(&path).map_err(|e| {
                CliError::Input(format!(
                    "rft.maps = {rel:?}: cannot read {}: {e}",
                    path.display()
                ))
            })?;
            calibrate::read_map(&text, *all)
                .map(Some)
                .map_err(|e| CliError::Input(format!("rft.maps = {rel:?}: {e}")))
        }
    }
}

/// A calibration directory: missing, empty, or one with `rft-plan.toml` (resumed).
fn check_calibration_out(out: &Path) -> Result<(), CliError> {
    regolith_io::output::rundir::check_target(
        out,
        |d| d.join("rft-plan.toml").is_file(),
        "a regolith rft calibration directory (no rft-plan.toml)",
        "written into",
    )
    .map_err(|why| CliError::Input(format!("--out = {}: {why}", out.display())))
}

fn cmd_calibrate(a: &CalibrateArgs) -> Result<(), CliError> {
    let text = std::fs::read_to_string(&a.plan)
        .map_err(|e| CliError::Input(format!("cannot read plan {}: {e}", a.plan.display())))?;
    let origin = a.plan.display().to_string();
    let plan =
        Plan::parse(&text, &origin).map_err(|e| CliError::Input(format!("{origin}: {e}")))?;
    if a.jobs == Some(0) {
        return Err(CliError::Input("--jobs = 0: allowed >= 1".into()));
    }
    // A scenario file is found beside the plan.
    let beside = a
        .plan
        .parent()
        .unwrap_or(Path::new(""))
        .join(&plan.scenario);
    let arg = if beside.is_file() {
        beside.display().to_string()
    } else {
        plan.scenario.clone()
    };
    let (scenario, _) = load(&arg, &[]).map_err(|e| match e {
        CliError::Input(m) | CliError::Runtime(m) => {
            CliError::Input(format!("{origin}: scenario = {:?}: {m}", plan.scenario))
        }
    })?;
    let medium = calibrate::medium_of(&scenario)
        .map_err(|e| CliError::Input(format!("{origin}: scenario: {e}")))?;
    if plan.thickness < 2.0 * medium.radius.0 * 0.25 {
        return Err(CliError::Input(format!(
            "{origin}: plate.thickness = {}: allowed >= half a grain radius ({} m) so that \
             its circles are not far smaller than the grains",
            plan.thickness,
            0.5 * medium.radius.0
        )));
    }
    let stem = a
        .plan
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "rft".into());
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(&stem));
    check_calibration_out(&out)?;
    let io = |p: &Path, e: std::io::Error| CliError::Runtime(format!("{}: {e}", p.display()));
    std::fs::create_dir_all(&out).map_err(|e| io(&out, e))?;
    atomic_write(&out.join("rft-plan.toml"), text.as_bytes()).map_err(|e| io(&out, e))?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let quiet = a.quiet;
    let progress = move |done: usize, total: usize| {
        let step = total.div_ceil(10).max(1);
        if !quiet && (done.is_multiple_of(step) || done == total) {
            errln!("rft calibrate: {done} of {total} cases");
        }
    };
    let c = calibrate::run(&plan, &medium, &out, jobs, &progress).map_err(CliError::Runtime)?;
    calibrate::write(&out, &c, &plan.scenario, &plan).map_err(|e| io(&out, e))?;
    let png = plot::maps_png(&c).map_err(CliError::Runtime)?;
    atomic_write(&out.join("maps.png"), &png).map_err(|e| io(&out, e))?;
    if !quiet {
        outln!(
            "rft calibrate: {} cases ({} run now) into {}",
            plan.cases().len(),
            c.ran,
            out.display()
        );
        outln!(
            "  scale fit: zeta = {:.4e} N/m^3, R^2 = {:.3} (x {:.3}, z {:.3})",
            c.scale.map.zeta,
            c.scale.r2,
            c.scale.r2_x,
            c.scale.r2_z
        );
        if let Some(f) = &c.all {
            outln!(
                "  all coefficients: zeta = {:.4e} N/m^3, R^2 = {:.3} (x {:.3}, z {:.3})",
                f.map.zeta,
                f.r2,
                f.r2_x,
                f.r2_z
            );
        }
    }
    Ok(())
}
