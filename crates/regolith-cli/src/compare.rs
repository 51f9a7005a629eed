//! `regolith compare RUN_DIR EXPERIMENT_DIR...`: a DEM run (or every case of a sweep) beside
//! imported experiments on shared, aligned time axes. regolith-io `experiment::compare` does
//! the comparison (per quantity the peak ratio, the peak time offset, the RMS difference and
//! Pearson's r); this module draws `compare.png` (regolith-viz `compare_plot`) and writes it
//! with `compare.json` and `compare.csv` through a staging folder.

use crate::CliError;
use regolith_io::experiment::compare::{compare_dirs, Align, Curve, Row};
use regolith_io::output::RunDir;
use regolith_viz::compare_plot::{figure, ComparePanel};
use std::path::PathBuf;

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

fn input(m: String) -> CliError {
    CliError::Input(m)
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

/// The viz curve of a comparison's curve.
fn curve(c: &Curve) -> regolith_viz::compare_plot::Curve {
    regolith_viz::compare_plot::Curve {
        label: c.label.clone(),
        t: c.t.clone(),
        y: c.y.clone(),
        std: c.std.clone(),
    }
}

/// Runs `regolith compare`.
pub fn cmd_compare(a: &CompareArgs) -> Result<(), CliError> {
    let out = a.out.clone().unwrap_or_else(|| a.run_dir.join("compare"));
    crate::outdir::check_compare_out(&out)?;
    let window = a.window.as_deref().map(parse_window).transpose()?;
    let align = a.align.map(|x| match x {
        AlignAt::Impact => Align::Impact,
        AlignAt::Start => Align::Start,
    });
    let cmp = compare_dirs(&a.run_dir, &a.experiments, align, window).map_err(input)?;
    let panels: Vec<ComparePanel> = cmp
        .panels
        .iter()
        .map(|p| ComparePanel {
            quantity: p.quantity.clone(),
            case: p.case.clone(),
            dem: curve(&p.dem),
            experiments: p.experiments.iter().map(curve).collect(),
        })
        .collect();
    let title = format!(
        "{} vs {}",
        a.run_dir.display(),
        cmp.experiments
            .iter()
            .map(|e| e.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    // A single run: panels side by side; a sweep: one row per case.
    let cols = if cmp.cases.len() == 1 {
        panels.len().min(3)
    } else {
        cmp.quantities.len()
    };
    let png = figure(&title, &panels, cmp.align.axis_label(), cols)
        .png()
        .map_err(|e| CliError::Runtime(format!("cannot encode compare.png: {e}")))?;
    let summary = cmp.summary();
    let runtime =
        |e: std::io::Error| CliError::Runtime(format!("cannot write {}: {e}", out.display()));
    let dir = RunDir::create(&out).map_err(runtime)?;
    let text = serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n";
    std::fs::write(dir.path().join("compare.json"), text).map_err(runtime)?;
    std::fs::write(dir.path().join("compare.csv"), cmp.csv()).map_err(runtime)?;
    std::fs::write(dir.path().join("compare.png"), png).map_err(runtime)?;
    let done = dir.commit().map_err(runtime)?;
    if !a.quiet {
        print_table(&cmp.rows);
        outln!("wrote {}", done.display());
    }
    Ok(())
}

/// The figures of each row, one line each.
fn print_table(rows: &[Row]) {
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
    // As compare.json holds them: a non-finite figure is null there, NaN here.
    let g = |v: f64| if v.is_finite() { v } else { f64::NAN };
    for r in rows {
        let m = &r.metrics;
        outln!(
            "{:<20} {:<16} {:<20} {:>11.4} {:>11.4} {:>11.4e} {:>8.4}",
            r.case,
            r.experiment,
            r.quantity,
            g(m.peak_ratio),
            g(m.peak_offset),
            g(m.rms),
            g(m.pearson_r)
        );
    }
}
