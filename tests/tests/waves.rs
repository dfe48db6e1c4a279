//! A tiny wave flume end to end: the paddle's particles follow their motion law, its force and
//! the gauges are written, waves leave the paddle, the damping zone calms the far end, and a
//! restarted run writes the same gauges and body records bit for bit.

use boomsph_tests::{assert_same_outputs, Scratch};
use sph_case::{parse_case_str, Case};
use sph_sim::{run, RunOptions, RunReport};
use std::path::Path;

/// A flume 0.1 m deep and 1.5 m long, regular waves of T = 0.8 s, H = 0.01 m.
const FLUME: &str = r#"Case(
    name: "tiny-flume",
    fluid: (
        dx: 0.01,
        phases: [(name: "water", rho0: 1000.0)],
        blocks: [Rectangle(phase: "water", x0: 0.1, z0: 0.0, x1: 1.6, z1: 0.1)],
    ),
    geometry: (
        walls: [Tank(x0: 0.0, z0: 0.0, width: 1.6, height: 0.2)],
        paddles: [(name: "pad", x: 0.1, motion: Regular(height: 0.01, period: 0.8, ramp_periods: 0.5))],
        damping: [(x_start: 1.0, x_end: 1.6, rate: 20.0)],
    ),
    time: (end: 0.8),
    output: (
        diagnostics_interval: 0.01,
        vtu_interval: 0.2,
        gauges: [(name: "near", x: 0.3), (name: "far", x: 1.5)],
        runup: [(name: "top", x0: 0.1, x1: 1.6)],
    ),
)"#;

fn flume(extra: &[&str]) -> Case {
    let case = parse_case_str(FLUME, Path::new("tiny-flume.ron")).unwrap_or_else(|e| panic!("{e}"));
    let sets: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    sph_case::apply_overrides(&case, &sets).unwrap_or_else(|e| panic!("{e}"))
}

fn go(case: &Case, out: &Path, restart: bool) -> RunReport {
    let mut opts = RunOptions::new(out);
    opts.threads = Some(2);
    opts.restart = restart;
    run(case, &opts, &mut |_| {}).unwrap_or_else(|e| panic!("{e:#}"))
}

#[test]
fn a_paddle_makes_waves_and_its_records_are_consistent() {
    let scratch = Scratch::new("tiny-flume");
    let case = flume(&[]);
    let r = go(&case, &scratch.path().join("run"), false);
    let t = r.bodies.column("t").unwrap();
    let x = r.bodies.column("pad_x").unwrap();
    let u = r.bodies.column("pad_u").unwrap();
    let fx = r.bodies.column("pad_fx").unwrap();
    // the law: S = H / (H/S)(kd), ramped over 0.4 s
    let w = sph_boundaries::wavemaker::LinearWave::new(0.8, 0.1, 9.81);
    let s = 0.01 / w.height_to_stroke;
    let (tl, xl) = (t[t.len() - 1], x[x.len() - 1]);
    assert!((xl - 0.5 * s * (2.0 * std::f64::consts::PI * tl / 0.8).sin()).abs() < 1e-12);
    assert!(u
        .iter()
        .all(|v| v.abs() <= 0.5 * s * 2.0 * std::f64::consts::PI / 0.8 * 1.3));
    // the water pushes the paddle back (−x) with about ½ρgd² = 49 N/m at rest
    assert!(fx[0] < -30.0 && fx[0] > -70.0, "F_x(0) = {}", fx[0]);
    assert!(fx.iter().all(|f| f.is_finite()));
    // a wave passes the near gauge; the far end, in the damping zone, stays calm
    let near = r.gauges.column("near_eta").unwrap();
    let far = r.gauges.column("far_eta").unwrap();
    let range = |v: &[f64]| {
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    assert!(range(&near) > 0.004, "near gauge range {}", range(&near));
    assert!(
        range(&far) < 0.5 * range(&near),
        "far {} near {}",
        range(&far),
        range(&near)
    );
    // the still surface reads zero at t = 0 (within a tenth of dx)
    assert!(near[0].abs() < 1e-3, "η(0) = {}", near[0]);
    let top = r.gauges.column("top_z").unwrap();
    assert!(top.iter().all(|z| *z > 0.09 && *z < 0.13));
    assert!(scratch.path().join("run/gauges.csv").exists());
    assert!(scratch.path().join("run/bodies.csv").exists());
}

#[test]
fn a_restarted_wave_run_is_bit_for_bit() {
    let scratch = Scratch::new("tiny-flume-restart");
    let straight = scratch.path().join("straight");
    let mut case = flume(&["time.end=0.1"]);
    case.output.checkpoint_wall_s = Some(0.0);
    go(&case, &straight, false);
    // the same run with a checkpoint after every step, stopped at its sixth diagnostics
    // sample (t = 0.05 s) as by a crash, then continued from its checkpoint to 0.1 s
    let split = scratch.path().join("split");
    let checkpointed = flume(&["time.end=0.1", "output.checkpoint_wall_s=1e-9"]);
    let mut opts = RunOptions::new(&split);
    opts.threads = Some(2);
    let mut seen = 0usize;
    let stop = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run(&checkpointed, &opts, &mut |_| {
            seen += 1;
            if seen == 6 {
                std::panic::panic_any(());
            }
        })
    }));
    assert!(stop.is_err(), "the run should have been stopped");
    assert!(split.join("checkpoint.bin").exists());
    go(&checkpointed, &split, true);
    assert_same_outputs(
        &straight,
        &split,
        "a wave run restarted from its checkpoint",
    );
}
