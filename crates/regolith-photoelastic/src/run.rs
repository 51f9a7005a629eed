//! `regolith photoelastic render`: the photoelastic pictures of a run directory's frames,
//! `photoelastic/NNNNNN.png` with the ground truth `NNNNNN.json` beside each and the
//! animation `photoelastic/animation.gif`. Everything is written into a staging folder that
//! replaces `photoelastic/` only once complete, so an interrupted render leaves nothing
//! half-written.

use crate::images::{gif_bytes, gif_frame, png_bytes};
use crate::render::{render, Camera, Colour, Optics, View};
use crate::scene::{read_contacts, truth_disks, ContactWidth, FrameScene, Truth, ANGLES};
use crate::stress::Field;
use crate::PhotoError;
use regolith_formats::layout;
use regolith_formats::photoelastic::{self as keys, PhotoelasticSection};
use regolith_formats::rundir::replace_file;
use regolith_formats::rundir::RunDir;
use regolith_viz::frame::read_frame;
use regolith_viz::pictures::{bed_bounds, zoom_bounds};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Largest picture rendered \[px\], so that a scale typed wrong does not fill the disk.
pub const MAX_PIXELS: f64 = 1.2e8;

/// Everything a render needs, resolved from a `[photoelastic]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Polariscope and material.
    pub optics: Optics,
    /// Camera.
    pub camera: Camera,
    /// Pixels per metre, or `None` for `px_per_radius` pixels per mean grain radius.
    pub px_per_m: Option<f64>,
    /// Pixels per mean grain radius.
    pub px_per_radius: f64,
    /// Point or spread loads.
    pub contact_width: ContactWidth,
    /// What the pictures show.
    pub view: keys::View,
}

impl Settings {
    /// The settings of a checked `[photoelastic]` table.
    pub fn of_section(s: &PhotoelasticSection) -> Result<Settings, PhotoError> {
        let errs = s.check();
        if let Some(e) = errs.first() {
            return Err(PhotoError::Input(e.to_string()));
        }
        let keyword = |what: &str, v: &str| {
            PhotoError::Input(format!("photoelastic.{what}: `{v}` is not known"))
        };
        Ok(Settings {
            optics: Optics {
                fsigma: s.fsigma_rgb(),
                field: Field::from_name(&s.field).ok_or_else(|| keyword("field", &s.field))?,
                colour: Colour::from_name(&s.colour).ok_or_else(|| keyword("colour", &s.colour))?,
            },
            camera: Camera {
                supersample: s.supersample,
                blur_px: s.blur,
                vignetting: s.vignetting,
                noise: s.noise,
                seed: s.seed,
                light: s.light,
                background: s.background,
            },
            px_per_m: s.px_per_m,
            px_per_radius: s.px_per_radius,
            contact_width: ContactWidth::from_name(&s.contact_width)
                .ok_or_else(|| keyword("contact_width", &s.contact_width))?,
            view: s
                .view_choice()
                .map_err(|m| PhotoError::Input(format!("photoelastic.view {m}")))?,
        })
    }
}

/// What a render wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderReport {
    /// Frames rendered.
    pub frames: usize,
    /// Picture size \[px\].
    pub width: u32,
    /// Picture size \[px\].
    pub height: u32,
    /// Pixels per metre used.
    pub px_per_m: f64,
    /// Files written (final paths).
    pub files: Vec<PathBuf>,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// A frame of a run directory: its number, `.vtp` and contact table.
#[derive(Clone, Debug, PartialEq)]
pub struct RunFrame {
    /// Frame number.
    pub number: usize,
    /// `frames/NNNNNN.vtp`.
    pub vtp: PathBuf,
    /// `frames/NNNNNN_contacts.csv`.
    pub contacts: PathBuf,
}

