//! `regolith photoelastic solve`: contact forces of images from their fringes
//! (regolith-photoelastic `network`), written as particles.csv, contacts.csv, summary.json
//! and overlay.png.

use crate::photoelastic::{input, load_centres};
use crate::CliError;
use regolith_photoelastic::detect::detect_disks;
use regolith_photoelastic::images::{png_bytes, read_compact, Image};
use regolith_photoelastic::network::{Network, SolveOptions};
use regolith_photoelastic::sequence::{overlay_png, Frame, FrameCount, Sequence};
use std::path::PathBuf;
use std::time::Instant;

/// `regolith photoelastic solve` arguments.
#[derive(clap::Args, Debug)]
pub struct SolveArgs {
    /// Images (PNG, JPEG or TIFF).
    #[arg(required = true)]
    pub images: Vec<PathBuf>,
    /// Disk centres in pixels (PEGS's text, CSV or JSON; default: the JSON beside each image).
    #[arg(long = "centers")]
    pub centers: Option<PathBuf>,
    /// Find the disks by the circular Hough transform with radii MIN to MAX [px] (repeat for
    /// each size class); without it, the centres come from --centers or the JSON beside.
    #[arg(long = "radius-range", value_name = "MIN,MAX")]
    pub radius_range: Vec<String>,
    /// Fringe value [N/m per fringe] (default: the ground truth's, else 140).
    #[arg(long)]
    pub fsigma: Option<f64>,
    /// Pixels per metre (default: the ground truth's; required otherwise).
    #[arg(long = "px-per-m")]
    pub px_per_m: Option<f64>,
    /// Samples per pixel along each axis in the model (as the camera's supersampling).
    #[arg(long, default_value_t = 2)]
    pub supersample: usize,
    /// Largest rim gap of a contact [px] (default: 0.15 mean radii).
    #[arg(long = "contact-gap")]
    pub contact_gap: Option<f64>,
    /// Keep a candidate contact where the G^2 near it is at least this fraction of the mean
    /// disk G^2 on both disks.
    #[arg(long = "contact-g2", default_value_t = 0.05)]
    contact_g2: f64,
    /// Find wall and body contacts: peaks of the contact-disc G^2 along a disk's rim of at
    /// least this many times the disk's G^2, away from its disks ("off": none).
    #[arg(long = "wall-g2", default_value = "1.0")]
    wall_g2: String,
    /// Which way the disks' weight pulls in the picture (a vertical cell: down), a force the
    /// contacts balance besides each other; off: they balance alone (a table-top cell).
    #[arg(long, default_value = "down")]
    gravity: String,
    /// Fringe channel: auto, red, green, blue or grey.
    #[arg(long, default_value = "auto")]
    pub channel: String,
    /// Which disk's fit to picture beside its pixels in each frame (`disk_fit_NNN.png`:
    /// observed, fitted, difference): its number in particles.csv's `disk` column, `worst`
    /// (the largest residual) or `none`.
    #[arg(long = "show-disk", default_value = "worst")]
    pub show_disk: String,
    /// The images are separate pictures, not frames of one sequence: no tracking and no warm
    /// start from the image before.
    #[arg(long)]
    pub independent: bool,
    /// Output directory.
    #[arg(long, default_value = "photoelastic_solve")]
    pub out: PathBuf,
    /// Worker threads, 1 to 1024 (default: all cores). Results are identical for any count.
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress or summary output.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `--wall-g2`: a threshold > 0, or off (infinite).
fn wall_g2(s: &str) -> Result<f64, CliError> {
    if s == "off" {
        return Ok(f64::INFINITY);
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(CliError::Input(format!(
            "--wall-g2 = {s}: allowed a number > 0, or off"
        ))),
    }
}

/// `--show-disk`: which disk of each frame is pictured beside its fit.
#[derive(Clone, Copy, Debug, PartialEq)]
enum ShowDisk {
    None,
    Worst,
    /// 1-based, as particles.csv's `disk`.
    Number(usize),
}

fn show_disk(s: &str) -> Result<ShowDisk, CliError> {
    match s {
        "none" => Ok(ShowDisk::None),
        "worst" => Ok(ShowDisk::Worst),
        _ => match s.parse::<usize>() {
            Ok(n) if n >= 1 => Ok(ShowDisk::Number(n)),
            _ => Err(CliError::Input(format!(
                "--show-disk = {s}: allowed a disk number >= 1 (particles.csv's disk), worst or none"
            ))),
        },
    }
}

/// The comparison picture of the disk `--show-disk` names in a frame: None where that disk
/// was not solved (or there is none). Returns its number and the PNG.
#[allow(clippy::too_many_arguments)]
fn disk_picture(
    which: ShowDisk,
    centres: &[regolith_photoelastic::centres::Centre],
    net: &Network,
    plane: &[f32],
    w: usize,
    h: usize,
    opts: &SolveOptions,
) -> Result<Option<(usize, Vec<u8>)>, CliError> {
    let ratio = |d: usize| {
        net.disks[d]
            .solution
            .as_ref()
            .map_or(f64::NAN, |s| s.residual)
    };
    let d = match which {
        ShowDisk::None => return Ok(None),
        ShowDisk::Number(n) => n - 1,
        ShowDisk::Worst => match (0..net.disks.len())
            .filter(|&d| !ratio(d).is_nan())
            .max_by(|&a, &b| ratio(a).total_cmp(&ratio(b)))
        {
            Some(d) => d,
            None => return Ok(None),
        },
    };
    let (Some(c), Some(nd)) = (centres.get(d), net.disks.get(d)) else {
        return Ok(None);
    };
    let Some(sol) = &nd.solution else {
        return Ok(None);
    };
    let problem = regolith_photoelastic::network::solved_problem(c, nd, opts, net.noise);
    // About 300 px per panel whatever the disk's size.
    let zoom = (300.0 / (2.0 * c.r)).round().clamp(1.0, 8.0) as usize;
    let pic = regolith_photoelastic::compare::disk_comparison(plane, w, h, &problem, sol, zoom);
    Ok(Some((d + 1, png_bytes(&pic).map_err(input)?)))
}

/// `--radius-range MIN,MAX`: 0 < MIN <= MAX.
fn radius_range(s: &str) -> Result<(f64, f64), CliError> {
    let bad = || {
        CliError::Input(format!(
            "--radius-range = {s}: allowed MIN,MAX in pixels with 0 < MIN <= MAX"
        ))
    };
    let (lo, hi) = s.split_once(',').ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (
        lo.trim().parse().map_err(|_| bad())?,
        hi.trim().parse().map_err(|_| bad())?,
    );
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
        return Err(bad());
    }
    Ok((lo, hi))
}

