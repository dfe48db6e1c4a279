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

use serde_json::{Map, Number, Value};

use super::error::CaseError;
use super::locate::{tokenize, Tok, Token};
use super::schema::Case;

/// A value read from RON, keeping the enum-variant names that `ron::Value` drops.
#[derive(Clone, Debug, PartialEq)]
enum RonVal {
    Null,
    Bool(bool),
    Num(Number),
    Str(String),
    /// A bare identifier: a unit variant (or a string).
    Ident(String),
    /// `[..]` or an unnamed tuple `(a, b)`.
    Seq(Vec<RonVal>),
    /// `(a: 1, b: 2)` or `{"a": 1}`.
    Struct(Vec<(String, RonVal)>),
    /// `Name(...)`: an enum variant (or a named struct).
    Named(String, Box<RonVal>),
}

struct ValueParser {
    toks: Vec<Token>,
    i: usize,
}

fn describe(t: Option<&Token>) -> String {
    match t.map(|t| &t.tok) {
        None => "the end of the value".into(),
        Some(Tok::Open(c) | Tok::Close(c) | Tok::Other(c)) => format!("`{c}`"),
        Some(Tok::Comma) => "`,`".into(),
        Some(Tok::Colon) => "`:`".into(),
        Some(Tok::Ident(s) | Tok::Scalar(s)) => format!("`{s}`"),
        Some(Tok::Str(s)) => format!("the string {s:?}"),
        Some(Tok::Char(s)) => format!("the character '{s}'"),
    }
}

fn parse_number(text: &str) -> Result<Number, String> {
    let t: String = text.chars().filter(|&c| c != '_').collect();
    let (neg, digits) = match t.strip_prefix('-') {
        Some(d) => (true, d),
        None => (false, t.strip_prefix('+').unwrap_or(&t)),
    };
    for (prefix, radix) in [("0x", 16), ("0b", 2), ("0o", 8)] {
        if let Some(d) = digits.strip_prefix(prefix) {
            let v = i64::from_str_radix(d, radix)
                .map_err(|_| format!("expected a number, found `{text}`"))?;
            return Ok(Number::from(if neg { -v } else { v }));
        }
    }
    if let Ok(v) = t.parse::<i64>() {
        return Ok(Number::from(v));
    }
    if let Ok(v) = t.parse::<u64>() {
        return Ok(Number::from(v));
    }
    match t.parse::<f64>() {
        Ok(v) => {
            Number::from_f64(v).ok_or_else(|| format!("expected a finite number, found `{text}`"))
        }
        Err(_) => Err(format!("expected a number, found `{text}`")),
    }
}

