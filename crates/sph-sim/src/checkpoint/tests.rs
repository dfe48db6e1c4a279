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
        let case = parse_case_str(TANK, Path::new("tank.ron")).unwrap_or_else(|e| panic!("{e}"));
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
        let bytes = encode(Path::new(PATH), &case, &checkpoint).unwrap_or_else(|e| panic!("{e}"));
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
    unsealed[MAGIC.len()..MAGIC.len() + 8].copy_from_slice(&f.bytes[MAGIC.len()..MAGIC.len() + 8]);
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
