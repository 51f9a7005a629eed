//! A comparison's page data (`regolith compare`): each quantity's DEM curves and experiment
//! means with their repeats' band (mean +- std), on the comparison's aligned time axis, and
//! the metrics of `compare.json`.

use crate::{table, Problem};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// The page content of the comparison in `dir`.
pub fn page(dir: &Path, problems: &mut Vec<Problem>) -> (Value, String) {
    let Some(c) = crate::read_json(dir, "compare.json", true, problems) else {
        return (json!({}), String::new());
    };
    let align = c
        .get("align")
        .and_then(Value::as_str)
        .unwrap_or("start")
        .to_string();
    let list = |k: &str| {
        c.get(k)
            .and_then(Value::as_array)
            .cloned()
            .unwrap_or_default()
    };
    let metrics = list("metrics");
    let mut quantities: Vec<String> = Vec::new();
    for m in &metrics {
        if let Some(q) = m.get("quantity").and_then(Value::as_str) {
            if !quantities.iter().any(|x| x == q) {
                quantities.push(q.to_string());
            }
        }
    }
    let series = |v: &Value, problems: &mut Vec<Problem>| {
        let name = v
            .get("case")
            .or(v.get("name"))
            .and_then(Value::as_str)
            .unwrap_or("?");
        let d = v.get("dir").and_then(Value::as_str).map(|d| locate(dir, d));
        let t = d.and_then(|d| table::read(&d, "timeseries.csv", true, problems));
        let shift = match (align.as_str(), v.get("impact_time").and_then(Value::as_f64)) {
            ("impact", Some(t0)) => t0,
            _ => t
                .as_ref()
                .and_then(|t| t.numbers("t")?.first().copied())
                .unwrap_or(0.0),
        };
        (name.to_string(), t, shift)
    };
    let cases: Vec<_> = list("cases").iter().map(|v| series(v, problems)).collect();
    let exps: Vec<_> = list("experiments")
        .iter()
        .map(|v| series(v, problems))
        .collect();
    let curve = |t: &table::Table, shift: f64, col: &str| -> Option<Value> {
        let x: Vec<f64> = t.numbers("t")?.iter().map(|v| v - shift).collect();
        Some(json!([x, t.numbers(col)?]))
    };
    let panels: Vec<Value> = quantities
        .iter()
        .map(|q| {
            let dem: Vec<Value> = cases
                .iter()
                .filter_map(|(n, t, s)| Some(json!({"name": n, "xy": curve(t.as_ref()?, *s, q)?})))
                .collect();
            let exp: Vec<Value> = exps
                .iter()
                .filter_map(|(n, t, s)| {
                    let t = t.as_ref()?;
                    Some(json!({"name": n, "xy": curve(t, *s, q)?,
                        "std": t.numbers(&format!("{q}_std"))}))
                })
                .collect();
            json!({"quantity": q, "label": regolith_viz::plot::label_of(q), "dem": dem, "exp": exp})
        })
        .collect();
    let data = json!({
        "align": align, "window": c.get("window"), "definitions": c.get("definitions"),
        "metrics": metrics, "panels": panels,
    });
    (data, String::new())
}

/// A directory named in `compare.json`: as written (relative to where compare ran), else
/// relative to the comparison directory or its parent.
fn locate(dir: &Path, name: &str) -> PathBuf {
    let p = PathBuf::from(name);
    [p.clone(), dir.join(name), dir.join("..").join(name)]
        .into_iter()
        .find(|c| c.is_dir())
        .unwrap_or(p)
}
