use super::*;
use crate::schema::*;

/// A valid case with placeholders `DX`, `RAD`, `CLOSED`, `LAYERS`, `CFL`.
const BASE: &str = r#"(
    name: "dam",
    fluid: (
        dx: DX,
        phases: [(name: "water", rho0: 1000.0)],
        blocks: [
            Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 0.6, z1: 0.3),
            Circle(phase: "water", cx: 0.3, cz: 0.1, RAD: 0.05),
        ],
    ),
    geometry: (walls: [Tank(x0: 0.0, z0: 0.0, width: 1.6, height: 0.6, CLOSED)], layers: LAYERS),
    time: (end: 1.0, cfl: CFL),
)"#;

fn src(subs: &[(&str, &str)]) -> String {
    let mut s = BASE.to_string();
    for (k, v) in subs {
        s = s.replace(k, v);
    }
    for (k, v) in [
        ("DX", "0.01"),
        ("RAD", "radius"),
        ("CLOSED", "closed: false"),
        ("LAYERS", "None"),
        ("CFL", "0.2"),
    ] {
        s = s.replace(k, v);
    }
    s
}

fn file() -> &'static Path {
    Path::new("cases/x.ron")
}

fn parse(subs: &[(&str, &str)]) -> Result<Case, CaseErrors> {
    parse_case_str(&src(subs), file())
}

/// The single error.
fn err(subs: &[(&str, &str)]) -> CaseError {
    let es = parse(subs).unwrap_err();
    assert_eq!(es.len(), 1, "{es}");
    es.0[0].clone()
}

#[test]
fn the_base_case_parses() {
    let c = parse(&[]).unwrap();
    assert_eq!(c.fluid.dx, 0.01);
    assert_eq!(c.fluid.blocks.len(), 2);
}

#[test]
fn implicit_some() {
    let c = parse(&[("LAYERS", "3")]).unwrap();
    assert_eq!(c.geometry.layers, Some(3));
    let c = parse(&[("LAYERS", "Some(2)")]).unwrap();
    assert_eq!(c.geometry.layers, Some(2));
}

#[test]
fn validation_error_with_position() {
    let e = err(&[("DX", "-0.01")]);
    assert_eq!(
        e.to_string(),
        "cases/x.ron:4:13: field `fluid.dx`: expected a spacing > 0 (m), found -0.01"
    );
}

#[test]
fn all_validation_errors_are_reported() {
    let es = parse(&[
        ("DX", "0"),
        ("CFL", "2"),
        ("LAYERS", "0"),
        ("RAD", "radius: -1, r"),
    ])
    .unwrap_err();
    let fields: Vec<_> = es.iter().map(|e| e.field.clone().unwrap()).collect();
    // `r: 0.05` is an unknown field: that parse error comes alone
    assert_eq!(fields, vec!["fluid.blocks.1.r"], "{es}");
    let es = parse(&[("DX", "0"), ("CFL", "2"), ("LAYERS", "0")]).unwrap_err();
    let at: Vec<_> = es
        .iter()
        .map(|e| (e.field.clone().unwrap(), e.line.unwrap()))
        .collect();
    assert_eq!(
        at,
        vec![
            ("fluid.dx".to_string(), 4),
            ("geometry.layers".to_string(), 11),
            ("time.cfl".to_string(), 12)
        ]
    );
}

#[test]
fn a_defaulted_field_points_at_its_struct() {
    let o = vec!["fluid.h_factor=1.2".to_string()];
    // set by an override: reported against the override
    let c = parse_case_str_with_overrides(&src(&[]), file(), &o).unwrap();
    assert_eq!(c.fluid.h_factor, 1.2);
    let errs = locate_errors(
        &[FieldError::new("fluid.h_factor", "expected x, found y")],
        &src(&[]),
        file(),
        &[],
    );
    assert_eq!(errs[0].line, Some(3));
    assert_eq!(errs[0].column, Some(12));
    assert!(
        errs[0].message.contains("not written in the file"),
        "{}",
        errs[0]
    );
}

#[test]
fn override_errors_name_the_set_item() {
    let o = vec!["fluid.dx=-1".to_string()];
    let es = parse_case_str_with_overrides(&src(&[]), file(), &o).unwrap_err();
    assert_eq!(
        es.to_string(),
        "--set fluid.dx=-1: field `fluid.dx`: expected a spacing > 0 (m), found -1"
    );
    let o = vec!["fluid.blocks.1.Circle.radius=0".to_string()];
    let es = parse_case_str_with_overrides(&src(&[]), file(), &o).unwrap_err();
    assert_eq!(
        es.0[0].file,
        Path::new("--set fluid.blocks.1.Circle.radius=0")
    );
    let o = vec!["fluid.dx=abc".to_string()];
    let es = parse_case_str_with_overrides(&src(&[]), file(), &o).unwrap_err();
    assert!(es
        .to_string()
        .starts_with("--set fluid.dx=abc: field `fluid.dx`: expected a number"));
}