/// The disks of `image`: from --centers, else by the Hough transform where --radius-range is
/// given, else from the JSON beside it. Detected disks take the grain ids of a ground truth
/// beside the image where one lies within a third of a radius (so they can be scored).
fn disks_of(
    image: &std::path::Path,
    a: &SolveArgs,
    ranges: &[(f64, f64)],
    pic: &Image,
    truth: Option<&serde_json::Value>,
) -> Result<Vec<regolith_photoelastic::centres::Centre>, CliError> {
    if a.centers.is_some() || ranges.is_empty() {
        return Ok(load_centres(image, a.centers.as_ref(), pic.width, pic.height)?.0);
    }
    // Transmitted light (red) where the picture has colour: the disks' outlines, not fringes.
    let plane = pic.channel(0);
    let mut found = detect_disks(&plane, pic.width as usize, pic.height as usize, ranges);
    if found.is_empty() {
        return Err(CliError::Input(format!(
            "{}: no disks found with --radius-range {}",
            image.display(),
            a.radius_range.join(" --radius-range ")
        )));
    }
    if let Some(disks) = truth.and_then(|t| t["disks"].as_array()) {
        for c in &mut found {
            c.id = disks
                .iter()
                .filter_map(|d| {
                    let (x, y, r) = (
                        d["x_px"].as_f64()?,
                        d["y_px"].as_f64()?,
                        d["r_px"].as_f64()?,
                    );
                    ((x - c.x).hypot(y - c.y) < r / 3.0).then(|| d["id"].as_u64())?
                })
                .next()
                .map(|v| v as usize);
        }
    }
    Ok(found)
}

/// Everything `solve` takes from its flags, checked before any image is read.
struct Checked {
    ranges: Vec<(f64, f64)>,
    which_disk: ShowDisk,
    wall_g2: f64,
    body: Option<[f64; 2]>,
}

/// A directory `regolith photoelastic solve` wrote.
fn is_solve_dir(dir: &std::path::Path) -> bool {
    dir.join("particles.csv").is_file() && dir.join("summary.json").is_file()
}