impl ValueParser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.i).map(|t| &t.tok)
    }

    fn unexpected<T>(&self, what: &str) -> Result<T, String> {
        Err(format!(
            "expected {what}, found {}",
            describe(self.toks.get(self.i))
        ))
    }

    fn value(&mut self) -> Result<RonVal, String> {
        let Some(tok) = self.peek().cloned() else {
            return self.unexpected("a value");
        };
        match tok {
            Tok::Ident(name) => {
                self.i += 1;
                match name.as_str() {
                    "true" => return Ok(RonVal::Bool(true)),
                    "false" => return Ok(RonVal::Bool(false)),
                    "None" => return Ok(RonVal::Null),
                    "inf" | "inff32" | "inff64" | "NaN" | "NaNf32" | "NaNf64" => {
                        return Err(format!("expected a finite number, found `{name}`"))
                    }
                    _ => {}
                }
                if self.peek() != Some(&Tok::Open('(')) {
                    return Ok(RonVal::Ident(name));
                }
                let inner = self.group('(')?;
                if name == "Some" {
                    return match inner {
                        RonVal::Seq(mut v) if v.len() == 1 => Ok(v.remove(0)),
                        _ => Err("expected one value inside `Some(...)`".into()),
                    };
                }
                // a newtype variant `Name(x)` wraps x itself
                let inner = match inner {
                    RonVal::Seq(mut v) if v.len() == 1 => v.remove(0),
                    other => other,
                };
                Ok(RonVal::Named(name, Box::new(inner)))
            }
            Tok::Open(c) => {
                let g = self.group(c)?;
                // `()` is the unit value
                Ok(match g {
                    RonVal::Seq(v) if v.is_empty() && c == '(' => RonVal::Null,
                    other => other,
                })
            }
            Tok::Str(s) | Tok::Char(s) => {
                self.i += 1;
                Ok(RonVal::Str(s))
            }
            Tok::Scalar(s) => {
                self.i += 1;
                parse_number(&s).map(RonVal::Num)
            }
            _ => self.unexpected("a value"),
        }
    }

    /// `( ... )`, `[ ... ]` or `{ ... }`: a [`RonVal::Struct`] if its elements are
    /// `key: value`, else a [`RonVal::Seq`].
    fn group(&mut self, open: char) -> Result<RonVal, String> {
        let close = match open {
            '(' => ')',
            '[' => ']',
            _ => '}',
        };
        self.i += 1;
        let mut items = Vec::new();
        let mut fields = Vec::new();
        loop {
            if self.peek() == Some(&Tok::Close(close)) {
                self.i += 1;
                break;
            }
            let keyed =
                open != '[' && self.toks.get(self.i + 1).map(|t| &t.tok) == Some(&Tok::Colon);
            if keyed {
                let key = match self.peek() {
                    Some(Tok::Ident(s) | Tok::Str(s) | Tok::Scalar(s)) => s.clone(),
                    _ => return self.unexpected("a field name"),
                };
                if !items.is_empty() {
                    return Err(format!("expected a value, found the field name `{key}:`"));
                }
                self.i += 2;
                fields.push((key, self.value()?));
            } else {
                if !fields.is_empty() {
                    return self.unexpected("a field `name: value`");
                }
                if open == '{' {
                    return self.unexpected("a map entry `key: value`");
                }
                items.push(self.value()?);
            }
            match self.peek() {
                Some(Tok::Comma) => self.i += 1,
                Some(Tok::Close(c)) if *c == close => {}
                _ => return self.unexpected(&format!("`,` or `{close}`")),
            }
        }
        Ok(if fields.is_empty() && (open != '{' || items.is_empty()) {
            if open == '{' {
                RonVal::Struct(Vec::new())
            } else {
                RonVal::Seq(items)
            }
        } else {
            RonVal::Struct(fields)
        })
    }
}

/// Read a RON value, keeping enum-variant names.
fn parse_ron_value(src: &str) -> Result<RonVal, String> {
    // ron itself checks the syntax first, for its error messages
    if let Err(e) = ron::from_str::<ron::Value>(src) {
        if src.trim().is_empty() {
            return Err("expected a value after `=`, found nothing".into());
        }
        return Err(format!(
            "expected a RON value, found `{src}` ({} at column {})",
            e.code, e.span.start.col
        ));
    }
    let mut p = ValueParser {
        toks: tokenize(src),
        i: 0,
    };
    let v = p.value()?;
    if p.i < p.toks.len() {
        return p.unexpected("the end of the value");
    }
    Ok(v)
}

/// An externally tagged enum value `{"Variant": ...}`.
fn variant_of(v: &Value) -> Option<(&String, &Value)> {
    match v {
        Value::Object(m) if m.len() == 1 => m
            .iter()
            .next()
            .filter(|(k, _)| k.starts_with(|c: char| c.is_uppercase())),
        _ => None,
    }
}

/// Inside an enum variant, its content.
fn inner_old(old: Option<&Value>) -> Option<&Value> {
    match old.and_then(variant_of) {
        Some((_, inner)) => Some(inner),
        None => old,
    }
}

