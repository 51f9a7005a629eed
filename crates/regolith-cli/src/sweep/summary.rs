//! `summary.csv` of a sweep and the charts of each metric against each varied key, built only
//! from what the case directories hold (so a single process, a resumed one and `--collect`
//! after shards write the same bytes).

use super::plot::{Chart, Series};
use regolith_io::sweep::{value_label, value_number, Case, Mode, SweepSpec};
use serde_json::{Map, Value};

/// Figures of `summary.json` that depend on the machine or on how the case was run, not on the
/// scenario: left out of `summary.csv`, whose rows are the same whatever `--jobs`, `--threads`
/// or `--shard`. `scenario` and `name` are text (the case name is the last column).
pub const RUN_DEPENDENT: [&str; 5] = [
    "scenario",
    "name",
    "wall_seconds",
    "threads",
    "grain_steps_per_second",
];

/// One cell of the table.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A number and its text (as written in `summary.json`).
    Num(f64, String),
    /// Text (booleans, string values).
    Text(String),
    /// No value (a metric this case does not report).
    Empty,
}

impl Cell {
    fn text(&self) -> &str {
        match self {
            Cell::Num(_, t) | Cell::Text(t) => t,
            Cell::Empty => "",
        }
    }
    fn number(&self) -> Option<f64> {
        match self {
            Cell::Num(x, _) => Some(*x),
            _ => None,
        }
    }
}

/// The summary table: varied keys, then every metric, then the case directory name.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// How many leading columns are varied keys.
    pub varied: usize,
    /// Rows in plan order (finished cases only).
    pub rows: Vec<Vec<Cell>>,
    /// Plan position of each row.
    pub case_index: Vec<usize>,
}

/// A number as `timeseries.csv` writes it: shortest round-trip text, plain in [1e-4, 1e15),
/// scientific otherwise, so that every float of `summary.csv` parses back to its exact f64.
fn num_cell(x: f64) -> Cell {
    Cell::Num(x, regolith_io::output::csv::number_text(x))
}

fn value_cell(v: &toml::Value) -> Cell {
    match (v, value_number(v)) {
        (toml::Value::Float(x), _) => num_cell(*x),
        (_, Some(x)) => Cell::Num(x, value_label(v)),
        (_, None) => Cell::Text(value_label(v)),
    }
}

impl Table {
    /// The table of `finished` cases (each with its parsed `summary.json`), in plan order.
    pub fn build(spec: &SweepSpec, finished: &[(&Case, Map<String, Value>)]) -> Table {
        let mut metrics: Vec<String> = Vec::new();
        for (_, summary) in finished {
            for (k, v) in summary {
                let scalar = v.is_number() || v.is_boolean();
                if scalar && !RUN_DEPENDENT.contains(&k.as_str()) && !metrics.contains(k) {
                    metrics.push(k.clone());
                }
            }
        }
        let mut columns: Vec<String> = spec.vary.iter().map(|(k, _)| k.clone()).collect();
        let varied = columns.len();
        columns.extend(metrics.iter().cloned());
        columns.push("case".into());
        let mut rows = Vec::new();
        let mut case_index = Vec::new();
        for (case, summary) in finished {
            let mut row: Vec<Cell> = case.values.iter().map(|(_, v)| value_cell(v)).collect();
            for m in &metrics {
                row.push(match summary.get(m) {
                    Some(Value::Number(n)) => match n.as_f64() {
                        // Integers as written (beyond 2^53 an f64 would round them).
                        Some(x) if n.is_f64() => num_cell(x),
                        x => Cell::Num(x.unwrap_or(f64::NAN), n.to_string()),
                    },
                    Some(Value::Bool(b)) => Cell::Text(b.to_string()),
                    _ => Cell::Empty,
                });
            }
            row.push(Cell::Text(case.name.clone()));
            rows.push(row);
            case_index.push(case.index);
        }
        Table {
            columns,
            varied,
            rows,
            case_index,
        }
    }