/// A number flag that must be finite and > 0 where given.
fn positive(flag: &str, v: Option<f64>, unit: &str) -> Result<(), CliError> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(CliError::Input(format!(
            "{flag} = {x}: allowed a number > 0{unit}"
        ))),
        _ => Ok(()),
    }
}

/// Every flag, image path and the output directory, before any work (exit 2 on the first
/// bad one).
fn check(a: &SolveArgs) -> Result<Checked, CliError> {
    let ranges = a
        .radius_range
        .iter()
        .map(|s| radius_range(s))
        .collect::<Result<Vec<_>, _>>()?;
    let which_disk = show_disk(&a.show_disk)?;
    if !(1..=8).contains(&a.supersample) {
        return Err(CliError::Input(format!(
            "--supersample = {}: allowed 1 .. 8",
            a.supersample
        )));
    }
    let wall_g2 = wall_g2(&a.wall_g2)?;
    let body = match a.gravity.as_str() {
        "down" => Some([0.0, 1.0]),
        "up" => Some([0.0, -1.0]),
        "off" => None,
        g => {
            return Err(CliError::Input(format!(
                "--gravity = {g}: allowed down, up or off"
            )))
        }
    };
    if !["auto", "red", "green", "blue", "grey"].contains(&a.channel.as_str()) {
        return Err(CliError::Input(format!(
            "--channel = {}: allowed auto, red, green, blue or grey",
            a.channel
        )));
    }
    positive("--fsigma", a.fsigma, " N/m per fringe")?;
    positive("--px-per-m", a.px_per_m, "")?;
    positive("--contact-gap", a.contact_gap, " px")?;
    if !(a.contact_g2.is_finite() && a.contact_g2 >= 0.0) {
        return Err(CliError::Input(format!(
            "--contact-g2 = {}: allowed a number >= 0",
            a.contact_g2
        )));
    }
    for image in &a.images {
        if !image.is_file() {
            return Err(CliError::Input(format!(
                "{}: no such image file",
                image.display()
            )));
        }
    }
    if let Some(c) = &a.centers {
        if !c.is_file() {
            return Err(CliError::Input(format!(
                "--centers = {}: no such file",
                c.display()
            )));
        }
        // The same centres serve every image: a disk number beyond them is known now.
        let listed = regolith_photoelastic::centres::read_centres(c).map_err(input)?;
        check_show_disk(which_disk, listed.len(), &c.display().to_string())?;
    }
    regolith_io::output::rundir::check_target(
        &a.out,
        is_solve_dir,
        "a photoelastic solve directory (no particles.csv and summary.json)",
        "replaced",
    )
    .map_err(|why| CliError::Input(format!("--out = {}: {why}", a.out.display())))?;
    Ok(Checked {
        ranges,
        which_disk,
        wall_g2,
        body,
    })
}

/// `--show-disk N` needs a disk N among the `count` disks of `what`.
fn check_show_disk(which: ShowDisk, count: usize, what: &str) -> Result<(), CliError> {
    match which {
        ShowDisk::Number(n) if n > count => Err(CliError::Input(format!(
            "--show-disk = {n}: allowed 1 .. {count} ({what} has {count} disks), worst or none"
        ))),
        _ => Ok(()),
    }
}

/// The radius ranges for a `w` x `h` image: no radius above half its smaller side (a larger
/// disk cannot lie in the picture, and the search would take minutes). Returns the ranges and
/// a note for each one clamped.
fn clamp_ranges(
    ranges: &[(f64, f64)],
    w: usize,
    h: usize,
) -> Result<(Ranges, Vec<String>), CliError> {
    let top = 0.5 * w.min(h) as f64;
    let mut notes = Vec::new();
    let mut out = Vec::new();
    for &(lo, hi) in ranges {
        if lo > top {
            return Err(CliError::Input(format!(
                "--radius-range = {lo},{hi}: MIN is above {top} px, half the smaller side of \
                 the {w} x {h} px image"
            )));
        }
        if hi > top {
            notes.push(format!(
                "note: --radius-range {lo},{hi} clamped to {lo},{top} (half the smaller side \
                 of the {w} x {h} px image)"
            ));
        }
        out.push((lo, hi.min(top)));
    }
    Ok((out, notes))
}

/// Progress of a solve, in images and disks, on stderr: each stage on a terminal, at most a
/// line every 5 s otherwise (logs), none with `--quiet`.
struct Stage {
    quiet: bool,
    tty: bool,
    last: Option<Instant>,
}

