//! A run that stops part-way and continues from its checkpoint (`--restart`) must write the
//! same files, bit for bit, as one that ran straight through (`sim/checkpoint.rs`: "continue
//! bit for bit as if it had not stopped").
//!
//! Two ways of stopping: in-process, the observer (called at every diagnostics sample, after a
//! checkpoint was written at the end of the previous step) unwinds out of `run` like a crash;
//! and a real `sph run` child process killed at an arbitrary step after a few checkpoints.

use boomsph_tests::{
    assert_same_outputs, case_path, compare_outputs, describe, dry_probe, sph, sph_command,
    stray_files, tiny_dam_break, tiny_dam_break_args, wet_probe, Scratch,
};
use sph_case::Case;
use sph_sim::{run, RunOptions, RunReport, Sample};
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

/// The unwind payload of a simulated crash.
struct Crash;

const THREADS: usize = 2;

fn options(out: &Path, restart: bool) -> RunOptions {
    let mut opts = RunOptions::new(out);
    opts.threads = Some(THREADS);
    opts.restart = restart;
    opts
}

/// The tiny dam break shortened to 0.01 s (about 200 steps; 21 diagnostics samples, a VTU
/// frame at every fifth), with a checkpoint after every step (each costs a few fsyncs).
fn checkpointed_case(probes: &[sph_case::Probe]) -> Case {
    let mut case = tiny_dam_break(&[
        "time.end=0.01",
        "output.diagnostics_interval=0.0005",
        "output.vtu_interval=0.0025",
        "output.checkpoint_wall_s=1e-9",
    ]);
    case.output.probes.extend_from_slice(probes);
    case
}

/// Runs `case` straight through into `out`, without checkpoints (they do not change what is
/// computed; if they did, the comparisons below would fail).
fn run_through(case: &Case, out: &Path) -> RunReport {
    let mut case = case.clone();
    case.output.checkpoint_wall_s = Some(0.0);
    run(&case, &options(out, false), &mut |_| {}).unwrap_or_else(|e| panic!("{e:#}"))
}

/// Runs `case` into `out` and "crashes" at diagnostics sample `crash_at` (0 is t = 0), leaving
/// the checkpoint written after the step before it; returns the time of that sample.
fn run_and_crash(case: &Case, out: &Path, crash_at: usize) -> f64 {
    let mut seen = 0usize;
    let mut t_crash = f64::NAN;
    let mut observer = |s: &Sample| {
        if seen == crash_at {
            t_crash = s.t;
            resume_unwind(Box::new(Crash));
        }
        seen += 1;
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        run(case, &options(out, false), &mut observer)
    }));
    match result {
        Err(payload) if payload.is::<Crash>() => {}
        Err(payload) => resume_unwind(payload),
        Ok(r) => panic!(
            "the run finished ({} samples) before sample {crash_at}: {:?}",
            seen,
            r.map(|r| r.summary.steps)
        ),
    }
    assert!(
        out.join("checkpoint.bin").is_file(),
        "no checkpoint in {} after the crash at t = {t_crash}",
        out.display()
    );
    t_crash
}

fn assert_restart_matches(reference: &RunReport, restarted: &RunReport) {
    let (a, b) = (&reference.summary, &restarted.summary);
    assert_eq!(
        (a.steps, a.force_evaluations, a.simulated_time_s.to_bits()),
        (b.steps, b.force_evaluations, b.simulated_time_s.to_bits()),
        "steps, force evaluations and end time of the straight and the restarted run"
    );
    assert!(
        !restarted.out_dir.join("checkpoint.bin").exists(),
        "the finished restarted run left its checkpoint"
    );
}

