//! `regolith photoelastic render | g2 | calibrate`: synthetic photoelastic pictures of a run,
//! G^2 of any image, and the G^2 calibration (regolith-photoelastic).

use crate::{pool, CliError};
use regolith_io::scenario::photoelastic::{self as keys, PhotoelasticSection};
use regolith_photoelastic::calibrate::{diametric, fringe_channel, linear_regime, scatter_png};
use regolith_photoelastic::centres::{check_inside, parse_centres, read_centres, Centre};
use regolith_photoelastic::gradient::{contact_g2, disk_g2};
use regolith_photoelastic::images::read_compact;
use regolith_photoelastic::run::{render_run, run_frames, select_frames, Settings};
use regolith_photoelastic::PhotoError;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Help of a keyword flag from its registry: `dark or bright (photoelastic.field)`.
fn one_of(names: &[&str], key: &str) -> String {
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last} ({key})", rest.join(", ")),
        _ => format!("{} ({key})", names.join(", ")),
    }
}

/// `regolith photoelastic` actions.
#[derive(clap::Subcommand, Debug)]
pub enum PhotoAction {
    /// Pictures of a run's frames as a circular polariscope and camera would record them:
    /// photoelastic/NNNNNN.png, the ground truth NNNNNN.json beside each, animation.gif.
    Render(RenderArgs),
    /// G^2 per disk (and per contact) of images: synthetic or real, PNG, JPEG or TIFF.
    G2(G2Args),
    /// The G^2 = a F + b line of diametric loads, or G^2 against the DEM's force sums of a
    /// rendered run.
    Calibrate(CalibrateArgs),
    /// Contact forces from fringes: every disk fitted (given centres), both sides of each
    /// contact reconciled; scored against the ground truth of rendered frames.
    Solve(crate::photo_solve::SolveArgs),
}

/// Options that override the run's `[photoelastic]` table (each is that table's key).
#[derive(clap::Args, Debug, Default)]
pub struct OpticsArgs {
    /// Fringe value [N/m per fringe] (photoelastic.fsigma).
    #[arg(long)]
    fsigma: Option<f64>,
    /// Pixels per metre (photoelastic.px_per_m).
    #[arg(long = "px-per-m")]
    px_per_m: Option<f64>,
    /// Pixels per mean grain radius when --px-per-m is not given (photoelastic.px_per_radius).
    #[arg(long = "px-per-radius")]
    px_per_radius: Option<f64>,
    /// Samples per pixel along each axis, 1 to 8 (photoelastic.supersample).
    #[arg(long)]
    supersample: Option<i64>,
    /// Gaussian blur [px] (photoelastic.blur).
    #[arg(long)]
    blur: Option<f64>,
    /// Light lost in the corners, 0 to 1 (photoelastic.vignetting).
    #[arg(long)]
    vignetting: Option<f64>,
    /// Gaussian noise, fraction of full scale (photoelastic.noise).
    #[arg(long)]
    noise: Option<f64>,
    /// Seed of the noise (photoelastic.seed).
    #[arg(long)]
    seed: Option<i64>,
    #[arg(long, help = one_of(&keys::COLOUR_NAMES, "photoelastic.colour"))]
    colour: Option<String>,
    #[arg(long, help = one_of(&keys::FIELD_NAMES, "photoelastic.field"))]
    field: Option<String>,
    #[arg(long = "contact-width", help = one_of(&keys::CONTACT_WIDTH_NAMES, "photoelastic.contact_width"))]
    contact_width: Option<String>,
    #[arg(long, help = format!("{}, or x0,x1,y0,y1 in metres (photoelastic.view)", keys::VIEW_NAMES.join(", ")))]
    view: Option<String>,
}

