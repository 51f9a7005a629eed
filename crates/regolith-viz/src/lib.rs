//! regolith-viz: pictures of regolith runs (seed section 3.3.1, Figures 3.2-3.5, 3.7,
//! 3.12-3.16, 4.22-4.25). [`render_run`] reads a finished run directory — its `.vtp` frames
//! and time series — and writes:
//!
//! - `forces/bed_NNNNNN.png`, `forces/zoom_NNNNNN.png`: force distribution (grains coloured by
//!   the sum of their contact-force magnitudes, on one scale for the whole run unless
//!   [`RenderOptions::scale`] says otherwise) of the whole bed and zoomed on the appendage;
//! - `forces/total_directions_NNNNNN.png`, `forces/contact_directions_NNNNNN.png`: force
//!   directions above a threshold (0.0003 N as in the seed);
//! - `forces/network_NNNNNN.png`: the contact network (normal force);
//! - `forces/chains_NNNNNN.png` and `chains.csv`: force chains (Peters et al. 2005); `t` is the
//!   simulated time, `t_drive` the time since the drive phase started (see
//!   [`drive_times`]);
//! - `forces/forces.gif` (and `forces/forces.mp4` when `ffmpeg` is on the PATH);
//! - `plots/*.png`: the time series, raw and filtered.
#![warn(missing_docs)]

pub mod axis;
pub mod calibrate_plot;
pub mod canvas;
pub mod colormap;
pub mod compare_plot;
pub mod frame;
pub mod pictures;
pub mod plot;
pub mod sweep_plot;

use canvas::Canvas;
use frame::{read_frame, Frame};
use pictures::{ForceKind, Maxima, Norm, Scale};
use rayon::prelude::*;
use regolith_formats::layout;
use regolith_formats::layout::{RunKind, TimeBase};
use regolith_formats::rundir::{self, replace_file};
use regolith_testbeds::observe::chains::{find_chains, ChainGrain, Chains, MAX_ANGLE_DEG};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Instant;

/// Why rendering failed.
#[derive(Debug, Clone, PartialEq)]
pub enum VizError {
    /// The input is not usable (not a run directory, no frames, a bad frame): exit 2.
    Input(String),
    /// Writing failed: exit 1.
    Runtime(String),
}

impl std::fmt::Display for VizError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VizError::Input(m) | VizError::Runtime(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for VizError {}

/// What to render.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// Draw every `stride`-th frame (1: all; the animation shows the drawn frames, chains.csv
    /// has every frame).
    pub stride: usize,
    /// Smallest force drawn in the direction pictures \[N\] (seed: 0.0003 N).
    pub direction_threshold: f64,
    /// Drawing width of the whole-bed pictures \[px\].
    pub bed_width: u32,
    /// Drawing width of the zoomed pictures \[px\].
    pub zoom_width: u32,
    /// Refuse a run directory without frames (else: plots only).
    pub require_frames: bool,
    /// Colour scale of the force pictures (default: one for the whole run).
    pub scale: Scale,
    /// Called with (frames done, frames in all) as each frame's pictures are finished, from
    /// any worker thread (the caller's progress line); `None`: nothing is reported.
    pub progress: Option<fn(usize, usize)>,
    /// The scenario kind of a name (`scenario = "..."` of a run's `scenario.toml`): which
    /// columns its `timeseries.csv` must have and what its time counts. The caller passes
    /// regolith-io's `scenario::kinds::run_kind`; the default knows no kind (only `t` is
    /// required and the time is simulated time).
    pub kind_of: fn(&str) -> Option<RunKind>,
}

/// A [`RenderOptions::kind_of`] that knows no kind.
pub fn no_kind(_: &str) -> Option<RunKind> {
    None
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            stride: 1,
            direction_threshold: 3e-4,
            bed_width: 1800,
            zoom_width: 1200,
            require_frames: true,
            scale: Scale::Run,
            progress: None,
            kind_of: no_kind,
        }
    }
}

