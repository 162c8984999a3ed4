//! Table-driven bad problem files: each gets exit code 2 and one line
//! `FILE:LINE:COL: message` naming the field, on stderr, with nothing on stdout; and every key
//! of the schema, given a value of the wrong type, gets a message in the user's words.

mod common;

use std::fs;

use assert_cmd::Command;

const OK_LAYOUT: &str = "layout: {symmetric: {count: 3, elevation: 20}}\n";
/// A design up to its last key, for the `design.tolerances` and `design.robust` cases.
const ROBUST: &str = "design: {symmetric: {count: 3, elevation: [20, 60]}, constraints: {holding: [20, 60]}";

/// (what, file text, line, column, words the message must contain)
fn cases() -> Vec<(&'static str, String, usize, usize, &'static str)> {
    let s = "sphere: {radius: 0.1}\n";
    vec![
        ("malformed YAML", "sphere: {radius: 0.1\n".into(), 1, 9, "unclosed bracket"),
        ("wrong type", format!("sphere: {{radius: fast}}\n{OK_LAYOUT}"), 1, 18, "sphere.radius"),
        (
            "unknown key, did-you-mean",
            format!("{s}layout: {{symetric: {{count: 3, elevation: 20}}}}\n"),
            2,
            10,
            "did you mean `symmetric`",
        ),
        ("missing required field", format!("{s}layout: {{symmetric: {{count: 3}}}}\n"), 2, 22, "elevation"),
        (
            "NaN",
            format!("{s}layout: {{symmetric: {{count: 3, elevation: .nan}}}}\n"),
            2,
            43,
            "layout.symmetric.elevation",
        ),
        ("infinity", format!("{s}commands: {{speed: .inf}}\n{OK_LAYOUT}"), 2, 19, "commands.speed"),
        (
            "out-of-range angle",
            format!("{s}layout: {{rollers: [{{azimuth: 0, elevation: -95}}]}}\n"),
            2,
            44,
            "layout.rollers[0].elevation",
        ),
        (
            "range lo > hi",
            format!("{s}design: {{symmetric: {{count: 3, elevation: [60, 25]}}}}\n"),
            2,
            43,
            "range [60, 25] has lo > hi",
        ),
        (
            "holding out of every elevation's reach",
            format!(
                "{s}design: {{symmetric: {{count: 3, elevation: [25, 60]}}, constraints: {{holding: [70, 80]}}}}\n"
            ),
            2,
            77,
            "design.constraints.holding [70, 80] cannot be met: design.symmetric.elevation is [25, 60]",
        ),
        (
            "negative roller speed ratio",
            format!(
                "{s}design: {{symmetric: {{count: 3, elevation: [20, 60]}}, constraints: {{max_roller_speed_ratio: -1}}}}\n"
            ),
            2,
            92,
            "design.constraints.max_roller_speed_ratio must be within [0, 1000000000], found -1",
        ),
        (
            "condition limit below 1",
            format!(
                "{s}design: {{symmetric: {{count: 3, elevation: [20, 60]}}, constraints: {{max_condition: 0.5}}}}\n"
            ),
            2,
            83,
            "design.constraints.max_condition must be a number >= 1, found 0.5",
        ),
        (
            "range outside design",
            format!("{s}layout: {{symmetric: {{count: 3, elevation: [10, 20]}}}}\n"),
            2,
            43,
            "only allowed under `design:`",
        ),
        ("zero radius", format!("sphere: {{radius: 0}}\n{OK_LAYOUT}"), 1, 18, "sphere.radius must be > 0"),
        ("negative radius", format!("sphere: {{radius: -0.1}}\n{OK_LAYOUT}"), 1, 18, "sphere.radius must be > 0"),
        (
            "zero count",
            format!("{s}layout: {{symmetric: {{count: 0, elevation: 20}}}}\n"),
            2,
            29,
            "layout.symmetric.count",
        ),
        (
            "zero headings",
            format!("{s}commands: {{headings: {{count: 0}}}}\n{OK_LAYOUT}"),
            2,
            30,
            "commands.headings.count",
        ),
        (
            "a word in a list of spins",
            format!("{s}commands: {{spin: [-4, fast, 4], headings: all}}\n{OK_LAYOUT}"),
            2,
            23,
            "`commands.spin[1]` must be a number in rad/s, found `fast`",
        ),
        (
            "a non-finite spin in a list",
            format!("{s}commands: {{spin: [-4, 0, .inf]}}\n{OK_LAYOUT}"),
            2,
            26,
            "commands.spin[2] must be a finite number",
        ),
        (
            "an empty list of spins",
            format!("{s}commands: {{spin: []}}\n{OK_LAYOUT}"),
            2,
            18,
            "commands.spin is an empty list",
        ),
        (
            "row of the wrong length",
            format!("{s}commands: {{roller_speeds: [[1, 2]]}}\n{OK_LAYOUT}"),
            2,
            28,
            "commands.roller_speeds[0] has 2 speeds",
        ),
        (
            "free spin under creep",
            format!(
                "{s}model: {{slip: creep, creep_speed: 0.01, drive: exact}}\ncommands: {{spin: free}}\n{OK_LAYOUT}"
            ),
            3,
            18,
            "commands.spin `free` is available under least-squares and coulomb, not creep",
        ),
        (
            "creep without its speed",
            format!("{s}model: {{slip: creep}}\n{OK_LAYOUT}"),
            2,
            15,
            "needs model.creep_speed",
        ),
        ("empty layout", format!("{s}layout: {{rollers: []}}\n"), 2, 19, "layout.rollers is empty"),
        (
            "duplicate roller",
            format!(
                "{s}layout:\n  rollers:\n    - {{azimuth: 0, elevation: 10}}\n    - {{azimuth: 90, elevation: 10}}\n    - {{azimuth: 0, elevation: 10}}\n"
            ),
            6,
            7,
            "layout.rollers[2] touches the sphere where layout.rollers[0] does",
        ),
        (
            "coincident contacts (same point, other axis)",
            format!(
                "{s}candidates:\n  - rollers: [{{azimuth: 360, elevation: 10}}, {{azimuth: 0, elevation: 10, tilt: 30}}]\n"
            ),
            3,
            46,
            "candidates[0].rollers[1] touches the sphere where candidates[0].rollers[0] does",
        ),
        (
            "both layout and candidates",
            format!("{s}{OK_LAYOUT}candidates: [{{symmetric: {{count: 3, elevation: 1}}}}]\n"),
            3,
            13,
            "either `layout:` or `candidates:`",
        ),
        ("no layout at all", s.to_string(), 1, 9, "needs a `layout:`"),
        (
            "unknown contact kind",
            format!("{s}layout: {{symmetric: {{count: 3, elevation: 20, kind: wheel}}}}\n"),
            2,
            53,
            "allowed: roller, omni, support",
        ),
        (
            "negative weight",
            format!("{s}layout: {{symmetric: {{count: 3, elevation: 20, weight: -1}}}}\n"),
            2,
            55,
            "weight must be >= 0",
        ),
        ("unknown slip model", format!("{s}model: {{slip: viscous}}\n{OK_LAYOUT}"), 2, 15, "model.slip `viscous`"),
        (
            "unknown objective",
            format!("{s}design: {{symmetric: {{count: 3, elevation: 20}}, objective: least}}\n"),
            2,
            59,
            "design.objective",
        ),
        (
            "negative tolerance",
            format!("{s}{OK_LAYOUT}tolerances: {{elevation: -1}}\n"),
            3,
            25,
            "tolerances.elevation must be a finite number >= 0",
        ),
        (
            "bad tolerances beside a design only",
            format!("{s}design: {{symmetric: {{count: 3, elevation: [20, 60]}}}}\ntolerances: {{tilt: -1}}\n"),
            3,
            20,
            "tolerances.tilt must be a finite number >= 0",
        ),
        ("non-finite tolerance", format!("{s}{OK_LAYOUT}tolerances: {{tilt: .nan}}\n"), 3, 20, "tolerances.tilt"),
        ("tolerance above 90°", format!("{s}{OK_LAYOUT}tolerances: {{azimuth: 120}}\n"), 3, 23, "at most 90°"),
        (
            "weight tolerance above 100 %",
            format!("{s}{OK_LAYOUT}tolerances: {{weight: 1.5}}\n"),
            3,
            22,
            "tolerances.weight",
        ),
        (
            "radius tolerance of 100 %",
            format!("{s}{OK_LAYOUT}tolerances: {{radius: 1}}\n"),
            3,
            22,
            "tolerances.radius must be below 1",
        ),
        (
            "unknown distribution",
            format!("{s}{OK_LAYOUT}tolerances: {{distribution: gaussian}}\n"),
            3,
            28,
            "allowed: uniform, normal",
        ),
        (
            "per-roller tolerances in common mode",
            format!(
                "{s}layout: {{rollers: [{{azimuth: 0, elevation: 30, tolerances: {{tilt: 1}}}}, {{azimuth: 120, elevation: 30}}]}}\ntolerances: {{elevation: 1, common: true}}\n"
            ),
            2,
            60,
            "layout.rollers[0].tolerances: common-mode",
        ),
        (
            "negative per-roller tolerance",
            format!("{s}layout: {{rollers: [{{azimuth: 0, elevation: 30, tolerances: {{elevation: -2}}}}]}}\n"),
            2,
            72,
            "layout.rollers[0].tolerances.elevation",
        ),
        (
            "tolerance larger than the design range",
            format!("{s}{ROBUST}, tolerances: {{elevation: 25}}, robust: {{samples: 16}}}}\n"),
            2,
            112,
            "design.tolerances.elevation ±25° is larger than the design range allows",
        ),
        (
            "robust without tolerances",
            format!("{s}{ROBUST}, robust: {{samples: 16}}}}\n"),
            2,
            96,
            "design.robust needs design.tolerances",
        ),
        (
            "design tolerances without robust",
            format!("{s}{ROBUST}, tolerances: {{elevation: 1}}}}\n"),
            2,
            100,
            "design.tolerances needs design.robust",
        ),
        (
            "zero robust samples",
            format!("{s}{ROBUST}, tolerances: {{elevation: 1}}, robust: {{samples: 0}}}}\n"),
            2,
            134,
            "design.robust.samples must be within 1..=1000000, found 0",
        ),
        (
            "too many robust samples",
            format!("{s}{ROBUST}, tolerances: {{elevation: 1}}, robust: {{samples: 1000001}}}}\n"),
            2,
            134,
            "design.robust.samples",
        ),
        (
            "unknown robust statistic",
            format!("{s}{ROBUST}, tolerances: {{elevation: 1}}, robust: {{statistic: p90}}}}\n"),
            2,
            136,
            "did you mean `p95`",
        ),
        ("empty file", String::new(), 1, 1, "the file has no keys: a problem needs `sphere:`"),
        ("only comments", "# nothing yet\n\n".into(), 3, 1, "the file has no keys"),
        ("only a document marker", "---\n".into(), 1, 4, "the file has no keys"),
        // The strict schema refuses both before any alias is expanded or any depth is reached.
        ("alias bomb", alias_bomb(), 1, 1, "unknown field `a0`"),
        (
            "deep nesting",
            format!("{s}name: {}{}\n{OK_LAYOUT}", "[".repeat(5000), "]".repeat(5000)),
            2,
            7,
            "`name` must be text, found a list",
        ),
        (
            "sphere not a map",
            format!("sphere: 0.1\n{OK_LAYOUT}"),
            1,
            9,
            "`sphere` must be a map such as `{radius: 0.1}`",
        ),
        (
            "count in e-notation",
            format!("{s}layout: {{symmetric: {{count: 1e12, elevation: 20}}}}\n"),
            2,
            29,
            "`layout.symmetric.count` must be a whole number written in digits, found 1e12",
        ),
        (
            "speed in words",
            format!("{s}commands: {{speed: fast}}\n{OK_LAYOUT}"),
            2,
            19,
            "`commands.speed` must be a number in m/s, found `fast`",
        ),
        (
            "symmetric contacts at the pole",
            format!("{s}layout: {{symmetric: {{count: 3, elevation: 90}}}}\n"),
            2,
            43,
            "layout.symmetric: its 3 contacts touch the sphere at one point",
        ),
        (
            "design whose every layout is coincident",
            format!("{s}design: {{symmetric: {{count: 4, elevation: 90, tilt: [0, 90]}}}}\n"),
            2,
            43,
            "design.symmetric: its 4 contacts touch the sphere at one point",
        ),
    ]
}

