//! A table of named columns (`t` first) as `timeseries.csv` holds it: the importer's output and
//! what `compare` reads from run and experiment directories.

use super::Result;
use regolith_formats::{Options, Table, Values};
use std::fmt::Write as _;

/// Named columns of equal length.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Column names.
    pub columns: Vec<String>,
    /// Values, `data[column][row]`.
    pub data: Vec<Vec<f64>>,
}

impl Series {
    /// Adds a column.
    pub fn push(&mut self, name: &str, values: Vec<f64>) {
        self.columns.push(name.to_string());
        self.data.push(values);
    }

    /// The values of column `name`.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(&self.data[k])
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// CSV text: a header and one line per row (shortest round-trip numbers).
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in 0..self.len() {
            for (k, c) in self.data.iter().enumerate() {
                if k > 0 {
                    s.push(',');
                }
                let _ = write!(s, "{}", c[r]);
            }
            s.push('\n');
        }
        s
    }

    /// Parses CSV text of `file` (regolith-formats' reader; names, then numbers or `NaN`),
    /// `t` required.
    pub fn parse(file: &str, text: &str) -> Result<Series> {
        let t = Table::parse(file, text, Options::HEADER)?;
        if t.header_line.is_none() {
            return Err(format!("{file} is empty (expected a header line)"));
        }
        t.check_names()?;
        let rows = t.numbers(Values::FiniteOrNan)?;
        let columns = t.headers;
        let data = (0..columns.len())
            .map(|k| rows.iter().map(|r| r[k]).collect())
            .collect();
        let s = Series { columns, data };
        let Some(t) = s.get("t") else {
            return Err(format!("{file}: no `t` column"));
        };
        if t.len() < 2 {
            return Err(format!("{file}: fewer than 2 rows"));
        }
        if let Some(i) = t.windows(2).position(|w| w[1] <= w[0] || w[1].is_nan()) {
            return Err(format!(
                "{file}: t goes backwards or repeats at row {}",
                i + 2
            ));
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_through_csv() {
        let mut s = Series::default();
        s.push("t", vec![0.0, 0.001, 0.002]);
        s.push("torque", vec![0.1, 0.478, f64::NAN]);
        let back = Series::parse("x.csv", &s.to_csv()).unwrap();
        assert_eq!(back.columns, s.columns);
        assert_eq!(back.get("torque").unwrap()[1], 0.478);
        assert!(back.get("torque").unwrap()[2].is_nan());
        assert!(Series::parse("y.csv", "t,a\n0,1\n0,2\n").is_err());
        let e = Series::parse("z.csv", "t,a\n0,1\n1,inf\n").unwrap_err();
        assert_eq!(
            e,
            "z.csv line 3, column 2: a = `inf`: expected a finite number"
        );
    }
}
