//! `regolith experiment import KIND FILE...`: measured logs (motor, tracked positions,
//! photoelastic forces) as an experiment directory, `timeseries.csv` in the DEM's column names
//! and SI units and `source.json` (files, columns, constants, impact), written through a
//! staging folder (regolith-io `RunDir`) so that an error leaves nothing. The arithmetic is
//! regolith-io `experiment`.

use crate::CliError;
use regolith_io::experiment::gear::{Gearbox, SEED_EFFICIENCY, SEED_RATIO};
use regolith_io::experiment::impact::DEFAULT_K;
use regolith_io::experiment::motor::{self, ImpactRule, MotorColumns, MotorOptions};
use regolith_io::experiment::photo::{self, PhotoOptions, Solved};
use regolith_io::experiment::series::Series;
use regolith_io::experiment::table::Log;
use regolith_io::experiment::track::{self, TrackOptions};
use regolith_io::output::RunDir;
use std::path::{Path, PathBuf};

/// `regolith experiment` actions.
#[derive(clap::Subcommand, Debug)]
pub enum ExperimentAction {
    /// Import measured logs as an experiment directory (timeseries.csv, source.json).
    Import(ImportArgs),
}

/// What the files are.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImportKind {
    /// Motor logs: time, motor torque or current, optional speed and encoder angle.
    Motor,
    /// Tracked positions: time, x and y of the wheel centre or of markers.
    Track,
    /// Output directories of `regolith photoelastic solve`.
    Photoelastic,
}

/// The DEM test bed an experiment is compared with.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bed {
    /// The pendulum (section 4.3): the torque goes to `torque`.
    Pendulum,
    /// The wheel (section 4.2): the torque goes to `torque_input`.
    Wheel,
}

/// `regolith experiment import` arguments.
#[derive(clap::Args, Debug)]
pub struct ImportArgs {
    /// motor, track or photoelastic.
    #[arg(value_enum)]
    pub kind: ImportKind,
    /// Logs (CSV with units in the header), several for repeated runs; photoelastic: solve
    /// output directories (or their particles.csv / contacts.csv).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Experiment directory (default: experiments/<first file's name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// DEM bed it belongs to (default: motor pendulum, track wheel, photoelastic any).
    #[arg(long, value_enum)]
    pub bed: Option<Bed>,
    /// Time column (default: `t`, `time`, ...).
    #[arg(long = "time-col")]
    pub time_col: Option<String>,
    /// Motor torque column (default: `torque`, `motor_torque`, ...).
    #[arg(long = "torque-col")]
    pub torque_col: Option<String>,
    /// Motor current column (default: `current`, ...), used without a torque column.
    #[arg(long = "current-col")]
    pub current_col: Option<String>,
    /// Motor speed column (default: `speed`, `motor_speed`, ...).
    #[arg(long = "speed-col")]
    pub speed_col: Option<String>,
    /// Encoder angle column (default: `angle`, `encoder`, ...), on the output shaft.
    #[arg(long = "angle-col")]
    pub angle_col: Option<String>,
    /// Gear reduction, motor turns per output turn (the seed's Maxon head: 128).
    #[arg(long = "gear-ratio", default_value_t = SEED_RATIO, allow_negative_numbers = true)]
    pub gear_ratio: f64,
    /// Gearbox efficiency in (0, 1] (the seed's maximum: 0.59).
    #[arg(long, default_value_t = SEED_EFFICIENCY, allow_negative_numbers = true)]
    pub efficiency: f64,
    /// Motor torque constant [N m/A], for current logs.
    #[arg(long = "torque-constant", allow_negative_numbers = true)]
    pub torque_constant: Option<f64>,
    /// Impact where the encoder angle first reaches this value [rad] (the seed measures it
    /// from the impact point: 0).
    #[arg(
        long = "impact-angle",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub impact_angle: f64,
    /// Without an encoder: impact at the first torque sample above the baseline's mean + k
    /// sigma (5: a false trigger on Gaussian noise about once in 3.5 million samples).
    #[arg(long, default_value_t = DEFAULT_K, allow_negative_numbers = true)]
    pub k: f64,
    /// Baseline of the torque criterion: the log's first T seconds (default: its first 10 %).
    #[arg(long, allow_negative_numbers = true)]
    pub baseline: Option<f64>,
    /// No impact: tau_0 = 0, repeats aligned at their first samples.
    #[arg(long = "no-impact")]
    pub no_impact: bool,
    /// x position columns (repeatable; default: `x`, `x_*`, `xN`, averaged).
    #[arg(long = "x-col")]
    pub x_col: Vec<String>,
    /// y position columns, as --x-col.
    #[arg(long = "y-col")]
    pub y_col: Vec<String>,
    /// Pixels per metre, for positions in px.
    #[arg(long = "px-per-m", allow_negative_numbers = true)]
    pub px_per_m: Option<f64>,
    /// Savitzky-Golay window of the velocity [samples, odd].
    #[arg(long = "sg-window", default_value_t = 11)]
    pub sg_window: usize,
    /// Savitzky-Golay polynomial order of the velocity.
    #[arg(long = "sg-order", default_value_t = 3)]
    pub sg_order: usize,
    /// Wheel angular speed [rad/s], for the slip (Eq. 3.4).
    #[arg(long, allow_negative_numbers = true)]
    pub omega: Option<f64>,
    /// Wheel radius [m], for the slip.
    #[arg(long, allow_negative_numbers = true)]
    pub radius: Option<f64>,
    /// High-force disk threshold [N] (the DEM's observe.high_force default).
    #[arg(long, default_value_t = photo::DEFAULT_THRESHOLD, allow_negative_numbers = true)]
    pub threshold: f64,
    /// Time between photoelastic frames [s] (the seed's 1000 fps).
    #[arg(long = "frame-interval", default_value_t = photo::DEFAULT_FRAME_INTERVAL, allow_negative_numbers = true)]
    pub frame_interval: f64,
    /// No summary output.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `flag = value` must be a finite number inside what `ok` allows (`allowed` says what).
fn number(flag: &str, v: f64, ok: bool, allowed: &str) -> Result<(), CliError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(CliError::Input(format!("{flag} = {v}: allowed {allowed}")))
    }
}

