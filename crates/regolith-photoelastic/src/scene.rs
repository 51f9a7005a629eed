//! A run's frame as the camera sees it: the grains of the `.vtp` frame as photoelastic disks
//! loaded by the contacts of its contact table (`frames/NNNNNN_contacts.csv`: grain-grain,
//! grain-wall and grain-body), the circles of walls and bodies and the analytic walls as
//! opaque silhouettes; and the ground truth of each picture (`NNNNNN.json`).

use crate::render::{Disk, Scene, View};
use crate::stress::{spread, RimContact};
use crate::PhotoError;
use regolith_formats::{Options, Table, Values};
use regolith_viz::frame::Frame;
use serde::Serialize;
use std::path::Path;

/// One row of a contact table.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRow {
    /// `grain_grain`, `grain_wall`, `grain_body` or `body_wall`.
    pub kind: String,
    /// First side: a grain id.
    pub i: String,
    /// Second side: a grain id, `wall:K` or `body:NAME`.
    pub j: String,
    /// Contact point \[m\].
    pub point: [f64; 2],
    /// Force on `i` \[N\].
    pub force: [f64; 2],
    /// Overlap \[m\].
    pub overlap: f64,
}

/// Reads a contact table (`regolith_io::output::contacts`).
pub fn read_contacts(path: &Path) -> Result<Vec<ContactRow>, PhotoError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| PhotoError::Input(format!("cannot read {}: {e}", path.display())))?;
    parse_contacts(&text).map_err(|m| PhotoError::Input(format!("{}: {m}", path.display())))
}

/// Parses the text of a contact table (regolith-formats' reader: `body:` names with commas
/// come quoted).
pub fn parse_contacts(text: &str) -> Result<Vec<ContactRow>, String> {
    let t = Table::parse("", text, Options::HEADER)?;
    if t.header_line.is_none() {
        return Err("empty file (no header)".into());
    }
    let col = |name: &str| {
        t.position(name)
            .ok_or_else(|| format!("no column `{name}` (not a regolith contact table)"))
    };
    let [kind, i, j, x, y, fx, fy, overlap] =
        ["kind", "i", "j", "x", "y", "fx", "fy", "overlap"].map(col);
    let (kind, i, j, x, y, fx, fy, overlap) = (kind?, i?, j?, x?, y?, fx?, fy?, overlap?);
    t.check_width()
        .map_err(|e| format!("{e} (truncated file?)"))?;
    t.rows
        .iter()
        .map(|row| {
            let num = |k: usize| t.number(row, k, Values::Finite);
            Ok(ContactRow {
                kind: row.fields[kind].clone(),
                i: row.fields[i].clone(),
                j: row.fields[j].clone(),
                point: [num(x)?, num(y)?],
                force: [num(fx)?, num(fy)?],
                overlap: num(overlap)?,
            })
        })
        .collect()
}

/// How a contact's load is spread over the rim.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactWidth {
    /// A point load (PEGS's model).
    Point,
    /// Spread over the chord of the DEM overlap: half-width `sqrt(2 delta R_eff)` (the chord of
    /// two overlapping circles, to first order in the overlap), elliptical (Hertz) weights.
    Overlap,
}

impl ContactWidth {
    /// Keywords (`photoelastic.contact_width`), in the order messages list them.
    pub const NAMES: [&'static str; 2] = regolith_formats::photoelastic::CONTACT_WIDTH_NAMES;

    /// By keyword.
    pub fn from_name(s: &str) -> Option<ContactWidth> {
        match s {
            "point" => Some(ContactWidth::Point),
            "overlap" => Some(ContactWidth::Overlap),
            _ => None,
        }
    }
}

/// Sub-loads of a spread contact.
const SPREAD_PIECES: usize = 8;

/// A contact of one disk: where, how strong, and with what.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TruthContact {
    /// The other side: a grain id, `wall:K` or `body:NAME`.
    pub partner: String,
    /// Angle of the contact point on the rim, counter-clockwise from +x, y up \[rad\].
    pub beta: f64,
    /// Force magnitude \[N\].
    pub force: f64,
    /// Angle of the force from the inward normal, counter-clockwise \[rad\].
    pub alpha: f64,
    /// Normal part, compression positive \[N\].
    pub normal_force: f64,
    /// Tangential part \[N\].
    pub tangential_force: f64,
}

