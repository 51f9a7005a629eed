//! One reader for every input table regolith reads: the `csv` crate parses the records (quoted
//! fields, CRLF, each record's line), this module adds what the tables share: a byte-order mark
//! skipped, comment lines, the delimiter sniffed from the first line, an optional header, and
//! numbers checked with messages that name the file, the line and the column.

use std::path::Path;

/// How the first line of a table is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Header {
    /// The first line names the columns.
    Required,
    /// The first line names the columns only where one of its fields is not a number:
    /// `numpy.savetxt` and MATLAB's `save -ascii` write numbers only.
    Auto,
}

/// The values a numeric field may hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Values {
    /// Finite numbers only: measured inputs.
    Finite,
    /// Finite numbers or `NaN`: regolith's own outputs write `NaN` where a value is undefined
    /// (a series before its drive starts, an unsolved contact).
    FiniteOrNan,
    /// Any number, infinities included: regolith's own outputs drawn as they are.
    Any,
}

/// The separator between fields, sniffed from the first line that is not blank or a comment:
/// the most frequent of `,`, `;` and tab outside quotes (`;` on a tie with `,`),
/// else runs of spaces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Delimiter {
    /// `,` (regolith's own files, most tools).
    Comma,
    /// `;` (spreadsheets in locales whose decimal mark is a comma; `0,5` reads as 0.5).
    Semicolon,
    /// A tab.
    Tab,
    /// One or more spaces or tabs (PEGS's centres, `numpy.savetxt`, MATLAB `save -ascii`).
    Whitespace,
}

impl Delimiter {
    fn byte(self) -> u8 {
        match self {
            Delimiter::Comma => b',',
            Delimiter::Semicolon => b';',
            Delimiter::Tab => b'\t',
            Delimiter::Whitespace => b' ',
        }
    }
}

/// How a table is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Whether the first line is a header.
    pub header: Header,
    /// Characters that start a comment line (after leading blanks); empty: no comments.
    pub comments: &'static [char],
}

impl Options {
    /// A header line, no comments (regolith's own files).
    pub const HEADER: Options = Options {
        header: Header::Required,
        comments: &[],
    };

    /// The same with comment lines starting with one of `comments`.
    pub const fn comments(self, comments: &'static [char]) -> Options {
        Options { comments, ..self }
    }
}

/// One record of a table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Its line in the file (1-based; the line it starts on).
    pub line: usize,
    /// Its fields, without surrounding blanks and quotes.
    pub fields: Vec<String>,
}

/// A table read from text: its header (if any) and its records, each with its line.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The file, as named in messages.
    pub file: String,
    /// The delimiter found.
    pub delimiter: Delimiter,
    /// Column names (empty when the table has no header line).
    pub headers: Vec<String>,
    /// Line of the header (`None` without one).
    pub header_line: Option<usize>,
    /// Records below the header; blank and comment lines are skipped.
    pub rows: Vec<Row>,
}

