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
    assert_err(&format!("{base}  headings: some\n"), 4, 13, "commands.headings");
}

#[test]
fn candidates_of_any_contact_count_share_wanted_motions() {
    let text = "sphere: {radius: 1}\ncandidates:\n  - {name: a, symmetric: {count: 3, elevation: 1}}\n  - {name: b, symmetric: {count: 4, elevation: 1}}\n";
    let p = parse(text).unwrap();
    let counts: Vec<usize> = p.layouts().unwrap().iter().map(|l| l.layout.len()).collect();
    assert_eq!(counts, [3, 4]);
    // Explicit speeds need one per contact of every candidate: row 0 fits a, not b.
    let speeds = format!("{text}commands: {{roller_speeds: [[1, 2, 3]]}}\n");
    assert_err(&speeds, 5, 28, "commands.roller_speeds[0] has 3 speeds but candidates[1] has 4 contacts");
    // Beside a design, the template's count counts too.
    let beside = "sphere: {radius: 1}\ncommands: {roller_speeds: [[1, 2, 3]]}\nlayout: {symmetric: {count: 3, elevation: 1}}\ndesign: {symmetric: {count: 4, elevation: [1, 20]}}\n";
    assert_err(beside, 2, 28, "the design template has 4 contacts");
}

#[test]
fn contacts_at_one_point_are_refused_in_every_form() {
    // All contacts of a symmetric layout at the pole.
    assert_err("sphere: {radius: 1}\nlayout: {symmetric: {count: 3, elevation: 90}}\n", 2, 43, "cannot share a point");
    // A design whose every layout has them: fixed at the pole, or two fixed rollers at one point.
    assert_err(
        "sphere: {radius: 1}\ndesign: {symmetric: {count: 2, elevation: -90, tilt: [0, 10]}}\n",
        2,
        43,
        "one point",
    );
    let twins = "sphere: {radius: 1}\ndesign:\n  rollers:\n    - {azimuth: 10, elevation: 20, tilt: [0, 30]}\n    - {azimuth: 10, elevation: 20}\n";
    assert_err(twins, 5, 7, "design.rollers[1] touches the sphere where design.rollers[0] does");
    // A range keeps them apart in some layouts: accepted.
    let free = "sphere: {radius: 1}\ndesign: {symmetric: {count: 3, elevation: [60, 90]}}\n";
    assert!(parse(free).is_ok());
    let apart = "sphere: {radius: 1}\ndesign:\n  rollers:\n    - {azimuth: [0, 90], elevation: 20}\n    - {azimuth: 10, elevation: 20}\n";
    assert!(parse(apart).is_ok());
}

#[test]
fn wrong_types_are_named_in_the_users_words() {
    let layout = "layout: {symmetric: {count: 3, elevation: 20}}\n";
    let e = err(&format!("sphere: 0.1\n{layout}"));
    assert_eq!(e.message, "`sphere` must be a map such as `{radius: 0.1}`, found 0.1");
    let e = err("sphere: {radius: 1}\nlayout: {symmetric: {count: 1e12, elevation: 20}}\n");
    assert!(e.message.starts_with("`layout.symmetric.count` must be a whole number"), "{e}");
    assert!(e.message.ends_with("found 1e12"), "{e}");
    let e = err(&format!("sphere: {{radius: 1}}\ncommands: {{speed: fast}}\n{layout}"));
    assert_eq!(e.message, "`commands.speed` must be a number in m/s, found `fast`");
    let e = err(&format!("sphere: {{radius: 1}}\ncommands: {{spin: fast}}\n{layout}"));
    assert_eq!(
        e.message,
        "`commands.spin` must be a number in rad/s, a list of them such as `[-4, 0, 4]`, or `free`, found `fast`"
    );
}

#[test]
fn angles_that_look_like_radians_are_a_warning() {
    let p = parse("sphere: {radius: 1}\nlayout: {symmetric: {count: 3, elevation: 0.5236}}\n").unwrap();
    assert_eq!(p.warnings.len(), 1, "{:?}", p.warnings);
    let w = &p.warnings[0];
    assert_eq!((w.line, w.column), (2, 43));
    assert!(w.message.contains("angles are degrees; these look like radians") && w.message.contains("30.0001°"), "{w}");
    // Whole numbers, or any angle beyond ±2π, read as degrees.
    for ok in ["{count: 3, elevation: 1}", "{count: 3, elevation: 0.5, azimuth: 30}", "{count: 3, elevation: 0}"] {
        let p = parse(&format!("sphere: {{radius: 1}}\nlayout: {{symmetric: {ok}}}\n")).unwrap();
        assert!(p.warnings.is_empty(), "{ok}: {:?}", p.warnings);
    }
    let design = parse("sphere: {radius: 1}\ndesign: {symmetric: {count: 3, elevation: [0.3, 1.2]}}\n").unwrap();
    assert_eq!(design.warnings.len(), 1);
}