impl OpticsArgs {
    /// `base` with these options applied, checked as the scenario's table is.
    fn apply(&self, base: &PhotoelasticSection) -> Result<PhotoelasticSection, CliError> {
        let mut t = match toml::Value::try_from(base) {
            Ok(toml::Value::Table(t)) => t,
            _ => toml::Table::new(),
        };
        let mut put = |k: &str, v: toml::Value| {
            t.insert(k.to_string(), v);
        };
        let f = toml::Value::Float;
        let s = |v: &String| toml::Value::String(v.clone());
        if let Some(v) = self.fsigma {
            put("fsigma", f(v));
        }
        if let Some(v) = self.px_per_m {
            put("px_per_m", f(v));
        }
        if let Some(v) = self.px_per_radius {
            put("px_per_radius", f(v));
        }
        if let Some(v) = self.supersample {
            put("supersample", toml::Value::Integer(v));
        }
        if let Some(v) = self.blur {
            put("blur", f(v));
        }
        if let Some(v) = self.vignetting {
            put("vignetting", f(v));
        }
        if let Some(v) = self.noise {
            put("noise", f(v));
        }
        if let Some(v) = self.seed {
            put("seed", toml::Value::Integer(v));
        }
        if let Some(v) = &self.colour {
            put("colour", s(v));
        }
        if let Some(v) = &self.field {
            put("field", s(v));
        }
        if let Some(v) = &self.contact_width {
            put("contact_width", s(v));
        }
        if let Some(v) = &self.view {
            let window: Vec<f64> = v.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            if window.len() == 4 {
                put(
                    "view",
                    toml::Value::Array(window.into_iter().map(f).collect()),
                );
            } else {
                put("view", s(v));
            }
        }
        keys::parse(&toml::Value::Table(t)).map_err(|errs| {
            CliError::Input(
                errs.iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join("\n"),
            )
        })
    }
}

/// `regolith photoelastic render` arguments.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// Run directory with `.vtp` frames and contact tables (output.frame_formats with "vtp"
    /// and "contacts").
    run_dir: PathBuf,
    /// Frames to render: all, last, or numbers and ranges such as 0,4,10-12.
    #[arg(long, default_value = "all")]
    frames: String,
    #[command(flatten)]
    optics: OpticsArgs,
    /// Directory of the pictures (default: RUN_DIR/photoelastic); replaced whole, so a
    /// re-render of a few frames into another directory leaves the full set as it is.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads, 1 to 1024 (default: all cores). Pictures are identical for any count.
    #[arg(long)]
    threads: Option<usize>,
    /// No progress or summary output.
    #[arg(long, short)]
    quiet: bool,
}

