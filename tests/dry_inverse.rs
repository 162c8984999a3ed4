//! `exact` drive under dry friction (docs/models.md, "Drive policies") against independent facts: the
//! forward Coulomb solve of its speeds, the optimality of ω_d for Σ c_i ‖Π_i ζ_i‖ checked by
//! evaluating it, a brute force over the spin, and the tangent speeds as a feasible rival.

mod common;

use nalgebra::Vector3;
use proptest::prelude::*;
use spheredrive::commands::WantedMotion;
use spheredrive::model::Infeasibility;
use spheredrive::model::coulomb;
use spheredrive::model::coulomb::hold::{hold as dry_exact, hold_free_spin as dry_free_spin};
use spheredrive::{ContactKind, Kinematics, Layout, Roller};

fn roller() -> impl Strategy<Value = Roller> {
    common::roller(common::driven(4, 1), 70.0, 0.3..3.0)
}

/// Φ(ω) = Σ c_i ‖Π_i ζ_i(ω)‖, the dissipated power (written here from the contacts' slips).
fn dissipation(kin: &Kinematics, v: &[f64], omega: &Vector3<f64>) -> f64 {
    kin.contacts().iter().zip(v).map(|(c, vi)| c.weight * c.slip(omega, *vi).norm()).sum()
}

/// The speeds hold ω_d: the forward Coulomb solve returns it, and no ω dissipates less.
fn assert_holds(kin: &Kinematics, v: &[f64], omega_d: &Vector3<f64>) {
    let sol = coulomb::solve(kin, v).unwrap();
    let scale = omega_d.norm();
    assert!((sol.omega - omega_d).norm() <= 1e-4 * scale, "ω {:?} vs ω_d {:?}", sol.omega, omega_d);
    let (at_d, at_c) = (dissipation(kin, v, omega_d), dissipation(kin, v, &sol.omega));
    let weights: f64 = kin.contacts().iter().map(|c| c.weight).sum();
    assert!(at_d <= at_c + 1e-7 * weights * kin.radius() * scale, "Φ(ω_d) {at_d} > Φ(ω_C) {at_c}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Inverse then forward: wherever speeds are found, the sphere turns at ω_d (fixed or
    /// free spin); the power reported is the power dissipated there.
    #[test]
    fn found_speeds_hold_the_wanted_rotation(
        rollers in prop::collection::vec(roller(), 3..6), heading in 0.0f64..360.0, spin in -8.0f64..8.0, free: bool,
    ) {
        let kin = Kinematics::new(&Layout::new(0.1, rollers));
        let omega_d = WantedMotion::new(1.0, heading, spin).omega(0.1);
        let found = if free {
            dry_free_spin(&kin, &omega_d).map(|(s, d)| (Vector3::new(omega_d.x, omega_d.y, s), d))
        } else {
            dry_exact(&kin, &omega_d).map(|d| (omega_d, d))
        };
        if let Ok((target, d)) = found {
            assert_holds(&kin, &d.speeds, &target);
            let power = dissipation(&kin, &d.speeds, &target);
            prop_assert!((power - d.power).abs() <= 1e-9 * (1.0 + power), "{power} vs {}", d.power);
        }
    }

    /// `spin: free` is at least as good as every spin of a fine grid (a brute force).
    #[test]
    fn free_spin_beats_a_spin_grid(rollers in prop::collection::vec(roller(), 3..5), heading in 0.0f64..360.0) {
        let kin = Kinematics::new(&Layout::new(0.1, rollers));
        let omega_d = WantedMotion::new(1.0, heading, 0.0).omega(0.1);
        let best = dry_free_spin(&kin, &omega_d).map(|(_, d)| d.power);
        for k in -40..=40 {
            let w = Vector3::new(omega_d.x, omega_d.y, k as f64 * 0.5);
            if let Ok(d) = dry_exact(&kin, &w) {
                let b = best.as_ref().map_err(|e| format!("free spin {e:?}, but spin {} holds", w.z)).unwrap();
                prop_assert!(*b <= d.power * (1.0 + 1e-7) + 1e-12, "free {b} > {} at spin {}", d.power, w.z);
            }
        }
    }
}

/// The paper's patterns under dry friction: every heading can be held at exactly 1 m/s with a
/// free spin, one roller sticking, with no more power than the paper's tangent speeds (whose
/// forward solve also travels at 1 m/s, and so is a feasible rival).
#[test]
fn paper_patterns_are_held_with_free_spin_and_a_sticking_roller() {
    for elevation in [10.0f64, 20.0, 30.0] {
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), elevation.to_radians(), 0.0));
        let kin = Kinematics::new(&layout);
        for heading in (0..360).step_by(20) {
            let omega_d = WantedMotion::new(1.0, heading as f64, 0.0).omega(0.1);
            let (spin, d) = dry_free_spin(&kin, &omega_d).unwrap();
            let target = Vector3::new(omega_d.x, omega_d.y, spin);
            assert_holds(&kin, &d.speeds, &target);
            let sol = coulomb::solve(&kin, &d.speeds).unwrap();
            assert!(sol.sticking.iter().any(|&s| s), "{elevation} {heading}: {:?}", sol.sticking);
            let tangent: Vec<f64> = kin.contacts().iter().map(|c| -0.1 * c.frame.axis.dot(&omega_d)).collect();
            let rival = coulomb::solve(&kin, &tangent).unwrap();
            assert!((rival.omega.xy() - omega_d.xy()).norm() < 1e-5, "tangent speeds travel elsewhere");
            let rival_power = dissipation(&kin, &tangent, &rival.omega);
            assert!(d.power <= rival_power * (1.0 + 1e-7), "{elevation} {heading}: {} > {rival_power}", d.power);
        }
    }
}