/// Convert to JSON; `old`, the value being replaced, tells a struct name (dropped) from an
/// enum-variant name (kept as `{"Name": ...}`).
fn to_json(v: RonVal, old: Option<&Value>) -> Value {
    match v {
        RonVal::Null => Value::Null,
        RonVal::Bool(b) => Value::Bool(b),
        RonVal::Num(n) => Value::Number(n),
        RonVal::Str(s) | RonVal::Ident(s) => Value::String(s),
        RonVal::Seq(items) => {
            let old = inner_old(old).and_then(Value::as_array);
            Value::Array(
                items
                    .into_iter()
                    .enumerate()
                    .map(|(i, x)| to_json(x, old.and_then(|a| a.get(i).or(a.first()))))
                    .collect(),
            )
        }
        RonVal::Struct(fields) => {
            let old = inner_old(old);
            Value::Object(
                fields
                    .into_iter()
                    .map(|(k, x)| {
                        let o = old.and_then(|o| o.get(&k));
                        (k, to_json(x, o))
                    })
                    .collect(),
            )
        }
        RonVal::Named(name, inner) => {
            let is_struct =
                matches!(old, Some(Value::Object(_))) && old.and_then(variant_of).is_none();
            if is_struct {
                to_json(*inner, old)
            } else {
                let same = old
                    .and_then(variant_of)
                    .filter(|(k, _)| **k == name)
                    .map(|(_, v)| v);
                let mut m = Map::new();
                m.insert(name, to_json(*inner, same));
                Value::Object(m)
            }
        }
    }
}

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
            Value::Array(a) => {
                let n = a.len();
                let last = k + 1 == parts.len();
                let range = match (n, last) {
                    (0, true) => "0 (to append)".to_string(),
                    (0, false) => "none: it is empty".to_string(),
                    (n, true) => format!("0 to {} ({n} to append)", n - 1),
                    (n, false) => format!("0 to {}", n - 1),
                };
                let i: usize = part.parse().map_err(|_| {
                    format!("expected an index into the list {here} ({range}), found `{part}`")
                })?;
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
                &mut a[i]
            }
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
mod tests {
    use super::*;
    use crate::schema::*;
    use sph_kernels::KernelKind;