/// What [`render_run`] wrote.
#[derive(Clone, Debug, Default)]
pub struct RenderReport {
    /// Frames found.
    pub frames: usize,
    /// Frames drawn.
    pub drawn: usize,
    /// Pictures and animations written (paths).
    pub files: Vec<PathBuf>,
    /// Mean time to read, analyse, draw and encode one frame's pictures \[s\].
    pub seconds_per_frame: f64,
    /// Grains in the first frame.
    pub grains: usize,
    /// Wall time of the whole rendering \[s\].
    pub seconds: f64,
}

/// Per-frame results gathered after the parallel pass.
struct FrameResult {
    number: usize,
    time: f64,
    drive_time: Option<f64>,
    grains: usize,
    chains: Chains,
    files: Vec<PathBuf>,
    gif: Option<(u16, u16, Vec<u8>)>,
    seconds: f64,
}

/// The frames of `dir` (`frames/NNNNNN.vtp`), sorted by number.
pub fn list_frames(dir: &Path) -> Vec<(usize, PathBuf)> {
    let mut v: Vec<(usize, PathBuf)> = std::fs::read_dir(dir.join(layout::FRAMES_DIR))
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .filter_map(|e| {
                    let p = e.path();
                    let name = p.file_name()?.to_str()?.to_string();
                    let num = name.strip_suffix(layout::VTP_ENDING)?;
                    if num.len() != 6 || !num.bytes().all(|b| b.is_ascii_digit()) {
                        return None;
                    }
                    Some((num.parse().ok()?, p))
                })
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The grains and contacts of chain detection from a frame.
pub fn frame_chains(f: &Frame) -> Chains {
    let n = f.grain_count();
    let grains: Vec<ChainGrain> = (0..n)
        .map(|k| ChainGrain {
            pos: [f.x[k], f.y[k]],
            stress: f.stress[k],
        })
        .collect();
    let contacts: Vec<(u32, u32)> = f.lines.iter().map(|l| (l[0], l[1])).collect();
    find_chains(&grains, &contacts, MAX_ANGLE_DEG)
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), VizError> {
    replace_file(path, bytes)
        .map_err(|e| VizError::Runtime(format!("cannot write {}: {e}", path.display())))
}

fn save(c: &Canvas, path: PathBuf, files: &mut Vec<PathBuf>) -> Result<(), VizError> {
    let png = c
        .png()
        .map_err(|e| VizError::Runtime(format!("cannot encode {}: {e}", path.display())))?;
    write(&path, &png)?;
    files.push(path);
    Ok(())
}

/// Checks that `dir` is a run directory.
fn check_run_dir(dir: &Path) -> Result<(), VizError> {
    if !dir.is_dir() {
        return Err(VizError::Input(format!(
            "{} is not a directory (expected a run directory written by `regolith run`)",
            dir.display()
        )));
    }
    let markers = layout::RUN_FILES;
    if !markers.iter().any(|m| dir.join(m).is_file()) {
        return Err(VizError::Input(format!(
            "{} is not a run directory: it has none of {}",
            dir.display(),
            markers.join(", ")
        )));
    }
    Ok(())
}

/// Renders the pictures of the run directory `dir`.
pub fn render_run(dir: &Path, opts: &RenderOptions) -> Result<RenderReport, VizError> {
    let start = Instant::now();
    check_run_dir(dir)?;
    let frames = list_frames(dir);
    if frames.is_empty() && opts.require_frames {
        let csv = std::fs::read_dir(dir.join(layout::FRAMES_DIR))
            .map(|rd| {
                rd.filter_map(|e| e.ok())
                    .filter(|e| e.path().extension().is_some_and(|x| x == "csv"))
                    // Contact tables are not grain frames.
                    .filter(|e| {
                        !e.file_name()
                            .to_string_lossy()
                            .ends_with(layout::CONTACTS_ENDING)
                    })
                    .count()
            })
            .unwrap_or(0);
        let hint = if csv > 0 {
            format!(" (it has {csv} csv frames, which lack the contact network)")
        } else {
            String::new()
        };
        return Err(VizError::Input(format!(
            "{} has no frames (frames/NNNNNN.vtp){hint}; run with output.frames > 0 and \
             \"vtp\" in output.frame_formats",
            dir.display()
        )));
    }
    // The time series is checked before any frame is drawn: a corrupt one fails fast.
    let series = read_series(dir, opts.kind_of)?;
    let mut report = RenderReport {
        frames: frames.len(),
        ..RenderReport::default()
    };
    // Everything is drawn into a hidden staging directory and moved into place at the end,
    // so that a failed render leaves no empty or partial forces/, plots/ or chains.csv.
    // Stages of dead renders are removed; this one is removed on an interrupt, too.
    rundir::remove_stale(dir, "render");
    let stage = dir.join(format!(".render.tmp-{}", std::process::id()));
    rundir::track_unfinished(&stage);
    let result = render_into(dir, &stage, &frames, series.as_ref(), opts, &mut report)
        .and_then(|()| publish(dir, &stage, &mut report.files));
    let _ = std::fs::remove_dir_all(&stage);
    rundir::forget_unfinished(&stage);
    result?;
    report.seconds = start.elapsed().as_secs_f64();
    Ok(report)
}

/// `timeseries.csv` of `dir`, when there is one, checked against the columns its scenario
/// kind writes (`scenario = "..."` in `scenario.toml`; only `t` when that is unknown).
fn read_series(
    dir: &Path,
    kind_of: fn(&str) -> Option<RunKind>,
) -> Result<Option<plot::Table>, VizError> {
    let path = dir.join("timeseries.csv");
    if !path.is_file() {
        return Ok(None);
    }
    let ts = plot::Table::read(&path).map_err(VizError::Input)?;
    match run_kind(dir, kind_of) {
        Some(k) => ts.require(&path, &k.columns, &format!("scenario = \"{}\"", k.name)),
        None => ts.require(&path, &["t"], "a run"),
    }
    .map_err(VizError::Input)?;
    Ok(Some(ts))
}

/// The scenario kind of the run directory `dir` (`scenario = "..."` in its `scenario.toml`),
/// as `kind_of` knows it.
fn run_kind(dir: &Path, kind_of: fn(&str) -> Option<RunKind>) -> Option<RunKind> {
    std::fs::read_to_string(dir.join("scenario.toml"))
        .ok()
        .and_then(|text| {
            text.lines()
                .find_map(|l| l.strip_prefix("scenario = "))
                .map(|v| v.split('#').next().unwrap_or(v).trim())
                .map(|v| v.trim_matches('"').to_string())
        })
        .and_then(|name| kind_of(&name))
}

/// Axis label of the time of `timeseries.csv` of a run whose kind's time is `time`: the kinds
/// with a drive phase count their series from its start, the others (and an unknown kind)
/// from the start of the simulation.
pub fn series_time_label(time: Option<TimeBase>) -> &'static str {
    match time {
        Some(TimeBase::Drive(label)) => label,
        _ => SIMULATED_TIME,
    }
}