    /// The table as CSV (RFC 4180 quoting where a field needs it).
    pub fn to_csv(&self) -> String {
        fn field(s: &str) -> String {
            if s.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", s.replace('"', "\"\""))
            } else {
                s.to_string()
            }
        }
        let mut out = String::new();
        let header: Vec<String> = self.columns.iter().map(|c| field(c)).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|c| field(c.text())).collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    /// Metric columns worth a chart: not bookkeeping, numeric in every row that has them, and
    /// not the same in every row.
    fn plotted_metrics(&self) -> Vec<usize> {
        (self.varied..self.columns.len() - 1)
            .filter(|&c| !super::plot::is_bookkeeping(&self.columns[c]))
            .filter(|&c| {
                let nums: Vec<f64> = self.rows.iter().filter_map(|r| r[c].number()).collect();
                let all_numeric = self
                    .rows
                    .iter()
                    .all(|r| matches!(r[c], Cell::Num(..) | Cell::Empty));
                all_numeric && nums.len() >= 2 && nums.iter().any(|x| *x != nums[0])
            })
            .collect()
    }

    /// One chart per (metric, varied key): the metric against the key, one line per
    /// combination of the other keys' values in a grid (Fig. 3.17), one line in a zip.
    /// Returns (file stem, chart).
    pub fn charts(&self, spec: &SweepSpec) -> Vec<(String, Chart)> {
        let mut out = Vec::new();
        for (kx, (key, values)) in spec.vary.iter().enumerate() {
            let numeric_x = values.iter().all(|v| value_number(v).is_some());
            let categories: Vec<String> = values.iter().map(value_label).collect();
            let x_of = |cell: &Cell| -> Option<f64> {
                if numeric_x {
                    cell.number()
                } else {
                    categories
                        .iter()
                        .position(|c| c == cell.text())
                        .map(|p| p as f64)
                }
            };
            // Line label of a row: the other varied keys' values (grid only).
            let group_of = |row: &[Cell]| -> String {
                if spec.mode == Mode::Zip {
                    return String::new();
                }
                (0..self.varied)
                    .filter(|&k| k != kx)
                    .map(|k| format!("{}={}", short(&self.columns[k]), row[k].text()))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            for &m in &self.plotted_metrics() {
                let mut series: Vec<Series> = Vec::new();
                for row in &self.rows {
                    let (Some(x), Some(y)) = (x_of(&row[kx]), row[m].number()) else {
                        continue;
                    };
                    let label = group_of(row);
                    match series.iter_mut().find(|s| s.label == label) {
                        Some(s) => s.points.push((x, y)),
                        None => series.push(Series {
                            label,
                            points: vec![(x, y)],
                        }),
                    }
                }
                if series.is_empty() {
                    continue;
                }
                let metric = &self.columns[m];
                out.push((
                    format!("{metric}_vs_{key}"),
                    Chart {
                        title: format!("{metric} vs {key}"),
                        x_label: super::plot::axis_label(key),
                        y_label: super::plot::axis_label(metric),
                        x_categories: (!numeric_x).then(|| categories.clone()),
                        series,
                    },
                ));
            }
        }
        out
    }
}

