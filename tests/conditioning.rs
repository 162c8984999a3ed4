//! Least squares for ω without squaring the condition number (docs/models.md, "Least
//! squares"): on layouts whose stacked system A ω = b has an exact solution ω*, the computed
//! ω = K v is within 100 ε κ(A) of ω*, for κ(A) from 1 to 1e10; full-rank layouts up to
//! κ = 1e12 keep rank 3 and warn of nothing; exactly singular layouts name the direction ω
//! cannot be fixed in. κ(A) comes from faer's SVD of the stack written here from the frames.

use faer::Mat;
use nalgebra::Vector3;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spheredrive::report::warnings;
use spheredrive::{ContactKind, Kinematics, Layout, Roller};

/// κ(A) of the stacked rows √c η_i (driven) and √c e_i (rollers), by faer's SVD.
fn stacked_condition(layout: &Layout) -> f64 {
    let mut rows = Vec::new();
    for ro in &layout.rollers {
        let (f, w) = (ro.frame(), ro.weight.sqrt());
        if ro.kind != ContactKind::Support {
            rows.push(f.axis * w);
        }
        if ro.kind == ContactKind::Roller {
            rows.push(f.surface * w);
        }
    }
    let a = Mat::<f64>::from_fn(rows.len(), 3, |i, j| rows[i][j]);
    let s = a.thin_svd().unwrap().S().column_vector().to_owned();
    let (hi, lo) = (0..3).map(|k| s[k]).fold((0.0f64, f64::INFINITY), |(h, l), x| (h.max(x), l.min(x)));
    hi / lo
}

/// A layout of `n` contacts clustered within `spread` radians of one point, for which ω* is
/// slip-free: every roller's axis lies along the tangential part of ω*, so that its lateral
/// row ⟨e_i, ω*⟩ vanishes; omniwheels have no lateral row and take any tilt.
fn zero_residual_layout(rng: &mut StdRng, n: usize, spread: f64, omnis: f64, omega: &Vector3<f64>) -> Layout {
    let (az0, el0) = (rng.random_range(-3.0..3.0), rng.random_range(-1.2..1.2));
    let rollers = (0..n)
        .map(|_| {
            let az = az0 + spread * rng.random_range(-1.0..1.0);
            let el = el0 + spread * rng.random_range(-1.0..1.0);
            let weight = rng.random_range(0.2..3.0);
            if rng.random_bool(omnis) {
                let tilt = rng.random_range(-3.0..3.0);
                Roller::new(az, el, tilt).with_kind(ContactKind::Omni).with_weight(weight)
            } else {
                let f = Roller::new(az, el, 0.0).frame();
                let tilt = omega.dot(&f.north).atan2(omega.dot(&f.east));
                Roller::new(az, el, tilt).with_weight(weight)
            }
        })
        .collect();
    Layout::new(rng.random_range(0.02..0.5), rollers)
}

#[test]
fn omega_is_within_100_eps_kappa_of_the_exact_solution() {
    let mut rng = StdRng::seed_from_u64(17);
    let mut worst = 0.0f64;
    let mut kappas = Vec::new();
    for exponent in 0..=10 {
        let spread = 10f64.powi(-exponent);
        for &n in &[3usize, 8, 64] {
            for &omnis in &[0.0, 0.5, 1.0] {
                let omega =
                    Vector3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
                let layout = zero_residual_layout(&mut rng, n, spread, omnis, &omega);
                let kappa = stacked_condition(&layout);
                if !(kappa.is_finite() && kappa < 1e11) {
                    continue;
                }
                let kin = Kinematics::new(&layout);
                let r = layout.radius;
                let v: Vec<f64> = layout.rollers.iter().map(|ro| -r * ro.frame().axis.dot(&omega)).collect();
                let err = (kin.omega(&v) - omega).norm() / omega.norm();
                let bound = 100.0 * f64::EPSILON * kappa;
                assert!(err <= bound, "n {n}, omnis {omnis}, κ {kappa:.3e}: error {err:.3e} > {bound:.3e}");
                worst = worst.max(err / (f64::EPSILON * kappa));
                kappas.push(kappa);
            }
        }
    }
    let top = kappas.iter().copied().fold(0.0, f64::max);
    assert!(top > 1e9, "the cases reach κ ≈ 1e10 (largest {top:.3e})");
    eprintln!("{} cases, κ up to {top:.2e}, worst error {worst:.2} ε κ", kappas.len());
}

