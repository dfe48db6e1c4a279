//! Numeric CSV tables (time series, probe data): written atomically, read back exactly.
//!
//! The format is deliberately minimal: one header line of comma-separated column names, then
//! one line per row of comma-separated numbers. Numbers are printed with Rust's `{}` formatting
//! of `f64`, which is the shortest decimal string that parses back to the same value, so the
//! output is deterministic and [`read_csv`] recovers every value bit for bit (`NaN` and `inf`
//! included).

use std::io::{self, Write};
use std::path::Path;

use super::atomic::write_atomic;

/// An in-memory table of `f64` rows under a fixed header.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CsvTable {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl CsvTable {
    /// Creates an empty table with the given column names.
    ///
    /// # Panics
    ///
    /// If a column name contains a comma, a line break or a leading `#`, which would make the
    /// file unreadable by [`read_csv`].
    pub fn new(header: &[&str]) -> Self {
        for name in header {
            assert!(
                !name.contains([',', '\n', '\r']),
                "CSV column name {name:?} must not contain a comma or line break"
            );
        }
        if let Some(first) = header.first() {
            assert!(
                !first.trim_start().starts_with('#'),
                "the first CSV column name {first:?} must not start with '#'"
            );
        }
        CsvTable {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row.
    ///
    /// # Panics
    ///
    /// If `row.len()` differs from the number of columns.
    pub fn push(&mut self, row: Vec<f64>) {
        assert_eq!(
            row.len(),
            self.header.len(),
            "CSV row has {} values but the header has {} columns",
            row.len(),
            self.header.len()
        );
        self.rows.push(row);
    }

    /// The rows pushed so far, in order.
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }

    /// The column names.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// The values of the column called `name`, or `None` if there is no such column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.header.iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }

    /// Reads a table written by [`CsvTable::write`] (see [`read_csv`]).
    ///
    /// # Errors
    ///
    /// As for [`read_csv`]; an empty column name is [`io::ErrorKind::InvalidData`].
    pub fn read(path: &Path) -> io::Result<CsvTable> {
        let (header, rows) = read_csv(path)?;
        if header.iter().any(String::is_empty) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{}: an empty column name in the header", path.display()),
            ));
        }
        Ok(CsvTable { header, rows })
    }

    /// Writes the table to `path` atomically: the header line, then one line per row.
    ///
    /// # Errors
    ///
    /// Any I/O error (see [`write_atomic`]).
    pub fn write(&self, path: &Path) -> io::Result<()> {
        write_atomic(path, |w| self.write_to(w))
    }

    /// Writes the CSV text to `w`.
    fn write_to(&self, w: &mut dyn Write) -> io::Result<()> {
        writeln!(w, "{}", self.header.join(","))?;
        for row in &self.rows {
            let mut first = true;
            for v in row {
                if !first {
                    w.write_all(b",")?;
                }
                first = false;
                write!(w, "{v}")?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    }
}

/// Reads a numeric CSV file as written by [`CsvTable::write`].
///
/// Lines whose first non-blank character is `#` and blank lines are skipped; the first
/// remaining line is the header (names are trimmed), every later line a row of numbers (each
/// trimmed and parsed as `f64`). Windows line endings are accepted.
///
/// # Errors
///
/// I/O errors from reading the file, and [`io::ErrorKind::InvalidData`] if there is no header
/// line, a value does not parse, or a row's length differs from the header's.
pub fn read_csv(path: &Path) -> io::Result<(Vec<String>, Vec<Vec<f64>>)> {
    let text = std::fs::read_to_string(path)?;
    let invalid = |line: usize, msg: String| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("{}:{line}: {msg}", path.display()),
        )
    };
    let mut header: Option<Vec<String>> = None;
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        match &header {
            None => header = Some(trimmed.split(',').map(|s| s.trim().to_string()).collect()),
            Some(h) => {
                let row = trimmed
                    .split(',')
                    .map(|s| {
                        let s = s.trim();
                        s.parse::<f64>()
                            .map_err(|e| invalid(line_no, format!("cannot parse {s:?}: {e}")))
                    })
                    .collect::<io::Result<Vec<f64>>>()?;
                if row.len() != h.len() {
                    return Err(invalid(
                        line_no,
                        format!("{} values but {} columns", row.len(), h.len()),
                    ));
                }
                rows.push(row);
            }
        }
    }
    let header = header.ok_or_else(|| invalid(0, "no header line".to_string()))?;
    Ok((header, rows))
}

