//! Checkpoints: the full particle state and the output schedule, written atomically so a long
//! run can restart (`sph run --restart`) and continue bit for bit as if it had not stopped
//! (the neighbour sort depends only on positions and ids, and every reduction has a fixed
//! order). A checkpoint records the case it belongs to; restarting with a different case is
//! refused, except for `time.end`, which may be extended.
//!
//! # Format (version 4: version 3 plus the boundary particles' ghost offsets `gx`, `gz`)
//!
//! ```text
//! "BOOMSPH-CHECKPOINT-4\n"   magic, 21 bytes (the last digit is the format version)
//! checksum                   u64 LE: xxHash64 (seed 0) of every byte after this field
//! header length              u64 LE
//! header                     JSON: format, case_hash, case, n, time, steps, ..., arrays, recorders
//! particle arrays            n values of each array of `Particles::ARRAYS`, in order, raw LE bits
//! ```
//!
//! A checkpoint cannot lie: [`read`] verifies the checksum before it parses anything, so a
//! truncated file or a flipped bit is refused as corrupt. Every length is bounds-checked (no
//! byte string makes it panic), and what survives the checksum is checked for sense: the
//! format version, the case (its hash, and the case itself, so the message names the first
//! field that differs), finite non-negative times no later than the case's end, counts that
//! agree, finite positions, velocities and pressures, positive finite densities, ids that are
//! a permutation, and per id the kind, phase, body and mass the case builds.
//!
//! `time` may lie past `time.end` by at most the last step (the step that crossed the end,
//! checkpointed before the run could finish): restarting from it finishes the run at once.
//! A checkpoint later than that (a `time.end` shortened below it) is refused.

use crate::error::{Result, SimError};
use crate::output::atomic::write_atomic_bytes;
use crate::output::csv::CsvTable;
use crate::recorders::RecorderState;
use serde::{Deserialize, Serialize};
use sph_case::Case;
use sph_physics::particles::{Array, ArrayMut, Indexing};
use sph_physics::{BodyLoad, Kind, Particles, RigidState, StepperState};
use std::path::Path;
use xxhash_rust::xxh64::xxh64;

/// The checkpoint format version this build writes and reads.
pub const FORMAT: u32 = 6;
/// The magic's part before the version digits.
const MAGIC_STEM: &[u8] = b"BOOMSPH-CHECKPOINT-";
const MAGIC: &[u8] = b"BOOMSPH-CHECKPOINT-6\n";
/// Magic, checksum, header length.
const PREAMBLE: usize = MAGIC.len() + 8 + 8;

/// What a checkpoint holds.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    /// The stepper's state: particles, time, steps, force evaluations, last Δt.
    pub stepper: StepperState,
    /// Next diagnostics time (s).
    pub next_diag: f64,
    /// Next VTU time (s).
    pub next_vtu: f64,
    /// Next VTU file index.
    pub vtu_index: usize,
    /// Every recorder's table and state so far, in the run's recorder order.
    pub recorders: Vec<RecorderState>,
    /// The particles excluded so far (`excluded.csv`, [`crate::exclusion`]): the ids
    /// missing from the particles.
    pub excluded: CsvTable,
    /// VTU files so far (time, relative path).
    pub pvd_entries: Vec<(f64, String)>,
}

#[derive(Serialize, Deserialize)]
struct Header {
    /// [`FORMAT`] (also in the magic; kept here so the header describes itself).
    format: u32,
    /// xxHash64 of the case key's JSON, as 16 hex digits.
    case_hash: String,
    /// The case without `time.end`.
    case: serde_json::Value,
    /// Particles in the run (the per-position arrays' length).
    n: usize,
    /// Particle ids: the particles built, `n` plus those excluded.
    ids: usize,
    /// The first id of the per-id arrays (their length is `ids − id_base`; format 6 on).
    id_base: u32,
    time: f64,
    steps: u64,
    force_evaluations: u64,
    last_dt: f64,
    /// The floating bodies' states (x, z, θ, v_x, v_z, Ω).
    rigid: Vec<[f64; 6]>,
    /// Their last loads (fluid F_x, F_z, M, then the lines').
    loads: Vec<[f64; 6]>,
    next_diag: f64,
    next_vtu: f64,
    vtu_index: usize,
    pvd: Vec<(f64, String)>,
    /// The names of the particle arrays that follow the header, in order.
    arrays: Vec<String>,
    /// Per recorder: file, table, extra state.
    recorders: Vec<(String, StoredTable, Vec<Vec<u8>>)>,
    /// The excluded particles' table.
    excluded: StoredTable,
}

/// A CSV table in the header: column names, rows with NaN stored as `None`.
type StoredTable = (Vec<String>, Vec<Vec<Option<f64>>>);

/// The case as a checkpoint records it: its JSON without `time.end`.
fn case_key(case: &Case) -> serde_json::Value {
    // a case is plain data: serialising it cannot fail
    let mut v = serde_json::to_value(case).unwrap_or_default();
    if let Some(t) = v.get_mut("time").and_then(|t| t.as_object_mut()) {
        t.remove("end");
    }
    v
}

/// The hash of a case key: xxHash64 of its JSON text (objects with sorted keys), as 16 hex
/// digits.
fn case_hash(key: &serde_json::Value) -> String {
    let text = serde_json::to_vec(key).unwrap_or_default();
    format!("{:016x}", xxh64(&text, 0))
}

