use super::*;

const GOOD: &str = "name: t\nsphere: {radius: 0.1}\nlayout:\n  rollers:\n    - {azimuth: 0, elevation: 10}\n    - {azimuth: 120, elevation: 10, tilt: 5, kind: omni, weight: 2}\n";

fn err(text: &str) -> ProblemError {
    parse(text).expect_err("the text should be rejected")
}

/// Asserts line, column and that the message names `field`.
fn assert_err(text: &str, line: usize, column: usize, field: &str) {
    let e = err(text);
    assert_eq!((e.line, e.column), (line, column), "{e}");
    assert!(e.message.contains(field), "`{field}` not named in: {e}");
}

#[test]
fn a_good_file_parses_with_defaults() {
    let p = parse(GOOD).unwrap();
    assert_eq!(p.name, "t");
    let layout = &p.layouts().unwrap().first().layout;
    assert_eq!(layout.len(), 2);
    let r = layout.rollers[1];
    assert_eq!((r.kind, r.weight), (ContactKind::Omni, 2.0));
    assert!((r.tilt - 5f64.to_radians()).abs() < 1e-15);
    // Default command set: 1 m/s over 360 headings.
    assert_eq!(p.commands.len(), 360);
}

#[test]
fn unknown_key_names_the_field_and_suggests() {
    let e = err("sphere: {radius: 0.1}\nlayout:\n  rollers:\n    - {azimuth: 0, elevaton: 10}\n");
    assert_eq!((e.line, e.column), (4, 20), "{e}");
    assert!(e.message.contains("elevaton") && e.message.contains("did you mean `elevation`"), "{e}");
}

#[test]
fn wrong_type_names_the_field_path() {
    // A custom-typed value is located at its key; plain numbers at the value.
    assert_err(
        "sphere: {radius: 0.1}\nlayout:\n  rollers:\n    - {azimuth: x, elevation: 10}\n",
        4,
        8,
        "layout.rollers[0].azimuth",
    );
    assert_err("sphere: {radius: x}\nlayout: {symmetric: {count: 3, elevation: 1}}\n", 1, 18, "sphere.radius");
}

#[test]
fn nan_and_infinite_values_are_rejected_where_they_stand() {
    assert_err("sphere: {radius: .nan}\nlayout: {symmetric: {count: 3, elevation: 1}}\n", 1, 18, "sphere.radius");
    assert_err(
        "sphere: {radius: 1}\nlayout: {symmetric: {count: 3, elevation: 1, tilt: .inf}}\n",
        2,
        52,
        "layout.symmetric.tilt",
    );
    assert_err(
        "sphere: {radius: 1}\ncommands: {speed: .nan}\nlayout: {symmetric: {count: 3, elevation: 1}}\n",
        2,
        19,
        "commands.speed",
    );
}

#[test]
fn negative_radius_and_bad_angles() {
    assert_err("sphere: {radius: -1}\nlayout: {symmetric: {count: 3, elevation: 1}}\n", 1, 18, "sphere.radius");
    assert_err(
        "sphere: {radius: 1}\nlayout: {symmetric: {count: 3, elevation: 91}}\n",
        2,
        43,
        "layout.symmetric.elevation",
    );
    assert_err("sphere: {radius: 1}\nlayout: {symmetric: {count: 0, elevation: 1}}\n", 2, 29, "layout.symmetric.count");
    assert_err("sphere: {radius: 1}\nlayout: {symmetric: {count: 3, elevation: [10, 20]}}\n", 2, 43, "design:");
}

#[test]
fn empty_layout_and_both_forms() {
    assert_err("sphere: {radius: 1}\nlayout: {rollers: []}\n", 2, 19, "layout.rollers");
    assert_err("sphere: {radius: 1}\n", 1, 9, "layout");
    let both = "sphere: {radius: 1}\nlayout: {symmetric: {count: 3, elevation: 1}}\ncandidates: [{symmetric: {count: 3, elevation: 1}}]\n";
    assert_err(both, 3, 13, "candidates");
}

#[test]
fn roller_speed_rows_must_match_the_roller_count() {
    let text = "sphere: {radius: 1}\ncommands:\n  roller_speeds:\n    - [1, 2, 3]\n    - [1, 2]\nlayout: {symmetric: {count: 3, elevation: 1}}\n";
    assert_err(text, 5, 7, "commands.roller_speeds[1]");
    let mixed = "sphere: {radius: 1}\ncommands: {speed: 1, roller_speeds: [[1, 2, 3]]}\nlayout: {symmetric: {count: 3, elevation: 1}}\n";
    assert_err(mixed, 2, 19, "roller_speeds");
}