impl Table {
    /// Reads the table at `path` (named as `path` in messages).
    pub fn read(path: &Path, options: Options) -> Result<Table, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Table::parse(&path.display().to_string(), &text, options)
    }

    /// Parses `text` of `file` (`""`: messages start with the line, for a caller that names
    /// the file itself).
    pub fn parse(file: &str, text: &str, options: Options) -> Result<Table, String> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let text = blank_comments(text, options.comments);
        let delimiter = sniff(&text);
        let text = match delimiter {
            Delimiter::Whitespace => collapse_blanks(&text),
            _ => text,
        };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .delimiter(delimiter.byte())
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let mut records = Vec::new();
        // Lines from byte offsets: the reader's own count leaves out the blank lines.
        let bytes = text.as_bytes();
        let (mut at, mut line) = (0usize, 1usize);
        for r in reader.records() {
            let r = r.map_err(|e| match e.position() {
                Some(p) if file.is_empty() => format!("line {}: {e}", p.line()),
                Some(p) => format!("{file} line {}: {e}", p.line()),
                None => format!("{file}: {e}"),
            })?;
            if r.iter().all(str::is_empty) {
                continue;
            }
            // A record's position is where the reader stood: before the line ends and blank
            // lines it skipped.
            let mut start = r.position().map_or(at, |p| p.byte() as usize).max(at);
            while matches!(bytes.get(start), Some(b'\r' | b'\n')) {
                start += 1;
            }
            line += bytes[at..start].iter().filter(|&&b| b == b'\n').count();
            at = start;
            records.push(Row {
                line,
                fields: r.iter().map(str::to_string).collect(),
            });
        }
        let has_header = match options.header {
            Header::Required => !records.is_empty(),
            Header::Auto => records.first().is_some_and(|r| {
                r.fields
                    .iter()
                    .any(|f| parse_number(f, delimiter).is_none())
            }),
        };
        let (headers, header_line) = if has_header {
            let h = records.remove(0);
            (h.fields, Some(h.line))
        } else {
            (Vec::new(), None)
        };
        Ok(Table {
            file: file.to_string(),
            delimiter,
            headers,
            header_line,
            rows: records,
        })
    }

    /// `FILE line L` (`line L` for a text without a file name), for messages.
    pub fn at(&self, line: usize) -> String {
        match self.file.as_str() {
            "" => format!("line {line}"),
            f => format!("{f} line {line}"),
        }
    }

    /// Index of the column named `name`.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// `FILE line L, column C` of field `k` of `row`, for messages.
    pub fn place(&self, row: &Row, k: usize) -> String {
        format!("{}, column {}", self.at(row.line), k + 1)
    }

    /// Refuses a header with an empty or repeated name.
    pub fn check_names(&self) -> Result<(), String> {
        let at = self.at(self.header_line.unwrap_or(1));
        for (k, c) in self.headers.iter().enumerate() {
            if c.is_empty() {
                return Err(format!("{at}: column {} has an empty name", k + 1));
            }
            if self.headers[..k].contains(c) {
                return Err(format!("{at}: column `{c}` appears twice"));
            }
        }
        Ok(())
    }

    /// Refuses a record whose field count differs from the header's (any width without one).
    pub fn check_width(&self) -> Result<(), String> {
        if self.header_line.is_none() {
            return Ok(());
        }
        for r in &self.rows {
            if r.fields.len() != self.headers.len() {
                return Err(format!(
                    "{}: {} fields, expected {} as in the header",
                    self.at(r.line),
                    r.fields.len(),
                    self.headers.len()
                ));
            }
        }
        Ok(())
    }

    /// Field `k` of `row` as a number; a missing field, text or a value `values` does not
    /// allow is refused, naming the file, line, column and value.
    pub fn number(&self, row: &Row, k: usize, values: Values) -> Result<f64, String> {
        let name = match self.headers.get(k) {
            Some(h) => format!("{h} = "),
            None => String::new(),
        };
        let Some(v) = row.fields.get(k) else {
            return Err(format!(
                "{}: {} fields, column {} missing",
                self.at(row.line),
                row.fields.len(),
                k + 1
            ));
        };
        let x = parse_number(v, self.delimiter)
            .ok_or_else(|| format!("{}: {name}`{v}`: expected a number", self.place(row, k)))?;
        match values {
            _ if x.is_finite() => Ok(x),
            Values::FiniteOrNan if x.is_nan() => Ok(x),
            Values::Any => Ok(x),
            _ => Err(format!(
                "{}: {name}`{v}`: expected a finite number",
                self.place(row, k)
            )),
        }
    }

    /// Every field as a number, `rows[row][column]`, after [`Table::check_width`].
    pub fn numbers(&self, values: Values) -> Result<Vec<Vec<f64>>, String> {
        self.check_width()?;
        self.rows
            .iter()
            .map(|r| {
                (0..r.fields.len())
                    .map(|k| self.number(r, k, values))
                    .collect()
            })
            .collect()
    }
}

/// A number as the table writes it: Rust's float syntax (`1.5`, `-2e-3`, `1.142e+02`, `NaN`,
/// `inf`), or with a decimal comma in a `;` table (`0,5`).
pub fn parse_number(s: &str, delimiter: Delimiter) -> Option<f64> {
    let s = s.trim();
    if let Ok(x) = s.parse::<f64>() {
        return Some(x);
    }
    if delimiter == Delimiter::Semicolon && s.matches(',').count() == 1 && !s.contains('.') {
        return s.replace(',', ".").parse().ok();
    }
    None
}

/// `text` with each comment line emptied (its line end kept, so line numbers stay).
fn blank_comments(text: &str, comments: &[char]) -> String {
    if comments.is_empty() {
        return text.to_string();
    }
    text.split_inclusive('\n')
        .map(|l| {
            if l.trim_start().starts_with(comments) {
                if l.ends_with("\r\n") {
                    "\r\n"
                } else if l.ends_with('\n') {
                    "\n"
                } else {
                    ""
                }
            } else {
                l
            }
        })
        .collect()
}

/// The delimiter of the first line that is not blank.
fn sniff(text: &str) -> Delimiter {
    let Some(line) = text.lines().find(|l| !l.trim().is_empty()) else {
        return Delimiter::Comma;
    };
    let mut counts = [0usize; 3];
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => counts[0] += 1,
            ';' if !quoted => counts[1] += 1,
            '\t' if !quoted => counts[2] += 1,
            _ => {}
        }
    }
    // `;` first: in a line with as many `;` as `,`, the commas are decimal marks (`0;0,5`).
    let order = [Delimiter::Semicolon, Delimiter::Comma, Delimiter::Tab];
    let counts = [counts[1], counts[0], counts[2]];
    let (best, n) = counts.iter().enumerate().fold(
        (0, 0),
        |(b, n), (k, &c)| if c > n { (k, c) } else { (b, n) },
    );
    if n == 0 {
        Delimiter::Whitespace
    } else {
        order[best]
    }
}

