//! `summary.max_roller_speed_ratio` against the largest exact-drive speed over a dense sweep
//! of headings, the warning above 3 (issue 29's hand-written four-roller holder needs 54.6 m/s
//! for 2 m/s), and the robustness probe of `optimize` on the README's main job.

mod common;

use assert_cmd::Command;
use nalgebra::Vector3;
use spheredrive::commands::WantedMotion;
use spheredrive::model::LeastSquares;
use spheredrive::{CommandSet, ContactKind, DrivePolicy, Kinematics, Layout, Model, Roller, Simulation, SlipLaw};

fn four_roller_holder() -> Layout {
    let deg = f64::to_radians;
    let roller = |a: f64, e: f64, t: f64| Roller::new(deg(a), deg(e), deg(t));
    Layout::new(
        0.11,
        vec![
            roller(120.0, 35.0, 10.0),
            roller(160.0, 20.0, 5.0),
            roller(200.0, 20.0, -5.0),
            roller(240.0, 35.0, -10.0),
            roller(0.0, -20.0, 0.0).with_kind(ContactKind::Support),
        ],
    )
}

/// max |v_i| / (r‖ω_d‖) of the exact drive over `count` headings at 2 m/s, spin 0.
fn dense(kin: &Kinematics, count: usize) -> f64 {
    (0..count)
        .map(|k| {
            let omega_d: Vector3<f64> =
                WantedMotion::new(2.0, 360.0 * k as f64 / count as f64, 0.0).omega(kin.radius());
            let hold = LeastSquares.hold(kin, &omega_d).unwrap();
            hold.speeds.iter().fold(0.0f64, |m, v| m.max(v.abs())) / (kin.radius() * omega_d.norm())
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_four_roller_holders_ratio_is_the_dense_sweeps_and_warns() {
    let kin = Kinematics::new(&four_roller_holder());
    let model = Model { drive: DrivePolicy::Exact, ..Model::default() };
    let want = dense(&kin, 36_000);
    // Over every heading in closed form, and over 36 listed headings.
    let CommandSet::Motions(mut all) = CommandSet::sweep(2.0, 0.0, 0.0, 360.0, 36) else { unreachable!() };
    all.all_headings = true;
    let every = Simulation::run(&kin, &CommandSet::Motions(all), model).unwrap().summary;
    let ratio = every.max_roller_speed_ratio.unwrap();
    assert!(ratio >= want && ratio - want < 1e-6 * want, "{ratio} vs dense {want}");
    assert!((ratio * 2.0 - 54.6).abs() < 0.05, "{} m/s", ratio * 2.0);
    let listed = Simulation::run(&kin, &CommandSet::sweep(2.0, 0.0, 0.0, 360.0, 36), model).unwrap().summary;
    assert!(listed.max_roller_speed_ratio.unwrap() <= ratio * (1.0 + 1e-12));
    assert!(!spheredrive::report::summary_warnings(&every).is_empty());
}

#[test]
fn the_papers_pattern_iv_rolls_at_the_balls_speed_and_does_not_warn() {
    // Tangent drive, ψ = 0: v_i = sin(φ + …) for 1 m/s, so the largest speed is the ball's.
    let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0));
    let kin = Kinematics::new(&layout);
    let s = Simulation::run(&kin, &CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360), Model::default()).unwrap().summary;
    assert!((s.max_roller_speed_ratio.unwrap() - 1.0).abs() < 1e-12, "{:?}", s.max_roller_speed_ratio);
    assert!(spheredrive::report::summary_warnings(&s).is_empty());
}

#[test]
fn the_main_job_reports_its_fragile_optimum() {
    let out = Command::cargo_bin("spheredrive")
        .unwrap()
        .args(["optimize", &common::problem("design-paper-holder.yaml"), "--json"])
        .output()
        .unwrap();
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let probe = &doc["best"]["probe"];
    assert_eq!(probe["deviation_deg"], 0.5);
    assert_eq!(probe["evaluations"], 256);
    let nominal = doc["best"]["summary"]["peak_slip"].as_f64().unwrap();
    let worst = probe["worst_peak_slip"].as_f64().unwrap();
    // Elevation 20°, tilt 0 (K of rank 2): at least one deviated layout slips more than twice.
    assert!(worst > 2.0 * nominal, "{worst} vs {nominal}");
    let warnings = doc["warnings"].as_array().unwrap();
    assert!(warnings.iter().any(|w| w.as_str().unwrap().contains("design.robust")), "{warnings:?}");
}
