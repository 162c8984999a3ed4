//! Slip-aware inverse kinematics (`exact` drive, docs/models.md, "Drive policies") against independent facts:
//! forward kinematics of its speeds, the closed form sin θ2 of the symmetric layout,
//! optimality against perturbations that keep ω, and infeasible motions.

mod common;

use faer::Mat;
use proptest::prelude::*;
use spheredrive::commands::{CommandSet, Motions, WantedMotion};
use spheredrive::simulation::summarize;
use spheredrive::{DrivePolicy, Kinematics, Layout, Model, Roller, Simulation, SlipModel};

const EXACT: Model = Model { slip: SlipModel::LeastSquares, drive: DrivePolicy::Exact };

fn roller() -> impl Strategy<Value = Roller> {
    common::roller(common::driven(4, 1), 80.0, 0.2..3.0)
}

fn sweep(spin: f64, free: bool) -> CommandSet {
    let CommandSet::Motions(m) = CommandSet::sweep(1.0, spin, 0.0, 360.0, 36) else { unreachable!() };
    let mut m: Motions = m;
    m.free_spin = free;
    CommandSet::Motions(m)
}

/// Σ c_i ‖Π_i ζ_i‖² of speeds v, with ω from forward kinematics.
fn slip_energy(kin: &Kinematics, v: &[f64]) -> f64 {
    let omega = kin.omega(v);
    kin.contacts().iter().zip(v).map(|(c, vi)| c.weight * c.slip(&omega, *vi).norm_squared()).sum()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Inverse then forward: K v reproduces the wanted rotation wherever it is feasible.
    #[test]
    fn inverse_then_forward_returns_the_wanted_rotation(
        rollers in prop::collection::vec(roller(), 3..8), heading in 0.0f64..360.0, spin in -3.0f64..3.0,
    ) {
        let layout = Layout::new(0.1, rollers);
        let kin = Kinematics::new(&layout);
        let commands = CommandSet::motions(vec![WantedMotion::new(1.0, heading, spin)]);
        let sim = Simulation::run(&kin, &commands, EXACT).unwrap();
        let want = commands_omega(&commands, 0.1);
        let got = kin.omega(sim.roller_speeds(0));
        match sim.miss(0) {
            None => prop_assert!((got - want).norm() <= 1e-9 * want.norm(), "{:?} vs {:?}", got, want),
            // Infeasible: the report is honest, the rotation really is missed.
            Some(miss) => prop_assert!((got - want).norm() > 1e-10 * want.norm() && (got - want - miss.by).norm() <= 1e-9 * want.norm()),
        }
    }

    /// With more rollers than needed, the exact speeds slip least among all speeds giving
    /// the same rotation: moving along the null space of K only adds slip.
    #[test]
    fn exact_speeds_minimise_slip_among_equivalent_ones(
        rollers in prop::collection::vec(roller(), 4..8), heading in 0.0f64..360.0, seed in 0.0f64..10.0,
    ) {
        let layout = Layout::new(0.1, rollers);
        let kin = Kinematics::new(&layout);
        let commands = CommandSet::motions(vec![WantedMotion::new(1.0, heading, 0.0)]);
        let sim = Simulation::run(&kin, &commands, EXACT).unwrap();
        prop_assume!(sim.miss(0).is_none());
        let v = sim.roller_speeds(0).to_vec();
        let n = v.len();
        let k = Mat::<f64>::from_fn(3, n, |i, j| kin.columns()[j][i]);
        let svd = k.svd().unwrap();
        let rank = (0..3).filter(|&i| svd.S()[i] > 1e-9 * svd.S()[0]).count();
        let base = slip_energy(&kin, &v);
        for j in rank..n {
            let dir: Vec<f64> = (0..n).map(|i| svd.V()[(i, j)]).collect();
            for step in [0.05 * (1.0 + seed), -0.3] {
                let w: Vec<f64> = v.iter().zip(&dir).map(|(a, d)| a + step * d).collect();
                prop_assert!((kin.omega(&w) - kin.omega(&v)).norm() < 1e-9, "perturbation changed ω");
                prop_assert!(slip_energy(&kin, &w) >= base - 1e-12, "{} < {}", slip_energy(&kin, &w), base);
            }
        }
    }
}

fn commands_omega(commands: &CommandSet, r: f64) -> nalgebra::Vector3<f64> {
    let CommandSet::Motions(m) = commands else { unreachable!() };
    m[0].omega(r)
}

#[test]
fn symmetric_layout_has_peak_slip_ratio_sin_theta2() {
    // Derived by hand: v_i = −r (1 + s²) ⟨η_i, ω_d⟩, |ζ_i| = s sqrt(s² cos² + sin²) ≤ s.
    for elevation in [5.0f64, 20.0, 30.0, 45.0, 60.0] {
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), elevation.to_radians(), 0.0));
        let kin = Kinematics::new(&layout);
        for free in [false, true] {
            let s = summarize(&kin, &sweep(0.0, free), EXACT).unwrap();
            let want = elevation.to_radians().sin();
            assert!((s.peak_slip_ratio.unwrap() - want).abs() < 1e-12, "θ2 {elevation}: {:?}", s.peak_slip_ratio);
            assert!(
                (s.min_transmission.unwrap() - 1.0).abs() < 1e-12 && (s.max_transmission.unwrap() - 1.0).abs() < 1e-12
            );
            assert_eq!(s.infeasible_commands, 0);
        }
    }
}

