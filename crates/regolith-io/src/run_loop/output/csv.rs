//! CSV tables: the time series (one row per sample) and per-frame grain tables.

use regolith_engine::world::World;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

pub use regolith_formats::layout::FRAME_COLUMNS;

/// A CSV file written row by row.
pub struct CsvWriter {
    out: BufWriter<File>,
    columns: usize,
    /// Bytes written so far, header included.
    written: u64,
}

impl CsvWriter {
    /// Creates `path` and writes the header.
    pub fn create(path: &Path, columns: &[&str]) -> io::Result<Self> {
        let mut out = BufWriter::new(File::create(path)?);
        let header = format!("{}\n", columns.join(","));
        out.write_all(header.as_bytes())?;
        Ok(CsvWriter {
            out,
            columns: columns.len(),
            written: header.len() as u64,
        })
    }

    /// Continues `path` (written by [`CsvWriter::create`] before a checkpoint) after its
    /// first `length` bytes: what came after them is cut off.
    pub fn resume(path: &Path, columns: usize, length: u64) -> io::Result<Self> {
        let f = std::fs::OpenOptions::new().write(true).open(path)?;
        let have = f.metadata()?.len();
        if have < length {
            return Err(io::Error::new(
                io::ErrorKind::UnexpectedEof,
                format!("has {have} bytes, the checkpoint recorded {length}"),
            ));
        }
        f.set_len(length)?;
        let mut out = BufWriter::new(f);
        io::Seek::seek(&mut out, io::SeekFrom::Start(length))?;
        Ok(CsvWriter {
            out,
            columns,
            written: length,
        })
    }

    /// Writes out what is buffered and waits for the disk; gives the bytes written so far.
    pub fn flush_to_disk(&mut self) -> io::Result<u64> {
        self.out.flush()?;
        self.out.get_ref().sync_data()?;
        Ok(self.written)
    }

    /// Writes one row of numbers (integral values print without a fraction).
    pub fn row(&mut self, values: &[f64]) -> io::Result<()> {
        debug_assert_eq!(values.len(), self.columns);
        let mut line = String::with_capacity(24 * values.len());
        for (k, v) in values.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            push_number(&mut line, *v);
        }
        line.push('\n');
        self.written += line.len() as u64;
        self.out.write_all(line.as_bytes())
    }

    /// Flushes and closes the file.
    pub fn finish(mut self) -> io::Result<()> {
        self.out.flush()?;
        self.out.get_ref().sync_all()
    }
}

pub use regolith_testbeds::params::{number_text, push_number};

/// Writes the free grains of `world` in original-id order: `id,x,y,vx,vy,omega,radius,fx,fy,
/// contact_force` (force columns: the contact force of the last force evaluation \[N\]), through a
/// temporary name and a rename.
pub fn write_frame_csv(path: &Path, world: &World) -> io::Result<()> {
    super::replace_file(path, frame_csv(world).as_bytes())
}

/// The grain table of [`write_frame_csv`] as text. Rows are formatted in parallel blocks and
/// joined in id order (the text does not depend on the thread count).
pub fn frame_csv(world: &World) -> String {
    use rayon::prelude::*;
    let g = &world.grains;
    let mag = world.contact_force_magnitudes();
    let index = g.index_by_id();
    let blocks: Vec<String> = index
        .par_chunks(2048)
        .enumerate()
        .map(|(b, ids)| {
            let mut s = String::with_capacity(160 * ids.len());
            for (k, &i) in ids.iter().enumerate() {
                let row = [
                    (b * 2048 + k) as f64,
                    g.x[i],
                    g.y[i],
                    g.vx[i],
                    g.vy[i],
                    g.omega[i],
                    g.radius[i],
                    g.fx[i],
                    g.fy[i],
                    mag[i],
                ];
                for (c, v) in row.iter().enumerate() {
                    if c > 0 {
                        s.push(',');
                    }
                    push_number(&mut s, *v);
                }
                s.push('\n');
            }
            s
        })
        .collect();
    let mut s = FRAME_COLUMNS.join(",");
    s.reserve(blocks.iter().map(|b| b.len()).sum::<usize>() + 1);
    s.push('\n');
    for b in &blocks {
        s.push_str(b);
    }
    s
}
