//! The `sph` command as a user meets it: case-file errors with `file:line:column`, the field
//! and exit status 2; `sph check` of the shipped cases; the files `sph run` writes.

use boomsph_tests::{
    case_path, describe, files_under, line_col, sph, stray_files, tiny_dam_break_args, Scratch,
};
use std::path::Path;

use boomsph_tests::TINY_CASE as BASE;

/// One broken variant of [`BASE`]: `from` (which must occur once) is replaced by `to`; the
/// error must point at the first character of `marker` (which must occur once in `to`), name
/// `field` and mention `found`.
struct Broken {
    name: &'static str,
    from: &'static str,
    to: &'static str,
    marker: &'static str,
    field: &'static str,
    found: &'static str,
}

const BROKEN: &[Broken] = &[
    Broken {
        name: "unknown-field",
        from: "        kernel: WendlandC2,\n",
        to: "        kernel: WendlandC2,\n        bogus_spacing: 0.5,\n",
        marker: "bogus_spacing",
        field: "fluid.bogus_spacing",
        found: "bogus_spacing",
    },
    Broken {
        name: "wrong-type",
        from: "dx: 0.01,",
        to: "dx: \"fine\",",
        marker: "\"fine\"",
        field: "fluid.dx",
        found: "fine",
    },
    Broken {
        name: "negative-spacing",
        from: "dx: 0.01,",
        to: "dx: -0.01,",
        marker: "-0.01",
        field: "fluid.dx",
        found: "-0.01",
    },
    Broken {
        name: "block-outside-tank",
        from: "Rectangle(phase: \"water\", x0: 0.0, z0: 0.0, x1: 0.1, z1: 0.1)",
        to: "Rectangle(phase: \"water\", x0: 0.0, z0: 0.0, x1: 0.5, z1: 0.1)",
        marker: "Rectangle",
        field: "fluid.blocks.0",
        found: "0.5",
    },
    Broken {
        name: "zero-end-time",
        from: "end: 0.01,",
        to: "end: 0.0,",
        marker: "0.0",
        field: "time.end",
        found: "0",
    },
    Broken {
        name: "unknown-phase",
        from: "Rectangle(phase: \"water\"",
        to: "Rectangle(phase: \"oil\"",
        marker: "\"oil\"",
        field: "fluid.blocks.0.phase",
        found: "oil",
    },
];

/// Writes the variant into `dir`; returns its path and the expected `path:line:col: field
/// `...`:` prefix.
fn write_broken(dir: &Path, b: &Broken) -> (std::path::PathBuf, String) {
    assert_eq!(
        BASE.matches(b.from).count(),
        1,
        "{}: `from` not unique",
        b.name
    );
    assert_eq!(
        b.to.matches(b.marker).count(),
        1,
        "{}: `marker` not unique",
        b.name
    );
    let at_from = BASE.find(b.from).expect("checked above");
    let src = BASE.replacen(b.from, b.to, 1);
    let at = at_from + b.to.find(b.marker).expect("checked above");
    let (line, col) = line_col(&src, at);
    let path = dir.join(format!("{}.ron", b.name));
    std::fs::write(&path, &src).expect("writing the broken case");
    let prefix = format!("{}:{line}:{col}: field `{}`: ", path.display(), b.field);
    (path, prefix)
}

#[test]
fn the_base_case_is_valid() {
    let dir = Scratch::new("cli-base-valid");
    let path = dir.join("tiny.ron");
    std::fs::write(&path, BASE).unwrap();
    let out = sph([Path::new("check"), &path]);
    assert!(out.status.success(), "{}", describe(&out));
}

