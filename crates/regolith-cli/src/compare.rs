//! `regolith compare RUN_DIR EXPERIMENT_DIR...`: a DEM run (or every case of a sweep) beside
//! imported experiments on shared, aligned time axes: `compare.png` (regolith-viz
//! `compare_plot`), and per quantity the peak ratio, the peak time offset, the RMS difference
//! and Pearson's r (regolith-io `experiment::metrics`) in `compare.json` and `compare.csv`,
//! written through a staging folder.

use crate::CliError;
use regolith_formats::{Options, Table};
use regolith_io::experiment::metrics::{compare, Metrics};
use regolith_io::experiment::series::Series;
use regolith_io::output::RunDir;
use regolith_viz::compare_plot::{figure, ComparePanel, Curve};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// How the time axes are aligned.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum AlignAt {
    /// t = 0 at the impact (the DEM's summary `impact_time`, the experiment's `source.json`).
    Impact,
    /// t = 0 at each series' first sample.
    Start,
}

/// `regolith compare` arguments.
#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// A run directory (`regolith run`) or a sweep directory (`regolith sweep`, every case).
    pub run_dir: PathBuf,
    /// Experiment directories (`regolith experiment import`).
    #[arg(required = true)]
    pub experiments: Vec<PathBuf>,
    /// Alignment (default: impact where the run and every experiment have one, else start).
    #[arg(long, value_enum)]
    pub align: Option<AlignAt>,
    /// Time window T0,T1 [s] on the aligned axis (default: the span both cover).
    #[arg(long, allow_hyphen_values = true)]
    pub window: Option<String>,
    /// Output directory (default: RUN_DIR/compare).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No table on stdout.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A DEM run or a sweep case.
struct Case {
    name: String,
    dir: PathBuf,
    kind: String,
    impact: Option<f64>,
    series: Series,
}

/// An imported experiment.
struct Experiment {
    name: String,
    dir: PathBuf,
    kind: String,
    bed: Option<String>,
    impact: Option<f64>,
    series: Series,
}

fn input(m: String) -> CliError {
    CliError::Input(m)
}

fn read(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| input(format!("cannot read {}: {e}", path.display())))
}

fn json_of(path: &Path) -> Result<Value, CliError> {
    serde_json::from_str(&read(path)?)
        .map_err(|e| input(format!("{}: not JSON: {e}", path.display())))
}

fn series_of(dir: &Path) -> Result<Series, CliError> {
    let p = dir.join("timeseries.csv");
    Series::parse(&p.display().to_string(), &read(&p)?).map_err(input)
}

fn load_case(name: String, dir: &Path) -> Result<Case, CliError> {
    let summary = json_of(&dir.join("summary.json"))?;
    Ok(Case {
        name,
        dir: dir.to_path_buf(),
        kind: summary["scenario"]
            .as_str()
            .unwrap_or("unknown")
            .to_string(),
        impact: summary["impact_time"].as_f64(),
        series: series_of(dir)?,
    })
}

/// The run, or the finished cases of a sweep in `summary.csv` order.
fn cases(run: &Path) -> Result<Vec<Case>, CliError> {
    if regolith_io::output::rundir::is_run_dir(run) {
        return Ok(vec![load_case(String::new(), run)?]);
    }
    let cases = run.join("cases");
    if !cases.is_dir() {
        return Err(input(format!(
            "{}: neither a run directory (scenario.toml, summary.json, timeseries.csv) nor a \
             sweep directory (cases/)",
            run.display()
        )));
    }
    let mut names: Vec<String> = std::fs::read_dir(&cases)
        .map_err(|e| input(format!("cannot read {}: {e}", cases.display())))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && regolith_io::output::rundir::is_run_dir(&cases.join(n)))
        .collect();
    names.sort();
    // Plan order: the last field of summary.csv's rows.
    if let Ok(t) = Table::read(&run.join("summary.csv"), Options::HEADER) {
        let order: Vec<&String> = t.rows.iter().filter_map(|r| r.fields.last()).collect();
        names.sort_by_key(|n| order.iter().position(|o| *o == n).unwrap_or(usize::MAX));
    }
    if names.is_empty() {
        return Err(input(format!(
            "{}: the sweep has no finished cases",
            run.display()
        )));
    }
    names
        .into_iter()
        .map(|n| {
            let d = cases.join(&n);
            load_case(n, &d)
        })
        .collect()
}

fn load_experiment(dir: &Path) -> Result<Experiment, CliError> {
    let src = dir.join("source.json");
    if !src.is_file() {
        return Err(input(format!(
            "{}: not an experiment directory (no source.json; write one with `regolith \
             experiment import`)",
            dir.display()
        )));
    }
    let v = json_of(&src)?;
    Ok(Experiment {
        name: dir
            .file_name()
            .map_or("experiment".into(), |n| n.to_string_lossy().into_owned()),
        dir: dir.to_path_buf(),
        kind: v["kind"].as_str().unwrap_or("unknown").to_string(),
        bed: v["bed"].as_str().map(str::to_string),
        impact: v["impact_time"].as_f64(),
        series: series_of(dir)?,
    })
}