/// ψ = 0 rollers at spin 0: the lateral friction balances only where one roller has no
/// sideways slip (every 60° from 30°); elsewhere no finite speeds are found.
#[test]
fn paper_patterns_at_zero_spin_are_held_only_where_a_roller_has_no_sideways_slip() {
    let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 20f64.to_radians(), 0.0));
    let kin = Kinematics::new(&layout);
    for heading in (0..360).step_by(15) {
        let omega_d = WantedMotion::new(1.0, heading as f64, 0.0).omega(0.1);
        let found = dry_exact(&kin, &omega_d);
        if heading % 60 == 30 {
            assert_holds(&kin, &found.unwrap().speeds, &omega_d);
        } else {
            assert_eq!(found.unwrap_err(), Infeasibility::NotFound, "{heading}");
        }
    }
}

/// A rotation part no contact acts on is out of range, as under least squares.
#[test]
fn a_rotation_no_contact_acts_on_is_out_of_range() {
    let omni = Roller::new(0.0, 0.0, 0.0).with_kind(ContactKind::Omni);
    let layout = Layout::new(0.1, vec![omni, Roller { azimuth: 2.0, ..omni }]);
    let kin = Kinematics::new(&layout);
    assert!(!kin.undetermined_directions().is_empty());
    let u = kin.undetermined_directions()[0];
    assert_eq!(dry_exact(&kin, &(u * 3.0)).unwrap_err(), Infeasibility::OutOfRange);
}

/// Where the lines meet nothing needs to slide: the tangent speeds, zero power.
#[test]
fn a_slip_free_rotation_needs_no_sliding() {
    // ψ = 0 rollers at the equator drive vertical surface motion: any horizontal ω_d is slip-free.
    let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 0.0, 0.0));
    let kin = Kinematics::new(&layout);
    let omega_d = WantedMotion::new(1.0, 40.0, 0.0).omega(0.1);
    let d = dry_exact(&kin, &omega_d).unwrap();
    assert!(d.power.abs() < 1e-15 && d.least_power);
    for (c, v) in kin.contacts().iter().zip(&d.speeds) {
        assert!((v + 0.1 * c.frame.axis.dot(&omega_d)).abs() < 1e-15);
    }
}