/// The frames of `dir` that have both a `.vtp` frame and a contact table.
pub fn run_frames(dir: &Path) -> Result<Vec<RunFrame>, PhotoError> {
    let markers = ["scenario.toml", "summary.json"];
    if !dir.is_dir() || !markers.iter().any(|m| dir.join(m).is_file()) {
        return Err(PhotoError::Input(format!(
            "{} is not a run directory (no scenario.toml or summary.json)",
            dir.display()
        )));
    }
    let vtp = regolith_viz::list_frames(dir);
    if vtp.is_empty() {
        return Err(PhotoError::Input(format!(
            "{} has no frames/NNNNNN.vtp: run with output.frames > 0 and \"vtp\" in \
             output.frame_formats",
            dir.display()
        )));
    }
    let frames: Vec<RunFrame> = vtp
        .into_iter()
        .filter_map(|(number, vtp)| {
            let contacts = dir
                .join(layout::FRAMES_DIR)
                .join(layout::frame_file(number, layout::CONTACTS_ENDING));
            contacts.is_file().then_some(RunFrame {
                number,
                vtp,
                contacts,
            })
        })
        .collect();
    if frames.is_empty() {
        return Err(PhotoError::Input(format!(
            "{} has frames but no contact tables (frames/NNNNNN_contacts.csv): run with \
             \"contacts\" in output.frame_formats",
            dir.display()
        )));
    }
    Ok(frames)
}

/// Parses `--frames`: `all`, `last`, or numbers and ranges (`0,4,10-12`), checked against
/// the frames there are.
pub fn select_frames(spec: &str, frames: &[RunFrame]) -> Result<Vec<RunFrame>, PhotoError> {
    let spec = spec.trim();
    if spec == "all" {
        return Ok(frames.to_vec());
    }
    if spec == "last" {
        return Ok(frames.last().into_iter().cloned().collect());
    }
    let numbers: Vec<usize> = frames.iter().map(|f| f.number).collect();
    let bad = |m: String| {
        PhotoError::Input(format!(
            "--frames {spec}: {m}; the run has frames {}..{} with contacts (or use all, last)",
            numbers[0],
            numbers[numbers.len() - 1]
        ))
    };
    let mut out = Vec::new();
    for part in spec.split(',') {
        let part = part.trim();
        let (a, b) = part.split_once('-').unwrap_or((part, part));
        let (Ok(a), Ok(b)) = (a.trim().parse::<usize>(), b.trim().parse::<usize>()) else {
            return Err(bad(format!("`{part}` is not a frame number or range")));
        };
        if b < a {
            return Err(bad(format!("the range `{part}` is inverted")));
        }
        for n in a..=b {
            match frames.iter().find(|f| f.number == n) {
                Some(f) if !out.contains(f) => out.push(f.clone()),
                Some(_) => {}
                None => return Err(bad(format!("frame {n} has no .vtp and contact table"))),
            }
        }
    }
    Ok(out)
}