#[test]
fn case_errors_name_file_line_column_and_field() {
    let dir = Scratch::new("cli-case-errors");
    let mut failures = Vec::new();
    for b in BROKEN {
        let (path, prefix) = write_broken(dir.path(), b);
        for sub in ["check", "run"] {
            let mut args = vec![sub.to_string(), path.display().to_string()];
            if sub == "run" {
                args.extend(["--quiet".into(), "--out".into()]);
                args.push(dir.join(format!("{}-out", b.name)).display().to_string());
            }
            let out = sph(&args);
            let stderr = String::from_utf8_lossy(&out.stderr);
            let first = stderr.lines().next().unwrap_or("");
            let ok = out.status.code() == Some(2)
                && first.starts_with(&prefix)
                && first[prefix.len()..].contains(b.found);
            if !ok {
                failures.push(format!(
                    "{} (`sph {sub}`): expected exit 2 and a first stderr line starting with \
                     {prefix:?} and mentioning {:?}; got {}",
                    b.name,
                    b.found,
                    describe(&out)
                ));
            }
        }
        // nothing was run: no output folder
        assert!(
            !dir.join(format!("{}-out", b.name)).exists(),
            "{}: `sph run` of an invalid case created its output folder",
            b.name
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn a_bad_set_item_is_named_in_the_error() {
    let case = case_path("dam-break.ron");
    for sub in ["check", "run"] {
        let out = sph([
            sub.as_ref(),
            case.as_os_str(),
            "--set".as_ref(),
            "fluid.dx=-1".as_ref(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}", describe(&out));
        assert!(
            stderr.starts_with("--set fluid.dx=-1: field `fluid.dx`: ") && stderr.contains("-1"),
            "`sph {sub} --set fluid.dx=-1`: {}",
            describe(&out)
        );
        assert!(
            !stderr.contains("dam-break.ron"),
            "the error should be reported against the --set item, not the file: {stderr}"
        );
    }
}

#[test]
fn check_accepts_every_shipped_case() {
    let dir = case_path("");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .expect("listing cases/")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    cases.sort();
    assert!(
        cases.len() >= 2,
        "expected the shipped cases in {}, found {cases:?}",
        dir.display()
    );
    for case in &cases {
        let out = sph([Path::new("check"), case]);
        assert!(
            out.status.success(),
            "sph check {}: {}",
            case.display(),
            describe(&out)
        );
        let stdout = String::from_utf8_lossy(&out.stdout);
        let has_line = |key: &str| stdout.lines().any(|l| l.starts_with(key));
        assert!(
            has_line("fluid") && has_line("dt"),
            "sph check {}: expected lines starting with `fluid` and `dt`:\n{stdout}",
            case.display()
        );
        assert!(
            out.stderr.is_empty(),
            "sph check {} wrote to stderr: {}",
            case.display(),
            describe(&out)
        );
    }
}

#[test]
fn run_writes_its_outputs_and_no_temporary_files() {
    let dir = Scratch::new("cli-run-outputs");
    let out_dir = dir.join("out");
    let mut args: Vec<String> = vec![
        "run".into(),
        case_path("dam-break.ron").display().to_string(),
        "--quiet".into(),
        "--out".into(),
        out_dir.display().to_string(),
    ];
    args.extend(tiny_dam_break_args());
    // one probe in the water, and a checkpoint after every step (removed when the run ends)
    args.extend([
        "--set".into(),
        "output.probes=[(name: \"column\", x: 0.02, z: 0.02)]".into(),
        "--set".into(),
        "output.checkpoint_wall_s=1e-9".into(),
        "--set".into(),
        "time.end=0.005".into(),
    ]);
    let out = sph(&args);
    assert!(out.status.success(), "{}", describe(&out));

    let files = files_under(&out_dir);
    let expected = [
        "diagnostics.csv",
        "energy.csv",
        "excluded.csv",
        "probes.csv",
        "summary.json",
        "particles.pvd",
    ];
    for f in expected {
        assert!(files.iter().any(|g| g == f), "no {f} in {files:?}");
    }
    let vtus: Vec<&String> = files
        .iter()
        .filter(|f| f.starts_with("vtu/") && f.ends_with(".vtu"))
        .collect();
    // t = 0, 0.005 s: two frames
    assert_eq!(vtus.len(), 2, "expected two VTU frames in {files:?}");
    assert!(
        !files.iter().any(|f| f == "checkpoint.bin"),
        "the finished run left its checkpoint: {files:?}"
    );
    let stray = stray_files(&out_dir);
    assert!(stray.is_empty(), "temporary files left: {stray:?}");
    assert_eq!(
        files.len(),
        expected.len() + vtus.len(),
        "unexpected files in the output folder: {files:?}"
    );

    // particles.pvd lists every frame
    let pvd = std::fs::read_to_string(out_dir.join("particles.pvd")).unwrap();
    for v in &vtus {
        assert!(pvd.contains(&format!("file=\"{v}\"")), "{v} not in:\n{pvd}");
    }

    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("summary.json")).unwrap())
            .expect("summary.json is JSON");
    for key in [
        "particle_steps_per_s",
        "fluid_particle_steps_per_s",
        "wall_time_s",
    ] {
        let v = summary[key].as_f64();
        assert!(
            v.is_some_and(|v| v.is_finite() && v > 0.0),
            "summary.json: {key} should be a positive number, found {:?}",
            summary.get(key)
        );
    }
    assert_eq!(summary["case"], "dam-break");
    assert_eq!(summary["fluid_particles"], 406);
    let steps = summary["steps"].as_u64().expect("steps");
    assert!(steps > 10, "steps = {steps}");
    assert!(summary["simulated_time_s"].as_f64().unwrap() >= 0.005 * (1.0 - 1e-12));

    // diagnostics: a row at t = 0, one per millisecond and the end; probes alike
    let diag = std::fs::read_to_string(out_dir.join("diagnostics.csv")).unwrap();
    let mut lines = diag.lines();
    assert_eq!(
        lines.next(),
        Some("t,step,dt,kinetic_energy,max_speed,fluid_outside,excluded,min_rho_ratio,max_rho_ratio,min_fluid_pressure,max_fluid_pressure")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(
        (6..=7).contains(&rows.len()),
        "expected 6 or 7 diagnostics rows:\n{diag}"
    );
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows.last().unwrap()[1], steps as f64);
    assert!(
        rows.iter().skip(1).all(|r| r[2] > 0.0),
        "dt column:\n{diag}"
    );
    let probes = std::fs::read_to_string(out_dir.join("probes.csv")).unwrap();
    assert!(
        probes.starts_with("t,column_p,column_vx,column_vz,column_fluid_fraction\n"),
        "{probes}"
    );
    assert_eq!(probes.lines().count(), diag.lines().count(), "{probes}");
    let p0: f64 = probes
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    // hydrostatic pressure at 0.09 m under the surface, within the weak compressibility
    assert!(
        (p0 - 1000.0 * 9.81 * (0.1143 - 0.02)).abs() < 300.0,
        "probe pressure at t = 0: {p0} Pa"
    );
}

/// `sph run` of the tiny dam break into `out` with `extra` `--set` items.
fn run_tiny(out: &Path, extra: &[&str], more: &[&str]) -> std::process::Output {
    let mut args: Vec<String> = vec![
        "run".into(),
        case_path("dam-break.ron").display().to_string(),
        "--quiet".into(),
        "--no-vtu".into(),
        "--out".into(),
        out.display().to_string(),
    ];
    args.extend(tiny_dam_break_args());
    for s in extra {
        args.extend(["--set".to_string(), s.to_string()]);
    }
    args.extend(more.iter().map(|s| s.to_string()));
    sph(&args)
}

#[test]
fn a_diverging_run_exits_3_naming_the_particle_and_keeps_finite_tables() {
    let dir = Scratch::new("cli-diverged");
    let out_dir = dir.join("out");
    // a Tait exponent of 10^6 makes the first pressure fluctuations overflow
    let out = run_tiny(&out_dir, &["fluid.phases.0.gamma=1e6"], &[]);
    assert_stopped(
        &out_dir,
        &out,
        &[
            "diverged",
            "particle",
            "phase",
            "(x, z)",
            "last good sample",
        ],
    );
    let diag = std::fs::read_to_string(out_dir.join("diagnostics.csv")).unwrap();
    assert!(diag.lines().count() >= 2, "no sample written: {diag}");
    let lower = diag.to_lowercase();
    assert!(
        !lower.contains("nan") && !lower.contains("inf"),
        "a non-finite value reached diagnostics.csv: {diag}"
    );
}

#[test]
fn thread_counts_outside_one_to_four_times_the_cores_are_refused() {
    let dir = Scratch::new("cli-threads");
    for n in ["0", "100000"] {
        let out = run_tiny(&dir.join(n), &[], &["--threads", n]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "--threads {n}: {}",
            describe(&out)
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--threads"), "--threads {n}: {err}");
    }
}

#[test]
fn a_run_removes_what_a_killed_run_left_half_written() {
    let dir = Scratch::new("cli-stale-tmp");
    let out_dir = dir.join("out");
    std::fs::create_dir_all(out_dir.join("vtu")).unwrap();
    let stale = [
        out_dir.join(".diagnostics.csv.tmp4000000.3"),
        out_dir
            .join("vtu")
            .join(".particles_00002.vtu.tmp4000000.7"),
    ];
    for f in &stale {
        std::fs::write(f, b"half").unwrap();
    }
    let out = run_tiny(&out_dir, &["time.end=0.002"], &[]);
    assert!(out.status.success(), "{}", describe(&out));
    for f in &stale {
        assert!(!f.exists(), "{} is still there", f.display());
    }
}

#[test]
fn restart_without_a_checkpoint_exits_2_naming_it() {
    let dir = Scratch::new("cli-restart-none");
    let out_dir = dir.join("out");
    let out = run_tiny(&out_dir, &["time.end=0.002"], &["--restart"]);
    assert_eq!(out.status.code(), Some(2), "{}", describe(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    let ckpt = out_dir.join("checkpoint.bin").display().to_string();
    for word in [
        ckpt.as_str(),
        "no checkpoint to continue from",
        "without --restart",
    ] {
        assert!(err.contains(word), "`{word}` missing from: {err}");
    }
    assert!(!out_dir.join("summary.json").exists());
}

#[test]
fn a_corrupt_or_mismatched_checkpoint_exits_2_with_the_reason() {
    use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
    struct Crash;
    let dir = Scratch::new("cli-restart-corrupt");
    let out_dir = dir.join("out");
    // a real checkpoint: a run with one after every step, stopped at its fourth sample as by
    // a crash
    let sets = [
        "time.end=0.004",
        "output.diagnostics_interval=0.0005",
        "output.checkpoint_wall_s=1e-9",
    ];
    let case = boomsph_tests::tiny_dam_break(&sets);
    let mut opts = sph_sim::RunOptions::new(&out_dir);
    opts.threads = Some(2);
    opts.write_vtu = false;
    let mut samples = 0;
    let crashed = catch_unwind(AssertUnwindSafe(|| {
        sph_sim::run(&case, &opts, &mut |_| {
            samples += 1;
            if samples == 4 {
                resume_unwind(Box::new(Crash));
            }
        })
    }));
    assert!(matches!(crashed, Err(p) if p.is::<Crash>()));
    let path = out_dir.join("checkpoint.bin");
    let good = std::fs::read(&path).unwrap();

    let restart = |extra: &[&str]| {
        let sets: Vec<&str> = sets.iter().chain(extra).copied().collect();
        run_tiny(&out_dir, &sets, &["--restart"])
    };
    let refused = |what: &str, out: &std::process::Output, reason: &str| {
        assert_eq!(out.status.code(), Some(2), "{what}: {}", describe(out));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&path.display().to_string()) && err.contains(reason),
            "{what}: `{reason}` or the path missing from: {err}"
        );
        assert!(
            !out_dir.join("summary.json").exists(),
            "{what}: the run ran"
        );
    };
    let mut flipped = good.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x10;
    for (what, bytes, reason) in [
        (
            "one bit flipped",
            flipped,
            "checksum mismatch (the file is corrupt",
        ),
        (
            "truncated",
            good[..good.len() - 100].to_vec(),
            "checksum mismatch",
        ),
        ("empty", Vec::new(), "truncated"),
        (
            "the previous format",
            [b"BOOMSPH-CHECKPOINT-2\n".as_slice(), &good[21..]].concat(),
            "format version 2",
        ),
        (
            "not a checkpoint",
            b"Case()".to_vec(),
            "not a boomsph checkpoint",
        ),
    ] {
        std::fs::write(&path, &bytes).unwrap();
        refused(what, &restart(&[]), reason);
        // a refused checkpoint is left as it was
        assert_eq!(std::fs::read(&path).unwrap(), bytes, "{what}");
    }
    std::fs::write(&path, &good).unwrap();
    refused(
        "another case",
        &restart(&["time.cfl=0.1"]),
        "different case: time.cfl is 0.2 in the checkpoint, 0.1 now",
    );
    // the intact checkpoint continues
    let out = restart(&[]);
    assert!(out.status.success(), "{}", describe(&out));
    assert!(!path.exists());
}

/// A run that stopped: exit 3, a message holding every one of `words`, and `summary.json`
/// in `out_dir` with the reason, the message it printed.
fn assert_stopped(out_dir: &std::path::Path, out: &std::process::Output, words: &[&str]) {
    assert_eq!(out.status.code(), Some(3), "{}", describe(out));
    let err = String::from_utf8_lossy(&out.stderr);
    for word in words {
        assert!(err.contains(word), "`{word}` missing from: {err}");
    }
    let text = std::fs::read_to_string(out_dir.join("summary.json")).expect("summary.json");
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    let reason = summary["stopped"].as_str().expect("a `stopped` reason");
    assert!(
        !reason.is_empty() && err.contains(reason),
        "{reason} vs {err}"
    );
}

#[test]
fn a_blowing_up_run_exits_3_at_its_first_unphysical_state() {
    // the dam break at CFL 1: its density leaves the band within 0.05 s, and more than 1 % of
    // the fluid particles are excluded for it; left to run, speeds
    // reached tens of km/s and Δt fell towards 0 (it used to reach exactly 0, the step count
    // climbing with time frozen; the Δt floor is tested in sph-sim's run.rs)
    let dir = Scratch::new("cli-blow-up");
    let out_dir = dir.join("out");
    let out = sph([
        "run",
        &case_path("dam-break.ron").display().to_string(),
        "--quiet",
        "--no-vtu",
        "--out",
        &out_dir.display().to_string(),
        "--set",
        "time.cfl=1.0",
        "--set",
        "fluid.dx=0.01",
    ]);
    assert_stopped(
        &out_dir,
        &out,
        &[
            "fluid particles (",
            "were excluded",
            "density out of the band",
            "fluid particle",
            "rho/rho0",
            "(x, z)",
            "excluded.csv",
            "last good sample",
        ],
    );
    for file in ["diagnostics.csv", "excluded.csv"] {
        let text = std::fs::read_to_string(out_dir.join(file)).unwrap();
        assert!(!text.to_lowercase().contains("nan"), "{file}: {text}");
    }
    let excluded = std::fs::read_to_string(out_dir.join("excluded.csv")).unwrap();
    assert!(excluded.lines().count() >= 2, "{excluded}");
}

#[test]
fn fluid_through_a_missing_wall_is_excluded_and_stops_the_run_at_one_percent() {
    // the dam break's tank cut down to a floor 8 cm long: the water runs off its end and
    // falls (issue 15: it used to fall to z = -40 m, counted in one CSV column, exit 0)
    let dir = Scratch::new("cli-missing-wall");
    let out_dir = dir.join("out");
    let run = |share: &str| {
        sph([
            "run",
            &case_path("dam-break.ron").display().to_string(),
            "--quiet",
            "--no-vtu",
            "--out",
            &out_dir.display().to_string(),
            "--set",
            "geometry.walls.0=Polyline(points: [(0.0, 0.2286), (0.0, 0.0), (0.08, 0.0)])",
            "--set",
            "fluid.dx=0.004",
            "--set",
            "time.end=0.15",
            "--set",
            &format!("exclusion.max_share={share}"),
        ])
    };
    let out = run("0.01");
    assert_stopped(
        &out_dir,
        &out,
        &[
            "were excluded",
            "more than exclusion.max_share = 1 %",
            "left the domain",
            "0 density out of the band",
            "went through a wall or past its end",
            "excluded.csv",
        ],
    );
    let table = std::fs::read_to_string(out_dir.join("excluded.csv")).unwrap();
    // 406 fluid particles: the fifth excluded stops the run
    assert!(table.lines().count() > 5, "{table}");
    // allowed to lose them all, the run finishes and says how many it excluded
    let out = run("1.0");
    assert!(out.status.success(), "{}", describe(&out));
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        said.contains("excluded (") && said.contains("excluded.csv"),
        "{said}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert!(
        summary["excluded"]["particles"].as_u64().unwrap() > 20,
        "{summary}"
    );
}

#[test]
fn study_and_sweep_refuse_a_run_beyond_the_size_limits_before_building_it() {
    let dir = Scratch::new("cli-large-study");
    let cases = case_path("");
    let t0 = std::time::Instant::now();
    // dx = 1e-4 m gives 5e9 particles: beyond even the hard limit
    let study = sph([
        "study".as_ref(),
        "--dx".as_ref(),
        "1e-4".as_ref(),
        "--cases".as_ref(),
        "oil-beach-no-boom".as_ref(),
        "--cases-dir".as_ref(),
        cases.as_os_str(),
        "--no-vtu".as_ref(),
        "--out".as_ref(),
        dir.join("study").as_os_str(),
    ]);
    // dx = 1e-5 m needs about 50 GB: beyond this machine's limit
    let sweep = sph([
        "sweep".as_ref(),
        case_path("dam-break.ron").as_os_str(),
        "--set".as_ref(),
        "fluid.dx=1e-5,2e-5".as_ref(),
        "--no-vtu".as_ref(),
        "--out".as_ref(),
        dir.join("sweep").as_os_str(),
    ]);
    for (what, out) in [("study", &study), ("sweep", &sweep)] {
        assert_eq!(out.status.code(), Some(2), "{what}: {}", describe(out));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("fluid.dx"), "{what}: {err}");
        assert!(err.contains("particles"), "{what}: {err}");
    }
    assert!(!dir.join("study").join("oil-beach-no-boom").exists());
    // refused from the estimate alone: nothing was allocated or run
    assert!(t0.elapsed().as_secs() < 20, "{:?}", t0.elapsed());
}

#[test]
fn one_limit_is_set_by_its_own_option() {
    let case = case_path("dam-break.ron");
    let long = ["--set", "time.end=1e6", "--set", "output.vtu_interval=0"];
    let check = |more: &[&str]| {
        let mut args: Vec<&std::ffi::OsStr> = vec!["check".as_ref(), case.as_os_str()];
        args.extend(
            long.iter()
                .chain(more)
                .map(|a: &&str| -> &std::ffi::OsStr { a.as_ref() }),
        );
        sph(args)
    };
    // 7e10 steps and 4e8 diagnostics rows: refused, and the messages name the two options
    let out = check(&[]);
    assert_eq!(out.status.code(), Some(2), "{}", describe(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`--max-steps`"), "{err}");
    assert!(err.contains("`--max-diagnostics-rows`"), "{err}");
    // raising both lets it through; raising one does not
    let out = check(&["--max-steps", "1e12", "--max-diagnostics-rows", "1e9"]);
    assert!(out.status.success(), "{}", describe(&out));
    let out = check(&["--max-steps", "1e12"]);
    assert_eq!(out.status.code(), Some(2), "{}", describe(&out));
    // a limit given by its option holds under --allow-large
    let out = check(&["--allow-large", "--max-steps", "1e3"]);
    assert_eq!(out.status.code(), Some(2), "{}", describe(&out));
    assert!(String::from_utf8_lossy(&out.stderr).contains("set by `--max-steps`"));
    // a malformed size is a usage error (exit 2) naming the option
    let out = sph([
        "check".as_ref(),
        case.as_os_str(),
        "--max-memory".as_ref(),
        "8XB".as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", describe(&out));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--max-memory"));
}
