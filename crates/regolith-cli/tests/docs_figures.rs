//! Every figure the guide quotes as a result is checked against the results file a script in
//! `studies/` wrote (docs/src/contributing-docs.md states the rules for authors).
//!
//! - `NUMBER <!-- fig FILE KEY -->`: the number right before the marker, on its line, is the
//!   value at the dotted KEY of the JSON file FILE (array elements by their index).
//! - `<!-- table FILE KEY -->` on the line before a Markdown table: KEY is an array of rows,
//!   each an array of cells (numbers or text); row k of the table's body is row k of the file,
//!   and every number of a page cell is the number at the same place in the file's cell.
//! - A page number "matches" when the file's value, written with as many decimals as the page
//!   shows (in the page's `e` notation where it uses one), is the same text.
//! - Every results file names the command that writes it (`"command"`), and a page that cites
//!   the file must show that command.
//! - On the results pages (`RESULTS_PAGES`) every table with a number in its body is checked:
//!   it needs a `table` marker, or `<!-- inputs -->` before it where it lists inputs or
//!   definitions (defaults, ranges, set-ups), not results.

use serde_json::Value;
use std::fs;
use std::path::{Path, PathBuf};

/// Pages whose tables are results: each needs a `table` marker (or `<!-- inputs -->`).
const RESULTS_PAGES: &[&str] = &["docs/src/validation.md", "docs/src/performance.md"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// README.md and every Markdown page under docs/src, as paths relative to the root, sorted.
fn pages() -> Vec<String> {
    fn walk(dir: &Path, rel: &str, out: &mut Vec<String>) {
        for e in fs::read_dir(dir).unwrap().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let p = e.path();
            if p.is_dir() {
                walk(&p, &format!("{rel}/{name}"), out);
            } else if name.ends_with(".md") {
                out.push(format!("{rel}/{name}"));
            }
        }
    }
    let mut v = vec!["README.md".to_string()];
    walk(&root().join("docs/src"), "docs/src", &mut v);
    v.sort();
    v
}

/// The numbers of `text` as written (thousands separators dropped): `12.46`, `-5.60`,
/// `4.59e-3`, `10,707`. Digits inside words (`v0`, `K_n`, `R^2`) are not numbers; a `-` is a
/// sign only where no digit or letter comes before it (`0.6-1.1` is two numbers).
fn numbers(text: &str) -> Vec<String> {
    let c: Vec<char> = text.chars().collect();
    let word = |ch: char| ch.is_alphanumeric() || ch == '_' || ch == '^';
    let digit_at = |i: usize| c.get(i).is_some_and(|d| d.is_ascii_digit());
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        let glued = i > 0 && (word(c[i - 1]) || c[i - 1] == '.');
        let sign = c[i] == '-' && digit_at(i + 1);
        if glued || !(c[i].is_ascii_digit() || sign) {
            // A word is skipped whole, so that its digits are not read as numbers.
            i += 1;
            while i < c.len() && word(c[i]) && word(c[i - 1]) {
                i += 1;
            }
            continue;
        }
        let mut s = String::new();
        let take = |i: &mut usize, s: &mut String| {
            while digit_at(*i) {
                s.push(c[*i]);
                *i += 1;
            }
        };
        if sign {
            s.push('-');
            i += 1;
        }
        take(&mut i, &mut s);
        // Thousands groups: a comma and exactly three digits.
        while c.get(i) == Some(&',') && (1..=3).all(|k| digit_at(i + k)) && !digit_at(i + 4) {
            i += 1;
            take(&mut i, &mut s);
        }
        if c.get(i) == Some(&'.') && digit_at(i + 1) {
            s.push('.');
            i += 1;
            take(&mut i, &mut s);
        }
        if c.get(i) == Some(&'e') {
            let neg = c.get(i + 1) == Some(&'-');
            if digit_at(i + 1 + usize::from(neg)) {
                s.push_str(if neg { "e-" } else { "e" });
                i += 1 + usize::from(neg);
                take(&mut i, &mut s);
            }
        }
        out.push(s);
    }
    out
}

