//! A sequence of photoelastic images solved frame by frame (`regolith photoelastic solve`,
//! the Python package): each disk is tracked to the last frame's nearest centre, and its
//! solve warm-starts from that disk's answer; the answers go into three tables
//! (`particles.csv`, `contacts.csv`, `truth.csv` where a ground truth lies beside the images)
//! and a summary. Reading the images, finding their disks and writing pictures stay with the
//! caller, so a sequence holds only one frame's network at a time.

use crate::centres::Centre;
use crate::images::{png_of_u8, Image};
use crate::network::{score, solve_network_from, Network, SolveOptions, Warm};
use crate::PhotoError;

/// Header of `particles.csv`: one row per disk of each frame.
pub const PARTICLE_COLUMNS: [&str; 13] = [
    "frame", "image", "disk", "track", "id", "x_px", "y_px", "r_px", "edge", "g2", "residual",
    "spread", "flags",
];

/// Header of `contacts.csv`: one row per contact of each frame (`j` is `wall` for a wall or
/// body contact).
pub const CONTACT_COLUMNS: [&str; 10] = [
    "frame",
    "image",
    "i",
    "j",
    "beta",
    "normal_force",
    "tangential_force",
    "mismatch",
    "residual_i",
    "residual_j",
];

/// Header of `truth.csv`: per disk judged against a ground truth, its worst contact error.
pub const TRUTH_COLUMNS: [&str; 7] = [
    "frame",
    "image",
    "disk",
    "id",
    "edge",
    "contacts",
    "worst_error",
];

/// One frame to solve: its disks and fringe plane.
pub struct Frame<'a> {
    /// The image's name as the tables show it (a `,` in it is written as `_`).
    pub image: &'a str,
    /// Its disks [px].
    pub centres: Vec<Centre>,
    /// Its fringe plane, `width` x `height` values, row by row.
    pub plane: &'a [f32],
    /// Width of the plane [px].
    pub width: usize,
    /// Height of the plane [px].
    pub height: usize,
    /// How to solve it.
    pub options: &'a SolveOptions,
    /// The ground truth beside the image (a scene JSON of `regolith photoelastic`), if any.
    pub truth: Option<&'a serde_json::Value>,
}

/// What one frame gave.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameCount {
    /// Disks of the frame.
    pub disks: usize,
    /// Of those, disks solved.
    pub solved: usize,
    /// Contacts found.
    pub contacts: usize,
    /// Pixel noise the fits were judged against.
    pub noise: f64,
}

/// The scores against the ground truth, summed over the frames that have one.
#[derive(Default)]
struct TruthScores {
    /// Contact errors over each disk's mean force, and the disks judged and failed.
    errors: Vec<f64>,
    judged: usize,
    failed: usize,
    /// The same over the disks the border does not cut.
    whole: Vec<f64>,
    whole_judged: usize,
    whole_failed: usize,
    /// Those errors over the packing's mean disk force, and the disks they fail.
    packing: Vec<f64>,
    packing_failed: usize,
}

/// The last frame solved: its disks, their tracks and its network.
struct Last {
    centres: Vec<Centre>,
    tracks: Vec<usize>,
    network: Network,
}

/// A sequence being solved: call [`Sequence::solve`] per frame, then read the tables and
/// [`Sequence::summary`].
pub struct Sequence {
    /// Separate pictures, not frames of one sequence: no tracking, no warm start.
    independent: bool,
    last: Option<Last>,
    next_track: usize,
    frames: usize,
    disks: usize,
    solved: usize,
    contacts: usize,
    mismatches: Vec<f64>,
    noise: Vec<f64>,
    scores: TruthScores,
    particles: csv::Writer<Vec<u8>>,
    contact_rows: csv::Writer<Vec<u8>>,
    truth_rows: csv::Writer<Vec<u8>>,
}

/// A table being written in memory, its header first.
fn table(header: &[&str]) -> csv::Writer<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing into memory cannot fail.
    let _ = w.write_record(header);
    w
}

