//! Frames of a run (sampling stage): `frames/NNNNNN.csv` and/or `frames/NNNNNN.vtp` per frame,
//! as `output.frame_formats` asks, `frames.pvd` listing the `.vtp` frames with their simulated
//! times, and `frame_times.csv` (`frame,t,t_drive`) giving every frame both time bases: `t`
//! simulated time, `t_drive` time since the drive phase started, the time base of the
//! wheel's, pendulum's, projectile's and column's `timeseries.csv` (negative in the settle
//! phase; NaN when the drive never started). A kind without a drive phase (`bed`, `custom`)
//! counts the whole run as its drive: `t_drive` = `t`. The `.vtp` frames carry the drive time
//! as the field `DRIVE_TIME`, NaN in frames written before the drive started (its start is
//! not known then: the wheel's settle phase ends when the wheel rests).
//! The `contacts` format adds `frames/NNNNNN_contacts.csv`, the table of [`super::contacts`].
//! Every file is written through a temporary name and a rename, so an interrupted run leaves no
//! truncated frame.

use regolith_engine::state::{StateError, StateReader, StateWriter};
use regolith_engine::world::World;
use regolith_formats::layout;
use std::io;
use std::path::{Path, PathBuf};

/// One frame format (an `output.frame_formats` keyword): the file it writes per frame and
/// how it writes it. [`FRAME_FORMATS`] is the registry: a new format is a writer in its own
/// file and one line there (ARCHITECTURE.md "Adding an output sink").
#[derive(Debug)]
pub struct FrameFormat {
    /// Keyword.
    pub name: &'static str,
    /// Ending of its file name after the frame number (`frames/000012.vtp`).
    pub ending: &'static str,
    /// Bytes per grain of one frame (the disk-space warning), measured on a settled bed of
    /// 1,036 grains and rounded up.
    pub bytes_per_grain: f64,
    /// Whether `frames.pvd` lists its files (ParaView time series).
    pub in_pvd: bool,
    /// Writes `world` to the path, with the drive time of the frame \[s\].
    pub write: fn(&Path, &World, f64) -> io::Result<()>,
}

/// Every frame format, in the order messages list them.
pub const FRAME_FORMATS: &[FrameFormat] = &[
    // The grain table of `csv::write_frame_csv`: 177 B per grain.
    FrameFormat {
        name: "csv",
        ending: layout::GRAIN_TABLE_ENDING,
        bytes_per_grain: 180.0,
        in_pvd: false,
        write: |p, w, _| super::csv::write_frame_csv(p, w),
    },
    // ParaView PolyData of `vtp` (contacts included): 137 B per grain.
    FrameFormat {
        name: "vtp",
        ending: layout::VTP_ENDING,
        bytes_per_grain: 140.0,
        in_pvd: true,
        write: super::vtp::write_frame_vtp,
    },
    // The contact table of `contacts`: 401 B per grain (two contacts per grain).
    FrameFormat {
        name: "contacts",
        ending: layout::CONTACTS_ENDING,
        bytes_per_grain: 420.0,
        in_pvd: false,
        write: |p, w, _| super::contacts::write_frame_contacts(p, w),
    },
];

impl FrameFormat {
    /// Format by keyword.
    pub fn from_name(s: &str) -> Option<&'static FrameFormat> {
        FRAME_FORMATS.iter().find(|f| f.name == s)
    }

    /// Every keyword.
    pub fn names() -> Vec<&'static str> {
        FRAME_FORMATS.iter().map(|f| f.name).collect()
    }
}

/// Writes the frames of one run directory.
pub struct FrameWriter {
    run_dir: PathBuf,
    dir: PathBuf,
    formats: Vec<&'static FrameFormat>,
    vtp_frames: Vec<(f64, String)>,
    /// World step and simulated time of each frame written.
    steps: Vec<(u64, f64)>,
    /// Step at which the drive phase started, once it has.
    drive_start: Option<u64>,
    dt: f64,
    next: usize,
    seconds: f64,
}

impl FrameWriter {
    /// Creates `run_dir/frames` for `formats` (unknown keywords are ignored: the scenario
    /// validation refuses them first).
    pub fn new(run_dir: &Path, formats: &[String]) -> io::Result<Self> {
        let dir = run_dir.join(layout::FRAMES_DIR);
        if !dir.is_dir() {
            std::fs::create_dir(&dir)?;
        }
        let mut f: Vec<&'static FrameFormat> = formats
            .iter()
            .filter_map(|s| FrameFormat::from_name(s))
            .collect();
        f.dedup_by(|a, b| a.name == b.name);
        Ok(FrameWriter {
            run_dir: run_dir.to_path_buf(),
            dir,
            formats: f,
            vtp_frames: Vec::new(),
            steps: Vec::new(),
            drive_start: None,
            dt: 0.0,
            next: 0,
            seconds: 0.0,
        })
    }