/// `value` written as `like` is: the same decimals, in `e` notation where `like` uses it.
fn written_like(value: f64, like: &str) -> String {
    let (mantissa, exp) = match like.split_once('e') {
        Some((m, _)) => (m, true),
        None => (like, false),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len());
    let s = if exp {
        format!("{value:.decimals$e}")
    } else {
        format!("{value:.decimals$}")
    };
    // `-0.00` reads as `0.00`.
    if s.starts_with('-') && s[1..].chars().all(|ch| ch == '0' || ch == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// Whether the page's `shown` is `value` as the page writes it.
fn same(shown: &str, value: f64) -> bool {
    written_like(value, shown) == shown
}

/// The value at a dotted `key` of `v` (`a.b.3.c`).
fn lookup<'a>(v: &'a Value, key: &str) -> Option<&'a Value> {
    key.split('.').try_fold(v, |v, k| match v {
        Value::Array(a) => k.parse::<usize>().ok().and_then(|i| a.get(i)),
        _ => v.get(k),
    })
}

/// The numbers a results file's value holds: a number, or the numbers of a text.
fn file_numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().unwrap()],
        Value::String(s) => numbers(s).iter().map(|t| t.parse().unwrap()).collect(),
        _ => Vec::new(),
    }
}

/// One marker: where it is and what it cites.
#[derive(Debug, PartialEq)]
struct Marker {
    line: usize,
    kind: String,
    file: String,
    key: String,
    /// For `fig`: the page text before the marker on its line (since the previous marker).
    before: String,
}

/// The `fig`, `table` and `inputs` markers of a page, outside fenced code.
fn markers(md: &str) -> Vec<Marker> {
    let mut out = Vec::new();
    let mut fenced = false;
    for (k, line) in md.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // Markers shown in inline code (`<!-- fig ... -->` in this guide's own rules) are text.
        // (Masked by spaces of the same byte length, so that offsets stay those of `line`.)
        let mut code = false;
        let mut masked = String::with_capacity(line.len());
        for ch in line.chars() {
            code ^= ch == '`';
            if code || ch == '`' {
                masked.push_str(&" ".repeat(ch.len_utf8()));
            } else {
                masked.push(ch);
            }
        }
        let mut from = 0;
        while let Some(at) = masked[from..].find("<!--").map(|a| a + from) {
            let Some(end) = masked[at..].find("-->").map(|e| e + at) else {
                break;
            };
            let words: Vec<&str> = masked[at + 4..end].split_whitespace().collect();
            if let Some(&kind @ ("fig" | "table" | "inputs")) = words.first() {
                out.push(Marker {
                    line: k + 1,
                    kind: kind.to_string(),
                    file: words.get(1).unwrap_or(&"").to_string(),
                    key: words.get(2).unwrap_or(&"").to_string(),
                    before: line[from..at].to_string(),
                });
            }
            from = end + 3;
        }
    }
    out
}

/// A table's body rows: each row's line number (1-based) and cells.
type Rows = Vec<(usize, Vec<String>)>;

/// The Markdown table starting after line `after` (1-based): its body rows' cells and their
/// line numbers. Blank lines before the table are skipped.
fn table_after(md: &str, after: usize) -> Rows {
    let lines: Vec<&str> = md.lines().collect();
    let mut k = after;
    while k < lines.len() && lines[k].trim().is_empty() {
        k += 1;
    }
    let mut rows = Vec::new();
    let mut n = 0;
    while k < lines.len() && lines[k].trim_start().starts_with('|') {
        n += 1;
        if n > 2 {
            let t = lines[k].trim().trim_matches('|');
            rows.push((k + 1, t.split('|').map(|c| c.trim().to_string()).collect()));
        }
        k += 1;
    }
    rows
}

/// Every table of a page: (line of its header, body rows).
fn tables(md: &str) -> Vec<(usize, Rows)> {
    let lines: Vec<&str> = md.lines().collect();
    let mut out = Vec::new();
    let mut fenced = false;
    let mut k = 0;
    while k < lines.len() {
        let t = lines[k].trim_start();
        if t.starts_with("```") {
            fenced = !fenced;
        } else if !fenced && t.starts_with('|') {
            let rows = table_after(md, k);
            let len = rows.len() + 2;
            out.push((k + 1, rows));
            k += len;
            continue;
        }
        k += 1;
    }
    out
}