#[test]
fn design_ranges_and_the_holding_constraint_that_look_like_radians_are_a_warning() {
    // The new user's file: the tilt range [-90, 90] is degrees, the elevation and holding
    // ranges are radians (it ran silently to an elevation of 0.35°).
    let base = "sphere: {radius: 1}\ndesign:\n  symmetric: {count: 3, azimuth: 30, elevation: ";
    let file = |elevation: &str, holding: &str| {
        format!("{base}{elevation}, tilt: [-90, 90]}}\n  constraints: {{holding: {holding}}}\n")
    };
    let p = parse(&file("[0.35, 1.05]", "[0.35, 1.05]")).unwrap();
    assert_eq!(p.warnings.len(), 1, "{:?}", p.warnings);
    let w = &p.warnings[0];
    assert_eq!((w.line, w.column), (3, 49), "{w}");
    assert!(
        w.message.contains("a range lies within ±2π and 0.35 is not a whole number (0.35 rad would be 20.0535°)"),
        "{w}"
    );
    // The holding constraint alone (the layout's ranges whole degrees).
    let p = parse(&file("[0, 5]", "[0.35, 1.05]")).unwrap();
    assert_eq!((p.warnings.len(), p.warnings[0].line), (1, 4), "{:?}", p.warnings);
    // Degrees everywhere, or a whole-number range of a few degrees: no warning.
    for (elevation, holding) in [("[20, 60]", "[20, 60]"), ("[20.5, 60.5]", "[20, 60]"), ("[2, 5]", "[2, 5]")] {
        assert!(parse(&file(elevation, holding)).unwrap().warnings.is_empty(), "{elevation} {holding}");
    }
}

#[test]
fn commands_keep_the_form_they_were_given_in() {
    let base = "sphere: {radius: 1}\nlayout: {symmetric: {count: 3, elevation: 1}}\ncommands:\n";
    let p = parse(&format!("{base}  spin: free\n  headings: [0, 450]\n")).unwrap();
    let CommandSet::Motions(m) = &p.commands else { panic!() };
    let spec = m.spec().unwrap();
    assert_eq!((spec.speed, spec.spin), (1.0, Spin::Free));
    assert_eq!(spec.headings, Headings::List(vec![0.0, 450.0]));
    assert!(m.free_spin && !m.all_headings);
    let p = parse(&format!("{base}  headings: all\n")).unwrap();
    let CommandSet::Motions(m) = &p.commands else { panic!() };
    assert_eq!(m.spec().unwrap().headings, Headings::All);
    assert!(m.all_headings && m.len() == 360);
    // A list of spins: every heading at each spin, spin by spin.
    let p = parse(&format!("{base}  spin: [-4, 0, 4.5]\n  headings: [10, 20]\n")).unwrap();
    let CommandSet::Motions(m) = &p.commands else { panic!() };
    assert_eq!(m.spec().unwrap().spin, Spin::List(vec![-4.0, 0.0, 4.5]));
    let runs: Vec<(f64, f64)> = m.iter().map(|w| (w.spin, w.heading)).collect();
    assert_eq!(runs, [(-4.0, 10.0), (-4.0, 20.0), (0.0, 10.0), (0.0, 20.0), (4.5, 10.0), (4.5, 20.0)]);
    assert!(!m.free_spin && m.circle().is_none());
    let p = parse(&format!("{base}  spin: [-4, 0, 4]\n  headings: all\n")).unwrap();
    let CommandSet::Motions(m) = &p.commands else { panic!() };
    assert_eq!(m.len(), 1080);
    assert_eq!(m.circle(), Some((1.0, &[(-4.0, 360), (0.0, 360), (4.0, 360)][..])));
    let e = err(&format!("{base}  spin: [1, 2]\n  headings: {{count: 6000000}}\n"));
    assert!(e.message.contains("more than 10000000 commands"), "{}", e.message);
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
            format!("{s}layout: {{symmetric: {{count: 3, elevation: 20}}}}\ntolerances: {{tilt: -1}}\n"),
            "tolerances.tilt",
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
