//! The sense checks of what survives a checkpoint's checksum: its magic, the case it was
//! written for, its header and its particle data.

use super::{case_hash, case_key, Header, FORMAT, MAGIC, MAGIC_STEM, PREAMBLE};
use crate::output::csv::CsvTable;
use sph_case::Case;
use sph_physics::{Kind, Particles};

/// The magic: this format's, or the reason a file is not a checkpoint this build reads.
pub(super) fn check_magic(bytes: &[u8]) -> std::result::Result<(), String> {
    if bytes.starts_with(MAGIC) {
        return Ok(());
    }
    if let Some(rest) = bytes.strip_prefix(MAGIC_STEM) {
        let version: String = rest
            .iter()
            .take_while(|b| b.is_ascii_digit())
            .take(9)
            .map(|&b| char::from(b))
            .collect();
        if !version.is_empty() && rest.get(version.len()) == Some(&b'\n') {
            return Err(format!(
                "a checkpoint of format version {version}; this boomsph reads version {FORMAT} \
                 only (continue it with the boomsph that wrote it, or run again without --restart)"
            ));
        }
    }
    if bytes.len() < MAGIC.len() && MAGIC.starts_with(bytes) {
        return Err(format!(
            "truncated: {} bytes, shorter than the {PREAMBLE} bytes of a checkpoint's preamble",
            bytes.len()
        ));
    }
    Err("not a boomsph checkpoint (no BOOMSPH-CHECKPOINT magic at its start)".into())
}

/// The case the checkpoint was written for must be `case`, `time.end` aside.
pub(super) fn check_case(h: &Header, case: &Case) -> std::result::Result<(), String> {
    let key = case_key(case);
    let hash = case_hash(&key);
    if h.case_hash == hash && h.case == key {
        return Ok(());
    }
    let what = match first_difference(&h.case, &key, String::new()) {
        Some(d) => format!(": {d}"),
        None => format!(" (case hash {} in the checkpoint, {hash} now)", h.case_hash),
    };
    Err(format!(
        "written for a different case{what} (only time.end may change on restart)"
    ))
}

/// The first field (dotted path) where the checkpoint's case `a` and this case `b` differ.
fn first_difference(a: &serde_json::Value, b: &serde_json::Value, at: String) -> Option<String> {
    use serde_json::Value;
    let name = |at: &str| {
        if at.is_empty() {
            "the case".to_string()
        } else {
            at.to_string()
        }
    };
    let join = |k: &str| {
        if at.is_empty() {
            k.to_string()
        } else {
            format!("{at}.{k}")
        }
    };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter().find_map(|k| match (x.get(k), y.get(k)) {
                (Some(u), Some(v)) => first_difference(u, v, join(k)),
                (Some(_), None) => Some(format!("{} is in the checkpoint's case only", join(k))),
                (None, _) => Some(format!("{} is in this case only", join(k))),
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (u, v))| first_difference(u, v, join(&i.to_string()))),
        (Value::Array(x), Value::Array(y)) => Some(format!(
            "{} has {} entries in the checkpoint, {} now",
            name(&at),
            x.len(),
            y.len()
        )),
        _ if a == b => None,
        _ => Some(format!(
            "{} is {} in the checkpoint, {} now",
            name(&at),
            clip(a),
            clip(b)
        )),
    }
}

/// A JSON value's text, cut to 60 characters.
fn clip(v: &serde_json::Value) -> String {
    let s = v.to_string();
    match s.char_indices().nth(60) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s,
    }
}

/// The header's times, schedule and counts must be ones a run of `case` of `n` particles
/// could have written.
pub(super) fn check_header(
    h: &Header,
    case: &Case,
    reference: &Particles,
) -> std::result::Result<(), String> {
    let n = reference.len();
    if h.rigid.len() != case.floating_count() || h.loads.len() != h.rigid.len() {
        return Err(format!(
            "holds {} floating-body states, the case has {} floating bodies",
            h.rigid.len(),
            case.floating_count()
        ));
    }
    if let Some(v) = h
        .rigid
        .iter()
        .chain(&h.loads)
        .flatten()
        .find(|v| !v.is_finite())
    {
        return Err(format!("a floating body's state holds {v}"));
    }
    for (name, v) in [
        ("time", h.time),
        ("last_dt", h.last_dt),
        ("next_diag", h.next_diag),
        ("next_vtu", h.next_vtu),
    ] {
        if !v.is_finite() {
            return Err(format!("{name} = {v} is not finite"));
        }
        if v < 0.0 {
            return Err(format!("{name} = {v} s is negative"));
        }
    }
    let end = case.time.end;
    if h.time > end + h.last_dt {
        return Err(format!(
            "at t = {} s, past this case's time.end = {end} s by more than its last step \
             ({} s): there is nothing to continue (a later time.end continues it)",
            h.time, h.last_dt
        ));
    }
    if h.last_dt > end {
        return Err(format!(
            "its last time step, {} s, is longer than the whole run (time.end = {end} s)",
            h.last_dt
        ));
    }
    if h.steps == 0 && h.time != 0.0 {
        return Err(format!("0 steps, but at t = {} s", h.time));
    }
    if h.ids != n {
        return Err(format!(
            "holds {} particle ids, this case builds {n}",
            h.ids
        ));
    }
    if h.id_base != reference.id_base() {
        return Err(format!(
            "its per-id arrays start at id {}, this case's at {}",
            h.id_base,
            reference.id_base()
        ));
    }
    if h.n > h.ids || h.ids - h.n != h.excluded.1.len() {
        return Err(format!(
            "holds {} particles and {} excluded, this case builds {n}",
            h.n,
            h.excluded.1.len()
        ));
    }
    if h.vtu_index != h.pvd.len() {
        return Err(format!(
            "the next VTU file index is {}, but {} VTU files are listed",
            h.vtu_index,
            h.pvd.len()
        ));
    }
    if let Some((t, f)) = h
        .pvd
        .iter()
        .find(|(t, _)| !t.is_finite() || *t < 0.0 || *t > h.time)
    {
        return Err(format!(
            "VTU file {f} at t = {t} s, outside 0 to the checkpoint's t = {} s",
            h.time
        ));
    }
    Ok(())
}

