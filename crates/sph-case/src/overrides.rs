//! `--set PATH=VALUE` overrides of case fields.
//!
//! The case is serialised to a [`serde_json::Value`], the dotted `PATH` is walked (struct
//! fields by name, list and tuple elements by index from 0; an enum variant such as
//! `Tank(...)` is entered without naming it, so `geometry.walls.0.width` reaches the tank's
//! width), the leaf is replaced by `VALUE` read as RON, and the result is deserialised back
//! into a [`Case`]. In `VALUE`, a bare word (`CubicSpline`, `FreeSlip`) is an enum variant
//! (or a string), `Some(x)` and `x` both set an optional field, `None` clears it, and
//! `Circle(phase: "oil", cx: 0.3, cz: 0.1, radius: 0.05)` is a whole block. An index one past
//! the end of a list appends to it.
//!
//! The overridden case is not validated here; [`load_case`](super::load_case) does that.

use serde_json::{Map, Value};

use super::error::CaseError;
use super::schema::Case;

mod value;
use value::{parse_ron_value, to_json, variant_of};

fn keys_of(m: &Map<String, Value>) -> String {
    m.keys()
        .map(|k| format!("`{k}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Walk `parts` from `root`; the last component may be one past the end of a list (append).
fn walk<'a>(root: &'a mut Value, parts: &[&str]) -> Result<&'a mut Value, String> {
    let mut cur = root;
    for (k, part) in parts.iter().enumerate() {
        let here = if k == 0 {
            "the case".to_string()
        } else {
            format!("`{}`", parts[..k].join("."))
        };
        // enter an enum variant transparently unless the step names it
        if let Some((name, _)) = variant_of(cur) {
            if name != part {
                cur = cur
                    .as_object_mut()
                    .and_then(|m| m.values_mut().next())
                    .ok_or("internal error")?;
            }
        }
        cur = match cur {
            Value::Object(m) => {
                if !m.contains_key(*part) {
                    return Err(format!(
                        "expected one of the fields of {here}: {}; found `{part}`",
                        keys_of(m)
                    ));
                }
                m.get_mut(*part).ok_or("internal error")?
            }
            Value::Array(a) => list_element(a, part, &here, k + 1 == parts.len())?,
            other => {
                let what = match other {
                    Value::Null => "None".to_string(),
                    Value::String(s) => format!("{s:?}"),
                    v => v.to_string(),
                };
                return Err(format!(
                    "expected a field path, but {here} is the value {what}, which has no field `{part}`"
                ));
            }
        };
    }
    Ok(cur)
}

/// The element `part` (an index) of the list `a` at `here`; with `last` (the path's last
/// step), an index one past the end appends a placeholder shaped like the first element.
fn list_element<'a>(
    a: &'a mut Vec<Value>,
    part: &str,
    here: &str,
    last: bool,
) -> Result<&'a mut Value, String> {
    let n = a.len();
    let range = match (n, last) {
        (0, true) => "0 (to append)".to_string(),
        (0, false) => "none: it is empty".to_string(),
        (n, true) => format!("0 to {} ({n} to append)", n - 1),
        (n, false) => format!("0 to {}", n - 1),
    };
    let i: usize = part
        .parse()
        .map_err(|_| format!("expected an index into the list {here} ({range}), found `{part}`"))?;
    if i == n && last {
        // a placeholder shaped like its siblings, replaced by the caller
        let like = a.first().cloned().unwrap_or(Value::Null);
        a.push(like);
    }
    if i >= a.len() {
        return Err(format!(
            "expected an index into the list {here} ({range}), found {i}: out of range"
        ));
    }
    Ok(&mut a[i])
}

/// Rephrase a serde message as "expected …, found …".
fn serde_message(e: &serde_json::Error) -> String {
    let s = e.to_string();
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = s.strip_prefix(prefix) {
            if let Some((found, expected)) = rest.rsplit_once(", expected ") {
                let expected = match expected {
                    "f64" | "f32" => "a number (f64)".to_string(),
                    "u32" | "u64" | "usize" => format!("a whole number ≥ 0 ({expected})"),
                    "a borrowed string" => "a string".into(),
                    other => other.to_string(),
                };
                return format!("expected {expected}, found {found}");
            }
        }
    }
    s
}