/// An optional figure as the tables write it: `{:.6e}`, or empty.
fn sci(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:.6e}"))
}

/// The value at quantile `q` of `v` (sorted here; `None` when empty).
fn quantile(v: &mut [f64], q: f64) -> Option<f64> {
    v.sort_by(|a, b| a.total_cmp(b));
    (!v.is_empty()).then(|| v[((v.len() - 1) as f64 * q).round() as usize])
}

impl Sequence {
    /// A new sequence; `independent`: the images are separate pictures (no tracking and no
    /// warm start from the image before).
    pub fn new(independent: bool) -> Sequence {
        Sequence {
            independent,
            last: None,
            next_track: 1,
            frames: 0,
            disks: 0,
            solved: 0,
            contacts: 0,
            mismatches: Vec::new(),
            noise: Vec::new(),
            scores: TruthScores::default(),
            particles: table(&PARTICLE_COLUMNS),
            contact_rows: table(&CONTACT_COLUMNS),
            truth_rows: table(&TRUTH_COLUMNS),
        }
    }

    /// Solves the next frame and adds its rows; returns its counts. Its disks and network
    /// stay readable through [`Sequence::latest`] until the next frame.
    pub fn solve(&mut self, frame: Frame) -> FrameCount {
        let Frame {
            image,
            centres,
            plane,
            width: w,
            height: h,
            options: opts,
            truth,
        } = frame;
        let pairs = crate::network::find_contacts(&centres, plane, w, h, opts);
        let followed = self.follow(&centres);
        let warm: Vec<Option<Warm>> = followed
            .iter()
            .map(|f| Warm::of(&self.last.as_ref()?.network, (*f)?))
            .collect();
        let tracks = self.tracks(&followed);
        let network = solve_network_from(&centres, &pairs, plane, w, h, opts, &warm);
        let n = self.frames;
        let name = image.replace(',', "_");
        let count = FrameCount {
            disks: centres.len(),
            solved: network
                .disks
                .iter()
                .filter(|d| d.solution.is_some())
                .count(),
            contacts: network.contacts.len(),
            noise: network.noise,
        };
        self.particle_rows(n, &name, &centres, &tracks, &network);
        self.contact_rows(n, &name, &centres, &network);
        if let Some(t) = truth {
            self.score(n, &name, &centres, &network, t);
        }
        self.noise.push(network.noise);
        self.frames += 1;
        self.disks += count.disks;
        self.solved += count.solved;
        self.contacts += count.contacts;
        self.last = Some(Last {
            centres,
            tracks,
            network,
        });
        count
    }

    /// The disks and network of the frame solved last.
    pub fn latest(&self) -> Option<(&[Centre], &Network)> {
        self.last.as_ref().map(|l| (&l.centres[..], &l.network))
    }