#[test]
fn a_spin_the_layout_cannot_make_is_infeasible() {
    // ψ = 0 rollers have horizontal axes: no roller speed makes the sphere spin about z.
    let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 20f64.to_radians(), 0.0));
    let kin = Kinematics::new(&layout);
    let sim = Simulation::run(&kin, &sweep(2.0, false), EXACT).unwrap();
    assert_eq!(sim.summary.infeasible_commands, 36);
    let miss = sim.miss(0).unwrap().by;
    assert!((miss.z.abs() - 2.0).abs() < 1e-9 && miss.xy().norm() < 1e-9, "{miss:?}");
    // A tilted layout can spin: the same command is feasible there.
    let tilted = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 20f64.to_radians(), 25f64.to_radians()));
    let s = summarize(&Kinematics::new(&tilted), &sweep(2.0, false), EXACT).unwrap();
    assert_eq!(s.infeasible_commands, 0);
}

#[test]
fn free_spin_never_slips_more_than_zero_spin() {
    // A 3-fold symmetric layout has its best spin at exactly 0 (a rotation-invariant quadratic
    // form has no cross term between ω_z and the travel part), so take an irregular one.
    let deg = |a: f64, e: f64, t: f64| Roller::new(a.to_radians(), e.to_radians(), t.to_radians());
    let tilted = Layout::new(0.1, vec![deg(30.0, 35.0, 25.0), deg(150.0, 20.0, -10.0), deg(270.0, 40.0, 40.0)]);
    let kin = Kinematics::new(&tilted);
    for drive in [DrivePolicy::Tangent, DrivePolicy::Exact] {
        let model = Model { drive, ..EXACT };
        let fixed = summarize(&kin, &sweep(0.0, false), model).unwrap();
        let free = summarize(&kin, &sweep(0.0, true), model).unwrap();
        assert!(free.rms_slip <= fixed.rms_slip + 1e-12, "{drive:?}: {} > {}", free.rms_slip, fixed.rms_slip);
        if drive == DrivePolicy::Exact {
            assert!(free.rms_slip < 0.99 * fixed.rms_slip, "{drive:?}: {} vs {}", free.rms_slip, fixed.rms_slip);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    /// `headings: all`: the exact peak over the circle (2×2 eigenvalues, docs/models.md, "Every heading at once") is at
    /// least the peak of a dense 36 000-heading sweep and no more than 1e-6 above it.
    #[test]
    fn exact_peak_over_all_headings_matches_a_dense_sweep(
        rollers in prop::collection::vec(roller(), 2..6), speed in 0.2f64..3.0, free in proptest::bool::ANY, exact in proptest::bool::ANY,
    ) {
        // Free spin under `exact` is chosen per command: its summary is over the listed commands.
        prop_assume!(!(exact && free));
        let layout = Layout::new(0.1, rollers);
        let kin = Kinematics::new(&layout);
        let model = Model { drive: if exact { DrivePolicy::Exact } else { DrivePolicy::Tangent }, ..EXACT };
        let with = |count: usize, all: bool| {
            let CommandSet::Motions(mut m) = CommandSet::sweep(speed, 0.0, 0.0, 360.0, count) else { unreachable!() };
            m.free_spin = free;
            m.all_headings = all;
            summarize(&kin, &CommandSet::Motions(m), model).unwrap()
        };
        let exact_peak = with(36, true);
        let dense = with(36_000, false);
        let (e, d) = (exact_peak.peak_slip, dense.peak_slip);
        // Slips below 1e-12 |V| are rounding (a layout that follows every heading without
        // slip), where the two paths round differently.
        let floor = 1e-12 * speed;
        prop_assert!(e >= d * (1.0 - 1e-12) - floor && e <= d * (1.0 + 1e-6) + floor, "exact {} vs dense {}", e, d);
        let (er, dr) = (exact_peak.peak_slip_ratio.unwrap(), dense.peak_slip_ratio.unwrap());
        prop_assert!((er - e / speed).abs() <= 1e-12 * (1.0 + er) && er >= dr * (1.0 - 1e-12) - 1e-12);
        // simulate's per-command path reports the same exact peak.
        let CommandSet::Motions(mut m) = CommandSet::sweep(speed, 0.0, 0.0, 360.0, 36) else { unreachable!() };
        m.free_spin = free;
        m.all_headings = true;
        let sim = Simulation::run(&kin, &CommandSet::Motions(m), model).unwrap();
        prop_assert!((sim.summary.peak_slip - e).abs() <= 1e-12 * (1.0 + e));
    }
}