    /// Writes what the writer remembers (checkpoints): the frames so far.
    pub fn save_state(&self, w: &mut StateWriter) {
        w.usize(self.next);
        w.f64(self.dt);
        w.bool(self.drive_start.is_some());
        w.u64(self.drive_start.unwrap_or(0));
        w.usize(self.steps.len());
        for &(step, t) in &self.steps {
            w.u64(step);
            w.f64(t);
        }
        w.usize(self.vtp_frames.len());
        for (t, name) in &self.vtp_frames {
            w.f64(*t);
            w.str(name);
        }
    }

    /// Reads what [`FrameWriter::save_state`] wrote.
    pub fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        self.next = r.usize()?;
        self.dt = r.f64()?;
        let started = r.bool()?;
        let step = r.u64()?;
        self.drive_start = started.then_some(step);
        let n = r.usize()?;
        self.steps = (0..n)
            .map(|_| Ok((r.u64()?, r.f64()?)))
            .collect::<Result<_, StateError>>()?;
        let n = r.usize()?;
        self.vtp_frames = (0..n)
            .map(|_| Ok((r.f64()?, r.str()?.to_string())))
            .collect::<Result<_, StateError>>()?;
        Ok(())
    }

    /// Number of frames written.
    pub fn count(&self) -> usize {
        self.next
    }

    /// Wall time spent writing frames so far \[s\].
    pub fn seconds(&self) -> f64 {
        self.seconds
    }

    /// Marks world step `step` as the start of the drive phase (the first call counts): the
    /// frames written from now on carry their drive time. A kind without a drive phase calls
    /// it with step 0.
    pub fn start_drive(&mut self, step: u64) {
        self.drive_start.get_or_insert(step);
    }

    /// Time since the drive phase started at world step `steps` [s]; NaN before it started.
    fn drive_time(&self, steps: u64) -> f64 {
        self.drive_start
            .map_or(f64::NAN, |s| (steps as i64 - s as i64) as f64 * self.dt)
    }

    /// Writes the next frame of `world` in every format. On error, returns the path at fault.
    pub fn write(&mut self, world: &World) -> Result<(), (PathBuf, io::Error)> {
        let start = std::time::Instant::now();
        let result = self.write_formats(world);
        self.seconds += start.elapsed().as_secs_f64();
        result
    }

    fn write_formats(&mut self, world: &World) -> Result<(), (PathBuf, io::Error)> {
        let k = self.next;
        self.next += 1;
        self.dt = world.dt;
        self.steps.push((world.steps, world.time));
        let drive_time = self.drive_time(world.steps);
        for f in &self.formats {
            let name = layout::frame_file(k, f.ending);
            let p = self.dir.join(&name);
            (f.write)(&p, world, drive_time).map_err(|e| (p, e))?;
            if f.in_pvd {
                self.vtp_frames.push((world.time, format!("frames/{name}")));
            }
        }
        Ok(())
    }

    /// `frame_times.csv`: frame number, simulated time and drive time of every frame (the
    /// drive time of a settle frame is known by now: negative).
    pub fn times_csv(&self) -> String {
        let mut s = String::from("frame,t,t_drive\n");
        for (k, &(steps, t)) in self.steps.iter().enumerate() {
            s.push_str(&format!("{k},{t},{}\n", self.drive_time(steps)));
        }
        s
    }

    /// Writes `frame_times.csv`, and `frames.pvd` when `.vtp` frames were asked for.
    pub fn finish(&self) -> Result<(), (PathBuf, io::Error)> {
        let p = self.run_dir.join("frame_times.csv");
        super::atomic_write(&p, self.times_csv().as_bytes()).map_err(|e| (p, e))?;
        if !self.formats.iter().any(|f| f.in_pvd) {
            return Ok(());
        }
        let p = self.run_dir.join("frames.pvd");
        super::atomic_write(&p, super::vtp::pvd(&self.vtp_frames).as_bytes()).map_err(|e| (p, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_frame_format_keyword_has_one_writer() {
        // The scenario checks read layout::FRAME_FORMAT_NAMES; the writers are these.
        assert_eq!(FrameFormat::names(), layout::FRAME_FORMAT_NAMES);
    }
}