/// Writes a checkpoint atomically.
pub fn write(path: &Path, case: &Case, c: &Checkpoint) -> Result<()> {
    let out = encode(path, case, c)?;
    write_atomic_bytes(path, &out).map_err(crate::error::io_at("writing", path))
}

/// The bytes of a checkpoint (`path` only names the file in an error).
pub fn encode(path: &Path, case: &Case, c: &Checkpoint) -> Result<Vec<u8>> {
    let st = &c.stepper;
    let ps = &st.particles;
    let key = case_key(case);
    let header = Header {
        format: FORMAT,
        case_hash: case_hash(&key),
        case: key,
        n: ps.len(),
        ids: ps.id_count(),
        id_base: ps.id_base(),
        time: st.time,
        steps: st.steps,
        force_evaluations: st.force_evaluations,
        last_dt: st.last_dt,
        rigid: st.rigid.iter().map(RigidState::to_array).collect(),
        loads: st
            .loads
            .iter()
            .map(|l| {
                let (f, e) = (l.fluid, l.external);
                [f[0], f[1], f[2], e[0], e[1], e[2]]
            })
            .collect(),
        next_diag: c.next_diag,
        next_vtu: c.next_vtu,
        vtu_index: c.vtu_index,
        pvd: c.pvd_entries.clone(),
        arrays: Particles::ARRAYS
            .iter()
            .map(|a| a.name.to_string())
            .collect(),
        recorders: c
            .recorders
            .iter()
            .map(|r| {
                (
                    r.file.clone(),
                    (r.table.header().to_vec(), rows_out(r.table.rows())),
                    r.extra.clone(),
                )
            })
            .collect(),
        excluded: (c.excluded.header().to_vec(), rows_out(c.excluded.rows())),
    };
    let hj = serde_json::to_vec(&header).map_err(|source| SimError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    let (by_position, by_id) = bytes_per_particle();
    let mut out =
        Vec::with_capacity(PREAMBLE + hj.len() + ps.len() * by_position + by_id_len(ps) * by_id);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&[0; 8]); // the checksum, filled in below
    out.extend_from_slice(&(hj.len() as u64).to_le_bytes());
    out.extend_from_slice(&hj);
    // every per-particle array, in the order of `Particles::ARRAYS`, as raw little-endian bits
    ps.for_each_array(|_, _, array| match array {
        Array::F64(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        Array::U8(v) => out.extend_from_slice(v),
        Array::U16(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        Array::U32(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        Array::Kind(v) => out.extend(v.iter().map(|&k| k as u8)),
    });
    seal(&mut out);
    Ok(out)
}

/// Writes the checksum of a checkpoint's bytes (of everything after the checksum field) into
/// that field. A no-op on bytes too short to hold one.
fn seal(bytes: &mut [u8]) {
    let at = MAGIC.len();
    if bytes.len() >= at + 8 {
        let sum = xxh64(&bytes[at + 8..], 0);
        bytes[at..at + 8].copy_from_slice(&sum.to_le_bytes());
    }
}

/// The length of the per-id arrays of `ps`.
fn by_id_len(ps: &Particles) -> usize {
    ps.id_count() - ps.id_base() as usize
}

/// Bytes per particle of the arrays of `Particles::ARRAYS`: of those indexed by position, and
/// of those by id.
fn bytes_per_particle() -> (usize, usize) {
    let mut size = (0, 0);
    Particles::default().for_each_array(|_, indexing, array| {
        let b = match array {
            Array::F64(_) => 8,
            Array::U8(_) | Array::Kind(_) => 1,
            Array::U16(_) => 2,
            Array::U32(_) => 4,
        };
        match indexing {
            Indexing::Position => size.0 += b,
            Indexing::Id => size.1 += b,
        }
    });
    size
}

/// A bounds-checked cursor over a checkpoint's bytes.
struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn remaining(&self) -> usize {
        self.b.len().saturating_sub(self.at)
    }
    /// The next `n` bytes, or `None` past the end.
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.b.len())?;
        let s = &self.b[self.at..end];
        self.at = end;
        Some(s)
    }
    fn u64(&mut self) -> Option<u64> {
        self.take(8).map(|s| u64::from_le_bytes(le8(s)))
    }
    /// `n` items of `size` bytes.
    fn items(&mut self, n: usize, size: usize) -> Option<&'a [u8]> {
        self.take(n.checked_mul(size)?)
    }
}

/// The first 8 bytes of `s` (zero-padded) as an array.
fn le8(s: &[u8]) -> [u8; 8] {
    let mut a = [0; 8];
    let k = s.len().min(8);
    a[..k].copy_from_slice(&s[..k]);
    a
}

/// Reads the checkpoint at `path`, written by a run of `case`. `reference` is the case's
/// built particles (`build(case).particles`): a checkpoint whose particle count, or whose
/// kind, phase, body or mass of some particle id, differs from them is refused.
///
/// # Errors
///
/// [`SimError::Checkpoint`] naming the path and the reason for a file that cannot be read, is
/// not a checkpoint of this format version, is corrupt (its checksum does not match),
/// belongs to another case, or holds a state no run of `case` could have written.
pub fn read(path: &Path, case: &Case, reference: &Particles) -> Result<Checkpoint> {
    let bytes = std::fs::read(path).map_err(|e| refused(path, &format!("cannot be read: {e}")))?;
    decode(&bytes, path, case, reference)
}