/// Axis label of simulated time.
pub const SIMULATED_TIME: &str = "simulated time [s]";

fn mkdir(p: PathBuf) -> Result<PathBuf, VizError> {
    std::fs::create_dir_all(&p)
        .map_err(|e| VizError::Runtime(format!("cannot create {}: {e}", p.display())))?;
    Ok(p)
}

/// Draws the frames and plots of `dir` into `stage`.
fn render_into(
    dir: &Path,
    stage: &Path,
    frames: &[(usize, PathBuf)],
    series: Option<&plot::Table>,
    opts: &RenderOptions,
    report: &mut RenderReport,
) -> Result<(), VizError> {
    mkdir(stage.to_path_buf())?;
    if !frames.is_empty() {
        let forces = mkdir(stage.join("forces"))?;
        render_frames(stage, &forces, frames, opts, report)?;
    }
    let plots = mkdir(stage.join("plots"))?;
    // Chains of this render, else of an earlier one.
    let chains = [stage, dir]
        .iter()
        .map(|d| d.join("chains.csv"))
        .find(|p| p.is_file());
    let time = run_kind(dir, opts.kind_of).map(|k| k.time);
    render_plots(
        dir,
        time,
        series,
        chains.as_deref(),
        &plots,
        &mut report.files,
    )
}