/// Each line's runs of blanks as one space, without leading or trailing blanks.
fn collapse_blanks(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for l in text.lines() {
        for (k, w) in l.split_whitespace().enumerate() {
            if k > 0 {
                out.push(' ');
            }
            out.push_str(w);
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str, o: Options) -> Table {
        Table::parse("f.csv", text, o).unwrap()
    }

    #[test]
    fn a_spreadsheet_export_reads_as_the_plain_file() {
        let plain = parse("t [s],torque [N m]\n0,0.5\n1,1.5\n", Options::HEADER);
        let sheet = parse(
            "\u{feff}\"t [s]\";\"torque [N m]\"\r\n0;0,5\r\n1;1,5\r\n",
            Options::HEADER,
        );
        assert_eq!(sheet.delimiter, Delimiter::Semicolon);
        assert_eq!(sheet.headers, plain.headers);
        assert_eq!(
            sheet.numbers(Values::Finite).unwrap(),
            plain.numbers(Values::Finite).unwrap()
        );
        assert_eq!(sheet.rows[1].line, 3);
        // A quoted name holding the delimiter is one name.
        let q = parse("\"a, b\",c\n1,2\n", Options::HEADER);
        assert_eq!(q.headers, ["a, b", "c"]);
        let tab = parse("a\tb\n1\t2\n", Options::HEADER);
        assert_eq!(
            (tab.delimiter, tab.numbers(Values::Finite).unwrap()),
            (Delimiter::Tab, vec![vec![1.0, 2.0]])
        );
    }

    #[test]
    fn lines_count_blank_and_comment_lines() {
        let o = Options::HEADER.comments(&['#', '%']);
        let t = parse("# c\n\nx,y\n  % c\n1,2\n\n3,4\n", o);
        assert_eq!(t.header_line, Some(3));
        assert_eq!(t.rows.iter().map(|r| r.line).collect::<Vec<_>>(), [5, 7]);
        let e = parse("x,y\n1,2\n3\n", Options::HEADER)
            .check_width()
            .unwrap_err();
        assert_eq!(e, "f.csv line 3: 1 fields, expected 2 as in the header");
    }

    #[test]
    fn numbers_name_the_line_and_column() {
        let t = parse("x,y\n1,2\n3,abc\n", Options::HEADER);
        assert_eq!(
            t.numbers(Values::Finite).unwrap_err(),
            "f.csv line 3, column 2: y = `abc`: expected a number"
        );
        for bad in ["inf", "NaN", "1e309", "-infinity"] {
            let t = parse(&format!("x,y\n1,2\n3,{bad}\n"), Options::HEADER);
            let e = t.numbers(Values::Finite).unwrap_err();
            assert!(
                e.starts_with("f.csv line 3, column 2") && e.contains("finite"),
                "{e}"
            );
        }
        let nan = parse("x,y\n1,NaN\n", Options::HEADER);
        assert!(nan.numbers(Values::FiniteOrNan).unwrap()[0][1].is_nan());
        assert!(parse("x,y\n1,inf\n", Options::HEADER)
            .numbers(Values::FiniteOrNan)
            .is_err());
    }

    #[test]
    fn a_header_is_a_line_with_a_field_that_is_not_a_number() {
        let auto = Options {
            header: Header::Auto,
            comments: &['#', '%'],
        };
        // numpy.savetxt's default format and MATLAB's save -ascii: numbers only.
        let np = parse(
            "1.142000000000000028e+02 1.772000000000000028e+02 5.150000000000000000e+01\n",
            auto,
        );
        assert_eq!(np.delimiter, Delimiter::Whitespace);
        assert!(np.headers.is_empty());
        assert_eq!(np.numbers(Values::Finite).unwrap()[0][0], 114.2);
        let matlab = parse("   1.1420000e+02   1.7720000e+02\n   2.0e+01\t 3\n", auto);
        assert_eq!(matlab.rows[1].fields, ["2.0e+01", "3"]);
        let named = parse("x,y,r\n1,2,3\n", auto);
        assert_eq!(named.headers, ["x", "y", "r"]);
        let e = parse("1 2 3\nnan 2 3\n", auto)
            .numbers(Values::Finite)
            .unwrap_err();
        assert_eq!(e, "f.csv line 2, column 1: `nan`: expected a finite number");
    }

    #[test]
    fn decimal_commas_win_a_tie_for_the_semicolon() {
        let auto = Options {
            header: Header::Auto,
            comments: &[],
        };
        let t = parse("0;0,5\n1;-1,25\n", auto);
        assert_eq!(t.delimiter, Delimiter::Semicolon);
        assert_eq!(
            t.numbers(Values::Finite).unwrap(),
            [[0.0, 0.5], [1.0, -1.25]]
        );
        // A comma table's field `0,5` is two fields, never a decimal comma.
        assert_eq!(
            parse("a,b\n0,5\n", Options::HEADER).rows[0].fields,
            ["0", "5"]
        );
    }

    #[test]
    fn header_names_are_checked() {
        let e = parse("garbage,,,\n", Options::HEADER)
            .check_names()
            .unwrap_err();
        assert_eq!(e, "f.csv line 1: column 2 has an empty name");
        let e = parse("t,a,t\n", Options::HEADER).check_names().unwrap_err();
        assert!(e.contains("`t` appears twice"), "{e}");
    }
}