fn parse_window(w: &str) -> Result<(f64, f64), CliError> {
    let bad = || {
        input(format!(
            "--window = {w}: expected T0,T1 in seconds on the aligned axis, T0 < T1"
        ))
    };
    let (a, b) = w.split_once(',').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(a.is_finite() && b.is_finite() && a < b) {
        return Err(bad());
    }
    Ok((a, b))
}

/// The quantities `e` shares with `c` (its columns but `t` and `*_std`, in its order).
fn shared(c: &Case, e: &Experiment) -> Vec<String> {
    e.series
        .columns
        .iter()
        .filter(|q| *q != "t" && !q.ends_with("_std") && c.series.get(q).is_some())
        .cloned()
        .collect()
}

fn f(v: f64) -> Value {
    if v.is_finite() {
        v.into()
    } else {
        Value::Null
    }
}

/// Runs `regolith compare`.
pub fn cmd_compare(a: &CompareArgs) -> Result<(), CliError> {
    let out = a.out.clone().unwrap_or_else(|| a.run_dir.join("compare"));
    crate::outdir::check_compare_out(&out)?;
    let window = a.window.as_deref().map(parse_window).transpose()?;
    let cases = cases(&a.run_dir)?;
    let exps = a
        .experiments
        .iter()
        .map(|d| load_experiment(d))
        .collect::<Result<Vec<_>, _>>()?;
    // Kinds first: a wheel run against a pendulum log is a mistake, whatever the columns.
    for c in &cases {
        for e in &exps {
            if let Some(bed) = e.bed.as_deref().filter(|b| *b != c.kind) {
                return Err(input(format!(
                    "{} is a {bed} experiment ({} log) but {} is a {} run: compare an \
                     experiment with a run of its bed",
                    e.dir.display(),
                    e.kind,
                    c.dir.display(),
                    c.kind
                )));
            }
            if shared(c, e).is_empty() {
                return Err(input(format!(
                    "{} and {} share no quantity (experiment columns: {}; run columns: {})",
                    e.dir.display(),
                    c.dir.display(),
                    e.series.columns.join(", "),
                    c.series.columns.join(", ")
                )));
            }
        }
    }
    let has_impact =
        cases.iter().all(|c| c.impact.is_some()) && exps.iter().all(|e| e.impact.is_some());
    let align = match a.align {
        Some(AlignAt::Impact) if !has_impact => {
            let who = cases
                .iter()
                .filter(|c| c.impact.is_none())
                .map(|c| format!("{} (no impact_time in summary.json)", c.dir.display()))
                .chain(
                    exps.iter()
                        .filter(|e| e.impact.is_none())
                        .map(|e| format!("{} (no impact_time in source.json)", e.dir.display())),
                )
                .collect::<Vec<_>>()
                .join(", ");
            return Err(input(format!("--align impact: {who}; use --align start")));
        }
        Some(x) => x,
        None if has_impact => AlignAt::Impact,
        None => AlignAt::Start,
    };
    let shift = |t: &[f64], impact: Option<f64>| -> Vec<f64> {
        let anchor = match align {
            AlignAt::Impact => impact.unwrap_or(t[0]),
            AlignAt::Start => t[0],
        };
        t.iter().map(|x| x - anchor).collect()
    };
    let mut rows = Vec::new();
    let mut panels = Vec::new();
    let mut csv = String::from(
        "case,experiment,quantity,window_start,window_end,samples,dem_peak,dem_peak_time,\
         exp_peak,exp_peak_time,peak_ratio,peak_offset,rms,pearson_r\n",
    );
    let mut quantities: Vec<String> = Vec::new();
    for c in &cases {
        let ct = shift(c.series.get("t").unwrap_or(&[]), c.impact);
        // Panels in the order of first appearance of each quantity.
        let mut qs: Vec<String> = Vec::new();
        for e in &exps {
            for q in shared(c, e) {
                if !qs.contains(&q) {
                    qs.push(q);
                }
            }
        }
        for q in &qs {
            if !quantities.contains(q) {
                quantities.push(q.clone());
            }
            let dem_y = c.series.get(q).unwrap_or(&[]).to_vec();
            // The panels show the compared window (the first experiment's, by default).
            let in_window = |t: &[f64], y: &[f64], w: Option<(f64, f64)>| {
                t.iter()
                    .zip(y)
                    .filter(|(x, _)| w.is_none_or(|(a, b)| **x >= a && **x <= b))
                    .map(|(x, v)| (*x, *v))
                    .unzip::<f64, f64, Vec<f64>, Vec<f64>>()
            };
            let mut curves = Vec::new();
            let mut shown = window;
            for e in &exps {
                let Some(ey) = e.series.get(q) else { continue };
                let et = shift(e.series.get("t").unwrap_or(&[]), e.impact);
                let m: Metrics = compare(&ct, &dem_y, &et, ey, window).map_err(|m| {
                    input(format!(
                        "{} vs {}, {q}: {m}",
                        c.dir.display(),
                        e.dir.display()
                    ))
                })?;
                let _ = writeln!(
                    csv,
                    "{},{},{q},{},{},{},{},{},{},{},{},{},{},{}",
                    c.name,
                    e.name,
                    m.window.0,
                    m.window.1,
                    m.samples,
                    m.dem_peak,
                    m.dem_peak_time,
                    m.exp_peak,
                    m.exp_peak_time,
                    m.peak_ratio,
                    m.peak_offset,
                    m.rms,
                    m.pearson_r
                );
                rows.push(json!({
                    "case": c.name, "experiment": e.name, "quantity": q,
                    "window": [f(m.window.0), f(m.window.1)], "samples": m.samples,
                    "dem_peak": f(m.dem_peak), "dem_peak_time": f(m.dem_peak_time),
                    "exp_peak": f(m.exp_peak), "exp_peak_time": f(m.exp_peak_time),
                    "peak_ratio": f(m.peak_ratio), "peak_offset": f(m.peak_offset),
                    "rms": f(m.rms), "pearson_r": f(m.pearson_r),
                }));
                let w = *shown.get_or_insert(m.window);
                let (xt, xy): (Vec<f64>, Vec<f64>) = in_window(&et, ey, Some(w));
                let std = e
                    .series
                    .get(&format!("{q}_std"))
                    .map(|s| in_window(&et, s, Some(w)).1);
                curves.push(Curve {
                    label: e.name.clone(),
                    t: xt,
                    y: xy,
                    std,
                });
            }
            let (dt, dy) = in_window(&ct, &dem_y, shown);
            panels.push(ComparePanel {
                quantity: q.clone(),
                case: c.name.clone(),
                dem: Curve {
                    label: "DEM".into(),
                    t: dt,
                    y: dy,
                    std: None,
                },
                experiments: curves,
            });
        }
    }
    let xlabel = match align {
        AlignAt::Impact => "time since impact [s]",
        AlignAt::Start => "time since the first sample [s]",
    };
    let title = format!(
        "{} vs {}",
        a.run_dir.display(),
        exps.iter()
            .map(|e| e.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    // A single run: panels side by side; a sweep: one row per case.
    let cols = if cases.len() == 1 {
        panels.len().min(3)
    } else {
        quantities.len()
    };
    let png = figure(&title, &panels, xlabel, cols)
        .png()
        .map_err(|e| CliError::Runtime(format!("cannot encode compare.png: {e}")))?;
    let summary = json!({
        "run": a.run_dir.display().to_string(),
        "cases": cases.iter().map(|c| json!({"case": c.name, "kind": c.kind,
            "impact_time": c.impact, "dir": c.dir.display().to_string()})).collect::<Vec<_>>(),
        "experiments": exps.iter().map(|e| json!({"name": e.name, "kind": e.kind, "bed": e.bed,
            "impact_time": e.impact, "dir": e.dir.display().to_string()})).collect::<Vec<_>>(),
        "align": match align { AlignAt::Impact => "impact", AlignAt::Start => "start" },
        "window": window.map(|(a, b)| vec![a, b]),
        "definitions": "peak_ratio = DEM peak / experiment peak in the window; peak_offset = \
                        DEM peak time - experiment peak time [s]; rms and pearson_r of the DEM \
                        interpolated onto the experiment's samples in the window",
        "metrics": rows,
    });
    let runtime =
        |e: std::io::Error| CliError::Runtime(format!("cannot write {}: {e}", out.display()));
    let dir = RunDir::create(&out).map_err(runtime)?;
    let text = serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n";
    std::fs::write(dir.path().join("compare.json"), text).map_err(runtime)?;
    std::fs::write(dir.path().join("compare.csv"), &csv).map_err(runtime)?;
    std::fs::write(dir.path().join("compare.png"), png).map_err(runtime)?;
    let done = dir.commit().map_err(runtime)?;
    if !a.quiet {
        outln!(
            "{:<20} {:<16} {:<20} {:>11} {:>11} {:>11} {:>8}",
            "case",
            "experiment",
            "quantity",
            "peak_ratio",
            "offset [s]",
            "rms",
            "r"
        );
        for r in summary["metrics"].as_array().into_iter().flatten() {
            let g = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
            outln!(
                "{:<20} {:<16} {:<20} {:>11.4} {:>11.4} {:>11.4e} {:>8.4}",
                r["case"].as_str().unwrap_or(""),
                r["experiment"].as_str().unwrap_or(""),
                r["quantity"].as_str().unwrap_or(""),
                g("peak_ratio"),
                g("peak_offset"),
                g("rms"),
                g("pearson_r")
            );
        }
        outln!("wrote {}", done.display());
    }
    Ok(())
}
