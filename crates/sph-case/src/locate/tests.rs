use super::*;

const SRC: &str = r#"// a dam break (with parentheses in a comment)
Case(
    name: "dam (break)",
    description: "a \"quoted\" ( [ { string",
    fluid: (
        dx: 0.01, /* a block comment ( ) */
        phases: [
            (name: "water", rho0: 1000.0),
            (name: "oil", rho0: 900.0, c0: Some(25.0)),
        ],
        blocks: [
            Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 0.6, z1: 0.3),
            Circle(
                phase: "oil",
                cx: 0.3, cz: 0.1,
                radius: 0.05,
            ),
        ],
    ),
    geometry: (walls: [Tank(x0: 0.0, z0: 0.0, width: 1.6, height: 0.6, side_slip: FreeSlip)]),
    time: (end: 1.5e0),
    gravity: (0.0, -9.81),
)
"#;

#[test]
fn finds_top_level_and_nested_fields() {
    assert_eq!(locate(SRC, "name"), Some((3, 11)));
    assert_eq!(locate(SRC, "fluid.dx"), Some((6, 13)));
    assert_eq!(locate(SRC, "time.end"), Some((21, 17)));
    assert_eq!(locate(SRC, "fluid"), Some((5, 12)));
    assert_eq!(locate(SRC, ""), Some((2, 1)));
}

#[test]
fn list_indices_and_variant_names_are_transparent() {
    assert_eq!(locate(SRC, "fluid.phases.1.rho0"), Some((9, 33)));
    assert_eq!(locate(SRC, "fluid.phases.1"), Some((9, 13)));
    assert_eq!(locate(SRC, "fluid.blocks.1.radius"), Some((16, 25)));
    assert_eq!(locate(SRC, "fluid.blocks.0.x1"), Some((12, 61)));
    assert_eq!(locate(SRC, "geometry.walls.0.width"), Some((20, 54)));
    assert_eq!(locate(SRC, "gravity.1"), Some((22, 20)));
}

#[test]
fn some_is_transparent() {
    assert_eq!(locate(SRC, "fluid.phases.1.c0"), Some((9, 44)));
    assert_eq!(
        SourceMap::new(SRC).get("fluid.phases.1.c0.0"),
        None,
        "Some(x) adds no index"
    );
}

#[test]
fn absent_fields_are_none() {
    assert_eq!(locate(SRC, "fluid.h_factor"), None);
    assert_eq!(locate(SRC, "fluid.blocks.2"), None);
    assert_eq!(locate(SRC, "output.probes"), None);
    assert_eq!(locate(SRC, "fluid.blocks.1.radius.0"), None);
}

#[test]
fn enclosing_struct_of_a_defaulted_field() {
    assert_eq!(locate_or_enclosing(SRC, "fluid.dx"), Some(((6, 13), true)));
    assert_eq!(
        locate_or_enclosing(SRC, "fluid.h_factor"),
        Some(((5, 12), false))
    );
    assert_eq!(
        locate_or_enclosing(SRC, "fluid.viscosity.alpha"),
        Some(((5, 12), false))
    );
    assert_eq!(
        locate_or_enclosing(SRC, "output.vtu_interval"),
        Some(((2, 1), false))
    );
}

#[test]
fn parentheses_in_strings_and_comments_do_not_count() {
    let src = r##"(
            a: "(((", // ) ) )
            /* ( [ { /* nested ) */ } */
            b: 'x',
            c: r#"raw ( " string"#,
            d: ')',
            e: '\'',
            f: 2,
        )"##;
    assert_eq!(locate(src, "a"), Some((2, 16)));
    assert_eq!(locate(src, "b"), Some((4, 16)));
    assert_eq!(locate(src, "c"), Some((5, 16)));
    assert_eq!(locate(src, "d"), Some((6, 16)));
    assert_eq!(locate(src, "e"), Some((7, 16)));
    assert_eq!(locate(src, "f"), Some((8, 16)));
}

#[test]
fn maps_and_numbers() {
    let src = "{\"k\": [1e-5, -2.5E+3, +.5], 3: (x: 0x1F)}";
    assert_eq!(locate(src, "k.0"), Some((1, 8)));
    assert_eq!(locate(src, "k.1"), Some((1, 14)));
    assert_eq!(locate(src, "k.2"), Some((1, 23)));
    assert_eq!(locate(src, "3.x"), Some((1, 36)));
}

#[test]
fn attributes_are_skipped() {
    let src = "#![enable(implicit_some)]\n(time: (end: 2.0))";
    assert_eq!(locate(src, "time.end"), Some((2, 14)));
}

#[test]
fn non_ascii_columns_count_characters() {
    let src = "(name: \"ρ₀\", dx: 1)";
    assert_eq!(locate(src, "dx"), Some((1, 18)));
}

#[test]
fn malformed_sources_do_not_panic() {
    for src in [
        "",
        "(",
        ")",
        "(a: ",
        "(a: (b: [1, 2",
        "(a: ]), b: 3)",
        "(: 1, , b:: 2)",
        "\"unterminated",
        "/* unterminated",
        "#![",
    ] {
        let _ = SourceMap::new(src);
        let _ = locate(src, "a.b");
    }
    assert_eq!(locate("(a: (b: [1, 2", "a.b.1"), Some((1, 13)));
}

#[test]
fn path_at_finds_the_innermost_value() {
    let map = SourceMap::new(SRC);
    assert_eq!(map.path_at((6, 14)), Some("fluid.dx"));
    assert_eq!(map.path_at((6, 9)), Some("fluid.dx"), "on the field name");
    assert_eq!(map.path_at((16, 17)), Some("fluid.blocks.1.radius"));
    assert_eq!(map.path_at((14, 17)), Some("fluid.blocks.1.phase"));
    assert_eq!(map.path_at((13, 13)), Some("fluid.blocks.1"));
    assert_eq!(map.path_at((3, 1)), Some(""));
    assert_eq!(map.path_at((1, 1)), None, "before the case");
    assert_eq!(map.path_at((6, 17)), Some("fluid"), "just after a value");
    assert_eq!(
        map.path_at((17, 13)),
        Some("fluid.blocks.1"),
        "its closing bracket"
    );
    assert_eq!(map.path_at((40, 1)), None, "after the case");
}