/// Every numeric flag checked, whether or not this kind of import (or this log) uses it, so
/// that a wrong value is never silently ignored.
fn check_flags(a: &ImportArgs) -> Result<(), CliError> {
    Gearbox::new(a.gear_ratio, a.efficiency).map_err(CliError::Input)?;
    if let Some(c) = a.torque_constant {
        number("--torque-constant", c, c > 0.0, "> 0 [N m/A]")?;
    }
    number(
        "--impact-angle",
        a.impact_angle,
        true,
        "a finite angle [rad]",
    )?;
    number("--k", a.k, a.k > 0.0, "> 0")?;
    if let Some(b) = a.baseline {
        number("--baseline", b, b > 0.0, "> 0 [s]")?;
    }
    if let Some(p) = a.px_per_m {
        number("--px-per-m", p, p > 0.0, "> 0")?;
    }
    regolith_testbeds::filter::SavitzkyGolay::new(a.sg_window, a.sg_order).map_err(|e| {
        CliError::Input(format!(
            "--sg-window = {} / --sg-order = {}: {}",
            a.sg_window, a.sg_order, e.0
        ))
    })?;
    if let Some(w) = a.omega {
        number("--omega", w, true, "a finite speed [rad/s]")?;
    }
    if let Some(r) = a.radius {
        number("--radius", r, r > 0.0, "> 0 [m]")?;
    }
    number("--threshold", a.threshold, a.threshold >= 0.0, ">= 0 [N]")?;
    number(
        "--frame-interval",
        a.frame_interval,
        a.frame_interval > 0.0,
        "> 0 [s]",
    )
}