#[test]
fn unknown_names_list_what_is_allowed() {
    assert_err(
        "sphere: {radius: 1}\nmodel: {slip: viscous}\nlayout: {symmetric: {count: 3, elevation: 1}}\n",
        2,
        15,
        "least-squares",
    );
    assert_err("sphere: {radius: 1}\nlayout: {symmetric: {count: 3, elevation: 1, kind: wheel}}\n", 2, 52, "omni");
}

#[test]
fn malformed_and_empty_yaml_are_located_errors() {
    // `sphere` opens a list where a map belongs: the error points at the `[`.
    assert_err("sphere: [\n", 1, 9, "sphere");
    let e = err("");
    assert_eq!((e.line, e.column), (1, 1));
}

#[test]
fn headings_forms() {
    let base = "sphere: {radius: 1}\nlayout: {symmetric: {count: 3, elevation: 1}}\ncommands:\n";
    let p = parse(&format!("{base}  headings: [0, 90, 450]\n")).unwrap();
    let CommandSet::Motions(m) = &p.commands else { panic!() };
    assert_eq!(m.iter().map(|w| w.heading).collect::<Vec<_>>(), vec![0.0, 90.0, 90.0]);
    let p = parse(&format!("{base}  headings: {{from: 10, to: 20, count: 4}}\n")).unwrap();
    let CommandSet::Motions(m) = &p.commands else { panic!() };
    assert_eq!(m.iter().map(|w| w.heading).collect::<Vec<_>>(), vec![10.0, 12.5, 15.0, 17.5]);
    assert_err(&format!("{base}  headings: {{count: 0}}\n"), 4, 21, "commands.headings.count");
    assert_err(&format!("{base}  headings: some\n"), 4, 13, "headings");
}

#[test]
fn candidates_need_equal_contact_counts() {
    let text = "sphere: {radius: 1}\ncandidates:\n  - {name: a, symmetric: {count: 3, elevation: 1}}\n  - {name: b, symmetric: {count: 4, elevation: 1}}\n";
    assert_err(text, 4, 5, "candidates[1]");
}

#[test]
fn errors_carry_the_dotted_field_path() {
    let s = "sphere: {radius: 0.1}\n";
    let ok = "layout: {symmetric: {count: 3, elevation: 20}}\n";
    let cases = [
        (format!("sphere: {{radius: fast}}\n{ok}"), "sphere.radius"),
        (format!("sphere: {{radius: 0}}\n{ok}"), "sphere.radius"),
        (format!("{s}layout: {{rollers: [{{azimuth: 0, elevation: -95}}]}}\n"), "layout.rollers[0].elevation"),
        (format!("{s}layout: {{rollers: [{{azimuth: 0, elevaton: 10}}]}}\n"), "layout.rollers[0].elevaton"),
        (format!("{s}layout: {{symetric: {{count: 3, elevation: 20}}}}\n"), "layout.symetric"),
        (format!("{s}layout: {{symmetric: {{count: 3}}}}\n"), "layout.symmetric.elevation"),
        (format!("{s}layout: {{symmetric: {{count: 0, elevation: 20}}}}\n"), "layout.symmetric.count"),
        (format!("{s}layout: {{symmetric: {{count: 3, elevation: 2, kind: wheel}}}}\n"), "layout.symmetric.kind"),
        (format!("{s}commands: {{roller_speeds: [[1, 2]]}}\n{ok}"), "commands.roller_speeds[0]"),
        (format!("{s}commands: {{headings: {{count: 0}}}}\n{ok}"), "commands.headings.count"),
        (format!("{s}model: {{slip: viscous}}\n{ok}"), "model.slip"),
        (format!("{s}design: {{symmetric: {{count: 3, elevation: [60, 20]}}}}\n"), "design.symmetric.elevation"),
        (
            format!("{s}design: {{symmetric: {{count: 3, elevation: 20}}, solver: {{seed: -1}}}}\n"),
            "design.solver.seed",
        ),
        (
            format!(
                "{s}candidates:\n  - {{symmetric: {{count: 3, elevation: 1}}}}\n  - {{symmetric: {{count: 4, elevation: 1}}}}\n"
            ),
            "candidates[1]",
        ),
    ];
    for (text, field) in cases {
        assert_eq!(err(&text).field, field, "{text}");
    }
    // Malformed YAML names the field it broke off in; an empty file names none.
    assert_eq!(err("sphere: {radius: 0.1\n").field, "sphere");
    assert_eq!(err("").field, "");
}

#[test]
fn bytes_that_are_not_utf8_are_located() {
    let e = parse_bytes(b"name: t\nsphere: {radius: 0.\xff1}\n").expect_err("not UTF-8");
    assert_eq!((e.line, e.column, e.message.as_str()), (2, 20, "the file is not UTF-8 text"));
    assert_eq!(parse_bytes(GOOD.as_bytes()), parse(GOOD));
}
