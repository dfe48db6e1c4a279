use super::table::*;
use super::*;

fn sets(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

#[test]
fn commas_split_at_the_top_level_only() {
    assert_eq!(
        split_top_level("-30,-15,0", ',').unwrap(),
        ["-30", "-15", "0"]
    );
    let v = r#"Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1),Rectangle(phase: "a,b", x0: 0, z0: 0, x1: 1, z1: [1, (2, 3)])"#;
    assert_eq!(
        split_top_level(v, ',').unwrap(),
        [
            r#"Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1)"#,
            r#"Rectangle(phase: "a,b", x0: 0, z0: 0, x1: 1, z1: [1, (2, 3)])"#
        ]
    );
    // an escaped quote does not end a string
    assert_eq!(
        split_top_level(r#""a\",b",c"#, ',').unwrap(),
        [r#""a\",b""#, "c"]
    );
    assert_eq!(
        split_top_level("{\"a\": 1, \"b\": 2}", ',').unwrap().len(),
        1
    );
    assert_eq!(split_top_level("", ',').unwrap(), [""]);
    assert!(split_top_level("(1, 2", ',')
        .unwrap_err()
        .contains("`)` missing"));
    assert!(split_top_level("1, 2)", ',')
        .unwrap_err()
        .contains("unexpected `)`"));
    assert!(split_top_level("(1, 2]", ',')
        .unwrap_err()
        .contains("unexpected `]`"));
    assert!(split_top_level("\"abc", ',')
        .unwrap_err()
        .contains("unterminated string"));
}

#[test]
fn values_keep_ron_blocks_whole() {
    assert_eq!(
        expand_values(r#" Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1) , None"#).unwrap(),
        [r#"Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1)"#, "None"]
    );
    assert_eq!(expand_values("(0.0, -9.81)").unwrap(), ["(0.0, -9.81)"]);
    assert_eq!(expand_values("\"a:b\"").unwrap(), ["\"a:b\""]);
}

#[test]
fn a_range_has_exactly_its_values_printed_short() {
    let v = expand_values("0.1:0.6:0.1").unwrap();
    assert_eq!(v, ["0.1", "0.2", "0.3", "0.4", "0.5", "0.6"]);
    assert_eq!(
        expand_values("-30:30:15").unwrap(),
        ["-30", "-15", "0", "15", "30"]
    );
    assert_eq!(expand_values("30:-30:-30").unwrap(), ["30", "0", "-30"]);
    assert_eq!(
        expand_values("1e-4:3e-4:1e-4").unwrap(),
        ["0.0001", "0.0002", "0.0003"]
    );
    // a range that does not land on B stops before it; a one-value range is one value
    assert_eq!(expand_values("0:1:0.4").unwrap(), ["0", "0.4", "0.8"]);
    assert_eq!(expand_values("2:2:1").unwrap(), ["2"]);
    // list items and ranges mix
    assert_eq!(expand_values("0:1:0.5, 2").unwrap(), ["0", "0.5", "1", "2"]);
    assert_eq!(format_number(0.30000000000000004, 1e-10), "0.3");
    assert_eq!(format_number(-0.0, 1e-10), "0");
    assert_eq!(format_number(1.0000000001, 1e-19), "1.0000000001");
}

#[test]
fn bad_ranges_and_lists_are_refused() {
    let err = |s: &str| expand_values(s).unwrap_err();
    assert!(
        err("0.1:0.6:0").contains("zero step"),
        "{}",
        err("0.1:0.6:0")
    );
    assert!(err("0.1:0.6:-0.1").contains("wrong sign"));
    assert!(err("0.6:0.1:0.1").contains("wrong sign"));
    assert!(err("0.1:x:0.1").contains("found `x` as B"));
    assert!(err("0.1:0.6").contains("A:B:STEP"));
    assert!(err("0:1:1e-9").contains("more than 10000 values"));
    assert!(err("").contains("empty"));
    assert!(err("1,,2").contains("list item 2"));
    assert!(err("1,2,").contains("list item 3"));
}

#[test]
fn parse_errors_name_the_set_item() {
    let err = |items: &[&str]| SweepSpec::parse(&sets(items)).unwrap_err();
    let e = err(&["fluid.dx=0.1", "time.end=0.1:0.2:0"]);
    assert!(e.starts_with("--set time.end=0.1:0.2:0: "), "{e}");
    assert!(e.contains("zero step"), "{e}");
    let e = err(&["fluid.dx"]);
    assert!(
        e.starts_with("--set fluid.dx: ") && e.contains("no `=`"),
        "{e}"
    );
    let e = err(&["=1,2"]);
    assert!(e.contains("field name"), "{e}");
    let e = err(&["fluid.dx="]);
    assert!(
        e.starts_with("--set fluid.dx=: ") && e.contains("empty"),
        "{e}"
    );
    let e = err(&["fluid.blocks.0=Circle(cx: 1, 2"]);
    assert!(e.contains("`)` missing"), "{e}");
    let e = err(&["fluid.dx=1,2", "fluid.dx=3,4"]);
    assert!(e.contains("swept twice"), "{e}");
    let e = err(&["a=0:99:1", "b=0:99:1", "c=0:99:1"]);
    assert!(e.contains("more than 10000 runs"), "{e}");
}

#[test]
fn dimensions_make_a_cartesian_product_in_the_order_given() {
    let spec = SweepSpec::parse(&sets(&[
        "geometry.booms.0.angle=-30,0",
        "fluid.dx=0.1",
        "fluid.viscosity.alpha=0.01:0.03:0.01",
    ]))
    .unwrap();
    assert_eq!(spec.dimensions.len(), 2);
    assert_eq!(spec.fixed(), ["fluid.dx=0.1"]);
    assert_eq!(spec.len(), 6);
    let p = spec.points();
    let labels: Vec<&str> = p.iter().map(|p| p.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "angle_-30_alpha_0.01",
            "angle_-30_alpha_0.02",
            "angle_-30_alpha_0.03",
            "angle_0_alpha_0.01",
            "angle_0_alpha_0.02",
            "angle_0_alpha_0.03",
        ]
    );
    assert_eq!(p[4].values, ["0", "0.02"]);
    assert_eq!(
        p[4].sets,
        [
            "geometry.booms.0.angle=0",
            "fluid.dx=0.1",
            "fluid.viscosity.alpha=0.02"
        ]
    );
}

#[test]
fn labels_are_file_safe_and_unique() {
    // no dimension: one run
    let spec = SweepSpec::parse(&sets(&["fluid.dx=0.1"])).unwrap();
    let p = spec.points();
    assert_eq!(p.len(), 1);
    assert_eq!(p[0].label, "base");
    assert_eq!(p[0].sets, ["fluid.dx=0.1"]);
    // the same last component: more of the path; a list index keeps its list's name
    let spec = SweepSpec::parse(&sets(&[
        "geometry.booms.0.angle=1,2",
        "geometry.booms.1.angle=3,4",
    ]))
    .unwrap();
    assert_eq!(spec.points()[0].label, "0.angle_1_1.angle_3");
    let spec = SweepSpec::parse(&sets(&[
        r#"fluid.blocks.1=Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1),None"#,
    ]))
    .unwrap();
    let p = spec.points();
    assert_eq!(p[0].label, "blocks.1_Circle_phase_oil_cx_1_cz_2_radius_0.1");
    assert_eq!(p[1].label, "blocks.1_None");
    // values that sanitise alike get suffixes
    let spec = SweepSpec::parse(&sets(&[r#"name="a b","a/b",A_B"#])).unwrap();
    let labels: Vec<String> = spec.points().into_iter().map(|p| p.label).collect();
    assert_eq!(labels, ["name_a_b", "name_a_b-2", "name_A_B-3"]);
    assert_eq!(file_safe("../.."), ".._..");
    assert_eq!(file_safe(".."), "x");
    assert_eq!(file_safe("\"\""), "x");
}

#[test]
fn passing_is_read_from_the_first_gate() {
    let mut oil = CsvTable::new(&[
        "t",
        "half_passed_percent",
        "half_passed_count",
        "boom_passed_percent",
        "boom_passed_count",
        "boom_inside_count",
    ]);
    oil.push(vec![0.0, 50.0, 10.0, 0.0, 0.0, 0.0]);
    oil.push(vec![0.1, 55.0, 11.0, 1.0, 1.0, 0.0]);
    let p = Passing::from_oil(&oil).unwrap();
    assert_eq!(p.gate, "half");
    assert_eq!((p.percent, p.count), (55.0, Some(11.0)));
    assert_eq!(p.curve, [(0.0, 50.0), (0.1, 55.0)]);
    assert!(Passing::from_oil(&CsvTable::new(&["t"])).is_none());
}

#[test]
fn tables_quote_and_escape() {
    assert_eq!(csv_field("ok"), "ok");
    assert_eq!(csv_field("failed: a, \"b\""), "\"failed: a, \"\"b\"\"\"");
    assert_eq!(md_cell("a|b\nc"), "a\\|b c");
    let report = SweepReport {
        case_name: "c".into(),
        out_dir: PathBuf::from("o"),
        dimensions: vec![Dimension {
            field: "fluid.dx".into(),
            values: vec!["0.1".into(), "-1".into()],
            item: "fluid.dx=0.1,-1".into(),
        }],
        runs: vec![
            SweepRun {
                label: "dx_0.1".into(),
                values: vec!["0.1".into()],
                out_dir: PathBuf::from("o/dx_0.1"),
                outcome: Ok(RunStats {
                    simulated_time_s: 0.5,
                    particles: 100,
                    particle_steps_per_s: 1.5e6,
                    passing: None,
                }),
                wall_time_s: 1.25,
            },
            SweepRun {
                label: "dx_-1".into(),
                values: vec!["-1".into()],
                out_dir: PathBuf::from("o/dx_-1"),
                outcome: Err("field `fluid.dx`: expected a spacing > 0, found -1".into()),
                wall_time_s: 0.0,
            },
        ],
        jobs: 1,
        threads_per_run: 2,
        table: String::new(),
        plotted: false,
    };
    let csv = csv_text(&report);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "label,fluid.dx,status,simulated_time_s,gate,passed_percent,passed_count,wall_time_s,particles,particle_steps_per_s"
    );
    assert_eq!(lines[1], "dx_0.1,0.1,ok,0.5,,,,1.250,100,1.500000e6");
    assert_eq!(
        lines[2],
        "dx_-1,-1,\"failed: field `fluid.dx`: expected a spacing > 0, found -1\",,,,,0.000,,"
    );
    let md = markdown_table(&report);
    assert!(md.starts_with("| run | `fluid.dx` | status |"), "{md}");
    assert!(
        md.contains("| dx_0.1 | 0.1 | ok | 0.5000 |  |  |  | 1.25 | 100 | 1.500e6 |"),
        "{md}"
    );
    assert!(md.contains("| dx_-1 | -1 | failed: field"), "{md}");
    assert!(!report.all_ok());
    assert_eq!(report.failed(), 1);
}
