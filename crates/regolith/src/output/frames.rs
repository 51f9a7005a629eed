//! Frames of a run (sampling stage): `frames/NNNNNN.csv` and/or `frames/NNNNNN.vtp` per frame,
//! as `output.frame_formats` asks, and `frames.pvd` listing the `.vtp` frames with their times.
//! Every file is written through a temporary name and a rename, so an interrupted run leaves no
//! truncated frame.

use crate::world::World;
use std::io;
use std::path::{Path, PathBuf};

/// Frame formats (`output.frame_formats` keywords).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameFormat {
    /// `frames/NNNNNN.csv`: the grain table of [`super::csv::write_frame_csv`].
    Csv,
    /// `frames/NNNNNN.vtp`: ParaView PolyData of [`super::vtp`].
    Vtp,
}

impl FrameFormat {
    /// Format by keyword.
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "csv" => Some(FrameFormat::Csv),
            "vtp" => Some(FrameFormat::Vtp),
            _ => None,
        }
    }
}

/// Writes the frames of one run directory.
pub struct FrameWriter {
    run_dir: PathBuf,
    dir: PathBuf,
    formats: Vec<FrameFormat>,
    vtp_frames: Vec<(f64, String)>,
    next: usize,
    seconds: f64,
}

impl FrameWriter {
    /// Creates `run_dir/frames` for `formats` (unknown keywords are ignored: the scenario
    /// validation refuses them first).
    pub fn new(run_dir: &Path, formats: &[String]) -> io::Result<Self> {
        let dir = run_dir.join("frames");
        if !dir.is_dir() {
            std::fs::create_dir(&dir)?;
        }
        let mut f: Vec<FrameFormat> = formats
            .iter()
            .filter_map(|s| FrameFormat::from_name(s))
            .collect();
        f.dedup();
        Ok(FrameWriter {
            run_dir: run_dir.to_path_buf(),
            dir,
            formats: f,
            vtp_frames: Vec::new(),
            next: 0,
            seconds: 0.0,
        })
    }

    /// Number of frames written.
    pub fn count(&self) -> usize {
        self.next
    }

    /// Wall time spent writing frames so far [s].
    pub fn seconds(&self) -> f64 {
        self.seconds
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
        for f in &self.formats {
            match f {
                FrameFormat::Csv => {
                    let p = self.dir.join(format!("{k:06}.csv"));
                    super::csv::write_frame_csv(&p, world).map_err(|e| (p, e))?;
                }
                FrameFormat::Vtp => {
                    let name = format!("{k:06}.vtp");
                    let p = self.dir.join(&name);
                    super::vtp::write_frame_vtp(&p, world).map_err(|e| (p, e))?;
                    self.vtp_frames.push((world.time, format!("frames/{name}")));
                }
            }
        }
        Ok(())
    }

    /// Writes `frames.pvd` (when `.vtp` frames were asked for).
    pub fn finish(&self) -> Result<(), (PathBuf, io::Error)> {
        if !self.formats.contains(&FrameFormat::Vtp) {
            return Ok(());
        }
        let p = self.run_dir.join("frames.pvd");
        super::atomic_write(&p, super::vtp::pvd(&self.vtp_frames).as_bytes()).map_err(|e| (p, e))
    }
}