#[cfg(test)]
mod tests {
    use super::super::atomic::test_dir::TestDir;
    use super::*;

    #[test]
    fn write_then_read_round_trips_exactly() {
        let dir = TestDir::new("csv-rt");
        let path = dir.path().join("sub").join("t.csv");
        let mut t = CsvTable::new(&["t", "x", "e"]);
        let awkward = [
            0.1 + 0.2,
            1.0 / 3.0,
            -0.0,
            1e-300,
            1e300,
            f64::MIN_POSITIVE,
            f64::MAX,
            123456789.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            5e-324,
        ];
        for (i, &v) in awkward.iter().enumerate() {
            t.push(vec![i as f64, v, -v]);
        }
        t.write(&path).unwrap();
        let back = CsvTable::read(&path).unwrap();
        assert_eq!(back.header(), t.header());
        assert_eq!(back.rows().len(), t.rows().len());
        let (h, rows) = read_csv(&path).unwrap();
        assert_eq!(h, vec!["t", "x", "e"]);
        assert_eq!(rows.len(), awkward.len());
        for (row, orig) in rows.iter().zip(t.rows()) {
            for (a, b) in row.iter().zip(orig) {
                assert!(
                    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                    "{a} != {b}"
                );
            }
        }
    }

    #[test]
    fn output_is_plain_and_deterministic() {
        let dir = TestDir::new("csv-text");
        let path = dir.path().join("t.csv");
        let mut t = CsvTable::new(&["time", "value"]);
        t.push(vec![0.0, 1.5]);
        t.push(vec![0.1, -2.0]);
        t.push(vec![0.30000000000000004, 1e-7]);
        t.write(&path).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "time,value\n0,1.5\n0.1,-2\n0.30000000000000004,0.0000001\n"
        );
        assert_eq!(t.header(), ["time".to_string(), "value".to_string()]);
        assert_eq!(t.column("value").unwrap(), vec![1.5, -2.0, 1e-7]);
        assert!(t.column("nope").is_none());
    }

    #[test]
    fn empty_table_has_header_only() {
        let dir = TestDir::new("csv-empty");
        let path = dir.path().join("t.csv");
        CsvTable::new(&["a", "b"]).write(&path).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n");
        let (h, rows) = read_csv(&path).unwrap();
        assert_eq!(h, vec!["a", "b"]);
        assert!(rows.is_empty());
    }

    #[test]
    #[should_panic(expected = "2 values but the header has 3 columns")]
    fn push_with_wrong_length_panics() {
        let mut t = CsvTable::new(&["a", "b", "c"]);
        t.push(vec![1.0, 2.0]);
    }

    #[test]
    #[should_panic(expected = "must not contain a comma")]
    fn header_with_comma_panics() {
        let _ = CsvTable::new(&["a,b"]);
    }

    #[test]
    fn read_skips_comments_and_blank_lines() {
        let dir = TestDir::new("csv-comments");
        let path = dir.path().join("ref.csv");
        std::fs::write(
            &path,
            "# reference data\n# source: somewhere\n\n t , h \r\n0, 1\r\n# mid comment\n0.5,2.5\n\n",
        )
        .unwrap();
        let (h, rows) = read_csv(&path).unwrap();
        assert_eq!(h, vec!["t", "h"]);
        assert_eq!(rows, vec![vec![0.0, 1.0], vec![0.5, 2.5]]);
    }

    #[test]
    fn read_rejects_bad_rows() {
        let dir = TestDir::new("csv-bad");
        let bad_len = dir.path().join("len.csv");
        std::fs::write(&bad_len, "a,b\n1,2\n3\n").unwrap();
        let err = read_csv(&bad_len).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidData);
        assert!(err.to_string().contains(":3:"), "{err}");

        let bad_num = dir.path().join("num.csv");
        std::fs::write(&bad_num, "a\nfoo\n").unwrap();
        assert_eq!(
            read_csv(&bad_num).unwrap_err().kind(),
            io::ErrorKind::InvalidData
        );

        let no_header = dir.path().join("none.csv");
        std::fs::write(&no_header, "# only a comment\n").unwrap();
        assert_eq!(
            read_csv(&no_header).unwrap_err().kind(),
            io::ErrorKind::InvalidData
        );

        assert_eq!(
            read_csv(&dir.path().join("missing.csv"))
                .unwrap_err()
                .kind(),
            io::ErrorKind::NotFound
        );
    }
}