/// The flags given that this import does not use (`how`: the motor import's impact method,
/// `encoder` or `torque_threshold`), each with why.
fn unused_flags(a: &ImportArgs, how: Option<&str>) -> Vec<String> {
    let mut out = Vec::new();
    let mut unused = |given: bool, flag: &str, why: &str| {
        if given {
            out.push(format!("warning: {flag} is not used: {why}"));
        }
    };
    let motor = a.kind == ImportKind::Motor;
    let track = a.kind == ImportKind::Track;
    let photo = a.kind == ImportKind::Photoelastic;
    let kind = match a.kind {
        ImportKind::Motor => "a motor import",
        ImportKind::Track => "a track import",
        ImportKind::Photoelastic => "a photoelastic import",
    };
    let not_motor = format!("{kind} has no motor");
    unused(
        !motor && a.gear_ratio != SEED_RATIO,
        "--gear-ratio",
        &not_motor,
    );
    unused(
        !motor && a.efficiency != SEED_EFFICIENCY,
        "--efficiency",
        &not_motor,
    );
    unused(
        !motor && a.torque_constant.is_some(),
        "--torque-constant",
        &not_motor,
    );
    unused(!motor && a.torque_col.is_some(), "--torque-col", &not_motor);
    unused(
        !motor && a.current_col.is_some(),
        "--current-col",
        &not_motor,
    );
    unused(!motor && a.speed_col.is_some(), "--speed-col", &not_motor);
    unused(!motor && a.angle_col.is_some(), "--angle-col", &not_motor);
    let no_impact = format!("{kind} finds no impact");
    let detect = motor && !a.no_impact;
    let impact_why = if a.no_impact {
        "--no-impact is given"
    } else {
        &no_impact
    };
    unused(
        !detect && a.impact_angle != 0.0,
        "--impact-angle",
        impact_why,
    );
    unused(!detect && a.k != DEFAULT_K, "--k", impact_why);
    unused(!detect && a.baseline.is_some(), "--baseline", impact_why);
    let encoder = "the impact comes from the log's encoder angle";
    unused(how == Some("encoder") && a.k != DEFAULT_K, "--k", encoder);
    unused(
        how == Some("encoder") && a.baseline.is_some(),
        "--baseline",
        encoder,
    );
    unused(
        how == Some("torque_threshold") && a.impact_angle != 0.0,
        "--impact-angle",
        "the log has no encoder angle (the impact comes from the torque)",
    );
    let not_track = format!("{kind} reads no positions");
    unused(!track && !a.x_col.is_empty(), "--x-col", &not_track);
    unused(!track && !a.y_col.is_empty(), "--y-col", &not_track);
    unused(!track && a.px_per_m.is_some(), "--px-per-m", &not_track);
    unused(!track && a.sg_window != 11, "--sg-window", &not_track);
    unused(!track && a.sg_order != 3, "--sg-order", &not_track);
    unused(!track && a.omega.is_some(), "--omega", &not_track);
    unused(!track && a.radius.is_some(), "--radius", &not_track);
    let not_photo = format!("{kind} has no photoelastic frames");
    unused(
        !photo && a.threshold != photo::DEFAULT_THRESHOLD,
        "--threshold",
        &not_photo,
    );
    unused(
        !photo && a.frame_interval != photo::DEFAULT_FRAME_INTERVAL,
        "--frame-interval",
        &not_photo,
    );
    unused(
        photo && a.time_col.is_some(),
        "--time-col",
        "the frames' times come from --frame-interval",
    );
    out
}

/// Runs `regolith experiment`.
pub fn cmd_experiment(action: &ExperimentAction) -> Result<(), CliError> {
    match action {
        ExperimentAction::Import(a) => cmd_import(a),
    }
}

fn read(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("cannot read {}: {e}", path.display())))
}

fn logs(files: &[PathBuf]) -> Result<Vec<Log>, CliError> {
    files
        .iter()
        .map(|f| Log::parse(&f.display().to_string(), &read(f)?).map_err(CliError::Input))
        .collect()
}