    fn case() -> Case {
        let src = r#"(
            name: "dam",
            fluid: (
                dx: 0.01,
                phases: [(name: "water", rho0: 1000.0)],
                blocks: [
                    Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 0.6, z1: 0.3),
                    Circle(phase: "water", cx: 0.3, cz: 0.1, radius: 0.05),
                ],
            ),
            geometry: (walls: [Tank(x0: 0.0, z0: 0.0, width: 1.6, height: 0.6)]),
            time: (end: 1.0),
        )"#;
        ron::from_str(src).unwrap()
    }

    fn set(items: &[&str]) -> Result<Case, CaseError> {
        let items: Vec<String> = items.iter().map(|s| s.to_string()).collect();
        apply_overrides(&case(), &items)
    }

    #[test]
    fn no_overrides_is_identity() {
        assert_eq!(set(&[]).unwrap(), case());
    }

    #[test]
    fn numbers() {
        let c = set(&["fluid.dx=0.02", "time.end=1.5"]).unwrap();
        assert_eq!(c.fluid.dx, 0.02);
        assert_eq!(c.time.end, 1.5);
        assert_eq!(
            set(&["time.end=2"]).unwrap().time.end,
            2.0,
            "an integer for an f64"
        );
        assert_eq!(
            set(&["fluid.shepard_interval=0"])
                .unwrap()
                .fluid
                .shepard_interval,
            0
        );
        assert_eq!(set(&["gravity.1=-1e1"]).unwrap().gravity, (0.0, -10.0));
        assert_eq!(set(&["gravity=(1, -3.5)"]).unwrap().gravity, (1.0, -3.5));
        assert_eq!(set(&[" fluid.dx = 0.03 "]).unwrap().fluid.dx, 0.03);
    }

    #[test]
    fn unit_enum_variants() {
        let c = set(&["fluid.kernel=CubicSpline"]).unwrap();
        assert_eq!(c.fluid.kernel, KernelKind::CubicSpline);
        let c = set(&[
            "geometry.boundary=Repulsive",
            "fluid.viscosity.model=Laminar",
        ])
        .unwrap();
        assert_eq!(c.geometry.boundary, BoundaryModel::Repulsive);
        assert_eq!(c.fluid.viscosity.model, ViscosityModel::Laminar);
    }

    #[test]
    fn fields_inside_enum_variants() {
        let c = set(&["fluid.blocks.0.x1=0.5"]).unwrap();
        assert!(matches!(c.fluid.blocks[0], Block::Rectangle { x1, .. } if x1 == 0.5));
        let c = set(&["geometry.walls.0.side_slip=FreeSlip"]).unwrap();
        assert!(matches!(
            c.geometry.walls[0],
            Wall::Tank {
                side_slip: Slip::FreeSlip,
                bed_slip: Slip::NoSlip,
                ..
            }
        ));
        let c = set(&["geometry.walls.0.width=2.0", "geometry.walls.0.closed=true"]).unwrap();
        assert!(matches!(
            c.geometry.walls[0],
            Wall::Tank { width, closed: true, .. } if width == 2.0
        ));
        // naming the variant is allowed too
        let c = set(&["fluid.blocks.1.Circle.radius=0.07"]).unwrap();
        assert!(matches!(c.fluid.blocks[1], Block::Circle { radius, .. } if radius == 0.07));
    }

    #[test]
    fn options() {
        let c = set(&["output.vtu_interval=0.1"]).unwrap();
        assert_eq!(c.output.vtu_interval, Some(0.1));
        let c = set(&["output.vtu_interval=Some(0.5)"]).unwrap();
        assert_eq!(c.output.vtu_interval, Some(0.5));
        let c = set(&["time.dt_max=Some(1e-4)", "time.dt_max=None"]).unwrap();
        assert_eq!(c.time.dt_max, None);
        let c = set(&["geometry.layers=Some(3)"]).unwrap();
        assert_eq!(c.geometry.layers, Some(3));
        let c = set(&["fluid.phases.0.c0=30"]).unwrap();
        assert_eq!(c.fluid.phases[0].c0, Some(30.0));
    }

    #[test]
    fn strings() {
        let c = set(&[
            "name=\"dam 2\"",
            "fluid.phases.0.name=sea",
            "description=\"a (b)\"",
        ])
        .unwrap();
        assert_eq!(c.name, "dam 2");
        assert_eq!(c.fluid.phases[0].name, "sea");
        assert_eq!(c.description, "a (b)");
    }

    #[test]
    fn whole_values() {
        let c =
            set(&["fluid.blocks.1=Circle(phase: \"water\", cx: 1, cz: 0.2, radius: 0.1)"]).unwrap();
        assert!(matches!(c.fluid.blocks[1], Block::Circle { cx, .. } if cx == 1.0));
        let c =
            set(&["fluid.blocks.1=Polygon(phase: \"water\", points: [(0, 0), (1, 0), (0, 1)])"])
                .unwrap();
        assert!(matches!(&c.fluid.blocks[1], Block::Polygon { points, .. } if points.len() == 3));
        let c = set(&["fluid.viscosity=(model: Laminar, alpha: 0.0)"]).unwrap();
        assert_eq!(c.fluid.viscosity.model, ViscosityModel::Laminar);
        let c = set(&["fluid.viscosity=Viscosity(model: Laminar)"]).unwrap();
        assert_eq!(c.fluid.viscosity.model, ViscosityModel::Laminar);
        assert_eq!(c.fluid.viscosity.alpha, 0.01, "left out: the default");
        let c = set(&[
            "geometry.walls=[Tank(x0: 0, z0: 0, width: 2, height: 1, side_slip: FreeSlip), \
             Polyline(points: [(0.5, 0), (0.6, 0.1)])]",
        ])
        .unwrap();
        assert_eq!(c.geometry.walls.len(), 2);
        assert!(matches!(
            c.geometry.walls[0],
            Wall::Tank {
                side_slip: Slip::FreeSlip,
                ..
            }
        ));
    }

    #[test]
    fn append_to_a_list() {
        let c = set(&["output.probes.0=(name: \"p\", x: 0.5, z: 0.1)"]).unwrap();
        assert_eq!(c.output.probes.len(), 1);
        assert_eq!(c.output.probes[0].name, "p");
        let c =
            set(&["fluid.blocks.2=Circle(phase: \"water\", cx: 1, cz: 0.2, radius: 0.1)"]).unwrap();
        assert_eq!(c.fluid.blocks.len(), 3);
    }

    #[test]
    fn unknown_field_lists_the_available_ones() {
        let e = set(&["fluid.ddx=0.02"]).unwrap_err();
        assert_eq!(e.file.to_str(), Some("--set fluid.ddx=0.02"));
        assert_eq!(e.field.as_deref(), Some("fluid.ddx"));
        assert!(
            e.message.contains("`dx`") && e.message.contains("`h_factor`"),
            "{}",
            e.message
        );
        assert!(e.message.contains("fields of `fluid`"), "{}", e.message);
        assert!(e.message.ends_with("found `ddx`"), "{}", e.message);
        let e = set(&["tim.end=1"]).unwrap_err();
        assert!(e.message.contains("fields of the case") && e.message.contains("`time`"));
        let e = set(&["geometry.walls.0.radius=1"]).unwrap_err();
        assert!(e.message.contains("`width`"), "{}", e.message);
        assert_eq!(
            e.to_string(),
            format!(
                "--set geometry.walls.0.radius=1: field `geometry.walls.0.radius`: {}",
                e.message
            )
        );
    }

    #[test]
    fn wrong_type() {
        let e = set(&["fluid.dx=abc"]).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("fluid.dx"));
        assert_eq!(e.message, "expected a number (f64), found string \"abc\"");
        let e = set(&["fluid.shepard_interval=1.5"]).unwrap_err();
        assert!(
            e.message.contains("expected a whole number ≥ 0 (u32)"),
            "{}",
            e.message
        );
        let e = set(&["fluid.kernel=Cubic"]).unwrap_err();
        assert!(e.message.contains("CubicSpline"), "{}", e.message);
        let e = set(&["fluid.dx=None"]).unwrap_err();
        assert!(e.message.contains("found null"), "{}", e.message);
    }

    #[test]
    fn index_out_of_range() {
        let e = set(&["fluid.blocks.5.x1=0.5"]).unwrap_err();
        assert_eq!(
            e.message,
            "expected an index into the list `fluid.blocks` (0 to 1), found 5: out of range"
        );
        let e = set(&["fluid.blocks.x.x1=0.5"]).unwrap_err();
        assert!(e.message.contains("found `x`"), "{}", e.message);
        let e = set(&["output.probes.1=(name: \"p\", x: 0.5, z: 0.1)"]).unwrap_err();
        assert!(e.message.contains("0 (to append)"), "{}", e.message);
    }

    #[test]
    fn path_through_a_leaf() {
        let e = set(&["fluid.dx.value=1"]).unwrap_err();
        assert!(
            e.message.contains("`fluid.dx` is the value 0.01"),
            "{}",
            e.message
        );
    }

    #[test]
    fn malformed_items() {
        let e = set(&["fluid.dx"]).unwrap_err();
        assert!(e.message.contains("PATH=VALUE"));
        assert_eq!(e.field, None);
        let e = set(&["fluid..dx=1"]).unwrap_err();
        assert!(e.message.contains("dotted field path"));
        let e = set(&["fluid.dx="]).unwrap_err();
        assert!(e.message.contains("found nothing"), "{}", e.message);
        let e = set(&["fluid.dx=(1"]).unwrap_err();
        assert!(e.message.contains("expected a RON value"), "{}", e.message);
        let e = set(&["fluid.dx=NaN"]).unwrap_err();
        assert!(e.message.contains("finite"), "{}", e.message);
        let e = set(&["fluid.dx=1 2"]).unwrap_err();
        assert!(e.message.starts_with("expected"), "{}", e.message);
    }

    #[test]
    fn the_first_bad_item_is_reported() {
        let e = set(&["fluid.dx=0.02", "time.end=x", "fluid.dx=y"]).unwrap_err();
        assert_eq!(e.file.to_str(), Some("--set time.end=x"));
    }

    #[test]
    fn override_paths_drop_variant_names() {
        assert_eq!(
            override_path("fluid.blocks.1.Circle.radius=1").as_deref(),
            Some("fluid.blocks.1.radius")
        );
        assert_eq!(override_path("time.end = 1").as_deref(), Some("time.end"));
        assert_eq!(override_path("time.end"), None);
    }

    #[test]
    fn ron_values() {
        let p = |s: &str| parse_ron_value(s).unwrap();
        assert_eq!(p("FreeSlip"), RonVal::Ident("FreeSlip".into()));
        assert_eq!(p("Some(1)"), RonVal::Num(1.into()));
        assert_eq!(p("None"), RonVal::Null);
        assert_eq!(p("()"), RonVal::Null);
        assert_eq!(p("0x10"), RonVal::Num(16.into()));
        assert_eq!(p("'c'"), RonVal::Str("c".into()));
        assert_eq!(
            p("[1, 2,]"),
            RonVal::Seq(vec![RonVal::Num(1.into()), RonVal::Num(2.into())])
        );
        assert_eq!(
            p("{\"a\": true}"),
            RonVal::Struct(vec![("a".into(), RonVal::Bool(true))])
        );
        assert_eq!(
            p("A(B)"),
            RonVal::Named("A".into(), Box::new(RonVal::Ident("B".into())))
        );
    }

    #[test]
    fn dotted_names_lists_every_leaf() {
        let names = dotted_names(&case());
        let get = |k: &str| {
            names
                .iter()
                .find(|(p, _)| p == k)
                .map(|(_, v)| v.as_str())
                .unwrap_or_else(|| panic!("{k} not in {names:#?}"))
        };
        assert_eq!(get("name"), "\"dam\"");
        assert_eq!(get("fluid.dx"), "0.01");
        assert_eq!(get("fluid.kernel"), "WendlandC2");
        assert_eq!(get("gravity"), "(0.0,-9.81)");
        assert_eq!(get("fluid.blocks.1.radius"), "0.05");
        assert_eq!(get("geometry.walls.0.side_slip"), "NoSlip");
        assert_eq!(get("output.vtu_interval"), "None");
        assert_eq!(get("output.probes"), "[]");
        assert_eq!(get("fluid.phases.0.c0"), "None");
        assert!(!names
            .iter()
            .any(|(p, _)| p == "fluid" || p == "fluid.blocks.0"));
        // every pair is settable back
        let items: Vec<String> = names.iter().map(|(p, v)| format!("{p}={v}")).collect();
        assert_eq!(apply_overrides(&case(), &items).unwrap(), case());
        // the order is the schema's
        let pos = |k: &str| names.iter().position(|(p, _)| p == k).unwrap();
        assert!(pos("name") < pos("gravity") && pos("fluid.dx") < pos("fluid.h_factor"));
    }

    #[test]
    fn dotted_names_of_points() {
        let mut c = case();
        c.fluid.blocks.push(Block::Polygon {
            phase: "water".into(),
            points: vec![(0.0, 0.0), (0.1, 0.0), (0.0, 0.1)],
        });
        let names = dotted_names(&c);
        let v = names
            .iter()
            .find(|(p, _)| p == "fluid.blocks.2.points")
            .map(|(_, v)| v.clone());
        assert_eq!(v.as_deref(), Some("[(0.0,0.0),(0.1,0.0),(0.0,0.1)]"));
        assert!(!names
            .iter()
            .any(|(p, _)| p.starts_with("fluid.blocks.2.points.")));
    }
}