impl Stage {
    fn new(quiet: bool) -> Stage {
        use std::io::IsTerminal;
        Stage {
            quiet,
            tty: std::io::stderr().is_terminal(),
            last: None,
        }
    }

    fn say(&mut self, line: String) {
        let now = Instant::now();
        let due = match self.last {
            _ if self.tty => true,
            None => false,
            Some(t) => now - t >= std::time::Duration::from_secs(5),
        };
        self.last.get_or_insert(now);
        if !self.quiet && due {
            self.last = Some(now);
            errln!("{line}");
        }
    }
}

/// Radius ranges (MIN, MAX) [px], one per size class.
type Ranges = Vec<(f64, f64)>;

/// One image's line of the summary table.
struct ImageRow {
    name: String,
    count: FrameCount,
}

/// Runs `regolith photoelastic solve`.
pub fn cmd_solve(a: &SolveArgs) -> Result<(), CliError> {
    let checked = check(a)?;
    let mut sequence = Sequence::new(a.independent);
    // Files go to this process's staging directory as they are made (a sequence's pictures
    // are not held in memory), which replaces --out whole at the end.
    let staging = Staging::create(&a.out)?;
    let start = Instant::now();
    // Per frame, the disk pictured beside its fit (null: none).
    let mut pictured: Vec<Option<usize>> = Vec::new();
    let mut rows: Vec<ImageRow> = Vec::new();
    let mut stage = Stage::new(a.quiet);
    let mut said: Vec<String> = Vec::new();
    for (n, image) in a.images.iter().enumerate() {
        let pic = read_compact(image).map_err(input)?;
        let truth: Option<serde_json::Value> =
            std::fs::read_to_string(image.with_extension("json"))
                .ok()
                .and_then(|t| serde_json::from_str(&t).ok());
        let (ranges, notes) =
            clamp_ranges(&checked.ranges, pic.width as usize, pic.height as usize)?;
        for note in notes {
            if !a.quiet && !said.contains(&note) {
                errln!("{note}");
                said.push(note);
            }
        }
        if !ranges.is_empty() && a.centers.is_none() {
            stage.say(format!(
                "image {} of {}: finding disks in {}",
                n + 1,
                a.images.len(),
                image.display()
            ));
        }
        let centres = disks_of(image, a, &ranges, &pic, truth.as_ref())?;
        check_show_disk(
            checked.which_disk,
            centres.len(),
            &image.display().to_string(),
        )?;
        let opts = options(a, &checked, image, &centres, truth.as_ref())?;
        let plane = pic.fringe_plane(&a.channel).map_err(CliError::Input)?;
        let (w, h) = (pic.width as usize, pic.height as usize);
        let so_far = if n > 0 {
            let c = rows
                .iter()
                .fold((0, 0), |s, r| (s.0 + r.count.solved, s.1 + r.count.disks));
            format!(" ({} of {} disks of the images before solved)", c.0, c.1)
        } else {
            String::new()
        };
        stage.say(format!(
            "image {} of {}: solving {} disks of {}{so_far}",
            n + 1,
            a.images.len(),
            centres.len(),
            image.display()
        ));
        let count = sequence.solve(Frame {
            image: &image.display().to_string(),
            centres,
            plane: &plane,
            width: w,
            height: h,
            options: &opts,
            truth: truth.as_ref(),
        });
        let (centres, net) = sequence.latest().expect("a frame was just solved");
        let shown = disk_picture(checked.which_disk, centres, net, &plane, w, h, &opts)?;
        // The fringe plane is done with before the overlay's copy of the picture is made.
        drop(plane);
        pictured.push(shown.as_ref().map(|s| s.0));
        if let Some((_, png)) = shown {
            staging.put(&format!("disk_fit_{n:03}.png"), &png)?;
        }
        let over = overlay_png(pic, centres, net).map_err(input)?;
        staging.put(&format!("overlay_{n:03}.png"), &over)?;
        rows.push(ImageRow {
            name: image.display().to_string(),
            count,
        });
    }
    let seconds = start.elapsed().as_secs_f64();
    let summary = sequence.summary(seconds, rayon::current_num_threads(), &pictured);
    let json = serde_json::to_string_pretty(&serde_json::Value::Object(summary.clone()))
        .unwrap_or_default();
    staging.put("particles.csv", &sequence.particles_csv())?;
    staging.put("contacts.csv", &sequence.contacts_csv())?;
    staging.put("summary.json", json.as_bytes())?;
    if let Some(truth) = sequence.truth_csv() {
        staging.put("truth.csv", &truth)?;
    }
    let done = staging.commit()?;
    if !a.quiet {
        print_table(&rows, &summary);
        outln!("wrote {}", done.display());
    }
    Ok(())
}