/// Refuses particle data no run of `case` could have written: ids that are not a permutation
/// of 0..n, a phase or body index the case does not have, a kind, phase, body or mass that is
/// not the one the case builds for that id (`reference`), a non-finite position, velocity,
/// density or pressure, a density that is not positive.
pub(super) fn check_particles(
    ps: &Particles,
    case: &Case,
    reference: &Particles,
    excluded: &CsvTable,
) -> std::result::Result<(), String> {
    let n = reference.len();
    let mut seen = vec![false; n];
    for &id in &ps.id {
        match seen.get_mut(id as usize) {
            Some(s) if !*s => *s = true,
            _ => {
                return Err(format!(
                    "particle id {id} is out of range 0..{n} or repeated"
                ))
            }
        }
    }
    if excluded.header() != crate::exclusion::EXCLUDED_HEADER {
        return Err(format!(
            "its table of excluded particles has the columns {:?}, this version's {:?}",
            excluded.header(),
            crate::exclusion::EXCLUDED_HEADER
        ));
    }
    let phases = case.fluid.phases.len();
    if let Some(&p) = ps.phase.iter().find(|&&p| usize::from(p) >= phases) {
        return Err(format!("phase index {p}, but the case has {phases} phases"));
    }
    let bodies =
        case.geometry.paddles.len() + case.geometry.booms.len() + case.geometry.bodies.len();
    if let Some(&b) = ps.body.iter().find(|&&b| usize::from(b) > bodies) {
        return Err(format!(
            "body index {b}, but the case has {bodies} moving bodies"
        ));
    }
    // the built particle of each id
    let mut of_id = vec![usize::MAX; reference.len()];
    for (j, &id) in reference.id.iter().enumerate() {
        if let Some(slot) = of_id.get_mut(id as usize) {
            *slot = j;
        }
    }
    for row in excluded.rows() {
        let id = row[2];
        let built = (id.fract() == 0.0 && (0.0..n as f64).contains(&id))
            .then(|| of_id[id as usize])
            .filter(|&j| j < reference.len());
        let ok = built.is_some_and(|j| reference.kind[j] == Kind::Fluid)
            && !std::mem::replace(&mut seen[id as usize], true);
        if !ok {
            return Err(format!(
                "excluded particle id {id} is out of range 0..{n}, repeated, still in the run, \
                 or not a fluid particle"
            ));
        }
    }
    for i in 0..ps.len() {
        let id = ps.id[i];
        let Some(&j) = of_id.get(id as usize).filter(|&&j| j < reference.len()) else {
            return Err(format!("particle id {id} is not one this case builds"));
        };
        let same = ps.kind[i] == reference.kind[j]
            && ps.phase[i] == reference.phase[j]
            && ps.body[i] == reference.body[j]
            && ps.mass[i].to_bits() == reference.mass[j].to_bits();
        if !same {
            return Err(format!(
                "particle id {id} is a {:?} particle of phase {}, body {}, mass {} kg/m; \
                 this case builds a {:?} particle of phase {}, body {}, mass {} kg/m",
                ps.kind[i],
                ps.phase[i],
                ps.body[i],
                ps.mass[i],
                reference.kind[j],
                reference.phase[j],
                reference.body[j],
                reference.mass[j]
            ));
        }
        if let Some((q, v)) = ps.first_non_finite(i) {
            return Err(format!("{q} of particle id {id} is {v}"));
        }
        if ps.rho[i] <= 0.0 {
            return Err(format!(
                "density of particle id {id} is {} kg/m³ (not positive)",
                ps.rho[i]
            ));
        }
    }
    Ok(())
}
