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

mod check;
use check::{check_case, check_header, check_magic, check_particles};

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
mod tests;
