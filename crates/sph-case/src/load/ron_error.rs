//! RON parse errors as [`CaseError`]s: the field at the error's position, what was expected
//! and what is written there.

use std::path::Path;

use ron::error::{Error as RonError, SpannedError};

use crate::error::CaseError;
use crate::locate::{next_token_start, token_text_at, Position, SourceMap};

/// A RON parse error as a [`CaseError`] naming the field and what was expected and found.
pub(super) fn ron_error(e: &SpannedError, src: &str, file: &Path) -> CaseError {
    let map = SourceMap::new(src);
    // ron's span may start at the whitespace before the value
    let pos = next_token_start(src, (e.span.start.line, e.span.start.col));
    let here = map.path_at(pos).unwrap_or("").to_string();
    let at = At {
        map,
        src,
        pos,
        here,
    };
    let (field, message) = field_error(&at, &e.code)
        .or_else(|| value_error(&at, &e.code))
        .or_else(|| expected_token(&e.code).map(|what| (at.here.clone(), at.expected(what))))
        .unwrap_or_else(|| other_error(&at, &e.code));
    CaseError {
        file: file.to_path_buf(),
        line: Some(pos.0),
        column: Some(pos.1),
        field: (!field.is_empty()).then_some(field),
        message,
    }
}

/// Where a parse error is: the source, its map, the position and the path there.
struct At<'a> {
    map: SourceMap,
    src: &'a str,
    pos: Position,
    /// The path of the innermost value at `pos` (`""` for the case itself).
    here: String,
}

impl At<'_> {
    /// What is written at the error.
    fn found(&self) -> String {
        found_at(&self.map, self.src, self.pos)
    }

    /// The field at `here`, or `name` below it.
    fn below(&self, name: &str) -> String {
        if self.here == name || self.here.ends_with(&format!(".{name}")) {
            self.here.clone()
        } else {
            join(&self.here, name)
        }
    }

    /// "expected `what`, found ...".
    fn expected(&self, what: &str) -> String {
        format!("expected {what}, found {}", self.found())
    }
}

/// An error of a struct's fields (unknown, missing, written twice): the field and the
/// message.
fn field_error(at: &At, code: &RonError) -> Option<(String, String)> {
    Some(match code {
        RonError::NoSuchStructField {
            expected: alts,
            found,
            outer,
        } => {
            let here = &at.here;
            // the unknown field's own entry, or its struct's
            let parent = if *here == *found || here.ends_with(&format!(".{found}")) {
                here.rsplit_once('.')
                    .map(|(p, _)| p)
                    .unwrap_or("")
                    .to_string()
            } else {
                here.clone()
            };
            (
                join(&parent, found),
                format!(
                    "unknown field `{found}`{}: expected {}",
                    in_outer(outer),
                    one_of(alts)
                ),
            )
        }
        RonError::MissingStructField { field, outer } => (
            at.below(field),
            format!(
                "missing field `{field}`{}, which has no default",
                in_outer(outer)
            ),
        ),
        RonError::DuplicateStructField { field, outer } => (
            at.below(field),
            format!(
                "field `{field}`{} written twice: expected it once",
                in_outer(outer)
            ),
        ),
        _ => return None,
    })
}

/// An error of a value that serde rejected (unknown variant, wrong type or length): the
/// field and the message.
fn value_error(at: &At, code: &RonError) -> Option<(String, String)> {
    let message = match code {
        RonError::NoSuchEnumVariant {
            expected: alts,
            found,
            outer,
        } => format!(
            "expected {}{}, found `{found}`",
            one_of(alts),
            outer
                .as_ref()
                .map(|o| format!(" (a `{o}`)"))
                .unwrap_or_default()
        ),
        RonError::InvalidValueForType { expected, found } => {
            format!("expected {}, found {found}", pretty_expected(expected))
        }
        RonError::ExpectedDifferentLength { expected, found } => {
            format!("expected {expected}, found {found} element(s)")
        }
        _ => return None,
    };
    Some((at.here.clone(), message))
}