/// `regolith photoelastic g2` arguments.
#[derive(clap::Args, Debug)]
pub struct G2Args {
    /// Images (PNG, JPEG or TIFF).
    #[arg(required = true)]
    images: Vec<PathBuf>,
    /// Disk centres in pixels: PEGS's `x y r edge` text, a CSV with x, y, r columns, or a
    /// ground-truth JSON of `regolith photoelastic render`. Default: the JSON beside each
    /// image (same name, .json).
    #[arg(long = "centers")]
    centers: Option<PathBuf>,
    /// Channel of the fringes: auto (green of colour images, the grey of grey ones), red,
    /// green, blue or grey.
    #[arg(long, default_value = "auto")]
    channel: String,
    /// Largest gap between two rims that counts as a contact [px] (centres without contacts
    /// listed; default: 0.15 mean radii).
    #[arg(long = "contact-gap")]
    contact_gap: Option<f64>,
    /// Directory for g2.csv and g2_contacts.csv (default: print the disk table).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// `regolith photoelastic calibrate` arguments.
#[derive(clap::Args, Debug)]
pub struct CalibrateArgs {
    /// A rendered run: plot G^2 of its disks against the DEM's force sums instead.
    #[arg(long)]
    run: Option<PathBuf>,
    /// Disk radius [m] of the diametric calibration (the seed's 14 mm disks: 0.007).
    #[arg(long = "radius-m", default_value_t = 0.007)]
    radius_m: f64,
    /// Disk radius in pixels.
    #[arg(long = "radius-px", default_value_t = 50.0)]
    radius_px: f64,
    /// Largest diametric force [N] (default: six fringes at the centre, 6 pi D fsigma / 8).
    #[arg(long = "max-force")]
    max_force: Option<f64>,
    /// Forces rendered, evenly from max-force / steps to max-force.
    #[arg(long, default_value_t = 24)]
    steps: usize,
    /// Output directory (default: photoelastic_calibration, or the run's photoelastic/).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    optics: OpticsArgs,
}

pub fn input(e: PhotoError) -> CliError {
    match e {
        PhotoError::Input(m) => CliError::Input(m),
        PhotoError::Runtime(m) => CliError::Runtime(m),
    }
}

/// Runs a `regolith photoelastic` action.
pub fn cmd_photoelastic(action: &PhotoAction) -> Result<(), CliError> {
    match action {
        PhotoAction::Render(a) => {
            let section = a.optics.apply(&run_section(&a.run_dir)?)?;
            let pool = pool(a.threads)?;
            let out = match &a.out {
                Some(o) => o.clone(),
                None => a.run_dir.join("photoelastic"),
            };
            regolith_io::output::rundir::check_target(
                &out,
                |d| d.join("animation.gif").is_file(),
                "a photoelastic render (no animation.gif)",
                "replaced",
            )
            .map_err(|why| CliError::Input(format!("--out = {}: {why}", out.display())))?;
            pool.install(|| render_dir(&a.run_dir, &a.frames, &section, &out, a.quiet))
        }
        PhotoAction::G2(a) => cmd_g2(a),
        PhotoAction::Calibrate(a) => cmd_calibrate(a),
        PhotoAction::Solve(a) => {
            let pool = pool(a.threads)?;
            pool.install(|| crate::photo_solve::cmd_solve(a))
        }
    }
}

/// The `[photoelastic]` table of a run's `scenario.toml` (defaults where it has none).
fn run_section(dir: &Path) -> Result<PhotoelasticSection, CliError> {
    let path = dir.join("scenario.toml");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(PhotoelasticSection::default());
    };
    let table: toml::Table = text
        .parse()
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    match table.get("photoelastic") {
        Some(v) => keys::parse(v).map_err(|errs| {
            CliError::Input(format!(
                "{}: {}",
                path.display(),
                errs.iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join("; ")
            ))
        }),
        None => Ok(PhotoelasticSection::default()),
    }
}

/// Renders the frames `frames` of `dir` with `section` into `out`; a progress line per
/// tenth. One render at a time per output: a second one is refused (exit 2) while the first
/// holds the lock `.NAME.lock` beside `out`.
pub fn render_dir(
    dir: &Path,
    frames: &str,
    section: &PhotoelasticSection,
    out: &Path,
    quiet: bool,
) -> Result<(), CliError> {
    let settings = Settings::of_section(section).map_err(input)?;
    let all = run_frames(dir).map_err(input)?;
    let chosen = select_frames(frames, &all).map_err(input)?;
    let _lock = crate::sweep::lock::SweepLock::take_single(
        &lock_dir(out)?,
        &lock_name(out),
        "is rendering into this directory",
    )?;
    let mut progress = |done: usize, total: usize| {
        let step = total.div_ceil(10).max(1);
        if !quiet && (done.is_multiple_of(step) || done == total) {
            errln!("photoelastic: {done} of {total} frames rendered");
        }
    };
    let r = render_run(out, &all[0], &chosen, &settings, &mut progress).map_err(input)?;
    if !quiet {
        outln!(
            "rendered {} photoelastic frames of {} x {} px ({:.4e} px/m) into {}: {:.2} s \
             ({:.3} s per frame)",
            r.frames,
            r.width,
            r.height,
            r.px_per_m,
            out.display(),
            r.seconds,
            r.seconds / r.frames.max(1) as f64
        );
    }
    Ok(())
}