/// The "billion laughs": nine levels of nine aliases each.
fn alias_bomb() -> String {
    let mut t = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x]\n");
    for k in 1..10 {
        let p = k - 1;
        t += &format!("a{k}: &a{k} [*a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}]\n");
    }
    t + "sphere: {radius: 0.1}\n"
}

#[test]
fn every_key_with_a_value_of_the_wrong_type_is_named_in_the_users_words() {
    // `[[[]]]` fits no key: a number, text, map or list of numbers or maps all refuse it.
    let mut wrong = Vec::new();
    for (path, keys) in common::accepted_keys() {
        for k in keys {
            let key = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
            let text = common::with_value_at(&key, "[[[]]]");
            let message = match spheredrive::problem::parse(&text) {
                Ok(_) => "accepted".to_string(),
                Err(e) => e.message,
            };
            if !(message.starts_with('`') && message.contains("` must be ") && message.contains(", found ")) {
                wrong.push(format!("{key}: {message}"));
            }
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

#[test]
fn every_bad_file_gets_a_located_one_line_error_and_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let mut wrong = Vec::new();
    for (what, text, line, column, words) in cases() {
        let f = dir.path().join("bad.yaml");
        fs::write(&f, &text).unwrap();
        let out = Command::cargo_bin("spheredrive").unwrap().args(["check", f.to_str().unwrap()]).output().unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        let first = err.lines().next().unwrap_or_default().to_string();
        let prefix = format!("{}:", f.display());
        let at = first.strip_prefix(&prefix).and_then(|rest| {
            let mut parts = rest.splitn(3, ':');
            Some((parts.next()?.parse::<usize>().ok()?, parts.next()?.parse::<usize>().ok()?))
        });
        let ok = out.status.code() == Some(2)
            && out.stdout.is_empty()
            && at == Some((line, column))
            && first.contains(words)
            && err.lines().filter(|l| l.contains(&prefix)).count() == 1;
        if !ok {
            wrong.push(format!("{what} (want {line}:{column} `{words}`): code {:?}: {first}", out.status.code()));
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}
