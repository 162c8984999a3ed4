//! Dry friction against independent facts: the optimality conditions of Σ c_i ‖Π_i ζ_i‖
//! (torque balance, force law), a brute-force minimisation, the least-squares answer where
//! nothing slips, and the effect of weights.

mod common;

use nalgebra::Vector3;
use proptest::prelude::*;
use spheredrive::model::coulomb;
use spheredrive::{ContactKind, Kinematics, Layout, Roller};

fn roller() -> impl Strategy<Value = Roller> {
    common::roller(common::driven(3, 1), 80.0, 0.2..3.0)
}

fn case() -> impl Strategy<Value = (Layout, Vec<f64>)> {
    (0.03f64..0.3, prop::collection::vec(roller(), 3..7)).prop_flat_map(|(r, rollers)| {
        let n = rollers.len();
        (Just(Layout::new(r, rollers)), prop::collection::vec(-2.0f64..2.0, n))
    })
}

/// Φ(ω) = Σ c_i ‖Π_i ζ_i(ω)‖, the dissipated power.
fn dissipation(kin: &Kinematics, v: &[f64], omega: &Vector3<f64>) -> f64 {
    kin.contacts().iter().zip(v).map(|(c, vi)| c.weight * c.slip(omega, *vi).norm()).sum()
}

