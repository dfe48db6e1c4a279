//! Floating bodies (issue 16) in whole runs: the same bits on 1 and 2 threads, a restart from
//! a checkpoint in mid-heave that continues bit for bit, and a moored box whose line holds it
//! (its tension in `bodies.csv`, its shape in `lines.csv`).

use boomsph_tests::{assert_same_outputs, case_path, Scratch};
use sph_case::{load_case, Case};
use sph_sim::{run, RunOptions, RunReport, Sample};
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::path::Path;

/// `cases/floating-box.ron` at dx = 0.04 m (about 1200 particles) to `end`, sampled every
/// 2 ms, with a checkpoint after every step.
fn small_box(end: f64, extra: &[&str]) -> Case {
    let mut sets = vec![
        "fluid.dx=0.04".to_string(),
        format!("time.end={end}"),
        "output.diagnostics_interval=0.002".into(),
        "output.vtu_interval=0.01".into(),
        "output.checkpoint_wall_s=1e-9".into(),
    ];
    sets.extend(extra.iter().map(|s| s.to_string()));
    load_case(&case_path("floating-box.ron"), &sets).unwrap_or_else(|e| panic!("{e}"))
}

fn go(case: &Case, out: &Path, threads: usize, restart: bool) -> RunReport {
    let mut opts = RunOptions::new(out);
    opts.threads = Some(threads);
    opts.restart = restart;
    run(case, &opts, &mut |_| {}).unwrap_or_else(|e| panic!("{e:#}"))
}

struct Crash;

#[test]
fn a_floating_box_is_deterministic_and_restarts_bit_for_bit() {
    let case = small_box(0.03, &[]);
    let dir = Scratch::new("floating-restart");
    let one = go(&case, &dir.join("one"), 1, false);
    go(&case, &dir.join("two"), 2, false);
    assert_same_outputs(&dir.join("one"), &dir.join("two"), "1 and 2 threads");
    // it moves: the box falls from its release
    let dz = one.bodies.column("box_z").expect("box_z");
    assert!(
        dz.last().is_some_and(|&z| z < -1e-4),
        "the box did not sink in: {dz:?}"
    );

    // crash at sample 7, restart, compare
    let out = dir.join("crash");
    let mut seen = 0;
    let result = catch_unwind(AssertUnwindSafe(|| {
        run(
            &case,
            &{
                let mut o = RunOptions::new(&out);
                o.threads = Some(2);
                o
            },
            &mut |_: &Sample| {
                if seen == 7 {
                    resume_unwind(Box::new(Crash));
                }
                seen += 1;
            },
        )
    }));
    assert!(matches!(result, Err(ref p) if p.is::<Crash>()));
    let restarted = go(&case, &out, 2, true);
    assert_eq!(restarted.summary.steps, one.summary.steps);
    assert_same_outputs(&dir.join("one"), &out, "straight and restarted");
}

#[test]
fn a_floating_box_keeps_its_buoyancy_under_every_pressure_gradient_form() {
    // released near its draught (at this spacing, 2.5 particles across it, it floats higher
    // than Archimedes' draught: docs/validation.md), it moves by a centimetre or two, where a
    // box without buoyancy falls 0.44 m in 0.3 s (the difference form's own bracket, taken as
    // the body's load, held only the pressure's change across each pair)
    let dir = Scratch::new("floating-forms");
    for form in ["Symmetric", "TensileControl", "Difference"] {
        let sets = [
            "scheme=DeltaPlusSph".to_string(),
            format!("fluid.pressure_gradient={form}"),
            "output.checkpoint_wall_s=0".into(),
        ];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let report = go(&small_box(0.3, &sets), &dir.join(form), 1, false);
        let dz = report.bodies.column("box_z").expect("box_z");
        let lowest = dz.iter().copied().fold(f64::INFINITY, f64::min);
        let highest = dz.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        eprintln!("{form}: heave between {lowest:.4} and {highest:.4} m");
        assert!(
            lowest > -0.05 && highest < 0.05,
            "{form}: the box's heave from {lowest} to {highest} m is not that of a floating box"
        );
    }
}

#[test]
fn a_line_holds_a_box_and_reports_its_tension() {
    // an elastic line from the box's bottom to an anchor on the bed, taut at rest (stretched
    // by 0.07 m: 1400 N/m), pulls the box below its free draught
    let line = "geometry.bodies.0.motion=Floating((density: Some(500.0), pitch: false, \
                lines: [Elastic(at: (1.5, 0.42), anchor: (1.5, 0.0), length: 0.35, \
                stiffness: 20000.0)]))";
    let case = small_box(0.25, &[line, "output.checkpoint_wall_s=0"]);
    let dir = Scratch::new("floating-line");
    let r = go(&case, &dir.join("run"), 2, false);
    let tension = r
        .bodies
        .column("box_line0_tension")
        .expect("a tension column");
    assert!((tension[0] - 1400.0).abs() < 1e-6, "{}", tension[0]);
    // pulled down past the free box's equilibrium (0.02 m below its release), it overshoots
    // the line's slack point (0.07 m down): the line goes slack, it never pushes
    assert!(
        tension.iter().all(|t| t.is_finite() && *t >= 0.0),
        "{tension:?}"
    );
    assert!(tension.contains(&0.0), "{tension:?}");
    let dz = r.bodies.column("box_z").unwrap();
    let lowest = dz.iter().fold(0.0f64, |a, &b| a.min(b));
    assert!(lowest < -0.07, "{dz:?}");
    let angle = r.bodies.column("box_angle_deg").unwrap();
    assert!(angle.iter().all(|a| *a == 0.0), "pitch is fixed: {angle:?}");
    // lines.csv draws the line from its anchor to the box's point at every sample
    let lines = sph_sim::output::CsvTable::read(&dir.join("run").join("lines.csv")).unwrap();
    assert_eq!(lines.rows().len(), dz.len());
    let last = sph_sim::recorders::LINE_POINTS - 1;
    let col = |name: &str| lines.column(name).unwrap_or_else(|| panic!("no {name}"));
    let (x0, z0) = (col("box_line0_x0"), col("box_line0_z0"));
    let (xn, zn) = (
        col(&format!("box_line0_x{last}")),
        col(&format!("box_line0_z{last}")),
    );
    let dx = r.bodies.column("box_x").unwrap();
    for k in 0..dz.len() {
        assert_eq!((x0[k], z0[k]), (1.5, 0.0), "the anchor");
        assert!(
            (xn[k] - (1.5 + dx[k])).abs() < 1e-9 && (zn[k] - (0.42 + dz[k])).abs() < 1e-9,
            "sample {k}: the line ends at ({}, {}), the box's point is at z = {}",
            xn[k],
            zn[k],
            0.42 + dz[k]
        );
    }
}
