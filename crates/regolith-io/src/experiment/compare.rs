//! A DEM run (or every case of a sweep) beside imported experiments on shared, aligned time
//! axes (`regolith compare`): per quantity the figures of [`super::metrics`], the rows of
//! `compare.csv` and `compare.json`, and the curves of each panel for the caller to draw.
//! Reads the run and experiment directories; writes nothing.

use super::metrics::{compare, Metrics};
use super::series::Series;
use super::Result;
use regolith_formats::rundir::is_run_dir;
use regolith_formats::{Options, Table};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// How the time axes are aligned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// t = 0 at the impact (the DEM's summary `impact_time`, the experiment's `source.json`).
    Impact,
    /// t = 0 at each series' first sample.
    Start,
}

impl Align {
    /// The name `compare.json` gives it.
    pub fn name(self) -> &'static str {
        match self {
            Align::Impact => "impact",
            Align::Start => "start",
        }
    }

    /// The label of the aligned time axis.
    pub fn axis_label(self) -> &'static str {
        match self {
            Align::Impact => "time since impact [s]",
            Align::Start => "time since the first sample [s]",
        }
    }
}

/// Header of `compare.csv`: one row per case, experiment and shared quantity.
pub const CSV_HEADER: &str = "case,experiment,quantity,window_start,window_end,samples,\
                              dem_peak,dem_peak_time,exp_peak,exp_peak_time,peak_ratio,\
                              peak_offset,rms,pearson_r";

/// A DEM run or a sweep case.
#[derive(Clone, Debug)]
pub struct Case {
    /// The case's name (empty for a single run).
    pub name: String,
    /// Its run directory.
    pub dir: PathBuf,
    /// Its scenario kind (summary.json's `scenario`).
    pub kind: String,
    /// Its impact time \[s\], where its summary has one.
    pub impact: Option<f64>,
    /// Its `timeseries.csv`.
    pub series: Series,
}

/// An imported experiment (`regolith experiment import`).
#[derive(Clone, Debug)]
pub struct Experiment {
    /// Its folder's name.
    pub name: String,
    /// Its directory.
    pub dir: PathBuf,
    /// What kind of log it came from (source.json's `kind`).
    pub kind: String,
    /// The test bed it was measured on, where known.
    pub bed: Option<String>,
    /// Its impact time \[s\], where known.
    pub impact: Option<f64>,
    /// Its `timeseries.csv`.
    pub series: Series,
}

/// One curve of a panel: aligned times and values in the compared window.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Times \[s\].
    pub t: Vec<f64>,
    /// Values.
    pub y: Vec<f64>,
    /// Standard deviation per sample (averaged experiments).
    pub std: Option<Vec<f64>>,
}

/// One panel: a quantity of a case, the DEM beside each experiment that has it.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// The quantity (a column name).
    pub quantity: String,
    /// The case's name.
    pub case: String,
    /// The DEM curve.
    pub dem: Curve,
    /// The experiments' curves.
    pub experiments: Vec<Curve>,
}

/// The figures of one quantity of a case against one experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The case's name.
    pub case: String,
    /// The experiment's name.
    pub experiment: String,
    /// The quantity.
    pub quantity: String,
    /// The figures.
    pub metrics: Metrics,
}

/// A finished comparison.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The run or sweep directory compared.
    pub run: PathBuf,
    /// The alignment used.
    pub align: Align,
    /// The window asked for (`None`: the span both cover, per pair).
    pub window: Option<(f64, f64)>,
    /// The cases, in `summary.csv` order for a sweep.
    pub cases: Vec<Case>,
    /// The experiments, in the order given.
    pub experiments: Vec<Experiment>,
    /// Every quantity compared, in order of first appearance.
    pub quantities: Vec<String>,
    /// One row per case, experiment and quantity.
    pub rows: Vec<Row>,
    /// One panel per case and quantity.
    pub panels: Vec<Panel>,
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

fn json_of(path: &Path) -> Result<Value> {
    serde_json::from_str(&read(path)?).map_err(|e| format!("{}: not JSON: {e}", path.display()))
}

fn series_of(dir: &Path) -> Result<Series> {
    let p = dir.join("timeseries.csv");
    Series::parse(&p.display().to_string(), &read(&p)?)
}