/// Renders `frames` of the run directory `dir` into `out` (`dir/photoelastic/` by default),
/// through a staging directory of this process that replaces `out` whole once complete;
/// `progress` hears (done, total) after each frame. Scale and bounds come from `reference`, the run's first
/// frame ([`run_frames`]), so that a frame gives the same picture whichever frames are
/// rendered with it.
pub fn render_run(
    out: &Path,
    reference: &RunFrame,
    frames: &[RunFrame],
    settings: &Settings,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<RenderReport, PhotoError> {
    let start = Instant::now();
    if frames.is_empty() {
        return Err(PhotoError::Input("no frames selected".into()));
    }
    let frame0 = read_frame(&reference.vtp).map_err(PhotoError::Input)?;
    let n0 = frame0.grain_count();
    if n0 == 0 {
        return Err(PhotoError::Input(format!(
            "{}: the frame has no grains",
            reference.vtp.display()
        )));
    }
    let mean_r = frame0.radius[..n0].iter().sum::<f64>() / n0 as f64;
    let px_per_m = settings.px_per_m.unwrap_or(settings.px_per_radius / mean_r);
    let bounds0 = bounds_of(&frame0, settings.view, &reference.vtp)?;
    let size = [bounds0[1] - bounds0[0], bounds0[3] - bounds0[2]];
    let pixels = size[0] * size[1] * px_per_m * px_per_m;
    if pixels > MAX_PIXELS {
        return Err(PhotoError::Input(format!(
            "photoelastic.px_per_m = {px_per_m:.4e} makes pictures of {pixels:.3e} px (more \
             than {MAX_PIXELS:.1e}): lower px_per_m or px_per_radius, or choose a smaller view"
        )));
    }
    let staging = RunDir::create(out).map_err(|e| runtime(out, e))?;
    let stage = staging.path().to_path_buf();
    let mut written = Vec::new();
    let mut gif = Vec::new();
    let size_px = {
        let v = View::of_bounds(bounds0, px_per_m);
        (v.width, v.height)
    };
    for (k, f) in frames.iter().enumerate() {
        let frame = if f.number == reference.number {
            frame0.clone()
        } else {
            read_frame(&f.vtp).map_err(PhotoError::Input)?
        };
        let contacts = read_contacts(&f.contacts)?;
        let wall_half = 2.0 / px_per_m;
        let fs = FrameScene::of_frame(&frame, &contacts, settings.contact_width, wall_half)
            .map_err(|m| PhotoError::Input(format!("{}: {m}", f.contacts.display())))?;
        // Every picture of a run has the first one's size; a zoom follows the appendage.
        let b = match settings.view {
            keys::View::Zoom => {
                let c = bounds_of(&frame, settings.view, &f.vtp)?;
                let mid = [0.5 * (c[0] + c[1]), 0.5 * (c[2] + c[3])];
                [
                    mid[0] - 0.5 * size[0],
                    mid[0] + 0.5 * size[0],
                    mid[1] - 0.5 * size[1],
                    mid[1] + 0.5 * size[1],
                ]
            }
            _ => bounds0,
        };
        let view = View {
            width: size_px.0,
            height: size_px.1,
            ..View::of_bounds(b, px_per_m)
        };
        let mut camera = settings.camera;
        // A different noise pattern in each frame, as a camera would record.
        camera.seed = camera.seed.wrapping_add(f.number as u64);
        let pic = render(&fs.to_scene(), &view, &settings.optics, &camera);
        let truth = Truth {
            frame: f.number,
            time: fs.time,
            px_per_m,
            top_left: view.top_left,
            width: view.width,
            height: view.height,
            fsigma: settings.optics.fsigma,
            field: settings.optics.field.name().into(),
            colour: settings.optics.colour.name().into(),
            angles: ANGLES,
            disks: truth_disks(&fs, &view),
        };
        let png = stage.join(format!("{:06}.png", f.number));
        write(&png, &png_bytes(&pic)?)?;
        let json = stage.join(format!("{:06}.json", f.number));
        let text = serde_json::to_string_pretty(&truth)
            .map_err(|e| PhotoError::Runtime(format!("cannot write {}: {e}", json.display())))?;
        write(&json, text.as_bytes())?;
        written.push(png);
        written.push(json);
        gif.push(gif_frame(&pic));
        progress(k + 1, frames.len());
    }
    let anim = stage.join("animation.gif");
    write(&anim, &gif_bytes(&gif, 10)?)?;
    written.push(anim);
    staging.commit().map_err(|e| runtime(out, e))?;
    let files = written
        .iter()
        .map(|p| out.join(p.file_name().expect("a file name")))
        .collect();
    Ok(RenderReport {
        frames: frames.len(),
        width: size_px.0,
        height: size_px.1,
        px_per_m,
        files,
        seconds: start.elapsed().as_secs_f64(),
    })
}

fn bounds_of(
    frame: &regolith_viz::frame::Frame,
    view: keys::View,
    path: &Path,
) -> Result<[f64; 4], PhotoError> {
    match view {
        keys::View::Bed => Ok(bed_bounds(frame)),
        keys::View::Window(b) => Ok(b),
        keys::View::Zoom => zoom_bounds(frame).ok_or_else(|| {
            PhotoError::Input(format!(
                "photoelastic.view = \"zoom\": {} has no appendage to zoom on (use \"bed\" or \
                 a window)",
                path.display()
            ))
        }),
    }
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), PhotoError> {
    replace_file(path, bytes).map_err(|e| runtime(path, e))
}

fn runtime(path: &Path, e: std::io::Error) -> PhotoError {
    PhotoError::Runtime(format!("cannot write {}: {e}", path.display()))
}
