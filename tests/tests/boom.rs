//! A fixed and a towed boom in a small tank with an oil layer: the oil gates count the oil
//! beyond them, no oil is found inside the boom, the water's load on a boom at rest is its
//! buoyancy, and a towed boom moves at its speed.

use boomsph_tests::Scratch;
use sph_case::{apply_overrides, parse_case_str, Case};
use sph_sim::{run, RunOptions, RunReport};
use std::path::Path;

/// Water 0.2 m deep in a 1 m tank, an oil layer 2 cm thick over x ∈ [0.1, 0.4] m, a boom
/// (freeboard 5 cm, draught 10 cm, 3 cm thick) at x = 0.6 m, a gate at x = 0.25 m.
const TANK: &str = r#"Case(
    name: "tiny-boom",
    fluid: (
        dx: 0.01,
        phases: [(name: "water", rho0: 1000.0), (name: "oil", rho0: 800.0, mu: 0.05)],
        blocks: [
            Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 1.0, z1: 0.2),
            Rectangle(phase: "oil", x0: 0.1, z0: 0.18, x1: 0.4, z1: 0.2),
        ],
        viscosity: (model: Artificial, alpha: 0.05),
    ),
    geometry: (
        walls: [Tank(x0: 0.0, z0: 0.0, width: 1.0, height: 0.3)],
        booms: [(name: "boom", x: 0.6, freeboard: 0.05, draught: 0.1, thickness: 0.03)],
    ),
    time: (end: 0.05),
    output: (diagnostics_interval: 0.005, vtu_interval: 0.0, gates: [(name: "half", x: 0.25)]),
)"#;

fn tank(sets: &[&str]) -> Case {
    let c = parse_case_str(TANK, Path::new("tiny-boom.ron")).unwrap_or_else(|e| panic!("{e}"));
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    apply_overrides(&c, &sets).unwrap_or_else(|e| panic!("{e}"))
}

fn go(case: &Case, out: &Path) -> RunReport {
    let mut opts = RunOptions::new(out);
    opts.threads = Some(2);
    run(case, &opts, &mut |_| {}).unwrap_or_else(|e| panic!("{e:#}"))
}

#[test]
fn a_fixed_boom_holds_its_buoyancy_and_the_gates_count_the_oil() {
    let scratch = Scratch::new("tiny-boom");
    let r = go(&tank(&[]), scratch.path());
    let col = |t: &sph_sim::output::csv::CsvTable, c: &str| {
        t.column(c)
            .unwrap_or_else(|| panic!("no column {c} in {:?}", t.header()))
    };
    let half = col(&r.oil, "half_passed_percent");
    assert!(
        (half[0] - 50.0).abs() < 4.0,
        "oil beyond x = 0.25 m at t = 0: {} %",
        half[0]
    );
    let n_half = col(&r.oil, "half_passed_count");
    assert!(n_half[0] > 10.0);
    assert!(col(&r.oil, "boom_passed_percent").iter().all(|&p| p == 0.0));
    assert!(col(&r.oil, "boom_inside_count").iter().all(|&n| n == 0.0));
    assert!(scratch.path().join("oil.csv").exists());
}

#[test]
fn the_water_holds_a_fixed_boom_up_by_its_buoyancy() {
    // at rest in still water the load on the boom (the reaction of its fluid–boom pairs) has
    // no net horizontal force or moment, and an upward force equal to the weight of the water
    // the skirt displaces, ρ g × thickness × draught = 29.4 N/m, once the dynamic boundary
    // particles carry the water's pressure (they start at ρ0: at t = 0 the pairs give half)
    let scratch = Scratch::new("tiny-boom-still");
    let r = go(&tank(&["time.end=0.3"]), scratch.path());
    let col = |c: &str| r.bodies.column(c).unwrap();
    let t = col("t");
    let mean = |c: &str| {
        let (sum, n) = (t.iter().zip(col(c)))
            .filter(|(&t, _)| t >= 0.1)
            .fold((0.0, 0), |(s, n), (_, v)| (s + v, n + 1));
        sum / n as f64
    };
    let buoyancy = 1000.0 * 9.81 * 0.03 * 0.1;
    let (fx, fz, m) = (mean("boom_fx"), mean("boom_fz"), mean("boom_moment"));
    assert!(
        (fz / buoyancy - 1.0).abs() < 0.3,
        "F_z = {fz} N/m against {buoyancy}"
    );
    assert!(fx.abs() < 0.1 * buoyancy, "F_x = {fx}");
    assert!(m.abs() < 0.1 * buoyancy * 0.03, "moment {m}");
}

#[test]
fn a_towed_boom_moves_at_its_speed() {
    let scratch = Scratch::new("tiny-boom-towed");
    let r = go(
        &tank(&["geometry.booms.0.motion=Towed(speed: 0.2)"]),
        scratch.path(),
    );
    let t = r.bodies.column("t").unwrap();
    let x = r.bodies.column("boom_x").unwrap();
    let u = r.bodies.column("boom_u").unwrap();
    let k = t.len() - 1;
    assert!((x[k] - 0.2 * t[k]).abs() < 1e-12 && u[k] == 0.2);
    assert!(r
        .oil
        .column("boom_inside_count")
        .unwrap()
        .iter()
        .all(|&n| n == 0.0));
}
