use super::*;
use crate::schema::*;
use sph_kernels::KernelKind;

fn case() -> Case {
    let src = r#"(
            name: "dam",
            fluid: (
                dx: 0.01,
                phases: [(name: "water", rho0: 1000.0)],
                blocks: [
                    Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 0.6, z1: 0.3),
                    Circle(phase: "water", cx: 0.3, cz: 0.1, radius: 0.05),
                ],
            ),
            geometry: (walls: [Tank(x0: 0.0, z0: 0.0, width: 1.6, height: 0.6)]),
            time: (end: 1.0),
        )"#;
    ron::from_str(src).unwrap()
}

fn set(items: &[&str]) -> Result<Case, CaseError> {
    let items: Vec<String> = items.iter().map(|s| s.to_string()).collect();
    apply_overrides(&case(), &items)
}

#[test]
fn no_overrides_is_identity() {
    assert_eq!(set(&[]).unwrap(), case());
}

#[test]
fn numbers() {
    let c = set(&["fluid.dx=0.02", "time.end=1.5"]).unwrap();
    assert_eq!(c.fluid.dx, 0.02);
    assert_eq!(c.time.end, 1.5);
    assert_eq!(
        set(&["time.end=2"]).unwrap().time.end,
        2.0,
        "an integer for an f64"
    );
    assert_eq!(
        set(&["fluid.shepard_interval=0"])
            .unwrap()
            .fluid
            .shepard_interval,
        0
    );
    assert_eq!(set(&["gravity.1=-1e1"]).unwrap().gravity, (0.0, -10.0));
    assert_eq!(set(&["gravity=(1, -3.5)"]).unwrap().gravity, (1.0, -3.5));
    assert_eq!(set(&[" fluid.dx = 0.03 "]).unwrap().fluid.dx, 0.03);
}

#[test]
fn unit_enum_variants() {
    let c = set(&["fluid.kernel=CubicSpline"]).unwrap();
    assert_eq!(c.fluid.kernel, KernelKind::CubicSpline);
    let c = set(&[
        "geometry.boundary=Repulsive",
        "fluid.viscosity.model=Laminar",
    ])
    .unwrap();
    assert_eq!(c.geometry.boundary, BoundaryModel::Repulsive);
    assert_eq!(c.fluid.viscosity.model, ViscosityModel::Laminar);
}

#[test]
fn fields_inside_enum_variants() {
    let c = set(&["fluid.blocks.0.x1=0.5"]).unwrap();
    assert!(matches!(c.fluid.blocks[0], Block::Rectangle { x1, .. } if x1 == 0.5));
    let c = set(&["geometry.walls.0.side_slip=FreeSlip"]).unwrap();
    assert!(matches!(
        c.geometry.walls[0],
        Wall::Tank {
            side_slip: Slip::FreeSlip,
            bed_slip: Slip::NoSlip,
            ..
        }
    ));
    let c = set(&["geometry.walls.0.width=2.0", "geometry.walls.0.closed=true"]).unwrap();
    assert!(matches!(
        c.geometry.walls[0],
        Wall::Tank { width, closed: true, .. } if width == 2.0
    ));
    // naming the variant is allowed too
    let c = set(&["fluid.blocks.1.Circle.radius=0.07"]).unwrap();
    assert!(matches!(c.fluid.blocks[1], Block::Circle { radius, .. } if radius == 0.07));
}

#[test]
fn options() {
    let c = set(&["output.vtu_interval=0.1"]).unwrap();
    assert_eq!(c.output.vtu_interval, Some(0.1));
    let c = set(&["output.vtu_interval=Some(0.5)"]).unwrap();
    assert_eq!(c.output.vtu_interval, Some(0.5));
    let c = set(&["time.dt_max=Some(1e-4)", "time.dt_max=None"]).unwrap();
    assert_eq!(c.time.dt_max, None);
    let c = set(&["geometry.layers=Some(3)"]).unwrap();
    assert_eq!(c.geometry.layers, Some(3));
    let c = set(&["fluid.phases.0.c0=30"]).unwrap();
    assert_eq!(c.fluid.phases[0].c0, Some(30.0));
}

#[test]
fn strings() {
    let c = set(&[
        "name=\"dam 2\"",
        "fluid.phases.0.name=sea",
        "description=\"a (b)\"",
    ])
    .unwrap();
    assert_eq!(c.name, "dam 2");
    assert_eq!(c.fluid.phases[0].name, "sea");
    assert_eq!(c.description, "a (b)");
}