fn load_case(name: String, dir: &Path) -> Result<Case> {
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

/// The run at `run`, or the finished cases of the sweep there in `summary.csv` order.
pub fn cases(run: &Path) -> Result<Vec<Case>> {
    if is_run_dir(run) {
        return Ok(vec![load_case(String::new(), run)?]);
    }
    let cases = run.join("cases");
    if !cases.is_dir() {
        return Err(format!(
            "{}: neither a run directory (scenario.toml, summary.json, timeseries.csv) nor a \
             sweep directory (cases/)",
            run.display()
        ));
    }
    let mut names: Vec<String> = std::fs::read_dir(&cases)
        .map_err(|e| format!("cannot read {}: {e}", cases.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && is_run_dir(&cases.join(n)))
        .collect();
    names.sort();
    // Plan order: the last field of summary.csv's rows.
    if let Ok(t) = Table::read(&run.join("summary.csv"), Options::HEADER) {
        let order: Vec<&String> = t.rows.iter().filter_map(|r| r.fields.last()).collect();
        names.sort_by_key(|n| order.iter().position(|o| *o == n).unwrap_or(usize::MAX));
    }
    if names.is_empty() {
        return Err(format!(
            "{}: the sweep has no finished cases",
            run.display()
        ));
    }
    names
        .into_iter()
        .map(|n| {
            let d = cases.join(&n);
            load_case(n, &d)
        })
        .collect()
}

/// The experiment imported into `dir`.
pub fn load_experiment(dir: &Path) -> Result<Experiment> {
    let src = dir.join("source.json");
    if !src.is_file() {
        return Err(format!(
            "{}: not an experiment directory (no source.json; write one with `regolith \
             experiment import`)",
            dir.display()
        ));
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

/// The quantities `e` shares with `c` (its columns but `t` and `*_std`, in its order).
fn shared(c: &Case, e: &Experiment) -> Vec<String> {
    e.series
        .columns
        .iter()
        .filter(|q| *q != "t" && !q.ends_with("_std") && c.series.get(q).is_some())
        .cloned()
        .collect()
}

/// Kinds first: a wheel run against a pendulum log is a mistake, whatever the columns; then
/// every pair must share a quantity.
fn check_pairs(cases: &[Case], exps: &[Experiment]) -> Result<()> {
    for c in cases {
        for e in exps {
            if let Some(bed) = e.bed.as_deref().filter(|b| *b != c.kind) {
                return Err(format!(
                    "{} is a {bed} experiment ({} log) but {} is a {} run: compare an \
                     experiment with a run of its bed",
                    e.dir.display(),
                    e.kind,
                    c.dir.display(),
                    c.kind
                ));
            }
            if shared(c, e).is_empty() {
                return Err(format!(
                    "{} and {} share no quantity (experiment columns: {}; run columns: {})",
                    e.dir.display(),
                    c.dir.display(),
                    e.series.columns.join(", "),
                    c.series.columns.join(", ")
                ));
            }
        }
    }
    Ok(())
}

/// The alignment: `asked`, else impact where the run and every experiment have one, else
/// start. Impact asked for where one lacks it is an error naming who.
fn alignment(asked: Option<Align>, cases: &[Case], exps: &[Experiment]) -> Result<Align> {
    let has_impact =
        cases.iter().all(|c| c.impact.is_some()) && exps.iter().all(|e| e.impact.is_some());
    match asked {
        Some(Align::Impact) if !has_impact => {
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
            Err(format!("--align impact: {who}; use --align start"))
        }
        Some(x) => Ok(x),
        None if has_impact => Ok(Align::Impact),
        None => Ok(Align::Start),
    }
}

/// The samples of (t, y) inside `w` (all of them without one).
fn in_window(t: &[f64], y: &[f64], w: Option<(f64, f64)>) -> (Vec<f64>, Vec<f64>) {
    t.iter()
        .zip(y)
        .filter(|(x, _)| w.is_none_or(|(a, b)| **x >= a && **x <= b))
        .map(|(x, v)| (*x, *v))
        .unzip()
}

/// Compares the run or sweep at `run` with the experiments in `experiments`, aligned as
/// `align` asks (see [`Align`]) over `window` on the aligned axis (default: the span both
/// cover). Errors are bad input: a missing or foreign directory, a bed mismatch, no shared
/// quantity, no impact time to align on, or too few samples.
pub fn compare_dirs(
    run: &Path,
    experiments: &[PathBuf],
    align: Option<Align>,
    window: Option<(f64, f64)>,
) -> Result<Comparison> {
    let cases = cases(run)?;
    let exps = experiments
        .iter()
        .map(|d| load_experiment(d))
        .collect::<Result<Vec<_>>>()?;
    check_pairs(&cases, &exps)?;
    let align = alignment(align, &cases, &exps)?;
    let mut out = Comparison {
        run: run.to_path_buf(),
        align,
        window,
        cases: Vec::new(),
        experiments: Vec::new(),
        quantities: Vec::new(),
        rows: Vec::new(),
        panels: Vec::new(),
    };
    for c in &cases {
        // Panels in the order of first appearance of each quantity.
        let mut qs: Vec<String> = Vec::new();
        for q in exps.iter().flat_map(|e| shared(c, e)) {
            if !qs.contains(&q) {
                qs.push(q);
            }
        }
        for q in qs {
            if !out.quantities.contains(&q) {
                out.quantities.push(q.clone());
            }
            let panel = out.panel(c, &exps, &q)?;
            out.panels.push(panel);
        }
    }
    out.cases = cases;
    out.experiments = exps;
    Ok(out)
}

impl Comparison {
    /// `t` shifted to the aligned axis (`impact`: the series' impact time, if any).
    fn shift(&self, t: &[f64], impact: Option<f64>) -> Vec<f64> {
        let anchor = match self.align {
            Align::Impact => impact.unwrap_or(t[0]),
            Align::Start => t[0],
        };
        t.iter().map(|x| x - anchor).collect()
    }

    /// Quantity `q` of case `c` against every experiment that has it: its rows (added to
    /// `self`) and its panel, which shows the compared window (the first experiment's, by
    /// default).
    fn panel(&mut self, c: &Case, exps: &[Experiment], q: &str) -> Result<Panel> {
        let ct = self.shift(c.series.get("t").unwrap_or(&[]), c.impact);
        let dem_y = c.series.get(q).unwrap_or(&[]);
        let mut curves = Vec::new();
        let mut shown = self.window;
        for e in exps {
            let Some(ey) = e.series.get(q) else { continue };
            let et = self.shift(e.series.get("t").unwrap_or(&[]), e.impact);
            let m = compare(&ct, dem_y, &et, ey, self.window)
                .map_err(|m| format!("{} vs {}, {q}: {m}", c.dir.display(), e.dir.display()))?;
            let w = *shown.get_or_insert(m.window);
            self.rows.push(Row {
                case: c.name.clone(),
                experiment: e.name.clone(),
                quantity: q.to_string(),
                metrics: m,
            });
            let (t, y) = in_window(&et, ey, Some(w));
            let std = e
                .series
                .get(&format!("{q}_std"))
                .map(|s| in_window(&et, s, Some(w)).1);
            curves.push(Curve {
                label: e.name.clone(),
                t,
                y,
                std,
            });
        }
        let (t, y) = in_window(&ct, dem_y, shown);
        Ok(Panel {
            quantity: q.to_string(),
            case: c.name.clone(),
            dem: Curve {
                label: "DEM".into(),
                t,
                y,
                std: None,
            },
            experiments: curves,
        })
    }

    /// `compare.csv`: [`CSV_HEADER`], then one line per row.
    pub fn csv(&self) -> String {
        let mut csv = format!("{CSV_HEADER}\n");
        for r in &self.rows {
            let m = &r.metrics;
            csv += &format!(
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                r.case,
                r.experiment,
                r.quantity,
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
        }
        csv
    }

    /// `compare.json`: the run, cases, experiments, alignment, window, the definitions of
    /// the figures and one object per row (non-finite figures as null).
    pub fn summary(&self) -> Value {
        let f = |v: f64| if v.is_finite() { v.into() } else { Value::Null };
        let rows: Vec<Value> = self
            .rows
            .iter()
            .map(|r| {
                let m = &r.metrics;
                json!({
                    "case": r.case, "experiment": r.experiment, "quantity": r.quantity,
                    "window": [f(m.window.0), f(m.window.1)], "samples": m.samples,
                    "dem_peak": f(m.dem_peak), "dem_peak_time": f(m.dem_peak_time),
                    "exp_peak": f(m.exp_peak), "exp_peak_time": f(m.exp_peak_time),
                    "peak_ratio": f(m.peak_ratio), "peak_offset": f(m.peak_offset),
                    "rms": f(m.rms), "pearson_r": f(m.pearson_r),
                })
            })
            .collect();
        json!({
            "run": self.run.display().to_string(),
            "cases": self.cases.iter().map(|c| json!({"case": c.name, "kind": c.kind,
                "impact_time": c.impact, "dir": c.dir.display().to_string()}))
                .collect::<Vec<_>>(),
            "experiments": self.experiments.iter().map(|e| json!({"name": e.name,
                "kind": e.kind, "bed": e.bed, "impact_time": e.impact,
                "dir": e.dir.display().to_string()})).collect::<Vec<_>>(),
            "align": self.align.name(),
            "window": self.window.map(|(a, b)| vec![a, b]),
            "definitions": "peak_ratio = DEM peak / experiment peak in the window; peak_offset = \
                            DEM peak time - experiment peak time [s]; rms and pearson_r of the \
                            DEM interpolated onto the experiment's samples in the window",
            "metrics": rows,
        })
    }
}