/// The folder that holds `out`'s lock (its parent, created if missing).
pub fn lock_dir(out: &Path) -> Result<PathBuf, CliError> {
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent)
        .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", parent.display())))?;
    Ok(parent)
}

/// The lock of the output `out`: `.NAME.lock` beside it.
pub fn lock_name(out: &Path) -> String {
    let name = out
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy().into_owned());
    format!(".{name}.lock")
}

/// The one writer of the output directory `out` of `g2` or `calibrate` (`doing` completes the
/// refusal of a second one), taken before any work: `out` must be a directory or missing
/// (exit 2 otherwise). Each file then goes in through this process's own temporary file and
/// a rename ([`write_all`]), so two commands never mix their files.
fn lock_out(
    out: &Path,
    flag: &str,
    doing: &'static str,
) -> Result<crate::sweep::lock::SweepLock, CliError> {
    if out.exists() && !out.is_dir() {
        return Err(CliError::Input(format!(
            "{flag} = {}: is a file; allowed a directory (missing or existing)",
            out.display()
        )));
    }
    crate::sweep::lock::SweepLock::take_single(&lock_dir(out)?, &lock_name(out), doing)
}

/// The contacts to measure on disk `k`: the ground truth's where the centres came from a
/// render (angles in the physical frame, so negated for rows down), else every neighbour
/// whose rim gap is below `gap` px.
fn contact_angles(
    centres: &[Centre],
    truth: Option<&serde_json::Value>,
    k: usize,
    gap: f64,
) -> Vec<(String, f64)> {
    if let Some(t) = truth {
        // The ground truth's disk of the same id (edge disks outside the picture are left out
        // of `centres`, so positions differ).
        let id = centres[k].id.map(|i| i as u64);
        let Some(disk) = t["disks"]
            .as_array()
            .and_then(|ds| ds.iter().find(|d| d["id"].as_u64() == id))
        else {
            return Vec::new();
        };
        return disk["contacts"]
            .as_array()
            .map(|cs| {
                cs.iter()
                    .filter_map(|c| {
                        Some((c["partner"].as_str()?.to_string(), -c["beta"].as_f64()?))
                    })
                    .collect()
            })
            .unwrap_or_default();
    }
    let a = &centres[k];
    centres
        .iter()
        .enumerate()
        .filter(|(j, b)| *j != k && ((b.x - a.x).hypot(b.y - a.y) - a.r - b.r) < gap)
        .map(|(j, b)| {
            let name = b.id.map_or(format!("disk{}", j + 1), |i| i.to_string());
            (name, (b.y - a.y).atan2(b.x - a.x))
        })
        .collect()
}

