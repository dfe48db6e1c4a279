//! Case files: the data model ([`schema`]), parsing and validation with file/line/column
//! errors, `--set FIELD=VALUE` overrides, and the quantities a case implies
//! ([`derived`]: wall lines, paddle extent and depth, |g|, booms at rest, block shapes;
//! [`waves`]: each paddle's motion law and wave parameters, motion files).
//!
//! [`load_case`] reads a RON file, parses it ([`load`]), applies the `--set` items
//! ([`overrides`]) and validates the result ([`validate`](mod@validate)); every error is a
//! [`CaseError`] naming the file (or the `--set` item), the line and column ([`locate`]), the
//! dotted field path and what was expected and found. The format is described in
//! `docs/case-format.md`.

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod derived;
pub mod error;
pub mod estimate;
pub mod load;
pub mod locate;
pub mod overrides;
pub mod schema;
pub mod validate;
pub mod waves;

pub use error::{CaseError, CaseErrors};
pub use estimate::{Estimate, LimitOverrides, Limits};
pub use load::{
    load_case, load_case_within, parse_case_str, parse_case_str_with_overrides,
    parse_case_str_within,
};
pub use overrides::{apply_overrides, dotted_names};
pub use schema::*;
pub use validate::{validate, FieldError};
pub use waves::{paddle_law, read_motion_file, WaveInfo};
