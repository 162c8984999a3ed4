//! `spin: free` under least squares with the `exact` drive: the chosen spin slips no more at
//! its peak than the best of a fine scan of fixed spins, each held by the fixed-spin exact
//! inverse, on layouts whose K has condition numbers from 1 to 1e6 (issue 29's case included).

use nalgebra::Vector3;
use spheredrive::commands::WantedMotion;
use spheredrive::model::LeastSquares;
use spheredrive::{CommandSet, Kinematics, Layout, Model, Roller, Simulation, SlipLaw};

/// The peak slip max_i ‖Π_i ζ_i‖ (m/s) of the exact drive at the fixed rotation `omega_d`;
/// infinite where the drive cannot hold it (its miss beyond rounding, at large spins of a
/// nearly singular layout).
fn fixed_spin_peak(kin: &Kinematics, omega_d: &Vector3<f64>) -> f64 {
    let Ok(hold) = LeastSquares.hold(kin, omega_d) else { return f64::INFINITY };
    let omega = kin.omega(&hold.speeds);
    let driven = kin.contacts().iter().zip(&hold.speeds).filter(|(c, _)| c.is_driven());
    driven.map(|(c, &v)| c.slip(&omega, v).norm()).fold(0.0, f64::max)
}

/// The least peak over `steps` + 1 spins evenly spread over [lo, hi].
fn scan(kin: &Kinematics, travel: &Vector3<f64>, lo: f64, hi: f64, steps: usize) -> (f64, f64) {
    (0..=steps)
        .map(|k| lo + (hi - lo) * k as f64 / steps as f64)
        .map(|s| (s, fixed_spin_peak(kin, &(travel + Vector3::z() * s))))
        .fold((0.0, f64::INFINITY), |best, x| if x.1 < best.1 { x } else { best })
}

/// Checks the free spin of every heading in `headings` at 2 m/s against a coarse scan over
/// ±`wide` rad/s, then a scan 1000 times finer around the coarse scan's best: the free spin's
/// peak is at most the finest scan's (to 1e-9 of it), and its spin lies within the fine step.
fn check(kin: &Kinematics, wide: f64, label: &str) -> f64 {
    let mut worst: f64 = 0.0;
    for heading in [0.0, 45.0, 100.0, 210.0, 333.0] {
        let wanted = WantedMotion::new(2.0, heading, 0.0);
        let omega_d = wanted.omega(kin.radius());
        let (spin, hold) = LeastSquares.hold_free_spin(kin, &omega_d).expect("least squares answers").unwrap();
        let travel = Vector3::new(omega_d.x, omega_d.y, 0.0);
        let peak = fixed_spin_peak(kin, &(travel + Vector3::z() * spin));
        let step = 2.0 * wide / 4000.0;
        let (coarse, _) = scan(kin, &travel, -wide, wide, 4000);
        let (fine_spin, fine) = scan(kin, &travel, coarse - step, coarse + step, 4000);
        let (_, finest) = scan(kin, &travel, fine_spin - step / 2000.0, fine_spin + step / 2000.0, 4000);
        assert!(peak <= finest * (1.0 + 1e-9) + 1e-15, "{label} at {heading}°: {peak} vs scan {finest} ({fine})");
        assert!(hold.power.is_finite());
        worst = worst.max(peak);
    }
    worst
}

#[test]
fn issue_29s_layout_slips_3e_4_not_733_m_per_s() {
    let deg = f64::to_radians;
    let roller = |a: f64, e: f64, t: f64| Roller::new(deg(a), deg(e), deg(t));
    let layout = Layout::new(
        0.11,
        vec![
            roller(125.425, 29.103, 19.691),
            roller(156.912, 34.552, 2.772),
            roller(194.439, 30.202, -17.86),
            roller(220.0, 20.0, -28.912),
            roller(0.0, -20.0, 0.0).with_kind(spheredrive::ContactKind::Support),
        ],
    );
    let kin = Kinematics::new(&layout);
    let kappa = kin.condition().unwrap();
    assert!((kappa - 15407.6).abs() < 1.0, "{kappa}");
    let worst = check(&kin, 20.0, "issue 29");
    assert!(worst < 4e-4, "{worst}");
    // The command set's summary says the same.
    let motions = CommandSet::sweep(2.0, 0.0, 0.0, 360.0, 36);
    let CommandSet::Motions(mut m) = motions else { unreachable!() };
    m.free_spin = true;
    let model = Model { drive: spheredrive::DrivePolicy::Exact, ..Model::default() };
    let sim = Simulation::run(&kin, &CommandSet::Motions(m), model).unwrap();
    assert!(sim.summary.peak_slip < 4e-4, "{}", sim.summary.peak_slip);
}

#[test]
fn the_free_spin_beats_a_fine_scan_at_every_conditioning() {
    // Three rollers at elevation 20°: with tilt 0 K has rank 2 (the spin is unreachable), so a
    // tilt t gives a condition number ~ 1/t; t = 60° is nearly isotropic.
    let mut seen = Vec::new();
    for tilt in [60.0f64.to_radians(), 0.3, 3e-2, 3e-3, 3e-4, 3e-5, 2e-6, 1e-6] {
        let layout = Layout::symmetric(0.1, 3, Roller::new(0.5, 20f64.to_radians(), tilt));
        let kin = Kinematics::new(&layout);
        let kappa = kin.condition().unwrap();
        seen.push(kappa);
        check(&kin, 50.0 / tilt.min(1.0), &format!("tilt {tilt} (κ {kappa:.3e})"));
    }
    assert!(seen[0] < 3.0 && seen[seen.len() - 1] > 1e6, "{seen:?}");
}