/// [`read`] of a checkpoint's bytes (`path` only names the file in an error). Never panics,
/// whatever the bytes.
///
/// # Errors
///
/// As [`read`].
pub fn decode(bytes: &[u8], path: &Path, case: &Case, reference: &Particles) -> Result<Checkpoint> {
    let fail = |reason: String| refused(path, &reason);
    let mut r = Reader { b: bytes, at: 0 };
    check_magic(bytes).map_err(fail)?;
    r.at = MAGIC.len();
    let stored_sum = r.u64().ok_or_else(|| {
        fail(format!(
            "truncated: {} bytes, shorter than the {PREAMBLE} bytes of a checkpoint's preamble",
            bytes.len()
        ))
    })?;
    if xxh64(&bytes[r.at..], 0) != stored_sum {
        return Err(fail(
            "checksum mismatch (the file is corrupt: truncated, or changed after it was written)"
                .into(),
        ));
    }
    let hl = r.u64().ok_or_else(|| {
        fail(format!(
            "truncated: {} bytes, shorter than the {PREAMBLE} bytes of a checkpoint's preamble",
            bytes.len()
        ))
    })?;
    let header_bytes = usize::try_from(hl)
        .ok()
        .and_then(|hl| r.take(hl))
        .ok_or_else(|| {
            fail(format!(
                "header length {hl} bytes, but only {} bytes follow it",
                r.remaining()
            ))
        })?;
    let header: Header = serde_json::from_slice(header_bytes)
        .map_err(|e| fail(format!("bad checkpoint header: {e}")))?;
    if header.format != FORMAT {
        return Err(fail(format!(
            "its header says format {}, its magic format {FORMAT}",
            header.format
        )));
    }
    check_case(&header, case).map_err(fail)?;
    let names: Vec<&str> = Particles::ARRAYS.iter().map(|a| a.name).collect();
    if header.arrays != names {
        return Err(fail(format!(
            "holds the arrays {:?}, this version of boomsph has {names:?}",
            header.arrays
        )));
    }
    check_header(&header, case, reference).map_err(fail)?;
    let (by_position, by_id) = bytes_per_particle();
    let id_entries = header.ids - header.id_base as usize;
    let need = header
        .n
        .checked_mul(by_position)
        .zip(id_entries.checked_mul(by_id))
        .and_then(|(a, b)| a.checked_add(b));
    if need != Some(r.remaining()) {
        return Err(fail(format!(
            "{} bytes of particle data, but {} particles and {id_entries} per-id entries take {} bytes",
            r.remaining(),
            header.n,
            need.map_or_else(|| "more than 2^64".to_string(), |b| b.to_string())
        )));
    }
    let mut ps = read_particles(&mut r, header.n, id_entries).map_err(fail)?;
    ps.set_id_base(header.id_base);
    let (h, rows) = header.excluded;
    let excluded =
        table_in(&h, rows).map_err(|e| fail(format!("the table of excluded particles: {e}")))?;
    check_particles(&ps, case, reference, &excluded).map_err(fail)?;
    let mut recorders = Vec::with_capacity(header.recorders.len());
    for (file, (h, rows), extra) in header.recorders {
        let table = table_in(&h, rows).map_err(|e| fail(format!("the table of {file}: {e}")))?;
        recorders.push(RecorderState { file, table, extra });
    }
    Ok(Checkpoint {
        stepper: StepperState {
            particles: ps,
            time: header.time,
            steps: header.steps,
            force_evaluations: header.force_evaluations,
            last_dt: header.last_dt,
            rigid: header
                .rigid
                .into_iter()
                .map(RigidState::from_array)
                .collect(),
            loads: header
                .loads
                .into_iter()
                .map(|[a, b, c, d, e, f]| BodyLoad {
                    fluid: [a, b, c],
                    external: [d, e, f],
                })
                .collect(),
        },
        next_diag: header.next_diag,
        next_vtu: header.next_vtu,
        vtu_index: header.vtu_index,
        recorders,
        excluded,
        pvd_entries: header.pvd,
    })
}