#[test]
fn wrong_type() {
    let e = err(&[("DX", "\"abc\"")]);
    assert_eq!(
        e.to_string(),
        "cases/x.ron:4:13: field `fluid.dx`: expected a number, found `\"abc\"`"
    );
    let e = err(&[("CFL", "[1]")]);
    assert_eq!(e.field.as_deref(), Some("time.cfl"));
    assert!(e.message.contains("found `[1]`"), "{e}");
    let e = err(&[("CLOSED", "closed: 1")]);
    assert_eq!(e.field.as_deref(), Some("geometry.walls.0.closed"));
    assert!(e.message.contains("`true` or `false`"), "{e}");
}

#[test]
fn float_for_an_integer() {
    let e = err(&[("LAYERS", "2.5")]);
    assert_eq!(e.field.as_deref(), Some("geometry.layers"));
    assert_eq!(e.message, "expected a whole number, found `2.5`");
}

#[test]
fn unknown_field() {
    let e = err(&[("RAD", "radus")]);
    assert_eq!(e.field.as_deref(), Some("fluid.blocks.1.radus"));
    assert!(e.message.starts_with("unknown field `radus`"), "{e}");
    assert!(e.message.contains("`radius`"), "{e}");
    assert_eq!(e.line, Some(8));
    let e = err(&[("CLOSED", "clsoed: true")]);
    assert_eq!(e.field.as_deref(), Some("geometry.walls.0.clsoed"));
    assert!(e.message.contains("`closed`"), "{e}");
    let e = err(&[("DX", "0.01, ddx: 1")]);
    assert_eq!(e.field.as_deref(), Some("fluid.ddx"));
    assert!(
        e.message.contains("`dx`") && e.message.contains("`h_factor`"),
        "{e}"
    );
    let e = parse_case_str(&src(&[]).replacen("name:", "nmae:", 1), file()).unwrap_err();
    assert_eq!(e.0[0].field.as_deref(), Some("nmae"), "{e}");
}

#[test]
fn missing_field() {
    let e = err(&[("RAD: 0.05", "")]);
    assert_eq!(e.field.as_deref(), Some("fluid.blocks.1.radius"));
    assert!(e.message.starts_with("missing field `radius`"), "{e}");
    let s = src(&[]).replace("        dx: 0.01,\n", "");
    let e = parse_case_str(&s, file()).unwrap_err();
    assert_eq!(e.0[0].field.as_deref(), Some("fluid.dx"), "{e}");
    let s = src(&[]).replace("    time: (end: 1.0, cfl: 0.2),\n", "");
    let e = parse_case_str(&s, file()).unwrap_err();
    assert_eq!(e.0[0].field.as_deref(), Some("time"), "{e}");
    let e = parse_case_str("(name: \"x\")", file()).unwrap_err();
    assert_eq!(e.0[0].field.as_deref(), Some("fluid"), "{e}");
}

#[test]
fn duplicate_field() {
    let e = err(&[("DX", "0.01, dx: 0.02")]);
    assert_eq!(e.field.as_deref(), Some("fluid.dx"));
    assert!(e.message.contains("twice"), "{e}");
}

#[test]
fn unknown_variant() {
    let e = err(&[("CLOSED", "side_slip: Fre")]);
    assert_eq!(e.field.as_deref(), Some("geometry.walls.0.side_slip"));
    assert_eq!(
        e.message,
        "expected one of `NoSlip`, `FreeSlip` (a `Slip`), found `Fre`"
    );
    let s = src(&[]).replace("Circle(", "Disc(");
    let e = parse_case_str(&s, file()).unwrap_err();
    assert_eq!(e.0[0].field.as_deref(), Some("fluid.blocks.1"), "{e}");
    assert!(e.0[0].message.contains("`Circle`"), "{e}");
}

#[test]
fn syntax_errors() {
    let e = err(&[("DX", "0.01 /* x")]);
    assert_eq!(e.line, Some(4));
    assert!(e.message.contains("close the block comment"), "{e}");
    let s = src(&[]);
    let e = parse_case_str(&s[..s.len() - 2], file()).unwrap_err();
    assert!(e.0[0].message.contains("end of the file"), "{e}");
    let e = parse_case_str(&s.replace("fluid: (", "fluid: ["), file()).unwrap_err();
    assert_eq!(e.0[0].field.as_deref(), Some("fluid"), "{e}");
    assert!(e.0[0].message.starts_with("expected a struct"), "{e}");
    let e = parse_case_str(&format!("{s} 3"), file()).unwrap_err();
    assert!(e.0[0].message.contains("after the case"), "{e}");
    assert_eq!(e.0[0].field, None);
}

