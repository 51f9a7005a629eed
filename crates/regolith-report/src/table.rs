//! CSV tables of a run directory as the page's JSON: columns of numbers, or of text where a
//! column holds names (a sweep's `case`, a calibration's `phase`). Every CSV the report reads
//! goes through [`read`], on regolith-formats' reader.

use crate::Problem;
use regolith_formats::table::parse_number;
use regolith_formats::Options;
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

/// Parses CSV text through regolith-formats' reader (quoted fields such as a sweep's text
/// values, `#` comment lines). A number cell becomes a JSON number (NaN and infinities
/// `null`), any other a string.
pub fn parse(file: &str, text: &str) -> Result<Table, String> {
    let t = regolith_formats::Table::parse("", text, Options::HEADER.comments(&['#']))?;
    if t.header_line.is_none() {
        return Err(format!("{file} is empty (expected a header line)"));
    }
    t.check_width()?;
    let cells = (0..t.headers.len())
        .map(|k| {
            t.rows
                .iter()
                .map(|r| match parse_number(&r.fields[k], t.delimiter) {
                    Some(x) => json!(x),
                    None => Value::String(r.fields[k].clone()),
                })
                .collect()
        })
        .collect();
    Ok(Table {
        columns: t.headers,
        cells,
    })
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
        // A sweep's text value holding a comma comes quoted.
        let q = parse("s.csv", "mode,y,case\n\"a,b\",1,c1\n").unwrap();
        assert_eq!(
            (q.cells[0][0].clone(), q.cells[1][0].clone()),
            (json!("a,b"), json!(1.0))
        );
    }
}
