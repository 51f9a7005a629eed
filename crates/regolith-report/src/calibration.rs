//! A calibration's or design optimisation's page data: the history (convergence, parameter
//! paths, loss profiles are drawn from it on the page), the report text, and the best case
//! beside its targets.

use crate::{table, Problem};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// The page content of the calibration in `dir`.
pub fn page(dir: &Path, problems: &mut Vec<Problem>) -> (Value, String) {
    let history = table::read(dir, "history.csv", true, problems);
    let report = crate::read_text(dir, "report.txt", false, problems);
    let plan = crate::read_toml(dir, "plan.toml", false, problems);
    let (what, parameters) = match &history {
        Some(h) => {
            let what = if h.columns.iter().any(|c| c == "objective") {
                "objective"
            } else {
                "loss"
            };
            let start = h
                .columns
                .iter()
                .position(|c| c == "phase")
                .map_or(0, |k| k + 1);
            let end = h.columns.iter().position(|c| c == what).unwrap_or(start);
            (what, h.columns[start..end.max(start)].to_vec())
        }
        None => ("loss", Vec::new()),
    };
    let best = best_case(dir);
    let targets = plan
        .as_ref()
        .map(|p| targets(dir, p, best.as_deref(), problems))
        .unwrap_or_default();
    // A design's objective is maximised unless `[objective] sense = "min"`.
    let maximise = what == "objective"
        && plan
            .as_ref()
            .and_then(|p| {
                p.get("objective")?
                    .get("sense")?
                    .as_str()
                    .map(|s| s != "min")
            })
            .unwrap_or(true);
    let data = json!({
        "what": what,
        "maximise": maximise,
        "parameters": parameters,
        "history": history.map(|h| h.to_json()),
        "report_txt": report,
        "best_case": best.map(|b| b.strip_prefix(dir).unwrap_or(&b).display().to_string()),
        "targets": targets,
    });
    (data, String::new())
}

/// The case directory of the best candidate: the one whose resolved scenario is `best.toml`.
fn best_case(dir: &Path) -> Option<PathBuf> {
    let best = std::fs::read(dir.join("best.toml")).ok()?;
    let mut gens: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("gen-"))
        })
        .collect();
    gens.sort();
    gens.iter().find_map(|g| {
        std::fs::read_dir(g.join("cases"))
            .ok()?
            .flatten()
            .find_map(|c| {
                let s = std::fs::read(c.path().join("scenario.toml")).ok()?;
                (s == best).then(|| c.path())
            })
    })
}

/// Each `[[target]]` of the plan with the best case's value: a summary figure beside its
/// target value, or a series beside the experiment's.
fn targets(
    dir: &Path,
    plan: &toml::Table,
    best: Option<&Path>,
    problems: &mut Vec<Problem>,
) -> Vec<Value> {
    let list = plan
        .get("target")
        .and_then(|v| v.as_array())
        .cloned()
        .unwrap_or_default();
    let summary = best.and_then(|b| crate::read_json(b, "summary.json", false, &mut Vec::new()));
    let best_series = best.and_then(|b| table::read(b, "timeseries.csv", false, &mut Vec::new()));
    let mut out = Vec::new();
    for t in list {
        let get = |k: &str| t.get(k).and_then(|v| v.as_str()).map(str::to_string);
        if let Some(name) = get("summary") {
            let best_value = summary.as_ref().and_then(|s| s.get(&name)).cloned();
            out.push(
                json!({"summary": name, "value": t.get("value").and_then(|v| v.as_float()),
                "best": best_value}),
            );
        } else if let (Some(exp), Some(column)) = (get("experiment"), get("column")) {
            let dem_column = get("dem_column").unwrap_or_else(|| column.clone());
            let exp_series = experiment(dir, &exp, problems);
            let curve = |t: &Option<table::Table>, c: &str| {
                t.as_ref()
                    .and_then(|t| Some(json!([t.numbers("t")?, t.numbers(c)?])))
            };
            out.push(
                json!({"column": column, "dem_column": dem_column, "experiment": exp,
                "exp": curve(&exp_series, &column), "dem": curve(&best_series, &dem_column)}),
            );
        }
    }
    out
}

/// An experiment's `timeseries.csv` named by the plan (a directory or the file; relative to
/// the calibration directory, or to the working directory as the plan was run).
fn experiment(dir: &Path, name: &str, problems: &mut Vec<Problem>) -> Option<table::Table> {
    for base in [dir.to_path_buf(), PathBuf::from("."), dir.join("..")] {
        let p = base.join(name);
        let (d, f) = if p.is_dir() {
            (p, "timeseries.csv".to_string())
        } else if p.is_file() {
            let f = p.file_name()?.to_string_lossy().into_owned();
            (p.parent()?.to_path_buf(), f)
        } else {
            continue;
        };
        return table::read(&d, &f, true, problems);
    }
    problems.push(Problem::new(
        name,
        "the experiment of a target is not found",
    ));
    None
}