/// The last part of a dotted key.
fn short(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(json: &str) -> Map<String, Value> {
        serde_json::from_str(json).unwrap()
    }

    #[test]
    fn table_has_varied_keys_then_metrics_and_charts_one_line_per_other_value() {
        let spec = SweepSpec::from_toml(
            "base = 'wheel'\n[vary]\ncontrol.slip = [0.1, 0.3]\nwheel.lug_length = [0.01, 0.015]\n",
            "t",
        )
        .unwrap();
        let cases = spec.cases().unwrap();
        let finished: Vec<(&Case, Map<String, Value>)> = cases
            .iter()
            .map(|c| {
                let s = value_number(&c.values[0].1).unwrap();
                let l = value_number(&c.values[1].1).unwrap();
                let json = format!(
                    "{{\"scenario\": \"wheel\", \"grains\": 10, \"wall_seconds\": 1.5, \
                     \"mean_gross_traction\": {}, \"settle_rested\": true, \"threads\": 2}}",
                    s * 100.0 + l
                );
                (c, summary(&json))
            })
            .collect();
        let t = Table::build(&spec, &finished);
        assert_eq!(
            t.columns,
            [
                "control.slip",
                "wheel.lug_length",
                "grains",
                "mean_gross_traction",
                "settle_rested",
                "case"
            ]
        );
        let csv = t.to_csv();
        assert_eq!(csv.lines().count(), 5);
        assert_eq!(
            csv.lines().nth(2).unwrap(),
            "0.1,0.015,10,10.015,true,slip=0.1_lug_length=0.015"
        );
        let charts = t.charts(&spec);
        // Only mean_gross_traction varies: one chart per varied key.
        assert_eq!(charts.len(), 2);
        assert_eq!(charts[0].0, "mean_gross_traction_vs_control.slip");
        let labels: Vec<&str> = charts[0]
            .1
            .series
            .iter()
            .map(|s| s.label.as_str())
            .collect();
        assert_eq!(labels, ["lug_length=0.01", "lug_length=0.015"]);
        assert_eq!(charts[0].1.series[1].points, [(0.1, 10.015), (0.3, 30.015)]);
        assert_eq!(charts[1].1.series.len(), 2);
    }

    /// Exact decimal-to-f64 parse of a JSON number's text (Rust's parser is correctly
    /// rounded), independent of the JSON parser under test.
    fn json_numbers(json: &str) -> Vec<f64> {
        json.split(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
            .filter(|t| t.contains(|c: char| c.is_ascii_digit()))
            .map(|t| t.parse().unwrap())
            .collect()
    }

    #[test]
    fn every_float_of_summary_csv_is_the_exact_f64_of_summary_json() {
        let spec = SweepSpec::from_toml(
            "base = 'wheel'\n[vary]\ncontrol.slip = [0.1, 0.30000000000000004, 1e-5]\n",
            "t",
        )
        .unwrap();
        let cases = spec.cases().unwrap();
        // Floats of every magnitude with 17 significant digits, written by serde_json as a
        // run writes summary.json: the default JSON parser misses some by one unit in the
        // last place.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let mantissa = 1.0 + (state >> 11) as f64 / (1u64 << 53) as f64;
            mantissa * 10f64.powi((state % 40) as i32 - 20)
        };
        for _ in 0..20 {
            let texts: Vec<String> = cases
                .iter()
                .map(|_| {
                    let mut m = Map::new();
                    for k in 0..50 {
                        m.insert("x".repeat(k + 1), Value::from(next()));
                    }
                    serde_json::to_string(&m).unwrap()
                })
                .collect();
            // Read back as the sweep reads a case's summary.json.
            let finished: Vec<(&Case, Map<String, Value>)> = cases
                .iter()
                .zip(&texts)
                .map(|(c, j)| (c, summary(j)))
                .collect();
            let t = Table::build(&spec, &finished);
            let csv = t.to_csv();
            for ((row, json), case) in csv.lines().skip(1).zip(&texts).zip(&cases) {
                let want: Vec<f64> = json_numbers(json);
                let cells: Vec<&str> = row.split(',').collect();
                let got: Vec<f64> = cells[1..cells.len() - 1]
                    .iter()
                    .map(|c| c.parse().unwrap())
                    .collect();
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "{row}\n{json}");
                let slip: f64 = cells[0].parse().unwrap();
                assert_eq!(Some(slip), value_number(&case.values[0].1), "{row}");
            }
        }
    }

    #[test]
    fn text_values_are_categories_and_quoted_when_needed() {
        let spec = SweepSpec::from_toml(
            "base = 'wheel'\n[vary]\ncontrol.mode = ['slip', 'a,b']\n",
            "t",
        )
        .unwrap();
        let cases = spec.cases().unwrap();
        let finished: Vec<(&Case, Map<String, Value>)> = cases
            .iter()
            .zip([1.0, 2.0])
            .map(|(c, y)| (c, summary(&format!("{{\"mean_torque\": {y}}}"))))
            .collect();
        let t = Table::build(&spec, &finished);
        assert!(
            t.to_csv().contains("\"a,b\",2,mode=a-b\n"),
            "{}",
            t.to_csv()
        );
        let charts = t.charts(&spec);
        assert_eq!(charts.len(), 1);
        assert_eq!(
            charts[0].1.x_categories.as_deref(),
            Some(&["slip".to_string(), "a,b".to_string()][..])
        );
        assert_eq!(charts[0].1.series[0].points, [(0.0, 1.0), (1.0, 2.0)]);
    }

    #[test]
    fn charts_leave_bookkeeping_out_and_label_axes_with_units() {
        let spec = SweepSpec::from_toml("base = 'wheel'\n[vary]\ncontrol.slip = [0.1, 0.3]\n", "t")
            .unwrap();
        let cases = spec.cases().unwrap();
        let finished: Vec<(&Case, Map<String, Value>)> = cases
            .iter()
            .zip([1.0, 2.0])
            .map(|(c, y)| {
                let json = format!(
                    "{{\"mean_sinkage\": {y}, \"steps\": {}, \"samples\": {}, \"sim_time\": {y}}}",
                    100.0 * y,
                    10.0 * y
                );
                (c, summary(&json))
            })
            .collect();
        let charts = Table::build(&spec, &finished).charts(&spec);
        let stems: Vec<&str> = charts.iter().map(|c| c.0.as_str()).collect();
        assert_eq!(stems, ["mean_sinkage_vs_control.slip"]);
        assert_eq!(charts[0].1.x_label, "control.slip [-]");
        assert_eq!(charts[0].1.y_label, "mean_sinkage [m]");
    }
}
