//! FuzzyLite Datasets (FLD): a header line of variable names, then one row of values per line,
//! separated by whitespace. fzb reads any columns (by name) and writes inputs then outputs with
//! 9 decimals and `nan` as fuzzylite does. Lines starting with `#` are comments.

use super::codes::InteropCode;
use super::text::{format_number, number, words};
use crate::diagnostic::Diagnostic;
use crate::source::{FileId, Span};

/// A read dataset.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    /// The 1-based line of each row.
    pub lines: Vec<usize>,
}

impl Table {
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

/// Reads an FLD file; every malformed line is a diagnostic.
pub fn read(text: &str, file: FileId) -> Result<Table, Vec<Diagnostic>> {
    let mut diags = Vec::new();
    let mut table = Table { names: Vec::new(), rows: Vec::new(), lines: Vec::new() };
    let mut header = false;
    let mut offset = 0;
    for (i, raw) in text.split_inclusive('\n').enumerate() {
        let at = offset;
        offset += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        let w = words(line, at);
        if !header {
            header = true;
            table.names = w.iter().map(|(n, _)| n.to_string()).collect();
            for (k, (n, r)) in w.iter().enumerate() {
                if w[..k].iter().any(|(m, _)| m == n) {
                    let span = Span::new(file, r.clone());
                    diags.push(InteropCode::Duplicate.error(
                        format!("column `{n}` appears twice"),
                        span,
                        "again here",
                    ));
                }
            }
            continue;
        }
        if w.len() != table.names.len() {
            let span = Span::new(file, at..at + line.len());
            let message =
                format!("this row has {} values, the header names {} columns", w.len(), table.names.len());
            diags.push(InteropCode::Syntax.error(message, span, "wrong number of values"));
            continue;
        }
        let mut row = Vec::with_capacity(w.len());
        for (v, r) in &w {
            match number(v) {
                Some(x) => row.push(x),
                None => {
                    let span = Span::new(file, r.clone());
                    diags.push(InteropCode::BadParameter.error(
                        format!("`{v}` is not a number"),
                        span,
                        "not a number",
                    ));
                }
            }
        }
        if row.len() == w.len() {
            table.rows.push(row);
            table.lines.push(i + 1);
        }
    }
    if !header {
        let span = Span::new(file, 0..0);
        diags.push(InteropCode::Syntax.error(
            "the file is empty: expected a header of variable names",
            span,
            "empty",
        ));
    }
    if diags.is_empty() { Ok(table) } else { Err(diags) }
}

/// A value as fuzzylite writes it in FLD: 9 decimals, `nan`, `inf`, `-inf`.
pub fn format_value(x: f64) -> String {
    format_number(x, Some(9))
}

/// One FLD line.
pub fn line(values: &[f64]) -> String {
    let mut s = values.iter().map(|x| format_value(*x)).collect::<Vec<_>>().join(" ");
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_writes_fld() {
        let t = read("a b\n# comment\n0.5 nan\n\n1 2\n", FileId(0)).unwrap();
        assert_eq!(t.names, ["a", "b"]);
        assert_eq!(t.rows.len(), 2);
        assert!(t.rows[0][1].is_nan());
        assert_eq!(t.lines, [3, 5]);
        assert_eq!(line(&[0.5, f64::NAN, -0.0]), "0.500000000 nan -0.000000000\n");
        assert!(read("a b\n1\n", FileId(0)).is_err());
        assert!(read("a b\n1 x\n", FileId(0)).is_err());
        assert!(read("", FileId(0)).is_err());
        assert!(read("a a\n", FileId(0)).is_err());
    }
}