fn cmd_g2(a: &G2Args) -> Result<(), CliError> {
    let _lock = a
        .out
        .as_ref()
        .map(|out| lock_out(out, "--out", "is writing G^2 tables into this directory"))
        .transpose()?;
    let mut disks = String::from("image,disk,id,x_px,y_px,r_px,edge,g2,g2_per_radius,pixels\n");
    let mut contacts = String::from("image,disk,id,partner,beta_image,g2,g2_per_radius,pixels\n");
    for image in &a.images {
        let pic = read_compact(image).map_err(input)?;
        let (centres, centres_path) =
            load_centres(image, a.centers.as_ref(), pic.width, pic.height)?;
        let truth: Option<serde_json::Value> =
            (centres_path.extension().is_some_and(|e| e == "json"))
                .then(|| std::fs::read_to_string(&centres_path).ok())
                .flatten()
                .and_then(|t| serde_json::from_str(&t).ok());
        let plane = pic.fringe_plane(&a.channel).map_err(CliError::Input)?;
        let (w, h) = (pic.width as usize, pic.height as usize);
        let mean_r = centres.iter().map(|c| c.r).sum::<f64>() / centres.len() as f64;
        let gap = a.contact_gap.unwrap_or(0.15 * mean_r);
        let name = image.display().to_string().replace(',', "_");
        for (k, d) in centres.iter().enumerate() {
            let g = disk_g2(&plane, w, h, d);
            let id = d.id.map_or(String::new(), |i| i.to_string());
            let _ = writeln!(
                disks,
                "{name},{},{id},{:.3},{:.3},{:.3},{},{:.6e},{:.6e},{}",
                k + 1,
                d.x,
                d.y,
                d.r,
                u8::from(d.edge),
                g.g2,
                g.g2_per_radius,
                g.pixels
            );
            for (partner, beta) in contact_angles(&centres, truth.as_ref(), k, gap) {
                let cg = contact_g2(&plane, w, h, d, beta);
                let _ = writeln!(
                    contacts,
                    "{name},{},{id},{},{:.6},{:.6e},{:.6e},{}",
                    k + 1,
                    partner.replace(',', "_"),
                    beta,
                    cg.g2,
                    cg.g2_per_radius,
                    cg.pixels
                );
            }
        }
    }
    match &a.out {
        Some(dir) => {
            let g2_rows = disks.lines().count() - 1;
            write_all(
                dir,
                &[
                    ("g2.csv", disks.into_bytes()),
                    ("g2_contacts.csv", contacts.into_bytes()),
                ],
            )?;
            outln!(
                "G^2 of {g2_rows} disks written to {}",
                dir.join("g2.csv").display()
            );
        }
        None => outln!("{}", disks.trim_end()),
    }
    Ok(())
}

/// The refusal of a second `calibrate` into one directory.
const CALIBRATING: &str = "is writing a photoelastic calibration into this directory";

fn cmd_calibrate(a: &CalibrateArgs) -> Result<(), CliError> {
    if let Some(run) = &a.run {
        return calibrate_run(run, a);
    }
    check_disk(a)?;
    let section = a.optics.apply(&PhotoelasticSection::default())?;
    let settings = Settings::of_section(&section).map_err(input)?;
    let fs = settings.optics.fsigma[fringe_channel(settings.optics.colour)];
    let max = a
        .max_force
        .unwrap_or(6.0 * std::f64::consts::PI * 2.0 * a.radius_m * fs / 8.0);
    if !(max.is_finite() && max > 0.0) {
        return Err(CliError::Input(format!(
            "--max-force = {max}: allowed > 0 N"
        )));
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("photoelastic_calibration"));
    let _lock = lock_out(&out, "--out", CALIBRATING)?;
    let forces: Vec<f64> = (1..=a.steps)
        .map(|k| max * k as f64 / a.steps as f64)
        .collect();
    let points = diametric(
        a.radius_m,
        a.radius_px,
        &settings.optics,
        &settings.camera,
        &forces,
    );
    let regime = linear_regime(&points);
    let (linear_to, line) = match regime {
        Some((m, l)) => (Some(points[m - 1].force), Some(l)),
        None => (None, None),
    };
    let fit = Fit {
        fsigma: fs,
        max,
        linear_to,
        line,
    };
    write_all(&out, &diametric_files(a, &points, &fit)?)?;
    match (linear_to, line) {
        (Some(f), Some(l)) => outln!(
            "G^2 x r^2 = {:.5} F + {:.5} (R^2 = {:.4}) up to F = {f:.4} N; {} points to {max:.4} N \
             in {}",
            l.slope,
            l.intercept,
            l.r2,
            points.len(),
            out.display()
        ),
        _ => outln!(
            "no linear regime (R^2 >= 0.99 over 3 or more points) up to {max:.4} N; see {}",
            out.display()
        ),
    }
    Ok(())
}