#[test]
fn whole_values() {
    let c = set(&["fluid.blocks.1=Circle(phase: \"water\", cx: 1, cz: 0.2, radius: 0.1)"]).unwrap();
    assert!(matches!(c.fluid.blocks[1], Block::Circle { cx, .. } if cx == 1.0));
    let c = set(&["fluid.blocks.1=Polygon(phase: \"water\", points: [(0, 0), (1, 0), (0, 1)])"])
        .unwrap();
    assert!(matches!(&c.fluid.blocks[1], Block::Polygon { points, .. } if points.len() == 3));
    let c = set(&["fluid.viscosity=(model: Laminar, alpha: 0.0)"]).unwrap();
    assert_eq!(c.fluid.viscosity.model, ViscosityModel::Laminar);
    let c = set(&["fluid.viscosity=Viscosity(model: Laminar)"]).unwrap();
    assert_eq!(c.fluid.viscosity.model, ViscosityModel::Laminar);
    assert_eq!(c.fluid.viscosity.alpha, 0.01, "left out: the default");
    let c = set(&[
        "geometry.walls=[Tank(x0: 0, z0: 0, width: 2, height: 1, side_slip: FreeSlip), \
         Polyline(points: [(0.5, 0), (0.6, 0.1)])]",
    ])
    .unwrap();
    assert_eq!(c.geometry.walls.len(), 2);
    assert!(matches!(
        c.geometry.walls[0],
        Wall::Tank {
            side_slip: Slip::FreeSlip,
            ..
        }
    ));
}

#[test]
fn append_to_a_list() {
    let c = set(&["output.probes.0=(name: \"p\", x: 0.5, z: 0.1)"]).unwrap();
    assert_eq!(c.output.probes.len(), 1);
    assert_eq!(c.output.probes[0].name, "p");
    let c = set(&["fluid.blocks.2=Circle(phase: \"water\", cx: 1, cz: 0.2, radius: 0.1)"]).unwrap();
    assert_eq!(c.fluid.blocks.len(), 3);
}

#[test]
fn unknown_field_lists_the_available_ones() {
    let e = set(&["fluid.ddx=0.02"]).unwrap_err();
    assert_eq!(e.file.to_str(), Some("--set fluid.ddx=0.02"));
    assert_eq!(e.field.as_deref(), Some("fluid.ddx"));
    assert!(
        e.message.contains("`dx`") && e.message.contains("`h_factor`"),
        "{}",
        e.message
    );
    assert!(e.message.contains("fields of `fluid`"), "{}", e.message);
    assert!(e.message.ends_with("found `ddx`"), "{}", e.message);
    let e = set(&["tim.end=1"]).unwrap_err();
    assert!(e.message.contains("fields of the case") && e.message.contains("`time`"));
    let e = set(&["geometry.walls.0.radius=1"]).unwrap_err();
    assert!(e.message.contains("`width`"), "{}", e.message);
    assert_eq!(
        e.to_string(),
        format!(
            "--set geometry.walls.0.radius=1: field `geometry.walls.0.radius`: {}",
            e.message
        )
    );
}

#[test]
fn wrong_type() {
    let e = set(&["fluid.dx=abc"]).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("fluid.dx"));
    assert_eq!(e.message, "expected a number (f64), found string \"abc\"");
    let e = set(&["fluid.shepard_interval=1.5"]).unwrap_err();
    assert!(
        e.message.contains("expected a whole number ≥ 0 (u32)"),
        "{}",
        e.message
    );
    let e = set(&["fluid.kernel=Cubic"]).unwrap_err();
    assert!(e.message.contains("CubicSpline"), "{}", e.message);
    let e = set(&["fluid.dx=None"]).unwrap_err();
    assert!(e.message.contains("found null"), "{}", e.message);
}

#[test]
fn index_out_of_range() {
    let e = set(&["fluid.blocks.5.x1=0.5"]).unwrap_err();
    assert_eq!(
        e.message,
        "expected an index into the list `fluid.blocks` (0 to 1), found 5: out of range"
    );
    let e = set(&["fluid.blocks.x.x1=0.5"]).unwrap_err();
    assert!(e.message.contains("found `x`"), "{}", e.message);
    let e = set(&["output.probes.1=(name: \"p\", x: 0.5, z: 0.1)"]).unwrap_err();
    assert!(e.message.contains("0 (to append)"), "{}", e.message);
}

