use super::*;
use crate::parse_case_str;
use std::path::Path;

const TANK: &str = r#"Case(
    name: "tank",
    fluid: (
        dx: 0.01,
        phases: [(name: "water", rho0: 1000.0)],
        blocks: [Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 0.2, z1: 0.1)],
    ),
    geometry: (walls: [Tank(x0: 0.0, z0: 0.0, width: 0.4, height: 0.2)]),
    time: (end: 0.1),
    output: (vtu_interval: Some(0.01)),
)"#;

fn tank(sets: &[&str]) -> Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    // parsed and overridden but not size-checked (that is the test)
    let c = crate::load::parse_ron(TANK, Path::new("tank.ron")).unwrap();
    let c = crate::apply_overrides(&c, &sets).unwrap_or_else(|e| panic!("{e}"));
    assert!(crate::validate(&c).is_empty(), "{:?}", crate::validate(&c));
    c
}

#[test]
fn the_figures_of_a_small_tank() {
    let c = parse_case_str(TANK, Path::new("tank.ron")).unwrap();
    let e = Estimate::of(&c);
    assert_eq!(e.fluid_particles.round(), 200.0);
    assert_eq!(e.layers, 3);
    assert!(e.boundary_particles > 3.0 * 80.0, "{e:?}");
    assert_eq!(e.vtu_frames, 11.0);
    assert_eq!(e.diagnostics_rows, 201.0);
    assert_eq!(e.dt_limit, StepLimit::Acoustic);
    assert!((e.steps - 0.1 / e.dt).abs() < 1e-9);
    assert!(e.refusals(&c, &Limits::for_this_machine()).is_empty());
    assert!(e.render().starts_with("estimate    ~200 fluid"));
}

#[test]
fn each_limit_names_its_field() {
    let limits = Limits::for_this_machine();
    let refused = |sets: &[&str]| {
        let c = tank(sets);
        Estimate::of(&c).refusals(&c, &limits)
    };
    let e = refused(&["fluid.dx=1e-6"]);
    assert_eq!(e[0].path, "fluid.dx", "{e:?}");
    let e = refused(&["geometry.layers=100000"]);
    assert_eq!(e[0].path, "geometry.layers", "{e:?}");
    let e = refused(&["geometry.walls.1=Tank(x0: 1e12, z0: 0, width: 0.1, height: 0.1)"]);
    assert_eq!(e[0].path, "geometry.walls.1", "{e:?}");
    let e = refused(&["output.vtu_interval=1e-12"]);
    assert_eq!(e[0].path, "output.vtu_interval", "{e:?}");
    let e = refused(&["time.dt_max=1e-300"]);
    assert_eq!(e[0].path, "time.dt_max", "{e:?}");
    let e = refused(&["time.end=1e6", "output.vtu_interval=0"]);
    assert_eq!(e[0].path, "time.end", "{e:?}");
    assert!(e[0].message.contains("--allow-large"), "{e:?}");
}

#[test]
fn lifted_limits_keep_the_hard_ones() {
    let c = tank(&["fluid.dx=1e-6"]);
    let e = Estimate::of(&c).refusals(&c, &Limits::lifted());
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].message.contains("32-bit"), "{e:?}");
    let c = tank(&["time.end=1e6", "output.vtu_interval=0"]);
    assert!(Estimate::of(&c).refusals(&c, &Limits::lifted()).is_empty());
}

#[test]
fn a_limit_set_on_the_command_line_replaces_that_one_only() {
    let c = tank(&["time.end=1e6", "output.vtu_interval=0"]);
    let e = Estimate::of(&c);
    let refused = e.refusals(&c, &Limits::for_this_machine());
    assert_eq!(refused.len(), 1, "{refused:?}");
    assert!(refused[0].message.contains("`--max-steps`"), "{refused:?}");
    let more = LimitOverrides {
        steps: Some(2.0 * e.steps),
        ..Default::default()
    };
    assert!(e
        .refusals(&c, &Limits::for_this_machine().with(&more))
        .is_empty());
    let fewer = LimitOverrides {
        steps: Some(0.5 * e.steps),
        ..Default::default()
    };
    assert_eq!(
        e.refusals(&c, &Limits::lifted().with(&fewer)).len(),
        1,
        "a lower step limit holds under --allow-large too"
    );
    // memory: the message says where the limit comes from
    let small = tank(&[]);
    let tiny = LimitOverrides {
        memory_bytes: Some(1024.0),
        ..Default::default()
    };
    let r = Estimate::of(&small).refusals(&small, &Limits::for_this_machine().with(&tiny));
    assert_eq!(r.len(), 1, "{r:?}");
    assert!(r[0].message.contains("--max-memory"), "{r:?}");
    // the cells never go above the hard limit
    let huge = LimitOverrides {
        cells: Some(1e300),
        ..Default::default()
    };
    assert_eq!(Limits::lifted().with(&huge).cells, HARD_MAX_COUNT);
}
