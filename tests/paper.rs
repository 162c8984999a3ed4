//! The paper's three-roller simulation (paper §3) against two independent references:
//! the paper's own rounded table and headings, and the closed form of the symmetric
//! ψ = 0 layout, derived by hand from G = r² diag(3/2 (1+s²), 3/2 (1+s²), 3 c²):
//! ω = ω_d / (1+s²), and ‖ζ_i‖ = s/(1+s²) · sqrt(s² cos²(φ−θ1) + sin²(φ−θ1)), s = sin θ2.

use spheredrive::paper::{self, PatternResult};
use spheredrive::problem;

/// (pattern, elevation, paper's rounded min, paper's rounded max) from paper §3.
const PAPER: [(&str, f64, f64, f64); 3] =
    [("II", 10.0, 0.03, 0.16), ("III", 20.0, 0.10, 0.30), ("IV", 30.0, 0.19, 0.40)];

/// Headings (degrees) of minimum and maximum slip for rollers 1-3 (paper §3).
const MIN_AT: [[f64; 2]; 3] = [[30.0, 210.0], [150.0, 330.0], [90.0, 270.0]];
const MAX_AT: [[f64; 2]; 3] = [[120.0, 300.0], [60.0, 240.0], [0.0, 180.0]];

fn shipped_file() -> Vec<PatternResult> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/problems/paper.yaml")).unwrap();
    let problem = problem::parse(&text).unwrap();
    paper::slip_table(&problem).unwrap().into_iter().map(|p| p.result).collect()
}

fn check(patterns: &[PatternResult]) {
    assert_eq!(patterns.len(), 4);
    let one = &patterns[0];
    assert_eq!(one.name, "I");
    assert!((one.speed.min - 1.0).abs() < 1e-12 && (one.speed.max - 1.0).abs() < 1e-12);
    for r in &one.rollers {
        assert!(r.max_slip < 1e-12, "pattern I slips: {}", r.max_slip);
    }
    for (p, (name, elevation, paper_min, paper_max)) in patterns[1..].iter().zip(PAPER) {
        assert_eq!(p.name, name);
        assert_eq!(p.elevation, elevation);
        let s = elevation.to_radians().sin();
        let transmission = 1.0 / (1.0 + s * s);
        assert!((p.speed.min - transmission).abs() < 1e-12, "{name}: speed {:?}", p.speed);
        assert!((p.speed.max - transmission).abs() < 1e-12, "{name}: speed {:?}", p.speed);
        for (i, r) in p.rollers.iter().enumerate() {
            assert!((r.min_slip - s * s / (1.0 + s * s)).abs() < 1e-12, "{name} roller {i}: {}", r.min_slip);
            assert!((r.max_slip - s / (1.0 + s * s)).abs() < 1e-12, "{name} roller {i}: {}", r.max_slip);
            // The paper rounds (0.169 is printed as 0.16, 0.200 as 0.19): within 0.011.
            assert!((r.min_slip - paper_min).abs() <= 0.011, "{name}: {} vs paper {paper_min}", r.min_slip);
            assert!((r.max_slip - paper_max).abs() <= 0.011, "{name}: {} vs paper {paper_max}", r.max_slip);
            assert_eq!(r.min_at, MIN_AT[i], "{name} roller {}", i + 1);
            assert_eq!(r.max_at, MAX_AT[i], "{name} roller {}", i + 1);
        }
    }
}

#[test]
fn shipped_file_reproduces_the_paper() {
    check(&shipped_file());
}

#[test]
fn paper_command_data_reproduces_the_paper() {
    let patterns: Vec<_> = paper::slip_table(&paper::problem()).unwrap().into_iter().map(|p| p.result).collect();
    check(&patterns);
}

#[test]
fn paper_transmissions_match_the_quoted_speeds() {
    // 0.971 / 0.895 / 0.800 (docs/physics.md).
    let p = shipped_file();
    for (pattern, quoted) in p[1..].iter().zip([0.971, 0.895, 0.800]) {
        assert!((pattern.speed.min - quoted).abs() < 5e-4, "{} vs {quoted}", pattern.speed.min);
    }
}
