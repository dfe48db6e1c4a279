//! Parsing a sweep's `--set` items into dimensions and listing its runs.

use std::collections::HashSet;

/// The most values one range may expand to.
pub const MAX_RANGE_VALUES: usize = 10_000;
/// The most runs one sweep may have.
pub const MAX_RUNS: usize = 10_000;
/// The longest run label (in bytes, before a `-N` suffix that makes it unique).
const MAX_LABEL: usize = 100;

/// One swept field and its values.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Dimension {
    /// The dotted field name, e.g. `geometry.booms.0.angle`.
    pub field: String,
    /// The values as RON text, in order (a range's values formatted with the fewest digits).
    pub values: Vec<String>,
    /// The `--set` item it came from, for error messages.
    pub item: String,
}

/// One `--set` item of a sweep, in command-line order.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Item {
    /// Applied to every run as given.
    Fixed(String),
    /// The index of a [`Dimension`].
    Swept(usize),
}

/// The parsed `--set` items of a sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SweepSpec {
    items: Vec<Item>,
    /// The swept fields, in the order given.
    pub dimensions: Vec<Dimension>,
}

/// One run of a sweep: its label, the value of each dimension and every `--set` item.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SweepPoint {
    /// A file-name safe label, unique within the sweep (the run's folder name).
    pub label: String,
    /// The value of each dimension, in the order of [`SweepSpec::dimensions`].
    pub values: Vec<String>,
    /// The `--set` items for this run, in command-line order.
    pub sets: Vec<String>,
}

impl SweepSpec {
    /// Parses the `--set` items of a sweep.
    ///
    /// # Errors
    ///
    /// A message naming the offending `--set` item: no `=`, an empty field name, an empty
    /// list or list item, unbalanced brackets or quotes, a malformed range, a zero step or one
    /// of the wrong sign, a field swept twice, or more than [`MAX_RUNS`] runs.
    pub fn parse(sets: &[String]) -> Result<Self, String> {
        let mut items = Vec::new();
        let mut dimensions: Vec<Dimension> = Vec::new();
        for item in sets {
            let bad = |msg: String| format!("--set {item}: {msg}");
            let (field, value) = item
                .split_once('=')
                .ok_or_else(|| bad("expected FIELD=VALUE (no `=` found)".into()))?;
            let field = field.trim();
            if field.is_empty() {
                return Err(bad("the field name before `=` is empty".into()));
            }
            let values = expand_values(value).map_err(bad)?;
            if values.len() == 1 {
                items.push(Item::Fixed(format!("{field}={}", values[0])));
                continue;
            }
            if dimensions.iter().any(|d| d.field == field) {
                return Err(bad(format!("`{field}` is swept twice")));
            }
            items.push(Item::Swept(dimensions.len()));
            dimensions.push(Dimension {
                field: field.to_string(),
                values,
                item: item.clone(),
            });
        }
        let runs = dimensions
            .iter()
            .try_fold(1usize, |n, d| n.checked_mul(d.values.len()))
            .filter(|&n| n <= MAX_RUNS);
        if runs.is_none() {
            return Err(format!(
                "the sweep has more than {MAX_RUNS} runs ({})",
                dimensions
                    .iter()
                    .map(|d| format!("{} values of {}", d.values.len(), d.field))
                    .collect::<Vec<_>>()
                    .join(" × ")
            ));
        }
        Ok(SweepSpec { items, dimensions })
    }

    /// The `--set` items applied to every run.
    pub fn fixed(&self) -> Vec<String> {
        self.items
            .iter()
            .filter_map(|i| match i {
                Item::Fixed(s) => Some(s.clone()),
                Item::Swept(_) => None,
            })
            .collect()
    }

    /// The number of runs (the product of the dimensions' lengths; 1 without a dimension).
    pub fn len(&self) -> usize {
        self.dimensions.iter().map(|d| d.values.len()).product()
    }