    /// For each disk, the last frame's disk it follows: the nearest centre within half a
    /// radius (none for independent pictures).
    fn follow(&self, centres: &[Centre]) -> Vec<Option<usize>> {
        let prev = self.last.as_ref().filter(|_| !self.independent);
        centres
            .iter()
            .map(|c| {
                prev?
                    .centres
                    .iter()
                    .enumerate()
                    .map(|(k, p)| (k, (p.x - c.x).hypot(p.y - c.y)))
                    .filter(|&(_, d)| d < 0.5 * c.r)
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(k, _)| k)
            })
            .collect()
    }

    /// The tracks of the disks: a followed disk keeps its track, any other starts a new one.
    fn tracks(&mut self, followed: &[Option<usize>]) -> Vec<usize> {
        followed
            .iter()
            .map(|f| match (f, &self.last) {
                (Some(k), Some(l)) => l.tracks[*k],
                _ => {
                    self.next_track += 1;
                    self.next_track - 1
                }
            })
            .collect()
    }

    fn particle_rows(
        &mut self,
        n: usize,
        name: &str,
        centres: &[Centre],
        tracks: &[usize],
        net: &Network,
    ) {
        for (k, (d, nd)) in centres.iter().zip(&net.disks).enumerate() {
            let flag = match (&nd.solution, nd.contacts.len()) {
                (Some(_), _) => "solved",
                (None, 0 | 1) => "too_few_contacts",
                (None, _) => "fit_failed",
            };
            let _ = self.particles.write_record([
                n.to_string(),
                name.to_string(),
                (k + 1).to_string(),
                tracks[k].to_string(),
                d.id.map_or(String::new(), |i| i.to_string()),
                format!("{:.3}", d.x),
                format!("{:.3}", d.y),
                format!("{:.3}", d.r),
                u8::from(d.edge).to_string(),
                format!("{:.6e}", nd.g2),
                sci(nd.solution.as_ref().map(|s| s.residual)),
                sci(nd.solution.as_ref().map(|s| s.spread)),
                flag.to_string(),
            ]);
        }
    }

    fn contact_rows(&mut self, n: usize, name: &str, centres: &[Centre], net: &Network) {
        let residual = |d: usize| sci(net.disks[d].solution.as_ref().map(|s| s.residual));
        let label = |d: Option<usize>| match d {
            Some(d) => centres[d]
                .id
                .map_or(format!("disk{}", d + 1), |i| i.to_string()),
            None => "wall".to_string(),
        };
        for ct in &net.contacts {
            let _ = self.contact_rows.write_record([
                n.to_string(),
                name.to_string(),
                label(Some(ct.i)),
                label(ct.j),
                format!("{:.6}", ct.beta),
                format!("{:.6e}", ct.normal),
                format!("{:.6e}", ct.tangential),
                format!("{:.6e}", ct.mismatch),
                residual(ct.i),
                ct.j.map_or(String::new(), residual),
            ]);
            if ct.mismatch.is_finite() {
                self.mismatches.push(ct.mismatch);
            }
        }
    }

    /// Scores frame `n` against its ground truth `t`: its rows of `truth.csv` and the sums.
    fn score(
        &mut self,
        n: usize,
        name: &str,
        centres: &[Centre],
        net: &Network,
        t: &serde_json::Value,
    ) {
        let s = &mut self.scores;
        if let Some(sc) = score(net, centres, t, false) {
            for (k, worst) in sc.worst.iter().enumerate() {
                if !worst.is_nan() {
                    let _ = self.truth_rows.write_record([
                        n.to_string(),
                        name.to_string(),
                        (k + 1).to_string(),
                        centres[k].id.map_or(String::new(), |i| i.to_string()),
                        u8::from(centres[k].edge).to_string(),
                        net.disks[k].contacts.len().to_string(),
                        format!("{worst:.6e}"),
                    ]);
                }
            }
            s.errors.extend(sc.errors);
            s.judged += sc.judged;
            s.failed += sc.failed;
        }
        if let Some(sc) = score(net, centres, t, true) {
            s.whole.extend(sc.errors);
            s.whole_judged += sc.judged;
            s.whole_failed += sc.failed;
            s.packing.extend(sc.packing_errors);
            s.packing_failed += sc.packing_failed;
        }
    }

    /// `particles.csv` so far.
    pub fn particles_csv(&mut self) -> Vec<u8> {
        let _ = self.particles.flush();
        self.particles.get_ref().clone()
    }

    /// `contacts.csv` so far.
    pub fn contacts_csv(&mut self) -> Vec<u8> {
        let _ = self.contact_rows.flush();
        self.contact_rows.get_ref().clone()
    }

    /// `truth.csv` so far: `None` while no disk was judged against a ground truth.
    pub fn truth_csv(&mut self) -> Option<Vec<u8>> {
        let _ = self.truth_rows.flush();
        (self.scores.judged > 0).then(|| self.truth_rows.get_ref().clone())
    }

    /// The figures of `summary.json`: counts, the median contact mismatch, the time taken
    /// (`seconds` on `threads` threads), the disk `pictured` per frame (by the caller), the
    /// noise per frame and, where disks were judged, the scores against the ground truth.
    pub fn summary(
        &mut self,
        seconds: f64,
        threads: usize,
        pictured: &[Option<usize>],
    ) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        m.insert("images".into(), self.frames.into());
        m.insert("disks".into(), self.disks.into());
        m.insert("solved".into(), self.solved.into());
        m.insert("contacts".into(), self.contacts.into());
        let mismatch = quantile(&mut self.mismatches, 0.5);
        m.insert("median_mismatch".into(), mismatch.into());
        m.insert("seconds".into(), seconds.into());
        let per_disk = seconds / self.disks.max(1) as f64;
        m.insert("seconds_per_disk".into(), per_disk.into());
        m.insert("threads".into(), threads.into());
        m.insert("pictured_disks".into(), pictured.to_vec().into());
        m.insert("noise".into(), self.noise.clone().into());
        let s = &mut self.scores;
        if s.judged > 0 {
            m.insert(
                "truth_median_error".into(),
                quantile(&mut s.errors, 0.5).into(),
            );
            m.insert(
                "truth_p90_error".into(),
                quantile(&mut s.errors, 0.9).into(),
            );
            m.insert("truth_disks_judged".into(), s.judged.into());
            m.insert("truth_disks_failed".into(), s.failed.into());
            let whole = quantile(&mut s.whole, 0.5);
            m.insert("truth_whole_median_error".into(), whole.into());
            m.insert(
                "truth_whole_p90_error".into(),
                quantile(&mut s.whole, 0.9).into(),
            );
            m.insert("truth_whole_disks_judged".into(), s.whole_judged.into());
            m.insert("truth_whole_disks_failed".into(), s.whole_failed.into());
            let packing = quantile(&mut s.packing, 0.5);
            m.insert("truth_whole_median_error_of_packing".into(), packing.into());
            let p90 = quantile(&mut s.packing, 0.9);
            m.insert("truth_whole_p90_error_of_packing".into(), p90.into());
            let failed = s.packing_failed;
            m.insert("truth_whole_disks_failed_of_packing".into(), failed.into());
        }
        m
    }
}