/// A results file, read once; errors name the page and line that cite it.
fn results(file: &str, page: &str, line: usize) -> Result<Value, String> {
    if !file.starts_with("studies/results/") || !file.ends_with(".json") {
        return Err(format!(
            "{page}:{line}: `{file}`: results files are studies/results/*.json"
        ));
    }
    let text = fs::read_to_string(root().join(file))
        .map_err(|e| format!("{page}:{line}: cannot read {file}: {e}"))?;
    serde_json::from_str(&text).map_err(|e| format!("{page}:{line}: {file}: {e}"))
}

/// The problems of one `fig` marker.
fn check_fig(page: &str, m: &Marker, v: &Value) -> Vec<String> {
    let at = format!("{page}:{}: figure `{} {}`", m.line, m.file, m.key);
    let Some(shown) = numbers(&m.before).pop() else {
        return vec![format!("{at}: no number before the marker")];
    };
    let Some(found) = lookup(v, &m.key) else {
        return vec![format!("{at}: the file has no key `{}`", m.key)];
    };
    match file_numbers(found).as_slice() {
        [value] if same(&shown, *value) => Vec::new(),
        [value] => vec![format!(
            "{at}: the page shows {shown}, the file has {value} (written as the page does: {})",
            written_like(*value, &shown)
        )],
        _ => vec![format!("{at}: the file's value {found} is not one number")],
    }
}

/// The problems of one `table` marker: the table after it against the file's rows.
fn check_table(page: &str, md: &str, m: &Marker, v: &Value) -> Vec<String> {
    let at = format!("{page}:{}: table `{} {}`", m.line, m.file, m.key);
    let rows = table_after(md, m.line);
    let Some(Value::Array(file_rows)) = lookup(v, &m.key) else {
        return vec![format!(
            "{at}: the file has no array of rows at `{}`",
            m.key
        )];
    };
    if rows.is_empty() || rows.len() != file_rows.len() {
        return vec![format!(
            "{at}: the page's table has {} rows, the file {}",
            rows.len(),
            file_rows.len()
        )];
    }
    let mut out = Vec::new();
    for (r, ((line, cells), frow)) in rows.iter().zip(file_rows).enumerate() {
        let fcells = frow.as_array().map_or(&[][..], |a| a.as_slice());
        if fcells.len() != cells.len() {
            out.push(format!(
                "{page}:{line}: {} cells on the page, {} in the file's row {frow}",
                cells.len(),
                fcells.len()
            ));
            continue;
        }
        for (j, (cell, fcell)) in cells.iter().zip(fcells).enumerate() {
            let shown = numbers(cell);
            let values = file_numbers(fcell);
            let ok =
                shown.len() == values.len() && shown.iter().zip(&values).all(|(s, v)| same(s, *v));
            if !ok {
                let as_page = if shown.len() == values.len() {
                    let w: Vec<String> = shown
                        .iter()
                        .zip(&values)
                        .map(|(s, v)| written_like(*v, s))
                        .collect();
                    format!(" (written as the page does: {})", w.join(", "))
                } else {
                    String::new()
                };
                out.push(format!(
                    "{page}:{line}: table `{} {}` row {} column {}: the page shows `{cell}`, \
                     the file has {fcell}{as_page}",
                    m.file,
                    m.key,
                    r + 1,
                    j + 1
                ));
            }
        }
    }
    out
}

/// Every problem of one page.
fn check_page(page: &str, md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let ms = markers(md);
    for m in &ms {
        if m.kind == "inputs" {
            continue;
        }
        let v = match results(&m.file, page, m.line) {
            Ok(v) => v,
            Err(e) => {
                out.push(e);
                continue;
            }
        };
        // A command wrapped across lines of the page is still shown.
        let words = |t: &str| t.split_whitespace().collect::<Vec<_>>().join(" ");
        match v.get("command").and_then(Value::as_str) {
            Some(cmd) if words(md).contains(&words(cmd)) => {}
            Some(cmd) => out.push(format!(
                "{page}:{}: the page cites {} but does not show its command `{cmd}`",
                m.line, m.file
            )),
            None => out.push(format!("{}: no \"command\" that writes it", m.file)),
        }
        out.extend(match m.kind.as_str() {
            "fig" => check_fig(page, m, &v),
            _ => check_table(page, md, m, &v),
        });
    }
    if RESULTS_PAGES.contains(&page) {
        for (line, rows) in tables(md) {
            let marked = ms
                .iter()
                .any(|m| m.kind != "fig" && table_after(md, m.line).first() == rows.first());
            let has_numbers = rows
                .iter()
                .any(|(_, cells)| cells.iter().any(|c| !numbers(c).is_empty()));
            if has_numbers && !marked {
                out.push(format!(
                    "{page}:{line}: a table of numbers on a results page without \
                     `<!-- table studies/results/FILE.json KEY -->` (or `<!-- inputs -->`) \
                     before it"
                ));
            }
        }
    }
    out
}