    /// Whether the sweep has no run (never: without a dimension it has one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every run: the Cartesian product of the dimensions, the first varying slowest, with
    /// unique file-name safe labels such as `angle_-30_dx_0.1` (`base` without a dimension).
    pub fn points(&self) -> Vec<SweepPoint> {
        let names = short_names(&self.dimensions);
        let n = self.len();
        let mut used = HashSet::new();
        (0..n)
            .map(|k| {
                // mixed-radix digits of k, the last dimension varying fastest
                let mut rest = k;
                let mut idx = vec![0; self.dimensions.len()];
                for (j, d) in self.dimensions.iter().enumerate().rev() {
                    idx[j] = rest % d.values.len();
                    rest /= d.values.len();
                }
                let values: Vec<String> = self
                    .dimensions
                    .iter()
                    .zip(&idx)
                    .map(|(d, &i)| d.values[i].clone())
                    .collect();
                let sets = self
                    .items
                    .iter()
                    .map(|it| match it {
                        Item::Fixed(s) => s.clone(),
                        Item::Swept(j) => format!("{}={}", self.dimensions[*j].field, values[*j]),
                    })
                    .collect();
                let raw = if values.is_empty() {
                    "base".to_string()
                } else {
                    names
                        .iter()
                        .zip(&values)
                        .map(|(n, v)| format!("{n}_{}", file_safe(v)))
                        .collect::<Vec<_>>()
                        .join("_")
                };
                SweepPoint {
                    label: unique_label(&raw, &mut used),
                    values,
                    sets,
                }
            })
            .collect()
    }
}

/// Splits `s` at the top-level occurrences of `sep`: those not inside `()`, `[]`, `{}` or a
/// `"..."` string (with backslash escapes). The pieces are not trimmed.
///
/// # Errors
///
/// An unterminated string, an unclosed bracket or a closing bracket without its opening one.
pub fn split_top_level(s: &str, sep: char) -> Result<Vec<&str>, String> {
    let mut parts = Vec::new();
    let mut stack: Vec<char> = Vec::new();
    let mut start = 0;
    let mut in_string = false;
    let mut escaped = false;
    for (i, c) in s.char_indices() {
        if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
            continue;
        }
        match c {
            '"' => in_string = true,
            '(' => stack.push(')'),
            '[' => stack.push(']'),
            '{' => stack.push('}'),
            // the guard pops the bracket it closes; a matching one then falls through to `_`
            ')' | ']' | '}' if stack.pop() != Some(c) => {
                return Err(format!("unexpected `{c}` in `{s}`"));
            }
            _ if c == sep && stack.is_empty() => {
                parts.push(&s[start..i]);
                start = i + c.len_utf8();
            }
            _ => {}
        }
    }
    if in_string {
        return Err(format!("unterminated string in `{s}`"));
    }
    if let Some(close) = stack.last() {
        return Err(format!("`{close}` missing in `{s}`"));
    }
    parts.push(&s[start..]);
    Ok(parts)
}

/// The values of a sweep item's `VALUE`: its top-level comma-separated items, each a RON value
/// (kept as written, trimmed) or a range `A:B:STEP` (expanded by [`expand_range`]).
///
/// # Errors
///
/// An empty value or list item, unbalanced brackets or quotes, a malformed range.
pub fn expand_values(value: &str) -> Result<Vec<String>, String> {
    if value.trim().is_empty() {
        return Err("the value after `=` is empty".into());
    }
    let mut out = Vec::new();
    let items = split_top_level(value, ',')?;
    let many = items.len() > 1;
    for (k, item) in items.into_iter().enumerate() {
        let item = item.trim();
        if item.is_empty() {
            return Err(if many {
                format!("list item {} of `{}` is empty", k + 1, value.trim())
            } else {
                "the value after `=` is empty".into()
            });
        }
        let parts = split_top_level(item, ':')?;
        match parts.as_slice() {
            [_] => out.push(item.to_string()),
            [a, b, step] => {
                let num = |t: &str, what: &str| -> Result<f64, String> {
                    let t = t.trim();
                    match t.parse::<f64>() {
                        Ok(v) if v.is_finite() => Ok(v),
                        _ => Err(format!(
                            "expected a range A:B:STEP of numbers, found `{t}` as {what} in `{item}`"
                        )),
                    }
                };
                out.extend(expand_range(
                    num(a, "A")?,
                    num(b, "B")?,
                    num(step, "STEP")?,
                )?);
            }
            _ => {
                return Err(format!(
                    "expected a range A:B:STEP (three numbers separated by `:`), found `{item}`"
                ))
            }
        }
    }
    Ok(out)
}

