//! Creep friction against its two limits and the continuum between them: s → 0 gives the
//! Coulomb solution (clarabel), large s gives weighted least squares (ω = K v), and on the
//! paper's Pattern IV the travel speed moves monotonically from dry 1.000 to viscous 0.800.

mod common;

use nalgebra::Vector3;
use proptest::prelude::*;
use spheredrive::DrivePolicy;
use spheredrive::model::creep;

use spheredrive::commands::WantedMotion;
use spheredrive::model::coulomb;
use spheredrive::{Kinematics, Layout, Roller};

fn roller() -> impl Strategy<Value = Roller> {
    common::roller(common::driven(4, 1), 80.0, 0.2..3.0)
}

fn case() -> impl Strategy<Value = (Kinematics, Vec<f64>)> {
    prop::collection::vec(roller(), 3..7).prop_flat_map(|rollers| {
        let n = rollers.len();
        (Just(Kinematics::new(&Layout::new(0.1, rollers))), prop::collection::vec(-2.0f64..2.0, n))
    })
}

/// Σ c (√(‖Π ζ‖² + s²) − s), written here from the contacts' slips.
fn creep_power(kin: &Kinematics, v: &[f64], w: &Vector3<f64>, s: f64) -> f64 {
    kin.contacts().iter().zip(v).map(|(c, vi)| c.weight * ((c.slip(w, *vi).norm_squared() + s * s).sqrt() - s)).sum()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// s → 0: the same ω as clarabel's Coulomb solve to 1e-6, except where the Coulomb
    /// minimum is so flat that clarabel's tolerance leaves ω loose; there the creep limit
    /// must dissipate no more than clarabel's answer (it is the better minimiser).
    #[test]
    fn tiny_creep_speed_gives_coulomb(case in case()) {
        let (kin, v) = case;
        let dry = coulomb::solve(&kin, &v).unwrap();
        let c = creep::solve(&kin, &v, 1e-12).unwrap();
        let scale = 1.0 + dry.omega.norm();
        let phi = |w: &Vector3<f64>| creep_power(&kin, &v, w, 0.0);
        let (pc, pd) = (phi(&c.omega), phi(&dry.omega));
        prop_assert!(
            (c.omega - dry.omega).norm() <= 1e-6 * scale || pc <= pd + 1e-12 * (1.0 + pd),
            "{:?} vs {:?}, Φ {pc} vs {pd}", c.omega, dry.omega
        );
    }

    #[test]
    fn large_creep_speed_gives_least_squares(case in case()) {
        let (kin, v) = case;
        let c = creep::solve(&kin, &v, 1e5).unwrap();
        let lsq = kin.omega(&v);
        prop_assert!((c.omega - lsq).norm() <= 1e-6 * (1.0 + lsq.norm()), "{:?} vs {:?}", c.omega, lsq);
    }

    /// The solution is a minimum: no small step in any direction lowers the creep power.
    #[test]
    fn creep_solution_is_a_minimum(case in case(), s in 1e-4f64..1.0, d in prop::array::uniform3(-1.0f64..1.0)) {
        let (kin, v) = case;
        let c = creep::solve(&kin, &v, s).unwrap();
        let f0 = creep_power(&kin, &v, &c.omega, s);
        let step = Vector3::from(d) * 1e-3;
        prop_assert!(creep_power(&kin, &v, &(c.omega + step), s) >= f0 - 1e-12 * (1.0 + f0));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// `exact` under creep: the creep equilibrium of the speeds found is the wanted ω_d.
    #[test]
    fn creep_exact_speeds_hold_the_wanted_rotation(
        rollers in prop::collection::vec(roller(), 3..6), heading in 0.0f64..360.0, spin in -5.0f64..5.0, s in 1e-3f64..1.0,
    ) {
        let kin = Kinematics::new(&Layout::new(0.1, rollers));
        let omega_d = WantedMotion::new(1.0, heading, spin).omega(0.1);
        if let Ok(d) = creep::hold(&kin, &omega_d, s) {
            let w = creep::solve(&kin, &d.speeds, s).unwrap().omega;
            prop_assert!((w - omega_d).norm() <= 1e-8 * omega_d.norm(), "{:?} vs {:?}", w, omega_d);
            prop_assert!((creep_power(&kin, &d.speeds, &omega_d, s) - d.power).abs() <= 1e-9 * (1.0 + d.power));
        }
    }

    /// For creep speeds far above the slips, `exact` under creep is `exact` under least squares
    /// (the closed form v_i = −r⟨η_i, (I + D⁺E) ω_d⟩, docs/models.md, "Drive policies").
    #[test]
    fn creep_exact_at_large_creep_speed_is_the_least_squares_exact_drive(
        rollers in prop::collection::vec(roller(), 3..6), heading in 0.0f64..360.0,
    ) {
        let kin = Kinematics::new(&Layout::new(0.1, rollers));
        prop_assume!(kin.rank() == 3);
        let omega_d = WantedMotion::new(1.0, heading, 0.5).omega(0.1);
        let rows = kin.speed_rows(DrivePolicy::Exact);
        let scale = rows.iter().map(|h| h.dot(&omega_d).abs()).fold(1.0, f64::max);
        // "Far above": speeds (and so slips) of at most 100 m/s, where creep differs from
        // least squares by (u/s)² ≤ 1e-8 relative; badly conditioned layouts ask for 8000.
        prop_assume!(scale <= 100.0);
        let d = creep::hold(&kin, &omega_d, 1e6).unwrap();
        for (v, h) in d.speeds.iter().zip(&rows) {
            prop_assert!((v - h.dot(&omega_d)).abs() <= 1e-6 * scale, "{:?} vs {:?}", d.speeds, rows.iter().map(|h| h.dot(&omega_d)).collect::<Vec<_>>());
        }
    }
}

#[test]
fn pattern_four_moves_from_dry_to_viscous_as_the_creep_speed_grows() {
    let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0));
    let kin = Kinematics::new(&layout);
    let phi = 17f64.to_radians();
    let v = [(phi + 240f64.to_radians()).sin(), (phi + 120f64.to_radians()).sin(), phi.sin()];
    let speeds: Vec<f64> = (-7..=4)
        .map(|k| {
            let w = creep::solve(&kin, &v, 10f64.powi(k)).unwrap().omega;
            0.1 * w.xy().norm()
        })
        .collect();
    assert!((speeds[0] - 1.0).abs() < 1e-4, "s = 1e-7: {}", speeds[0]);
    assert!((speeds[speeds.len() - 1] - 0.8).abs() < 1e-4, "s = 1e4: {}", speeds[speeds.len() - 1]);
    assert!(speeds.windows(2).all(|w| w[1] <= w[0] + 1e-9), "monotone: {speeds:?}");
    assert!(speeds.iter().any(|s| *s < 0.99 && *s > 0.81), "a real transition: {speeds:?}");
}