/// The layout of the motivating table: three omniwheels at azimuths 0/120/240°, elevations
/// 10/20/30°, tilts (δ, −δ/2, 0.3δ), driven with v = A ω* for ω* = (1, −2, 3) rad/s.
#[test]
fn nearly_coplanar_omniwheel_axes_keep_rank_three() {
    let want = Vector3::new(1.0, -2.0, 3.0);
    for delta in [0.1f64, 0.01, 0.001, 0.0001, 1e-6] {
        let tilts = [delta, -delta / 2.0, 0.3 * delta];
        let rollers = (0..3)
            .map(|k| {
                let (az, el) = ((120.0 * k as f64).to_radians(), (10.0 + 10.0 * k as f64).to_radians());
                Roller::new(az, el, tilts[k].to_radians()).with_kind(ContactKind::Omni)
            })
            .collect();
        let layout = Layout::new(0.1, rollers);
        let kin = Kinematics::new(&layout);
        let v: Vec<f64> = layout.rollers.iter().map(|ro| -0.1 * ro.frame().axis.dot(&want)).collect();
        let kappa = stacked_condition(&layout);
        let err = (kin.omega(&v) - want).norm() / want.norm();
        assert!(err <= 100.0 * f64::EPSILON * kappa, "δ {delta}°: κ {kappa:.2e}, error {err:.2e}");
        assert!(kin.undetermined_directions().is_empty() && warnings(&kin).is_empty(), "δ {delta}°");
        assert_eq!(kin.rank(), 3, "δ {delta}°");
        let reported = kin.stacked_condition().unwrap();
        assert!((reported / kappa - 1.0).abs() < 1e-6, "δ {delta}°: {reported:.6e} vs {kappa:.6e}");
    }
}

#[test]
fn full_rank_layouts_up_to_kappa_1e12_warn_of_nothing() {
    let mut rng = StdRng::seed_from_u64(12);
    let mut top = 0.0f64;
    for exponent in 0..=12 {
        let omega = Vector3::new(0.3, -1.1, 0.7);
        let layout = zero_residual_layout(&mut rng, 5, 10f64.powi(-exponent), 0.4, &omega);
        let kappa = stacked_condition(&layout);
        if kappa > 1e12 {
            continue;
        }
        top = top.max(kappa);
        let kin = Kinematics::new(&layout);
        assert!(kin.undetermined_directions().is_empty(), "κ {kappa:.2e}");
        assert!(warnings(&kin).is_empty(), "κ {kappa:.2e}: {:?}", warnings(&kin));
    }
    assert!(top > 1e10, "largest κ {top:.2e}");
}

#[test]
fn exactly_singular_layouts_name_the_undetermined_direction() {
    // Omniwheels whose axes all lie in the horizontal plane: ω_z is not fixed.
    let flat =
        Layout::new(0.1, (0..4).map(|k| Roller::new(1.3 * k as f64, 0.0, 0.0).with_kind(ContactKind::Omni)).collect());
    let kin = Kinematics::new(&flat);
    assert_eq!(kin.undetermined_directions(), &[Vector3::z()]);
    assert!(kin.stacked_condition().is_none() && kin.rank() < 3);
    assert_eq!(warnings(&kin).len(), 1);
    // Two rollers at opposite ends of one diameter: the spin about that line is not fixed.
    let line = Layout::new(0.1, vec![Roller::new(0.4, 0.2, 0.5), Roller::new(0.4 + std::f64::consts::PI, -0.2, -1.0)]);
    let kin = Kinematics::new(&line);
    let dirs = kin.undetermined_directions();
    let q = line.rollers[0].frame().normal;
    assert_eq!(dirs.len(), 1);
    assert!((dirs[0].dot(&q).abs() - 1.0).abs() < 1e-12, "{dirs:?} vs {q:?}");
}