/// Plain Nelder-Mead on ℝ³ (written here, independent of the library).
fn nelder_mead(f: impl Fn(&Vector3<f64>) -> f64, start: Vector3<f64>, step: f64) -> Vector3<f64> {
    let mut simplex: Vec<Vector3<f64>> = vec![start];
    for k in 0..3 {
        let mut p = start;
        p[k] += step;
        simplex.push(p);
    }
    for _ in 0..1500 {
        simplex.sort_by(|a, b| f(a).total_cmp(&f(b)));
        let centroid = (simplex[0] + simplex[1] + simplex[2]) / 3.0;
        let worst = simplex[3];
        let reflect = centroid + (centroid - worst);
        if f(&reflect) < f(&simplex[0]) {
            let expand = centroid + (centroid - worst) * 2.0;
            simplex[3] = if f(&expand) < f(&reflect) { expand } else { reflect };
        } else if f(&reflect) < f(&simplex[2]) {
            simplex[3] = reflect;
        } else {
            let contract = centroid + (worst - centroid) * 0.5;
            if f(&contract) < f(&worst) {
                simplex[3] = contract;
            } else {
                let best = simplex[0];
                for p in simplex.iter_mut().skip(1) {
                    *p = best + (*p - best) * 0.5;
                }
            }
        }
    }
    simplex.sort_by(|a, b| f(a).total_cmp(&f(b)));
    simplex[0]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn coulomb_is_no_worse_than_brute_force((layout, v) in case()) {
        let kin = Kinematics::new(&layout);
        let sol = coulomb::solve(&kin, &v).unwrap();
        let f = |w: &Vector3<f64>| dissipation(&kin, &v, w);
        let scale = 1.0 / layout.radius;
        let starts = [kin.omega(&v), Vector3::zeros(), Vector3::new(scale, -scale, scale)];
        let best = starts.iter().map(|s| f(&nelder_mead(f, *s, scale))).fold(f64::INFINITY, f64::min);
        prop_assert!(f(&sol.omega) <= best + 1e-6 * (1.0 + best), "clarabel {} vs brute force {}", f(&sol.omega), best);
    }

    #[test]
    fn forces_balance_and_obey_the_friction_law((layout, v) in case()) {
        let kin = Kinematics::new(&layout);
        let sol = coulomb::solve(&kin, &v).unwrap();
        let csum: f64 = layout.rollers.iter().map(|r| r.weight).sum();
        let torque = kin.contacts().iter().zip(&sol.forces).fold(Vector3::zeros(), |t, (c, f)| t + c.point.cross(f));
        prop_assert!(torque.norm() <= 1e-6 * csum * layout.radius, "net torque {:?}", torque);
        for (i, c) in kin.contacts().iter().enumerate() {
            let (f, slip) = (sol.forces[i], c.slip(&sol.omega, v[i]));
            prop_assert!(f.norm() <= c.weight * (1.0 + 1e-6), "contact {} force {} > c {}", i, f.norm(), c.weight);
            if c.kind == ContactKind::Omni {
                prop_assert!(f.dot(&c.frame.axis).abs() <= 1e-9 * c.weight, "omni force has a lateral part");
            }
            if !sol.sticking[i] {
                // Sliding: |F| = c and F opposes the slip of the sphere.
                prop_assert!((f.norm() - c.weight).abs() <= 1e-5 * c.weight, "sliding |F| {} vs c {}", f.norm(), c.weight);
                // The direction of a barely sliding contact is solver noise; check clear slides.
                let scale = v.iter().fold(layout.radius * sol.omega.norm(), |m, x| m.max(x.abs()));
                if slip.norm() > 1e-4 * scale {
                    let cos = f.dot(&slip) / (f.norm() * slip.norm());
                    prop_assert!(cos < -1.0 + 1e-5, "force not opposite to slip: cos {}", cos);
                }
            }
        }
    }

    /// Raising one contact's weight never makes that contact slip more (convexity).
    #[test]
    fn a_heavier_contact_slips_less((layout, v) in case(), which in 0usize..3, factor in 1.5f64..6.0) {
        let mut heavy = layout.clone();
        heavy.rollers[which].weight *= factor;
        for least_squares in [true, false] {
            let slip = |l: &Layout| {
                let kin = Kinematics::new(l);
                let omega = if least_squares { kin.omega(&v) } else { coulomb::solve(&kin, &v).unwrap().omega };
                kin.contacts()[which].slip(&omega, v[which]).norm()
            };
            let (light, heavier) = (slip(&layout), slip(&heavy));
            prop_assert!(heavier <= light + 1e-6 * (1.0 + light), "{}: {} -> {}", least_squares, light, heavier);
        }
    }

    /// Where the no-slip lines meet, dry and viscous friction agree: nothing slips.
    #[test]
    fn coulomb_equals_least_squares_without_slip(
        omega0 in prop::array::uniform3(-5.0f64..5.0),
        points in prop::collection::vec((-180.0f64..180.0, -80.0f64..80.0, 0.2f64..2.0), 3..7),
        r in 0.03f64..0.3,
    ) {
        let w0 = Vector3::from(omega0);
        let rollers: Vec<Roller> = points.iter().map(|(a, e, weight)| {
            let f = Roller::new(a.to_radians(), e.to_radians(), 0.0).frame();
            Roller::new(a.to_radians(), e.to_radians(), w0.dot(&f.north).atan2(w0.dot(&f.east))).with_weight(*weight)
        }).collect();
        let layout = Layout::new(r, rollers);
        let kin = Kinematics::new(&layout);
        prop_assume!(kin.undetermined_directions().is_empty());
        let v: Vec<f64> = layout.rollers.iter().map(|ro| -r * ro.frame().axis.dot(&w0)).collect();
        let sol = coulomb::solve(&kin, &v).unwrap();
        let ls = kin.omega(&v);
        prop_assert!((sol.omega - ls).norm() <= 1e-6 * (1.0 + w0.norm()), "{:?} vs {:?}", sol.omega, ls);
        prop_assert!(sol.sticking.iter().all(|&s| s), "{:?}", sol.sticking);
    }
}

#[test]
fn paper_patterns_under_dry_friction_keep_full_speed_at_every_heading() {
    // Dry friction keeps ‖V‖ = 1 on the paper's patterns (least squares: 0.971,
    // 0.895, 0.800) by spinning the sphere and letting a roller stick.
    for elevation in [10.0f64, 20.0, 30.0] {
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), elevation.to_radians(), 0.0));
        let kin = Kinematics::new(&layout);
        for phi in (0..360).step_by(15) {
            let p = (phi as f64).to_radians();
            let v = [(p + 240f64.to_radians()).sin(), (p + 120f64.to_radians()).sin(), p.sin()];
            let sol = coulomb::solve(&kin, &v).unwrap();
            let speed = 0.1 * sol.omega.xy().norm();
            assert!((speed - 1.0).abs() < 1e-6, "θ2 {elevation}, φ {phi}: speed {speed}");
            assert!(sol.sticking.iter().any(|&s| s), "θ2 {elevation}, φ {phi}: no roller sticks");
        }
    }
}