/// The values `a + k·step` from `a` to `b` inclusive (`b` is reached if it lies within 10⁻⁹
/// steps), each formatted with the fewest significant digits that give the value back to
/// within 10⁻⁹ of a step ([`format_number`]), so `0.1:0.6:0.1` gives `0.1, 0.2, ..., 0.6`
/// and never `0.30000000000000004`. A descending range needs a negative step.
///
/// # Errors
///
/// A zero step, a step of the wrong sign (away from `b`), non-finite bounds, or more than
/// [`MAX_RANGE_VALUES`] values.
pub fn expand_range(a: f64, b: f64, step: f64) -> Result<Vec<String>, String> {
    let shown = format!("{a}:{b}:{step}");
    if !(a.is_finite() && b.is_finite() && step.is_finite()) {
        return Err(format!("the range {shown} must have finite numbers"));
    }
    if step == 0.0 {
        return Err(format!("the range {shown} has a zero step"));
    }
    if (b - a) * step < 0.0 {
        return Err(format!(
            "the step {step} of the range {shown} has the wrong sign: it goes away from {b} \
             (a step {} is needed)",
            if b > a { "> 0" } else { "< 0" }
        ));
    }
    let count = ((b - a) / step + 1e-9).floor();
    // (bounds and step are finite and the step is not zero, so `count` is a number)
    if count >= MAX_RANGE_VALUES as f64 {
        return Err(format!(
            "the range {shown} has more than {MAX_RANGE_VALUES} values"
        ));
    }
    let n = count as usize;
    Ok((0..=n)
        .map(|k| format_number(a + k as f64 * step, step.abs() * 1e-9))
        .collect())
}

/// `v` written with the fewest significant digits whose value lies within `tol` of `v` (then
/// printed in plain decimal notation, as Rust prints an `f64`): `0.30000000000000004` with
/// `tol = 1e-10` is `0.3`. Zero is `0`, never `-0`.
pub fn format_number(v: f64, tol: f64) -> String {
    let plain = |p: f64| {
        if p == 0.0 {
            "0".to_string()
        } else {
            format!("{p}")
        }
    };
    for digits in 1..=17 {
        let s = format!("{:.*e}", digits - 1, v);
        if let Ok(p) = s.parse::<f64>() {
            if (p - v).abs() <= tol {
                return plain(p);
            }
        }
    }
    plain(v)
}

/// A short name per dimension for the labels: the last component of the dotted field (with
/// the one before it when the last is a list index), extended with more components while two
/// dimensions would share it.
fn short_names(dims: &[Dimension]) -> Vec<String> {
    let parts: Vec<Vec<&str>> = dims.iter().map(|d| d.field.split('.').collect()).collect();
    let suffix = |p: &[&str], k: usize| {
        let k = k.min(p.len());
        file_safe(&p[p.len() - k..].join("."))
    };
    let mut ks: Vec<usize> = parts
        .iter()
        .map(|p| {
            let numeric = p
                .last()
                .is_some_and(|s| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()));
            if numeric && p.len() > 1 {
                2
            } else {
                1
            }
        })
        .collect();
    loop {
        let names: Vec<String> = parts.iter().zip(&ks).map(|(p, &k)| suffix(p, k)).collect();
        let mut changed = false;
        for i in 0..names.len() {
            let clash = (0..names.len()).any(|j| j != i && names[j] == names[i]);
            if clash && ks[i] < parts[i].len() {
                ks[i] += 1;
                changed = true;
            }
        }
        if !changed {
            return names;
        }
    }
}

/// `s` made safe for a file name: ASCII letters, digits, `.`, `-` and `+` kept, every other
/// run of characters one `_`, no leading or trailing `_`; `x` if nothing is left.
pub fn file_safe(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+') {
            out.push(c);
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    let t = out.trim_matches('_');
    if t.is_empty() || t.chars().all(|c| c == '.') {
        "x".to_string()
    } else {
        t.to_string()
    }
}

/// `raw` shortened to [`MAX_LABEL`] bytes and made unique among `used` (compared without
/// case, for case-insensitive file systems) by a `-2`, `-3`, ... suffix.
fn unique_label(raw: &str, used: &mut HashSet<String>) -> String {
    let base = raw[..raw.len().min(MAX_LABEL)].to_string();
    let mut label = base.clone();
    let mut k = 2;
    while !used.insert(label.to_lowercase()) {
        label = format!("{base}-{k}");
        k += 1;
    }
    label
}