/// The image with the recovered network drawn over it: a line between the centres of each
/// contact, as wide as its force (the widest 6 px), white.
pub fn overlay_png(pic: Image, centres: &[Centre], net: &Network) -> Result<Vec<u8>, PhotoError> {
    // Drawn over the 8-bit values, made from the picture once it is no longer needed (as
    // values 0..1, a 100-megapixel picture would be 1.2 GB).
    let (width, height, ch) = (pic.width, pic.height, pic.channels);
    let mut out = pic.to_u8();
    drop(pic);
    let max = net
        .contacts
        .iter()
        .map(|c| c.normal)
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max)
        .max(1e-300);
    let (w, h) = (width as i64, height as i64);
    for c in &net.contacts {
        if !(c.normal.is_finite() && c.normal > 0.0) {
            continue;
        }
        let a = &centres[c.i];
        let b = match c.j {
            Some(j) => [centres[j].x, centres[j].y],
            None => [a.x + a.r * (-c.beta).cos(), a.y + a.r * (-c.beta).sin()],
        };
        let half = 0.5 + 2.5 * c.normal / max;
        let len = (b[0] - a.x).hypot(b[1] - a.y).max(1.0);
        let steps = (2.0 * len) as usize;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let (x, y) = (a.x + t * (b[0] - a.x), a.y + t * (b[1] - a.y));
            let r = half.ceil() as i64;
            for dy in -r..=r {
                for dx in -r..=r {
                    if ((dx * dx + dy * dy) as f64) > half * half {
                        continue;
                    }
                    let (px, py) = (x as i64 + dx, y as i64 + dy);
                    if px >= 0 && py >= 0 && px < w && py < h {
                        let k = (py * w + px) as usize * ch;
                        out[k..k + ch].iter_mut().for_each(|v| *v = 255);
                    }
                }
            }
        }
    }
    png_of_u8(&out, width, height, ch)
}
