//! A run directory's page data: scenario, summary with units, time series, frames, pictures.

use crate::frames::{self, Layout, Scales};
use crate::{table, Problem};
use base64::Engine as _;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Most bytes of frames inlined in one page; past it every k-th frame is kept.
const FRAME_BUDGET: usize = 36_000_000;

/// Folders whose pictures the page shows, with their headings.
const PICTURES: [(&str, &str); 3] = [
    ("plots", "plots (regolith render)"),
    ("forces", "force pictures (regolith render)"),
    ("photoelastic", "photoelastic pictures"),
];

/// Most pictures shown per folder.
const MAX_PICTURES: usize = 120;

/// The page content of the run in `dir`: (JSON data, base64 frame bytes).
pub fn page(dir: &Path, problems: &mut Vec<Problem>) -> (Value, String) {
    let scenario = crate::read_text(dir, "scenario.toml", true, problems);
    let summary = crate::read_json(dir, "summary.json", true, problems);
    let series = table::read(dir, "timeseries.csv", true, problems);
    if let Some(t) = &series {
        if !t.columns.iter().any(|c| c == "t") {
            problems.push(Problem::new("timeseries.csv", "has no `t` column"));
        }
    }
    let (layout, bytes) = read_frames(dir, problems);
    let frame_offset = layout.as_ref().and_then(time_offset);
    let offset = frame_offset.or_else(|| frame_times_offset(dir));
    let labels: serde_json::Map<String, Value> = series
        .iter()
        .flat_map(|t| t.columns.iter())
        .map(|c| (c.clone(), json!(regolith_viz::plot::label_of(c))))
        .collect();
    let data = json!({
        "scenario": scenario,
        "summary": summary.map(summary_rows),
        "timeseries": series.map(|t| t.to_json()),
        // Savitzky-Golay filtered series of the wheel (`[filter]`), drawn over the raw ones.
        "filtered": table::read(dir, "timeseries_filtered.csv", false, problems).map(|t| t.to_json()),
        "labels": labels,
        // t of timeseries.csv is the time since the drive began; t_sim = t + offset.
        "time_offset": offset,
        "frames": layout.map(|l| l.to_json()),
        "pictures": pictures(dir),
    });
    let text = base64::engine::general_purpose::STANDARD.encode(bytes);
    (data, text)
}

/// Summary figures as rows of key, value and unit.
fn summary_rows(m: serde_json::Map<String, Value>) -> Value {
    m.into_iter()
        .map(|(k, v)| json!({"key": k, "value": v, "unit": regolith_viz::sweep_plot::unit_of(&k)}))
        .collect()
}

/// `t_sim - t_drive` of the frames after the drive began.
fn time_offset(l: &Layout) -> Option<f64> {
    l.frames
        .iter()
        .find(|e| e.t_drive.is_finite())
        .map(|e| e.t - e.t_drive)
}

/// `t - t_drive` from `frame_times.csv` when the frames themselves could not tell.
fn frame_times_offset(dir: &Path) -> Option<f64> {
    let t = table::read(dir, "frame_times.csv", false, &mut Vec::new())?;
    let (ts, td) = (t.numbers("t")?, t.numbers("t_drive")?);
    ts.iter()
        .zip(&td)
        .find(|(_, d)| d.is_finite())
        .map(|(s, d)| s - d)
}

/// The `.vtp` frames of `frames/`, in name order.
fn frame_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("frames"))
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "vtp"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn rel(dir: &Path, p: &Path) -> String {
    p.strip_prefix(dir).unwrap_or(p).display().to_string()
}

/// Reads the frames twice (scales, then bytes), keeping one in memory at a time; damaged
/// frames are left out and named.
fn read_frames(dir: &Path, problems: &mut Vec<Problem>) -> (Option<Layout>, Vec<u8>) {
    let files = frame_files(dir);
    if files.is_empty() {
        return (None, Vec::new());
    }
    let mut scales = Scales::default();
    let mut good = Vec::new();
    let mut sizes = Vec::new();
    for p in &files {
        match regolith_viz::frame::read_frame(p) {
            Ok(f) => {
                scales.add(&f);
                sizes.push((f.len(), f.lines.len()));
                good.push(p.clone());
            }
            Err(m) => problems.push(Problem::new(&rel(dir, p), m)),
        }
    }
    if good.is_empty() {
        return (None, Vec::new());
    }
    let mut layout = scales.layout();
    let total: usize = sizes
        .iter()
        .map(|&(n, l)| frames::frame_bytes(n, l, layout.index_bytes))
        .sum();
    let stride = total.div_ceil(FRAME_BUDGET).max(1);
    if stride > 1 {
        problems.push(Problem::new(
            "frames/",
            format!(
                "{} frames ({:.0} MB) are too many for one page: one in {stride} is shown",
                good.len(),
                total as f64 / 1e6
            ),
        ));
    }
    let mut bytes = Vec::new();
    for p in good.iter().step_by(stride) {
        // Read well a moment ago; a file changed since is named, not fatal.
        match regolith_viz::frame::read_frame(p) {
            Ok(f) => frames::encode_frame(&mut layout, &f, &mut bytes),
            Err(m) => problems.push(Problem::new(&rel(dir, p), m)),
        }
    }
    (Some(layout), bytes)
}

/// Pictures already in the run directory, by folder, as paths relative to it.
fn pictures(dir: &Path) -> Value {
    let mut groups = Vec::new();
    for (folder, heading) in PICTURES {
        let mut found = Vec::new();
        collect_pictures(&dir.join(folder), &mut found, 3);
        found.sort();
        let total = found.len();
        found.truncate(MAX_PICTURES);
        if !found.is_empty() {
            groups.push(json!({
                "heading": heading, "total": total,
                "paths": found.iter().map(|p| rel(dir, p)).collect::<Vec<_>>(),
            }));
        }
    }
    Value::Array(groups)
}

fn collect_pictures(d: &Path, out: &mut Vec<PathBuf>, depth: usize) {
    let Ok(rd) = std::fs::read_dir(d) else { return };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() && depth > 0 {
            collect_pictures(&p, out, depth - 1);
        } else if p
            .extension()
            .is_some_and(|x| x == "png" || x == "gif" || x == "svg")
        {
            out.push(p);
        }
    }
}