#[test]
fn path_through_a_leaf() {
    let e = set(&["fluid.dx.value=1"]).unwrap_err();
    assert!(
        e.message.contains("`fluid.dx` is the value 0.01"),
        "{}",
        e.message
    );
}

#[test]
fn malformed_items() {
    let e = set(&["fluid.dx"]).unwrap_err();
    assert!(e.message.contains("PATH=VALUE"));
    assert_eq!(e.field, None);
    let e = set(&["fluid..dx=1"]).unwrap_err();
    assert!(e.message.contains("dotted field path"));
    let e = set(&["fluid.dx="]).unwrap_err();
    assert!(e.message.contains("found nothing"), "{}", e.message);
    let e = set(&["fluid.dx=(1"]).unwrap_err();
    assert!(e.message.contains("expected a RON value"), "{}", e.message);
    let e = set(&["fluid.dx=NaN"]).unwrap_err();
    assert!(e.message.contains("finite"), "{}", e.message);
    let e = set(&["fluid.dx=1 2"]).unwrap_err();
    assert!(e.message.starts_with("expected"), "{}", e.message);
}

#[test]
fn the_first_bad_item_is_reported() {
    let e = set(&["fluid.dx=0.02", "time.end=x", "fluid.dx=y"]).unwrap_err();
    assert_eq!(e.file.to_str(), Some("--set time.end=x"));
}

#[test]
fn override_paths_drop_variant_names() {
    assert_eq!(
        override_path("fluid.blocks.1.Circle.radius=1").as_deref(),
        Some("fluid.blocks.1.radius")
    );
    assert_eq!(override_path("time.end = 1").as_deref(), Some("time.end"));
    assert_eq!(override_path("time.end"), None);
}

#[test]
fn dotted_names_lists_every_leaf() {
    let names = dotted_names(&case());
    let get = |k: &str| {
        names
            .iter()
            .find(|(p, _)| p == k)
            .map(|(_, v)| v.as_str())
            .unwrap_or_else(|| panic!("{k} not in {names:#?}"))
    };
    assert_eq!(get("name"), "\"dam\"");
    assert_eq!(get("fluid.dx"), "0.01");
    assert_eq!(get("fluid.kernel"), "WendlandC2");
    assert_eq!(get("gravity"), "(0.0,-9.81)");
    assert_eq!(get("fluid.blocks.1.radius"), "0.05");
    assert_eq!(get("geometry.walls.0.side_slip"), "NoSlip");
    assert_eq!(get("output.vtu_interval"), "None");
    assert_eq!(get("output.probes"), "[]");
    assert_eq!(get("fluid.phases.0.c0"), "None");
    assert!(!names
        .iter()
        .any(|(p, _)| p == "fluid" || p == "fluid.blocks.0"));
    // every pair is settable back
    let items: Vec<String> = names.iter().map(|(p, v)| format!("{p}={v}")).collect();
    assert_eq!(apply_overrides(&case(), &items).unwrap(), case());
    // the order is the schema's
    let pos = |k: &str| names.iter().position(|(p, _)| p == k).unwrap();
    assert!(pos("name") < pos("gravity") && pos("fluid.dx") < pos("fluid.h_factor"));
}

#[test]
fn dotted_names_of_points() {
    let mut c = case();
    c.fluid.blocks.push(Block::Polygon {
        phase: "water".into(),
        points: vec![(0.0, 0.0), (0.1, 0.0), (0.0, 0.1)],
    });
    let names = dotted_names(&c);
    let v = names
        .iter()
        .find(|(p, _)| p == "fluid.blocks.2.points")
        .map(|(_, v)| v.clone());
    assert_eq!(v.as_deref(), Some("[(0.0,0.0),(0.1,0.0),(0.0,0.1)]"));
    assert!(!names
        .iter()
        .any(|(p, _)| p.starts_with("fluid.blocks.2.points.")));
}

#[test]
fn an_integrator_s_set_selects_it() {
    for want in [
        Integrator::PredictorCorrector,
        Integrator::Verlet { euler_every: 7 },
        Integrator::DualCriteria {
            euler_every: 9,
            advective_cfl: 0.5,
        },
    ] {
        let c = set(&[want.set().as_str()]).unwrap();
        assert_eq!(c.time.integrator, want, "{}", want.set());
    }
}