/// The disk flags of a diametric calibration.
fn check_disk(a: &CalibrateArgs) -> Result<(), CliError> {
    if !(a.radius_m.is_finite() && a.radius_m > 0.0) {
        return Err(CliError::Input(format!(
            "--radius-m = {}: allowed > 0 m",
            a.radius_m
        )));
    }
    if !(a.radius_px.is_finite() && (5.0..=1000.0).contains(&a.radius_px)) {
        return Err(CliError::Input(format!(
            "--radius-px = {}: allowed 5 .. 1000 px",
            a.radius_px
        )));
    }
    if a.steps < 3 {
        return Err(CliError::Input(format!(
            "--steps = {}: allowed >= 3",
            a.steps
        )));
    }
    Ok(())
}

/// The line fitted to a diametric calibration.
struct Fit {
    /// The fringe value of the fringe channel [N/m per fringe].
    fsigma: f64,
    /// The largest force [N].
    max: f64,
    /// The largest force of the linear regime [N], where there is one.
    linear_to: Option<f64>,
    /// The line over that regime.
    line: Option<regolith_photoelastic::calibrate::Line>,
}

/// calibration.csv, calibration.json and calibration.png of a diametric calibration.
fn diametric_files(
    a: &CalibrateArgs,
    points: &[regolith_photoelastic::calibrate::Point],
    fit: &Fit,
) -> Result<Vec<(&'static str, Vec<u8>)>, CliError> {
    let (fs, max, linear_to, line) = (fit.fsigma, fit.max, fit.linear_to, fit.line);
    let mut csv = String::from("force,center_fringe_order,g2,g2_per_radius\n");
    for p in points {
        let order = 8.0 * p.force / (std::f64::consts::PI * 2.0 * a.radius_m * fs);
        let _ = writeln!(
            csv,
            "{},{order:.6},{:.6e},{:.6e}",
            p.force, p.g2, p.g2_per_radius
        );
    }
    let json = serde_json::json!({
        "radius_m": a.radius_m,
        "radius_px": a.radius_px,
        "fsigma": fs,
        "max_force": max,
        "slope_per_newton": line.map(|l| l.slope),
        "intercept": line.map(|l| l.intercept),
        "r2": line.map(|l| l.r2),
        "linear_up_to_force": linear_to,
        "linear_up_to_center_fringe_order": linear_to
            .map(|f| 8.0 * f / (std::f64::consts::PI * 2.0 * a.radius_m * fs)),
        "quantity": "g2_per_radius (G^2 times the radius in pixels squared)",
    });
    let x: Vec<f64> = points.iter().map(|p| p.force).collect();
    let y: Vec<f64> = points.iter().map(|p| p.g2_per_radius).collect();
    let png = scatter_png(
        "G^2 of a disk under a diametric load",
        &x,
        &y,
        line,
        "diametric force [N]",
        "G^2 x r^2 [per radius^2]",
    )
    .map_err(CliError::Runtime)?;
    Ok(vec![
        ("calibration.csv", csv.into_bytes()),
        (
            "calibration.json",
            serde_json::to_string_pretty(&json)
                .unwrap_or_default()
                .into_bytes(),
        ),
        ("calibration.png", png),
    ])
}