/// The series and source of the import `a` asks for.
fn import(a: &ImportArgs) -> Result<(Series, serde_json::Value, Option<Bed>), CliError> {
    let input = CliError::Input;
    match a.kind {
        ImportKind::Motor => {
            let bed = a.bed.unwrap_or(Bed::Pendulum);
            let o = MotorOptions {
                gear: Gearbox::new(a.gear_ratio, a.efficiency).map_err(input)?,
                torque_constant: a.torque_constant,
                impact: if a.no_impact {
                    ImpactRule::None
                } else {
                    if !(a.k.is_finite() && a.k > 0.0) {
                        return Err(input(format!("--k = {}: allowed > 0", a.k)));
                    }
                    if !a.impact_angle.is_finite() {
                        return Err(input("--impact-angle: must be finite [rad]".into()));
                    }
                    ImpactRule::Detect {
                        angle: a.impact_angle,
                        k: a.k,
                        baseline: a.baseline,
                    }
                },
                torque_name: match bed {
                    Bed::Pendulum => "torque",
                    Bed::Wheel => "torque_input",
                }
                .into(),
                columns: MotorColumns {
                    time: a.time_col.clone(),
                    torque: a.torque_col.clone(),
                    current: a.current_col.clone(),
                    speed: a.speed_col.clone(),
                    angle: a.angle_col.clone(),
                },
            };
            let (s, v) = motor::import(&logs(&a.files)?, &o).map_err(input)?;
            Ok((s, v, Some(bed)))
        }
        ImportKind::Track => {
            let o = TrackOptions {
                time: a.time_col.clone(),
                x: a.x_col.clone(),
                y: a.y_col.clone(),
                px_per_m: a.px_per_m,
                window: a.sg_window,
                order: a.sg_order,
                omega: a.omega,
                radius: a.radius,
            };
            let (s, v) = track::import(&logs(&a.files)?, &o).map_err(input)?;
            Ok((s, v, Some(a.bed.unwrap_or(Bed::Wheel))))
        }
        ImportKind::Photoelastic => {
            let mut texts = Vec::new();
            for f in &a.files {
                if !f.exists() {
                    return Err(input(format!(
                        "{}: no such file or directory (expected an output directory of \
                         `regolith photoelastic solve`, or its particles.csv)",
                        f.display()
                    )));
                }
                let dir = if f.is_dir() {
                    f.clone()
                } else {
                    f.parent().map(Path::to_path_buf).unwrap_or_default()
                };
                let (p, c) = (dir.join("particles.csv"), dir.join("contacts.csv"));
                texts.push((
                    p.display().to_string(),
                    read(&p)?,
                    c.display().to_string(),
                    read(&c)?,
                ));
            }
            let inputs: Vec<Solved> = texts
                .iter()
                .map(|(p, pt, c, ct)| Solved {
                    particles: (p, pt),
                    contacts: (c, ct),
                })
                .collect();
            let o = PhotoOptions {
                threshold: a.threshold,
                frame_interval: a.frame_interval,
            };
            let (s, v) = photo::import(&inputs, &o).map_err(input)?;
            Ok((s, v, a.bed))
        }
    }
}

fn cmd_import(a: &ImportArgs) -> Result<(), CliError> {
    let out = a.out.clone().unwrap_or_else(|| {
        let stem = a.files[0]
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "experiment".into());
        Path::new("experiments").join(stem)
    });
    crate::outdir::check_experiment_out(&out)?;
    check_flags(a)?;
    let (series, mut source, bed) = import(a)?;
    for w in unused_flags(a, source["files"][0]["impact"]["method"].as_str()) {
        errln!("{w}");
    }
    source["bed"] = match bed {
        Some(Bed::Pendulum) => "pendulum".into(),
        Some(Bed::Wheel) => "wheel".into(),
        None => serde_json::Value::Null,
    };
    source["columns"] = series.columns.clone().into();
    source["regolith"] = env!("CARGO_PKG_VERSION").into();
    let json = serde_json::to_string_pretty(&source)
        .map_err(|e| CliError::Runtime(format!("cannot encode source.json: {e}")))?;
    let runtime =
        |e: std::io::Error| CliError::Runtime(format!("cannot write {}: {e}", out.display()));
    let dir = RunDir::create(&out).map_err(runtime)?;
    std::fs::write(dir.path().join("timeseries.csv"), series.to_csv()).map_err(runtime)?;
    std::fs::write(dir.path().join("source.json"), json + "\n").map_err(runtime)?;
    let done = dir.commit().map_err(runtime)?;
    if !a.quiet {
        let impact = source["impact_time"]
            .as_f64()
            .map_or(String::new(), |t| format!(", impact at {t:.4} s"));
        let peak = &source["peak"];
        let peak = match (peak["value"].as_f64(), peak["time"].as_f64()) {
            (Some(p), Some(t)) => format!(
                ", peak {} {p:.4} N m at {t:.4} s",
                peak["column"].as_str().unwrap_or("")
            ),
            _ => String::new(),
        };
        outln!(
            "imported {} file{} ({} rows: {}){impact}{peak}",
            a.files.len(),
            if a.files.len() == 1 { "" } else { "s" },
            series.len(),
            series.columns.join(",")
        );
        outln!("wrote {}", done.display());
    }
    Ok(())
}
