//! CSV tables of a run directory as the page's JSON: columns of numbers, or of text where a
//! column holds names (a sweep's `case`, a calibration's `phase`). Every CSV the report reads
//! goes through [`read`], so a shared reader can replace this one in one place.

use crate::Problem;
use serde_json::{json, Value};
use std::path::Path;

/// A CSV table: its header and its columns.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// `cells[column][row]`: numbers where a column parses as numbers, else text.
    pub cells: Vec<Vec<Value>>,
}

impl Table {
    /// Rows.
    pub fn rows(&self) -> usize {
        self.cells.first().map_or(0, Vec::len)
    }

    /// The numbers of column `name` (NaN for text and empty cells).
    pub fn numbers(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(
            self.cells[k]
                .iter()
                .map(|v| v.as_f64().unwrap_or(f64::NAN))
                .collect(),
        )
    }

    /// `{"columns": [...], "data": [[column values]...]}` for the page.
    pub fn to_json(&self) -> Value {
        json!({ "columns": self.columns, "data": self.cells })
    }
}

/// Parses CSV text (no quoted fields: regolith writes none). A number cell becomes a JSON
/// number (NaN and infinities `null`), any other a string.
pub fn parse(file: &str, text: &str) -> Result<Table, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let Some((_, header)) = lines.next() else {
        return Err(format!("{file} is empty (expected a header line)"));
    };
    let columns: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
    let mut cells = vec![Vec::new(); columns.len()];
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != columns.len() {
            return Err(format!(
                "line {}: {} fields, expected {} ({})",
                n + 1,
                fields.len(),
                columns.len(),
                columns.join(",")
            ));
        }
        for (k, f) in fields.iter().enumerate() {
            cells[k].push(match f.parse::<f64>() {
                Ok(x) => json!(x),
                Err(_) => Value::String(f.to_string()),
            });
        }
    }
    Ok(Table { columns, cells })
}

/// `dir/name` as a table, or a problem (also when absent and `required`).
pub fn read(dir: &Path, name: &str, required: bool, problems: &mut Vec<Problem>) -> Option<Table> {
    let text = crate::read_text(dir, name, required, problems)?;
    match parse(name, &text) {
        Ok(t) if t.rows() == 0 => {
            problems.push(Problem::new(name, "has a header but no rows"));
            None
        }
        Ok(t) => Some(t),
        Err(m) => {
            problems.push(Problem::new(name, m));
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_names_and_bad_rows() {
        let t = parse("s.csv", "a,case\n1,x\nNaN,y\n").unwrap();
        assert_eq!(t.rows(), 2);
        assert_eq!(t.cells[0][0], json!(1.0));
        // serde_json writes NaN as null.
        assert_eq!(t.cells[0][1], Value::Null);
        assert_eq!(t.cells[1][1], json!("y"));
        assert!(t.numbers("a").unwrap()[1].is_nan());
        let e = parse("s.csv", "a,b\n1\n").unwrap_err();
        assert!(e.contains("line 2: 1 fields, expected 2"), "{e}");
        assert!(parse("s.csv", "\n").is_err());
    }
}