#[test]
fn every_quoted_figure_is_its_results_file() {
    let mut problems = Vec::new();
    let mut checked = 0;
    for page in pages() {
        let md = fs::read_to_string(root().join(&page)).unwrap();
        checked += markers(&md).iter().filter(|m| m.kind != "inputs").count();
        problems.extend(check_page(&page, &md));
    }
    assert!(checked >= 10, "only {checked} figures are marked");
    assert!(
        problems.is_empty(),
        "figures that differ from their results files (rerun the page's command in studies/ \
         and copy the new figures, or fix the marker):\n{}",
        problems.join("\n")
    );
}

#[test]
fn numbers_are_read_as_written() {
    assert_eq!(
        numbers("12.46 | -5.60 | 4.59e-3 +- 0.37e-3 | 10,707 grains, 0.6-1.1 mN"),
        ["12.46", "-5.60", "4.59e-3", "0.37e-3", "10707", "0.6", "1.1"]
    );
    assert_eq!(
        numbers("v0^1.25, K_n, R^2 = 0.988; 3.46 N"),
        ["0.988", "3.46"]
    );
    assert_eq!(
        numbers("13 of 169 (0.9%); 1.02, 1.81"),
        ["13", "169", "0.9", "1.02", "1.81"]
    );
    assert!(same("0.653", 0.65312) && !same("0.653", 0.6536));
    assert!(same("4.59e-3", 0.0045912) && !same("4.6e-3", 0.0045));
    assert!(same("10707", 10707.0) && same("0.00", -0.0001));
}

#[test]
fn a_differing_figure_and_an_unmarked_table_are_named() {
    // The checks of one marker against a value built here (no file under studies/results).
    let v: Value = serde_json::json!({"command": "sh studies/x.sh", "a": {"b": 2.44},
        "rows": [[1, "0.5 / 0.25"], [2, "none"]]});
    let md = "Run `sh studies/x.sh`: 2.45 m/s <!-- fig studies/results/x.json a.b -->\n\n\
              <!-- table studies/results/x.json rows -->\n| n | v |\n|---|---|\n\
              | 1 | 0.50 / 0.26 |\n| 2 | none |\n";
    let ms = markers(md);
    assert_eq!(ms.len(), 2);
    let fig = check_fig("p.md", &ms[0], &v);
    assert!(
        fig[0].contains("p.md:1") && fig[0].contains("shows 2.45") && fig[0].contains("2.44"),
        "{fig:?}"
    );
    let table = check_table("p.md", md, &ms[1], &v);
    assert_eq!(table.len(), 1, "{table:?}");
    assert!(
        table[0].starts_with("p.md:6: table `studies/results/x.json rows` row 1 column 2")
            && table[0].ends_with("(written as the page does: 0.50, 0.25)"),
        "{table:?}"
    );
    let good = md.replace("2.45", "2.44").replace("0.26", "0.25");
    let ms = markers(&good);
    assert!(check_fig("p.md", &ms[0], &v).is_empty());
    assert!(check_table("p.md", &good, &ms[1], &v).is_empty());
    // An unmarked table of numbers on a results page is refused; `inputs` tables are not.
    let unmarked = "| a | b |\n|---|---|\n| 1 | 2 |\n";
    let e = check_page(RESULTS_PAGES[0], unmarked);
    assert!(
        e.len() == 1 && e[0].contains(":1: a table of numbers"),
        "{e:?}"
    );
    assert!(check_page(RESULTS_PAGES[0], &format!("<!-- inputs -->\n{unmarked}")).is_empty());
}