/// Moves what `stage` holds (forces/, plots/, chains.csv) into `dir`, replacing earlier
/// renders, and renames the paths in `files` to match.
fn publish(dir: &Path, stage: &Path, files: &mut [PathBuf]) -> Result<(), VizError> {
    let fail = |p: &Path, e: std::io::Error| {
        VizError::Runtime(format!("cannot move {} into place: {e}", p.display()))
    };
    for name in ["forces", "plots", "chains.csv"] {
        let (from, to) = (stage.join(name), dir.join(name));
        if !from.exists() {
            continue;
        }
        if to.is_dir() {
            let old = stage.join(format!("{name}.old"));
            std::fs::rename(&to, &old).map_err(|e| fail(&to, e))?;
        }
        std::fs::rename(&from, &to).map_err(|e| fail(&to, e))?;
    }
    for f in files.iter_mut() {
        if let Ok(rel) = f.strip_prefix(stage) {
            *f = dir.join(rel);
        }
    }
    Ok(())
}

/// Draws the frames into `forces` and writes `chains.csv` into `out`.
fn render_frames(
    out: &Path,
    forces: &Path,
    frames: &[(usize, PathBuf)],
    opts: &RenderOptions,
    report: &mut RenderReport,
) -> Result<(), VizError> {
    let stride = opts.stride.max(1);
    let chosen: Vec<&(usize, PathBuf)> = frames.iter().step_by(stride).collect();
    let drawn: std::collections::HashSet<usize> = chosen.iter().map(|(n, _)| *n).collect();
    // One bed window for all frames (the first and last frames' extent), so the pictures and
    // the animation do not jump.
    let first = read_frame(&chosen[0].1).map_err(VizError::Input)?;
    let last_path = &chosen[chosen.len() - 1].1;
    let last = read_frame(last_path).map_err(VizError::Input)?;
    let (a, b) = (pictures::bed_bounds(&first), pictures::bed_bounds(&last));
    let bed = [
        a[0].min(b[0]),
        a[1].max(b[1]),
        a[2].min(b[2]),
        a[3].max(b[3]),
    ];
    report.grains = first.grain_count();
    drop((first, last));
    let run = match opts.scale {
        Scale::Run => run_maxima(frames)?,
        _ => Maxima::default(),
    };
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<Result<FrameResult, VizError>> = frames
        .par_iter()
        .map(|(number, path)| {
            let draw = drawn.contains(number);
            let r = render_one(*number, path, forces, bed, opts, run, draw);
            if let Some(report) = opts.progress {
                report(done.fetch_add(1, Ordering::Relaxed) + 1, frames.len());
            }
            r
        })
        .collect();
    let mut rows = Vec::new();
    let mut gif_frames = Vec::new();
    let mut seconds = 0.0;
    for r in results {
        let r = r?;
        if !r.files.is_empty() {
            report.drawn += 1;
            seconds += r.seconds;
        }
        report.files.extend(r.files);
        if let Some(g) = r.gif {
            gif_frames.push(g);
        }
        rows.push((r.number, r.time, r.drive_time, r.grains, r.chains));
    }
    report.seconds_per_frame = seconds / report.drawn.max(1) as f64;
    // chains.csv: simulated time first, as before; the drive time last, a column added later.
    let times: Vec<(f64, Option<f64>)> = rows.iter().map(|r| (r.1, r.2)).collect();
    let drive = drive_times(&times);
    let header = regolith_testbeds::schema::names(regolith_testbeds::observe::chains::SCHEMA);
    let mut csv = header.join(",") + "\n";
    for ((number, t, _, grains, c), td) in rows.iter().zip(drive) {
        csv.push_str(&format!(
            "{number},{t},{grains},{},{},{},{},{td}\n",
            c.count(),
            c.mean_length(),
            c.max_length(),
            c.fraction_in_chains()
        ));
    }
    let cp = out.join("chains.csv");
    write(&cp, csv.as_bytes())?;
    report.files.push(cp);
    // Animations.
    if !gif_frames.is_empty() {
        let gp = forces.join("forces.gif");
        write(&gp, &encode_gif(&gif_frames)?)?;
        report.files.push(gp);
        if let Some(mp4) = encode_mp4(forces) {
            report.files.push(mp4);
        }
    }
    Ok(())
}

