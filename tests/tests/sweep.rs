//! `sph sweep` in-process: a tiny two-phase case swept over two valid values of a field and
//! one invalid one; the valid runs write their folders, the invalid one is marked failed in
//! `sweep.csv`, and the summary table and the passing plot are written.

use boomsph_tests::Scratch;
use sph_cli::sweep::{sweep, SweepError, SweepOptions};
use sph_sim::output::csv::read_csv;

/// Water 0.1 m deep in a 0.4 m tank with an oil layer over its left half, a gate at
/// x = 0.1 m: 236 particles at dx = 2 cm, 5 ms (about 15 steps).
const TINY: &str = r#"Case(
    name: "tiny-sweep",
    fluid: (
        dx: 0.02,
        phases: [(name: "water", rho0: 1000.0), (name: "oil", rho0: 800.0, mu: 0.05)],
        blocks: [
            Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 0.4, z1: 0.1),
            Rectangle(phase: "oil", x0: 0.0, z0: 0.06, x1: 0.2, z1: 0.1),
        ],
        viscosity: (model: Artificial, alpha: 0.05),
    ),
    geometry: (walls: [Tank(x0: 0.0, z0: 0.0, width: 0.4, height: 0.2)]),
    time: (end: 0.005),
    output: (diagnostics_interval: 0.001, vtu_interval: 0.0025, gates: [(name: "mid", x: 0.1)]),
)
"#;

fn sets(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

#[test]
fn a_sweep_runs_the_valid_values_and_marks_the_invalid_one_failed() {
    let scratch = Scratch::new("sweep");
    let case = scratch.join("tiny.ron");
    std::fs::write(&case, TINY).expect("writing the case");
    let out = scratch.join("out");
    let mut opts = SweepOptions::new(
        &case,
        &sets(&["fluid.viscosity.alpha=0.02,0.05,-1", "time.end=0.004"]),
    );
    opts.out = Some(out.clone());
    opts.jobs = Some(2);
    opts.threads = Some(2);
    let lines = std::sync::Mutex::new(Vec::<String>::new());
    let report = sweep(&opts, &|l: &str| lines.lock().unwrap().push(l.to_string()))
        .unwrap_or_else(|e| panic!("{e}"));
    let lines = lines.into_inner().unwrap();

    assert_eq!(report.runs.len(), 3);
    assert_eq!(report.failed(), 1);
    assert!(!report.all_ok());
    assert_eq!((report.jobs, report.threads_per_run), (2, 1));
    for label in ["alpha_0.02", "alpha_0.05"] {
        let dir = out.join(label);
        assert!(dir.join("summary.json").is_file(), "{}", dir.display());
        assert!(dir.join("particles.pvd").is_file(), "{}", dir.display());
        assert!(dir.join("oil.csv").is_file(), "{}", dir.display());
        assert!(
            lines
                .iter()
                .any(|l| l.contains(label) && l.contains("started")),
            "{lines:#?}"
        );
        assert!(
            lines
                .iter()
                .any(|l| l.contains(label) && l.contains(": ok in ") && l.contains("past mid")),
            "{lines:#?}"
        );
    }
    assert!(!out.join("alpha_-1").exists());
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("alpha_-1: invalid case") && l.contains("fluid.viscosity.alpha")),
        "{lines:#?}"
    );

    let text = std::fs::read_to_string(out.join("sweep.csv")).expect("sweep.csv");
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 4, "{text}");
    assert!(
        rows[0].starts_with(
            "label,fluid.viscosity.alpha,status,simulated_time_s,gate,passed_percent,passed_count,"
        ),
        "{text}"
    );
    assert!(rows[1].starts_with("alpha_0.02,0.02,ok,"), "{text}");
    assert!(rows[2].starts_with("alpha_0.05,0.05,ok,"), "{text}");
    assert!(rows[1].contains(",mid,"), "{text}");
    assert!(
        rows[3].starts_with("alpha_-1,-1,\"failed: --set fluid.viscosity.alpha=-1: "),
        "{text}"
    );
    // the good runs' passing share and count at their end time are those of their oil.csv
    let (header, oil) = read_csv(&out.join("alpha_0.02").join("oil.csv")).expect("oil.csv");
    let j = header
        .iter()
        .position(|h| h == "mid_passed_percent")
        .unwrap();
    let stats = report.runs[0].outcome.as_ref().unwrap();
    let passing = stats.passing.as_ref().expect("a gate");
    assert_eq!(passing.percent, oil.last().unwrap()[j]);
    assert_eq!(passing.curve.len(), oil.len());
    assert!(stats.simulated_time_s >= 0.004 && stats.particles > 100);

    let md = std::fs::read_to_string(out.join("sweep.md")).expect("sweep.md");
    assert!(md.contains(&report.table));
    assert!(md.contains("| alpha_-1 | -1 | failed: "), "{md}");
    assert!(report.plotted && out.join("passing.png").is_file());
    let stray: Vec<String> = boomsph_tests::stray_files(&out);
    assert!(stray.is_empty(), "temporary files left: {stray:?}");
}

#[test]
fn bad_sweep_arguments_are_refused_before_anything_runs() {
    let scratch = Scratch::new("sweep-bad-arguments");
    let case = scratch.join("tiny.ron");
    std::fs::write(&case, TINY).expect("writing the case");
    let out = scratch.join("out");
    let refused = |items: &[&str]| {
        let mut opts = SweepOptions::new(&case, &sets(items));
        opts.out = Some(out.clone());
        match sweep(&opts, &|_| {}) {
            Err(SweepError::Arguments(m)) => m,
            other => panic!("{items:?}: expected an argument error, got {other:?}"),
        }
    };
    let m = refused(&["time.end=0.001:0.002:-0.001"]);
    assert!(
        m.contains("--set time.end=0.001:0.002:-0.001") && m.contains("wrong sign"),
        "{m}"
    );
    let m = refused(&["fluid.dx=-1,-2"]);
    assert!(m.contains("no run of the sweep has a valid case"), "{m}");
    assert!(!out.exists());
}