/// The solve options of one image: the flags, else the ground truth beside it, else the
/// defaults (fringe value 140 N/m per fringe; contact gap 0.15 mean radii).
fn options(
    a: &SolveArgs,
    checked: &Checked,
    image: &std::path::Path,
    centres: &[regolith_photoelastic::centres::Centre],
    truth: Option<&serde_json::Value>,
) -> Result<SolveOptions, CliError> {
    let fsigma = a
        .fsigma
        .or(truth.and_then(|t| t["fsigma"][1].as_f64()))
        .unwrap_or(140.0);
    if !(fsigma.is_finite() && fsigma > 0.0) {
        return Err(CliError::Input(format!(
            "--fsigma = {fsigma}: allowed > 0 N/m per fringe"
        )));
    }
    let px_per_m = a
        .px_per_m
        .or(truth.and_then(|t| t["px_per_m"].as_f64()))
        .ok_or_else(|| {
            CliError::Input(format!(
                "{}: give --px-per-m (no ground truth beside the image gives the scale)",
                image.display()
            ))
        })?;
    if !(px_per_m.is_finite() && px_per_m > 0.0) {
        return Err(CliError::Input(format!(
            "--px-per-m = {px_per_m}: allowed > 0"
        )));
    }
    let mean_r = centres.iter().map(|c| c.r).sum::<f64>() / centres.len() as f64;
    Ok(SolveOptions {
        fsigma,
        px_per_m,
        supersample: a.supersample,
        contact_gap: a.contact_gap.unwrap_or(0.15 * mean_r),
        contact_g2: a.contact_g2,
        wall_g2: checked.wall_g2,
        body: checked.body,
    })
}

/// The output directory being written: a staging directory of this process that replaces
/// `--out` whole once complete (two solves into one directory never mix their files; an
/// error leaves nothing).
struct Staging {
    dir: regolith_io::output::rundir::RunDir,
}

impl Staging {
    fn create(out: &std::path::Path) -> Result<Staging, CliError> {
        let dir = regolith_io::output::rundir::RunDir::create(out)
            .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", out.display())))?;
        Ok(Staging { dir })
    }

    fn put(&self, name: &str, bytes: &[u8]) -> Result<(), CliError> {
        let p = self.dir.path().join(name);
        std::fs::write(&p, bytes)
            .map_err(|e| CliError::Runtime(format!("cannot write {}: {e}", p.display())))
    }

    fn commit(self) -> Result<PathBuf, CliError> {
        let target = self.dir.target().to_path_buf();
        self.dir
            .commit()
            .map_err(|e| CliError::Runtime(format!("cannot write {}: {e}", target.display())))
    }
}

/// The summary of a solve: a line per image, the totals and the ground truth's scores.
fn print_table(rows: &[ImageRow], summary: &serde_json::Map<String, serde_json::Value>) {
    let width = rows.iter().map(|r| r.name.len()).max().unwrap_or(5).max(5);
    outln!(
        "{:<width$}  {:>6}  {:>6}  {:>8}  {:>10}",
        "image",
        "disks",
        "solved",
        "contacts",
        "noise"
    );
    for r in rows {
        outln!(
            "{:<width$}  {:>6}  {:>6}  {:>8}  {:>10.3e}",
            r.name,
            r.count.disks,
            r.count.solved,
            r.count.contacts,
            r.count.noise
        );
    }
    let get = |k: &str| summary.get(k).and_then(|v| v.as_f64());
    let mismatch = get("median_mismatch").map_or("-".into(), |m| format!("{m:.3}"));
    outln!(
        "solved {} of {} disks, {} contacts (median mismatch {mismatch}) in {:.2} s",
        get("solved").unwrap_or(0.0),
        get("disks").unwrap_or(0.0),
        get("contacts").unwrap_or(0.0),
        get("seconds").unwrap_or(0.0)
    );
    if let (Some(m), Some(p), Some(j)) = (
        get("truth_median_error"),
        get("truth_p90_error"),
        get("truth_disks_judged"),
    ) {
        outln!(
            "against the ground truth: median error {m:.4}, p90 {p:.4} over {j} disks ({} failed)",
            get("truth_disks_failed").unwrap_or(0.0)
        );
    }
}