/// G^2 of every disk of a rendered run against the DEM's force sum.
fn calibrate_run(run: &Path, a: &CalibrateArgs) -> Result<(), CliError> {
    let dir = run.join("photoelastic");
    let out = a.out.clone().unwrap_or(dir.clone());
    let _lock = lock_out(&out, "--out", CALIBRATING)?;
    let mut pngs: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    // The frames' pictures: NNNNNN.png.
                    p.extension().is_some_and(|e| e == "png")
                        && p.file_stem()
                            .and_then(|s| s.to_str())
                            .is_some_and(|s| s.len() == 6 && s.bytes().all(|b| b.is_ascii_digit()))
                })
                .collect()
        })
        .unwrap_or_default();
    pngs.sort();
    if pngs.is_empty() {
        return Err(CliError::Input(format!(
            "{} has no photoelastic pictures: run `regolith photoelastic render {}` first",
            run.display(),
            run.display()
        )));
    }
    let mut csv = String::from("frame,id,force_sum,g2,g2_per_radius\n");
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for png in &pngs {
        let pic = read_compact(png).map_err(input)?;
        let json = png.with_extension("json");
        let text = std::fs::read_to_string(&json)
            .map_err(|e| CliError::Input(format!("cannot read {}: {e}", json.display())))?;
        let truth: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| CliError::Input(format!("{}: {e}", json.display())))?;
        let centres = parse_centres(&text)
            .map_err(|m| CliError::Input(format!("{}: {m}", json.display())))?;
        let plane = pic.channel(if pic.channels == 1 { 0 } else { 1 });
        let frame = png.file_stem().map(|s| s.to_string_lossy().to_string());
        for (k, c) in centres.iter().enumerate() {
            if c.edge {
                continue;
            }
            let g = disk_g2(&plane, pic.width as usize, pic.height as usize, c);
            let f = truth["disks"][k]["force_sum"].as_f64().unwrap_or(f64::NAN);
            let _ = writeln!(
                csv,
                "{},{},{f},{:.6e},{:.6e}",
                frame.as_deref().unwrap_or(""),
                c.id.unwrap_or(k),
                g.g2,
                g.g2_per_radius
            );
            x.push(f);
            y.push(g.g2_per_radius);
        }
    }
    let line = regolith_photoelastic::calibrate::fit_line(&x, &y);
    let png = scatter_png(
        &format!("G^2 of the disks of {}", run.display()),
        &x,
        &y,
        line,
        "sum of contact-force magnitudes (DEM) [N]",
        "G^2 x r^2 [per radius^2]",
    )
    .map_err(CliError::Runtime)?;
    write_all(
        &out,
        &[
            ("g2_vs_force.csv", csv.into_bytes()),
            ("g2_vs_force.png", png),
        ],
    )?;
    if let Some(l) = line {
        outln!(
            "{} disks: G^2 x r^2 = {:.5} F + {:.5}, R^2 = {:.4}; written to {}",
            x.len(),
            l.slope,
            l.intercept,
            l.r2,
            out.join("g2_vs_force.png").display()
        );
    }
    Ok(())
}

pub fn write_all(dir: &Path, files: &[(&str, Vec<u8>)]) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", dir.display())))?;
    for (name, bytes) in files {
        let p = dir.join(name);
        regolith_io::output::replace_file(&p, bytes)
            .map_err(|e| CliError::Runtime(format!("cannot write {}: {e}", p.display())))?;
    }
    Ok(())
}

/// The disk centres of `image`: from `centers`, or the ground-truth JSON beside it. A rendered
/// frame's ground truth lists the disks the border cuts, centres outside the picture included:
/// those are left out; any other centre outside the picture is an error.
pub fn load_centres(
    image: &Path,
    centers: Option<&PathBuf>,
    width: u32,
    height: u32,
) -> Result<(Vec<Centre>, PathBuf), CliError> {
    let beside = image.with_extension("json");
    let path = centers.cloned().unwrap_or(beside.clone());
    if !path.is_file() {
        return Err(CliError::Input(format!(
            "{}: no centres: give --centers FILE (PEGS's x y r edge text, CSV or JSON); {} \
             does not exist",
            image.display(),
            beside.display()
        )));
    }
    let mut centres = read_centres(&path).map_err(input)?;
    if path.extension().is_some_and(|e| e == "json") {
        let (w, h) = (width as f64, height as f64);
        centres.retain(|c| !c.edge || (c.x >= 0.0 && c.y >= 0.0 && c.x < w && c.y < h));
    }
    check_inside(&centres, width, height)
        .map_err(|m| CliError::Input(format!("{}: {m}", path.display())))?;
    Ok((centres, path))
}
