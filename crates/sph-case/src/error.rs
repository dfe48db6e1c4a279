//! Errors of case files and `--set` overrides, with the file, line, column and dotted field
//! path they refer to.

use std::path::{Path, PathBuf};

/// One error of a case file or of a `--set FIELD=VALUE` override.
///
/// Displayed as `cases/x.ron:12:5: field `fluid.dx`: expected a spacing > 0 (m), found -0.01`;
/// the parts that are `None` are left out. For an error of a `--set` item, `file` reads like
/// `--set fluid.dx=-1` and there is no line or column.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}{}: {}{message}", .file.display(), position(*.line, *.column), in_field(.field.as_deref()))]
pub struct CaseError {
    /// The case file (or `--set PATH=VALUE` for an override).
    pub file: PathBuf,
    /// Line, from 1.
    pub line: Option<usize>,
    /// Column (in characters), from 1.
    pub column: Option<usize>,
    /// Dotted field path, like `fluid.dx` or `fluid.blocks.1.radius`.
    pub field: Option<String>,
    /// What was expected and what was found.
    pub message: String,
}

impl CaseError {
    /// An error about `file` as a whole (no position, no field).
    pub fn new(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        CaseError {
            file: file.into(),
            line: None,
            column: None,
            field: None,
            message: message.into(),
        }
    }

    /// An error of the override `--set ITEM`, where `item` is the whole `PATH=VALUE` text.
    pub fn in_set(item: &str, field: Option<String>, message: impl Into<String>) -> Self {
        CaseError {
            file: set_origin(item),
            line: None,
            column: None,
            field,
            message: message.into(),
        }
    }

    /// The same error with the dotted field path set.
    pub fn with_field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }

    /// The same error with a (line, column) position, both from 1.
    pub fn at(mut self, position: Option<(usize, usize)>) -> Self {
        if let Some((line, column)) = position {
            self.line = Some(line);
            self.column = Some(column);
        }
        self
    }

    /// The same error about another file (used to name the case file for a parse of a
    /// string).
    pub fn in_file(mut self, file: &Path) -> Self {
        self.file = file.to_path_buf();
        self
    }
}

/// The pseudo file name of a `--set` item: `--set PATH=VALUE`.
pub(crate) fn set_origin(item: &str) -> PathBuf {
    PathBuf::from(format!("--set {item}"))
}

/// `:LINE:COLUMN`, `:LINE` or nothing (a column without a line is not shown).
fn position(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(line), Some(column)) => format!(":{line}:{column}"),
        (Some(line), None) => format!(":{line}"),
        (None, _) => String::new(),
    }
}

/// ``field `PATH`: `` or nothing.
pub(crate) fn in_field(field: Option<&str>) -> String {
    field.map(|f| format!("field `{f}`: ")).unwrap_or_default()
}

/// Several case errors at once (all the validation errors of a case are reported together).
///
/// Displayed one error a line, in order. Never empty when returned as an `Err`.
#[derive(Clone, Debug, PartialEq, Eq, Default, thiserror::Error)]
#[error("{}", one_a_line(&.0))]
pub struct CaseErrors(pub Vec<CaseError>);

impl CaseErrors {
    /// The errors.
    pub fn errors(&self) -> &[CaseError] {
        &self.0
    }

    /// Number of errors.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Iterate over the errors.
    pub fn iter(&self) -> std::slice::Iter<'_, CaseError> {
        self.0.iter()
    }
}

/// The errors, one a line.
fn one_a_line(errors: &[CaseError]) -> String {
    errors
        .iter()
        .map(CaseError::to_string)
        .collect::<Vec<_>>()
        .join("\n")
}

impl From<CaseError> for CaseErrors {
    fn from(e: CaseError) -> Self {
        CaseErrors(vec![e])
    }
}

impl From<Vec<CaseError>> for CaseErrors {
    fn from(v: Vec<CaseError>) -> Self {
        CaseErrors(v)
    }
}

impl IntoIterator for CaseErrors {
    type Item = CaseError;
    type IntoIter = std::vec::IntoIter<CaseError>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.into_iter()
    }
}

impl<'a> IntoIterator for &'a CaseErrors {
    type Item = &'a CaseError;
    type IntoIter = std::slice::Iter<'a, CaseError>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_with_all_parts() {
        let e = CaseError {
            file: "cases/x.ron".into(),
            line: Some(12),
            column: Some(5),
            field: Some("fluid.dx".into()),
            message: "expected a spacing > 0 (m), found -0.01".into(),
        };
        assert_eq!(
            e.to_string(),
            "cases/x.ron:12:5: field `fluid.dx`: expected a spacing > 0 (m), found -0.01"
        );
    }

    #[test]
    fn display_omits_missing_parts() {
        let e = CaseError::new("cases/x.ron", "cannot read");
        assert_eq!(e.to_string(), "cases/x.ron: cannot read");
        let e = CaseError::new("cases/x.ron", "oops").at(Some((3, 1)));
        assert_eq!(e.to_string(), "cases/x.ron:3:1: oops");
        let e = CaseError {
            line: Some(4),
            ..CaseError::new("a.ron", "m")
        };
        assert_eq!(e.to_string(), "a.ron:4: m");
    }

    #[test]
    fn display_of_set_error() {
        let e = CaseError::in_set(
            "fluid.dx=-1",
            Some("fluid.dx".into()),
            "expected a spacing > 0 (m), found -1",
        );
        assert_eq!(
            e.to_string(),
            "--set fluid.dx=-1: field `fluid.dx`: expected a spacing > 0 (m), found -1"
        );
    }

    #[test]
    fn several_errors_one_a_line() {
        let es = CaseErrors(vec![
            CaseError::new("a.ron", "one").with_field("x"),
            CaseError::new("a.ron", "two"),
        ]);
        assert_eq!(es.len(), 2);
        assert!(!es.is_empty());
        assert_eq!(es.to_string(), "a.ron: field `x`: one\na.ron: two");
        let single: CaseErrors = CaseError::new("b.ron", "three").into();
        assert_eq!(single.errors().len(), 1);
    }

    #[test]
    fn a_column_without_a_line_is_not_shown() {
        let e = CaseError {
            column: Some(7),
            ..CaseError::new("a.ron", "m")
        };
        assert_eq!(e.to_string(), "a.ron: m");
        assert_eq!(CaseErrors::default().to_string(), "");
        let e: &dyn std::error::Error = &e;
        assert!(e.source().is_none());
    }

    #[test]
    fn field_errors_display_their_path() {
        use crate::validate::FieldError;
        let e = FieldError::new("fluid.dx", "expected a spacing > 0 (m), found 0");
        assert_eq!(
            e.to_string(),
            "field `fluid.dx`: expected a spacing > 0 (m), found 0"
        );
        assert_eq!(FieldError::new("", "no case").to_string(), "no case");
    }
}