/// Split `PATH=VALUE`.
fn split_item(item: &str) -> Result<(&str, &str), CaseError> {
    let Some((path, value)) = item.split_once('=') else {
        return Err(CaseError::in_set(
            item,
            None,
            "expected `PATH=VALUE` (like `fluid.dx=0.01`), found no `=`",
        ));
    };
    let path = path.trim();
    if path.is_empty() || path.split('.').any(str::is_empty) {
        return Err(CaseError::in_set(
            item,
            None,
            format!("expected a dotted field path like `fluid.dx` before `=`, found `{path}`"),
        ));
    }
    Ok((path, value.trim()))
}

/// The dotted path of a `--set PATH=VALUE` item without enum-variant names (as in
/// [`FieldError`](super::FieldError) paths), or `None` if the item has no `=`.
pub fn override_path(item: &str) -> Option<String> {
    let (path, _) = split_item(item).ok()?;
    Some(
        path.split('.')
            .filter(|p| !p.starts_with(|c: char| c.is_uppercase()))
            .collect::<Vec<_>>()
            .join("."),
    )
}

/// Apply one `PATH=VALUE` item to the JSON form of a case.
fn apply_one(root: &mut Value, item: &str) -> Result<(), CaseError> {
    let (path, text) = split_item(item)?;
    let field = Some(path.to_string());
    let value = parse_ron_value(text).map_err(|m| CaseError::in_set(item, field.clone(), m))?;
    let parts: Vec<&str> = path.split('.').collect();
    let leaf = walk(root, &parts).map_err(|m| CaseError::in_set(item, field.clone(), m))?;
    let old = leaf.take();
    *leaf = to_json(value, Some(&old));
    if let Err(e) = serde_json::from_value::<Case>(root.clone()) {
        return Err(CaseError::in_set(item, field, serde_message(&e)));
    }
    Ok(())
}

/// Apply `--set` items `dotted.path=VALUE` in order to a copy of `case`.
///
/// Errors name the item (as the error's file, `--set PATH=VALUE`) and the field path: an
/// unknown field lists the fields available at that level, an index out of range gives the
/// valid indices, a value of the wrong type says the expected type. The result is not
/// validated; call [`validate`](fn@super::validate) (as [`load_case`](super::load_case) does).
pub fn apply_overrides(case: &Case, sets: &[String]) -> Result<Case, CaseError> {
    if sets.is_empty() {
        return Ok(case.clone());
    }
    let mut root = serde_json::to_value(case)
        .map_err(|e| CaseError::new("--set", format!("cannot serialise the case: {e}")))?;
    for item in sets {
        apply_one(&mut root, item)?;
    }
    serde_json::from_value(root)
        .map_err(|e| CaseError::new("--set", format!("internal error: {e}")))
}

/// Every settable leaf of `case` with its current value written in RON, in schema order:
/// `("fluid.dx", "0.01")`, `("fluid.kernel", "WendlandC2")`, `("gravity", "(0.0,-9.81)")`,
/// `("output.vtu_interval", "None")`, ... Struct fields are listed one by one, list elements
/// by index; a tuple or list without named fields inside (`gravity`, a polygon's `points`,
/// an empty list) is listed whole. Each pair can be given back as `--set PATH=VALUE`.
pub fn dotted_names(case: &Case) -> Vec<(String, String)> {
    let Ok(src) = ron::ser::to_string(case) else {
        return Vec::new();
    };
    let map = super::locate::SourceMap::new(&src);
    let entries = map.entries();
    let is_named = |rest: &str| {
        rest.split('.')
            .any(|p| !p.is_empty() && p.parse::<usize>().is_err())
    };
    let mut out = Vec::new();
    let mut k = 0;
    while k < entries.len() {
        let e = &entries[k];
        let prefix = if e.path.is_empty() {
            String::new()
        } else {
            format!("{}.", e.path)
        };
        let mut j = k + 1;
        let mut named_below = false;
        while j < entries.len() && (e.path.is_empty() || entries[j].path.starts_with(&prefix)) {
            named_below |= is_named(&entries[j].path[prefix.len()..]);
            j += 1;
        }
        if named_below {
            k += 1;
        } else {
            if !e.path.is_empty() {
                out.push((e.path.clone(), e.text(&src).to_string()));
            }
            k = j;
        }
    }
    out
}

#[cfg(test)]
mod tests;