/// The run's colour scale: the largest forces over every frame (read in parallel), except
/// for the sum of contact-force magnitudes, which takes the [`pictures::RUN_QUANTILE`] of the
/// grains of every frame: one impact (a few grains of one frame) would otherwise leave every
/// other frame dark.
fn run_maxima(frames: &[(usize, PathBuf)]) -> Result<Maxima, VizError> {
    let per: Vec<(Maxima, Vec<f32>)> = frames
        .par_iter()
        .map(|(_, p)| {
            let f = read_frame(p)?;
            let n = f.grain_count();
            let sums = f.contact_sum[..n].iter().map(|&v| v as f32).collect();
            Ok((Maxima::of(&f), sums))
        })
        .collect::<Result<_, String>>()
        .map_err(VizError::Input)?;
    let mut max = per.iter().fold(Maxima::default(), |a, (b, _)| a.max(*b));
    let mut all: Vec<f32> = per.into_iter().flat_map(|(_, v)| v).collect();
    let q = pictures::quantile(&mut all, pictures::RUN_QUANTILE);
    if q > 0.0 {
        max.sum = q;
    }
    Ok(max)
}

/// The drive time of each frame (simulated time, drive time read from the frame): the frame's
/// own where it is finite, else the simulated time minus the drive's start (negative in the
/// settle phase), the start taken from the first frame that knows it; NaN when none does
/// (frames written before `DRIVE_TIME` existed, or a run that never reached its drive).
pub fn drive_times(frames: &[(f64, Option<f64>)]) -> Vec<f64> {
    let start = frames.iter().find_map(|&(t, d)| match d {
        Some(d) if d.is_finite() => Some(t - d),
        _ => None,
    });
    frames
        .iter()
        .map(|&(t, d)| match (d, start) {
            (Some(d), _) if d.is_finite() => d,
            (_, Some(s)) => t - s,
            _ => f64::NAN,
        })
        .collect()
}