/// What a syntax error of a missing token or value expected, for people.
fn expected_token(code: &RonError) -> Option<&'static str> {
    Some(match code {
        RonError::ExpectedFloat => "a number",
        RonError::ExpectedInteger => "a whole number",
        RonError::ExpectedBoolean => "`true` or `false`",
        RonError::ExpectedString | RonError::ExpectedStringEnd => "a string in double quotes",
        RonError::ExpectedChar => "a character in single quotes",
        RonError::ExpectedOption => "`Some(...)`, `None` or a value",
        RonError::ExpectedArray => "a list `[...]`",
        RonError::ExpectedArrayEnd => "`,` or `]`",
        RonError::ExpectedStructLike | RonError::ExpectedNamedStructLike(_) => "a struct `( ... )`",
        RonError::ExpectedStructLikeEnd | RonError::ExpectedOptionEnd => "`,` or `)`",
        RonError::ExpectedMap => "a map `{ ... }`",
        RonError::ExpectedMapEnd => "`,` or `}`",
        RonError::ExpectedMapColon => "`:`",
        RonError::ExpectedUnit => "`()`",
        RonError::ExpectedIdentifier => "a field name",
        RonError::IntegerOutOfBounds => "a whole number in range (≥ 0 for a count)",
        _ => return None,
    })
}

/// The other errors: a missing comma (or a number with a fraction for an integer), an
/// unclosed comment, the end of the file, text after the case, and ron's own message for
/// the rest.
fn other_error(at: &At, code: &RonError) -> (String, String) {
    match code {
        RonError::ExpectedComma => comma_error(at),
        RonError::UnclosedBlockComment => (
            at.here.clone(),
            "expected `*/` to close the block comment, found the end of the file".into(),
        ),
        RonError::Eof => (
            at.here.clone(),
            "unexpected end of the file: expected more (is a bracket left open?)".into(),
        ),
        RonError::TrailingCharacters => (
            String::new(),
            format!(
                "expected the end of the file after the case, found {}",
                at.found()
            ),
        ),
        other => (at.here.clone(), other.to_string()),
    }
}

/// A missing `,`, or a number with a fraction where a whole number is expected.
fn comma_error(at: &At) -> (String, String) {
    // ron reads `layers: 2.5` as the integer 2 followed by `.5`
    let number = at
        .map
        .entries()
        .iter()
        .rev()
        .find(|x| x.value < at.pos && at.pos < x.end && x.text(at.src).parse::<f64>().is_ok());
    match number {
        Some(x) => (
            x.path.clone(),
            format!("expected a whole number, found `{}`", x.text(at.src)),
        ),
        None => (at.here.clone(), at.expected("`,` between values")),
    }
}

/// The text with its whitespace collapsed, at most 60 characters.
fn excerpt(s: &str) -> String {
    let flat = s.split_whitespace().collect::<Vec<_>>().join(" ");
    let mut out: String = flat.chars().take(60).collect();
    if out.len() < flat.len() {
        out.push('…');
    }
    out
}

/// What is written at `pos`: the whole value if a value starts there, else the token.
fn found_at(map: &SourceMap, src: &str, pos: Position) -> String {
    let text = map
        .entries()
        .iter()
        .rev()
        .find(|e| e.value == pos)
        .map(|e| e.text(src))
        .or_else(|| token_text_at(src, pos));
    match text {
        Some(t) if !t.is_empty() => format!("`{}`", excerpt(t)),
        _ => "the end of the file".into(),
    }
}

fn one_of(alts: &[&str]) -> String {
    match alts {
        [] => "nothing".into(),
        [a] => format!("`{a}`"),
        _ => {
            let quoted: Vec<String> = alts.iter().map(|a| format!("`{a}`")).collect();
            format!("one of {}", quoted.join(", "))
        }
    }
}

/// serde's name of an expected type, for people.
fn pretty_expected(expected: &str) -> String {
    match expected {
        "f64" | "f32" => "a number (f64)".into(),
        "u32" | "u64" | "usize" => format!("a whole number ≥ 0 ({expected})"),
        "a borrowed string" => "a string".into(),
        other => other.into(),
    }
}

fn join(path: &str, part: &str) -> String {
    if path.is_empty() {
        part.into()
    } else {
        format!("{path}.{part}")
    }
}

fn in_outer(outer: &Option<String>) -> String {
    outer
        .as_ref()
        .map(|o| format!(" of `{o}`"))
        .unwrap_or_default()
}