/// The magic: this format's, or the reason a file is not a checkpoint this build reads.
fn check_magic(bytes: &[u8]) -> std::result::Result<(), String> {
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
fn check_case(h: &Header, case: &Case) -> std::result::Result<(), String> {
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
fn check_header(h: &Header, case: &Case, reference: &Particles) -> std::result::Result<(), String> {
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

/// The particle arrays of `n` particles of `ids` ids, in the order of `Particles::ARRAYS`
/// (the caller has checked that the reader holds exactly their bytes).
fn read_particles(
    r: &mut Reader,
    n_position: usize,
    ids: usize,
) -> std::result::Result<Particles, String> {
    let mut ps = Particles::default();
    let mut result = Ok(());
    ps.for_each_array_mut(|name, indexing, array| {
        if result.is_err() {
            return;
        }
        let n = match indexing {
            Indexing::Position => n_position,
            Indexing::Id => ids,
        };
        let truncated = || format!("truncated in the particle array {name}");
        result = (|| {
            match array {
                ArrayMut::F64(v) => {
                    *v = r
                        .items(n, 8)
                        .ok_or_else(truncated)?
                        .chunks_exact(8)
                        .map(|c| f64::from_le_bytes(le8(c)))
                        .collect()
                }
                ArrayMut::U8(v) => *v = r.take(n).ok_or_else(truncated)?.to_vec(),
                ArrayMut::U16(v) => {
                    *v = r
                        .items(n, 2)
                        .ok_or_else(truncated)?
                        .chunks_exact(2)
                        .map(|c| u16::from_le_bytes([c[0], c[1]]))
                        .collect()
                }
                ArrayMut::U32(v) => {
                    *v = r
                        .items(n, 4)
                        .ok_or_else(truncated)?
                        .chunks_exact(4)
                        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                        .collect()
                }
                ArrayMut::Kind(v) => {
                    let bytes = r.take(n).ok_or_else(truncated)?;
                    if let Some(k) = bytes.iter().find(|&&k| k > 1) {
                        return Err(format!("particle kind byte {k} (0 fluid, 1 boundary)"));
                    }
                    *v = bytes
                        .iter()
                        .map(|&k| if k == 0 { Kind::Fluid } else { Kind::Boundary })
                        .collect()
                }
            }
            Ok(())
        })();
    });
    result?;
    if r.remaining() != 0 {
        return Err("longer than its particle count says".into());
    }
    Ok(ps)
}

/// Refuses particle data no run of `case` could have written: ids that are not a permutation
/// of 0..n, a phase or body index the case does not have, a kind, phase, body or mass that is
/// not the one the case builds for that id (`reference`), a non-finite position, velocity,
/// density or pressure, a density that is not positive.
fn check_particles(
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
        for (q, v) in [
            ("x", ps.x[i]),
            ("z", ps.z[i]),
            ("vx", ps.vx[i]),
            ("vz", ps.vz[i]),
            ("rho", ps.rho[i]),
            ("p", ps.p[i]),
        ] {
            if !v.is_finite() {
                return Err(format!("{q} of particle id {id} is {v}"));
            }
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

fn refused(path: &Path, reason: &str) -> SimError {
    SimError::Checkpoint {
        path: path.to_path_buf(),
        reason: reason.to_string(),
    }
}

fn rows_out(rows: &[Vec<f64>]) -> Vec<Vec<Option<f64>>> {
    rows.iter()
        .map(|r| r.iter().map(|&v| (!v.is_nan()).then_some(v)).collect())
        .collect()
}

/// A stored table back as a [`CsvTable`]; an error (not a panic) for column names a CSV
/// header cannot hold or a row whose length is not the header's.
fn table_in(
    header: &[String],
    rows: Vec<Vec<Option<f64>>>,
) -> std::result::Result<CsvTable, String> {
    if let Some(c) = header.iter().find(|c| c.contains([',', '\n', '\r'])) {
        return Err(format!("column name {c:?}"));
    }
    if let Some(c) = header.first().filter(|c| c.trim_start().starts_with('#')) {
        return Err(format!("first column name {c:?}"));
    }
    if let Some((i, r)) = rows
        .iter()
        .enumerate()
        .find(|(_, r)| r.len() != header.len())
    {
        return Err(format!(
            "row {i} has {} values, the header {} columns",
            r.len(),
            header.len()
        ));
    }
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut t = CsvTable::new(&h);
    for row in rows {
        t.push(row.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect());
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::build;
    use crate::exclusion::Exclusion;
    use crate::recorders::recorders;
    use proptest::prelude::*;
    use serde_json::Value;
    use sph_case::parse_case_str;
    use sph_kernels::WendlandC2;
    use std::sync::OnceLock;

    /// Water and oil in a tank with a boom: two phases, a moving body, oil routes.
    const TANK: &str = r#"Case(
        name: "checkpoint",
        fluid: (
            dx: 0.02,
            phases: [(name: "water", rho0: 1000.0), (name: "oil", rho0: 800.0)],
            blocks: [
                Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 1.0, z1: 0.2),
                Rectangle(phase: "oil", x0: 0.1, z0: 0.16, x1: 0.3, z1: 0.2),
            ],
        ),
        geometry: (
            walls: [Tank(x0: 0.0, z0: 0.0, width: 1.0, height: 0.3)],
            booms: [(name: "boom", x: 0.6, freeboard: 0.05, draught: 0.1, thickness: 0.06)],
        ),
        time: (end: 0.01),
    )"#;

    const PATH: &str = "out/checkpoint.bin";

    struct Fixture {
        case: Case,
        reference: Particles,
        checkpoint: Checkpoint,
        bytes: Vec<u8>,
    }

    /// The tank case and a checkpoint of it at t = 4 ms: the built particles in reverse
    /// order (a run's are in cell order) less two excluded ones, the recorders' tables with a
    /// row holding a NaN.
    fn fixture() -> &'static Fixture {
        static F: OnceLock<Fixture> = OnceLock::new();
        F.get_or_init(|| {
            let case =
                parse_case_str(TANK, Path::new("tank.ron")).unwrap_or_else(|e| panic!("{e}"));
            let built = build(&case);
            let mut ps = built.particles.clone();
            let order: Vec<u32> = (0..ps.len() as u32).rev().collect();
            ps.permute(&order, false);
            // two fluid particles excluded: one below the bed, one out of the density band
            let mut exclusion = Exclusion::new(&case, &built);
            let fluid: Vec<usize> = (0..ps.len())
                .filter(|&i| ps.kind[i] == Kind::Fluid)
                .collect();
            ps.z[fluid[3]] = -2.0;
            ps.rho[fluid[8]] *= 1.4;
            let keep = exclusion.scan(&ps, 0.003, 30).expect("two excluded");
            ps.retain(&keep);
            let mut states: Vec<RecorderState> = recorders::<WendlandC2>(&case, &built)
                .iter()
                .map(|r| r.state())
                .collect();
            let cols = states[0].table.header().len();
            let mut row: Vec<f64> = (0..cols).map(|i| i as f64 * 0.5).collect();
            row[cols - 1] = f64::NAN;
            states[0].table.push(row);
            let checkpoint = Checkpoint {
                stepper: StepperState {
                    particles: ps,
                    time: 0.004,
                    steps: 40,
                    force_evaluations: 80,
                    last_dt: 1e-4,
                    rigid: Vec::new(),
                    loads: Vec::new(),
                },
                next_diag: 0.00405,
                next_vtu: 0.005,
                vtu_index: 2,
                recorders: states,
                excluded: exclusion.table().clone(),
                pvd_entries: vec![
                    (0.0, "vtu/particles_00000.vtu".into()),
                    (0.0025, "vtu/particles_00001.vtu".into()),
                ],
            };
            let bytes =
                encode(Path::new(PATH), &case, &checkpoint).unwrap_or_else(|e| panic!("{e}"));
            Fixture {
                case,
                reference: built.particles,
                checkpoint,
                bytes,
            }
        })
    }

    fn decode_fixture(bytes: &[u8]) -> Result<Checkpoint> {
        let f = fixture();
        decode(bytes, Path::new(PATH), &f.case, &f.reference)
    }

    /// The reason `bytes` are refused (panics if they are accepted).
    fn reason(bytes: &[u8]) -> String {
        match decode_fixture(bytes) {
            Err(SimError::Checkpoint { path, reason }) => {
                assert_eq!(path, Path::new(PATH));
                reason
            }
            Err(e) => panic!("refused with the wrong error: {e}"),
            Ok(_) => panic!("a corrupt checkpoint was accepted"),
        }
    }

    fn assert_refused(bytes: &[u8], expected: &str) {
        let r = reason(bytes);
        assert!(r.contains(expected), "expected `{expected}` in: {r}");
    }

    /// The fixture encoded after `modify`, with its checksum recomputed (as a buggy writer
    /// would make it) and with the original's checksum (a file changed after it was written).
    fn modified(modify: impl FnOnce(&mut Checkpoint)) -> (Vec<u8>, Vec<u8>) {
        let f = fixture();
        let mut c = f.checkpoint.clone();
        modify(&mut c);
        let sealed = encode(Path::new(PATH), &f.case, &c).unwrap_or_else(|e| panic!("{e}"));
        let mut unsealed = sealed.clone();
        unsealed[MAGIC.len()..MAGIC.len() + 8]
            .copy_from_slice(&f.bytes[MAGIC.len()..MAGIC.len() + 8]);
        (sealed, unsealed)
    }

    /// Both forms of [`modified`] refused: the resealed one with `expected`, the other as
    /// corrupt.
    fn assert_modification_refused(modify: impl FnOnce(&mut Checkpoint), expected: &str) {
        let (sealed, unsealed) = modified(modify);
        assert_refused(&sealed, expected);
        assert_refused(&unsealed, "checksum mismatch");
    }

    /// The fixture's header as JSON, edited by `edit`, written back (length and checksum
    /// recomputed).
    fn with_header(edit: impl FnOnce(&mut Value)) -> Vec<u8> {
        let b = &fixture().bytes;
        let hl = u64::from_le_bytes(le8(&b[MAGIC.len() + 8..])) as usize;
        let mut header: Value = serde_json::from_slice(&b[PREAMBLE..PREAMBLE + hl]).unwrap();
        edit(&mut header);
        let hj = serde_json::to_vec(&header).unwrap();
        let mut out = b[..MAGIC.len() + 8].to_vec();
        out.extend_from_slice(&(hj.len() as u64).to_le_bytes());
        out.extend_from_slice(&hj);
        out.extend_from_slice(&b[PREAMBLE + hl..]);
        seal(&mut out);
        out
    }

    /// The offset in the fixture's bytes of particle `i` of array `name`.
    fn offset_of(name: &str, i: usize) -> usize {
        let b = &fixture().bytes;
        let reference = &fixture().reference;
        let ids = reference.len() - reference.id_base() as usize;
        let run = fixture().checkpoint.stepper.particles.len();
        let hl = u64::from_le_bytes(le8(&b[MAGIC.len() + 8..])) as usize;
        let mut at = PREAMBLE + hl;
        let mut found = None;
        Particles::default().for_each_array(|a, indexing, array| {
            let n = match indexing {
                Indexing::Position => run,
                Indexing::Id => ids,
            };
            let size = match array {
                Array::F64(_) => 8,
                Array::U8(_) | Array::Kind(_) => 1,
                Array::U16(_) => 2,
                Array::U32(_) => 4,
            };
            if a == name {
                found.get_or_insert(at + i * size);
            }
            at += n * size;
        });
        found.unwrap_or_else(|| panic!("no array {name}"))
    }

    fn resealed(mut b: Vec<u8>) -> Vec<u8> {
        seal(&mut b);
        b
    }

    fn bits(ps: &Particles) -> Vec<u64> {
        let mut v = Vec::new();
        ps.for_each_array(|_, _, a| match a {
            Array::F64(x) => v.extend(x.iter().map(|x| x.to_bits())),
            Array::U8(x) => v.extend(x.iter().map(|&x| u64::from(x))),
            Array::U16(x) => v.extend(x.iter().map(|&x| u64::from(x))),
            Array::U32(x) => v.extend(x.iter().map(|&x| u64::from(x))),
            Array::Kind(x) => v.extend(x.iter().map(|&x| x as u64)),
        });
        v
    }

    #[test]
    fn a_checkpoint_reads_back_bit_for_bit() {
        let f = fixture();
        assert!(f.bytes.starts_with(MAGIC));
        let c = decode_fixture(&f.bytes).unwrap_or_else(|e| panic!("{e}"));
        let (a, b) = (&f.checkpoint, &c);
        assert_eq!(bits(&a.stepper.particles), bits(&b.stepper.particles));
        assert_eq!(a.stepper.time.to_bits(), b.stepper.time.to_bits());
        assert_eq!(a.stepper.last_dt.to_bits(), b.stepper.last_dt.to_bits());
        assert_eq!(
            (a.stepper.steps, a.stepper.force_evaluations, a.vtu_index),
            (b.stepper.steps, b.stepper.force_evaluations, b.vtu_index)
        );
        assert_eq!(a.next_diag.to_bits(), b.next_diag.to_bits());
        assert_eq!(a.next_vtu.to_bits(), b.next_vtu.to_bits());
        assert_eq!(a.pvd_entries, b.pvd_entries);
        assert_eq!(a.recorders.len(), b.recorders.len());
        for (x, y) in a.recorders.iter().zip(&b.recorders) {
            assert_eq!((&x.file, &x.extra), (&y.file, &y.extra));
            assert_eq!(x.table.header(), y.table.header());
            let row_bits = |t: &CsvTable| -> Vec<Vec<u64>> {
                t.rows()
                    .iter()
                    .map(|r| r.iter().map(|v| v.to_bits()).collect())
                    .collect()
            };
            assert_eq!(row_bits(&x.table), row_bits(&y.table), "{}", x.file);
        }
        // the oil routes of the boom: one per particle
        assert!(b
            .recorders
            .iter()
            .any(|r| r.extra.iter().any(|e| e.len() == f.reference.len())));
        // and through a file
        let dir = std::env::temp_dir().join(format!("boomsph-checkpoint-{}", std::process::id()));
        let path = dir.join("checkpoint.bin");
        write(&path, &f.case, &f.checkpoint).unwrap_or_else(|e| panic!("{e}"));
        let c = read(&path, &f.case, &f.reference).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            bits(&c.stepper.particles),
            bits(&f.checkpoint.stepper.particles)
        );
        let _ = std::fs::remove_dir_all(&dir);
        let missing = read(&path, &f.case, &f.reference).unwrap_err().to_string();
        assert!(
            missing.contains("checkpoint.bin") && missing.contains("cannot be read"),
            "{missing}"
        );
    }

    #[test]
    fn truncated_checkpoints_are_refused() {
        let b = &fixture().bytes;
        let hl = u64::from_le_bytes(le8(&b[MAGIC.len() + 8..])) as usize;
        for len in [
            0,
            1,
            MAGIC.len() - 1,
            MAGIC.len(),
            MAGIC.len() + 7,
            MAGIC.len() + 8,
            PREAMBLE - 1,
            PREAMBLE,
            PREAMBLE + hl / 2,
            PREAMBLE + hl,
            PREAMBLE + hl + 1,
            b.len() / 2,
            b.len() - 1,
        ] {
            let r = reason(&b[..len]);
            assert!(
                r.contains("truncated") || r.contains("checksum mismatch"),
                "truncated to {len} bytes: {r}"
            );
            // with the checksum of what is left, the lengths catch it
            if len >= PREAMBLE {
                let r = reason(&resealed(b[..len].to_vec()));
                assert!(
                    r.contains("header length")
                        || r.contains("bad checkpoint header")
                        || r.contains("bytes of particle data"),
                    "truncated to {len} bytes and resealed: {r}"
                );
            }
        }
        // a byte too many
        let mut longer = b.clone();
        longer.push(0);
        assert_refused(&longer, "checksum mismatch");
        assert_refused(&resealed(longer), "bytes of particle data");
    }

    #[test]
    fn a_header_length_of_u64_max_is_refused() {
        let mut b = fixture().bytes.clone();
        b[MAGIC.len() + 8..PREAMBLE].copy_from_slice(&u64::MAX.to_le_bytes());
        assert_refused(&b, "checksum mismatch");
        assert_refused(
            &resealed(b),
            "header length 18446744073709551615 bytes, but only",
        );
    }

    #[test]
    fn a_particle_count_off_by_one_is_refused() {
        let n = fixture().reference.len();
        let run = fixture().checkpoint.stepper.particles.len();
        assert_eq!(run, n - 2);
        for m in [run - 1, run + 1] {
            let b = with_header(|h| h["n"] = m.into());
            assert_refused(
                &b,
                &format!("holds {m} particles and 2 excluded, this case builds {n}"),
            );
        }
        let b = with_header(|h| h["ids"] = (n + 1).into());
        assert_refused(
            &b,
            &format!("holds {} particle ids, this case builds {n}", n + 1),
        );
        // one particle's bytes fewer, with the count to match
        let (sealed, unsealed) = modified(|c| {
            let p = &mut c.stepper.particles;
            let mut keep = vec![true; p.len()];
            keep[0] = false;
            p.retain(&keep);
        });
        assert_refused(
            &sealed,
            &format!(
                "holds {} particles and 2 excluded, this case builds {n}",
                run - 1
            ),
        );
        assert_refused(&unsealed, "checksum mismatch");
    }

    #[test]
    fn a_table_of_excluded_particles_that_does_not_fit_is_refused() {
        let f = fixture();
        let excluded: Vec<f64> = f.checkpoint.excluded.rows().iter().map(|r| r[2]).collect();
        assert_eq!(excluded.len(), 2);
        // an excluded id that is still in the run
        let in_run = f64::from(f.checkpoint.stepper.particles.id[0]);
        let with_rows = |rows: Vec<Vec<f64>>| {
            modified(move |c| {
                let mut t = CsvTable::new(&crate::exclusion::EXCLUDED_HEADER);
                for r in rows {
                    t.push(r);
                }
                c.excluded = t;
            })
            .0
        };
        let row = |id: f64| {
            let mut r = f.checkpoint.excluded.rows()[0].clone();
            r[2] = id;
            r
        };
        for (rows, expected) in [
            (vec![row(excluded[0]), row(in_run)], "excluded particle id"),
            (vec![row(excluded[0]), row(excluded[0])], "repeated"),
            (vec![row(excluded[0]), row(1e9)], "out of range"),
            (vec![row(excluded[0]), row(0.5)], "excluded particle id 0.5"),
            (vec![row(excluded[0])], "holds"),
        ] {
            assert_refused(&with_rows(rows), expected);
        }
        // a boundary particle cannot have been excluded
        let wall = (0..f.reference.len())
            .find(|&j| f.reference.kind[j] == Kind::Boundary)
            .unwrap();
        let wall_id = f64::from(f.reference.id[wall]);
        let (sealed, _) = modified(move |c| {
            let p = &mut c.stepper.particles;
            let i = (0..p.len())
                .find(|&i| f64::from(p.id[i]) == wall_id)
                .unwrap();
            let mut keep = vec![true; p.len()];
            keep[i] = false;
            p.retain(&keep);
            let mut r = c.excluded.rows()[0].clone();
            r[2] = wall_id;
            c.excluded.push(r);
        });
        assert_refused(&sealed, "not a fluid particle");
        // and the table's columns are this version's
        let (sealed, _) = modified(|c| {
            let mut renamed = crate::exclusion::EXCLUDED_HEADER;
            renamed[4] = "why";
            let mut t = CsvTable::new(&renamed);
            for r in c.excluded.rows() {
                t.push(r.clone());
            }
            c.excluded = t;
        });
        assert_refused(&sealed, "its table of excluded particles has the columns");
    }

    #[test]
    fn bad_particle_data_is_refused() {
        assert_modification_refused(
            |c| c.stepper.particles.id[3] = 1_000_000_000,
            "particle id 1000000000 is out of range",
        );
        assert_modification_refused(
            |c| c.stepper.particles.id[3] = c.stepper.particles.id[4],
            "or repeated",
        );
        assert_modification_refused(
            |c| c.stepper.particles.phase[0] = 9,
            "phase index 9, but the case has 2 phases",
        );
        assert_modification_refused(|c| c.stepper.particles.body[0] = 7, "body index 7");
        assert_modification_refused(
            |c| c.stepper.particles.rho[5] = f64::NAN,
            "rho of particle id",
        );
        assert_modification_refused(
            |c| c.stepper.particles.x[5] = f64::INFINITY,
            "x of particle id",
        );
        assert_modification_refused(|c| c.stepper.particles.rho[5] = 0.0, "not positive");
        assert_modification_refused(|c| c.stepper.particles.rho[5] = -1000.0, "not positive");
        // a kind or phase that is valid, but not the one the case builds for that id
        assert_modification_refused(
            |c| {
                let k = &mut c.stepper.particles.kind[0];
                *k = if *k == Kind::Fluid {
                    Kind::Boundary
                } else {
                    Kind::Fluid
                };
            },
            "this case builds a",
        );
        assert_modification_refused(
            |c| {
                let p = &mut c.stepper.particles;
                let i = (0..p.len()).find(|&i| p.kind[i] == Kind::Fluid).unwrap();
                p.phase[i] = 1 - p.phase[i];
            },
            "this case builds a",
        );
        assert_modification_refused(|c| c.stepper.particles.mass[0] *= 1.5, "this case builds a");
    }

    #[test]
    fn a_kind_byte_of_7_is_refused() {
        let mut b = fixture().bytes.clone();
        b[offset_of("kind", 10)] = 7;
        assert_refused(&b, "checksum mismatch");
        assert_refused(&resealed(b), "particle kind byte 7 (0 fluid, 1 boundary)");
    }

    #[test]
    fn one_flipped_bit_is_refused() {
        let f = fixture();
        // one bit of a density (its lowest mantissa bit: still a plausible density)
        let mut b = f.bytes.clone();
        b[offset_of("rho", 17)] ^= 1;
        assert_refused(&b, "checksum mismatch (the file is corrupt");
        // a bit anywhere: in the magic, the checksum, the header length, the header, the arrays
        let step = (f.bytes.len() / 97).max(1);
        for at in (0..f.bytes.len()).step_by(step).chain([f.bytes.len() - 1]) {
            for bit in [0, 7] {
                let mut b = f.bytes.clone();
                b[at] ^= 1 << bit;
                let r = reason(&b);
                assert!(
                    r.contains("checksum mismatch") || at < MAGIC.len(),
                    "bit {bit} of byte {at} flipped: {r}"
                );
            }
        }
    }

    #[test]
    fn bad_times_and_counts_are_refused() {
        let b = with_header(|h| h["time"] = (-5.0).into());
        assert_refused(&b, "time = -5 s is negative");
        let b = with_header(|h| h["time"] = 1e300.into());
        assert_refused(&b, "past this case's time.end = 0.01 s");
        let b = with_header(|h| {
            h["time"] = 1e300.into();
            h["last_dt"] = 1e300.into();
        });
        assert_refused(&b, "longer than the whole run");
        // NaN and infinities cannot be JSON numbers: serde_json writes null
        let (sealed, unsealed) = modified(|c| c.stepper.time = f64::NAN);
        assert_refused(&sealed, "bad checkpoint header");
        assert_refused(&unsealed, "checksum mismatch");
        assert_modification_refused(|c| c.next_diag = -1.0, "next_diag = -1 s is negative");
        assert_modification_refused(|c| c.stepper.last_dt = -1e-4, "last_dt");
        assert_modification_refused(|c| c.stepper.steps = 0, "0 steps, but at t = 0.004 s");
        assert_modification_refused(|c| c.vtu_index = 7, "VTU files are listed");
        assert_modification_refused(
            |c| c.pvd_entries[1].0 = 0.5,
            "outside 0 to the checkpoint's t",
        );
        // within its last step past the end: accepted (the run finishes at once)
        let (sealed, _) = modified(|c| c.stepper.time = 0.01 + 0.5e-4);
        assert!(decode_fixture(&sealed).is_ok());
    }

    #[test]
    fn a_bad_recorder_table_is_refused() {
        let b = with_header(|h| {
            let rows = &mut h["recorders"][0][1][1];
            rows[0].as_array_mut().unwrap().pop();
        });
        assert_refused(&b, "row 0 has");
        let b = with_header(|h| h["recorders"][0][1][0][0] = "a,b".into());
        assert_refused(&b, "column name \"a,b\"");
    }

    #[test]
    fn another_case_another_format_and_another_file_are_refused() {
        let f = fixture();
        let mut other = f.case.clone();
        other.time.cfl = 0.1;
        let r = decode(&f.bytes, Path::new(PATH), &other, &f.reference)
            .unwrap_err()
            .to_string();
        assert!(
            r.contains("written for a different case: time.cfl is 0.2 in the checkpoint, 0.1 now"),
            "{r}"
        );
        // time.end may change
        let mut longer = f.case.clone();
        longer.time.end = 0.02;
        assert!(decode(&f.bytes, Path::new(PATH), &longer, &f.reference).is_ok());
        // a case hash that does not match the case (a writer's bug)
        let b = with_header(|h| h["case_hash"] = "0123456789abcdef".into());
        assert_refused(&b, "case hash 0123456789abcdef in the checkpoint");
        let b = with_header(|h| h["format"] = 7.into());
        assert_refused(&b, "its header says format 7");
        let b = with_header(|h| h["id_base"] = 0.into());
        assert_refused(&b, "its per-id arrays start at id 0, this case's at");
        let b = with_header(|h| h["arrays"][0] = "y".into());
        assert_refused(&b, "holds the arrays");
        // the previous format
        let mut v2 = b"BOOMSPH-CHECKPOINT-5\n".to_vec();
        v2.extend_from_slice(&f.bytes[MAGIC.len()..]);
        assert_refused(&v2, "format version 5; this boomsph reads version 6");
        assert_refused(b"Case(name: \"x\")", "not a boomsph checkpoint");
        assert_refused(&[0xff; 100], "not a boomsph checkpoint");
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 256,
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Bytes changed anywhere (or in the header), then perhaps truncated, perhaps
        /// resealed with a fresh checksum (so that the parser behind it is reached): the
        /// reader answers Ok or Err and never panics.
        #[test]
        fn the_reader_never_panics(
            changes in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..8),
            in_header in any::<bool>(),
            cut in proptest::option::of(any::<usize>()),
            reseal in any::<bool>(),
        ) {
            let f = fixture();
            let mut b = f.bytes.clone();
            let hl = u64::from_le_bytes(le8(&b[MAGIC.len() + 8..])) as usize;
            for (at, byte) in changes {
                let i = if in_header { PREAMBLE + at % hl } else { at % b.len() };
                b[i] = byte;
            }
            if let Some(c) = cut {
                b.truncate(c % (b.len() + 1));
            }
            if reseal {
                seal(&mut b);
            }
            let _ = decode_fixture(&b);
        }

        /// Arbitrary bytes after the magic, sealed.
        #[test]
        fn arbitrary_bytes_are_refused(
            tail in proptest::collection::vec(any::<u8>(), 0..300),
            header_len in 0u64..400,
        ) {
            let mut b = MAGIC.to_vec();
            b.extend_from_slice(&[0; 8]);
            b.extend_from_slice(&header_len.to_le_bytes());
            b.extend_from_slice(&tail);
            seal(&mut b);
            prop_assert!(decode_fixture(&b).is_err());
        }
    }
}