fn render_one(
    number: usize,
    path: &Path,
    forces: &Path,
    bed: [f64; 4],
    opts: &RenderOptions,
    run: Maxima,
    draw: bool,
) -> Result<FrameResult, VizError> {
    let t0 = Instant::now();
    let f = read_frame(path).map_err(VizError::Input)?;
    let chains = frame_chains(&f);
    let mut files = Vec::new();
    if !draw {
        return Ok(FrameResult {
            number,
            time: f.time,
            drive_time: f.drive_time,
            grains: f.grain_count(),
            chains,
            files,
            gif: None,
            seconds: t0.elapsed().as_secs_f64(),
        });
    }
    let name = |what: &str| forces.join(format!("{what}_{number:06}.png"));
    let norm = Norm::of(opts.scale, &f, run);
    let bed_pic = pictures::force_distribution(&f, bed, opts.bed_width, "Bed", &norm);
    let gif = Some(gif_frame(&bed_pic));
    save(&bed_pic, name("bed"), &mut files)?;
    drop(bed_pic);
    // The zoom window, cut to the bed (a window below the floor shows nothing).
    let zoom = pictures::zoom_bounds(&f).map(|z| {
        let cut = [z[0].max(bed[0]), z[1].min(bed[1]), z[2].max(bed[2]), z[3]];
        if cut[1] - cut[0] > 0.2 * (z[1] - z[0]) && cut[3] - cut[2] > 0.2 * (z[3] - z[2]) {
            cut
        } else {
            z
        }
    });
    let near = zoom.unwrap_or(bed);
    let near_width = if zoom.is_some() {
        opts.zoom_width
    } else {
        opts.bed_width
    };
    if zoom.is_some() {
        let c = pictures::force_distribution(&f, near, near_width, "Appendage", &norm);
        save(&c, name("zoom"), &mut files)?;
    }
    for (kind, what) in [
        (ForceKind::Total, "total_directions"),
        (ForceKind::Contact, "contact_directions"),
    ] {
        let threshold = opts.direction_threshold;
        let c = pictures::force_directions(&f, near, near_width, kind, threshold, &norm);
        save(&c, name(what), &mut files)?;
    }
    let c = pictures::contact_network(&f, near, near_width, &norm);
    save(&c, name("network"), &mut files)?;
    let c = pictures::force_chains(&f, &chains, bed, opts.bed_width);
    save(&c, name("chains"), &mut files)?;
    Ok(FrameResult {
        number,
        time: f.time,
        drive_time: f.drive_time,
        grains: f.grain_count(),
        chains,
        files,
        gif,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// A GIF frame of a picture: halved when wider than 1000 px, colours on a 6 x 7 x 6 cube.
fn gif_frame(c: &Canvas) -> (u16, u16, Vec<u8>) {
    let (w, h) = (c.width() as usize, c.height() as usize);
    let k = if w > 1000 { 2 } else { 1 };
    let (gw, gh) = ((w / k).min(65535), (h / k).min(65535));
    let data = c.pixmap.data();
    let mut out = Vec::with_capacity(gw * gh);
    for y in 0..gh {
        for x in 0..gw {
            let mut s = [0u32; 3];
            for dy in 0..k {
                for dx in 0..k {
                    let i = 4 * ((y * k + dy) * w + x * k + dx);
                    for ch in 0..3 {
                        s[ch] += data[i + ch] as u32;
                    }
                }
            }
            let n = (k * k) as u32;
            let q = |v: u32, levels: u32| (v * (levels - 1) + 255 * n / 2) / (255 * n);
            out.push((q(s[0], 6) * 42 + q(s[1], 7) * 6 + q(s[2], 6)) as u8);
        }
    }
    (gw as u16, gh as u16, out)
}

fn gif_palette() -> Vec<u8> {
    let mut p = Vec::with_capacity(256 * 3);
    for r in 0..6u32 {
        for g in 0..7u32 {
            for b in 0..6u32 {
                p.extend_from_slice(&[(r * 51) as u8, (g * 255 / 6) as u8, (b * 51) as u8]);
            }
        }
    }
    p.resize(256 * 3, 0);
    p
}

fn encode_gif(frames: &[(u16, u16, Vec<u8>)]) -> Result<Vec<u8>, VizError> {
    let (w, h) = (frames[0].0, frames[0].1);
    let mut out = Vec::new();
    let err = |e: gif::EncodingError| VizError::Runtime(format!("cannot encode the GIF: {e}"));
    {
        let mut enc = gif::Encoder::new(&mut out, w, h, &gif_palette()).map_err(err)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(err)?;
        for (fw, fh, px) in frames {
            if (*fw, *fh) != (w, h) {
                continue;
            }
            let mut fr = gif::Frame::from_indexed_pixels(w, h, px.clone(), None);
            fr.delay = 10;
            enc.write_frame(&fr).map_err(err)?;
        }
    }
    Ok(out)
}

/// `forces/forces.mp4` from the bed pictures when `ffmpeg` runs; `None` otherwise.
fn encode_mp4(forces: &Path) -> Option<PathBuf> {
    let out = forces.join("forces.mp4");
    let status = std::process::Command::new("ffmpeg")
        .args([
            "-y",
            "-loglevel",
            "error",
            "-framerate",
            "10",
            "-pattern_type",
            "glob",
            "-i",
        ])
        .arg(forces.join("bed_*.png"))
        .args([
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white",
            "-pix_fmt",
            "yuv420p",
        ])
        .arg(&out)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .ok()?;
    status.success().then_some(out)
}

/// The time-series figures of `dir` (its checked `series`, the force `chains`; `time`: what
/// its kind's time counts) into `plots`.
fn render_plots(
    dir: &Path,
    time: Option<TimeBase>,
    series: Option<&plot::Table>,
    chains: Option<&Path>,
    plots: &Path,
    files: &mut Vec<PathBuf>,
) -> Result<(), VizError> {
    if let Some(ts) = series {
        let xlabel = series_time_label(time);
        let fp = dir.join("timeseries_filtered.csv");
        let filtered = if fp.is_file() {
            Some(plot::Table::read(&fp).map_err(VizError::Input)?)
        } else {
            None
        };
        let t = ts.column("t").unwrap_or_default();
        let ft = filtered.as_ref().and_then(|f| f.column("t"));
        let data = |col: &str| -> Option<plot::PanelData> {
            Some(plot::PanelData {
                ylabel: plot::label_of(col),
                t: t.clone(),
                raw: ts.column(col)?,
                filtered: match (&ft, filtered.as_ref().and_then(|f| f.column(col))) {
                    (Some(ft), Some(fy)) => Some((ft.clone(), fy)),
                    _ => None,
                },
            })
        };
        let figures: [(&str, &str, &[&str]); 2] = [
            (
                "wheel_timeseries",
                "Wheel on the granular bed (seed Figures 3.7, 3.12-3.16)",
                &[
                    "sinkage",
                    "gross_traction",
                    "slip",
                    "drawbar_pull",
                    "max_contact_force",
                    "high_force_grains",
                ],
            ),
            (
                "pendulum_timeseries",
                "Pendulum in the granular bed (seed Figures 4.22-4.23)",
                &[
                    "torque",
                    "high_force_grains",
                    "max_contact_force",
                    "angle",
                    "reaction_fx",
                    "reaction_fy",
                ],
            ),
        ];
        for (file, title, cols) in figures {
            // A figure is drawn when its kind's first column is there.
            if !ts.columns.iter().any(|c| c == cols[0]) {
                continue;
            }
            let panels: Vec<plot::PanelData> = cols.iter().filter_map(|c| data(c)).collect();
            let c = plot::figure(title, &panels, xlabel, 2, 1000, 460);
            save(&c, plots.join(format!("{file}.png")), files)?;
        }
        for col in ts.columns.iter().filter(|c| c.as_str() != "t") {
            if let Some(p) = data(col) {
                let c = plot::figure(&plot::label_of(col), &[p], xlabel, 1, 1400, 620);
                save(&c, plots.join(format!("{col}.png")), files)?;
            }
        }
    }
    if let Some(chains_path) = chains {
        let ch = plot::Table::read(chains_path).map_err(VizError::Input)?;
        let (t, xlabel) = chain_time(&ch, time);
        let panels: Vec<plot::PanelData> =
            ["chains", "fraction_in_chains", "mean_length", "max_length"]
                .iter()
                .filter_map(|c| {
                    Some(plot::PanelData {
                        ylabel: plot::label_of(c),
                        t: t.clone(),
                        raw: ch.column(c)?,
                        filtered: None,
                    })
                })
                .collect();
        let c = plot::figure(
            "Force chains per frame (Peters et al. 2005)",
            &panels,
            xlabel,
            2,
            1000,
            460,
        );
        save(&c, plots.join("chains.png"), files)?;
    }
    Ok(())
}

/// The time axis of the chain plots and its label: the drive time (`t_drive`, negative in the
/// settle phase) for kinds with a drive phase, so that they line up with the time series;
/// else, or in a `chains.csv` without drive times, the simulated time.
pub fn chain_time(ch: &plot::Table, time: Option<TimeBase>) -> (Vec<f64>, &'static str) {
    let driven = matches!(time, Some(TimeBase::Drive(_)));
    match ch.column("t_drive") {
        Some(td) if driven && td.iter().any(|v| v.is_finite()) => (td, series_time_label(time)),
        _ => (ch.column("t").unwrap_or_default(), SIMULATED_TIME),
    }
}