/// A case proptest found (seed cc 4f62451b…): slips of ~30 m/s at s = 1e6 make forces of
/// ~1e-5, and the balance tolerance must shrink with them, or ω misses by 4e-7 and the
/// inverse reports no speeds. The answer is the least-squares exact drive, as above.
#[test]
fn creep_exact_at_large_creep_speed_scales_its_balance_tolerance() {
    let rollers = vec![
        Roller::new(1.5072, -1.1416, -2.4405).with_weight(0.2),
        Roller::new(-2.1093, -0.7764, -2.2300).with_weight(2.9857),
        Roller::new(-1.7250, -0.1310, 2.2631).with_weight(0.2),
    ];
    let kin = Kinematics::new(&Layout::new(0.1, rollers));
    let rows = kin.speed_rows(DrivePolicy::Exact);
    for heading in [321.45, 100.0, 0.0] {
        let omega_d = WantedMotion::new(1.0, heading, 0.5).omega(0.1);
        let d = creep::hold(&kin, &omega_d, 1e6).unwrap();
        let scale = rows.iter().map(|h| h.dot(&omega_d).abs()).fold(1.0, f64::max);
        for (v, h) in d.speeds.iter().zip(&rows) {
            assert!((v - h.dot(&omega_d)).abs() <= 1e-6 * scale, "{heading}: {:?}", d.speeds);
        }
    }
}