/// One disk of a frame with its contacts.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameDisk {
    /// Grain id (the `id` of the frame tables).
    pub id: usize,
    /// The disk as rendered.
    pub disk: Disk,
    /// Its contacts.
    pub contacts: Vec<TruthContact>,
}

/// A frame's scene with what each disk carries.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameScene {
    /// Simulated time of the frame \[s\].
    pub time: f64,
    /// The disks, in grain-id order.
    pub disks: Vec<FrameDisk>,
    /// Walls and bodies.
    pub scene: Scene,
}

impl FrameScene {
    /// The scene of a `.vtp` frame and its contact table. Analytic walls are drawn as strips
    /// `wall_half_px / px_per_m` thick on each side.
    pub fn of_frame(
        frame: &Frame,
        contacts: &[ContactRow],
        width: ContactWidth,
        wall_half_thickness: f64,
    ) -> Result<FrameScene, String> {
        let n = frame.grain_count();
        let mut disks: Vec<FrameDisk> = (0..n)
            .map(|k| FrameDisk {
                id: k,
                disk: Disk {
                    centre: [frame.x[k], frame.y[k]],
                    radius: frame.radius[k],
                    loads: Vec::new(),
                },
                contacts: Vec::new(),
            })
            .collect();
        let grain = |s: &str| -> Result<Option<usize>, String> {
            if s.contains(':') {
                return Ok(None);
            }
            let id: usize = s.parse().map_err(|_| {
                format!("contact side `{s}` is not a grain id, wall:K or body:NAME")
            })?;
            if id >= n {
                return Err(format!(
                    "contact names grain {id}, but the frame has {n} grains (table and frame \
                     of different runs?)"
                ));
            }
            Ok(Some(id))
        };
        for c in contacts {
            if c.kind == "body_wall" {
                continue;
            }
            let Some(i) = grain(&c.i)? else {
                continue;
            };
            let other = grain(&c.j)?;
            let r_eff = match other {
                Some(j) => {
                    let (a, b) = (frame.radius[i], frame.radius[j]);
                    a * b / (a + b)
                }
                None => frame.radius[i],
            };
            let half = match width {
                ContactWidth::Point => 0.0,
                ContactWidth::Overlap => (2.0 * c.overlap.max(0.0) * r_eff).sqrt(),
            };
            let mut add = |k: usize, force: [f64; 2], partner: String| {
                let d = &mut disks[k];
                let towards = [c.point[0] - d.disk.centre[0], c.point[1] - d.disk.centre[1]];
                let rim = RimContact::of_force(towards, force);
                let load = rim.load(d.disk.centre, d.disk.radius);
                d.disk.loads.extend(spread(
                    load,
                    d.disk.centre,
                    d.disk.radius,
                    half,
                    SPREAD_PIECES,
                ));
                d.contacts.push(TruthContact {
                    partner,
                    beta: rim.beta,
                    force: rim.force,
                    alpha: rim.alpha,
                    normal_force: rim.normal(),
                    tangential_force: rim.tangential(),
                });
            };
            add(i, c.force, c.j.clone());
            if let Some(j) = other {
                add(j, [-c.force[0], -c.force[1]], c.i.clone());
            }
        }
        let mut scene = Scene::default();
        for k in n..frame.len() {
            // Circles of rigid bodies (class 2) are grouped by body, so that a body is filled;
            // wall circles (class 1) are drawn as they are.
            if frame.class[k] == 2 {
                if let Ok(b) = usize::try_from(frame.body[k]) {
                    if scene.bodies.len() <= b {
                        scene.bodies.resize(b + 1, Vec::new());
                    }
                    scene.bodies[b].push(scene.opaque_circles.len());
                }
            }
            scene
                .opaque_circles
                .push(([frame.x[k], frame.y[k]], frame.radius[k]));
        }
        for w in &frame.walls {
            scene
                .opaque_strips
                .push(([w[0], w[1]], [w[2], w[3]], wall_half_thickness));
        }
        Ok(FrameScene {
            time: frame.time,
            disks,
            scene,
        })
    }

    /// The whole scene to render (disks moved in).
    pub fn to_scene(&self) -> Scene {
        let mut s = self.scene.clone();
        s.disks = self.disks.iter().map(|d| d.disk.clone()).collect();
        s
    }
}