/// `case` crashed at diagnostics samples 7 (no VTU frame) and 10 (one) and restarted writes
/// what `reference` (run straight through into `dir/straight`) wrote.
fn assert_crashes_restart_bit_for_bit(case: &Case, dir: &Scratch, reference: &RunReport) {
    let mut failures = Vec::new();
    for crash_at in [7, 10] {
        let out = dir.join(format!("crash-{crash_at}"));
        let t = run_and_crash(case, &out, crash_at);
        // the crashed run has no summary: reading it back says how to continue it
        let err = format!("{:#}", RunReport::read(&out).unwrap_err());
        assert!(
            err.contains("did not finish") && err.contains("--restart"),
            "{err}"
        );
        let restarted = run(case, &options(&out, true), &mut |_| {})
            .unwrap_or_else(|e| panic!("restart after the crash at sample {crash_at}: {e:#}"));
        assert_restart_matches(reference, &restarted);
        let (problems, _) = compare_outputs(&dir.join("straight"), &out);
        if !problems.is_empty() {
            failures.push(format!(
                "restart after a crash at diagnostics sample {crash_at} (t = {t}):\n{}",
                problems.join("\n")
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn restart_after_a_crash_is_bit_for_bit() {
    let case = checkpointed_case(&[wet_probe()]);
    let dir = Scratch::new("restart-crash");
    let reference = run_through(&case, &dir.join("straight"));
    assert_eq!(reference.diagnostics.rows().len(), 21);

    assert_crashes_restart_bit_for_bit(&case, &dir, &reference);

    // the finished run reads back as the report it returned, bit for bit
    let back = RunReport::read(&dir.join("straight")).unwrap_or_else(|e| panic!("{e:#}"));
    let bits = |t: &sph_sim::output::csv::CsvTable| {
        (
            t.header().to_vec(),
            t.rows()
                .iter()
                .map(|r| r.iter().map(|v| v.to_bits()).collect::<Vec<_>>())
                .collect::<Vec<_>>(),
        )
    };
    assert_eq!(back.summary.case, reference.summary.case);
    assert_eq!(back.summary.steps, reference.summary.steps);
    // (this case has no gauges or bodies, whose tables a run does not write)
    for (a, b) in [
        (&back.diagnostics, &reference.diagnostics),
        (&back.probes, &reference.probes),
    ] {
        assert_eq!(bits(a), bits(b));
    }
}

/// With Verlet (one time level kept beside the state) a run checkpoints only where its next
/// step is an Euler step, so a crash between them restarts from the last such step and
/// writes the same files.
#[test]
fn verlet_restart_after_a_crash_is_bit_for_bit() {
    let mut case = checkpointed_case(&[wet_probe()]);
    case.time.integrator = sph_case::Integrator::Verlet { euler_every: 7 };
    let dir = Scratch::new("restart-crash-verlet");
    let reference = run_through(&case, &dir.join("straight"));
    assert_eq!(reference.diagnostics.rows().len(), 21);
    let s = &reference.summary;
    assert_eq!(
        s.force_evaluations, s.steps,
        "one force evaluation per step"
    );
    assert_crashes_restart_bit_for_bit(&case, &dir, &reference);
}

/// With dual-criteria time stepping a step is an advective step of Verlet sub-steps, and a run
/// checkpoints only between advective steps whose next sub-step is an Euler step: a crash
/// restarts from the last such point and writes the same files.
#[test]
fn dual_criteria_restart_after_a_crash_is_bit_for_bit() {
    let mut case = checkpointed_case(&[wet_probe()]);
    case.time.integrator = sph_case::Integrator::DualCriteria {
        euler_every: 7,
        advective_cfl: 0.25,
    };
    let dir = Scratch::new("restart-crash-dual");
    let reference = run_through(&case, &dir.join("straight"));
    assert_eq!(reference.diagnostics.rows().len(), 21);
    let s = &reference.summary;
    assert!(
        s.force_evaluations > 3 * s.steps,
        "several sub-steps an advective step: {} evaluations in {} steps",
        s.force_evaluations,
        s.steps
    );
    assert_crashes_restart_bit_for_bit(&case, &dir, &reference);
}

#[test]
fn restart_with_a_probe_outside_the_fluid() {
    // a dry probe reads NaN: the checkpoint must carry it and the restart reproduce it
    let case = checkpointed_case(&[wet_probe(), dry_probe()]);
    let dir = Scratch::new("restart-dry-probe");
    let reference = run_through(&case, &dir.join("straight"));
    let out = dir.join("crash");
    run_and_crash(&case, &out, 7);
    let restarted = run(&case, &options(&out, true), &mut |_| {})
        .unwrap_or_else(|e| panic!("restart with a dry (NaN) probe: {e:#}"));
    assert_restart_matches(&reference, &restarted);
    assert_same_outputs(&dir.join("straight"), &out, "restart with a dry probe");
}

/// Water that spills off the end of a floor falls out of the domain and is excluded as it
/// goes: a run crashed after exclusions, its checkpoint holding them, continues bit for bit,
/// `excluded.csv` included.
#[test]
fn restart_after_exclusions_is_bit_for_bit() {
    let case = tiny_dam_break(&[
        "geometry.walls.0=Polyline(points: [(0.0, 0.2286), (0.0, 0.0), (0.08, 0.0)])",
        "time.end=0.12",
        "output.diagnostics_interval=0.005",
        "output.vtu_interval=0.04",
        "output.checkpoint_wall_s=0.002",
        "exclusion.max_share=1.0",
    ]);
    let dir = Scratch::new("restart-excluded");
    let reference = run_through(&case, &dir.join("straight"));
    let excluded = reference.summary.excluded.particles;
    assert!(excluded >= 20, "{excluded} excluded");
    let table = sph_sim::output::CsvTable::read(&dir.join("straight/excluded.csv")).unwrap();
    assert_eq!(table.rows().len(), excluded);
    assert!(table.column("cause").unwrap().iter().all(|&c| c == 1.0));
    // each beyond the floor's end or below it
    let (x, z) = (table.column("x").unwrap(), table.column("z").unwrap());
    assert!(x.iter().zip(&z).all(|(&x, &z)| x > 0.08 || z < 0.0));
    // the last sample: the checkpoint before it holds excluded particles
    let out = dir.join("crash");
    let last = reference.diagnostics.rows().len() - 1;
    run_and_crash(&case, &out, last);
    let built = sph_sim::build(&case);
    let ckpt = sph_sim::checkpoint::read(&out.join("checkpoint.bin"), &case, &built.particles)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        !ckpt.excluded.rows().is_empty(),
        "the checkpoint holds no exclusion"
    );
    assert_eq!(
        ckpt.stepper.particles.len() + ckpt.excluded.rows().len(),
        built.particles.len()
    );
    let restarted = run(&case, &options(&out, true), &mut |_| {})
        .unwrap_or_else(|e| panic!("restart after exclusions: {e:#}"));
    assert_restart_matches(&reference, &restarted);
    assert_eq!(restarted.summary.excluded, reference.summary.excluded);
    assert_same_outputs(&dir.join("straight"), &out, "restart after exclusions");
}

#[test]
fn restart_refuses_a_checkpoint_of_another_case() {
    let case = checkpointed_case(&[wet_probe()]);
    let dir = Scratch::new("restart-other-case");
    let out = dir.join("crash");
    run_and_crash(&case, &out, 5);
    let mut other = case.clone();
    other.time.cfl = 0.1;
    let err = run(&other, &options(&out, true), &mut |_| {})
        .expect_err("restarting with another CFL number must fail");
    assert!(
        format!("{err:#}").contains("different case"),
        "unexpected error: {err:#}"
    );
    // time.end may change
    let mut longer = case.clone();
    longer.time.end = 0.012;
    let r = run(&longer, &options(&out, true), &mut |_| {})
        .unwrap_or_else(|e| panic!("restart with a later end time: {e:#}"));
    assert!(r.summary.simulated_time_s >= 0.012 * (1.0 - 1e-12));
}

#[test]
fn restart_of_a_killed_sph_run_is_bit_for_bit() {
    let dir = Scratch::new("restart-killed");
    let case = case_path("dam-break.ron");
    let mut sets = tiny_dam_break_args();
    sets.extend([
        "--set".into(),
        "output.probes=[(name: \"column\", x: 0.02, z: 0.02)]".into(),
        // often enough for a few checkpoints in a sub-second run, rarely enough not to spend
        // the run in fsync
        "--set".into(),
        "output.checkpoint_wall_s=0.01".into(),
    ]);
    let args = |out: &Path, restart: bool| {
        let mut a: Vec<String> = vec![
            "run".into(),
            case.display().to_string(),
            "--quiet".into(),
            "--threads".into(),
            THREADS.to_string(),
            "--out".into(),
            out.display().to_string(),
        ];
        a.extend(sets.iter().cloned());
        if restart {
            a.push("--restart".into());
        }
        a
    };

    let straight = dir.join("straight");
    let out = sph(args(&straight, false));
    assert!(out.status.success(), "{}", describe(&out));

    // kill a second run once its checkpoint holds at least 8 diagnostics samples (of 31)
    let killed = dir.join("killed");
    let mut child = sph_command()
        .args(args(&killed, false))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("starting sph run");
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("polling the child") {
            panic!("the run ended ({status}) before it could be killed after a checkpoint");
        }
        let rows = std::fs::read_to_string(killed.join("diagnostics.csv"))
            .map(|s| s.lines().count().saturating_sub(1))
            .unwrap_or(0);
        if rows >= 8 && killed.join("checkpoint.bin").is_file() {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no checkpoint with 8 samples after 120 s"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().expect("killing the run");
    child.wait().expect("reaping the run");
    assert!(killed.join("checkpoint.bin").is_file());

    let out = sph(args(&killed, true));
    assert!(
        out.status.success(),
        "sph run --restart: {}",
        describe(&out)
    );
    assert!(
        !killed.join("checkpoint.bin").exists(),
        "the finished restarted run left its checkpoint"
    );
    let summary = |d: &Path| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap()
    };
    let (a, b) = (summary(&straight), summary(&killed));
    for key in ["steps", "force_evaluations", "simulated_time_s"] {
        assert_eq!(a[key], b[key], "summary.json {key}");
    }
    assert_same_outputs(
        &straight,
        &killed,
        "straight run vs killed and restarted run",
    );
}

/// splitmix64: the kill points of [`repeated_kill_9_and_restart_is_bit_for_bit`], the same at
/// every run of the test.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// A number in `lo..=hi`.
    fn within(&mut self, lo: u64, hi: u64) -> u64 {
        lo + self.next() % (hi - lo + 1)
    }
}

/// Rows of `dir/diagnostics.csv` on disk (0 while there is none).
fn diagnostics_rows(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("diagnostics.csv"))
        .map(|s| s.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

#[test]
fn repeated_kill_9_and_restart_is_bit_for_bit() {
    // the tiny dam break to 4 ms (about 80 steps, 21 samples, 5 VTU frames) with a checkpoint
    // after every step (each a few fsyncs, tens of ms on a busy disk), killed (SIGKILL) three
    // times at seeded points, each continued with --restart
    let dir = Scratch::new("restart-kill-cycles");
    let case = case_path("dam-break.ron");
    let mut sets = tiny_dam_break_args();
    for s in [
        "time.end=0.004",
        "output.diagnostics_interval=0.0002",
        "output.vtu_interval=0.001",
        "output.probes=[(name: \"column\", x: 0.02, z: 0.02)]",
    ] {
        sets.extend(["--set".to_string(), s.to_string()]);
    }
    let args = |out: &Path, restart: bool, checkpoints: &str| {
        let mut a: Vec<String> = vec![
            "run".into(),
            case.display().to_string(),
            "--quiet".into(),
            "--threads".into(),
            THREADS.to_string(),
            "--out".into(),
            out.display().to_string(),
        ];
        a.extend(sets.iter().cloned());
        a.extend([
            "--set".into(),
            format!("output.checkpoint_wall_s={checkpoints}"),
        ]);
        if restart {
            a.push("--restart".into());
        }
        a
    };
    // checkpoints do not change what is computed: the straight run writes none
    let straight = dir.join("straight");
    let out = sph(args(&straight, false, "0"));
    assert!(out.status.success(), "{}", describe(&out));

    let killed = dir.join("killed");
    let mut rng = SplitMix(0x5eed_0015);
    let mut log = Vec::new();
    for cycle in 0..3u64 {
        // once the checkpoints on disk hold about 3, 9, 15 samples (of 21), and a few more
        // milliseconds: mid-step, mid-checkpoint or mid-frame
        let rows = (3 + 6 * cycle + rng.within(0, 2)) as usize;
        let delay = Duration::from_micros(rng.within(0, 15_000));
        let mut child = sph_command()
            .args(args(&killed, cycle > 0, "1e-9"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("starting sph run");
        let start = Instant::now();
        loop {
            if let Some(status) = child.try_wait().expect("polling the child") {
                panic!(
                    "cycle {cycle}: the run ended ({status}) before {rows} samples were \
                     checkpointed; earlier kills: {log:?}"
                );
            }
            if diagnostics_rows(&killed) >= rows && killed.join("checkpoint.bin").is_file() {
                break;
            }
            assert!(
                start.elapsed() < Duration::from_secs(120),
                "cycle {cycle}: no checkpoint with {rows} samples after 120 s"
            );
            std::thread::sleep(Duration::from_millis(1));
        }
        std::thread::sleep(delay);
        let finished = child.try_wait().expect("polling the child").is_some();
        assert!(
            !finished,
            "cycle {cycle}: the run finished within {delay:?} of its {rows}th sample"
        );
        child.kill().expect("killing the run"); // SIGKILL
        child.wait().expect("reaping the run");
        log.push(format!(
            "cycle {cycle}: after {rows} samples + {delay:?} ({} on disk)",
            diagnostics_rows(&killed)
        ));
        assert!(
            killed.join("checkpoint.bin").is_file(),
            "no checkpoint after the kill of {}",
            log.join("; ")
        );
    }

    eprintln!("kill points: {}", log.join("; "));
    let out = sph(args(&killed, true, "1e-9"));
    assert!(
        out.status.success(),
        "sph run --restart after {}: {}",
        log.join("; "),
        describe(&out)
    );
    assert!(!killed.join("checkpoint.bin").exists());
    let summary = |d: &Path| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap()
    };
    let (a, b) = (summary(&straight), summary(&killed));
    for key in ["steps", "force_evaluations", "simulated_time_s"] {
        assert_eq!(a[key], b[key], "summary.json {key}");
    }
    assert_same_outputs(
        &straight,
        &killed,
        &format!("straight run vs killed ({}) and restarted", log.join("; ")),
    );
    assert!(
        stray_files(&killed).is_empty(),
        "files left behind: {:?}",
        stray_files(&killed)
    );
}

#[test]
fn restart_without_a_checkpoint_is_refused() {
    let case = tiny_dam_break(&["time.end=0.002", "output.vtu_interval=0.001"]);
    let dir = Scratch::new("restart-no-checkpoint");
    let out = dir.join("never-run");
    let err = run(&case, &options(&out, true), &mut |_| {})
        .expect_err("--restart with no checkpoint must fail");
    let msg = format!("{err:#}");
    assert!(
        matches!(err, sph_sim::SimError::Checkpoint { .. })
            && msg.contains(&out.join("checkpoint.bin").display().to_string())
            && msg.contains("no checkpoint to continue from")
            && msg.contains("without --restart"),
        "{msg}"
    );
    assert!(!out.join("summary.json").exists());
    // a finished run has removed its checkpoint: restarting it says so
    let finished = dir.join("finished");
    run(&case, &options(&finished, false), &mut |_| {}).unwrap_or_else(|e| panic!("{e:#}"));
    let msg = format!(
        "{:#}",
        run(&case, &options(&finished, true), &mut |_| {}).expect_err("a finished run")
    );
    assert!(msg.contains("finished"), "{msg}");
}