#[test]
fn load_case_reads_files() {
    let dir = std::env::temp_dir().join(format!("boomsph-load-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("dam.ron");
    std::fs::write(&path, src(&[("DX", "-0.01")])).unwrap();
    let e = load_case(&path, &[]).unwrap_err();
    assert_eq!(e.0[0].file, path);
    assert_eq!(e.0[0].line, Some(4));
    let c = load_case(&path, &["fluid.dx=0.02".into()]).unwrap();
    assert_eq!(c.fluid.dx, 0.02);
    let missing = dir.join("missing.ron");
    let e = load_case(&missing, &[]).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("{}: cannot read the case file", missing.display())),
        "{msg}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

const DOC: &str = include_str!("../../../../docs/case-format.md");

fn documented_example() -> Case {
    let start = DOC.find("```ron\n").expect("a ```ron block") + "```ron\n".len();
    let len = DOC[start..].find("```").unwrap();
    let example = &DOC[start..start + len];
    parse_case_str(example, Path::new("docs/case-format.md")).unwrap_or_else(|e| panic!("{e}"))
}

/// The complete example of `docs/case-format.md` parses and validates, and the values it
/// marks as defaults are the defaults.
#[test]
fn the_documented_example_is_valid() {
    let c = documented_example();
    assert_eq!(c.fluid.phases.len(), 2);
    assert_eq!(c.fluid.blocks.len(), 2);
    assert_eq!(c.fluid.h_factor, DEFAULT_H_FACTOR);
    assert_eq!(c.fluid.viscosity, Viscosity::default());
    assert_eq!(
        c.fluid.sound_speed.coefficient,
        SoundSpeed::default().coefficient
    );
    assert_eq!(c.time.cfl, 0.2);
    assert_eq!(c.output.vtu_interval, Some(0.02));
    assert_eq!(c.output.checkpoint_wall_s, None);
    assert_eq!(c.exclusion, Exclusion::default());
}

/// Every settable field is in the reference tables of `docs/case-format.md`.
#[test]
fn every_field_is_documented() {
    let mut c = documented_example();
    c.fluid.blocks.push(Block::Circle {
        phase: "oil".into(),
        cx: 0.2,
        cz: 0.1,
        radius: 0.05,
    });
    c.fluid.blocks.push(Block::Polygon {
        phase: "oil".into(),
        points: vec![(0.1, 0.1), (0.2, 0.1), (0.1, 0.2)],
    });
    let motions = [
        Motion::Regular {
            height: Some(0.02),
            stroke: Some(0.03),
            period: 1.0,
            ramp_periods: 1.0,
        },
        Motion::Cnoidal {
            height: 0.02,
            period: 3.0,
            ramp_periods: 1.0,
        },
        Motion::Solitary { height: 0.02 },
        Motion::Jonswap {
            hs: 0.02,
            tp: 1.0,
            gamma: 3.3,
            components: 10,
            seed: 1,
            ramp_periods: 2.0,
        },
        Motion::File {
            path: "x.csv".into(),
            samples: vec![],
        },
    ];
    for (k, motion) in motions.into_iter().enumerate() {
        c.geometry.paddles.push(Paddle {
            name: format!("p{k}"),
            x: 0.0,
            z0: Some(0.0),
            z1: Some(0.1),
            depth: Some(0.1),
            motion,
        });
    }
    c.geometry.damping.push(Damping {
        x_start: 0.1,
        x_end: 0.2,
        rate: 1.0,
    });
    c.output.gauges.push(Gauge {
        name: "g".into(),
        x: 0.1,
    });
    c.output.runup.push(Runup {
        name: "r".into(),
        x0: 0.1,
        x1: 0.2,
    });
    c.geometry.booms.push(BoomSpec {
        name: "b".into(),
        x: 0.1,
        waterline: Some(0.1),
        freeboard: 0.1,
        draught: 0.1,
        thickness: 0.1,
        angle: 0.0,
        motion: BoomMotion::Towed { speed: 0.1 },
    });
    c.output.gates.push(Gate {
        name: "gate".into(),
        x: 0.1,
        follow: Some("boom".into()),
    });
    let names = crate::overrides::dotted_names(&c);
    assert!(names.len() > 40, "{names:?}");
    for (path, _) in names {
        let parts: Vec<String> = path
            .split('.')
            .map(|p| {
                if p.parse::<usize>().is_ok() {
                    "N".into()
                } else {
                    p.into()
                }
            })
            .collect();
        let generic = parts.join(".");
        let documented =
            if generic.starts_with("fluid.blocks.N.") || generic.starts_with("geometry.walls.N.") {
                DOC.contains(&format!("`{}`", parts[3]))
            } else if generic.starts_with("geometry.paddles.N.motion.") {
                DOC.contains(&format!("`{}`", parts[4]))
            } else {
                DOC.contains(&format!("`{generic}`"))
            };
        assert!(documented, "`{generic}` is not in docs/case-format.md");
    }
}

/// The case files shipped in `cases/` are valid.
#[test]
fn the_shipped_cases_are_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    for entry in entries {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            load_case(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}