/// Ground truth of one disk in a picture.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TruthDisk {
    /// Grain id.
    pub id: usize,
    /// Centre, column \[px\] (continuous; pixel k spans k .. k + 1).
    pub x_px: f64,
    /// Centre, row \[px\] (down).
    pub y_px: f64,
    /// Radius \[px\].
    pub r_px: f64,
    /// Centre x \[m\].
    pub x: f64,
    /// Centre y \[m\].
    pub y: f64,
    /// Radius \[m\].
    pub r: f64,
    /// Whether the picture's border cuts the disk.
    pub edge: bool,
    /// Sum of its contact-force magnitudes \[N\].
    pub force_sum: f64,
    /// Its contacts.
    pub contacts: Vec<TruthContact>,
}

/// Ground truth of one picture (`NNNNNN.json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Truth {
    /// Frame number.
    pub frame: usize,
    /// Simulated time \[s\].
    pub time: f64,
    /// Pixels per metre.
    pub px_per_m: f64,
    /// Physical position of the top-left corner of pixel (0, 0) \[m\].
    pub top_left: [f64; 2],
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// Fringe value of each channel (red, green, blue) [N/m per fringe].
    pub fsigma: [f64; 3],
    /// `dark` or `bright`.
    pub field: String,
    /// `red_green`, `mono` or `white`.
    pub colour: String,
    /// How angles are measured.
    pub angles: &'static str,
    /// The disks in the picture.
    pub disks: Vec<TruthDisk>,
}

/// What [`Truth`] says about angles.
pub const ANGLES: &str = "beta and alpha in radians, counter-clockwise in the physical frame \
    (x right, y up); in pixel coordinates (row down) the angles change sign";

/// The disks of `fs` that `view` shows, as ground truth.
pub fn truth_disks(fs: &FrameScene, view: &View) -> Vec<TruthDisk> {
    let (w, h) = (view.width as f64, view.height as f64);
    fs.disks
        .iter()
        .filter_map(|d| {
            let c = view.to_px(d.disk.centre);
            let r = d.disk.radius * view.px_per_m;
            let visible = c[0] + r > 0.0 && c[0] - r < w && c[1] + r > 0.0 && c[1] - r < h;
            visible.then(|| TruthDisk {
                id: d.id,
                x_px: c[0],
                y_px: c[1],
                r_px: r,
                x: d.disk.centre[0],
                y: d.disk.centre[1],
                r: d.disk.radius,
                edge: c[0] - r < 0.0 || c[0] + r > w || c[1] - r < 0.0 || c[1] + r > h,
                force_sum: d.contacts.iter().map(|c| c.force).sum(),
                contacts: d.contacts.clone(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_body_names_keep_their_commas() {
        let rows = parse_contacts(
            "kind,i,j,x,y,nx,ny,fn,ft,fx,fy,overlap\r\n\
             grain_body,3,\"body:a,b\",0.01,0,-1,0,2,0.5,-2,-0.5,1e-5\r\n",
        )
        .unwrap();
        assert_eq!((rows[0].j.as_str(), rows[0].overlap), ("body:a,b", 1e-5));
    }

    #[test]
    fn a_truncated_table_is_refused_with_its_line() {
        let text = "kind,i,j,x,y,nx,ny,fn,ft,fx,fy,overlap\ngrain_grain,0,1,0,0,1,0,1,0,1\n";
        let e = parse_contacts(text).unwrap_err();
        assert!(e.contains("line 2") && e.contains("truncated"), "{e}");
    }

    #[test]
    fn newtons_third_law_loads_both_disks() {
        let frame = Frame {
            x: vec![0.0, 0.02],
            y: vec![0.0, 0.0],
            radius: vec![0.01, 0.01],
            class: vec![0, 0],
            body: vec![-1, -1],
            ..Frame::default()
        };
        let rows = parse_contacts(
            "kind,i,j,x,y,nx,ny,fn,ft,fx,fy,overlap\n\
             grain_grain,0,1,0.01,0,-1,0,2,0.5,-2,-0.5,1e-5\n",
        )
        .unwrap();
        let fs = FrameScene::of_frame(&frame, &rows, ContactWidth::Point, 0.0).unwrap();
        let (a, b) = (&fs.disks[0].contacts[0], &fs.disks[1].contacts[0]);
        assert!((a.force - b.force).abs() < 1e-15);
        assert!(a.beta.abs() < 1e-15 && (b.beta.abs() - std::f64::consts::PI).abs() < 1e-15);
        assert!((a.normal_force - 2.0).abs() < 1e-12);
        assert_eq!((a.partner.as_str(), b.partner.as_str()), ("1", "0"));
    }
}
