//! A sweep directory's page data: the cases' table, the varied keys, and each case's own
//! page (written beside the case, linked from the table).

use crate::{table, Problem};
use serde_json::{json, Value};
use std::path::Path;

/// The page content of the sweep in `dir`.
pub fn page(dir: &Path, problems: &mut Vec<Problem>) -> (Value, String) {
    let plan = crate::read_toml(dir, "sweep.toml", true, problems);
    let summary = table::read(dir, "summary.csv", true, problems);
    let mut vary: Vec<String> = plan
        .as_ref()
        .and_then(|p| p.get("vary"))
        .and_then(|v| v.as_table())
        .map(|t| dotted_keys(t, ""))
        .unwrap_or_default();
    if let Some(t) = &summary {
        vary.retain(|k| t.columns.contains(k));
        vary.sort_by_key(|k| t.columns.iter().position(|c| c == k));
        if vary.is_empty() {
            // Without the plan, the key columns are those before the figures: the dotted ones.
            vary = t
                .columns
                .iter()
                .filter(|c| c.contains('.'))
                .cloned()
                .collect();
        }
    }
    let mut pages = Vec::new();
    if let Some(names) = summary.as_ref().and_then(|t| {
        let k = t.columns.iter().position(|c| c == "case")?;
        Some(t.cells[k].clone())
    }) {
        for name in names.iter().filter_map(Value::as_str) {
            let case = dir.join("cases").join(name);
            if !case.is_dir() {
                problems.push(Problem::new(&format!("cases/{name}"), "is missing"));
                continue;
            }
            match crate::write(&case) {
                Ok(w) => {
                    problems.extend(w.problems.into_iter().map(|p| Problem {
                        file: format!("cases/{name}/{}", p.file),
                        message: p.message,
                    }));
                    pages.push(json!(name));
                }
                Err(crate::Error::NotReportable(m) | crate::Error::Write(m)) => {
                    problems.push(Problem::new(&format!("cases/{name}"), m))
                }
            }
        }
    }
    let data = json!({
        "vary": vary,
        "summary": summary.map(|t| t.to_json()),
        "case_pages": pages,
    });
    (data, String::new())
}

/// The dotted names of a `[vary]` table (`"wheel.lug_length"` or `wheel.lug_length`).
fn dotted_keys(t: &toml::Table, prefix: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (k, v) in t {
        let name = format!("{prefix}{k}");
        match v {
            toml::Value::Table(inner) => out.extend(dotted_keys(inner, &format!("{name}."))),
            _ => out.push(name),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn vary_keys_quoted_or_dotted() {
        let t: toml::Table = "\"a.b\" = [1]\nc.d = [2]\ne = [3]".parse().unwrap();
        assert_eq!(super::dotted_keys(&t, ""), ["a.b", "c.d", "e"]);
    }
}
